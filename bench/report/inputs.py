"""Readers for the non-Google-Benchmark figures: bench/mc_throughput.sh's text output,
bench/mpi_efficiency.sh's JSON_OUT file and bench/peers/run_peer.sh's timings_*.json. Each
returns None (and the report says why) when its input is missing or unreadable."""
import json
import re


def throughput(path):
    """-> {"cases": N, "header": str, "threads": {1: {...}, 2: {...}}, "efficiency_pct": x,
    "overhead_line": str|None} from mc_throughput.sh's stdout."""
    try:
        text = open(path).read()
    except OSError:
        return None
    out = {"header": None, "cases": None, "threads": {}, "efficiency_pct": None,
           "overhead_line": None}
    for line in text.splitlines():
        m = re.search(r"(\d+) cases, (?:steps_per_period \d+, )?audit", line)
        if m:
            out["header"], out["cases"] = line.strip(), int(m.group(1))
        m = re.match(r"\s*(\d+) threads?\s*:\s*([\d.]+) s, ([\d.]+) cases/s \(CPU ([\d.]+) s", line)
        if m:
            t = int(m.group(1))
            out["threads"][t] = {"wall_s": float(m.group(2)), "cases_per_s": float(m.group(3)),
                                 "cpu_s": float(m.group(4))}
        m = re.search(r"parallel efficiency ([\d.]+) %", line)
        if m:
            out["efficiency_pct"] = float(m.group(1))
        if "checks overhead" in line:
            out["overhead_line"] = line.strip()
    if out["cases"]:
        for t in out["threads"].values():
            t["cases_per_cpu_s"] = out["cases"] / t["cpu_s"] if t["cpu_s"] > 0 else None
    return out if out["threads"] else None


def mpi(path):
    try:
        with open(path) as f:
            d = json.load(f)
    except (OSError, ValueError):
        return None
    return d if "engine" in d else None


def peer(path):
    """-> {"matched_esv": [...], "esv_runs": [...]} (compare.py --esv-runs: esv's kernel per case
    at the coarsest step as accurate as each peer run), or {"matched": [...]} (the older
    whole-process comparison, compare.py --match esv), or None."""
    try:
        with open(path) as f:
            d = json.load(f)
    except (OSError, ValueError):
        return None
    if d.get("matched_esv"):
        return {"matched_esv": d["matched_esv"], "esv_runs": d.get("esv_runs", []),
                "runs": d.get("runs", [])}
    return {"matched": d["matched"]} if d.get("matched") else None
