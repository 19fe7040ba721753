"""What a benchmark measures, read from its name and counters, so that new benchmarks (e.g. the
batched kernel's bench/bm_batched*.cpp) appear in the report without being listed here.

- per-step cost: the first counter among PER_STEP_COUNTERS, else any counter named ns_per_*
  (Google Benchmark computes kIsRate|kInvert counters from CPU time). Such an inverted rate is in
  seconds per step whatever its name (bench/bm_sim.cpp writes 6.7e-08 for 67 ns): a value below
  1e-3 cannot be nanoseconds per step and is read as seconds.
- loop: 'continuous' / 'sampled' from the name (case-insensitive), else None.
- kernel: 'batched' when the name says Batched/SIMD, else 'scalar'.
- n: a counter 'n', else an argument 'n:K' (ArgNames), else the first argument of BM_Sim*
  (bench/bm_sim.cpp: Arg = n), else 2 for Ex32/Ex42 (the paper's Examples 3.2 and 4.2 have n = 2).
- scalar counterpart of a batched benchmark (for a ratio measured in one run): the benchmark of
  the same file whose family is this family with Batched -> Scalar, e.g.
  BM_BatchedContinuousEx32/1 -> BM_ScalarContinuousEx32.
"""
import re

PER_STEP_COUNTERS = ("ns_per_case_step", "ns_per_case_event", "ns_per_step", "ns_per_event")
STEPS_PER_S_COUNTERS = ("case_steps_per_s", "steps_per_s", "events_per_s")


def _ns(v):
    return v * 1e9 if v is not None and 0 < v < 1e-3 else v


def per_step(entry):
    """-> (counter name, ns) or None."""
    c = entry["counters"]
    for k in PER_STEP_COUNTERS:
        if k in c:
            return k, _ns(c[k])
    for k in sorted(c):
        if k.startswith("ns_per"):
            return k, _ns(c[k])
    return None


def steps_per_s(entry):
    c = entry["counters"]
    for k in STEPS_PER_S_COUNTERS:
        if k in c:
            return c[k]
    ps = per_step(entry)
    return 1e9 / ps[1] if ps and ps[1] > 0 else None


def state_bytes(entry):
    """Bytes of state per case: a counter whose name has 'bytes' (not a rate), else None."""
    c = entry["counters"]
    for k in ("state_bytes_per_case", "state_bytes", "bytes_per_case"):
        if k in c:
            return c[k]
    for k in sorted(c):
        if "bytes" in k and not k.endswith("per_second"):
            return c[k]
    return None


def loop(entry):
    low = entry["name"].lower()
    if "continuous" in low:
        return "continuous"
    if "sampled" in low:
        return "sampled"
    return None


def kernel(entry):
    return "batched" if re.search(r"batch|simd", entry["name"], re.I) else "scalar"


def n(entry):
    if "n" in entry["counters"]:
        return int(entry["counters"]["n"])
    for a in entry["args"]:
        if a.startswith("n:"):
            return int(a[2:])
    if re.match(r"BM_Sim(Continuous|Sampled)", entry["family"]) and entry["args"]:
        if entry["args"][0].isdigit():
            return int(entry["args"][0])
    if re.search(r"Ex_?(3_?2|4_?2)", entry["family"], re.I):
        return 2
    return None


def scalar_counterpart(entry, entries):
    if kernel(entry) != "batched":
        return None
    want = re.sub("Batched", "Scalar", entry["family"])
    want = re.sub("batched", "scalar", want)
    for e in entries:
        if e["file"] == entry["file"] and e["family"] == want and per_step(e) and not e["error"]:
            return e
    return None
