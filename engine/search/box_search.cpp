#include "search/box_search.h"

#include <algorithm>
#include <limits>
#include <span>

#include "mc/rng.h"
#include "search/cmaes.h"

namespace esv {

namespace {

// Counter-RNG streams (mc/rng.h): new quantities get new ids. The values are those the falsifier
// has always used, so its searches did not change when this was split out of it.
constexpr std::uint32_t kRestartMeanStream = 0x46536d6eu;  // "FSmn": CMA-ES start means
constexpr std::uint32_t kDesignStream = 0x46536473u;       // "FSds": each restart's design
constexpr std::int64_t kDesignBatch = 64;                  // design points per batch

}  // namespace

BoxSearchCounters box_search(const SearchSpace& space, const std::vector<DelayFamily>& families,
                             const BoxSearchPlan& plan, const BatchScorer& score,
                             const std::function<bool()>& stop,
                             const std::function<void(std::int64_t)>& tick) {
  BoxSearchCounters out;
  std::int64_t& used = out.evaluations;
  for (int r = 0; r < plan.restarts && !stop(); ++r) {
    const DelayFamily f = families[static_cast<std::size_t>(r) % families.size()];
    const std::int64_t share =
        plan.budget / plan.restarts + (r < plan.budget % plan.restarts ? 1 : 0);  // sums up
    const std::int64_t until = used + share;
    const int d = space.dimension(f);
    const std::uint64_t restart_key =
        plan.key ^ (0xBF58476D1CE4E5B9ull * static_cast<std::uint64_t>(r + 1));
    // The restart's own initial design: a quarter of its share, uniform in the box; CMA-ES then
    // starts at the design's best point with a small step, refining the basin the design found.
    const std::int64_t design = std::min(share, std::max<std::int64_t>(8, share / 4));
    Eigen::VectorXd best_u;
    double best_score = -std::numeric_limits<double>::infinity();
    for (std::int64_t first = used; first < used + design && !stop(); first += kDesignBatch) {
      const std::int64_t count = std::min(kDesignBatch, used + design - first);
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
        if (s[k] > best_score) {
          best_score = s[k];
          best_u = points[k];
        }
      tick(count);
    }
    used += design;
    for (int start = 0; used < until && !stop(); ++start) {
      // A new CMA-ES: the first at the design's best point, each later one (after a stall) from
      // a random mean; its own seed (restart, start).
      const std::uint64_t key =
          restart_key ^ (0x94D049BB133111EBull * static_cast<std::uint64_t>(start + 1));
      Eigen::VectorXd m0(d);
      double step = plan.sigma0;
      if (start == 0 && best_u.size() == d) {
        m0 = best_u;
        step = plan.local_sigma0;
      } else {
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
          cases.push_back(space.decode(std::span<const double>(x.data(), x.size()), f,
                                       plan.id_base + used + k));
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
  return out;
}

}  // namespace esv
