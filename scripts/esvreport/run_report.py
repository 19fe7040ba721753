"""Report of an `esv run` results folder: plots (matplotlib, Agg) and a Markdown or HTML page.

Usage: /usr/bin/python3 scripts/report.py DIR [--format md|html]

Reads DIR/summary.json, DIR/cases.csv and what `esv report` computed in C++ beforehand:
DIR/report/report_data.json (the analytic guarantees, the traced case, step-halving reruns) and
the traced case's trajectory digest DIR/report/trajectory_case_<id>.csv. Writes the PNGs into
DIR/report/ and DIR/report.md or DIR/report.html. Normally run by `esv report DIR`.
Errors: one line on stderr, exit status 2.
"""

import math
import os

from . import ReportError, entry
from .checks import optional, require
from .doc import Doc
from .files import WRITTEN_BY_REPORT, read_csv_rows, read_json
from .numbers import column, fmt, num
from .plotting import envelope_panel, import_pyplot, save

FIGURES = {
    "conservatism": "conservatism.png",
    "trajectory": "worst_case_trajectory.png",
    "margin": "worst_case_margin.png",
    "decay": "decay_rate.png",
}


# ---------------------------------------------------------------- checks

def check_quantiles(block, path, where):
    """A statistics block with quantiles [{p, value, ci: [lo, hi]}] (summary.json)."""
    optional(block, path, {"quantiles": "object[]"}, where)
    for k, q in enumerate(block.get("quantiles", [])):
        at = f"{where}.quantiles[{k}]"
        require(q, path, {"p": "number"}, at)
        optional(q, path, {"value": "number?", "ci": "array"}, at)
        if "ci" in q:
            if len(q["ci"]) != 2:
                raise ReportError(f"{path}: {at}.ci: must hold two numbers")
            require({"lo": q["ci"][0], "hi": q["ci"][1]}, path,
                    {"lo": "number?", "hi": "number?"}, f"{at}.ci")


def check_tightness_entry(b, path, where):
    require(b, path, {"figure": "string", "worst_found": "number?", "guaranteed": "number?",
                      "ratio": "number?", "case": "number?"}, where)


def check_summary(s, path):
    """summary.json as the page reads it (a hand-edited file: one line naming the field)."""
    require(s, path, {"statistics": "object"})
    optional(s, path, {"run": "object"})
    if "run" in s:
        optional(s["run"], path, {"cases_per_second": "number?", "wall_seconds": "number?",
                                  "kernel": "string"}, "run")
    st = s["statistics"]
    blocks = {"counts": "object", "audit": "object", "violation_probability": "object",
              "violation_probability_inconclusive_as_failure": "object", "tightness": "object",
              "coordinates": "object[]", "worst_ratio": "object", "worst_cases": "object[]"}
    optional(st, path, blocks, "statistics")
    for k, v in st.get("counts", {}).items():
        require({k: v}, path, {k: "number"}, "statistics.counts")
    optional(st.get("audit", {}), path, {"max_error": "number?"}, "statistics.audit")
    for key in ("violation_probability", "violation_probability_inconclusive_as_failure"):
        optional(st.get(key, {}), path, {"confidence": "number?", "upper_bound": "number?"},
                 f"statistics.{key}")
    tight = st.get("tightness", {})
    if tight:
        require(tight, path, {"coordinates": "object[]"}, "statistics.tightness")
        optional(tight, path, {"envelope": "object"}, "statistics.tightness")
    for k, c in enumerate(tight.get("coordinates", [])):
        at = f"statistics.tightness.coordinates[{k}]"
        require(c, path, {"coordinate": "number"}, at)
        optional(c, path, {"asymptotic": "object", "tail": "object", "decay": "object"}, at)
        for bound in ("asymptotic", "tail", "decay"):
            if c.get(bound):
                check_tightness_entry(c[bound], path, f"{at}.{bound}")
    if tight.get("envelope"):
        check_tightness_entry(tight["envelope"], path, "statistics.tightness.envelope")
    quantiled = ("conservatism", "conservatism_refined", "amplitude", "refined_ub_over_amplitude",
                 "omega_over_amplitude", "decay_rate_over_delta")
    for k, c in enumerate(st.get("coordinates", [])):
        at = f"statistics.coordinates[{k}]"
        optional(c, path, dict({q: "object" for q in quantiled},
                               tail_max_largest="number?", amplitude_status="object"), at)
        for q in quantiled:
            if q in c:
                check_quantiles(c[q], path, f"{at}.{q}")
    if "worst_ratio" in st:
        check_quantiles(st["worst_ratio"], path, "statistics.worst_ratio")
    for k, w in enumerate(st.get("worst_cases", [])):
        require(w, path, {"id": "number", "status": "string", "tag": "string",
                          "worst_ratio": "number?", "worst_coordinate": "number",
                          "worst_time": "number?",
                          "worst_theta_ratio": "number?"}, f"statistics.worst_cases[{k}]")
    return s


def check_cases(rows, path, n):
    """cases.csv's columns that the page reads (esv checked every row before)."""
    need = ["status"] + [f"{c}_{i + 1}" for i in range(n) for c in
                         ("conservatism", "conservatism_refined", "decay_rate", "delta")]
    for c in need:
        if c not in rows[0]:
            raise ReportError(f"{path}: column {c} missing")
    return rows


# ---------------------------------------------------------------- formatting

def quantile_cell(q):
    ci = q.get("ci") or [None, None]
    return f"{fmt(q.get('value'))} [{fmt(ci[0])}, {fmt(ci[1])}]"


def quantile_text(block, p):
    for q in block.get("quantiles", []):
        if abs(q["p"] - p) < 1e-12:
            return quantile_cell(q)
    return "—"


def amplitude_status_text(st):
    if not st:
        return "—"
    return (f"{st.get('converged', 0)} (unconverged: {st.get('unconverged-short', 0)} / "
            f"{st.get('unconverged-transient', 0)} / {st.get('unconverged-drift', 0)})")


# ---------------------------------------------------------------- plots

def finite(values):
    return [v for v in values if math.isfinite(v) and v > 0]


def plot_conservatism(plt, cases, n, path):
    fig, axes = plt.subplots(1, n, figsize=(5.2 * n, 3.8), squeeze=False)
    judged = [r for r in cases if r["status"] in ("pass", "violation", "inconclusive")]
    for i in range(n):
        ax = axes[0][i]
        omega = finite(column(judged, f"conservatism_{i + 1}"))
        refined = finite(column(judged, f"conservatism_refined_{i + 1}"))
        both = omega + refined
        if not both:
            ax.text(0.5, 0.5, "no finite conservatism ratio", ha="center", transform=ax.transAxes)
            continue
        lo, hi = min(both), max(both)
        if hi <= lo:
            hi = lo * 1.01
        bins = [lo * (hi / lo) ** (k / 30) for k in range(31)]
        if omega:
            ax.hist(omega, bins=bins, alpha=0.6, label=f"Ω_{i + 1} / tail max ({len(omega)} cases)")
        if refined:
            ax.hist(refined, bins=bins, alpha=0.6,
                    label=f"refined UB_{i + 1} / tail max ({len(refined)} cases)")
        ax.axvline(1.0, color="red", lw=1, ls="--", label="1 (bound = empirical)")
        ax.set_xscale("log")
        ax.set_xlabel(f"conservatism, coordinate {i + 1}: bound / max |ϑ̃_{i + 1}| on [T_{i + 1}, T_end] (–)")
        ax.set_ylabel("cases")
        ax.set_title(f"Conservatism of the ultimate bound, ϑ_{i + 1}")
        ax.legend(fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
    save(plt, fig, path)


def plot_decay(plt, cases, n, guarantee, path):
    fig, axes = plt.subplots(1, n, figsize=(5.2 * n, 3.6), squeeze=False)
    judged = [r for r in cases if r["status"] in ("pass", "violation", "inconclusive")]
    for i in range(n):
        ax = axes[0][i]
        rate = column(judged, f"decay_rate_{i + 1}")
        delta = column(judged, f"delta_{i + 1}")
        ratio = [a / b for a, b in zip(rate, delta) if math.isfinite(a) and b > 0]
        if not ratio:
            ax.text(0.5, 0.5, "no fitted decay rate", ha="center", transform=ax.transAxes)
        else:
            below = sum(1 for v in ratio if v < 1)
            ax.hist(ratio, bins=30, alpha=0.7, label=f"fitted rate / δ_{i + 1} ({len(ratio)} cases)")
            ax.axvline(1.0, color="red", lw=1, ls="--", label=f"δ_{i + 1}: {below} case(s) below")
            ax.legend(fontsize=8)
        d = num(guarantee["delta"][i])
        ax.set_xlabel(f"empirical decay rate of |ϑ̃_{i + 1}| / δ_{i + 1} (δ_{i + 1} = {fmt(d)} 1/s)")
        ax.set_ylabel("cases")
        ax.set_title(f"Decay rate vs the theorem's δ_{i + 1}")
        ax.grid(True, alpha=0.3)
    save(plt, fig, path)


def plot_trajectory(plt, traj, zoom, n, guarantee, data, path):
    t0, t1 = column(traj, "t_begin"), column(traj, "t_end")
    t = [(a + b) / 2 for a, b in zip(t0, t1)]
    traced = data["traced"]
    fig, axes = plt.subplots(n, 2, figsize=(13, 3.8 * n), squeeze=False,
                             gridspec_kw={"width_ratios": [2.2, 1]})
    refined = guarantee.get("refined_ub")
    scale = num(data["campaign"]["bound_scale"])
    scaled = " × bound_scale" if scale != 1 else ""
    tw = num(traced["row"]["worst_time"])
    for i in range(n):
        ax = axes[i][0]
        om = num(guarantee["Omega"][i]) * scale
        ub = num(refined[i]) * scale if refined else math.nan
        envelope_panel(ax, t, traj, i, num(traced["bucket_width"]), om,
                       [(ub, "tab:green", ":", 1.6, f"refined UB_{i + 1}")],
                       num(guarantee["finite_time_T"][i]), bound_label=scaled,
                       tail_label=" (tail from here)")
        ax.set_ylabel(f"|ϑ̃_{i + 1}|  (ϑ = Uθ coordinates)")
        ax.set_title(f"Case {traced['id']} ({traced['drawn']['tag']}): |ϑ̃_{i + 1}(t)| vs its envelope")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8, loc="lower left", ncol=2, framealpha=0.9)
        # Zoom: every step around the worst time (unbucketed).
        az = axes[i][1]
        if zoom:
            zt = column(zoom, "t")
            az.plot(zt, column(zoom, f"abs_{i + 1}"), color="tab:blue", lw=1,
                    label=f"|ϑ̃_{i + 1}(t)| (every step)")
            az.plot(zt, column(zoom, f"bound_{i + 1}"), color="tab:red", lw=1.6,
                    label=f"B_{i + 1}(t){scaled}")
            az.axvline(num(guarantee["D_M"]), color="purple", ls=":", lw=1,
                       label=f"D_M = {fmt(num(guarantee['D_M']))} s (checks start)")
            if math.isfinite(tw):
                az.axvline(tw, color="black", lw=0.8, ls="--",
                           label=f"worst ratio at t = {fmt(tw)} s (ϑ_{traced['row']['worst_coordinate']})")
            az.set_ylim(bottom=0)
            az.legend(fontsize=7, loc="lower right", framealpha=0.9)
        az.set_xlabel("t (s)")
        az.set_ylabel(f"|ϑ̃_{i + 1}|")
        az.set_title("zoom on the worst envelope ratio")
        az.grid(True, alpha=0.3)
    save(plt, fig, path)


def plot_margin(plt, traj, n, data, path):
    t0, t1 = column(traj, "t_begin"), column(traj, "t_end")
    t = [(a + b) / 2 for a, b in zip(t0, t1)]
    traced = data["traced"]
    fig, axes = plt.subplots(n, 1, figsize=(9, 3.0 * n), squeeze=False, sharex=True)
    for i in range(n):
        ax = axes[i][0]
        margin = column(traj, f"margin_min_{i + 1}")
        diff = column(traj, f"halving_diff_{i + 1}")
        pos = [m if math.isfinite(m) and m > 0 else math.nan for m in margin]
        ax.plot(t, pos, color="tab:red", lw=1.2,
                label=f"margin B_{i + 1}(t) − |ϑ̃_{i + 1}(t)|, min per bucket")
        neg = [t[k] for k, m in enumerate(margin) if math.isfinite(m) and m <= 0]
        if neg:
            ax.plot(neg, [min(p for p in pos if math.isfinite(p)) if any(math.isfinite(p) for p in pos) else 1] * len(neg),
                    "kx", label="margin ≤ 0 (violation)")
        if traced["half_step_run"]:
            d = [v if math.isfinite(v) and v > 0 else math.nan for v in diff]
            ax.plot(t, d, color="tab:gray", lw=0.8,
                    label=f"numerical error: max |ϑ̃_{i + 1}(dt) − ϑ̃_{i + 1}(dt/2)| per bucket")
        ax.set_yscale("log")
        ax.set_ylabel(f"margin, ϑ_{i + 1} (θ units)")
        ax.set_title(f"Case {traced['id']}: distance to the envelope, coordinate {i + 1}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8, loc="center right", framealpha=0.9)
    axes[-1][0].set_xlabel("t (s)")
    save(plt, fig, path)


# ---------------------------------------------------------------- document

def figure_error_line(reruns, key, i):
    """'x at dt, y at dt/2 (case k)' for figure key[i] over the step-halving reruns."""
    parts = []
    for r in reruns:
        a, b = r["at_dt"], r["at_half_dt"]
        va = num(a[key][i]) if isinstance(a[key], list) else num(a[key])
        vb = num(b[key][i]) if isinstance(b[key], list) else num(b[key])
        if math.isfinite(va) and math.isfinite(vb):
            rel = abs(va - vb) / abs(va) if va != 0 else math.nan
            parts.append(f"case {r['id']}: {fmt(va, 8)} → {fmt(vb, 8)} (rel. change {fmt(rel, 2)})")
    return "; ".join(parts) if parts else "not measured"


def build_doc(summary, data, cases, n, rel_dir):
    st = summary["statistics"]
    g = data["guarantee"]
    traced = data["traced"]
    camp = data["campaign"]
    loop = data["loop"]
    reruns = data.get("half_step_reruns", [])
    audit = st.get("audit", {})
    counts = st.get("counts", {})
    doc = Doc()
    doc.h(1, f"esv report: {camp['name']}")
    if camp.get("description"):
        doc.p(camp["description"])
    doc.bullets([
        f"campaign file: `{camp['file']}` (found via {camp['found_via']})",
        f"theorem: {g['theorem']} ({g['variant']} formulas), n = {n}, loop: {loop['kind']}, "
        f"dt = {fmt(loop['dt'], 6)} s, horizon = {fmt(loop['horizon'])} s",
        f"cases: {st.get('cases')} of {st.get('campaign_cases')} (range {summary.get('range')}, "
        f"complete: {summary.get('complete')}), seed {st.get('seed')}, design {st.get('design')}, "
        f"{st.get('extreme_cases', 0)} extreme cases",
        "throughput: " + (f"{fmt(summary['run'].get('cases_per_second'))} cases/s on "
                          f"{summary['run'].get('threads')} threads "
                          f"({fmt(summary['run'].get('wall_seconds'))} s, "
                          f"{summary['run'].get('evaluated_now')} evaluated in the last run"
                          + (f"; kernel `{summary['run']['kernel']}`" if summary["run"].get("kernel")
                             else "") + ")"
                          if "run" in summary else "not recorded"),
    ] + ([f"**bound_scale = {fmt(camp['bound_scale'])}** (test only): every bound below was "
          "multiplied by it before checking"] if camp["bound_scale"] != 1 else [])
      + (["cases.csv ended in a torn line (dropped)"] if data.get("cases_csv_torn_tail") else []))

    doc.h(2, "Verdict")
    doc.table(["status", "cases"], [[k, counts.get(k, 0)] for k in
                                    ("pass", "violation", "diverged", "inconclusive",
                                     "outside-assumptions")])
    vp, vpi = st.get("violation_probability", {}), st.get("violation_probability_inconclusive_as_failure", {})
    doc.p(f"Violation probability (violations + divergences among the covered cases): one-sided "
          f"{fmt(vp.get('confidence'))} Clopper–Pearson upper bound **{fmt(vp.get('upper_bound'))}** "
          f"({vp.get('failures')} of {vp.get('trials')}, inconclusive cases left out); "
          f"{fmt(vpi.get('upper_bound'))} counting inconclusive cases as failures "
          f"({vpi.get('failures')} of {vpi.get('trials')}).")

    tight = st.get("tightness")
    if tight:
        doc.h(2, "Tightness bracket of this run: [worst found, guaranteed]")
        trows = []
        for c in tight["coordinates"]:
            for bound in ("asymptotic", "tail", "decay"):
                b = c.get(bound)
                if b:
                    trows.append([bound, c["coordinate"], b["figure"], fmt(b["worst_found"], 6),
                                  fmt(b["guaranteed"], 6), fmt(b["ratio"]), b["case"]])
        if tight.get("envelope"):
            b = tight["envelope"]
            trows.append(["envelope", "all", b["figure"], fmt(b["worst_found"], 6),
                          fmt(b["guaranteed"], 6), fmt(b["ratio"]), b["case"]])
        doc.table(["bound", "i", "figure", "worst found", "guaranteed", "ratio", "case"], trows)
        doc.p("Over the sampled cases only; `esv falsify` searches the assumed set for worse "
              "(README: \"How tight is the theorem?\").")

    doc.h(2, "Numerical error of the simulated figures")
    aud = (f"{audit.get('audited', 0)} case(s) rerun at dt/2 by `esv run` "
           f"(checks.audit_fraction = {fmt(camp['audit_fraction'])}); largest "
           f"max |ϑ̃(dt) − ϑ̃(dt/2)| = {fmt(audit.get('max_error'))}; "
           f"{audit.get('inconclusive', 0)} inconclusive (audit error above "
           f"{fmt(camp['audit_tolerance'])} × margin)")
    items = [f"Campaign audit: {aud}."]
    if loop["kind"] != "continuous-sine":
        items.append("Sampled-data loop: the simulation is exact between samples (no integration "
                     "step), so there is no step to halve; figures carry rounding error only.")
    else:
        items.append(
            f"`esv report` reran {len(reruns)} case(s) at dt/2 with every check (the extremes the "
            "figures below depend on): " +
            "; ".join(f"case {r['id']} ({r['why']})" for r in reruns) + ".")
        items.append(
            f"Traced case {traced['id']}: max |ϑ̃_i(dt) − ϑ̃_i(dt/2)| over the run = "
            + ", ".join(fmt(v) for v in traced["halving_max"]) + "; over the tail [T_i, T_end] = "
            + ", ".join(fmt(v) for v in traced["halving_tail_max"]) +
            f"; smallest margin {fmt(traced['resimulated_min_margin'])} at dt, "
            f"{fmt(traced['min_margin_half_step'])} at dt/2.")
    r_csv, r_sim = num(traced["row"]["worst_ratio"]), num(traced["resimulated_worst_ratio"])
    items.append(f"Reproduction: the traced case's worst envelope ratio is {fmt(r_csv, 12)} in "
                 f"cases.csv and {fmt(r_sim, 12)} re-simulated for this report"
                 + (" (identical)." if r_csv == r_sim else " (**they differ**: the results "
                                                              "folder and this campaign file may not match)."))
    doc.bullets(items)
    if reruns:
        rows = []
        for key, label in (("worst_ratio", "worst envelope ratio"),):
            rows.append([label, "—", figure_error_line(reruns, key, 0)])
        for i in range(n):
            for key, label in (("tail_max", "tail max |ϑ̃_{}|"), ("conservatism", "Ω_{} / tail max"),
                               ("conservatism_refined", "refined UB_{} / tail max"),
                               ("decay_rate", "decay rate of ϑ̃_{} (1/s)")):
                rows.append([label.format(i + 1), i + 1, figure_error_line(reruns, key, i)])
        doc.table(["figure", "coordinate", "at dt → at dt/2 (step halving)"], rows)

    doc.h(2, "Guarantees beside the empirical figures")
    eps_line = (f"ε = {fmt(g['epsilon'], 6)} s ({g['epsilon_source']}"
                + (f", q = {g['q']}" if g.get("q") is not None else "") + "); "
                f"ε* = {fmt(g.get('epsilon_star'), 6)} s"
                + (f" (largest admissible ≤ ε*: {fmt(g['epsilon_star_admissible'], 6)} s)"
                   if g.get("epsilon_star_admissible") is not None else "")
                + f"; D_M = {fmt(g['D_M'])} s; ΔΩ_i = {fmt(g['finite_time_margin'])} Ω_i (Remark 2)")
    doc.p(eps_line)
    header = ["", *[f"coordinate {i + 1}" for i in range(n)]]
    coords = st.get("coordinates", [])
    cget = lambda i, k: coords[i].get(k, {}) if i < len(coords) else {}
    ref = g.get("refined_ub")
    rows = [
        ["**analytic**"] + [""] * n,
        ["σ̄0_i (initial box)"] + [fmt(v) for v in g["sigma0"]],
        ["δ_i decay rate (1/s)"] + [fmt(v) for v in g["delta"]],
        ["Ω_i ultimate bound"] + [fmt(v) for v in g["Omega"]],
        ["Ω_i + ΔΩ_i (checked on the tail)"] + [fmt(v) for v in g["tail_bound"]],
        ["refined UB_i (Remark 3)"] + ([fmt(v) for v in ref] if ref else ["not computed"] * n),
        ["T_i tail start (s, Remark 2)"] + [fmt(v) for v in g["finite_time_T"]],
        ["**empirical**"] + [""] * n,
        ["largest tail max of |ϑ̃_i| over the cases"] +
        [fmt(coords[i].get("tail_max_largest")) if i < len(coords) else "—" for i in range(n)],
    ]
    for key, label in (("conservatism", "Ω_i / tail max"),
                       ("conservatism_refined", "refined UB_i / tail max"),
                       ("amplitude", "asymptotic amplitude A_i = lim sup |ϑ̃_i|"),
                       ("refined_ub_over_amplitude", "refined UB_i / A_i"),
                       ("omega_over_amplitude", "Ω_i / A_i"),
                       ("decay_rate_over_delta", "fitted decay rate / δ_i")):
        for p, pname in ((0.0, "min"), (0.05, "5%"), (0.5, "median"), (0.95, "95%"), (1.0, "max")):
            rows.append([f"{label}, {pname} [95% CI]"] +
                        [quantile_text(cget(i, key), p) for i in range(n)])
    rows.append(["A_i converged (cases; else unconverged: short / transient / drift)"] +
                [amplitude_status_text(coords[i].get("amplitude_status", {}))
                 if i < len(coords) else "—" for i in range(n)])
    rows.append(["`rate below δ` (cases with fitted rate < δ_i, of fitted)"] +
                [f"{coords[i].get('rate_below_delta')} of {coords[i].get('rate_fitted')}"
                 if i < len(coords) else "—" for i in range(n)])
    doc.table(header, rows)
    wr = st.get("worst_ratio", {})
    doc.p("Worst envelope ratio max_t |ϑ̃_i(t)| / B_i(t) over the judged cases (≥ 1 is a violation): "
          + ", ".join(f"{n_}: {quantile_text(wr, p)}" for p, n_ in
                      ((0.5, "median"), (0.95, "95%"), (1.0, "max"))) + ". "
          "Quantiles with 95% bootstrap percentile intervals "
          f"({wr.get('bootstrap_replicates', '?')} replicates). A fitted rate below δ_i is not a "
          "violation: the theorem bounds attraction to the box, |ϑ̃_i(t)| < c e^(−δ_i t) + Ω_i, "
          "and the envelope is the verdict.")

    doc.h(2, "Figures")
    doc.image(f"{rel_dir}/{FIGURES['conservatism']}",
              "Figure 1: conservatism distribution per coordinate — Ω_i and refined UB_i over the "
              "largest |ϑ̃_i| on the tail [T_i, T_end] (log scale)")
    d = traced["drawn"]
    doc.image(f"{rel_dir}/{FIGURES['trajectory']}",
              f"Figure 2: traced case {traced['id']} ({d['tag']}; worst envelope ratio "
              f"{fmt(r_csv)} at t = {fmt(num(traced['row']['worst_time']))} s, coordinate "
              f"{traced['row']['worst_coordinate']}) — |ϑ̃_i(t)| against its envelope B_i(t) and Ω_i")
    doc.image(f"{rel_dir}/{FIGURES['margin']}",
              f"Figure 3: margin B_i(t) − |ϑ̃_i(t)| of case {traced['id']} over time, with the "
              "step-halving difference")
    doc.image(f"{rel_dir}/{FIGURES['decay']}",
              "Figure 4: fitted decay rate over δ_i, with the `rate below δ` count")
    doc.p(f"Traced case {traced['id']}: θ* = {[fmt(v) for v in d['theta_star']]}, Q* = "
          f"{fmt(d['Q_star'])}, H = {d['H']}, θ̂0 = {[fmt(v) for v in d['theta_hat0']]}, ΔD: "
          f"{d['delay']['kind']} (amplitude {fmt(d['delay']['amplitude'])} ρ, ν = "
          f"{fmt(d['delay']['nu'])} rad/s, φ = {fmt(d['delay']['phi'])}). Its trajectory digest "
          f"is {rel_dir}/{traced['trajectory_csv']} ({traced['buckets']} buckets of "
          f"{fmt(traced['bucket_width'])} s; extremes per bucket, so no step is hidden).")

    worst = st.get("worst_cases", [])
    if worst:
        doc.h(2, "Worst cases (envelope ratio)")
        doc.table(["id", "status", "tag", "worst ratio", "coordinate", "time (s)", "θ-box ratio"],
                  [[w["id"], w["status"], w["tag"], fmt(w["worst_ratio"], 6), w["worst_coordinate"],
                    fmt(w["worst_time"]), fmt(w["worst_theta_ratio"], 6)] for w in worst])
    if g.get("warnings"):
        doc.h(2, "Warnings of the bounds engine")
        doc.bullets(g["warnings"])
    return doc


def main(argv):
    args = entry.folder_args(argv, __doc__)
    d = args.dir
    if not os.path.isdir(d):
        raise ReportError(f"{d}: no such results folder")
    summary = check_summary(read_json(os.path.join(d, "summary.json"), WRITTEN_BY_REPORT),
                            os.path.join(d, "summary.json"))
    data = read_json(os.path.join(d, "report", "report_data.json"), WRITTEN_BY_REPORT)
    n = int(data["guarantee"]["n"])
    cases = check_cases(read_csv_rows(os.path.join(d, "cases.csv")), os.path.join(d, "cases.csv"), n)
    traj = read_csv_rows(os.path.join(d, "report", data["traced"]["trajectory_csv"]))
    plt = import_pyplot()
    out = os.path.join(d, "report")
    plot_conservatism(plt, cases, n, os.path.join(out, FIGURES["conservatism"]))
    zoom_path = os.path.join(d, "report", data["traced"]["zoom_csv"])
    zoom = read_csv_rows(zoom_path) if data["traced"].get("zoom_steps") else []
    plot_trajectory(plt, traj, zoom, n, data["guarantee"], data,
                    os.path.join(out, FIGURES["trajectory"]))
    plot_margin(plt, traj, n, data, os.path.join(out, FIGURES["margin"]))
    plot_decay(plt, cases, n, data["guarantee"], os.path.join(out, FIGURES["decay"]))
    doc = build_doc(summary, data, cases, n, "report")
    path = os.path.join(d, f"report.{args.format}")
    text = doc.markdown() if args.format == "md" else doc.html(f"esv report: {data['campaign']['name']}")
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    return 0

