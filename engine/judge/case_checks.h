// The checks of one case bundled as one simulator observer (a StepView callable), shared by the
// scalar evaluate_case() and the batched evaluate_batch(): both build, feed and judge the same
// CaseChecks, so the two paths differ only in the kernel that produced the steps.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "control/interruption.h"
#include "core/case.h"
#include "judge/case_result.h"
#include "judge/checks.h"
#include "judge/evaluate_case.h"
#include "sim/step_view.h"

namespace esv {

// B_i(t) of one case: the guarantee's three-window envelope from |ϑ̃_i(D_M)| (eq65a), as
// Guarantee::envelope() gives it, except that on the third window the factor
// e^(-δ_i (t - t3_i) + growth_i D_iM) is advanced by the constant e^(-δ_i dt) when t moved on by
// one step dt since the last call (the simulator's grid), and recomputed with exp() every kReanchor
// steps or after any other move. Why it may differ from exp() in the last bits: each product
// adds <= 1/2 ulp and e^(-δ dt) carries <= 1 ulp, so after <= kReanchor steps the factor is within
// ~2 kReanchor ulp (5e-13 relative at kReanchor = 1024), far below the checks' tolerances and
// the regression baselines' 1e-6; the envelope floor keeps its 1e-9 shave, so it stays below.
class CaseEnvelope {
 public:
  static constexpr int kReanchor = 1024;
  CaseEnvelope(const Guarantee& g, Eigen::VectorXd initial, double dt);
  double operator()(int i, double t) const {
    Third& w = third_[static_cast<std::size_t>(i)];
    if (!w.stepwise || !(t > w.start)) return g_->envelope(i, t, initial_(i));
    if (w.since < kReanchor && std::abs(t - w.last_t - dt_) <= 1e-9 * dt_) {
      w.factor *= w.step_factor;
      ++w.since;
    } else {
      w.factor = std::exp(-w.delta * (t - w.d_m - w.d_im - w.eps) + w.growth);  // as envelope()
      w.since = 0;
    }
    w.last_t = t;
    return w.factor * w.xi + w.omega;
  }
  double initial(int i) const { return initial_(i); }
  // A lower bound of B_i(t) over t in [a, b], t >= D_M, shaved as the constant floor
  // (make_case_checks) to stay below rounding: the least of the windows [a, b] meets, the third
  // (decreasing) taken at b.
  double lower_bound(int i, double a, double b) const;

 private:
  struct Third {
    bool stepwise = false;  // false: always Guarantee::envelope (infeasible, outside σ̄0)
    double start = 0, d_m = 0, d_im = 0, eps = 0, delta = 0, growth = 0, xi = 0, omega = 0,
           step_factor = 1;
    double last_t = std::numeric_limits<double>::quiet_NaN(), factor = 0;
    int since = 0;
  };
  const Guarantee* g_;
  Eigen::VectorXd initial_;  // |U (θ̂0 - θ*)|
  double dt_;
  mutable std::vector<Third> third_;
};

// The audit's record of the coarse run: ϑ̃ at every step (TrajectoryComparer then compares the
// dt/2 run at the shared times). Not sim/trajectory_recorder.h's TrajectoryRecorder, which writes a
// trajectory CSV.
struct AuditRecorder {
  int n;
  std::vector<double> t, v;
  void operator()(const StepView& s) {
    t.push_back(s.t);
    v.insert(v.end(), s.vartheta_err.begin(), s.vartheta_err.end());
  }
};
struct TrajectoryComparer {
  const AuditRecorder& coarse;
  double tol;
  std::size_t k = 0;
  double max_diff = 0.0;
  void operator()(const StepView& s) {
    throw_if_cases_aborted();  // the dt/2 rerun is as long as the case
    while (k < coarse.t.size() && coarse.t[k] < s.t - tol) ++k;
    if (k < coarse.t.size() && std::abs(coarse.t[k] - s.t) <= tol)
      for (int i = 0; i < coarse.n; ++i)
        max_diff = std::max(max_diff, std::abs(s.vartheta_err[i] - coarse.v[k * coarse.n + i]));
  }
};

// EnvelopeCheck, TailMax, DecayFit (in that order) and, for an audited case, the recorder.
struct CaseChecks {
  EnvelopeCheck<CaseEnvelope> env;
  TailMax tail;
  DecayFit decay;
  bool audited = false;
  std::optional<AuditRecorder> coarse;  // set when audited

  void operator()(const StepView& s) {
    throw_if_cases_aborted();  // a second SIGINT (interruption.h)
    const double* th = s.theta_hat.data();
    const double* te = s.theta_err.data();
    const double* ve = s.vartheta_err.data();
    env(s.t, th, te, ve, s.y);
    tail(s.t, th, te, ve, s.y);
    decay(s.t, th, te, ve, s.y);
    if (coarse) (*coarse)(s);
  }
};

// Outside the theorem's hypothesis (|ϑ̃_i(D_M)| > σ̄0_i): the judged row, no simulation needed.
std::optional<CaseResult> outside_hypothesis(const CampaignContext& ctx, const Case& c);

// The checks of case c (which must be inside the hypothesis). envelope_start: where the envelope
// check starts (NaN: D_M, the theorem's; later for the search's envelope objective).
CaseChecks make_case_checks(const CampaignContext& ctx, const Case& c, double envelope_start = NAN);

// The verdict of case c from its fed checks, the coarse run `sim` and the audit's error (NaN: not
// audited).
CaseResult judge_checks(const CampaignContext& ctx, const Case& c, const CaseChecks& checks,
                        const SimResult& sim, double audit_error);

// After the coarse run `sim` fed `checks`: the dt/2 audit rerun (scalar) if audited, then the
// verdict. The result depends only on (ctx, c, checks, sim).
CaseResult finish_case(const CampaignContext& ctx, const Case& c, CaseChecks& checks,
                       const SimResult& sim);

}  // namespace esv
