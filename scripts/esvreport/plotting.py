"""matplotlib with the Agg backend (files only, no display)."""

import math
import sys

from . import ReportError
from .numbers import column, fmt


def import_pyplot():
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        raise ReportError(f"{sys.executable}: matplotlib unavailable ({e}); use /usr/bin/python3")
    return plt


def envelope_panel(ax, t, traj, i, bucket_width, omega, levels, tail_start, bound_lw=1.6,
                   bound_label="", tail_label=""):
    """One coordinate's |ϑ̃_i(t)| from a trajectory digest (min–max band per bucket) against its
    envelope B_i(t), Ω_i, the other `levels` [(value, colour, style, width, name)] that are
    finite, and the tail start T_i, on a log scale clipped below the smallest figure drawn."""
    hi = column(traj, f"abs_max_{i + 1}")
    lo = column(traj, f"abs_min_{i + 1}")
    bound = column(traj, f"bound_min_{i + 1}")
    positive = [v for v in hi + [omega] + [lv[0] for lv in levels] if math.isfinite(v) and v > 0]
    floor = min(positive) * 0.3 if positive else 1e-12
    clip = lambda vs: [max(v, floor) if math.isfinite(v) else math.nan for v in vs]
    ax.fill_between(t, clip(lo), clip(hi), color="tab:blue", alpha=0.3, lw=0,
                    label=f"|ϑ̃_{i + 1}(t)|, min–max per {fmt(bucket_width)} s")
    ax.plot(t, clip(hi), color="tab:blue", lw=0.8)
    ax.plot(t, bound, color="tab:red", lw=bound_lw, label=f"envelope B_{i + 1}(t){bound_label}")
    ax.axhline(omega, color="black", ls="--", lw=1, label=f"Ω_{i + 1} = {fmt(omega)}")
    for value, colour, style, width, name in levels:
        if math.isfinite(value):
            ax.axhline(value, color=colour, ls=style, lw=width, label=f"{name} = {fmt(value)}")
    ax.axvline(tail_start, color="gray", ls="-.", lw=1,
               label=f"T_{i + 1} = {fmt(tail_start)} s{tail_label}")
    ax.set_yscale("log")
    ax.set_ylim(bottom=floor)
    ax.set_xlabel("t (s)")


def save(plt, fig, path):
    """The figure laid out, written as a 110 dpi PNG, and closed."""
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
