// The worst-case search driver (esv falsify, docs/falsify.md): for each objective, CMA-ES restarts
// (search/cmaes.h) over the assumed set (search/parameter_space.h) against plain random
// sampling of the same set with the same number of simulations, plus the campaign's nominal
// case (the paper's ΔD = ρ sin t setting) for scale.
//
// Work: the random sample (budget points, shared by every objective: each simulation gives all
// four values) and one search per objective (budget simulations each), evaluated in chunks
// (a CMA-ES generation; 64 random points) on `threads` threads. Every evaluation is pure in its
// case, results are placed by index, and the optimiser's and the sample's random numbers are
// counter-based (sample/rng.h) from the seed: the whole result is bitwise the same for any thread
// count. The kernel of FalsifyOptions evaluates (search/candidate_batches.h): the scalar loop, or
// SIMD lanes in batches of one kernel class, which agree with it to rounding, not bitwise.
//
// Restarts: restart r of R searches ΔD family r mod F (multisine, bangbang, switching) on
// budget / R simulations: first its own uniform design (a quarter of the share, at least 8
// points), then CMA-ES from the design's best point with step 0.1; a stalled CMA-ES (sampler
// flat or step collapsed) starts again from a random mean (step 0.3) within the same share.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

#include "judge/evaluate_case.h"
#include "search/objectives.h"
#include "search/parameter_space.h"
#include "sim/batched_kernel.h"

namespace esv {

class EvaluationJournal;

struct FalsifyOptions {
  std::int64_t budget = 2000;  // simulations per method and objective
  std::vector<Objective> objectives = all_objectives();
  std::uint64_t seed = 1;
  int restarts = 3;
  // The ΔD families searched and sampled (empty: all of the loop's, SearchSpace::families()).
  std::vector<DelayFamily> families;
  int threads = 1;
  // The simulation kernel (`--kernel`, sim/batched_kernel.h choose_kernel): the scalar loop when
  // its batched is null, else these SIMD lanes.
  KernelChoice kernel;
  // Random sampling of the same set with the same budget beside the search (`esv falsify`
  // reports both); a map's per-point search (`esv map --search`) leaves it out.
  bool random_baseline = true;
  // Objectives whose family search is left out (`esv falsify --inner kernel`: the bilevel search,
  // search/bilevel_search.h, takes the asymptotic objective's place); their random sample stays.
  std::vector<Objective> unsearched;
  double sigma0 = 0.3;                      // CMA-ES step of a start from a random mean (box units)
  double local_sigma0 = 0.1;                // of the start at a restart's design's best point
  bool pooled = false;                      // search/box_search.h BoxSearchPlan::pooled
  const std::atomic<bool>* stop = nullptr;  // set (SIGINT): finish the chunk in flight, return
  // Called after every chunk with (simulations done, simulations planned): the progress line.
  std::function<void(std::int64_t, std::int64_t)> progress;
  // Every chunk goes through it (search/evaluation_journal.h): written, or taken on --resume.
  EvaluationJournal* journal = nullptr;
};

struct TracePoint {
  std::int64_t simulations;  // of this method for this objective
  double best;               // best value so far (the objective's own sense)
};

struct MethodOutcome {
  bool found = false;       // some evaluation gave a value
  double best_value = NAN;  // the objective's value of the best case
  Evaluation best;          // its evaluation (result.drawn: the case)
  DelayFamily best_family = DelayFamily::None;
  std::int64_t simulations = 0;
  std::int64_t first_violation = -1;  // simulations up to the first violating/diverging case
  // Simulations up to the first case whose objective figure passed its bound (value >= 1 for
  // asymptotic, tail, envelope: the falsification of that statement; decay has none: -1).
  std::int64_t first_falsified = -1;
  std::int64_t no_value = 0;      // evaluations without a value (e.g. unconverged A_i)
  std::vector<TracePoint> trace;  // one point per improvement, and the last
};

struct ObjectiveOutcome {
  Objective objective;
  MethodOutcome search, random;
  std::int64_t cmaes_starts = 0;  // CMA-ES instances over all restarts (stalls start anew)
};

struct FalsifyOutcome {
  Evaluation paper;  // the campaign's nominal case ([simulation], e.g. ΔD = ρ sin t)
  // The same case started at the optimum (θ̂0 = θ*): its A_i converges within a horizon that the
  // nominal start's transient (|ϑ̃(D_M)| up to σ̄0) would need several times over; a lim sup
  // does not depend on the start.
  Evaluation paper_centred;
  std::vector<ObjectiveOutcome> objectives;
  std::int64_t simulations = 0;  // all of them, paper case included
  bool interrupted = false;
};

// Throws InputError for a budget < 1 or restarts < 1.
FalsifyOutcome falsify(const CampaignContext& ctx, const FalsifyOptions& options);

}  // namespace esv
