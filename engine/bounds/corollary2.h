// Corollary 2 (continuous sine-dither ES, 1-D, h_m <= |h| <= h_M): eq76, eq109, eq81.
#pragma once

#include "bounds/formula_inputs.h"

namespace esv {

ConditionValues corollary2_conditions(const FormulaInputs& in, double epsilon,
                                      const Eigen::VectorXd& sigma0, const Eigen::VectorXd& sigma);

}  // namespace esv
