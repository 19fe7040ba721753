// ΔD(t): the time-varying part of the output delay, |ΔD(t)| <= ρ = μ ε (eq1, eq21a).
// A DelayProfile is a small value: evaluating it at any t costs O(1) and needs no storage that
// grows with t, so a 10^6 s horizon costs what a 10^3 s one does.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/campaign_spec.h"

namespace esv {

// The slowest period of ΔD (s): 2π/ν for sine and square, twice the longest dwell for a
// switching profile (a level held for max_dwell and back), 0 for none and constant (nothing
// oscillates). Sets the length of the asymptotic amplitude's window (judge/asymptotic_amplitude.h).
double slowest_period(const DelayProfileSpec& spec);

// The jumps of ΔD over [0, horizon] (an upper estimate): two per period of a square wave, one per
// switching cell (min_dwell 0: cells of about `step`), one per break and period of a piecewise
// profile; 0 for the continuous kinds. The simulator splits a step at every jump, so the work
// limits count them as steps (mc/work_limits.h).
double delay_jumps(const DelayProfileSpec& spec, double horizon, double step);

// The key (without the "simulation.delay." prefix) whose value sets how often ΔD jumps.
const char* delay_rate_key(const DelayProfileSpec& spec);

// The most turns (ν t / 2π, t / period) ΔD may take over the horizon: below 2^40 a double still
// holds the phase to 2^-12 of a turn; beyond it ν t loses its fraction, ΔD(t) becomes noise, and
// at ν t = inf NaN.
inline constexpr double kMaxDelayTurns = 0x1p40;

// Throws InputError(file, prefix + key, ...) when ΔD over [0, horizon] turns more than
// kMaxDelayTurns (ν, a multisine frequency or phase, a period or a dwell), whatever the work
// limits say: such a ΔD cannot be evaluated, only approximated by noise.
void check_delay_resolution(const DelayProfileSpec& spec, double horizon, const std::string& file,
                            const std::string& prefix);

class DelayProfile {
 public:
  DelayProfile() = default;  // kind None: ΔD = 0
  // rho = μ ε. step: the simulation step, the shortest dwell of a switching profile whose
  // min_dwell is 0. Throws InputError(file, "simulation.delay.<key>", ...) on a bad spec.
  DelayProfile(const DelayProfileSpec& spec, double rho, double step, const std::string& file = "");

  // ΔD(t). Non-const only for the switching cache (a few cells remembered); copy the profile to
  // give each reader its own cache. Deterministic: the value never depends on the call order.
  double operator()(double t) {
    switch (kind_) {
      case DelayProfileKind::None:
        return 0.0;
      case DelayProfileKind::Constant:
        return level_;
      case DelayProfileKind::Sine:
        return sine(t);
      case DelayProfileKind::Square:
        return square(t);
      case DelayProfileKind::Switching:
        return switching(t);
      case DelayProfileKind::MultiSine:
        return multisine(t);
      case DelayProfileKind::Pieces:
        return pieces(t);
    }
    return 0.0;
  }

  DelayProfileKind kind() const { return kind_; }
  // The first time > s at which ΔD jumps (square, switching); +inf for the continuous kinds.
  // Lets the simulator split its steps there instead of integrating across a jump.
  // Non-const for the switching cache, as operator().
  double next_jump_after(double s);
  // The value on the piece (jump, next) that follows a jump from `before` (next: the jump after
  // it, +inf when none): a square wave flips its sign (exactly: its values are ±level, and
  // next_jump_after takes its half periods one by one); any other kind is evaluated inside the
  // piece.
  double value_after_jump(double jump, double next, double before) {
    if (kind_ == DelayProfileKind::Square) return -before;
    return (*this)(next < kNoJump ? 0.5 * (jump + next) : jump + 1.0);
  }
  static constexpr double kNoJump = __builtin_inf();  // next_jump_after when none follows
  double bound() const { return bound_; }             // sup |ΔD| this profile can reach (<= ρ)
  // Sine profile ρA sin(2π(ν_turns t + φ_turns)): lets a caller on a uniform grid step it by
  // rotation instead of evaluating a sine per call.
  double level() const { return level_; }
  double nu_turns() const { return nu_turns_; }
  double phi_turns() const { return phi_turns_; }
  // Multisine Σ_k ρ A c_k sin(2π(ν_k t / 2π + φ_k / 2π)): its terms, for the same use.
  std::size_t terms() const { return coef_.size(); }
  double term_coefficient(std::size_t k) const { return coef_[k]; }
  double term_nu_turns(std::size_t k) const { return nu_k_[k]; }
  double term_phi_turns(std::size_t k) const { return phi_k_[k]; }

 private:
  double sine(double t) const;
  double square(double t) const;
  double switching(double t);
  double multisine(double t) const;
  double pieces(double t) const;
  // Cell c of the switching profile: one switch at c·L + offset, then level `after`.
  struct Cell {
    std::int64_t index;
    double switch_time;
    double after;
  };
  Cell cell(std::int64_t c) const;
  const Cell& cached_cell(std::int64_t c);

  DelayProfileKind kind_ = DelayProfileKind::None;
  double level_ = 0.0;  // ρ·A (constant, sine and square amplitude; switching: max level)
  double bound_ = 0.0;
  double nu_turns_ = 0.0;   // ν / 2π: sine/square in turns
  double phi_turns_ = 0.0;  // φ / 2π
  bool extremes_ = false;
  double cell_length_ = 1.0;  // L = (min_dwell + max_dwell) / 2
  double inv_cell_length_ = 1.0;
  double offset_range_ = 0.0;  // switch offset within a cell: [0, (max_dwell - min_dwell)/2]
  std::uint64_t seed_ = 0;
  // Fixed capacity, so that DelayProfile stays trivially destructible: the SIMD kernels'
  // objects then share no out-of-line helper with the rest (tests/kernel_objects.sh).
  template <std::size_t Capacity>
  struct Terms {
    static constexpr std::size_t kCapacity = Capacity;
    std::array<double, kCapacity> v{};
    std::size_t n = 0;
    void push_back(double x) { v[n++] = x; }
    std::size_t size() const { return n; }
    double operator[](std::size_t k) const { return v[k]; }
    const double* begin() const { return v.data(); }
    const double* end() const { return v.data() + n; }
  };
  // multisine: ρ A c_k, ν_k / 2π, φ_k / 2π; pieces: 1 / period, breaks, ρ A levels_k.
  // Pieces hold up to 64: the computed worst ΔD (search/worst_delay.h) is ρ·sign(G) on 64 bins
  // of the period, one piece per run of equal signs.
  Terms<16> coef_, nu_k_, phi_k_;
  double inv_period_ = 0.0;
  Terms<64> breaks_, piece_level_;

 public:
  static constexpr std::size_t kMaxTerms = 16;   // sines
  static constexpr std::size_t kMaxPieces = 64;  // pieces

 private:
  Cell cells_[4] = {{INT64_MIN, 0.0, 0.0},  // cell c in slot c mod 4 (cached_cell)
                    {INT64_MIN, 0.0, 0.0},
                    {INT64_MIN, 0.0, 0.0},
                    {INT64_MIN, 0.0, 0.0}};
};

}  // namespace esv
