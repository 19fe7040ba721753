"""Generate results/paper/TIGHTNESS.md: how tight the theorem is on the paper's examples.

Usage: /usr/bin/python3 scripts/make_tightness.py [--esv build/release/esv] [--threads N]
       [--budget N] [--only NAME ...] [--out results/paper/TIGHTNESS.md]
       [--folders results/falsify] [--reuse]

Runs `esv falsify CAMPAIGN --objective asymptotic --inner both --budget N --out FOLDER` for every
example in EXAMPLES below (an argument vector, never a shell), or with --reuse reads the folders a
previous run left, and writes TIGHTNESS.md from their falsify.json: per example and coordinate the
computed two-sided bracket of the worst A_i over every |ΔD| <= ρ (the bilevel search, where the
loop has a ΔD) against the refined UB_i, and beside it the family search's and random sampling's
best at the same budget and the paper's own ΔD = ρ sin t case.
Errors: one line on stderr, exit status 2.
"""

import argparse
import os
import platform
import subprocess
import time

from . import ReportError
from .files import read_json
from .numbers import fmt_g as fmt

# What the script refuses on one line: its own checks, and a folder or esv it cannot use.
REFUSALS = (ReportError, OSError)

# name, campaign, --horizon (or None: the file's), what it shows
EXAMPLES = [
    ("ex3_2_theorem1", "campaigns/paper/ex3_2_theorem1.toml", None,
     "Example 3.2, Theorem 1 (2-D, sine dither, delay perturbation)"),
    # delta = |k| h_m = 0.003: the transient test needs ~2,700 s before the amplitude's window.
    ("ex3_1_corollary2", "campaigns/paper/ex3_1_corollary2.toml", 3000,
     "Example 3.1, Corollary 2 (1-D, sine dither, h in [1, 3])"),
    ("ex3_3_uncertain", "campaigns/paper/ex3_3_uncertain.toml", None,
     "Example 3.3, Theorem 1 (2-D, sine dither, kappa = 0.2, a maximum)"),
    ("ex4_3_uncertain", "campaigns/paper/ex4_3_uncertain.toml", None,
     "Example 4.3, Theorem 2 (2-D sampled data, square dither, kappa = 0.2; no Delta D)"),
]


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def run_falsify(esv, campaign, folder, budget, threads, horizon):
    argv = [esv, "falsify", campaign, "--objective", "asymptotic", "--inner", "both", "--budget",
            str(budget), "--out", folder, "--force"]
    if threads:
        argv += ["--threads", str(threads)]
    if horizon:
        argv += ["--horizon", str(horizon)]
    t0 = time.monotonic()
    r = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        raise ReportError(f"{' '.join(argv)}: exit {r.returncode}: "
                             f"{(r.stderr.strip().splitlines() or [''])[-1]}")
    return time.monotonic() - t0


def load(folder):
    return read_json(os.path.join(folder, "falsify.json"),
                     "missing (run without --reuse, or `esv falsify`, first)")


def pct(v):
    return "-" if v is None else f"{100 * v:.2f}%"


def section(name, what, j, wall):
    o = next((x for x in j["objectives"] if x["objective"] == "asymptotic"), None)
    if o is None:
        raise ReportError(f"{name}: falsify.json has no asymptotic objective")
    computed = o.get("computed")
    lines = [f"## {name}: {what}", ""]
    lines.append(f"epsilon = {fmt(j['epsilon'])}, rho = {fmt(j['rho'])}, horizon = "
                 f"{fmt(j['horizon'])} s, budget {j['budget']} simulations per method, kernel "
                 f"{j.get('kernel', '-')}" + (f", {wall:.0f} s wall" if wall is not None else "")
                 + ".")
    lines.append("")
    search = o["search"].get("tightness", [])
    rnd = o["random"].get("tightness", [])
    # The paper's ΔD from the optimum (its A_i converges; from the file's start it often does not).
    centred = j.get("paper_centred", j["paper"])
    paper = centred.get("amplitude", [])
    if computed:
        lines.append("| coordinate | computed worst A_i over every \\|ΔD\\| <= ρ: [lower, upper] "
                     "(width) | refined UB_i | A_i / UB_i | ΔD* switches per period | family "
                     "search best A_i | random best A_i | paper's ΔD from θ̂0 = θ*: A_i |")
        lines.append("|---|---|---|---|---|---|---|---|")
        for k, c in enumerate(computed["coordinates"]):
            s_best = search[k]["worst_found"] if k < len(search) else None
            r = rnd[k]["worst_found"] if k < len(rnd) else None
            p = paper[k] if k < len(paper) else None
            lines.append(f"| {c['coordinate']} | [{fmt(c['lower'])}, {fmt(c['upper'])}] "
                         f"({pct(c['width'])}) | {fmt(c['bound'])} | "
                         f"[{fmt(c['lower_over_bound'])}, {fmt(c['upper_over_bound'])}] | "
                         f"{c['switches_per_period']} | {fmt(s_best)} | {fmt(r)} | {fmt(p)} |")
        lines.append("")
        worst = max(computed["coordinates"], key=lambda c: c["upper_over_bound"] or 0)
        lines.append(
            f"Bilevel search: {computed['outer_candidates']} plant"
            f"{'' if computed['outer_candidates'] == 1 else 's'}, {computed['simulations']} "
            f"simulations. Objective max_i A_i / UB_i: computed {fmt(computed['best_value'])}, "
            f"family search {fmt(o['search'].get('best_value'))} "
            f"({o['search'].get('family', '-')}), random sampling "
            f"{fmt(o['random']['best_value'])}. No |ΔD| <= ρ at the worst plant brings A_i above "
            f"{fmt(worst['upper_over_bound'])} of the refined bound (coordinate "
            f"{worst['coordinate']}, to first order with estimated remainders): the refined UB "
            f"is {fmt(1 / worst['upper_over_bound'], 3)} times the worst the loop can reach there. "
            "A family search value can sit above the computed lower end by the transient its "
            "amplitude estimate tolerates (1% of A_i; docs/falsify.md). A '-' is an unconverged "
            "amplitude (no number).")
    else:
        lines.append("| coordinate | worst found A_i | guaranteed (refined UB_i) | ratio | "
                     "random best A_i | paper's case from θ̂0 = θ*: A_i |")
        lines.append("|---|---|---|---|---|---|")
        for k, b in enumerate(search):
            r = rnd[k]["worst_found"] if k < len(rnd) else None
            p = paper[k] if k < len(paper) else None
            lines.append(f"| {b['coordinate']} | {fmt(b['worst_found'])} | "
                         f"{fmt(b['guaranteed'])} | {fmt(b['ratio'])} | {fmt(r)} | {fmt(p)} |")
        lines.append("")
        fam = o["search"].get("family", "-")
        lines.append(f"No ΔD: the search is over the plant alone. Objective max_i A_i / UB_i: "
                     f"search {fmt(o['search']['best_value'])} ({fam}), random sampling "
                     f"{fmt(o['random']['best_value'])}, paper's case {fmt(o['paper_value'])} "
                     f"(from θ̂0 = θ*: {fmt(o.get('paper_centred_value'))}); search / random = "
                     f"{fmt(o['search_over_random'], 3)}. A '-' is an unconverged amplitude.")
    lines.append("")
    return lines


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--esv", default="build/release/esv")
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--budget", type=int, default=2000)
    ap.add_argument("--only", nargs="*")
    ap.add_argument("--out", default="results/paper/TIGHTNESS.md")
    ap.add_argument("--folders", default="results/falsify")
    ap.add_argument("--reuse", action="store_true", help="read existing folders, run nothing")
    a = ap.parse_args(argv)
    if a.budget < 1:
        raise ReportError("--budget: must be >= 1")
    known = [e[0] for e in EXAMPLES]
    for name in a.only or []:
        if name not in known:
            raise ReportError(f"--only: unknown example '{name}' (known: {', '.join(known)})")
    out = ["# How tight is the theorem? (generated by scripts/make_tightness.py)", "",
           "Per example and coordinate: the worst asymptotic amplitude A_i = lim sup |ϑ̃_i| that",
           "reality reaches inside the assumed set, against the refined ultimate bound UB_i",
           "(Remark 3). Where the loop has a ΔD, `esv falsify --inner both` brackets it from both",
           "sides at the worst plant its bilevel search found: the lower end is a simulated case of",
           "the assumed set (ΔD*_i = ρ sign G_i from the loop's linear response G_i, polished in",
           "the full loop), the upper end the first-order worst over every |ΔD| <= ρ plus",
           "estimated remainders (docs/falsify.md). The family search (CMA-ES within three ΔD",
           "families) and random sampling of the same set at the same budget are the cross-checks.",
           "",
           f"Machine: {cpu_model()}, {os.cpu_count()} cores.", ""]
    for name, campaign, horizon, what in EXAMPLES:
        if a.only and name not in a.only:
            continue
        folder = os.path.join(a.folders, name)
        wall = None
        if not a.reuse:
            wall = run_falsify(a.esv, campaign, folder, a.budget, a.threads, horizon)
        out += section(name, what, load(folder), wall)
    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    with open(a.out + ".tmp", "w") as f:
        f.write("\n".join(out))
    os.replace(a.out + ".tmp", a.out)
    print(f"wrote {a.out}")

