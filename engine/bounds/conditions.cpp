#include "bounds/conditions.h"

#include "bounds/corollary2.h"
#include "bounds/corollary3.h"
#include "bounds/theorem1.h"
#include "bounds/theorem2.h"

namespace esv {

ConditionValues evaluate_conditions(const FormulaInputs& in, double epsilon,
                                    const Eigen::VectorXd& sigma0, const Eigen::VectorXd& sigma) {
  switch (in.theorem) {
    case Theorem::Theorem1:
      return theorem1_conditions(in, epsilon, sigma0, sigma);
    case Theorem::Theorem2:
      return theorem2_conditions(in, epsilon, sigma0, sigma);
    case Theorem::Corollary2:
      return corollary2_conditions(in, epsilon, sigma0, sigma);
    case Theorem::Corollary3:
      return corollary3_conditions(in, epsilon, sigma0, sigma);
  }
  return theorem1_conditions(in, epsilon, sigma0, sigma);
}

}  // namespace esv
