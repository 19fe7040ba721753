// What one grid point computes: the analytic figures of the bounds engine at the point's campaign
// and the empirical ones of its sampled cases (map_case.h), folded into one MapRow.
//
// The dither period of a point: the grid value when an axis is algorithm.epsilon, else the file's
// ε (or its q at the point's delays, or the largest admissible ε <= ε*). The loop is simulated at
// that ε, admissible or not: the real loop needs no A5. A5 (ε = D̄_j/(q m_j), eq66a/eq85) binds
// the theorem only: where the theorem needs it and ε is not admissible, the analytic figures are
// those at eps_cert, the largest admissible ε <= ε, and the point is not `certified` (the
// guarantee is for another loop); Corollary 2 takes any ε (eps_cert = ε).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/campaign_spec.h"
#include "judge/map_case.h"
#include "sim/loop_spec.h"

namespace esv::map {

struct PointAnalysis {
  double epsilon = 0.0;   // simulated ε (0: none could be chosen)
  double eps_cert = 0.0;  // ε of the analytic figures (A5-admissible where needed)
  bool a5_ok = false;     // eps_cert == epsilon
  bool assumptions_ok = false;
  bool feasible = false;   // Φ1, Φ2 hold at eps_cert
  bool certified = false;  // feasible && a5_ok: the theorem covers the simulated loop
  std::string reason;      // why not certified (empty when certified)
  std::optional<double> eps_star, eps_star_admissible;
  double D_M = NAN;
  double phi1_max = NAN;       // max_i δ_i D_iM - 1/e (growth rate for the corollaries)
  double delay_product = NAN;  // max_i growth_i D_iM: the condition is <= 1/e
  std::vector<double> delta, omega, refined, finite_time;  // per channel (empty: none)
  // Whether the point can be simulated, and the loop.
  std::optional<LoopSpec> loop;
  std::string sim_reason;  // why not simulated
};

// The analytic part of point `spec` (the campaign with the point's values set). Never throws for
// a broken assumption: that is a figure of the point (assumptions_ok = false, reason).
PointAnalysis analyse_point(const CampaignSpec& spec);

struct MapRow {
  std::int64_t point = 0;
  int ix = 0, iy = 0;
  double x = NAN, y = NAN;
  PointAnalysis a;
  std::int64_t cases = 0, outside_assumptions = 0, outside_sigma0 = 0;
  std::int64_t converged = 0, diverged = 0, left_box = 0, undecided = 0, box_exits = 0;
  double tail_max = NAN;        // worst last-window max |ϑ̃_i| over the cases
  double tail_ratio_max = NAN;  // worst m2/m1
  double peak_max = NAN;
  // max_i refined UB_i / tail_max, where certified, simulated and every case's tail settled
  // (MapCaseResult::settled): a tail still decaying is a transient, not the asymptotic amplitude.
  double conservatism = NAN;
  // Step halving (continuous loops): the case with the worst tail rerun at dt/2. -1: not run
  // (sampled-data loops are exact between samples; nothing simulated).
  std::int64_t halving_case = -1;
  double tail_dt2 = NAN;       // that case's tail figure at dt/2
  double halving_error = NAN;  // |tail(dt) - tail(dt/2)|: the numerical error of tail_max
  int halving_same = -1;       // 1: the same outcome at dt/2, 0: it changed
  // Worst-case search (`--search`, search/falsify.h) at a certified point: CMA-ES over the
  // assumed set on the tail and asymptotic objectives. NaN / -1: not searched (search_note).
  std::int64_t search_simulations = 0;
  double search_tail = NAN;        // max found of max_{t >= T_i} |ϑ̃_i| / (Ω_i + ΔΩ_i)
  double search_asymptotic = NAN;  // max found of A_i / refined UB_i
  int search_violation = -1;       // 1: a searched case violated a bound or diverged
  std::string search_note;         // why not searched, where it was asked for
  bool convergent() const {
    return cases > outside_assumptions && converged == cases - outside_assumptions;
  }
};

// Folds the case results (in case-id order; nullopt = outside the assumed set) into the row.
void fold_cases(MapRow& row, const std::vector<std::optional<MapCaseResult>>& cases);

}  // namespace esv::map
