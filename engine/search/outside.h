// The search beyond the assumptions (`esv falsify --outside rho=2,kappa=1.5`): inflate one
// assumed bound at a time by a factor s in [1, F], and find where the real loop first breaks
// against where the theorem stops certifying.
//
// Inflatable bounds (a factor s multiplies the campaign's value):
//   rho     ρ = μ ε: plant.mu (|ΔD| <= s ρ; continuous loops only)
//   kappa   κ, the ΔH ball (plant.kappa; not for the 1-D corollaries)
//   Q_M     the |Q*| bound (plant.Q_M)
//   sigma0  σ̄0, the initial error box (guarantee.sigma0; σ̄, the a priori box, stays)
//   theta   the θ* box, widened about its centre (plant.theta_lo/hi)
//
// At a factor s: the theorem's side is esv map's analysis of the inflated campaign
// (judge/map_point.h: certified, or why not: a broken assumption, Φ1/Φ2 infeasible, A5); the real
// loop's side is a worst-case search (search/box_search.h) over the inflated set with esv map's
// per-case classification (judge/map_case.h). A case is broken when it blew up (|θ̂| > blowup or
// non-finite), grew past the initial box (map's `diverged` with a last-window peak >= max σ̄0_i:
// map's rule alone also calls a case diverged that starts near θ* and rises to its ripple), or
// left the a priori box (map's `left_box`). The search maximises the break score
//     max(tail / max_i σ̄_i, 1 - m1/m2)   below 1 while the loop holds: the last window's peak
//                                         against the a priori box, or its growth over the
//                                         window before (m2 > m1: growing),
//     1 + tail / max_i σ̄_i  (< 2)        left the a priori box,
//     2                                   grew past the initial box,
//     3                                   blew up,
// so a score >= 1 is a broken loop, and the search climbs towards one before it finds it. The sweep
// takes `steps` factors geometrically from 1 to F, stops at the first that breaks, and bisects
// (geometrically) between it and the last that did not, `bisections` times. The certification
// frontier is cheap (no simulation): found on a fine grid of the same range. "No break" means none
// found with the budget, not a proof.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/campaign_spec.h"
#include "core/case.h"
#include "judge/map_case.h"

namespace esv {

struct OutsideFactor {
  std::string name;  // rho, kappa, Q_M, sigma0, theta
  double factor = 1.0;
};

// "rho=2,kappa=1.5": names known and usable by this campaign, factors finite in (1, 100]; else
// InputError("<command line>", "--outside", reason).
std::vector<OutsideFactor> parse_outside(const std::string& text, const CampaignSpec& spec);

// The campaign with bound `name` multiplied by s.
CampaignSpec inflate(const CampaignSpec& spec, const std::string& name, double s);

struct OutsideStep {
  double scale = 1.0;
  bool certified = false;
  std::string reason;      // why not certified
  bool simulated = false;  // false: the inflated loop cannot be simulated (sim_reason)
  std::string sim_reason;
  std::int64_t simulations = 0;
  double worst_score = NAN;  // largest break score found
  map::CaseOutcome worst_outcome = map::CaseOutcome::Converged;
  std::string worst_break;  // how the worst case broke (empty: it did not)
  Case worst_case;
  bool broke = false;                       // worst_score >= 1
  std::int64_t first_break = -1;            // simulations up to the first broken case
  std::int64_t outcomes[4] = {0, 0, 0, 0};  // by map::CaseOutcome
};

struct OutsideSweep {
  OutsideFactor bound;
  std::vector<OutsideStep> steps;  // in the order run (grid, then bisection)
  double certified_up_to = NAN;    // largest grid factor still certified (NaN: not even 1)
  double stops_certifying = NAN;   // first grid factor not certified (NaN: certified to F)
  std::string stop_reason;         // why, at stops_certifying
  double breaks_at = NAN;          // smallest factor a break was found at (NaN: none)
  double holds_to = NAN;           // largest factor searched without a break below breaks_at
  bool interrupted = false;
};

struct OutsideOptions {
  std::int64_t budget = 200;  // simulations per factor searched
  int steps = 6, bisections = 3, restarts = 2;
  std::uint64_t seed = 1;
  int threads = 1;
  const std::atomic<bool>* stop = nullptr;
  std::function<void(const std::string&)> progress;  // a line of state, for a terminal
};

// One sweep per bound, in order. Pure in (spec, bounds, options): bitwise the same for any
// thread count.
std::vector<OutsideSweep> search_outside(const CampaignSpec& spec,
                                         const std::vector<OutsideFactor>& bounds,
                                         const OutsideOptions& o);

// How a classified case broke (above), or nullptr; and its break score.
const char* broken_by(const map::MapCaseResult& r, const Eigen::VectorXd& sigma0);
double break_score(const map::MapCaseResult& r, const Eigen::VectorXd& sigma0,
                   const Eigen::VectorXd& sigma);

}  // namespace esv
