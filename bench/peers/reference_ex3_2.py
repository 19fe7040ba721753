#!/usr/bin/python3
"""Independent high-accuracy reference for the Example 3.2 closed loop (docs/theory.md §1a, §5).

Stand-in until `esv simulate` lands; it shares no code with ex3_2.R / ex3_2_model.c, so it also
checks that both peers pose the same problem.

The right-hand side of dθ̂_i/dt = k_i (2/a_i) sin(ω_i t) y(t - D_i^in) reads θ̂ only at times at
least min D_i^in + D - ρ (about 1.5 s) in the past, never the current state, so each step is a
quadrature of an already-known function (the method of steps). Classical RK4 then reduces to
Simpson's rule; lagged θ̂ comes from cubic Hermite interpolation of the stored steps (values and
exact derivatives). Both errors are O(h^4), so two runs at h and h/2 are combined by Richardson
extrapolation, (16 y_{h/2} - y_h)/15, and a third run at h/4 reports how far that is from converged.

    reference_ex3_2.py --horizon 200 --steps-per-period 256 --out ref.csv

Steps start at D_M (the estimator switches on there: a kink in θ̂) and every output time is a
step boundary (each output interval is cut into equal steps of at most ε/steps_per_period).
"""
import argparse
import bisect
import csv
import math
import sys

# Example 3.2 (docs/theory.md §5; campaigns/paper/ex3_2_theorem1.toml).
H = ((2.0, 0.0), (0.0, 2.0))
THETA_STAR = (0.0, 0.0)
Q_STAR = 0.0
K = (-0.003, -0.003)
A = (0.3, 0.3)
EPS = 0.25
D = 1.0
D_IN = (0.5, 1.0)
MU = 0.005
NU = 1.0  # ΔD(t) = ρ sin(ν t)
THETA_HAT0 = (0.5, -0.5)
RHO = MU * EPS  # eq21a
OMEGA = tuple(2.0 * math.pi * (i + 1) / EPS for i in range(2))  # A5
D_M = max(D_IN) + D + RHO


class History:
    """θ̂ at the step boundaries with its exact derivative; θ̂0 at or before D_M."""

    def __init__(self):
        self.t, self.y, self.f = [], [], []

    def add(self, t, y, f):
        self.t.append(t)
        self.y.append(y)
        self.f.append(f)

    def at(self, s):
        if s <= D_M:
            return THETA_HAT0
        j = bisect.bisect_right(self.t, s) - 1
        if j >= len(self.t) - 1:
            sys.exit(f"reference_ex3_2.py: lagged time {s} beyond the history (step too large)")
        t0, t1 = self.t[j], self.t[j + 1]
        h = t1 - t0
        x = (s - t0) / h
        h00 = (1 + 2 * x) * (1 - x) ** 2
        h10 = x * (1 - x) ** 2
        h01 = x * x * (3 - 2 * x)
        h11 = x * x * (x - 1)
        y0, y1, f0, f1 = self.y[j], self.y[j + 1], self.f[j], self.f[j + 1]
        return tuple(h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i]
                     for i in range(2))


def rhs(t, hist):
    """dθ̂/dt at t (§1a), U = identity; zero before D_M."""
    if t < D_M:
        return (0.0, 0.0)
    out = []
    for i in range(2):
        tm = t - D_IN[i]  # measurement time
        tau = tm - D - RHO * math.sin(NU * tm)  # plant time: D + ΔD(tm) earlier
        th_hat = hist.at(tau)
        e = [th_hat[j] + A[j] * math.sin(OMEGA[j] * tau) - THETA_STAR[j] for j in range(2)]
        y = Q_STAR + 0.5 * sum(e[r] * H[r][c] * e[c] for r in range(2) for c in range(2))  # eq1
        out.append(K[i] * (2.0 / A[i]) * math.sin(OMEGA[i] * t) * y)
    return tuple(out)


def output_times(horizon, grid, origin):
    """0, grid, ..., horizon; or (origin "dm") D_M + m grid in [0, horizon]: esv's output times."""
    if origin == "dm":
        m0 = math.ceil(-D_M / grid - 1e-9)
        m1 = math.floor((horizon - D_M) / grid + 1e-9)
        return [D_M + m * grid for m in range(m0, m1 + 1)]
    grid_t = [g * grid for g in range(int(math.floor(horizon / grid + 1e-9)) + 1)]
    if horizon - grid_t[-1] > 1e-9 * horizon:
        grid_t.append(horizon)
    return grid_t


def solve(grid_t, h_max):
    """θ̂ at the times grid_t, Simpson (= RK4 here) with steps of at most h_max."""
    hist = History()
    y = THETA_HAT0
    t = D_M
    hist.add(t, y, rhs(t, hist))
    out = [(g, THETA_HAT0) for g in grid_t if g <= D_M]
    for g in (g for g in grid_t if g > D_M):
        m = max(1, math.ceil((g - t) / h_max - 1e-9))
        h = (g - t) / m
        t_seg = t
        for s in range(m):
            t0 = t_seg + s * h
            t1 = t_seg + (s + 1) * h if s + 1 < m else g
            f0 = hist.f[-1]
            fm = rhs(t0 + 0.5 * (t1 - t0), hist)
            f1 = rhs(t1, hist)
            y = tuple(y[i] + (t1 - t0) / 6.0 * (f0[i] + 4.0 * fm[i] + f1[i]) for i in range(2))
            hist.add(t1, y, f1)
        t = g
        out.append((g, y))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--horizon", type=float, default=200.0)
    ap.add_argument("--grid", type=float, default=1.0, help="output spacing (s)")
    ap.add_argument("--grid-origin", choices=["zero", "dm"], default="zero",
                    help="zero: 0, grid, ...; dm: D_M + m grid (esv's output times)")
    ap.add_argument("--times-from", help="output at this CSV's t column (e.g. esv's trajectory)")
    ap.add_argument("--steps-per-period", type=int, default=256, help="h = ε / this (coarse run)")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    if a.horizon <= 0 or a.grid <= 0 or a.steps_per_period < 1:
        sys.exit("reference_ex3_2.py: horizon, grid, steps-per-period must be positive")
    h = EPS / a.steps_per_period
    grid_t = output_times(a.horizon, a.grid, a.grid_origin)
    if a.times_from:
        with open(a.times_from, newline="") as f:
            rows = csv.DictReader(f)
            grid_t = [float(r["t"]) for r in rows]
        grid_t = [t for t in grid_t if 0.0 <= t <= a.horizon * (1 + 1e-12)]
        if not grid_t or any(b <= c for b, c in zip(grid_t[1:], grid_t)):
            sys.exit(f"reference_ex3_2.py: {a.times_from}: need increasing times in [0, horizon]")
    runs = [solve(grid_t, h / 2 ** r) for r in range(3)]

    def richardson(coarse, fine):
        return [(t, tuple((16.0 * yf[i] - yc[i]) / 15.0 for i in range(2)))
                for (t, yc), (_, yf) in zip(coarse, fine)]

    ref = richardson(runs[1], runs[2])
    ref_coarse = richardson(runs[0], runs[1])
    spread = max(abs(p[i] - q[i]) for (_, p), (_, q) in zip(ref, ref_coarse) for i in range(2))
    raw = max(abs(p[i] - q[i]) for (_, p), (_, q) in zip(runs[2], ref) for i in range(2))
    with open(a.out, "w") as f:
        f.write("t,theta_hat_1,theta_hat_2\n")
        for t, y in ref:
            f.write(f"{t:.17g},{y[0]:.17g},{y[1]:.17g}\n")
    print(f"reference=simpson_richardson horizon={a.horizon:g} h={h / 2:g},{h / 4:g} "
          f"richardson_change_vs_coarser_pair={spread:.3e} finest_raw_minus_ref={raw:.3e}")


if __name__ == "__main__":
    main()
