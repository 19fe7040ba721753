"""Plot an `esv simulate` trajectory: estimate θ̂_i with θ*_i, and the error |ϑ̃_i|.

Usage: plot_trajectory.py TRAJECTORY.csv TRAJECTORY.json OUT.png

If the JSON sidecar carries "bounds" (from the bounds engine: per channel "envelope" as
[[t, B_i(t)], ...] and "ultimate" as a number), they are drawn on the error panel; this recreates
the paper's Figures 1-3 (Examples 3.1-3.3)."""
import csv
import json
import sys

from . import ReportError
from .plotting import import_pyplot, save

# What the script refuses on one line: a file it cannot read (the CSV and JSON esv just wrote).
REFUSALS = (ReportError, OSError)


def plot(csv_path, meta_path, png_path):
    plt = import_pyplot()
    with open(meta_path) as f:
        meta = json.load(f)
    n = int(meta["n"])
    cols = {}
    with open(csv_path) as f:
        reader = csv.reader(f)
        header = next(reader)
        for name in header:
            cols[name] = []
        for row in reader:
            for name, value in zip(header, row):
                cols[name].append(float(value))
    t = cols["t"]
    fig, (ax_est, ax_err) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i in range(1, n + 1):
        c = colors[(i - 1) % len(colors)]
        ax_est.plot(t, cols[f"theta_hat_{i}"], color=c, lw=1.2, label=rf"$\hat\theta_{i}$")
        ax_est.axhline(meta["theta_star"][i - 1], color=c, ls="--", lw=1,
                       label=rf"$\theta^*_{i}$")
        ax_err.plot(t, [abs(v) for v in cols[f"vartheta_err_{i}"]], color=c, lw=1.2,
                    label=rf"$|\tilde\vartheta_{i}|$")
    bounds = meta.get("bounds")
    if bounds:
        for i, b in enumerate(bounds.get("channels", []), start=1):
            c = colors[(i - 1) % len(colors)]
            env = b.get("envelope")
            if env:
                ax_err.plot([p[0] for p in env], [p[1] for p in env], color=c, ls=":", lw=1.5,
                            label=rf"envelope $B_{i}(t)$")
            if "ultimate" in b:
                ax_err.axhline(b["ultimate"], color=c, ls="-.", lw=1,
                               label=rf"ultimate bound $\Omega_{i}$")
            if "refined" in b:
                ax_err.axhline(b["refined"], color=c, ls=(0, (1, 3)), lw=1,
                               label=rf"refined bound $B_{i}$ (Remark 3)")
    if bounds:
        # The envelope starts at sigma-bar-sized values: keep the error curves readable.
        top = max(max(abs(v) for v in cols[f"vartheta_err_{i}"]) for i in range(1, n + 1))
        ax_err.set_ylim(0, 1.6 * top)
    ax_est.axvline(meta["D_M"], color="grey", lw=0.8, ls=":")
    ax_err.axvline(meta["D_M"], color="grey", lw=0.8, ls=":")
    ax_est.set_ylabel("estimate")
    ax_err.set_ylabel("error (ϑ-coordinates)")
    ax_err.set_xlabel("t (s)")
    ax_est.legend(loc="best", fontsize=8, ncol=2)
    ax_err.legend(loc="best", fontsize=8, ncol=2)
    ax_est.set_title(f"{meta['campaign']}: {meta['theorem']}, ε = {meta['epsilon']:g}, "
                     f"ΔD: {meta['delay_profile']} (status {meta['status']})")
    for ax in (ax_est, ax_err):
        ax.grid(alpha=0.3)
    save(plt, fig, png_path)



def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    plot(*argv)
    return 0
