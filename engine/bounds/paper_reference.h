// The numbers printed in the paper's Tables 1-6, (eq16a), (eq16) and Example 4.3's text, exactly
// as printed, with what each one is (quantity) and which campaign row it belongs to. The
// reproduction (reproduction.h) recomputes each and compares.
#pragma once

#include <string>
#include <vector>

namespace esv {

enum class Quantity {
  Input,         // a parameter the row states (σ0, σ, μ, κ, D): used as printed, not computed
  Delta,         // δ_i (index) — the tables print one value for δ_1 = δ_2
  EpsilonStar,   // ε*
  OmegaStar,     // ω* = 2π/ε*
  RefinedBound,  // B̄_i / UB (index) at the row's ε (Remark 3)
  BoundNorm,     // UB = |B̄| (Table 5)
  ThetaBound,    // B_i = Σ_j |b_ji| B̄_j (index; eq16, Example 4.3 text)
  ThetaSigma0,   // σ0_i with Σ_i |b_ji| σ0_i = σ̄0_j (index; eq16a)
  NoGuarantee,   // a "-" entry: the conditions are infeasible
  OtherWork      // a row quoted from another paper ([zfo21cdc], [zfo22tac]): not computable here
};

struct PrintedValue {
  std::string table;    // "Table 1", "eq16", ...
  std::string example;  // campaign row name (paper_examples.h), "" for OtherWork
  std::string label;    // column as printed, e.g. "epsilon*", "B1"
  Quantity quantity;
  int index = 0;        // channel i (0-based) where it applies
  std::string printed;  // as printed: "0.74", "2.7e-4", "-"
  std::string note;     // context from the paper's text (not a cause)
};

const std::vector<PrintedValue>& paper_reference();

}  // namespace esv
