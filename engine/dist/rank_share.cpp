#include "dist/rank_share.h"

#include <algorithm>
#include <stdexcept>

namespace esv {

std::vector<CaseRange> missing_ranges(CaseRange range, const std::set<std::int64_t>& done) {
  std::vector<CaseRange> out;
  std::int64_t next = range.begin;  // first id not yet covered by `out` or skipped
  for (auto it = done.lower_bound(range.begin); it != done.end() && *it < range.end; ++it) {
    if (*it > next) out.push_back({next, *it});
    next = *it + 1;
  }
  if (next < range.end) out.push_back({next, range.end});
  return out;
}

std::int64_t case_count(const std::vector<CaseRange>& ranges) {
  std::int64_t total = 0;
  for (const auto& r : ranges) total += r.end - r.begin;
  return total;
}

std::vector<CaseRange> rank_slice(const std::vector<CaseRange>& missing, int rank, int ranks) {
  if (ranks < 1 || rank < 0 || rank >= ranks) throw std::invalid_argument("rank_slice: bad rank");
  const std::int64_t total = case_count(missing);
  // Positions [lo, hi) of the flattened id list; the same formula for every rank, so the slices
  // tile the list exactly.
  const std::int64_t lo = total * rank / ranks, hi = total * (rank + 1) / ranks;
  std::vector<CaseRange> out;
  std::int64_t pos = 0;  // position of r.begin in the flattened list
  for (const auto& r : missing) {
    const std::int64_t len = r.end - r.begin;
    const std::int64_t a = std::max(lo, pos), b = std::min(hi, pos + len);
    if (a < b) out.push_back({r.begin + (a - pos), r.begin + (b - pos)});
    pos += len;
  }
  return out;
}

}  // namespace esv
