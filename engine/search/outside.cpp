#include "search/outside.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>

#include "bounds/guarantee.h"
#include "core/input_error.h"
#include "judge/map_point.h"
#include "search/box_search.h"
#include "search/parallel_evaluate.h"
#include "search/parameter_space.h"
#include "sim/loop_spec.h"

namespace esv {

namespace {

constexpr const char* kOption = "--outside";
constexpr int kCertificationGrid = 200;  // factors of the certification frontier
constexpr std::int64_t kIdsPerStep = 1'000'000'000;

std::optional<std::string> unusable(const CampaignSpec& spec, const std::string& name) {
  const Theorem t = spec.guarantee.theorem;
  if (name == "rho") {
    if (is_sampled(t)) return "the sampled-data loop has no ΔD (rho)";
    if (!(spec.plant.mu > 0)) return "plant.mu is 0: no ΔD to inflate";
    return std::nullopt;
  }
  if (name == "kappa") {
    if (is_one_dimensional(t)) return "the 1-D corollaries have no κ (their h range is fixed)";
    if (!(spec.plant.kappa > 0)) return "plant.kappa is 0: no ΔH ball to inflate";
    return std::nullopt;
  }
  if (name == "Q_M") {
    if (!(spec.plant.Q_M > 0)) return "plant.Q_M is 0: nothing to inflate";
    return std::nullopt;
  }
  if (name == "sigma0" || name == "theta") return std::nullopt;
  return "unknown bound '" + name + "' (rho, kappa, Q_M, sigma0, theta)";
}

std::vector<map::MapCaseResult> evaluate_all(const CampaignSpec& spec, const LoopSpec& loop,
                                             const std::vector<Case>& cases, int threads) {
  return evaluate_in_parallel(cases, threads,
                              [&](const Case& c) { return map::evaluate_map_case(spec, loop, c); });
}

double geometric(double lo, double hi, double t) { return lo * std::pow(hi / lo, t); }

}  // namespace

const char* broken_by(const map::MapCaseResult& r, const Eigen::VectorXd& sigma0) {
  if (!std::isfinite(r.tail)) return "blew up";
  // esv map's `diverged` also holds a case that starts near θ* and rises to its steady ripple
  // (growing from a tiny e0): a break only once it has grown past every admissible start.
  if (r.outcome == map::CaseOutcome::Diverged && r.tail >= sigma0.maxCoeff())
    return "grew past the initial box";
  if (r.outcome == map::CaseOutcome::LeftBox) return "left the a priori box";
  return nullptr;
}

double break_score(const map::MapCaseResult& r, const Eigen::VectorXd& sigma0,
                   const Eigen::VectorXd& sigma) {
  const double inside = r.tail / sigma.maxCoeff();  // < 1 unless some channel left its box
  if (const char* why = broken_by(r, sigma0)) {
    if (why[0] == 'b') return 3.0;
    if (why[0] == 'g') return 2.0;
    return 1.0 + std::min(inside, 1.0 - 1e-12);
  }
  // Not broken yet: the nearer the box, or the faster the last window grew against the one
  // before (1 - m1/m2 > 0: growing), the higher, so that the search climbs towards a break.
  const double growth = r.tail_ratio > 0 ? 1.0 - 1.0 / r.tail_ratio : 0.0;
  return std::min(std::max(inside, growth), 1.0 - 1e-12);
}

std::vector<OutsideFactor> parse_outside(const std::string& text, const CampaignSpec& spec) {
  std::vector<OutsideFactor> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("<command line>", kOption,
                       "expected name=factor items, e.g. rho=2,kappa=1.5; got '" + item + "'");
    OutsideFactor f{item.substr(0, eq), 0.0};
    if (const auto why = unusable(spec, f.name)) throw InputError("<command line>", kOption, *why);
    const std::string value = item.substr(eq + 1);
    std::size_t used = 0;
    try {
      f.factor = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != value.size() || value.empty() || !std::isfinite(f.factor) || f.factor <= 1.0 ||
        f.factor > 100.0)
      throw InputError("<command line>", kOption,
                       f.name + ": factor must be a number in (1, 100], got '" + value + "'");
    for (const OutsideFactor& g : out)
      if (g.name == f.name) throw InputError("<command line>", kOption, f.name + " given twice");
    out.push_back(f);
  }
  if (out.empty()) throw InputError("<command line>", kOption, "no bound given (e.g. rho=2)");
  return out;
}

CampaignSpec inflate(const CampaignSpec& spec, const std::string& name, double s) {
  CampaignSpec x = spec;
  if (name == "rho") {
    x.plant.mu *= s;
  } else if (name == "kappa") {
    x.plant.kappa *= s;
  } else if (name == "Q_M") {
    x.plant.Q_M *= s;
  } else if (name == "sigma0") {
    x.guarantee.sigma0 *= s;
  } else if (name == "theta") {
    const Eigen::VectorXd c = (spec.plant.theta_lo + spec.plant.theta_hi) / 2;
    x.plant.theta_lo = c + s * (spec.plant.theta_lo - c);
    x.plant.theta_hi = c + s * (spec.plant.theta_hi - c);
  } else {
    throw std::invalid_argument("inflate: unknown bound " + name);
  }
  return x;
}

namespace {

OutsideStep search_at(const CampaignSpec& base, const Guarantee& g0, const OutsideFactor& f,
                      double s, std::int64_t step_index, const OutsideOptions& o) {
  OutsideStep st;
  st.scale = s;
  const CampaignSpec spec = inflate(base, f.name, s);
  const map::PointAnalysis a = map::analyse_point(spec);
  st.certified = a.certified;
  st.reason = a.reason;
  if (!a.loop) {
    st.sim_reason = a.sim_reason;
    return st;
  }
  st.simulated = true;
  const LoopSpec& loop = *a.loop;
  // The search space needs the channels (U), σ̄0 and ε, not a feasible guarantee: those of the
  // campaign, with the inflated σ̄0 and the simulated ε.
  Guarantee g = g0;
  g.sigma0 = spec.guarantee.sigma0;
  g.epsilon = loop.epsilon;
  const SearchSpace space(spec, g, loop.horizon, loop.rho);
  bool found = false;
  const auto stop = [&]() { return found || (o.stop && o.stop->load()); };
  const ChunkScorer score = [&](const std::vector<Case>& cases, DelayFamily) {
    const auto results = evaluate_all(spec, loop, cases, o.threads);
    std::vector<double> v(results.size());
    for (std::size_t k = 0; k < results.size(); ++k) {
      ++st.simulations;
      ++st.outcomes[static_cast<int>(results[k].outcome)];
      v[k] = break_score(results[k], spec.guarantee.sigma0, spec.guarantee.sigma);
      if (std::isnan(st.worst_score) || v[k] > st.worst_score) {
        st.worst_score = v[k];
        st.worst_outcome = results[k].outcome;
        const char* why = broken_by(results[k], spec.guarantee.sigma0);
        st.worst_break = why ? why : "";
        st.worst_case = cases[k];
      }
      if (v[k] >= 1.0 && st.first_break < 0) {
        st.first_break = st.simulations;
        st.broke = true;
        found = true;  // the chunk is finished (placed by index), then the search stops
      }
    }
    return v;
  };
  BoxSearchPlan plan;
  plan.budget = o.budget;
  plan.restarts = o.restarts;
  plan.key = o.seed ^ (0xD6E8FEB86659FD93ull * static_cast<std::uint64_t>(step_index + 1));
  plan.id_base = kIdsPerStep * step_index;
  box_search(space, space.families(), plan, score, stop, [](std::int64_t) {});
  return st;
}

}  // namespace

std::vector<OutsideSweep> search_outside(const CampaignSpec& spec,
                                         const std::vector<OutsideFactor>& bounds,
                                         const OutsideOptions& o) {
  if (o.budget < 1) throw InputError("<command line>", "--budget", "must be >= 1");
  if (o.steps < 2) throw InputError("<command line>", "--outside-steps", "must be >= 2");
  const Guarantee g0 = compute_guarantee(spec);
  std::vector<OutsideSweep> out;
  std::int64_t step_index = 0;
  const auto stopped = [&]() { return o.stop && o.stop->load(); };
  for (const OutsideFactor& f : bounds) {
    OutsideSweep sw;
    sw.bound = f;
    // The theorem's side: the first factor of a fine grid that is not certified.
    for (int k = 0; k < kCertificationGrid; ++k) {
      const double s = geometric(1.0, f.factor, k / double(kCertificationGrid - 1));
      const map::PointAnalysis a = map::analyse_point(inflate(spec, f.name, s));
      if (!a.certified) {
        sw.stops_certifying = s;
        sw.stop_reason = a.reason;
        break;
      }
      sw.certified_up_to = s;
    }
    // The real loop's side: the grid up to the first break, then bisection.
    double lo = NAN, hi = NAN;
    for (int k = 0; k < o.steps && !stopped(); ++k) {
      const double s = geometric(1.0, f.factor, k / double(o.steps - 1));
      if (o.progress)
        o.progress(fmt::format("{} x{:.4g}: searching ({} simulations)", f.name, s, o.budget));
      sw.steps.push_back(search_at(spec, g0, f, s, step_index++, o));
      if (sw.steps.back().broke) {
        hi = s;
        break;
      }
      if (sw.steps.back().simulated) lo = s;
    }
    for (int b = 0; b < o.bisections && std::isfinite(hi) && std::isfinite(lo) && !stopped(); ++b) {
      const double s = std::sqrt(lo * hi);
      if (o.progress) o.progress(fmt::format("{} x{:.4g}: bisecting", f.name, s));
      sw.steps.push_back(search_at(spec, g0, f, s, step_index++, o));
      (sw.steps.back().broke ? hi : lo) = s;
    }
    sw.breaks_at = hi;
    sw.holds_to = lo;
    sw.interrupted = stopped();
    out.push_back(std::move(sw));
    if (stopped()) break;
  }
  return out;
}

}  // namespace esv
