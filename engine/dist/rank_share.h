// Which cases of a distributed campaign are still to run: the ids of the range not yet in any
// results part, in increasing order (one rule for a fresh run and a resume, so a resume balances
// whatever N it is rerun with). engine/cli/mpi_run.cpp cuts them into work blocks that the ranks
// take dynamically (dist/work_blocks.h); rank_slice, a static cut into N near-equal contiguous
// slices, is the simpler plan kept for callers that need one fixed share per rank.
// Pure and deterministic: every rank computes the same plan.
#pragma once

#include <cstdint>
#include <set>
#include <vector>

#include "mc/runner.h"

namespace esv {

// The ids of `range` that are not in `done`, as maximal contiguous sub-ranges in increasing order.
std::vector<CaseRange> missing_ranges(CaseRange range, const std::set<std::int64_t>& done);

// Slice `rank` (0 <= rank < ranks) of the ids covered by `missing` (sorted, disjoint), cut into
// `ranks` near-equal contiguous pieces of the id list; returned as contiguous sub-ranges.
std::vector<CaseRange> rank_slice(const std::vector<CaseRange>& missing, int rank, int ranks);

std::int64_t case_count(const std::vector<CaseRange>& ranges);

}  // namespace esv
