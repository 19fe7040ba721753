// The dimension of the scalar simulator loops (ContinuousLoop<N>, SampledLoop<N>,
// HistoryBuffer<N>). N = 1..kMaxSimDimension: fixed, so arrays and loop bounds are compile-time
// constants (fastest). N = kDynamicDim: the same code with n from the LoopSpec at run time and
// arrays of capacity kMaxDynamicDim, for n > kMaxSimDimension (simulate.h dispatches;
// simulate_dynamic forces it).
#pragma once

#include <Eigen/Core>

namespace esv {

inline constexpr int kDynamicDim = Eigen::Dynamic;
inline constexpr int kMaxDynamicDim = 32;

// Array capacity of a loop of dimension N.
template <int N>
inline constexpr int kSimCapacity = N == kDynamicDim ? kMaxDynamicDim : N;

}  // namespace esv
