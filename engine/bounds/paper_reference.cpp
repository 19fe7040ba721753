#include "bounds/paper_reference.h"

namespace esv {

namespace {
using Q = Quantity;
}

const std::vector<PrintedValue>& paper_reference() {
  static const std::vector<PrintedValue> values = {
      // Table 1: Example 3.1
      {"Table 1", "ex3_1_corollary2", "sigma0", Q::Input, 0, "0.5", ""},
      {"Table 1", "ex3_1_corollary2", "sigma", Q::Input, 0, "1", ""},
      {"Table 1", "ex3_1_corollary2", "mu", Q::Input, 0, "0.01", ""},
      {"Table 1", "ex3_1_corollary2", "delta", Q::Delta, 0, "0.003", ""},
      {"Table 1", "ex3_1_corollary2", "kappa", Q::Input, 0, "1", "h in [2 - 1, 2 + 1]"},
      {"Table 1", "ex3_1_corollary2", "epsilon*", Q::EpsilonStar, 0, "0.74", ""},
      {"Table 1", "ex3_1_corollary2", "omega*", Q::OmegaStar, 0, "8.49", ""},
      {"Table 1", "ex3_1_corollary2", "UB", Q::RefinedBound, 0, "0.115", "Figure 1 uses epsilon = 0.74"},
      {"Table 1", "ex3_1_theorem1", "sigma0", Q::Input, 0, "0.5", ""},
      {"Table 1", "ex3_1_theorem1", "sigma", Q::Input, 0, "1", ""},
      {"Table 1", "ex3_1_theorem1", "mu", Q::Input, 0, "0.01", ""},
      {"Table 1", "ex3_1_theorem1", "delta", Q::Delta, 0, "0.006", ""},
      {"Table 1", "ex3_1_theorem1", "kappa", Q::Input, 0, "0.47", ""},
      {"Table 1", "ex3_1_theorem1", "epsilon*", Q::EpsilonStar, 0, "0.1", ""},
      {"Table 1", "ex3_1_theorem1", "omega*", Q::OmegaStar, 0, "62.83", ""},
      {"Table 1", "ex3_1_theorem1", "UB", Q::RefinedBound, 0, "0.358", ""},
      // Table 2: Example 3.2
      {"Table 2", "ex3_2_theorem1", "mu", Q::Input, 0, "0.005", ""},
      {"Table 2", "ex3_2_theorem1", "epsilon*", Q::EpsilonStar, 0, "0.30", ""},
      {"Table 2", "ex3_2_theorem1", "omega*", Q::OmegaStar, 0, "20.94", ""},
      {"Table 2", "ex3_2_theorem1", "delta1", Q::Delta, 0, "0.006", ""},
      {"Table 2", "ex3_2_theorem1", "delta2", Q::Delta, 1, "0.006", ""},
      {"Table 2", "ex3_2_theorem1", "B1", Q::RefinedBound, 0, "0.124", "at epsilon = 1/4"},
      {"Table 2", "ex3_2_theorem1", "B2", Q::RefinedBound, 1, "0.124", "at epsilon = 1/4"},
      // Table 3: Example 3.3
      {"Table 3", "ex3_3_known", "mu", Q::Input, 0, "0.003", ""},
      {"Table 3", "ex3_3_known", "epsilon*", Q::EpsilonStar, 0, "0.49", ""},
      {"Table 3", "ex3_3_known", "omega*", Q::OmegaStar, 0, "12.82", ""},
      {"Table 3", "ex3_3_known", "delta1", Q::Delta, 0, "0.001", ""},
      {"Table 3", "ex3_3_known", "delta2", Q::Delta, 1, "0.001", ""},
      {"Table 3", "ex3_3_known", "B1", Q::RefinedBound, 0, "0.023", "at epsilon = 1/4"},
      {"Table 3", "ex3_3_known", "B2", Q::RefinedBound, 1, "0.16", "at epsilon = 1/4"},
      {"Table 3", "ex3_3_uncertain", "mu", Q::Input, 0, "0.001", ""},
      {"Table 3", "ex3_3_uncertain", "epsilon*", Q::EpsilonStar, 0, "0.016", "the text quotes the UB at epsilon = 1/8 (< epsilon*)"},
      {"Table 3", "ex3_3_uncertain", "omega*", Q::OmegaStar, 0, "392.70", ""},
      {"Table 3", "ex3_3_uncertain", "delta1", Q::Delta, 0, "0.001", ""},
      {"Table 3", "ex3_3_uncertain", "delta2", Q::Delta, 1, "0.001", ""},
      {"Table 3", "ex3_3_uncertain", "B1", Q::RefinedBound, 0, "0.019", "at epsilon = 1/8"},
      {"Table 3", "ex3_3_uncertain", "B2", Q::RefinedBound, 1, "0.13", "at epsilon = 1/8"},
      // eq16a, eq16: Example 3.3 in θ-coordinates
      {"eq16a", "ex3_3_known", "sigma01", Q::ThetaSigma0, 0, "0.3633", ""},
      {"eq16a", "ex3_3_known", "sigma02", Q::ThetaSigma0, 1, "0.3633", ""},
      {"eq16", "ex3_3_known", "B1", Q::ThetaBound, 0, "0.1482", "= 0.5257*0.023 + 0.8507*0.16"},
      {"eq16", "ex3_3_known", "B2", Q::ThetaBound, 1, "0.1037", "= 0.8507*0.023 + 0.5257*0.16"},
      // Table 4: Example 4.1
      {"Table 4", "ex4_1_113_corollary3", "delta", Q::Delta, 0, "0.026", ""},
      {"Table 4", "ex4_1_113_corollary3", "D", Q::Input, 0, "1.0", ""},
      {"Table 4", "ex4_1_113_corollary3", "epsilon*", Q::EpsilonStar, 0, "0.071", ""},
      {"Table 4", "ex4_1_113_corollary3", "omega*", Q::OmegaStar, 0, "88.49", ""},
      {"Table 4", "ex4_1_113_corollary3", "UB", Q::RefinedBound, 0, "2.7e-4", ""},
      {"Table 4", "ex4_1_113_theorem2", "delta", Q::Delta, 0, "0.026", ""},
      {"Table 4", "ex4_1_113_theorem2", "D", Q::Input, 0, "1.0", ""},
      {"Table 4", "ex4_1_113_theorem2", "epsilon*", Q::EpsilonStar, 0, "0.071", ""},
      {"Table 4", "ex4_1_113_theorem2", "omega*", Q::OmegaStar, 0, "88.49", ""},
      {"Table 4", "ex4_1_113_theorem2", "UB", Q::RefinedBound, 0, "2.7e-4", ""},
      {"Table 4", "", "[zfo21cdc] with (113): delta/D/epsilon*/omega*/UB", Q::OtherWork, 0, "0.02/0.01/0.045/139.63/0.04", ""},
      {"Table 4", "ex4_1_114_corollary3", "delta", Q::Delta, 0, "0.0247", ""},
      {"Table 4", "ex4_1_114_corollary3", "D", Q::Input, 0, "1.0", ""},
      {"Table 4", "ex4_1_114_corollary3", "epsilon*", Q::EpsilonStar, 0, "0.065", ""},
      {"Table 4", "ex4_1_114_corollary3", "omega*", Q::OmegaStar, 0, "96.66", ""},
      {"Table 4", "ex4_1_114_corollary3", "UB", Q::RefinedBound, 0, "2.0e-3", ""},
      {"Table 4", "ex4_1_114_theorem2", "delta", Q::Delta, 0, "0.026", ""},
      {"Table 4", "ex4_1_114_theorem2", "D", Q::Input, 0, "0.5", ""},
      {"Table 4", "ex4_1_114_theorem2", "epsilon*", Q::EpsilonStar, 0, "0.052", ""},
      {"Table 4", "ex4_1_114_theorem2", "omega*", Q::OmegaStar, 0, "120.83", ""},
      {"Table 4", "ex4_1_114_theorem2", "UB", Q::RefinedBound, 0, "1.9e-3", ""},
      {"Table 4", "", "[zfo21cdc] with (114): delta/D/epsilon*/omega*/UB", Q::OtherWork, 0, "0.02/0.01/0.036/174.53/0.22", ""},
      {"Table 4", "ex4_1_115_corollary3", "delta", Q::Delta, 0, "0.013", ""},
      {"Table 4", "ex4_1_115_corollary3", "D", Q::Input, 0, "1.0", ""},
      {"Table 4", "ex4_1_115_corollary3", "epsilon*", Q::EpsilonStar, 0, "0.035", ""},
      {"Table 4", "ex4_1_115_corollary3", "omega*", Q::OmegaStar, 0, "179.52", ""},
      {"Table 4", "ex4_1_115_corollary3", "UB", Q::RefinedBound, 0, "1.1e-2", ""},
      {"Table 4", "ex4_1_115_theorem2", "delta/D/epsilon*/omega*/UB", Q::NoGuarantee, 0, "-", ""},
      {"Table 4", "", "[zfo21cdc] with (115)", Q::OtherWork, 0, "-", ""},
      // Table 5: Example 4.2
      {"Table 5", "ex4_2_theorem2", "delta", Q::Delta, 0, "0.02", ""},
      {"Table 5", "ex4_2_theorem2", "D", Q::Input, 0, "2", ""},
      {"Table 5", "ex4_2_theorem2", "epsilon*", Q::EpsilonStar, 0, "0.1", ""},
      {"Table 5", "ex4_2_theorem2", "omega*", Q::OmegaStar, 0, "62.83", ""},
      {"Table 5", "ex4_2_theorem2", "UB = |B|", Q::BoundNorm, 0, "1.6e-3", ""},
      {"Table 5", "", "[zfo22tac]: delta/D/epsilon*/omega*/UB", Q::OtherWork, 0, "0.01/0.01/0.09/69.81/0.18", ""},
      // Table 6: Example 4.3
      {"Table 6", "ex4_3_known", "epsilon*", Q::EpsilonStar, 0, "0.79", ""},
      {"Table 6", "ex4_3_known", "omega*", Q::OmegaStar, 0, "7.95", ""},
      {"Table 6", "ex4_3_known", "delta1", Q::Delta, 0, "0.031", ""},
      {"Table 6", "ex4_3_known", "delta2", Q::Delta, 1, "0.031", ""},
      {"Table 6", "ex4_3_known", "B1", Q::RefinedBound, 0, "4.1e-3", "at epsilon = 1/2"},
      {"Table 6", "ex4_3_known", "B2", Q::RefinedBound, 1, "2.8e-2", "at epsilon = 1/2"},
      {"Table 6", "ex4_3_uncertain", "epsilon*", Q::EpsilonStar, 0, "0.36", ""},
      {"Table 6", "ex4_3_uncertain", "omega*", Q::OmegaStar, 0, "17.45", ""},
      {"Table 6", "ex4_3_uncertain", "delta1", Q::Delta, 0, "0.031", ""},
      {"Table 6", "ex4_3_uncertain", "delta2", Q::Delta, 1, "0.031", ""},
      {"Table 6", "ex4_3_uncertain", "B1", Q::RefinedBound, 0, "5.0e-3", "at epsilon = 1/4"},
      {"Table 6", "ex4_3_uncertain", "B2", Q::RefinedBound, 1, "3.4e-2", "at epsilon = 1/4"},
      // Example 4.3's text after Table 6 (known H)
      {"Ex 4.3 text", "ex4_3_known", "B1", Q::ThetaBound, 0, "2.6e-2", "= 0.5257*4.1e-3 + 0.8507*2.8e-2"},
      {"Ex 4.3 text", "ex4_3_known", "B2", Q::ThetaBound, 1, "1.82e-2", "= 0.8507*4.1e-3 + 0.5257*2.8e-2"},
  };
  return values;
}

}  // namespace esv
