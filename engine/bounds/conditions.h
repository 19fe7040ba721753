// One entry point over the four results: evaluates the conditions of in.theorem at ε.
#pragma once

#include "bounds/formula_inputs.h"

namespace esv {

ConditionValues evaluate_conditions(const FormulaInputs& in, double epsilon,
                                    const Eigen::VectorXd& sigma0, const Eigen::VectorXd& sigma);

}  // namespace esv
