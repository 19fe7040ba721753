// Corollary 3 (sampled-data square-dither ES, 1-D, h_m <= |h| <= h_M).
#pragma once

#include "bounds/formula_inputs.h"

namespace esv {

ConditionValues corollary3_conditions(const FormulaInputs& in, double epsilon,
                                      const Eigen::VectorXd& sigma0, const Eigen::VectorXd& sigma);

}  // namespace esv
