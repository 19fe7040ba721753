// Theorem 1 (continuous sine-dither ES, n-D, distinct input delays): eq38, eq24a, eq24b, eq74.
#pragma once

#include "bounds/formula_inputs.h"

namespace esv {

ConditionValues theorem1_conditions(const FormulaInputs& in, double epsilon,
                                    const Eigen::VectorXd& sigma0, const Eigen::VectorXd& sigma);

}  // namespace esv
