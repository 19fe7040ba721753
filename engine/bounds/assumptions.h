// The hypotheses of Theorems 1/2 and Corollaries 2/3 that a campaign file must meet (A1, A4, A5,
// the gain, amplitude, box and delay conditions). Structural checks (types, unknown keys,
// dimensions, NaN) are the parser's (io/campaign_file); these are the mathematical ones.
// A broken one throws InputError(spec.source_file, "<section>.<key>", reason).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "bounds/formula_inputs.h"
#include "core/campaign_spec.h"
#include "core/diagonalisation.h"

namespace esv {

struct CheckedInputs {
  FormulaInputs formula;
  Diagonalisation diag;           // U, h̄ (identity and h for the corollaries)
  std::vector<int> multipliers;   // A1: smallest m_i with m_i D̄_j = m_j D̄_i
  bool needs_admissible_epsilon;  // A5 / eq85 restricts ε (false: any ε > 0, see epsilon_rule)
  std::string epsilon_rule;       // human-readable statement of the ε restriction
  std::vector<std::string> warnings;
  std::string pairing_warning;  // non-empty: a diagonal H̄ whose channels are not θ's coordinates
};

CheckedInputs check_assumptions(const CampaignSpec& spec, FormulaVariant variant);

// A1 (eq61a / eq101): smallest m ∈ N^n, m_i <= max_multiplier, with m_i D̄_1 = m_1 D̄_i to
// relative tolerance tol. None if no such m exists.
std::optional<std::vector<int>> commensurable_multipliers(const Eigen::VectorXd& nominal_delay,
                                                          double tol, int max_multiplier);

// eq34 / eq85: ε = D̄_j / (q m_j), the same for every j under A1.
double epsilon_from_q(const Eigen::VectorXd& nominal_delay, const std::vector<int>& m, int q);

// The q with ε = D̄_1/(q m_1) to relative tolerance tol, if ε is admissible.
std::optional<long long> admissible_q(const Eigen::VectorXd& nominal_delay,
                                      const std::vector<int>& m, double epsilon, double tol);

// Largest admissible ε <= eps (None if eps <= 0).
std::optional<double> largest_admissible_epsilon(const Eigen::VectorXd& nominal_delay,
                                                 const std::vector<int>& m, double eps);

}  // namespace esv
