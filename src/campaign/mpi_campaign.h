/* mpi_campaign.h: a campaign spread over the ranks of an MPI job (`mpirun -n N sabot campaign
 * FILE --out DIR`). Every rank parses the campaign; the tasks of sb_campaign_run (baselines,
 * optimisation starts, parameter points, Pareto phases) are dealt round-robin by index; the
 * evaluations each rank computes travel as packed records in MPI messages to rank 0, which
 * merges them and sends them to every rank. One round per phase of the run (campaign_impl.h:
 * samples and starts, polishes, re-evaluations and bounded Pareto runs, sensitivities): in
 * round k the phases before k are answered from the merged records everywhere and the tasks
 * of phase k are dealt; then rank 0 appends the records to DIR/journal.jsonl and runs the
 * campaign answered from them, writing the outputs exactly as a threaded run does.
 * Each evaluation runs the kernel once, on one rank.
 * Depends on campaign.h and MPI (built only when CMake finds MPI: SABOT_HAVE_MPI). */
#ifndef SB_MPI_CAMPAIGN_H
#define SB_MPI_CAMPAIGN_H

#include <stddef.h>

#include "sabot/campaign.h"

/* 1 when the process was started by an MPI launcher (mpirun, mpiexec, srun): the environment
 * names a rank (OMPI_COMM_WORLD_SIZE, PMI_SIZE, PMIX_RANK, MPI_LOCALNRANKS). */
int sb_mpi_launched(void);

/* Runs c over the ranks of MPI_COMM_WORLD (initialises MPI if needed, finalises it at the
 * end). Rank 0 writes dir as sb_campaign_run does with o (o->jobs threads on each rank);
 * *rank receives this process's rank. The returned status is the same on every rank: rank
 * 0's result of the final round, or the first error of any rank. */
int sb_mpi_campaign_run(sb_campaign *c, const char *dir, const sb_campaign_opts *o, int *rank,
                        char *err, size_t errlen);

#endif
