// `esv run` under an MPI launcher (compiled only with ESV_WITH_MPI). Every rank loads the campaign;
// the ids of the range not yet in the results folder are cut into N contiguous slices
// (dist/rank_share.h); rank k streams its slice to DIR/rank-<k>/ with run_campaign, so a lost
// rank loses only rows it had not flushed; after all ranks finished, rank 0 merges every part into
// DIR/cases.csv and DIR/summary.json (dist/result_parts.h), whose "statistics" equal those of a
// single-process run of the same campaign. A failure on any rank stops every rank at the next
// agreement point (no rank waits for ever) and nothing is merged.
#pragma once

#include "cli/run_setup.h"

namespace esv::cli {

// True when this process was started by an MPI launcher: mpirun (OpenMPI sets
// OMPI_COMM_WORLD_SIZE), srun --mpi=pmix (PMIX_RANK) or a PMI launcher (PMI_RANK, PMI_SIZE:
// MPICH, srun --mpi=pmi2). ESV_MPI=0 forces a plain single-process run.
bool started_by_mpi_launcher();

// The distributed run; returns the exit status (the same on every rank). Rank 0 prints the
// outcome; an input error is printed by rank 0 (thrown as InputError) or, if only another rank
// hit it, by that rank.
int run_distributed(const RunCommandOptions& opt);

}  // namespace esv::cli
