/* campaign_json.h: a study's summary as the jansson object its summary.json holds, for the
 * command line and the benchmarks. Depends on campaign.h and jansson. */
#ifndef SB_CAMPAIGN_JSON_H
#define SB_CAMPAIGN_JSON_H

#include <jansson.h>

#include "sabot/campaign.h"

/* The study's summary after the run (what its summary.json holds; borrowed, NULL before). */
json_t *sb_campaign_study_summary(const sb_campaign *c, size_t i);

#endif
