/* Example 3.2 closed loop (docs/theory.md §1a, §5) as a compiled deSolve `dede` model.
 *
 * This is what an R user after speed writes: the right-hand side in C, loaded with
 * dyn.load() and passed to dede(func = "derivs", dllname = "ex3_2_model", initfunc = "initmod"),
 * past states read through deSolve's C callable `lagvalue` (R_GetCCallable), exactly as in
 * deSolve's own doc/dynload-dede examples.
 *
 * State: θ̂ (2 states, U = identity).  With τ_i = t - D_i^in - D - ΔD(t - D_i^in),
 * ΔD(s) = ρ sin(ν s):
 *   θ(τ_i)   = θ̂(τ_i) + S(τ_i),  S_j(τ) = a_j sin(ω_j τ),  ω_j = 2π j / ε       (eq55)
 *   y_i      = Q* + 1/2 (θ(τ_i) - θ*)^T H (θ(τ_i) - θ*)                         (eq1)
 *   dθ̂_i/dt = k_i (2/a_i) sin(ω_i t) y_i   for t >= D_M, 0 before               (§1a)
 * θ̂(s) = θ̂0 for s <= t_hist (the start of the integration, D_M or 0): deSolve's history
 * begins at the initial time, so earlier lagged times are answered here, analytically.
 */
#include <R.h>
#include <R_ext/Rdynload.h>
#include <Rinternals.h>
#include <math.h>

#define NPARMS 21
static double parms[NPARMS];
/* The order is the contract with ex3_2.R (peer_parms_vector). */
#define H11 parms[0]
#define H12 parms[1]
#define H21 parms[2]
#define H22 parms[3]
#define THS1 parms[4] /* θ* */
#define THS2 parms[5]
#define QSTAR parms[6]
#define K1 parms[7]
#define K2 parms[8]
#define A1 parms[9]
#define A2 parms[10]
#define EPS parms[11]
#define DOUT parms[12] /* D */
#define DIN1 parms[13]
#define DIN2 parms[14]
#define RHO parms[15]
#define NU parms[16]     /* ΔD(s) = ρ sin(ν s) */
#define DM parms[17]     /* estimator switched on at D_M */
#define THIST parms[18]  /* integration start: history is θ̂0 at or before it */
#define TH01 parms[19]
#define TH02 parms[20]

static double omega1, omega2;

static void lagvalue(double T, int *nr, int N, double *ytau) {
  static void (*fun)(double, int *, int, double *) = NULL;
  if (fun == NULL)
    fun = (void (*)(double, int *, int, double *))R_GetCCallable("deSolve", "lagvalue");
  fun(T, nr, N, ytau);
}

void initmod(void (*odeparms)(int *, double *)) {
  int n = NPARMS;
  odeparms(&n, parms);
  omega1 = 2.0 * M_PI * 1.0 / EPS;
  omega2 = 2.0 * M_PI * 2.0 / EPS;
}

/* Measured output for the channel whose controller sees y late by din. */
static double lagged_output(double t, double din) {
  static int nr[2] = {0, 1};
  const double tm = t - din;                      /* measurement time */
  const double tau = tm - DOUT - RHO * sin(NU * tm); /* plant time: D + ΔD(tm) earlier */
  double th_hat[2] = {TH01, TH02};
  if (tau > THIST) lagvalue(tau, nr, 2, th_hat);
  const double e1 = th_hat[0] + A1 * sin(omega1 * tau) - THS1;
  const double e2 = th_hat[1] + A2 * sin(omega2 * tau) - THS2;
  return QSTAR + 0.5 * (e1 * (H11 * e1 + H12 * e2) + e2 * (H21 * e1 + H22 * e2));
}

void derivs(int *neq, double *t, double *y, double *ydot, double *yout, int *ip) {
  (void)neq;
  (void)y;
  (void)yout;
  (void)ip;
  if (*t < DM) {
    ydot[0] = 0.0;
    ydot[1] = 0.0;
    return;
  }
  ydot[0] = K1 * (2.0 / A1) * sin(omega1 * *t) * lagged_output(*t, DIN1);
  ydot[1] = K2 * (2.0 / A2) * sin(omega2 * *t) * lagged_output(*t, DIN2);
}
