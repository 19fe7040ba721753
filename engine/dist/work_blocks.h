// How the ranks of a distributed campaign share the cases dynamically. The ids still to run (in
// increasing order) are cut into contiguous blocks of equal length; rank k starts with block k,
// and every further block goes to whichever rank asks first (an atomic counter on rank 0, see
// engine/cli/mpi_run.cpp). Cases differ in cost (a square or switching ΔD lane cuts its steps at
// every jump, an audited case is rerun at dt/2), so equal counts per rank leave one rank idle at
// the end; blocks bound that idle time by one block. Pure and deterministic: every rank computes
// the same blocks.
#pragma once

#include <cstdint>
#include <vector>

#include "mc/runner.h"

namespace esv {

// Ids per block for `total` ids over `ranks` ranks of `threads` threads: about
// `blocks_per_rank` blocks per rank, rounded up to a whole number of the runner's chunks
// (`chunk` ids: a block then fills the same SIMD batches as a single-process run does), but never
// more than an even share, so that every rank has a block even in a small run.
std::int64_t work_block_size(std::int64_t total, int ranks, int threads, int chunk,
                             int blocks_per_rank = 16);

// The ids covered by `missing` (sorted, disjoint), cut into blocks of `block` ids in order; a
// block spanning a gap of `missing` holds several sub-ranges. The last block may be shorter.
std::vector<std::vector<CaseRange>> work_blocks(const std::vector<CaseRange>& missing,
                                                std::int64_t block);

}  // namespace esv
