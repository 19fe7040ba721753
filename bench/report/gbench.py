"""Read Google Benchmark JSON (--benchmark_out, --benchmark_repetitions=R) into one entry per
benchmark: the median over its repetitions of the CPU and real time and of every user counter,
and the spread (max - min) / median of the CPU time, so that noise is visible next to the figure.
Standard library only (run with /usr/bin/python3)."""
import json
import statistics

_TO_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
# Keys Google Benchmark itself writes into each run; everything numeric besides these is a counter.
_KNOWN = {
    "name", "family_index", "per_family_instance_index", "run_name", "run_type", "repetitions",
    "repetition_index", "threads", "iterations", "real_time", "cpu_time", "time_unit",
    "aggregate_name", "aggregate_unit", "label", "error_occurred", "error_message", "big_o",
    "rms", "complexity",
}


def _median(xs):
    return statistics.median(xs) if xs else None


def split_name(run_name):
    """'BM_SimContinuous/2/real_time' -> ('BM_SimContinuous', ['2', 'real_time'])."""
    parts = run_name.split("/")
    return parts[0], parts[1:]


def load(path):
    """-> {"context": {...}, "benchmarks": [entry, ...]} in the file's order. An entry: name,
    family, args, repetitions, cpu_ns, real_ns (medians), spread, counters {name: median}, error."""
    with open(path) as f:
        doc = json.load(f)
    runs = {}
    order = []
    for r in doc.get("benchmarks", []):
        name = r.get("run_name", r["name"])
        if name not in runs:
            runs[name] = {"iterations": [], "median": None, "error": None}
            order.append(name)
        if r.get("error_occurred"):
            runs[name]["error"] = r.get("error_message", "error")
            continue
        kind = r.get("run_type", "iteration")
        if kind == "iteration":
            runs[name]["iterations"].append(r)
        elif r.get("aggregate_name") == "median":
            runs[name]["median"] = r
    out = []
    for name in order:
        its = runs[name]["iterations"] or ([runs[name]["median"]] if runs[name]["median"] else [])
        family, args = split_name(name)
        e = {"name": name, "family": family, "args": args, "file": path,
             "error": runs[name]["error"], "repetitions": len(runs[name]["iterations"]),
             "cpu_ns": None, "real_ns": None, "spread": None, "counters": {}}
        if its:
            scale = [_TO_NS[r.get("time_unit", "ns")] for r in its]
            cpu = [r["cpu_time"] * s for r, s in zip(its, scale)]
            e["cpu_ns"] = _median(cpu)
            e["real_ns"] = _median([r["real_time"] * s for r, s in zip(its, scale)])
            e["spread"] = (max(cpu) - min(cpu)) / e["cpu_ns"] if e["cpu_ns"] else None
            keys = [k for k, v in its[0].items()
                    if k not in _KNOWN and isinstance(v, (int, float)) and not isinstance(v, bool)]
            e["counters"] = {k: _median([r[k] for r in its if k in r]) for k in keys}
        out.append(e)
    return {"context": doc.get("context", {}), "benchmarks": out}
