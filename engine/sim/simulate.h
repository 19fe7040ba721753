// simulate(loop, case, observers...): runs one case of the ES loop and streams every step to the
// observers (callables taking a StepView; see step_view.h), storing no trajectory. Which loop:
// loop.kind (make_loop_spec picks it from guarantee.theorem and algorithm.dither). The state is
// templated on n, so the hot loop has fixed-size arrays and no heap traffic; n > kMaxSimDimension
// runs the same template with N = kDynamicDim (sim/sim_dimension.h), n <= 32.
// The loops are compiled once, in sim/simulate_continuous.cpp and sim/simulate_sampled.cpp: the
// observers reach them as one StepSink, one virtual call per step (~1% of a scalar step), instead
// of every caller compiling 2 loops x 9 dimensions for its own observer types (that was a fifth
// of a fresh build).
#pragma once

#include <tuple>
#include <type_traits>

#include "sim/loop_spec.h"
#include "sim/sim_dimension.h"
#include "sim/step_view.h"

namespace esv {

inline constexpr int kMaxSimDimension = 8;

// The observers of one run, as the loops see them.
class StepSink {
 public:
  virtual void operator()(const StepView& step) = 0;
  // Whether some observer reads StepView::y (else the continuous loop leaves it NaN).
  virtual bool wants_output() const = 0;

 protected:
  ~StepSink() = default;
};

// sink == nullptr: no observer (the loop then skips building StepViews: what timings run).
SimResult simulate_with(const LoopSpec& loop, const Case& c, StepSink* sink);
// The run-time-n variant at any n <= kMaxDynamicDim (what n > kMaxSimDimension gets): for tests
// that compare it with the fixed-size loops, and for timing it.
SimResult simulate_dynamic_with(const LoopSpec& loop, const Case& c, StepSink* sink);

namespace detail {
template <class... Obs>
class ObserverPack final : public StepSink {
 public:
  explicit ObserverPack(Obs&... obs) : obs_(obs...) {}
  void operator()(const StepView& step) override {
    std::apply([&step](auto&... o) { (o(step), ...); }, obs_);
  }
  bool wants_output() const override { return (needs_output<std::remove_cv_t<Obs>>() || ...); }

 private:
  std::tuple<Obs&...> obs_;
};
}  // namespace detail

namespace detail {
// Runs `run` (simulate_with or simulate_dynamic_with) with the observers packed as one StepSink.
template <class... Obs>
SimResult with_observers(SimResult (*run)(const LoopSpec&, const Case&, StepSink*),
                         const LoopSpec& loop, const Case& c, Obs&... obs) {
  if constexpr (sizeof...(Obs) == 0) {
    return run(loop, c, nullptr);
  } else {
    ObserverPack<Obs...> pack(obs...);
    return run(loop, c, &pack);
  }
}
}  // namespace detail

template <class... Obs>
SimResult simulate(const LoopSpec& loop, const Case& c, Obs&&... obs) {
  return detail::with_observers(simulate_with, loop, c, obs...);
}

template <class... Obs>
SimResult simulate_dynamic(const LoopSpec& loop, const Case& c, Obs&&... obs) {
  return detail::with_observers(simulate_dynamic_with, loop, c, obs...);
}

}  // namespace esv
