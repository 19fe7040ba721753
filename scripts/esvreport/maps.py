"""Generate results/paper/MAPS.md: design-space maps of the paper's examples (`esv map`).

Usage: /usr/bin/python3 scripts/make_maps.py [--esv build/release/esv] [--threads N]
       [--only NAME ...] [--no-figures] [--out results/paper/MAPS.md] [--maps results/maps]

Runs `esv map` for every map in MAPS below (an argument vector, never a shell; --force, so a
rerun replaces the folders), then `esv report` on each folder (figures), and writes MAPS.md from
the folders' map.json and map.csv: the frontiers (empirical vs epsilon* and delta D_M < 1/e), the
conservatism ratios, the wall times, and each map as a character grid.
Errors: one line on stderr, exit status 2.
"""

import argparse
import csv
import json
import math
import os
import platform
import subprocess
import sys
import time

from . import ReportError
from .files import read_json, read_text
from .map_report import edge_text
from .numbers import cell, fmt_g as fmt

# What the script refuses on one line: its own checks, and a folder it cannot read or that lacks
# a field.
REFUSALS = (ReportError, OSError, KeyError, json.JSONDecodeError)

# name, campaign, --x, --y (or None), cases per point, --horizon (or None), what it shows
MAPS = [
    ("ex3_2_eps", "campaigns/paper/ex3_2_theorem1.toml", "algorithm.epsilon=0.05:2:24", None, 64,
     None, "Example 3.2 (Theorem 1) over the dither period: the issue's reference map"),
    # D on a linear grid of round steps keeps the delays commensurable (A1); the horizon covers
    # several periods 4 D of the delay oscillation near the averaged frontier pi / (2 delta).
    ("ex3_2_eps_D", "campaigns/paper/ex3_2_theorem1.toml", "algorithm.epsilon=0.25:2:8",
     "plant.output_delay=1:401:9", 4, 4000,
     "Example 3.2 over (epsilon, D): how far the output delay may grow"),
    ("ex4_2_eps_D", "campaigns/paper/ex4_2_theorem2.toml", "algorithm.epsilon=0.05:2:8",
     "plant.input_delays[*]=2:122:9", 8, 3000,
     "Example 4.2 (Theorem 2, sampled data) over (epsilon, D_1 = D_2)"),
    ("ex4_1_113_eps", "campaigns/paper/ex4_1_113_corollary3.toml", "algorithm.epsilon=0.02:1:16",
     None, 16, None, "Example 4.1 (113), Corollary 3, over epsilon; Table 4's other method marked"),
]


def run(argv):
    r = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        raise ReportError(f"{' '.join(argv)} exited with {r.returncode}: {r.stderr.strip()}")
    return r.stdout


def edge(run_json, side="upper"):
    return edge_text(run_json, side, ">= {} (grid end)", "{} .. {}")


def symbol(r):
    simulated = cell(r["cases"]) - cell(r["outside_assumptions"])
    conv = r["convergent"] == "1"
    cert = r["certified"] == "1"
    if simulated <= 0:
        return "?"
    if cert and conv:
        return "C"
    if cert and (int(r["diverged"]) > 0 or int(r["left_box"]) > 0):
        return "!"
    if cert and not conv:
        return "u"
    if conv:
        return "+"
    return "x" if int(r["diverged"]) > 0 else "o"


def char_map(design, rows):
    """Rows: y from top (largest) to bottom; columns: x."""
    axes = design["axes"]
    nx = axes[0]["count"]
    ny = axes[1]["count"] if len(axes) > 1 else 1
    grid = [["?"] * nx for _ in range(ny)]
    for r in rows:
        grid[int(r["iy"])][int(r["ix"])] = symbol(r)
    out = ["```"]
    ylab = axes[1]["key"] if len(axes) > 1 else ""
    for iy in reversed(range(ny)):
        y = f"{axes[1]['values'][iy]:>9.4g} " if len(axes) > 1 else ""
        out.append(f"{y}{' '.join(grid[iy])}")
    xs = axes[0]["values"]
    pad = " " * (10 if len(axes) > 1 else 0)
    out.append(f"{pad}x = {axes[0]['key']}: {fmt(xs[0])} .. {fmt(xs[-1])} ({nx} points, "
               f"{axes[0]['spacing']})" + (f"; y = {ylab}" if ylab else ""))
    out.append("```")
    return out


def same_design(folder, campaign, x, y, cases, horizon):
    try:
        with open(os.path.join(folder, "map.json"), encoding="utf-8") as f:
            j = json.load(f)
    except (OSError, json.JSONDecodeError):
        return False
    d = j["design"]
    texts = [a["text"] for a in d["axes"]]
    return (j.get("complete") and d["campaign_file"] == campaign and texts == [x] + ([y] if y else [])
            and d["cases_per_point"] == cases
            and (horizon is None or abs(d["horizon"] - horizon) < 1e-9))


def timing_text(folder, j):
    try:
        with open(os.path.join(folder, "timing.json"), encoding="utf-8") as f:
            t = json.load(f)
        load = t.get("load_average") or [math.nan] * 3
        return (f"{j['run']['threads']} threads: {fmt(t['wall_seconds'], 3)} s wall, "
                f"{fmt(t['cpu_seconds'], 3)} s CPU (load average {fmt(load[0], 3)} on 2 cores).")
    except (OSError, KeyError, json.JSONDecodeError):
        return (f"{j['run']['threads']} threads, {fmt(j['run']['wall_seconds'], 3)} s wall in the "
                f"last call (a resume counts only its own work).")


def section(name, what, folder):
    j = read_json(os.path.join(folder, "map.json"))
    rows = list(csv.DictReader(read_text(os.path.join(folder, "map.csv")).splitlines()[1:]))
    d = j["design"]
    lines = [f"## {name}: {what}", "",
             f"`esv map {d['campaign_file']} " + " ".join(
                 ("--x " if k == 0 else "--y ") + a["text"] for k, a in enumerate(d["axes"])) +
             f" --cases {d['cases_per_point']}`; horizon {fmt(d['horizon'])} s; "
             + timing_text(folder, j), ""]
    lines += char_map(d, rows)
    lines += ["", "| line | empirical frontier (last convergent .. first failing) | certified "
              "(grid) | epsilon* | delta D_M = 1/e at | empirical / epsilon* | empirical / "
              "delay condition |", "|---|---|---|---|---|---|---|"]
    for f in j["frontier"]["x"] + j["frontier"].get("y", []):
        at = (f"{d['axes'][1]['key']} = {fmt(f['at_y'])}" if "at_y" in f else
              f"{d['axes'][0]['key']} = {fmt(f['at_x'])}" if "at_x" in f else "")
        lines.append(f"| {f['key']}{' at ' + at if at else ''} | {edge(f['empirical'])} | "
                     f"{edge(f['certified_grid'])} | {fmt(f.get('eps_star'))} | "
                     f"{fmt(f.get('delay_condition'))} | {fmt(f.get('ratio_to_eps_star'), 3)} | "
                     f"{fmt(f.get('ratio_to_delay_condition'), 3)} |")
    # A tail still decaying (every case's last-window peak below the previous one's by more than
    # the tolerance) is a transient, not the asymptotic amplitude: no conservatism there.
    g = d["growth_tolerance"]
    cons = [cell(r["conservatism"]) for r in rows if math.isfinite(cell(r["conservatism"]))
            and cell(r["tail_ratio_max"]) * (1 + g) >= 1]
    unsettled = sum(1 for r in rows if r["certified"] == "1"
                    and cell(r["tail_ratio_max"]) * (1 + g) < 1)
    if cons:
        lines += ["", f"Refined UB / worst tail where certified and settled: {fmt(min(cons), 3)} "
                      f".. {fmt(max(cons), 3)} over {len(cons)} points."]
    if unsettled:
        lines += ["", f"{unsettled} certified points still decay at the horizon (tail not "
                      f"settled): their UB / tail ratio is not an asymptotic figure and is left out."]
    broken = [r for r in rows if symbol(r) == "!"]
    if broken:
        lines += ["", f"**{len(broken)} certified points had a case diverge or leave the box** "
                      f"(marked `!`): points {', '.join(r['point'] for r in broken)}."]
    for r in rows:
        if symbol(r) == "u":
            lines += ["", f"Point {r['point']} (x = {fmt(cell(r['x']))}) is certified; of its "
                          f"{r['cases']} cases {r['converged']} converged and {r['undecided']} are "
                          f"undecided (their tail grew by more than {100 * d['growth_tolerance']:.0f} % "
                          f"from one window to the next while below its start)."]
    lines += ["", f"Figures (after `esv report {folder}`): `{folder}/report/map_region.png`, "
                  f"`{folder}/report/map_conservatism.png`.", ""]
    return lines


def findings(names_folders):
    """The measured conservatism of epsilon* and of delta D_M < 1/e, over every map line."""
    out = ["## Measured conservatism", "",
           "Ratio of the empirical frontier (last convergent grid value; `>=` where the "
           "convergent run reaches the grid's end) to the theorem's: epsilon* for epsilon lines, "
           "the value where max_i delta_i D_iM = 1/e for the other lines.", ""]
    for name, folder in names_folders:
        j = read_json(os.path.join(folder, "map.json"))
        eps, dly = [], []
        for ln in j["frontier"]["x"] + j["frontier"].get("y", []):
            emp = ln["empirical"]
            if not emp.get("exists"):
                continue
            ge = ">= " if emp["upper"]["censored"] else ""
            if "ratio_to_eps_star" in ln:
                eps.append((ge, ln["ratio_to_eps_star"]))
            if "ratio_to_delay_condition" in ln:
                dly.append((ge, ln["ratio_to_delay_condition"]))
        parts = []
        for label, vals in (("epsilon / epsilon*", eps), ("D / (delta D_M = 1/e)", dly)):
            if vals:
                lo, hi = min(v for _, v in vals), max(v for _, v in vals)
                ge = ">= " if any(g for g, _ in vals) else ""
                parts.append(f"{label} {ge}{fmt(lo, 3)} .. {fmt(hi, 3)} ({len(vals)} lines)")
        out.append(f"- {name}: " + ("; ".join(parts) if parts else "no convergent line with a "
                                                                   "theorem value to compare"))
    out += ["", "In Example 3.2 the convergent epsilon are islands, not an interval: off the "
            "A5 lattice epsilon = D̄_j/(q m_j) the demodulated phase 2 pi i D̄_j / epsilon turns "
            "some channel's averaged gain negative and the loop diverges (the `x` between the "
            "`+`). A5 is a property of the loop here, not only of the proof.", ""]
    return out


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--esv", default="build/release/esv")
    p.add_argument("--threads", type=int, default=0)
    p.add_argument("--only", nargs="*")
    p.add_argument("--no-figures", action="store_true")
    p.add_argument("--skip-run", action="store_true", help="only rewrite MAPS.md from the folders")
    p.add_argument("--reuse", action="store_true",
                   help="keep a folder whose complete map.json has the same design")
    p.add_argument("--out", default="results/paper/MAPS.md")
    p.add_argument("--maps", default="results/maps")
    args = p.parse_args(argv)
    chosen = [m for m in MAPS if not args.only or m[0] in args.only]
    body = []
    done = []
    for name, campaign, x, y, cases, horizon, what in chosen:
        folder = os.path.join(args.maps, "paper_" + name)
        if args.reuse and same_design(folder, campaign, x, y, cases, horizon):
            print(f"{name}: reused {folder}", file=sys.stderr)
        elif not args.skip_run:
            argv = [args.esv, "map", campaign, "--x", x, "--cases", str(cases), "--out", folder,
                    "--force", "--progress", "never", "--threads", str(args.threads)]
            if y:
                argv += ["--y", y]
            if horizon:
                argv += ["--horizon", str(horizon)]
            t0 = time.time()
            c0 = os.times()
            run(argv)
            c1 = os.times()
            wall = time.time() - t0
            with open(os.path.join(folder, "timing.json"), "w", encoding="utf-8") as f:
                json.dump({"command": argv, "wall_seconds": wall,
                           "cpu_seconds": c1.children_user - c0.children_user,
                           "load_average": os.getloadavg()}, f)
            print(f"{name}: {wall:.1f} s", file=sys.stderr)
            if not args.no_figures:
                run([args.esv, "report", folder])
        body += section(name, what, folder)
        done.append((name, folder))
    try:
        load = os.getloadavg()
    except OSError:
        load = (math.nan,) * 3
    head = ["# Design-space maps of the paper's examples", "",
            "Generated by `scripts/make_maps.py` (do not edit by hand). Each map is a grid over "
            "campaign keys; at every point `esv map` computes the theorem's figures and simulates "
            "M sampled cases of the assumed set (README.md, \"esv map\").", "",
            "Symbols: `C` certified and every case converged, `+` converged but not certified, "
            "`!` certified but some case diverged or left the box (would contradict the theorem), `u` "
            "certified, some case undecided at the horizon (still growing, below its start), `x` some "
            "case diverged, `o` some case left the a priori box or was undecided, `?` not "
            "simulated. Rows: y from the top (largest) down.", "",
            f"Machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, load "
            f"average {load[0]:.2f}/{load[1]:.2f}/{load[2]:.2f} when written.", ""]
    os.makedirs(os.path.dirname(args.out) or ".", exist_ok=True)
    with open(args.out, "w", encoding="utf-8") as f:
        f.write("\n".join(head + findings(done) + body) + "\n")
    print(f"written: {args.out}")

