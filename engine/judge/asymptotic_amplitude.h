// The asymptotic amplitude A_i = lim sup |ϑ̃_i(t)| of one case, estimated from a finite horizon
// with its own convergence test (docs/theory.md §7): a number only when
// the horizon shows it, `unconverged` otherwise, never a guess.
//
// It reads the DecayFit observer's window maxima (judge/checks.h: max |ϑ̃_i| over windows of w s
// from D_M on), which the scalar and the batched kernels fill bitwise alike, so both paths give
// the same A_i without a second lane-wide accumulator.
//
//   window      the last J DecayFit windows, J = ceil(L_i / w) + 1, so that its J - 1 complete
//               windows alone span L_i = max(1/δ_i, periods · P) s, P = the slowest period of
//               the forcing (ε for the dither, whose channels all have periods ε/j, and ΔD's own,
//               core/delay_profile.h slowest_period). Why: a window at least `periods` whole
//               periods long holds a full period of every periodic part of the response, so its
//               maximum is the signal's; and over 1/δ_i a leftover transient at rate δ_i falls by
//               e, so the comparison with the previous window cannot miss one.
//   A_i         max |ϑ̃_i| over that window;
//   converged   iff (a) the window and the J windows before it (the previous window) lie in the
//               tail t >= T_i, (b) the transient bound |ϑ̃_i(T_i)| e^(-δ_i (t_A - T_i)) at the
//               window's start t_A is below transient_fraction · A_i, with |ϑ̃_i(T_i)| bounded
//               by the tail maximum (max over t >= T_i, an upper bound, so the test is
//               conservative), and (c) the previous window's maximum is within
//               agreement · A_i of A_i (5%: it may still hold up to e · 1% of transient, and a
//               sampled maximum of a quasi-periodic signal moves a little between windows).
#pragma once

#include <cmath>
#include <span>
#include <string>

namespace esv {

struct AmplitudeSettings {
  double transient_fraction = 0.01;  // (b)
  double agreement = 0.05;           // (c), relative to A_i
  double periods = 4.0;              // the window holds at least this many slowest periods
};

enum class AmplitudeStatus { None, Converged, Short, Transient, Drift };
// none, converged, unconverged-short, unconverged-transient, unconverged-drift
const char* to_string(AmplitudeStatus s);
bool parse_amplitude_status(const std::string& s, AmplitudeStatus& out);

struct AmplitudeEstimate {
  AmplitudeStatus status = AmplitudeStatus::None;
  double value = NAN;       // A_i when converged, else NaN
  double window_max = NAN;  // max over the last window whatever the status (diagnostic)
  double previous_max = NAN;
  double window_start = NAN, window_length = NAN;
  double transient = NAN;  // the transient bound at window_start
};

// maxima[k]: max |ϑ̃_i| on [t_start + k w, t_start + (k+1) w) (the last may be partial).
// tail_start T_i, tail_max = max |ϑ̃_i| over t >= T_i (NaN: no tail), delta δ_i > 0,
// slowest_period P >= 0 (s).
AmplitudeEstimate estimate_asymptotic_amplitude(std::span<const double> maxima, double t_start,
                                                double window, double tail_start, double tail_max,
                                                double delta, double slowest_period,
                                                const AmplitudeSettings& settings = {});

}  // namespace esv
