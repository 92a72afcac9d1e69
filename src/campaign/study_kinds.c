/* study_kinds.c: the words of the study kinds, indexed by sb_study_kind: the campaign file's
 * `kind:` (campaign_file.c reads it into the kind, whose operations it then looks up), the kind
 * in summary.json, campaign.csv and the log. A leaf: it calls nothing of src/campaign/.
 * Depends on campaign_impl.h (sb_study_kind, SBI_NKINDS). */
#include "campaign/campaign_impl.h"

const char *const sbi_study_kind_words[SBI_NKINDS + 1] = {
    [SB_STUDY_OPTIMIZE] = "optimize",
    [SB_STUDY_PARAMETER] = "parameter",
    [SB_STUDY_PARETO] = "pareto",
    [SB_STUDY_UNCERTAINTY] = "uncertainty",
    [SBI_NKINDS] = NULL,
};

const char *sb_study_kind_name(sb_study_kind k)
{
    return (unsigned)k < SBI_NKINDS ? sbi_study_kind_words[k] : "?";
}
