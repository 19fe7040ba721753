// What the simulator hands its observers at every step, and what it returns.
#pragma once

#include <cstdint>
#include <span>

namespace esv {

// One step of a simulated loop. Spans point into the simulator's state: valid during the call.
struct StepView {
  double t;                              // time
  std::span<const double> theta_hat;     // θ̂(t)
  std::span<const double> theta_err;     // θ̃(t) = θ̂(t) - θ*
  std::span<const double> vartheta_err;  // ϑ̃(t) = U θ̃(t) (eq32a); |ϑ̃| = |θ̃|
  // Plant output. Continuous: y(t) = Q(θ(t - D - ΔD(t))), computed only when some observer
  // declares `static constexpr bool needs_output = true` (else NaN). Sampled: y(s_p).
  double y;
};

enum class SimStatus { Completed, Diverged };
inline const char* to_string(SimStatus s) {
  return s == SimStatus::Completed ? "completed" : "diverged";
}

struct SimResult {
  SimStatus status = SimStatus::Completed;
  double time = 0.0;            // last time reached (diverged: when the state left the bounds)
  std::int64_t steps = 0;       // integration steps (continuous) or sample events (sampled)
  std::size_t state_bytes = 0;  // memory of the loop's state (history ring, pending updates)
};

// Observers are any callables taking a StepView (no base class: the loop inlines them).
template <class Obs>
constexpr bool needs_output() {
  if constexpr (requires { Obs::needs_output; }) {
    return Obs::needs_output;
  } else {
    return false;
  }
}
// The same, asked of an observer that knows it only at run time (StepSink, sim/simulate.h).
template <class Obs>
bool wants_output(const Obs& obs) {
  if constexpr (requires { obs.wants_output(); }) {
    return obs.wants_output();
  } else {
    return needs_output<Obs>();
  }
}

}  // namespace esv
