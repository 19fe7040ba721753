"""Report of an `esv falsify` folder: figures (matplotlib, Agg) and a Markdown or HTML page.

Usage: /usr/bin/python3 scripts/report_falsify.py DIR [--format md|html]

Reads DIR/falsify.json and DIR/trace.csv (written by `esv falsify`) and what `esv report DIR`
computed in C++ beforehand: DIR/report/falsify_data.json with, per traced case (each objective's
worst case found by the search, and the paper's nominal case), its trajectory digest, zoom and
Delta D(t) CSVs. Writes DIR/report/falsify_convergence.png (best so far against simulations, the
search beside random sampling, the paper's case and the bound), DIR/report/falsify_delay.png (the
worst Delta D(t) found against +-rho), DIR/report/falsify_kernel.png (one period of the linear
response and the computed worst Delta D, when falsify.json has one),
DIR/report/falsify_trajectory_<label>.png (the worst
trajectories against their envelopes and bounds) and DIR/report.md or DIR/report.html.
A folder of `esv falsify --outside` (DIR/outside.json) gets DIR/report/outside.png (the worst
break score against each bound's inflation factor, the certified range shaded) and its tables.
Normally run by `esv report DIR`. Errors: one line on stderr, exit status 2.
"""

import csv
import math
import os

from . import ReportError, entry
from .checks import require
from .doc import Doc
from .files import WRITTEN_BY_REPORT, read_csv_rows, read_json, read_lines
from .numbers import column, fmt, num
from .plotting import envelope_panel, import_pyplot, save

# What each objective's value is, and its sense (falsify.json "sense").
OBJECTIVE_TEXT = {
    "asymptotic": "max_i A_i / refined UB_i (lim sup of the error against Remark 3's bound)",
    "tail": "max_i max_{t >= T_i} |ϑ̃_i| / (Ω_i + ΔΩ_i) (the finite-time statement)",
    "envelope": "max_i max_{t >= D_M + ε} |ϑ̃_i| / B_i(t) (the transient envelope)",
    "decay": "min_i fitted decay rate / δ_i (smaller: slower than guaranteed)",
}


def read_trace(path):
    """trace.csv -> {(objective, method): [(simulations, best)]}."""
    rows = list(csv.DictReader(read_lines(path, "missing (not a falsify folder: run `esv falsify` "
                                              "first)")))
    out = {}
    for line, r in enumerate(rows, start=2):
        for col in ("objective", "method", "simulations", "best"):
            if r.get(col) is None:
                raise ReportError(f"{path}: line {line}: column {col} missing")
        try:
            best, sims = float(r["best"]), int(r["simulations"])
        except ValueError:
            raise ReportError(f"{path}: line {line}: simulations and best must be numbers")
        if math.isfinite(best):  # nan: no case of this method had a value yet
            out.setdefault((r["objective"], r["method"]), []).append((sims, best))
    return out


def check_falsify(falsify, path):
    """falsify.json as the page reads it (a hand-edited file: one line naming the field)."""
    require(falsify, path, {"campaign": "string", "theorem": "string", "epsilon": "number?",
                            "rho": "number?", "horizon": "number", "budget": "number",
                            "seed": "number", "restarts": "number", "simulations": "number",
                            "guarantee": "object", "objectives": "object[]"})
    for k, o in enumerate(falsify["objectives"]):
        require(o, path, {"objective": "string", "search": "object", "random": "object"},
                f"objectives[{k}]")
    return falsify


def check_outside(outside, path):
    require(outside, path, {"campaign": "string", "sweeps": "object[]"})
    for k, sw in enumerate(outside["sweeps"]):
        require(sw, path, {"bound": "string", "max_factor": "number", "steps": "object[]",
                           "certified_up_to": "number?"}, f"sweeps[{k}]")
        for m, st in enumerate(sw["steps"]):
            require(st, path, {"factor": "number", "certified": "bool", "broke": "bool"},
                    f"sweeps[{k}].steps[{m}]")
    return outside


def plot_convergence(plt, falsify, trace, path):
    objs = falsify["objectives"]
    fig, axes = plt.subplots(len(objs), 1, figsize=(9, 3.2 * len(objs)), squeeze=False)
    for k, o in enumerate(objs):
        ax = axes[k][0]
        name = o["objective"]
        if not any(trace.get((name, m)) for m in ("search", "random")):
            ax.text(0.5, 0.5, f"{name}: no case gave a value (e.g. every A_i unconverged)",
                    ha="center", va="center", transform=ax.transAxes)
            ax.set_axis_off()
            continue
        for method, colour in (("search", "tab:red"), ("random", "tab:blue")):
            pts = trace.get((name, method), [])
            if not pts:
                continue
            xs = [p[0] for p in pts]
            ys = [p[1] for p in pts]
            # Best so far is a step function: it holds until the next improvement.
            ax.step(xs, ys, where="post", color=colour, lw=1.6,
                    label=f"{method}: best {fmt(o[method].get('best_value'))} after "
                          f"{o[method].get('simulations')} simulations")
        paper = num(o.get("paper_value"))
        if math.isfinite(paper):
            ax.axhline(paper, color="black", ls="--", lw=1,
                       label=f"paper's case (ΔD = ρ sin t): {fmt(paper)}")
        centred = num(o.get("paper_centred_value"))
        if math.isfinite(centred):
            ax.axhline(centred, color="gray", ls="-.", lw=1,
                       label=f"paper's case started at θ*: {fmt(centred)}")
        if name != "decay":
            ax.axhline(1.0, color="tab:green", ls=":", lw=1.4, label="the bound (1 = violated)")
        ax.set_xscale("log")
        ax.set_xlabel("simulations")
        ax.set_ylabel(name)
        ax.set_title(f"{name}: {OBJECTIVE_TEXT.get(name, '')}", fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8, framealpha=0.9)
    save(plt, fig, path)


def plot_delay(plt, data, folder, path):
    rho = num(data["rho"])
    traces = data["traces"]
    fig, axes = plt.subplots(len(traces), 1, figsize=(10, 2.4 * len(traces)), squeeze=False)
    for k, tr in enumerate(traces):
        ax = axes[k][0]
        rows = read_csv_rows(os.path.join(folder, tr["delay_csv"]))
        t = column(rows, "t")
        d = [v / rho if rho > 0 else 0.0 for v in column(rows, "delta_D")]
        ax.plot(t, d, color="tab:purple", lw=1)
        ax.axhline(1.0, color="black", ls=":", lw=1)
        ax.axhline(-1.0, color="black", ls=":", lw=1)
        ax.set_ylim(-1.15, 1.15)
        ax.set_ylabel("ΔD(t) / ρ")
        what = what_of(tr)
        ax.set_title(f"{what}: case {tr['id']} ({tr['tag']}, {tr['delay_kind']}), "
                     f"ρ = {fmt(rho)} s", fontsize=9)
        ax.grid(True, alpha=0.3)
        ax.set_xlabel(f"t (s): the last {fmt(num(tr['delay_window']))} s of the horizon")
    save(plt, fig, path)


PAPER_TEXT = {"paper": "paper's nominal case", "paper_centred": "paper's case started at θ*"}


def what_of(tr):
    return PAPER_TEXT.get(tr["method"], f"worst {tr['objective']} case found")


def evaluation_of(falsify, tr):
    if tr["method"] in PAPER_TEXT:
        return falsify[tr["method"]]
    for o in falsify["objectives"]:
        if o["objective"] == tr["objective"]:
            return o["search"]["best"]
    raise ReportError(f"falsify.json: no objective {tr['objective']}")


def plot_trajectory(plt, falsify, data, tr, folder, path):
    traj = read_csv_rows(os.path.join(folder, tr["trajectory_csv"]))
    g = falsify["guarantee"]
    n = len(g["Omega"])
    ev = evaluation_of(falsify, tr)
    t = [(a + b) / 2 for a, b in zip(column(traj, "t_begin"), column(traj, "t_end"))]
    fig, axes = plt.subplots(n, 1, figsize=(10, 3.4 * n), squeeze=False)
    for i in range(n):
        ax = axes[i][0]
        ub = num(g["refined_ub"][i]) if g.get("refined_ub") else math.nan
        amp = num(ev["amplitude"][i]) if ev.get("amplitude") else math.nan
        envelope_panel(ax, t, traj, i, num(tr["bucket_width"]), num(g["Omega"][i]),
                       [(ub, "tab:green", ":", 1.6, f"refined UB_{i + 1}"),
                        (amp, "tab:orange", "-", 1.2, f"A_{i + 1}")],
                       num(g["tail_start"][i]), bound_lw=1.4)
        ax.set_ylabel(f"|ϑ̃_{i + 1}|")
        what = what_of(tr)
        ax.set_title(f"{what}: case {tr['id']} ({tr['tag']})", fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, loc="lower left", ncol=3, framealpha=0.9)
    save(plt, fig, path)


def replay_line(tr):
    saved, again = num(tr["worst_ratio_saved"]), num(tr["worst_ratio_replayed"])
    half = num(tr["worst_ratio_half_step"])
    same = "equal" if saved == again else f"differs by {fmt(abs(saved - again), 3)}"
    err = [num(v) for v in tr.get("halving_tail_max", [])]
    err_text = (", step-halving error over the tails " + ", ".join(fmt(v, 3) for v in err)
                if tr["half_step_run"] and err else " (sampled loop: exact between samples)")
    return (f"`{tr['counterexample']}`: worst envelope ratio saved {fmt(saved, 10)}, replayed "
            f"{fmt(again, 10)} ({same}); at dt/2 {fmt(half, 10)}{err_text}")


def computed_of(falsify):
    """The asymptotic objective's computed worst ΔD (falsify.json "computed"), or None."""
    for o in falsify["objectives"]:
        c = o.get("computed")
        if o["objective"] == "asymptotic" and isinstance(c, dict) and c.get("coordinates"):
            return c
    return None


def plot_kernel(plt, computed, period, path):
    """One period of the linear response at the worst phase, g_i(m*, bin), and ΔD*_i."""
    coords = computed["coordinates"]
    fig, axes = plt.subplots(len(coords), 1, figsize=(7.5, 2.6 * len(coords)), squeeze=False)
    for ax, c in zip(axes[:, 0], coords):
        k = c["kernel"]
        bins = k["bins"]
        g = [num(v) for v in k["response_per_bin"]]
        s = [(j + 0.5) * period / bins for j in range(bins)]
        ax.bar(s, g, width=period / bins * 0.9, color="tab:blue",
               label=f"response of ϑ̃_{c['coordinate']} at the worst phase to ρ on each bin")
        ax.set_ylabel("per ρ on the bin")
        ax.set_xlim(0, period)
        ax2 = ax.twinx()
        ax2.step([0] + [(j + 1) * period / bins for j in range(bins)],
                 [k["worst_levels"][0]] + list(k["worst_levels"]), where="pre", color="tab:red",
                 label=f"ΔD*_{c['coordinate']} / ρ")
        ax2.set_ylim(-1.3, 1.3)
        ax2.set_ylabel("ΔD* / ρ")
        ax.set_title(f"coordinate {c['coordinate']}: {c['switches_per_period']} switches per period",
                     fontsize=9)
        h1, l1 = ax.get_legend_handles_labels()
        h2, l2 = ax2.get_legend_handles_labels()
        ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="lower left")
    axes[-1, 0].set_xlabel("phase of the period (s)")
    save(plt, fig, path)


def computed_section(doc, computed):
    doc.h(2, "The computed worst ΔD: a two-sided bracket")
    plants = computed["outer_candidates"]
    doc.p(f"{computed['method']}: {plants} plant{'' if plants == 1 else 's'}, "
          f"{computed['simulations']} simulations ({computed['kernel_simulations']} for the final "
          f"bracket, {computed['bins']} bins per period). Per coordinate the worst A_i over every "
          "|ΔD| ≤ ρ at that plant lies in [lower, upper]: lower is A_i of ΔD*_i simulated in the "
          "full loop (judged as `esv run` judges, or its settled last period); upper is the "
          "first-order worst over every |ΔD| ≤ ρ plus the estimated binning, horizon and "
          "second-order remainders (an estimate, not a proof).")
    rows = []
    for c in computed["coordinates"]:
        r = c["remainders"]
        rows.append([c["coordinate"], fmt(num(c["lower"]), 6), fmt(num(c["upper"]), 6),
                     f"{100 * num(c['width']):.2f}%" if num(c["width"]) is not None else "-",
                     c["lower_source"], fmt(num(c["bound"]), 6),
                     f"[{fmt(num(c['lower_over_bound']), 4)}, {fmt(num(c['upper_over_bound']), 4)}]",
                     fmt(num(c["step_error"]), 2), fmt(num(r["binning"]), 2),
                     fmt(num(r["truncation"]), 2), fmt(num(r["second_order"]), 2),
                     c["switches_per_period"], c.get("counterexample", "-")])
    doc.table(["i", "lower", "upper", "width", "lower from", "refined UB_i", "ratio range",
               "step error", "binning", "horizon", "second order", "switches / period",
               "ΔD*_i case"], rows)


def build_doc(falsify, data, figures):
    doc = Doc()
    doc.h(1, f"How tight is the theorem? {falsify['campaign']}")
    doc.p(f"`esv falsify`: theorem {falsify['theorem']}, ε = {fmt(num(falsify['epsilon']))}, "
          f"ρ = {fmt(num(falsify['rho']))} s, horizon {fmt(num(falsify['horizon']))} s; budget "
          f"{falsify['budget']} simulations per method and objective, seed {falsify['seed']}, "
          f"{falsify['restarts']} restarts; {falsify['simulations']} simulations in all"
          + (" (**interrupted**: the best so far)" if falsify.get("interrupted") else "") + ".")
    rows = []
    for o in falsify["objectives"]:
        s, r = o["search"], o["random"]
        rows.append([o["objective"], o["sense"], fmt(num(s.get("best_value"))),
                     fmt(num(r.get("best_value"))), fmt(num(o.get("paper_value"))),
                     fmt(num(o.get("paper_centred_value"))),
                     fmt(num(o.get("search_over_random")), 3), fmt(num(o.get("search_over_paper")), 3),
                     s.get("family", "-"), s.get("first_falsified_at", -1),
                     r.get("first_falsified_at", -1)])
    doc.h(2, "Search against random sampling and the paper's case")
    doc.table(["objective", "sense", "search", "random", "paper", "paper from θ*", "search / random",
               "search / paper", "ΔD family", "search: sims to first falsification",
               "random: sims to first falsification"], rows)
    doc.p("A value ≥ 1 falsifies the statement (asymptotic, tail, envelope); -1: never. The paper's "
          "case starts |ϑ̃(D_M)| at σ̄0, so its A_i may stay unconverged ('-') within the horizon.")
    fr = falsify.get("falsification")
    if fr and len(fr.get("seeds", [])) > 1:
        doc.h(2, f"Falsification rate over {len(fr['seeds'])} seeds (ARCH-COMP style)")
        frows = []
        for o in fr["objectives"]:
            if not o["applies"]:
                continue
            for method in ("search", "random"):
                m = o[method]
                lo, hi = m["rate_ci95"]
                frows.append([o["objective"], method, f"{m['falsified']}/{m['runs']}",
                              f"[{fmt(num(lo), 3)}, {fmt(num(hi), 3)}]",
                              fmt(num(m["mean_simulations_to_first"])),
                              fmt(num(m["median_simulations_to_first"]))])
        doc.table(["objective", "method", "falsified", "95% CI (Clopper–Pearson)",
                   "mean sims to first", "median sims to first"], frows)
        doc.p(f"Seeds {fr['seeds'][0]}–{fr['seeds'][-1]}; {fr['definition']}. The cases and "
              "curves below are the first seed's.")
    computed = computed_of(falsify)
    if computed:
        computed_section(doc, computed)
    doc.h(2, "Tightness brackets: [worst found, guaranteed]")
    brows = []
    for o in falsify["objectives"]:
        for b in o["search"].get("tightness", []):
            brows.append([o["objective"], b["coordinate"], b["figure"], fmt(num(b["worst_found"]), 6),
                          fmt(num(b["guaranteed"]), 6), fmt(num(b["ratio"]), 4)])
    doc.table(["objective", "i", "figure", "worst found", "guaranteed", "ratio"], brows)
    doc.p("The guarantee is at least 1/ratio times larger than anything the search reached inside "
          "the assumptions: the conservatism that no sampling of the assumed set can beat.")
    doc.h(2, "Figures")
    for path, caption in figures:
        doc.image(path, caption)
    doc.h(2, "Replays and numerical error")
    doc.bullets([replay_line(tr) for tr in data["traces"]])
    return doc


def plot_outside(plt, outside, path):
    sweeps = outside["sweeps"]
    fig, axes = plt.subplots(len(sweeps), 1, figsize=(9, 3.4 * len(sweeps)), squeeze=False)
    for k, sw in enumerate(sweeps):
        ax = axes[k][0]
        steps = sorted((s for s in sw["steps"] if s["simulated"]), key=lambda s: s["factor"])
        xs = [s["factor"] for s in steps]
        ys = [num(s["worst_break_score"]) for s in steps]
        ax.plot(xs, ys, color="gray", lw=0.8)
        for s, y in zip(steps, ys):
            ax.plot([s["factor"]], [y], "o", color="tab:red" if s["broke"] else "tab:blue")
        ax.plot([], [], "o", color="tab:blue", label="no break found (worst score)")
        ax.plot([], [], "o", color="tab:red", label="broke")
        ax.axhline(1.0, color="black", ls=":", lw=1, label="break score 1: broken")
        up = num(sw["certified_up_to"])
        if math.isfinite(up):
            ax.axvspan(1.0, up, color="tab:green", alpha=0.15,
                       label=f"the theorem certifies (to ×{fmt(up)})")
        ax.set_xscale("log")
        ax.set_xlabel(f"factor on {sw['bound']}")
        ax.set_ylabel("worst break score")
        ax.set_title(f"{sw['bound']} × [1, {fmt(num(sw['max_factor']))}]: first break at "
                     f"×{fmt(num(sw['breaks_at']))}, none found at ×{fmt(num(sw['holds_to']))}",
                     fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8, framealpha=0.9)
    save(plt, fig, path)


def outside_doc(outside):
    doc = Doc()
    doc.h(1, f"Beyond the assumptions: {outside['campaign']}")
    doc.p(f"`esv falsify --outside`: theorem {outside['theorem']}; {outside['budget']} simulations "
          f"per factor searched, {outside['steps']} grid factors and {outside['bisections']} "
          f"bisections per bound, seed {outside['seed']}. Break score: {outside['break_score']}.")
    rows = []
    for sw in outside["sweeps"]:
        rows.append([sw["bound"], f"×{fmt(num(sw['max_factor']))}",
                     f"×{fmt(num(sw['certified_up_to']))}",
                     f"×{fmt(num(sw['stops_certifying_at']))}: {sw['stop_reason'] or '-'}",
                     f"×{fmt(num(sw['breaks_at']))}", f"×{fmt(num(sw['holds_to']))}"])
    doc.table(["bound", "range", "theorem certifies to", "stops certifying at", "loop first broke at",
               "no break found at"], rows)
    doc.p("\"No break found\" is the search's answer with its budget, not a proof.")
    for sw in outside["sweeps"]:
        doc.h(2, f"{sw['bound']}: every factor searched")
        doc.table(["factor", "certified", "simulations", "worst break score", "worst outcome",
                   "broke", "how", "first break at"],
                  [[fmt(num(s["factor"])), s["certified"], s["simulations"],
                    fmt(num(s["worst_break_score"])), s.get("worst_outcome", "-"), s["broke"],
                    s.get("worst_break") or "-", s["first_break_at"]]
                   for s in sorted(sw["steps"], key=lambda s: s["factor"])])
    doc.h(2, "Figure")
    doc.image("report/outside.png", "Worst break score against the inflation factor")
    return doc


def main_outside(d, fmt_name, plt, outside):
    out = os.path.join(d, "report")
    os.makedirs(out, exist_ok=True)
    plot_outside(plt, outside, os.path.join(out, "outside.png"))
    doc = outside_doc(outside)
    text = doc.markdown() if fmt_name == "md" else doc.html(f"esv outside: {outside['campaign']}")
    with open(os.path.join(d, f"report.{fmt_name}"), "w", encoding="utf-8") as f:
        f.write(text)
    return 0


def main(argv):
    args = entry.folder_args(argv, __doc__)
    d = args.dir
    if not os.path.isdir(d):
        raise ReportError(f"{d}: no such results folder")
    # The inputs first: a malformed file is refused whether or not matplotlib is there.
    if os.path.exists(os.path.join(d, "outside.json")):
        outside = check_outside(read_json(os.path.join(d, "outside.json"), WRITTEN_BY_REPORT),
                                os.path.join(d, "outside.json"))
        return main_outside(d, args.format, import_pyplot(), outside)
    falsify = check_falsify(read_json(os.path.join(d, "falsify.json"), WRITTEN_BY_REPORT),
                            os.path.join(d, "falsify.json"))
    data = read_json(os.path.join(d, "report", "falsify_data.json"), WRITTEN_BY_REPORT)
    trace = read_trace(os.path.join(d, "trace.csv"))
    plt = import_pyplot()
    out = os.path.join(d, "report")
    figures = []
    plot_convergence(plt, falsify, trace, os.path.join(out, "falsify_convergence.png"))
    figures.append(("report/falsify_convergence.png",
                    "Best so far against simulations: the search and random sampling"))
    if any(tr["delay_kind"] != "none" for tr in data["traces"]):
        plot_delay(plt, data, out, os.path.join(out, "falsify_delay.png"))
        figures.append(("report/falsify_delay.png", "The worst ΔD(t) found, against ±ρ"))
    computed = computed_of(falsify)
    if computed:
        plot_kernel(plt, computed, num(computed["period"]), os.path.join(out, "falsify_kernel.png"))
        figures.append(("report/falsify_kernel.png",
                        "One period of the linear response at the worst phase and the computed "
                        "worst ΔD*_i"))
    for tr in data["traces"]:
        name = f"falsify_trajectory_{tr['label']}.png"
        plot_trajectory(plt, falsify, data, tr, out, os.path.join(out, name))
        figures.append((f"report/{name}", f"|ϑ̃_i(t)| of the {what_of(tr)} against its envelope "
                                          "and bounds"))
    doc = build_doc(falsify, data, figures)
    path = os.path.join(d, f"report.{args.format}")
    text = doc.markdown() if args.format == "md" else doc.html(f"esv falsify: {falsify['campaign']}")
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    return 0

