// The search itself, apart from what it evaluates: restarts over the ΔD families of a
// SearchSpace, each a uniform design (a quarter of its share, at least 8 points) followed by
// CMA-ES from the design's best point (step local_sigma0), and CMA-ES anew from a random mean
// (step sigma0) whenever one stalls, within the restart's share of the budget. Shared by the
// falsifier (search/falsify.h: the theorem's objectives on the assumed set) and the search
// beyond the assumptions (search/outside.h: where the real loop breaks).
//
// Every random number is counter-based (sample/rng.h) from plan.key, and the chunks are evaluated
// by `score` as a whole, in order: the search is the same for any thread count as long as the
// scores are.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "core/case.h"
#include "search/parameter_space.h"

namespace esv {

struct BoxSearchPlan {
  std::int64_t budget = 0;   // evaluations in all, over the restarts
  int restarts = 1;          // restart r searches families[r mod F]
  std::uint64_t key = 0;     // restart r's random numbers: key ^ (a constant × (r + 1))
  std::int64_t id_base = 0;  // case ids: id_base + evaluation index
  double sigma0 = 0.3, local_sigma0 = 0.1;
  // false: each restart spends its own share (design, then CMA-ES in its family). true: every
  // restart's design first, then the rest of the budget goes to CMA-ES from the best design
  // point found (whatever its family), the next best after a stall, and so on: the search
  // spends its budget where the designs found the worst cases.
  bool pooled = false;
};

// The scores of a chunk of candidates (larger: worse for the theorem; -inf: no value), all from
// one family. The search maximises the score.
using ChunkScorer = std::function<std::vector<double>(const std::vector<Case>&, DelayFamily)>;

struct BoxSearchCounters {
  std::int64_t evaluations = 0, cmaes_starts = 0;
};

// `stop`: checked before every chunk (SIGINT, or the caller has what it needed). `tick`: called
// after every chunk with its size.
BoxSearchCounters box_search(const SearchSpace& space, const std::vector<DelayFamily>& families,
                             const BoxSearchPlan& plan, const ChunkScorer& score,
                             const std::function<bool()>& stop,
                             const std::function<void(std::int64_t)>& tick);

}  // namespace esv
