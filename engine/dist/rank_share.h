// Which cases each rank of a distributed campaign runs. The rule is one for a fresh run and for a
// resume: the ids of the range not yet in any results part, in increasing order, are cut into N
// contiguous slices of near-equal length (rank k gets slice k). A fresh run therefore gives rank k
// the contiguous block [A + kL/N, A + (k+1)L/N); a resume spreads only the missing cases, so it
// balances whatever N it is rerun with. Pure and deterministic: every rank computes the same plan.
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
