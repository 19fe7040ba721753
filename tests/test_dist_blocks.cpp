// engine/dist/work_blocks: the blocks the ranks of a distributed campaign take dynamically.
#include <catch2/catch.hpp>
#include <set>

#include "dist/rank_share.h"
#include "dist/work_blocks.h"

using namespace esv;

namespace {
std::vector<std::int64_t> ids_of(const std::vector<CaseRange>& rs) {
  std::vector<std::int64_t> out;
  for (const auto& r : rs)
    for (auto i = r.begin; i < r.end; ++i) out.push_back(i);
  return out;
}
}  // namespace

TEST_CASE("work blocks tile the missing ids in order, each id once", "[dist_blocks]") {
  const std::vector<CaseRange> missing = missing_ranges({0, 100}, {3, 4, 5, 40, 41, 99});
  for (std::int64_t block : {1, 7, 16, 50, 200}) {
    const auto blocks = work_blocks(missing, block);
    std::vector<std::int64_t> all;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      const auto ids = ids_of(blocks[b]);
      if (b + 1 < blocks.size()) CHECK(static_cast<std::int64_t>(ids.size()) == block);
      CHECK(!ids.empty());
      CHECK(static_cast<std::int64_t>(ids.size()) <= block);
      all.insert(all.end(), ids.begin(), ids.end());
    }
    CHECK(all == ids_of(missing));
  }
  CHECK(work_blocks({}, 16).empty());
  CHECK_THROWS(work_blocks(missing, 0));
}

TEST_CASE("a block spanning a gap of the missing ids holds both sides", "[dist_blocks]") {
  const auto blocks = work_blocks({{0, 3}, {10, 20}}, 5);
  REQUIRE(blocks.size() == 3);
  CHECK(ids_of(blocks[0]) == std::vector<std::int64_t>{0, 1, 2, 10, 11});
  CHECK(blocks[0].size() == 2);
  CHECK(ids_of(blocks[2]) == std::vector<std::int64_t>{17, 18, 19});
}

TEST_CASE("work block size: whole runner chunks, ~16 per rank, never above an even share",
          "[dist_blocks]") {
  // 10000 ids, 2 ranks, 1 thread, chunk 16: 10000/32 = 312.5 -> 313 -> 320 (20 chunks).
  CHECK(work_block_size(10000, 2, 1, 16) == 320);
  CHECK(work_block_size(10000, 2, 1, 16) % 16 == 0);
  // Two threads per rank: a block is a whole number of chunks per thread.
  CHECK(work_block_size(10000, 2, 2, 16) % 32 == 0);
  // Small runs: an even share, so that every rank's first block is not empty.
  CHECK(work_block_size(8, 2, 1, 16) == 4);
  CHECK(work_block_size(3, 3, 1, 16) == 1);
  CHECK(work_block_size(200, 2, 1, 16) == 16);
  // Every rank gets a first block whenever there are at least as many ids as ranks.
  for (std::int64_t total : {1, 2, 5, 17, 33, 100, 1001})
    for (int ranks : {1, 2, 3, 8}) {
      if (total < ranks) continue;
      const auto size = work_block_size(total, ranks, 1, 16);
      const auto blocks = work_blocks({{0, total}}, size);
      CHECK(static_cast<int>(blocks.size()) >= ranks);
    }
  CHECK_THROWS(work_block_size(10, 0, 1, 16));
}
