"""Report of an `esv map` folder: figures (matplotlib, Agg) and a Markdown or HTML page.

Usage: /usr/bin/python3 scripts/report_map.py DIR [--format md|html]

Reads DIR/map.json and DIR/map.csv (written by `esv map`). Writes DIR/report/map_region.png (the
certified and the empirically convergent region on one plot: 1-D curves or a 2-D map),
DIR/report/map_conservatism.png (refined UB over the worst tail figure where both exist) and
DIR/report.md or DIR/report.html. Normally run by `esv report DIR`.
Errors: one line on stderr, exit status 2.
"""

import csv
import math
import os

from . import ReportError, entry
from .checks import require
from .doc import Doc
from .files import read_json, read_text
from .numbers import cell, fmt_g as fmt
from .plotting import import_pyplot, save

# The other method's epsilon* where the paper quotes one (Tables 4 and 5; the same figures as
# engine/bounds/paper_reference.cpp, rows "OtherWork"). Keyed by campaign-name prefix.
OTHER_EPS_STAR = {
    "ex4_1_113": ("[zfo21cdc] with (113), D = 0.01", 0.045),
    "ex4_1_114": ("[zfo21cdc] with (114), D = 0.01", 0.036),
    "ex4_2": ("[zfo22tac], D = 0.01", 0.09),
}


def read_rows(path):
    lines = read_text(path).splitlines()
    if len(lines) < 2 or not lines[0].startswith("# esv map"):
        raise ReportError(f"{path}: not a map.csv")
    reader = csv.DictReader(lines[1:])
    return list(reader), reader.fieldnames or []


# The columns of map.csv the page reads; a number may be empty (not computed) but not text.
ROW_NUMBERS = ("x", "y", "cases", "outside_assumptions", "converged", "certified", "feasible",
               "conservatism", "tail_max")


def check_rows(rows, header, path, design):
    """map.csv as the page reads it (a hand-edited file: one line naming the line and column)."""
    for c in ("ix", "iy") + ROW_NUMBERS:
        if c not in header:
            raise ReportError(f"{path}: column {c} missing")
    counts = [a["count"] for a in design["axes"]]
    for k, r in enumerate(rows):
        line = k + 3  # the identity line and the header come first
        if None in r or None in r.values():
            raise ReportError(f"{path}: line {line}: must have {len(header)} fields")
        for c in ROW_NUMBERS:
            if r[c] not in ("", "nan") and math.isnan(cell(r[c])):
                raise ReportError(f"{path}: line {line}: {c}: must be a number, got {r[c]!r}")
        for c, count in zip(("ix", "iy"), counts):
            if not r[c].isdigit() or int(r[c]) >= count:
                raise ReportError(f"{path}: line {line}: {c}: must be a grid index in "
                                  f"[0, {count}), got {r[c]!r}")
    return rows


def check_map(j, path):
    """map.json as the page reads it (a hand-edited file: one line naming the field)."""
    require(j, path, {"design": "object", "frontier": "object", "classification": "string"})
    require(j["design"], path, {"campaign": "string", "theorem": "string", "axes": "object[]",
                                "cases_per_point": "number", "horizon": "number",
                                "seed": "number"}, "design")
    for k, a in enumerate(j["design"]["axes"]):
        require(a, path, {"key": "string", "lo": "number", "hi": "number", "count": "number",
                          "spacing": "string"}, f"design.axes[{k}]")
    if len(j["design"]["axes"]) not in (1, 2):
        raise ReportError(f"{path}: design.axes: must hold one or two axes")
    return j


def other_eps_star(campaign):
    for prefix, other in OTHER_EPS_STAR.items():
        if campaign.startswith(prefix):
            return other
    return None


def convergent_fraction(r):
    simulated = cell(r["cases"]) - cell(r["outside_assumptions"])
    return cell(r["converged"]) / simulated if simulated > 0 else math.nan


def edge_text(run, side, censored="{} (grid end: censored)", bracket="{} (next grid value {} fails)"):
    """A frontier's edge: "none", `censored` with the last grid value, or `bracket` with the last
    value that holds and the next that fails."""
    if not run.get("exists"):
        return "none"
    e = run[side]
    if e["censored"]:
        return censored.format(fmt(e["value"]))
    return bracket.format(fmt(e["value"]), fmt(e["next"]))


def plot_1d(plt, design, rows, frontier, campaign, path):
    axis = design["axes"][0]
    x = [cell(r["x"]) for r in rows]
    frac = [convergent_fraction(r) for r in rows]
    cert = [cell(r["certified"]) for r in rows]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.step(x, frac, where="mid", color="tab:blue", label="empirically convergent (fraction of cases)")
    feas = [cell(r["feasible"]) for r in rows]
    if feas != cert:
        ax.fill_between(x, 0, feas, step="mid", color="tab:olive", alpha=0.15,
                        label="conditions hold at the admissible epsilon below (A5)")
    ax.fill_between(x, 0, cert, step="mid", color="tab:green", alpha=0.35,
                    label="certified by the theorem")
    f = frontier["x"][0]
    emp = f["empirical"]
    if emp.get("exists"):
        up = emp["upper"]
        ax.axvline(up["value"], color="tab:blue", ls="--", lw=1)
        if up.get("next") is not None:
            ax.axvspan(up["value"], up["next"], color="tab:blue", alpha=0.12,
                       label="empirical frontier (grid bracket)")
    if f.get("eps_star") is not None and axis["key"] == "algorithm.epsilon":
        ax.axvline(f["eps_star"], color="tab:green", lw=2, label=f"epsilon* = {fmt(f['eps_star'])}")
    if f.get("delay_condition") is not None:
        ax.axvline(f["delay_condition"], color="tab:red", lw=1.5,
                   label=f"delta D_M = 1/e at {fmt(f['delay_condition'])}")
    other = other_eps_star(campaign)
    if other and axis["key"] == "algorithm.epsilon":
        ax.axvline(other[1], color="tab:purple", ls=":", lw=2, label=f"{other[0]}: epsilon* = {other[1]}")
    ax2 = ax.twinx()
    tail = [cell(r["tail_max"]) for r in rows]
    if any(math.isfinite(t) and t > 0 for t in tail):
        ax2.semilogy(x, [t if math.isfinite(t) and t > 0 else math.nan for t in tail], "k.",
                     ms=4, label="worst tail |vartheta_err|")
        ax2.set_ylabel("worst tail max |vartheta_err| (log)")
    ax.set_xlabel(axis["key"] + (" (log)" if axis["spacing"] == "log" else ""))
    if axis["spacing"] == "log":
        ax.set_xscale("log")
    ax.set_ylabel("fraction / certified")
    ax.set_ylim(-0.02, 1.05)
    ax.legend(loc="lower left", fontsize=7)
    ax.set_title(f"{campaign}: certified vs empirically convergent")
    save(plt, fig, path)


def grid_arrays(design, rows, value):
    nx, ny = design["axes"][0]["count"], design["axes"][1]["count"]
    z = [[math.nan] * nx for _ in range(ny)]
    for r in rows:
        z[int(r["iy"])][int(r["ix"])] = value(r)
    return z


def plot_2d(plt, design, rows, frontier, campaign, path, value, label, cmap, certified_overlay):
    ax_x, ax_y = design["axes"]
    xs, ys = ax_x["values"], ax_y["values"]
    z = grid_arrays(design, rows, value)
    fig, ax = plt.subplots(figsize=(8, 5.5))
    mesh = ax.pcolormesh(xs, ys, z, shading="nearest", cmap=cmap)
    fig.colorbar(mesh, ax=ax, label=label)
    if certified_overlay:
        cert = grid_arrays(design, rows, lambda r: cell(r["certified"]))
        for iy, y in enumerate(ys):
            for ix, x in enumerate(xs):
                if cert[iy][ix] == 1:
                    ax.plot(x, y, marker="s", mfc="none", mec="white", ms=6, mew=1.2)
        ax.plot([], [], marker="s", mfc="none", mec="k", ls="", label="certified (theorem)")
    fx = [(f["at_y"], f["empirical"]) for f in frontier["x"]]
    pts = [(e["upper"]["value"], y) for y, e in fx if e.get("exists") and not e["upper"]["censored"]]
    if pts:
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "c-", lw=2, label="empirical frontier (x)")
    stars = [(f["eps_star"], f["at_y"]) for f in frontier["x"] if f.get("eps_star") is not None]
    if stars and ax_x["key"] == "algorithm.epsilon":
        ax.plot([s[0] for s in stars], [s[1] for s in stars], "g-", lw=2, label="epsilon*")
    dc = [(f["delay_condition"], f["at_x"]) for f in frontier.get("y", [])
          if f.get("delay_condition") is not None]
    if dc:
        ax.plot([d[1] for d in dc], [d[0] for d in dc], "r--", lw=1.5, label="delta D_M = 1/e")
    other = other_eps_star(campaign)
    if other and ax_x["key"] == "algorithm.epsilon":
        ax.axvline(other[1], color="tab:purple", ls=":", lw=2, label=f"{other[0]}: epsilon*")
    if ax_x["spacing"] == "log":
        ax.set_xscale("log")
    if ax_y["spacing"] == "log":
        ax.set_yscale("log")
    ax.set_xlabel(ax_x["key"])
    ax.set_ylabel(ax_y["key"])
    ax.legend(loc="upper right", fontsize=7)
    ax.set_title(f"{campaign}: {label}")
    save(plt, fig, path)


def plot_conservatism_1d(plt, design, rows, campaign, path):
    axis = design["axes"][0]
    x = [cell(r["x"]) for r in rows]
    c = [cell(r["conservatism"]) for r in rows]
    fig, ax = plt.subplots(figsize=(8, 3.5))
    if any(math.isfinite(v) for v in c):
        ax.semilogy(x, c, "o-")
    ax.set_xlabel(axis["key"])
    ax.set_ylabel("refined UB / worst tail")
    ax.set_title(f"{campaign}: conservatism where certified and simulated")
    if axis["spacing"] == "log":
        ax.set_xscale("log")
    save(plt, fig, path)


def frontier_lines(frontier, cases):
    out = []
    for f in frontier["x"]:
        at = f" at {f.get('at_y_key', 'y')} = {fmt(f['at_y'])}" if "at_y" in f else ""
        emp = f["empirical"]
        line = (f"{f['key']}{at}: empirically convergent up to {edge_text(emp, 'upper')}; "
                f"certified on the grid up to {edge_text(f['certified_grid'], 'upper')}")
        if f.get("eps_star") is not None:
            line += f"; epsilon* = {fmt(f['eps_star'])}"
            if f.get("eps_star_admissible") is not None:
                line += f" (largest admissible {fmt(f['eps_star_admissible'])})"
        if f.get("delay_condition") is not None:
            line += f"; delta D_M = 1/e at {fmt(f['delay_condition'])}"
        if "ratio_to_eps_star" in f:
            line += f"; empirical/epsilon* = {fmt(f['ratio_to_eps_star'], 3)}"
        if "ratio_to_delay_condition" in f:
            line += f"; empirical/delay condition = {fmt(f['ratio_to_delay_condition'], 3)}"
        out.append(line)
    out.append(f"cases per point: {cases}; with all of them convergent, a failure rate above "
               f"{fmt(frontier['x'][0]['empirical']['failure_probability_95'], 3)} would have shown "
               f"(95 %, one-sided)")
    return out


def build_doc(j, design, frontier):
    campaign = design["campaign"]
    axes = " x ".join(f"{a['key']} {fmt(a['lo'])}..{fmt(a['hi'])} ({a['count']}, {a['spacing']})"
                      for a in design["axes"])
    doc = Doc()
    doc.h(1, f"Map of {campaign}")
    doc.p(f"Theorem: {design['theorem']}; axes: {axes}; {design['cases_per_point']} cases per "
          f"point; horizon {fmt(design['horizon'])} s; seed {design['seed']}.")
    doc.h(2, "Frontiers")
    doc.bullets(frontier_lines(frontier, design["cases_per_point"]))
    doc.h(2, "Figures")
    doc.image("report/map_region.png", "region", captioned=False)
    doc.image("report/map_conservatism.png", "conservatism", captioned=False)
    doc.p(f"Classification: {j['classification']}.")
    return doc


def main(argv):
    args = entry.folder_args(argv, __doc__)
    j = check_map(read_json(os.path.join(args.dir, "map.json"),
                            "missing (not a map folder: run `esv map` first)"),
                  os.path.join(args.dir, "map.json"))
    csv_path = os.path.join(args.dir, "map.csv")
    rows, header = read_rows(csv_path)
    rows = check_rows(rows, header, csv_path, j["design"])
    design, frontier = j["design"], j["frontier"]
    campaign = design["campaign"]
    out = os.path.join(args.dir, "report")
    os.makedirs(out, exist_ok=True)
    plt = import_pyplot()
    if len(design["axes"]) == 1:
        plot_1d(plt, design, rows, frontier, campaign, os.path.join(out, "map_region.png"))
        plot_conservatism_1d(plt, design, rows, campaign, os.path.join(out, "map_conservatism.png"))
    else:
        plot_2d(plt, design, rows, frontier, campaign, os.path.join(out, "map_region.png"),
                convergent_fraction, "fraction of cases convergent", "viridis", True)
        plot_2d(plt, design, rows, frontier, campaign, os.path.join(out, "map_conservatism.png"),
                lambda r: math.log10(cell(r["conservatism"])) if cell(r["conservatism"]) > 0 else math.nan,
                "log10(refined UB / worst tail)", "magma", False)
    doc = build_doc(j, design, frontier)
    # The map page is the unstyled HTML flavour: text only, each frontier its own paragraph.
    text = doc.markdown() if args.format == "md" else doc.plain_html()
    with open(os.path.join(args.dir, "report." + args.format), "w", encoding="utf-8") as f:
        f.write(text)
    return 0
