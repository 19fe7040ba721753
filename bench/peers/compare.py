#!/usr/bin/python3
"""Error of peer trajectories against a high-accuracy reference trajectory.

    compare.py --ref REF [--from T0] [--json OUT.json] PEER.csv [PEER.csv ...]

REF and each PEER are CSV files with a header holding `t` and `theta_hat_1`, `theta_hat_2`, ...
(other columns are ignored), as written by ex3_2.R and by `esv simulate FILE --out DIR`.
REF may also be a directory: the one CSV in it (searched recursively) with those columns is used,
so pointing at esv's output is one argument: `--ref results/sim/ex3_2`.

Errors are taken only at the peer's own output times that the reference also holds (|dt| <=
1e-9 max(1, |t|)); nothing is interpolated, so a reference that misses a peer time is an error,
not a silently worse comparison. For each peer: max |theta_hat_i - ref_i| over i and those times,
the same from --from T0 on, and at the last common time.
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
    missing = [peer_t[k] for k, j in enumerate(idx) if j is None and peer_t[k] <= ref_t[-1]]
    if missing:
        fail(f"reference lacks {len(missing)} peer time(s), first t={missing[0]}")
    pairs = [(k, j) for k, j in enumerate(idx) if j is not None]
    if not pairs:
        fail("no common output times")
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


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--ref", required=True, help="reference CSV, or a directory holding one")
    ap.add_argument("--from", dest="t_from", type=float, default=0.0,
                    help="also report the max error over t >= this")
    ap.add_argument("--json", help="write the results here as JSON")
    ap.add_argument("peers", nargs="+", help="peer trajectory CSVs")
    a = ap.parse_args()
    ref_path = find_reference_csv(a.ref)
    ref = read_trajectory(ref_path)
    results = {}
    print(f"reference: {ref_path} ({len(ref[0])} rows, t in [{ref[0][0]:g}, {ref[0][-1]:g}])")
    print(f"{'peer':<48} {'times':>6} {'max_err':>10} {'at_t':>8} {'max_err_t>=' + format(a.t_from, 'g'):>14} {'err_last':>10}")
    for p in a.peers:
        r = compare(ref, read_trajectory(p), a.t_from)
        results[p] = r
        print(f"{os.path.basename(p):<48} {r['common_times']:>6} {r['max_err']:>10.3e} "
              f"{r['t_of_max_err']:>8g} {r['max_err_from']:>14.3e} {r['err_last']:>10.3e}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"reference": ref_path, "results": results}, f, indent=1)


if __name__ == "__main__":
    main()
