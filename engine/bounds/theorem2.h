// Theorem 2 (sampled-data square-dither ES, n-D, distinct input delays): eq108, eq74a.
#pragma once

#include "bounds/formula_inputs.h"

namespace esv {

ConditionValues theorem2_conditions(const FormulaInputs& in, double epsilon,
                                    const Eigen::VectorXd& sigma0, const Eigen::VectorXd& sigma);

}  // namespace esv
