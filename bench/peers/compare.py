#!/usr/bin/python3
"""Error of peer trajectories against a high-accuracy reference trajectory.

    compare.py --ref REF [--from T0] [--json OUT.json] PEER.csv [PEER.csv ...]
    compare.py --ref REF --timings TIMINGS.csv [--match GROUP] [--json OUT.json]

REF and each PEER are CSV files with a header holding `t` and `theta_hat_1`, `theta_hat_2`, ...
(other columns are ignored), as written by ex3_2.R and by `esv simulate FILE --out DIR`.
REF may also be a directory: the one CSV in it (searched recursively) with those columns is used,
so pointing at esv's output is one argument: `--ref results/sim/ex3_2`.

Errors are taken only at the output times both files hold (|dt| <= 1e-9 max(1, |t|)), and one
grid must contain the other over the common time range; nothing is interpolated, so grids that
do not line up are an error, not a silently worse comparison. For each peer: max |theta_hat_i - ref_i| over i and those times,
the same from --from T0 on, and at the last common time.

--timings: a CSV with columns group, rtol, atol, horizon, wall_s_median, steps, out (one row per
run, as ex3_2.R summary= appends; run_peer.sh appends esv's row with group=esv and its own CSV as
out). Every row's `out` is compared with REF and the table gains its times.
--match GROUP (e.g. esv): the time ratio of every other group to GROUP's run at the same horizon,
at matched accuracy (max_err over the whole horizon):
  bracket   the peer run with the smallest error that is still >= GROUP's error (the peer is no
            more accurate than GROUP, so the ratio understates GROUP's advantage), and
  loglog    wall time interpolated in log-log between the two peer runs that bracket GROUP's error.
--esv-runs LIST (with --timings): LIST is a text file of `esv simulate ... --time-kernel K` output
folders (one per line; run_peer.sh writes it), esv at several step sizes. Each folder's
trajectory.csv is compared with REF, and for every peer run (row of --timings) at the same
horizon, esv is matched to it: the coarsest esv step whose error, and that of every finer step
tried, is <= the peer run's error (so a lucky cancellation at one step size cannot pick it). The
ratio = peer time / esv time per case, for the batched kernel (batch time / lanes) and the scalar
path, by --time (wall or CPU). Both sides exclude process start-up: the peer's time is the dede()
call, esv's the bare kernel call (kernel_timing in trajectory.json says what is excluded).
"""
import argparse
import csv
import json
import math
import os
import sys


def fail(msg):
    print(f"compare.py: {msg}", file=sys.stderr)
    sys.exit(2)


def read_trajectory(path):
    """Returns (times, rows of theta_hat components) from a CSV with t, theta_hat_1.. columns."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration:
            fail(f"{path}: empty file")
        if "t" not in header:
            fail(f"{path}: no column 't' in header {header}")
        cols = []
        i = 1
        while f"theta_hat_{i}" in header:
            cols.append(header.index(f"theta_hat_{i}"))
            i += 1
        if not cols:
            fail(f"{path}: no columns theta_hat_1.. in header {header}")
        it = header.index("t")
        times, values = [], []
        for line_no, row in enumerate(reader, start=2):
            if not row:
                continue
            try:
                t = float(row[it])
                v = [float(row[c]) for c in cols]
            except (ValueError, IndexError):
                fail(f"{path}:{line_no}: not a number row: {row}")
            if not all(math.isfinite(x) for x in [t] + v):
                fail(f"{path}:{line_no}: non-finite value")
            times.append(t)
            values.append(v)
    if not times:
        fail(f"{path}: no data rows")
    return times, values


def find_reference_csv(path):
    if not os.path.isdir(path):
        return path
    found = []
    for root, _, files in os.walk(path):
        for name in sorted(files):
            if name.endswith(".csv"):
                p = os.path.join(root, name)
                with open(p, newline="") as f:
                    header = [h.strip() for h in f.readline().split(",")]
                if "t" in header and "theta_hat_1" in header:
                    found.append(p)
    if len(found) != 1:
        fail(f"{path}: expected exactly one trajectory CSV (t, theta_hat_1..), found {found}")
    return found[0]


def match_times(ref_t, peer_t):
    """Index into ref for each peer time (both sorted ascending), or None when absent."""
    out, j = [], 0
    for t in peer_t:
        tol = 1e-9 * max(1.0, abs(t))
        while j < len(ref_t) and ref_t[j] < t - tol:
            j += 1
        out.append(j if j < len(ref_t) and abs(ref_t[j] - t) <= tol else None)
    return out


def compare(ref, peer, t_from):
    ref_t, ref_v = ref
    peer_t, peer_v = peer
    if len(ref_v[0]) != len(peer_v[0]):
        fail(f"dimension mismatch: reference n={len(ref_v[0])}, peer n={len(peer_v[0])}")
    idx = match_times(ref_t, peer_t)
    pairs = [(k, j) for k, j in enumerate(idx) if j is not None]
    if not pairs:
        fail("no common output times")
    # One grid must contain the other over the common range (a per-step esv CSV holds the 1 s
    # grid; a 1 s peer CSV is held by a per-step reference); anything else is a mismatch.
    lo, hi = max(ref_t[0], peer_t[0]), min(ref_t[-1], peer_t[-1])
    n_ref = sum(1 for t in ref_t if lo <= t <= hi)
    n_peer = sum(1 for t in peer_t if lo <= t <= hi)
    if len(pairs) < min(n_ref, n_peer):
        fail(f"output grids differ: {len(pairs)} common times, reference has {n_ref} and peer "
             f"{n_peer} in [{lo:g}, {hi:g}]")
    errs = [(peer_t[k], max(abs(a - b) for a, b in zip(peer_v[k], ref_v[j]))) for k, j in pairs]
    late = [e for t, e in errs if t >= t_from]
    worst_t, worst = max(errs, key=lambda te: te[1])
    return {
        "common_times": len(errs),
        "t_last": errs[-1][0],
        "max_err": worst,
        "t_of_max_err": worst_t,
        "max_err_from": max(late) if late else float("nan"),
        "err_last": errs[-1][1],
    }


def read_timings(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    need = {"group", "rtol", "atol", "horizon", "wall_s_median", "out"}
    if not rows or not need <= set(rows[0]):
        fail(f"{path}: need columns {sorted(need)}")
    for r in rows:
        r["horizon"] = float(r["horizon"])
        r["wall_s_median"] = float(r["wall_s_median"])
        r["cpu_s_median"] = float(r["cpu_s_median"]) if r.get("cpu_s_median") else float("nan")
    return rows


def matched_ratios(rows, group, key="wall_s_median"):
    """Time ratio (by rows[key]) of every other group to `group` at matched accuracy."""
    out = []
    for base in (r for r in rows if r["group"] == group):
        e0, t0 = base["max_err"], base[key]
        others = sorted({r["group"] for r in rows if r["group"] != group})
        for g in others:
            runs = sorted((r for r in rows if r["group"] == g and r["horizon"] == base["horizon"]),
                          key=lambda r: r["max_err"])
            if not runs:
                continue
            res = {"time": key, "base": group, "peer": g, "horizon": base["horizon"], "base_err": e0,
                   "base_time_s": t0, "bracket": None, "loglog": None}
            looser = [r for r in runs if r["max_err"] >= e0]
            if looser:
                r = looser[0]
                res["bracket"] = {"rtol": r["rtol"], "atol": r["atol"], "err": r["max_err"],
                                  "time_s": r[key], "ratio": r[key] / t0}
            tighter = [r for r in runs if r["max_err"] < e0]
            if looser and tighter:
                lo, hi = tighter[-1], looser[0]  # lo: just more accurate, hi: just less
                x = (math.log(e0) - math.log(hi["max_err"])) / (
                    math.log(lo["max_err"]) - math.log(hi["max_err"]))
                t = math.exp(math.log(hi[key]) + x * (math.log(lo[key]) - math.log(hi[key])))
                res["loglog"] = {"time_s": t, "ratio": t / t0}
            out.append(res)
    return out


def read_esv_runs(path, ref, t_from):
    """esv runs listed in `path` (one output folder per line), with their errors against ref."""
    runs = []
    for line in open(path):
        d = line.strip()
        if not d:
            continue
        meta = json.load(open(os.path.join(d, "trajectory.json")))
        kt = meta.get("kernel_timing")
        if kt is None:
            fail(f"{d}/trajectory.json: no kernel_timing (run esv simulate with --time-kernel)")
        # "kernel": the implementation that wrote the trajectory (avx512, avx2, sse2, ...; older
        # runs wrote "batched"), or "scalar".
        if meta.get("kernel") in (None, "scalar"):
            fail(f"{d}: the trajectory is not the batched kernel's (--kernel batched)")
        r = {"dir": d, "steps_per_period": meta["steps_per_period"], "dt": meta["dt"],
             "horizon": float(meta["horizon"]), "steps": kt["batched"]["timing"]["steps"],
             "isa": kt["batched"]["isa"], "excluded": kt["excluded"]}
        for k in ("batched", "scalar"):
            t = kt[k]["timing"]
            r[f"{k}_wall_s"] = t["wall_s_per_case"]
            r[f"{k}_cpu_s"] = t["cpu_s_per_case"]
            r[f"{k}_ns_per_step_cpu"] = t["ns_per_case_step_cpu"]
            r[f"{k}_cases_per_call"] = t["cases_per_call"]
        r.update(compare(ref, read_trajectory(os.path.join(d, "trajectory.csv")), t_from))
        runs.append(r)
    if not runs:
        fail(f"{path}: no esv runs listed")
    return runs


def matched_esv(rows, esv, time):
    """For each peer run: esv at the coarsest step at least as accurate as it (see --esv-runs)."""
    out = []
    for p in rows:
        h = p["horizon"]
        mine = sorted((r for r in esv if r["horizon"] == h), key=lambda r: r["dt"], reverse=True)
        if not mine:
            continue
        pick = None
        for i, r in enumerate(mine):  # coarse to fine
            if all(x["max_err"] <= p["max_err"] for x in mine[i:]):
                pick = r
                break
        peer_t = p[f"{time}_s_median"]
        res = {"time": time, "peer": p["group"], "rtol": p["rtol"], "atol": p["atol"],
               "horizon": h, "peer_err": p["max_err"], "peer_time_s": peer_t,
               "peer_steps": p.get("steps"), "esv": None}
        if pick is not None:
            res["esv"] = {"steps_per_period": pick["steps_per_period"], "dt": pick["dt"],
                          "err": pick["max_err"], "batched_s_per_case": pick[f"batched_{time}_s"],
                          "scalar_s_per_case": pick[f"scalar_{time}_s"],
                          "ratio_batched": peer_t / pick[f"batched_{time}_s"],
                          "ratio_scalar": peer_t / pick[f"scalar_{time}_s"]}
        out.append(res)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--ref", required=True, help="reference CSV, or a directory holding one")
    ap.add_argument("--from", dest="t_from", type=float, default=0.0,
                    help="also report the max error over t >= this")
    ap.add_argument("--json", help="write the results here as JSON")
    ap.add_argument("--timings", help="runs to compare, with their times (see above)")
    ap.add_argument("--match", help="group whose run the others are matched against (e.g. esv)")
    ap.add_argument("--time", choices=["wall", "cpu"], default="wall",
                    help="time used for the ratio: median wall clock or median CPU time")
    ap.add_argument("--esv-runs", help="file listing esv output folders (see above)")
    ap.add_argument("peers", nargs="*", help="peer trajectory CSVs")
    a = ap.parse_args()
    if not a.peers and not a.timings:
        fail("give peer CSVs or --timings")
    if (a.match or a.esv_runs) and not a.timings:
        fail("--match and --esv-runs need --timings")
    ref_path = find_reference_csv(a.ref)
    ref = read_trajectory(ref_path)
    print(f"reference: {ref_path} ({len(ref[0])} rows, t in [{ref[0][0]:g}, {ref[0][-1]:g}])")
    report = {"reference": ref_path}
    if a.peers:
        results = {}
        print(f"{'peer':<48} {'times':>6} {'max_err':>10} {'at_t':>8} "
              f"{'max_err_t>=' + format(a.t_from, 'g'):>14} {'err_last':>10}")
        for p in a.peers:
            r = compare(ref, read_trajectory(p), a.t_from)
            results[p] = r
            print(f"{os.path.basename(p):<48} {r['common_times']:>6} {r['max_err']:>10.3e} "
                  f"{r['t_of_max_err']:>8g} {r['max_err_from']:>14.3e} {r['err_last']:>10.3e}")
        report["results"] = results
    if a.timings:
        rows = read_timings(a.timings)
        print(f"{'group':<20} {'rtol':>7} {'atol':>7} {'horizon':>7} {'wall_s':>10} "
              f"{'cpu_s':>10} {'steps':>8} {'max_err':>10} {'err_last':>10}")
        for r in rows:
            r.update(compare(ref, read_trajectory(r["out"]), a.t_from))
            print(f"{r['group']:<20} {r['rtol']:>7} {r['atol']:>7} {r['horizon']:>7g} "
                  f"{r['wall_s_median']:>10.4g} {r['cpu_s_median']:>10.4g} "
                  f"{r.get('steps', ''):>8} {r['max_err']:>10.3e} "
                  f"{r['err_last']:>10.3e}")
        report["runs"] = rows
        if a.match:
            if not any(r["group"] == a.match for r in rows):
                fail(f"--match {a.match}: no such group in {a.timings}")
            report["matched"] = matched_ratios(rows, a.match, f"{a.time}_s_median")
            for m in report["matched"]:
                line = (f"matched ({a.time}): {m['peer']} / {m['base']} at horizon {m['horizon']:g}, "
                        f"{m['base']} err {m['base_err']:.3e} in {m['base_time_s']:.4g} s: ")
                b = m["bracket"]
                if b is None:
                    line += "every peer run is more accurate; no ratio at equal accuracy"
                else:
                    line += (f"bracket ratio {b['ratio']:.4g} (peer rtol={b['rtol']} "
                             f"err {b['err']:.3e}, {b['time_s']:.4g} s)")
                if m["loglog"] is not None:
                    line += f", loglog ratio {m['loglog']['ratio']:.4g}"
                print(line)
        if a.esv_runs:
            esv = read_esv_runs(a.esv_runs, ref, a.t_from)
            report["esv_runs"] = esv
            print(f"esv ({esv[0]['isa']} lanes; time per case of the bare kernel, {a.time}; "
                  f"{esv[0]['excluded']})")
            print(f"{'horizon':>7} {'spp':>4} {'dt':>10} {'steps':>8} {'max_err':>10} "
                  f"{'batched_s':>11} {'ns/step':>8} {'scalar_s':>11} {'ns/step':>8}")
            for r in sorted(esv, key=lambda r: (r["horizon"], r["dt"])):
                print(f"{r['horizon']:>7g} {r['steps_per_period']:>4} {r['dt']:>10.4g} "
                      f"{r['steps']:>8} {r['max_err']:>10.3e} {r[f'batched_{a.time}_s']:>11.4g} "
                      f"{r['batched_ns_per_step_cpu']:>8.3g} {r[f'scalar_{a.time}_s']:>11.4g} "
                      f"{r['scalar_ns_per_step_cpu']:>8.3g}")
            report["matched_esv"] = matched_esv([r for r in rows if r["group"] != "esv"], esv,
                                                a.time)
            for m in report["matched_esv"]:
                line = (f"matched ({a.time}): {m['peer']} rtol={m['rtol']} T={m['horizon']:g}: "
                        f"peer err {m['peer_err']:.3e} in {m['peer_time_s']:.4g} s; ")
                e = m["esv"]
                if e is None:
                    line += "no esv step tried is as accurate: no ratio"
                else:
                    line += (f"esv spp={e['steps_per_period']} err {e['err']:.3e}, batched "
                             f"{e['batched_s_per_case']:.4g} s/case -> ratio "
                             f"{e['ratio_batched']:.4g}x; scalar {e['scalar_s_per_case']:.4g} "
                             f"s -> {e['ratio_scalar']:.4g}x")
                print(line)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(report, f, indent=1)


if __name__ == "__main__":
    main()
