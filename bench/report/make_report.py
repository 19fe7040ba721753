#!/usr/bin/python3
"""Write results/bench/REPORT.md from one run of bench/run_all.sh (or from given files):
ns per case-step by loop and n, steps/s, bytes of state per case, batched/scalar ratios measured
in the same benchmark run, the other benchmarks, Monte Carlo cases/s by thread count, the MPI
efficiency, the peer ratio, and the change against a baseline, flagging slow-downs above
--threshold (default 10%). Standard library only: run with /usr/bin/python3.

  make_report.py --gbench RAW.json [--gbench ...] [--throughput TXT] [--mpi JSON] [--peer JSON]
                 [--baseline results/bench/baseline.json] [--write-baseline PATH]
                 [--notes TXT] [--load TXT] [--mode quick|full] --out REPORT.md
                 [--fail-on-slowdown]   (exit 3 when a slow-down is flagged)
"""
import argparse
import datetime
import os
import socket
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import baseline  # noqa: E402
import classify  # noqa: E402
import gbench  # noqa: E402
import inputs  # noqa: E402

# The performance targets, shown next to the measured figures (not used for the baseline flags).
TARGET_CONTINUOUS_NS = 12.0  # Example 3.2 continuous loop, ns per case-step, one core
TARGET_SAMPLED_NS = 3.0  # sampled-data loop, ns per case-event
TARGET_CASES_PER_S = 150.0  # Ex 3.2 Monte Carlo, horizon 1500 s, 2-core machine, checks on
TARGET_MPI_E = 0.85
TARGET_PEER_C, TARGET_PEER_R = 30.0, 1000.0


def t(ns):
    if ns is None:
        return "–"
    for unit, scale in (("s", 1e9), ("ms", 1e6), ("µs", 1e3)):
        if ns >= scale:
            return f"{ns / scale:.3g} {unit}"
    return f"{ns:.3g} ns"


def g(x, spec=".3g"):
    return "–" if x is None else format(x, spec)


def pct(x):
    return "–" if x is None else f"{100 * x:+.1f}%"


ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def rel(path):
    p = os.path.abspath(path)
    return os.path.relpath(p, ROOT) if p.startswith(ROOT + os.sep) else path


def read_lines(path):
    try:
        return [l.rstrip("\n") for l in open(path) if l.strip()]
    except (OSError, TypeError):
        return []


def meta(args, contexts):
    root = ROOT

    def git(*a):
        try:
            return subprocess.run(["git", "-C", root, *a], capture_output=True, text=True,
                                  timeout=10).stdout.strip()
        except (OSError, subprocess.SubprocessError):
            return ""
    commit = git("rev-parse", "--short", "HEAD")
    if commit and git("status", "--porcelain", "--untracked-files=no"):
        commit += " (+ uncommitted changes)"
    cpu = ""
    try:
        cpu = next(l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    ctx = contexts[0] if contexts else {}
    return {"date": ctx.get("date") or datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
            "commit": commit or "unknown", "host": ctx.get("host_name") or socket.gethostname(),
            "cpu": cpu, "num_cpus": ctx.get("num_cpus") or os.cpu_count(),
            "library_build_type": ctx.get("library_build_type", ""),
            "gbench_load_avg": ctx.get("load_avg"), "load": read_lines(args.load),
            "mode": args.mode, "isa": args.isa or "unknown", "kernels": read_kernels(args.kernels)}


def read_kernels(path):
    """`esv kernels`: {name: (instruction set in words, whether this CPU runs it)}."""
    got = {}
    for line in read_lines(path):
        parts = line.split()
        if len(parts) >= 4 and parts[1].isdigit():
            runs = "yes" in parts[3:]
            end = parts.index("yes") if runs else len(parts) - 1
            got[parts[0]] = (" ".join(parts[2:end]), runs)
    return got


def kernel_isa(entry, kernels):
    """The instruction set a benchmark ran: its /<implementation> suffix, else the scalar loops
    (compiled for the baseline) or the implementation auto picks."""
    tail = entry["name"].split("/")
    for part in reversed(tail):
        if part in kernels:
            isa, runs = kernels[part]
            return f"{part}: {isa}" + ("" if runs else " (not on this CPU)")
    return "scalar (baseline ISA)" if classify.kernel(entry) == "scalar" else "auto"


def kernel_section(out, entries, kernels):
    rows = [e for e in entries if classify.per_step(e) or (classify.loop(e) and e["error"])]
    out.append("## Simulator: ns per case-step by loop and n\n")
    if not rows:
        out.append("No benchmark with a per-step counter (ns_per_*) in this run.\n")
        return
    out.append("Median over the repeats of the benchmark's per-step counter (Google Benchmark "
               "computes it from CPU time); spread = (max - min) / median of the repeats' CPU "
               "time. A case-step is one step of one case (sampled loop: one sample event).\n")
    out.append("| loop | n | kernel | instruction set | benchmark | ns per case-step | steps/s | state bytes per case | repeats | spread |")
    out.append("|---|---|---|---|---|---|---|---|---|---|")
    key = lambda e: (classify.loop(e) or "~", classify.n(e) or 0, classify.kernel(e), e["name"])
    for e in sorted(rows, key=key):
        ps = classify.per_step(e)
        if e["error"]:
            val = f"error: {e['error']}"
        else:
            val = f"{ps[1]:.3g}" + ("" if ps[0] in classify.PER_STEP_COUNTERS[:3] else f" ({ps[0]})")
        sb = classify.state_bytes(e)
        out.append(f"| {classify.loop(e) or '?'} | {g(classify.n(e), 'd') if classify.n(e) else '?'} "
                   f"| {classify.kernel(e)} | {kernel_isa(e, kernels)} | `{e['name']}` | {val} | {g(classify.steps_per_s(e), '.3e')} "
                   f"| {g(sb, '.0f')} | {e['repetitions']} | {g(e['spread'] and 100 * e['spread'], '.1f')}% |")
    out.append("")
    pairs = [(e, classify.scalar_counterpart(e, entries)) for e in rows if not e["error"]]
    pairs = [(b, s) for b, s in pairs if s]
    out.append("### Batched vs scalar, measured in the same benchmark run\n")
    if not pairs:
        out.append("No batched benchmark with a scalar counterpart (Batched -> Scalar in the name) "
                   "in this run.\n")
        return
    out.append("Both sides come from one esv_bench process, interleaved in time, so machine load "
               "mostly cancels in the ratio.\n")
    out.append("| loop | n | batched | scalar | batched ns/case-step | scalar ns/case-step | scalar / batched |")
    out.append("|---|---|---|---|---|---|---|")
    for b, s in pairs:
        nb, ns_ = classify.per_step(b)[1], classify.per_step(s)[1]
        out.append(f"| {classify.loop(b) or '?'} | {classify.n(b) or '?'} | `{b['name']}` | `{s['name']}` "
                   f"| {nb:.3g} | {ns_:.3g} | **{ns_ / nb:.2f}x** |")
    out.append("")


def other_section(out, entries):
    rows = [e for e in entries if not classify.per_step(e) and not (classify.loop(e) and e["error"])]
    if not rows:
        return
    out.append("## Other benchmarks\n")
    out.append("| benchmark | CPU time (median) | real time (median) | items/s | repeats | spread |")
    out.append("|---|---|---|---|---|---|")
    for e in sorted(rows, key=lambda e: e["name"]):
        if e["error"]:
            out.append(f"| `{e['name']}` | error: {e['error']} | | | | |")
            continue
        ips = e["counters"].get("items_per_second")
        out.append(f"| `{e['name']}` | {t(e['cpu_ns'])} | {t(e['real_ns'])} | {g(ips, '.3e')} "
                   f"| {e['repetitions']} | {g(e['spread'] and 100 * e['spread'], '.1f')}% |")
    out.append("")


def throughput_section(out, tp, note):
    out.append("## Monte Carlo throughput: cases per second by thread count\n")
    if not tp:
        out.append(f"Not measured: {note or 'no bench/mc_throughput.sh output given'}.\n")
        return
    out.append(f"`bench/mc_throughput.sh`: {tp['header']}\n")
    out.append("| threads | wall s | cases/s (wall) | CPU s | cases per CPU-second |")
    out.append("|---|---|---|---|---|")
    for k, r in sorted(tp["threads"].items()):
        out.append(f"| {k} | {r['wall_s']:.3f} | **{r['cases_per_s']:.1f}** | {r['cpu_s']:.2f} "
                   f"| {g(r.get('cases_per_cpu_s'), '.1f')} |")
    out.append("")
    if tp["efficiency_pct"] is not None:
        out.append(f"Thread parallel efficiency (2 threads vs 1, same run): {tp['efficiency_pct']:.1f}%.")
    if tp["overhead_line"]:
        out.append(f"Checks: {tp['overhead_line'].split(':', 1)[1].strip()}.")
    out.append("Cases per CPU-second do not depend on the load from other sessions; wall-clock "
               "cases/s do.\n")


def mpi_section(out, mp, note):
    out.append("## MPI: parallel efficiency at 2 ranks\n")
    if not mp:
        out.append(f"Not measured: {note or 'no bench/mpi_efficiency.sh JSON given'}.\n")
        return
    out.append(f"`bench/mpi_efficiency.sh`: {mp.get('cases')} cases, horizon 1500 s, median of "
               f"{mp.get('repeats')} repeats, one thread per rank{', ranks in their own sessions (ISOLATE=1)' if mp.get('isolate') else ''}, E = T1 / (2 T2).\n")
    out.append("| figure | T1 s | T2 s | E |")
    out.append("|---|---|---|---|")
    what = {"engine": "engine (rank 0's wall_seconds)", "launch": "launch (whole mpirun)",
            "cpu": "cpu (busiest rank's CPU time)"}
    for k in ("engine", "launch", "cpu"):
        if k in mp:
            r = mp[k]
            out.append(f"| {what[k]} | {r['t1_seconds']:.2f} | {r['t2_seconds']:.2f} | **{100 * r['efficiency']:.1f}%** |")
    out.append("")
    if "imbalance" in mp:
        per = "; ".join(", ".join(f"{c:.2f}" for c in rep) for rep in mp.get("cpu_per_rank_seconds", []))
        out.append(f"2-rank balance: CPU seconds per rank {per} (busiest / mean = {mp['imbalance']:.3f}). "
                   "The wall figures on this shared machine measure the scheduler as much as esv "
                   "(a session's ranks share its CPU share; `ISOLATE=1` gives each rank its own); "
                   "the CPU figure is what 2 dedicated cores would give while the ranks are "
                   "compute-bound. Cases are shared in dynamic blocks (docs/cluster.md).\n")
    if mp.get("phases_2_ranks"):
        out.append("Where the 2-rank run's time goes (rank 0's summary.json `run.phases`, medians):\n")
        out.append("| rank | prepare s | compute s | idle s (waiting for the slowest) | blocks | cases |")
        out.append("|---|---|---|---|---|---|")
        for k, r in enumerate(mp["phases_2_ranks"]):
            out.append(f"| {k} | {r['prepare_seconds']:.3f} | {r['compute_seconds']:.2f} "
                       f"| {r['idle_seconds']:.3f} | {r['blocks']:g} | {r['cases']:g} |")
        out.append("")


def peer_section(out, pr, note):
    out.append("## Peer: deSolve `dede` time / esv time per case at matched accuracy\n")
    if not pr:
        out.append(f"Not measured: {note or 'no bench/peers/run_peer.sh timings JSON given'}.\n")
        return
    if "matched_esv" not in pr:
        legacy_peer_section(out, pr["matched"])
        return
    ms, runs = pr["matched_esv"], pr["esv_runs"]
    kind = ms[0]["time"]
    excluded = runs[0]["excluded"] if runs else "?"
    out.append(
        f"`bench/peers/run_peer.sh` with ESV_BIN ({kind} time, medians of repeats). Both sides are "
        "timed without process start-up: the peer's time is the `dede()` call (R start-up, "
        "`dyn.load`, CSV excluded); esv's is the bare kernel on the nominal case (excluded: "
        f"{excluded}). esv batched = one `simulate_batched` call on 8 lane copies of the case / 8; "
        "esv scalar = one `simulate` call. Errors: max |θ̂ - θ̂_ref| over the same output times "
        "(D_M + m s) against the same high-accuracy reference (bench/peers/reference_ex3_2.py); "
        "esv's error is its batched kernel's trajectory. Matched: for each peer run, esv at the "
        "coarsest step (steps per period, spp) whose error, and that of every finer step tried, "
        "is <= the peer's.\n")
    out.append("| peer | tol | horizon s | peer error | peer s | esv spp | esv error | esv batched s/case "
               "| **ratio (batched)** | esv scalar s/case | ratio (scalar) |")
    out.append("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in sorted(ms, key=lambda r: (r["peer"], r["horizon"], float(r["rtol"]))):
        e = r["esv"]
        head = (f"| {r['peer']} | {r['rtol']} | {r['horizon']:g} | {r['peer_err']:.2e} "
                f"| {r['peer_time_s']:.4g} ")
        if e is None:
            out.append(head + "| – | no esv step tried is as accurate | | – | | – |")
        else:
            out.append(head + f"| {e['steps_per_period']} | {e['err']:.2e} | {e['batched_s_per_case']:.3g} "
                       f"| **{e['ratio_batched']:.0f}x** | {e['scalar_s_per_case']:.3g} "
                       f"| {e['ratio_scalar']:.0f}x |")
    out.append("")
    if runs:
        out.append(f"esv's accuracy against step size ({runs[0]['isa']} lanes; {kind} time per case of "
                   "the bare kernel; ns per step = CPU ns per case-step):\n")
        out.append("| horizon s | spp | dt s | steps | error | batched s/case | batched ns/step "
                   "| scalar s/case | scalar ns/step |")
        out.append("|---|---|---|---|---|---|---|---|---|")
        for r in sorted(runs, key=lambda r: (r["horizon"], r["dt"])):
            out.append(f"| {r['horizon']:g} | {r['steps_per_period']} | {r['dt']:.4g} | {r['steps']} "
                       f"| {r['max_err']:.2e} | {r[f'batched_{kind}_s']:.3g} "
                       f"| {r['batched_ns_per_step_cpu']:.3g} | {r[f'scalar_{kind}_s']:.3g} "
                       f"| {r['scalar_ns_per_step_cpu']:.3g} |")
        out.append("")


def legacy_peer_section(out, pr):
    kind = pr[0].get("time", "wall_s_median").split("_")[0]
    out.append(f"`bench/peers/run_peer.sh` with ESV_BIN ({kind} time, medians of repeats; esv's "
               "time is the whole `esv simulate` process). bracket = the peer run with the "
               "smallest error still >= esv's (understates esv's advantage).\n")
    out.append("| peer | horizon s | esv error | esv s | peer error | peer s | ratio (bracket) | ratio (log-log) |")
    out.append("|---|---|---|---|---|---|---|---|")
    for r in pr:
        b, ll = r.get("bracket"), r.get("loglog")
        out.append(f"| {r['peer']} | {r['horizon']:g} | {r['base_err']:.2e} | {r['base_time_s']:.4g} "
                   f"| {b['err']:.2e} | {b['time_s']:.4g} | **{b['ratio']:.1f}x** | {g(ll and ll['ratio'], '.1f')} |"
                   if b else f"| {r['peer']} | {r['horizon']:g} | {r['base_err']:.2e} | {r['base_time_s']:.4g} "
                   "| every peer run more accurate | | – | – |")
    out.append("")


def targets_section(out, entries, tp, mp, pr):
    def best(loop):
        xs = [classify.per_step(e)[1] for e in entries if classify.per_step(e) and not e["error"]
              and classify.loop(e) == loop and classify.n(e) == 2]
        return min(xs) if xs else None
    rows = []
    c, s = best("continuous"), best("sampled")
    rows.append(("continuous loop, n = 2, ns per case-step (best benchmark)", c, f"<= {TARGET_CONTINUOUS_NS:g}",
                 c is not None and c <= TARGET_CONTINUOUS_NS, ".3g"))
    rows.append(("sampled loop, n = 2, ns per case-event (best benchmark)", s, f"<= {TARGET_SAMPLED_NS:g}",
                 s is not None and s <= TARGET_SAMPLED_NS, ".3g"))
    cps = max((r["cases_per_s"] for r in tp["threads"].values()), default=None) if tp else None
    rows.append(("Monte Carlo Ex 3.2, 1500 s, cases/s (best thread count, wall)", cps, f">= {TARGET_CASES_PER_S:g}",
                 cps is not None and cps >= TARGET_CASES_PER_S, ".1f"))
    e = mp["engine"]["efficiency"] if mp else None
    ncases = f"{mp.get('cases')} cases, " if mp else ""
    rows.append((f"MPI efficiency at 2 ranks ({ncases}engine wall clock; load-dependent)",
                 e and 100 * e, f">= {100 * TARGET_MPI_E:g}%", e is not None and e >= TARGET_MPI_E, ".1f"))
    ec = mp["cpu"]["efficiency"] if mp and "cpu" in mp else None
    rows.append((f"MPI efficiency at 2 ranks ({ncases}CPU time of the busiest rank)",
                 ec and 100 * ec, f">= {100 * TARGET_MPI_E:g}%", ec is not None and ec >= TARGET_MPI_E, ".1f"))
    def peer_min(prefix):
        if pr and "matched_esv" in pr:  # esv's batched kernel per case; an unmatched run counts as 0
            xs = [r["esv"]["ratio_batched"] if r["esv"] else 0.0 for r in pr["matched_esv"]
                  if r["peer"].startswith(prefix)]
        else:
            xs = [r["bracket"]["ratio"] for r in (pr or {}).get("matched", [])
                  if r.get("bracket") and r["peer"].startswith(prefix)]
        return min(xs) if xs else None
    per_case = bool(pr and "matched_esv" in pr)
    what = "esv kernel per case, matched accuracy" if per_case else "whole esv process"
    pc, prr = peer_min("deSolve-C"), peer_min("deSolve-R")
    rows.append((f"deSolve C / esv ({what}; smallest over methods, tolerances, horizons)", pc,
                 f">= {TARGET_PEER_C:g}x", pc is not None and pc >= TARGET_PEER_C, ".1f"))
    rows.append((f"deSolve R / esv ({what}; smallest)", prr, f">= {TARGET_PEER_R:g}x",
                 prr is not None and prr >= TARGET_PEER_R, ".0f"))
    out.append("## Performance targets\n")
    out.append("| figure | measured | target | met |")
    out.append("|---|---|---|---|")
    for name, v, tgt, ok, spec in rows:
        out.append(f"| {name} | {g(v, spec)} | {tgt} | {'yes' if ok else ('not measured' if v is None else 'no')} |")
    out.append("")


def baseline_section(out, base, base_path, new_metrics, threshold, error):
    out.append("## Change against the baseline\n")
    if error:
        out.append(f"No comparison: {error}.\n")
        return []
    bm = base.get("meta", {})
    out.append(f"Baseline `{rel(base_path)}`: {bm.get('date', '?')}, commit {bm.get('commit', '?')}, "
               f"mode {bm.get('mode', '?')}, load {'; '.join(bm.get('load', [])) or bm.get('gbench_load_avg')}. "
               f"Slow-down = new/base - 1 for times, base/new - 1 for rates, efficiencies and "
               f"peer ratios; flagged above {100 * threshold:g}%. Absolute times taken at different "
               "moments on this shared machine differ by the load as well as by the code: read a "
               "flag next to the load averages of both runs and rerun before acting on it.\n")
    rows, missing, added = baseline.compare(base["metrics"], new_metrics, threshold)
    flagged = [r for r in rows if r["flagged"]]
    if flagged:
        out.append(f"**{len(flagged)} slow-down(s) beyond {100 * threshold:g}%:** "
                   + ", ".join(f"`{r['key']}` {pct(r['slowdown'])}" for r in flagged) + "\n")
    else:
        out.append(f"No slow-down beyond {100 * threshold:g}% ({len(rows)} figures compared).\n")
    out.append("| figure | unit | baseline | now | slow-down | flag |")
    out.append("|---|---|---|---|---|---|")
    for r in rows:
        flag = f"**SLOWER > {100 * threshold:g}%**" if r["flagged"] else r["note"]
        out.append(f"| `{r['key']}` | {r['unit']} | {r['base']:.4g} | {r['new']:.4g} | {pct(r['slowdown'])} | {flag} |")
    out.append("")
    if missing:
        out.append("In the baseline, not in this run: " + ", ".join(f"`{k}`" for k in missing) + ".\n")
    if added:
        out.append("New in this run (no baseline figure): " + ", ".join(f"`{k}`" for k in added) + ".\n")
    return flagged


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--gbench", action="append", default=[], help="Google Benchmark JSON (repeatable)")
    ap.add_argument("--throughput", help="stdout of bench/mc_throughput.sh")
    ap.add_argument("--mpi", help="JSON_OUT of bench/mpi_efficiency.sh")
    ap.add_argument("--peer", help="timings_*.json of bench/peers/run_peer.sh (with ESV_BIN)")
    ap.add_argument("--baseline", help="baseline JSON to compare against (of the same --isa)")
    ap.add_argument("--isa", help="the implementation `esv kernels` says auto picks (avx512, avx2, ...)")
    ap.add_argument("--kernels", help="text file: the output of `esv kernels`")
    ap.add_argument("--write-baseline", help="write this run's figures as a baseline here")
    ap.add_argument("--notes", help="text file: one note per line (skipped steps, ...)")
    ap.add_argument("--load", help="text file: load averages taken during the run, one per line")
    ap.add_argument("--mode", default="given files", help="quick / full (for the header)")
    ap.add_argument("--threshold", type=float, default=0.10, help="flag slow-downs above this")
    ap.add_argument("--fail-on-slowdown", action="store_true", help="exit 3 when one is flagged")
    ap.add_argument("--out", required=True, help="REPORT.md to write")
    a = ap.parse_args()

    entries, contexts = [], []
    for p in a.gbench:
        try:
            d = gbench.load(p)
        except (OSError, ValueError, KeyError) as ex:
            sys.exit(f"make_report.py: cannot read Google Benchmark JSON {p}: {ex}")
        entries += d["benchmarks"]
        contexts.append(d["context"])
    notes = read_lines(a.notes)
    note_for = lambda word: next((n for n in notes if n.lower().startswith(word)), None)
    tp = inputs.throughput(a.throughput) if a.throughput else None
    mp = inputs.mpi(a.mpi) if a.mpi else None
    pr = inputs.peer(a.peer) if a.peer else None
    m = meta(a, contexts)
    new_metrics = baseline.metrics(entries, tp, mp, pr)

    out = ["# esv timing report\n",
           f"- run: {m['date']}, commit {m['commit']}, mode {m['mode']}",
           f"- machine: {m['host']}, {m['num_cpus']} CPUs, {m['cpu'] or '?'}"
           + (f"; Google Benchmark library build: {m['library_build_type']}" if m['library_build_type'] else ""),
           f"- instruction set: `--kernel auto` runs **{m['isa']}** here; implementations this CPU runs: "
           + (", ".join(f"{k} ({v[0]})" for k, v in m["kernels"].items() if v[1]) or "not recorded"),
           "- load average (1, 5, 15 min) during the run: "
           + ("; ".join(m["load"]) if m["load"] else "not recorded")
           + (f"; at the benchmark start (Google Benchmark): {', '.join(f'{x:.2f}' for x in m['gbench_load_avg'])}"
              if m["gbench_load_avg"] else ""),
           "- the machine is shared (other sessions compete for its cores, sched_autogroup): "
           "figures are medians of repeats, CPU-time based where the table says so, and ratios "
           "from one run are steadier than absolute times.",
           "- raw data: " + (", ".join(f"`{rel(p)}`" for p in a.gbench + [x for x in (a.throughput, a.mpi, a.peer) if x])
                             or "none"), ""]
    if notes:
        out.append("Notes from the run:\n")
        out += [f"- {n}" for n in notes]
        out.append("")
    targets_section(out, entries, tp, mp, pr)
    kernel_section(out, entries, m["kernels"])
    throughput_section(out, tp, note_for("throughput"))
    mpi_section(out, mp, note_for("mpi"))
    peer_section(out, pr, note_for("peer"))
    other_section(out, entries)
    base, err = None, None
    if not a.baseline:
        err = "no baseline given"
    else:
        try:
            base = baseline.load(a.baseline)
        except (OSError, ValueError) as ex:
            err = f"cannot read {a.baseline} ({ex})"
        base_isa = (base or {}).get("meta", {}).get("isa")
        if base and base_isa and a.isa and base_isa != a.isa:
            # Figures of another instruction set are another machine's: never compared.
            err = f"{rel(a.baseline)} holds {base_isa} figures, this run's are {a.isa}: not compared"
            base = None
    flagged = baseline_section(out, base, a.baseline, new_metrics, a.threshold, err)

    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w") as f:
        f.write("\n".join(out).rstrip() + "\n")
    if a.write_baseline:
        import json
        with open(a.write_baseline, "w") as f:
            json.dump(baseline.make(new_metrics, m), f, indent=1, sort_keys=True)
            f.write("\n")
    print(f"make_report.py: wrote {a.out}" + (f" and {a.write_baseline}" if a.write_baseline else "")
          + (f"; {len(flagged)} slow-down(s) beyond {100 * a.threshold:g}%" if flagged else ""))
    if flagged and a.fail_on_slowdown:
        sys.exit(3)


if __name__ == "__main__":
    main()
