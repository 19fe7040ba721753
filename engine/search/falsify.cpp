#include "search/falsify.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "control/test_hold.h"
#include "core/input_error.h"
#include "sample/rng.h"
#include "search/box_search.h"
#include "search/candidate_batches.h"
#include "search/evaluation_journal.h"
#include "sim/loop_spec.h"

namespace esv {

namespace {

// Counter-RNG streams of the search (sample/rng.h: new quantities get new ids).
constexpr std::uint32_t kRandomPointStream = 0x46536d70u;  // "FSmp": the random sample
constexpr std::int64_t kRandomChunk = 64;                  // random points per chunk
constexpr std::int64_t kIdsPerObjective = 1'000'000'000;   // case ids: random 0.., objective o..

bool better(Objective o, double a, double b) {  // a worse for the theorem than b
  if (std::isnan(a)) return false;
  if (std::isnan(b)) return true;
  return minimised(o) ? a < b : a > b;
}
bool violates(const Evaluation& e) {
  return e.result.status == CaseStatus::Violation || e.result.status == CaseStatus::Diverged;
}

std::vector<Evaluation> evaluate_all(const CampaignContext& ctx, const std::vector<Case>& cases,
                                     const FalsifyOptions& o) {
  return evaluate_candidates(ctx, cases, o.kernel, o.threads);
}

void record(MethodOutcome& m, Objective o, const Evaluation& e, DelayFamily f) {
  ++m.simulations;
  const double v = e.value(o);
  if (std::isnan(v)) ++m.no_value;
  if (m.first_violation < 0 && violates(e)) m.first_violation = m.simulations;
  if (m.first_falsified < 0 && !minimised(o) && v >= 1.0) m.first_falsified = m.simulations;
  if (!std::isnan(v) && (!m.found || better(o, v, m.best_value))) {
    m.found = true;
    m.best_value = v;
    m.best = e;
    m.best_family = f;
    m.trace.push_back({m.simulations, v});
  }
}

void close_trace(MethodOutcome& m) {
  if (m.trace.empty() || m.trace.back().simulations != m.simulations)
    m.trace.push_back({m.simulations, m.best_value});
}

}  // namespace

FalsifyOutcome falsify(const CampaignContext& ctx, const FalsifyOptions& o) {
  if (o.budget < 1) throw InputError("<command line>", "--budget", "must be >= 1");
  if (o.restarts < 1) throw InputError("<command line>", "--restarts", "must be >= 1");
  const SearchSpace space(ctx.spec, ctx.guarantee, ctx.loop.horizon, ctx.loop.rho);
  std::vector<DelayFamily> families = space.families();
  if (!o.families.empty()) {  // a subset, for search and random sampling alike
    for (DelayFamily f : o.families)
      if (std::find(families.begin(), families.end(), f) == families.end())
        throw InputError("<command line>", "--family",
                         std::string("family '") + to_string(f) + "' is not one of this loop's");
    families = o.families;
  }
  const auto stopped = [&]() { return o.stop && o.stop->load(); };
  const std::int64_t planned =
      2 + o.budget * ((o.random_baseline ? 1 : 0) + static_cast<std::int64_t>(o.objectives.size()));
  FalsifyOutcome out;
  TestHold hold = TestHold::from_environment();
  // Every chunk of simulations, through the journal when there is one.
  const auto evaluate = [&](const std::vector<Case>& cases) {
    if (!o.journal) return evaluate_all(ctx, cases, o);
    return o.journal->chunk(cases, [&] { return evaluate_all(ctx, cases, o); });
  };
  const auto tick = [&](std::int64_t sims) {
    out.simulations += sims;
    if (o.progress) o.progress(out.simulations, planned);
    hold.after_rows(out.simulations, stopped);
  };

  Case centred = nominal_case(ctx.spec);
  centred.theta_hat0 = centred.theta_star;
  const auto papers = evaluate({nominal_case(ctx.spec), centred});
  out.paper = papers[0];
  out.paper_centred = papers[1];
  tick(2);
  for (Objective obj : o.objectives) out.objectives.push_back({obj, {}, {}, 0});

  // Random sampling: point k uniform in the box of family k mod F, shared by every objective.
  for (std::int64_t first = 0; o.random_baseline && first < o.budget && !stopped();
       first += kRandomChunk) {
    const std::int64_t count = std::min(kRandomChunk, o.budget - first);
    std::vector<Case> cases;
    std::vector<DelayFamily> fam;
    for (std::int64_t k = first; k < first + count; ++k) {
      const DelayFamily f = families[static_cast<std::size_t>(k) % families.size()];
      const CounterRng rng(o.seed, k, kRandomPointStream);
      std::vector<double> u(static_cast<std::size_t>(space.dimension(f)));
      for (std::size_t j = 0; j < u.size(); ++j) u[j] = rng.uniform(j);
      cases.push_back(space.decode(u, f, k));
      fam.push_back(f);
    }
    const auto evals = evaluate(cases);
    for (auto& oo : out.objectives)
      for (std::size_t k = 0; k < evals.size(); ++k)
        record(oo.random, oo.objective, evals[k], fam[k]);
    tick(count);
  }
  for (auto& oo : out.objectives) close_trace(oo.random);

  // One search per objective (search/box_search.h).
  for (std::size_t oi = 0; oi < out.objectives.size() && !stopped(); ++oi) {
    ObjectiveOutcome& oo = out.objectives[oi];
    const Objective obj = oo.objective;
    if (std::find(o.unsearched.begin(), o.unsearched.end(), obj) != o.unsearched.end()) continue;
    BoxSearchPlan plan;
    plan.budget = o.budget;
    plan.restarts = o.restarts;
    plan.key = o.seed ^ (0x9E3779B97F4A7C15ull * (oi + 1));
    plan.id_base = kIdsPerObjective * static_cast<std::int64_t>(oi + 1);
    plan.sigma0 = o.sigma0;
    plan.local_sigma0 = o.local_sigma0;
    plan.pooled = o.pooled;
    const ChunkScorer score = [&](const std::vector<Case>& cases, DelayFamily f) {
      const auto evals = evaluate(cases);
      std::vector<double> s(evals.size());
      for (std::size_t k = 0; k < evals.size(); ++k) {
        record(oo.search, obj, evals[k], f);
        s[k] = evals[k].score(obj);
      }
      return s;
    };
    oo.cmaes_starts = box_search(space, families, plan, score, stopped, tick).cmaes_starts;
    close_trace(oo.search);
  }
  out.interrupted = stopped();
  return out;
}

}  // namespace esv
