"""The figures a run is compared on, a baseline file of them, and the comparison.

A metric: {"value", "unit", "better": "lower"|"higher"}. Its slow-down against the baseline is
new/base - 1 for a time (lower is better) and base/new - 1 for a rate, an efficiency or a ratio
to the peer (higher is better): +0.20 means 20% slower. Flagged when above the threshold."""
import json

import classify

SCHEMA = 1


def metrics(benchmarks, throughput, mpi, peer):
    m = {}
    for e in benchmarks:
        if e["error"] or e["cpu_ns"] is None:
            continue
        ps = classify.per_step(e)
        if ps:
            m["bench:" + e["name"]] = {"value": ps[1], "unit": ps[0], "better": "lower"}
        else:
            m["bench:" + e["name"]] = {"value": e["cpu_ns"], "unit": "cpu_ns", "better": "lower"}
    if throughput:
        for t, r in sorted(throughput["threads"].items()):
            m[f"throughput:{t}_threads"] = {"value": r["cases_per_s"], "unit": "cases/s",
                                            "better": "higher"}
    if mpi:
        for kind in ("engine", "cpu"):
            if kind in mpi:
                m[f"mpi:{kind}_efficiency"] = {"value": mpi[kind]["efficiency"], "unit": "E",
                                               "better": "higher"}
    for r in (peer or {}).get("matched_esv", []):  # esv's batched kernel per case, matched
        if r.get("esv"):
            m[f"peer:{r['peer']}/esv-kernel:T{r['horizon']:g}:tol{r['rtol']}"] = {
                "value": r["esv"]["ratio_batched"], "unit": "time ratio", "better": "higher"}
    for r in (peer or {}).get("matched", []):  # older format: whole esv process
        if r.get("bracket"):
            m[f"peer:{r['peer']}/esv:T{r['horizon']:g}"] = {
                "value": r["bracket"]["ratio"], "unit": "time ratio", "better": "higher"}
    return m


def make(metric_map, meta):
    return {"schema": SCHEMA, "meta": meta, "metrics": metric_map}


def load(path):
    with open(path) as f:
        d = json.load(f)
    if d.get("schema") != SCHEMA or "metrics" not in d:
        raise ValueError(f"{path}: not a schema-{SCHEMA} esv bench baseline")
    return d


def slowdown(base, new, better):
    if base <= 0 or new <= 0:
        return None
    return new / base - 1 if better == "lower" else base / new - 1


def compare(base_metrics, new_metrics, threshold):
    """-> rows (key, base, new, unit, slowdown, flagged), keys missing on either side apart."""
    rows, missing, added = [], [], []
    for k, b in base_metrics.items():
        n = new_metrics.get(k)
        if n is None:
            missing.append(k)
            continue
        if n["unit"] != b["unit"]:
            rows.append({"key": k, "base": b["value"], "new": n["value"], "unit": n["unit"],
                         "slowdown": None, "flagged": False,
                         "note": f"unit changed ({b['unit']} -> {n['unit']})"})
            continue
        s = slowdown(b["value"], n["value"], n["better"])
        rows.append({"key": k, "base": b["value"], "new": n["value"], "unit": n["unit"],
                     "slowdown": s, "flagged": s is not None and s > threshold, "note": ""})
    added = [k for k in new_metrics if k not in base_metrics]
    return rows, missing, added
