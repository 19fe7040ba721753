// CampaignSpec: one study, as read from a campaign file (version 1). Plain data, validated by
// io/campaign_file.cpp; everything downstream (bounds, simulation, sampling) reads only this.
// Notation follows docs/theory.md; units are seconds for times, the map's units else.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace esv {

enum class Theorem { Theorem1, Corollary2, Theorem2, Corollary3 };
enum class Dither { Sine, Square };
// `printed`: X = ||σ̄|| in Δ̄2/Δ̃2 as the statement prints it (reproduces the tables);
// `proof`: X = ||a||, what the proof's bound on Y_2i gives (docs/theory.md §2, default).
enum class FormulaVariant { Proof, Printed };
enum class Extremum { Minimum, Maximum };
// How channels are ordered when plant.U is not given (core/diagonalisation.h states the rules):
// `aligned` keeps what the user wrote (channel i is the eigenvector most aligned with θ_i; U = I
// for a diagonal H̄); `ascending` / `descending` sort the channels by h̄_i.
enum class ChannelOrder { Aligned, Ascending, Descending };

// True for the sampled-data results (Section 4).
inline bool is_sampled(Theorem t) { return t == Theorem::Theorem2 || t == Theorem::Corollary3; }
inline bool is_one_dimensional(Theorem t) {
  return t == Theorem::Corollary2 || t == Theorem::Corollary3;
}

// [plant]: what is assumed about the map and the delays (A1-A4).
struct PlantBounds {
  int n = 0;                 // dimension
  Eigen::VectorXd theta_lo;  // A2: θ*_i ∈ [theta_lo_i, theta_hi_i]
  Eigen::VectorXd theta_hi;
  double Q_M = 0.0;       // A3: |Q*| <= Q_M
  Eigen::MatrixXd H_bar;  // A4: known nominal Hessian (n x n, definite). 1-D: [[±h]]
  double kappa = 0.0;     // A4: ||ΔH||_2 <= κ (Theorems 1, 2)
  // Corollaries 2/3 (1-D): h_m <= |h| <= h_M; sign from `extremum`. Unused by the theorems.
  double h_m = 0.0;
  double h_M = 0.0;
  Extremum extremum = Extremum::Minimum;
  // Continuous (Section 3): output delay D + ΔD(t), |ΔD| <= ρ = μ ε, and input delays D_i^in.
  // Sampled (Section 4): input_delays are the D_i; output_delay is 0 and mu is 0.
  double output_delay = 0.0;     // D
  Eigen::VectorXd input_delays;  // D_i^in (continuous) or D_i (sampled)
  double mu = 0.0;               // ρ = μ ε (eq21a)
  // Channels (docs/theory.md §1): channel i is row i of U (ϑ = U θ, eq32a), owns k_i, a_i, D_i^in,
  // σ̄0_i, σ̄_i and ω_i. U as the user states it (rows = channels), or the channel_order rule.
  std::optional<Eigen::MatrixXd> U;
  ChannelOrder channel_order = ChannelOrder::Aligned;
};

// [algorithm]: the ES loop being verified.
struct AlgorithmSpec {
  Dither dither = Dither::Sine;
  Eigen::VectorXd gains;       // k_i
  Eigen::VectorXd amplitudes;  // a_i
  // Dither period ε. Either given directly or as q in ε = D̄_j / (q m_j) (A5, eq66a/eq85).
  std::optional<double> epsilon;
  std::optional<int> q;
};

// [guarantee]: which result to apply and its free parameters.
struct GuaranteeSpec {
  Theorem theorem = Theorem::Theorem1;
  Eigen::VectorXd sigma0;  // σ̄0_i: initial box in ϑ-coordinates (1-D: σ0)
  Eigen::VectorXd sigma;   // σ̄_i > σ̄0_i: a priori box (1-D: σ)
  FormulaVariant variant = FormulaVariant::Proof;
  double beta = 1e-3;                  // Remark 3 refinement margin
  double gamma = 1e-3;                 // Remark 3 stopping tolerance
  double commensurability_tol = 1e-9;  // A1: relative tolerance when finding m_i
  int max_multiplier = 1000;           // A1: largest m_i searched
  double finite_time_margin = 0.0;     // ΔΩ_i of Remark 2 as a fraction of Ω_i; 0 = default 0.1
};

// MultiSine and Pieces are the worst-case search's families (engine/search/): the Monte Carlo
// sampler never draws them, the campaign file does not name them, and the batched kernel does
// not take them (judge/batch_evaluate.cpp runs such cases on the scalar path).
enum class DelayProfileKind { None, Constant, Sine, Square, Switching, MultiSine, Pieces };
enum class SwitchingLevels { Interval, Extremes };

// ΔD(t), |ΔD| <= ρ = μ ε. Parameters of one profile (simulation) or the nominal one.
struct DelayProfileSpec {
  DelayProfileKind kind = DelayProfileKind::Sine;
  double amplitude = 1.0;  // as a fraction of ρ, in [-1, 1]
  double nu = 1.0;         // angular frequency (rad/s) for sine/square
  double phi = 0.0;        // phase (rad)
  double min_dwell = 0.0;  // switching: dwell times in [min_dwell, max_dwell] s; 0 = one step
  double max_dwell = 1.0;
  SwitchingLevels levels = SwitchingLevels::Interval;
  std::uint64_t seed = 0;  // switching: its own random stream
  // multisine: ΔD = ρ A Σ_k c_k sin(ν_k t + φ_k), Σ_k |c_k| <= 1 (so |ΔD| <= ρ |A|).
  // pieces: periodic piecewise constant, period `period` s, phase φ (rad, as sine): with
  //   f = frac(t / period + φ / 2π), ΔD = ρ A levels_k on [breaks_k, breaks_(k+1)) (the last
  //   level also before breaks_0: it wraps); breaks ascending in [0, 1), |levels_k| <= 1. A
  //   period longer than the horizon is K free switching times; levels ±1 are bang-bang.
  std::vector<double> coefficients, frequencies, phases;  // multisine c_k, ν_k (rad/s), φ_k
  double period = 1.0;                                    // pieces
  std::vector<double> breaks, piece_levels;               // pieces
};

// [simulation]: the nominal case (the paper's figure settings) and numerics.
struct SimulationSpec {
  double horizon = 0.0;      // T_end (s); 0 = not given
  std::optional<double> dt;  // step (s); default: fastest dither period / steps_per_period
  int steps_per_period = 64;
  // steps_per_period = "auto": prepare_campaign replaces steps_per_period by the coarsest step
  // that its step-halving test on the nominal case accepts (judge/step_choice.h).
  bool auto_steps = false;
  Eigen::VectorXd theta_star;        // true θ* of the nominal case
  double Q_star = 0.0;               // true Q*
  std::optional<Eigen::MatrixXd> H;  // true H of the nominal case; default H_bar
  Eigen::VectorXd theta_hat0;        // θ̂(s) = θ̂0 for s <= D_M
  DelayProfileSpec delay;            // nominal ΔD(t)
  int stride = 0;                    // trajectory recorder decimation; 0: default_trajectory_stride
  double blowup = 1e6;               // |θ̂| beyond this ends the case as `diverged`
};

enum class SamplingDesign { MonteCarlo, LatinHypercube };

// [sampling]: the Monte Carlo campaign.
struct SamplingSpec {
  std::int64_t cases = 0;
  std::uint64_t seed = 1;
  SamplingDesign design = SamplingDesign::MonteCarlo;
  bool include_extremes = true;            // box corners, Q* = ±Q_M, ΔH eigenvalues at ±κ
  std::vector<DelayProfileKind> profiles;  // families drawn from; empty = nominal only
};

// [checks]: what each case is judged by.
struct CheckSpec {
  double audit_fraction = 0.05;  // share of cases rerun at half the step
  double audit_tolerance = 0.1;  // audit error / margin above this -> inconclusive
  // Test-only: multiplies every analytic bound before checking, so a value < 1 must produce
  // violations (proves that the checks can fail).
  double bound_scale = 1.0;
};

// [output]
struct OutputSpec {
  std::string dir;  // results folder; default results/<name>
};

struct CampaignSpec {
  int version = 1;
  std::string name;  // default: file stem
  std::string description;
  std::string source_file;  // path it was read from (for messages)
  std::string
      content_hash;  // of the file's bytes (results/row_set_identity.h); "" if built in code
  PlantBounds plant;
  AlgorithmSpec algorithm;
  GuaranteeSpec guarantee;
  SimulationSpec simulation;
  SamplingSpec sampling;
  CheckSpec checks;
  OutputSpec output;
};

}  // namespace esv

namespace esv {
// Names as they appear in campaign files and reports.
const char* to_string(Theorem t);
const char* to_string(Dither d);
const char* to_string(FormulaVariant v);
const char* to_string(DelayProfileKind k);
const char* to_string(SamplingDesign d);
const char* to_string(ChannelOrder o);
}  // namespace esv
