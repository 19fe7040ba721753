#include "search/box_search.h"

#include <algorithm>
#include <limits>
#include <span>

#include "sample/rng.h"
#include "search/cmaes.h"

namespace esv {

namespace {

// Counter-RNG streams (sample/rng.h): new quantities get new ids. The values are those the
// falsifier has always used, so its searches did not change when this was split out of it.
constexpr std::uint32_t kRestartMeanStream = 0x46536d6eu;  // "FSmn": CMA-ES start means
constexpr std::uint32_t kDesignStream = 0x46536473u;       // "FSds": each restart's design
constexpr std::int64_t kDesignChunk = 64;                  // design points per chunk

struct DesignBest {
  int restart = 0;
  DelayFamily family = DelayFamily::None;
  double score = -std::numeric_limits<double>::infinity();
  Eigen::VectorXd u;
};

// Runs CMA-ES instances from `m0` (then from random means) in family f until `until`
// evaluations or a stop; returns when the first instance stalls if `one` is set.
void run_cmaes(const SearchSpace& space, DelayFamily f, const BoxSearchPlan& plan,
               std::uint64_t restart_key, const Eigen::VectorXd* m0_first, std::int64_t until,
               bool one, const ChunkScorer& score, const std::function<bool()>& stop,
               const std::function<void(std::int64_t)>& tick, BoxSearchCounters& out) {
  std::int64_t& used = out.evaluations;
  const int d = space.dimension(f);
  for (int start = 0; used < until && !stop(); ++start) {
    // A new CMA-ES: the first at the given point, each later one (after a stall) from a random
    // mean; its own seed (restart, start).
    const std::uint64_t key =
        restart_key ^ (0x94D049BB133111EBull * static_cast<std::uint64_t>(start + 1));
    Eigen::VectorXd m0(d);
    double step = plan.sigma0;
    if (start == 0 && m0_first && m0_first->size() == d) {
      m0 = *m0_first;
      step = plan.local_sigma0;
    } else {
      if (one && start > 0) return;
      const CounterRng mean_rng(key, 0, kRestartMeanStream);
      for (int j = 0; j < d; ++j) m0(j) = mean_rng.uniform(static_cast<std::uint64_t>(j));
    }
    Cmaes es(m0, step, key);
    ++out.cmaes_starts;
    while (used < until && !stop() && !es.stalled()) {
      const auto& xs = es.ask();
      const std::int64_t count = std::min<std::int64_t>(es.lambda(), until - used);
      std::vector<Case> cases;
      for (std::int64_t k = 0; k < count; ++k) {
        const Eigen::VectorXd& x = xs[static_cast<std::size_t>(k)];
        cases.push_back(
            space.decode(std::span<const double>(x.data(), x.size()), f, plan.id_base + used + k));
      }
      const std::vector<double> s = score(cases, f);
      std::vector<double> values(static_cast<std::size_t>(es.lambda()),
                                 std::numeric_limits<double>::infinity());
      for (std::size_t k = 0; k < s.size(); ++k) values[k] = -s[k];  // minimises; -inf -> +inf
      es.tell(values);
      used += count;
      tick(count);
    }
  }
}

// The restart's own initial design: `design` points uniform in the box of family f (its own
// stream). Counts them into out.evaluations; returns the best.
DesignBest run_design(const SearchSpace& space, DelayFamily f, const BoxSearchPlan& plan,
                      std::uint64_t restart_key, std::int64_t design, const ChunkScorer& score,
                      const std::function<bool()>& stop,
                      const std::function<void(std::int64_t)>& tick, BoxSearchCounters& out) {
  std::int64_t& used = out.evaluations;
  DesignBest b;
  b.family = f;
  const int d = space.dimension(f);
  for (std::int64_t first = used; first < used + design && !stop(); first += kDesignChunk) {
    const std::int64_t count = std::min(kDesignChunk, used + design - first);
    std::vector<Case> cases;
    std::vector<Eigen::VectorXd> points;
    for (std::int64_t k = first; k < first + count; ++k) {
      const CounterRng rng(restart_key, k - used, kDesignStream);
      Eigen::VectorXd u(d);
      for (int j = 0; j < d; ++j) u(j) = rng.uniform(static_cast<std::uint64_t>(j));
      cases.push_back(
          space.decode(std::span<const double>(u.data(), u.size()), f, plan.id_base + k));
      points.push_back(std::move(u));
    }
    const std::vector<double> s = score(cases, f);
    for (std::size_t k = 0; k < s.size(); ++k)
      if (s[k] > b.score) {
        b.score = s[k];
        b.u = points[k];
      }
    tick(count);
  }
  used += design;
  return b;
}

}  // namespace

BoxSearchCounters box_search(const SearchSpace& space, const std::vector<DelayFamily>& families,
                             const BoxSearchPlan& plan, const ChunkScorer& score,
                             const std::function<bool()>& stop,
                             const std::function<void(std::int64_t)>& tick) {
  BoxSearchCounters out;
  std::vector<DesignBest> pooled;
  for (int r = 0; r < plan.restarts && !stop(); ++r) {
    const DelayFamily f = families[static_cast<std::size_t>(r) % families.size()];
    const std::int64_t share =
        plan.budget / plan.restarts + (r < plan.budget % plan.restarts ? 1 : 0);  // sums up
    const std::int64_t until = out.evaluations + share;
    const std::uint64_t restart_key =
        plan.key ^ (0xBF58476D1CE4E5B9ull * static_cast<std::uint64_t>(r + 1));
    // A quarter of the share (at least 8 points) for the design; CMA-ES then starts at the
    // design's best point with a small step, refining the basin the design found.
    const std::int64_t design = std::min(share, std::max<std::int64_t>(8, share / 4));
    DesignBest b = run_design(space, f, plan, restart_key, design, score, stop, tick, out);
    b.restart = r;
    if (plan.pooled)
      pooled.push_back(std::move(b));
    else
      run_cmaes(space, f, plan, restart_key, &b.u, until, false, score, stop, tick, out);
  }
  // Pooled: the rest of the budget from the best design point first (ties: the earlier
  // restart); each but the last restart's CMA-ES ends at its first stall, handing over.
  std::stable_sort(pooled.begin(), pooled.end(),
                   [](const DesignBest& a, const DesignBest& b) { return a.score > b.score; });
  for (std::size_t k = 0; k < pooled.size() && out.evaluations < plan.budget && !stop(); ++k) {
    const std::uint64_t restart_key =
        plan.key ^ (0xBF58476D1CE4E5B9ull * static_cast<std::uint64_t>(pooled[k].restart + 1));
    run_cmaes(space, pooled[k].family, plan, restart_key, &pooled[k].u, plan.budget,
              k + 1 < pooled.size(), score, stop, tick, out);
  }
  return out;
}

}  // namespace esv
