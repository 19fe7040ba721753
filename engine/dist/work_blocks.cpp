#include "dist/work_blocks.h"

#include <algorithm>
#include <stdexcept>

namespace esv {

std::int64_t work_block_size(std::int64_t total, int ranks, int threads, int chunk,
                             int blocks_per_rank) {
  if (ranks < 1 || threads < 1 || chunk < 1 || blocks_per_rank < 1)
    throw std::invalid_argument("work_block_size: ranks, threads, chunk, blocks must be >= 1");
  if (total <= 0) return 1;
  const std::int64_t grain = static_cast<std::int64_t>(chunk) * threads;  // one chunk per thread
  const std::int64_t wanted =
      (total + std::int64_t{ranks} * blocks_per_rank - 1) / (std::int64_t{ranks} * blocks_per_rank);
  const std::int64_t rounded = (wanted + grain - 1) / grain * grain;
  const std::int64_t even_share = total / ranks;  // rounded down: at least `ranks` blocks
  return std::max<std::int64_t>(1, std::min(rounded, even_share));
}

std::vector<std::vector<CaseRange>> work_blocks(const std::vector<CaseRange>& missing,
                                                std::int64_t block) {
  if (block < 1) throw std::invalid_argument("work_blocks: block must be >= 1");
  std::vector<std::vector<CaseRange>> out;
  std::int64_t room = 0;  // ids the last block can still take
  for (const CaseRange& r : missing) {
    for (std::int64_t at = r.begin; at < r.end;) {
      if (room == 0) {
        out.emplace_back();
        room = block;
      }
      const std::int64_t end = std::min(r.end, at + room);
      out.back().push_back({at, end});
      room -= end - at;
      at = end;
    }
  }
  return out;
}

}  // namespace esv
