#!/usr/bin/python3
"""Fuzzes esv with hostile input: mutated command lines and mutated copies of the files it reads.

Usage: /usr/bin/python3 scripts/fuzz_cli.py ESV [--root REPO] [--count N] [--seed S] [--jobs J]
                                              [--timeout T] [--only I] [--keep]

Every input is generated from (seed, index) alone, so the same seed tries the same inputs and
`--only I --keep` rebuilds input I in a folder that is kept. An input is either a command line of
one command (bounds, simulate, run, falsify, map, report, regress, reproduce, kernels) built from a
valid one with one to three mutations (a value replaced by a hostile number, text or path, a part
of KEY=LO:HI:N, A:B or rho=F replaced, an option dropped, repeated, added or unknown), or a valid
command reading a mutated copy of a file esv reads back (campaign TOML, counterexample JSON,
falsify.json, map.json, outside.json, summary.json, cases.csv, map.csv, trace.csv, a regression
baseline). Each runs under `timeout` in a folder of its own. Bad outcomes: exit status 3, death by
a signal, a run longer than --timeout seconds (a hang), or a non-zero exit whose stderr is more
than one line. Prints the number of inputs tried and one line per bad outcome with the command
that reproduces it; exits 1 if there is any. Needs only Debian's /usr/bin/python3.
"""

import argparse
import concurrent.futures
import json
import os
import random
import shlex
import shutil
import subprocess
import sys
import tempfile

# ------------------------------------------------------------------ hostile values

NUMBERS = ["0", "-0", "-1", "1e308", "-1e308", "1e-320", "5e-324", "nan", "inf", "-inf", "NaN",
           "9223372036854775807", "9223372036854775808", "18446744073709551616",
           "-9223372036854775809", "2147483648", "4294967297", "0x10", "1e", "1e400", "+1", "1.5",
           "0.5", "3", "1e-9", "1_000", "", " ", "a", "1:2", "--", "-5e-324"]
TEXTS = ["", " ", "-", "--", "-x", "x", "\t", "é", "\u202e", "a" * 5000, "a\nb", "a,b", "a=b",
         "=", ":", "::", "'", '"', "\\", "%s%n", "{}", "[]", "null"]
# Paths stay inside the input's folder: it lies four levels below the work folder, so ".." and
# "../.." cannot reach anything else.
PATHS = ["", ".", "..", "../..", "sub dir", "plain.txt", "missing/deep/dir", "-dash", "ünï",
         "a" * 300, "x/" * 1500, "line\nbreak", "plain.txt/below", "./", "//"]
TOML_VALUES = ["0", "-1", "1e308", "-1e308", "1e-320", "nan", "inf", "-inf", "9223372036854775807",
               "-9223372036854775808", "0.0", '""', '"x"', '"../.."', "[]", "[0.0]",
               "[1e308, 1e308]", "[nan]", "[-1.0]", "[1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]", "{}",
               "true", '"a\\nb"', '"\\u0000"', "1979-05-27", "[[1]]", "3", "0.5", "2", "1e-9",
               "[0.0, 0.0]", '["none", "none"]', '"square"', '"sine"', '"a"']
JSON_VALUES = [None, "", "x", "inf", "-inf", "nan", -1, 0, 1, 1.5, 1e308, -1e308, 2 ** 63,
               2 ** 64, -(2 ** 63) - 1, [], {}, True, False, "a" * 3000, [None], [[]], {"x": 1},
               [1, 2, 3], "../..", 1e-320]
CSV_VALUES = ["", "nan", "inf", "-inf", "-1", "1e309", "x", '"', "1,2", "9223372036854775808",
              "0", "1e-320", "é", "\x00", " 1", "1 ", "0x1"]


# ------------------------------------------------------------------ the valid starting points

class Base:
    """Results folders and files made once per fuzz run (esv is deterministic: same seed, same
    bases), each copied into the input's folder before it is mutated."""

    def __init__(self, esv, root, work):
        self.esv, self.root, self.dir = esv, root, os.path.join(work, "base")
        os.makedirs(self.dir)
        self.c41 = self.path("c41.toml")  # sampled-data, 1-D: fast
        self.c31 = self.path("c31.toml")  # continuous, with a Delta D: falsify and --outside
        self.bad41 = self.path("bad41.toml")  # planted violations: counterexamples of a run
        text41 = open(os.path.join(root, "campaigns/ci/ci_cor3_ex41.toml")).read()
        self.write("c41.toml", text41.replace("cases = 256", "cases = 8"))
        self.write("bad41.toml", text41.replace("cases = 256", "cases = 8") +
                   "\n[checks]\nbound_scale = 0.5\n")
        shutil.copy(os.path.join(root, "campaigns/paper/ex3_1_corollary2.toml"), self.c31)
        os.makedirs(self.path("ci"))
        shutil.copy(os.path.join(root, "campaigns/ci/ci_cor3_ex41.toml"), self.path("ci"))
        os.makedirs(self.path("baselines"))
        shutil.copy(os.path.join(root, "results/baselines/ci_cor3_ex41.json"),
                    self.path("baselines"))
        shutil.copytree(os.path.join(root, "campaigns/paper"), self.path("paper"))
        steps = [
            ["run", self.c41, "--out", "run", "--progress", "never"],
            ["run", self.bad41, "--out", "badrun", "--progress", "never"],
            ["falsify", self.c31, "--budget", "4", "--objective", "tail", "--horizon", "900",
             "--restarts", "1", "--out", "falsify"],
            ["falsify", self.c31, "--outside", "rho=2", "--budget", "2", "--outside-steps", "2",
             "--bisections", "0", "--horizon", "900", "--out", "outside"],
            ["map", self.c41, "--x", "algorithm.epsilon=0.05:0.06:2", "--cases", "2", "--out",
             "map", "--progress", "never"],
            ["map", self.c41, "--x", "algorithm.epsilon=0.05:0.06:2", "--y",
             "plant.Q_M=0.05:0.1:2", "--cases", "1", "--out", "map2", "--progress", "never"],
        ]
        for argv in steps:
            r = subprocess.run([esv] + argv, cwd=self.dir, capture_output=True, text=True)
            if r.returncode not in (0, 1):
                sys.exit(f"fuzz_cli.py: error: setting up: esv {' '.join(argv)}: {r.stderr}")
        cx = sorted(os.listdir(self.path("badrun/counterexamples")))
        if not cx:
            sys.exit("fuzz_cli.py: error: setting up: the planted run left no counterexample")
        self.run_cx = self.path("badrun/counterexamples", cx[0])
        self.falsify_cx = self.path("falsify/best_tail_search.json")

    def path(self, *parts):
        return os.path.join(self.dir, *parts)

    def write(self, name, text):
        with open(self.path(name), "w") as f:
            f.write(text)


# ------------------------------------------------------------------ command lines

def templates(b):
    """Valid command lines per command; OUT is the input's own results folder, COPY:x a copy of
    base folder x in the input's folder."""
    small31 = ["--budget", "4", "--objective", "tail", "--horizon", "900", "--restarts", "1"]
    return {
        "bounds": [[b.c41], [b.c41, "--json"], [b.c31, "--epsilon", "0.5"],
                   [b.c31, "--variant", "printed", "--trace"]],
        "simulate": [[b.c41, "--out", "OUT"], [b.c41, "--out", "OUT", "--horizon", "150",
                                               "--stride", "10"],
                     [b.c41, "--out", "OUT", "--steps-per-period", "32", "--audit"],
                     ["--replay", "COPY:falsify/best_tail_search.json", "--out", "OUT"],
                     [b.c41, "--out", "OUT", "--grid", "1.0"],
                     [b.c41, "--out", "OUT", "--time-kernel", "2", "--time-repeats", "1"]],
        "run": [[b.c41, "--out", "OUT", "--progress", "never"],
                [b.c41, "--out", "OUT", "--cases", "0:4", "--threads", "1", "--kernel",
                 "scalar"],
                [b.c41, "--out", "OUT", "--junit", "out.xml"],
                [b.c41, "--out", "COPY:run", "--resume"]],
        "falsify": [[b.c31] + small31 + ["--out", "OUT"],
                    [b.c41, "--budget", "4", "--seeds", "2", "--restarts", "1", "--out", "OUT"],
                    [b.c31, "--outside", "rho=2", "--budget", "2", "--outside-steps", "2",
                     "--bisections", "0", "--horizon", "900", "--out", "OUT"],
                    [b.c41, "--budget", "4", "--family", "bangbang", "--allocation", "pooled",
                     "--restarts", "1", "--out", "OUT", "--threads", "1"]],
        "map": [[b.c41, "--x", "algorithm.epsilon=0.05:0.06:2", "--cases", "2", "--out", "OUT",
                 "--progress", "never"],
                [b.c41, "--x", "algorithm.epsilon=0.05:0.06:2", "--y", "plant.Q_M=0.05:0.1:2",
                 "--cases", "1", "--out", "OUT"],
                [b.c41, "--x", "algorithm.gains[1]=-0.01:-0.02:2", "--cases", "1", "--search",
                 "2", "--out", "OUT"],
                [b.c41, "--x", "algorithm.epsilon=0.05:0.06:2", "--cases", "2", "--out",
                 "COPY:map", "--resume"]],
        "report": [["COPY:run"], ["COPY:falsify", "--format", "html"], ["COPY:map"],
                   ["COPY:outside"], ["COPY:badrun", "--buckets", "100"]],
        "regress": [["--campaigns", "COPY:ci", "--baselines", "COPY:baselines", "--out", "OUT"],
                    ["--campaigns", "COPY:ci/ci_cor3_ex41.toml", "--baselines", "COPY:baselines",
                     "--out", "OUT", "--statistic-tolerance", "1e-3", "--junit", "j.xml"],
                    ["--campaigns", "COPY:ci", "--baselines", "COPY:baselines",
                     "--update-baselines", "--out", "OUT"]],
        "reproduce": [["--out", "OUT"], ["--out", "OUT", "--campaigns", "COPY:paper"]],
        "kernels": [[]],
    }


# Options whose removal makes the command slow rather than wrong (a default budget of 2000).
KEEP = {"--budget", "--horizon", "--restarts", "--cases", "--outside-steps", "--bisections",
        "--seeds", "--search"}
OPTIONS = {  # the options of each command, for "add one with a hostile value"
    "bounds": ["--epsilon", "--variant", "--trace", "--json"],
    "simulate": ["--out", "--horizon", "--stride", "--epsilon", "--replay", "--steps-per-period",
                 "--grid", "--kernel", "--time-kernel", "--time-repeats", "--audit",
                 "--allow-large"],
    "run": ["--cases", "--out", "--threads", "--force", "--resume", "--progress", "--kernel",
            "--allow-large", "--junit"],
    "falsify": ["--budget", "--allocation", "--outside", "--outside-steps", "--bisections",
                "--objective", "--family", "--seed", "--seeds", "--restarts", "--out",
                "--force", "--threads", "--horizon"],
    "map": ["--x", "--y", "--cases", "--search", "--kernel", "--out", "--threads", "--horizon",
            "--force", "--resume", "--progress"],
    "report": ["--format", "--campaign", "--case", "--python", "--buckets"],
    "regress": ["--campaigns", "--baselines", "--out", "--threads", "--statistic-tolerance",
                "--junit"],
    "reproduce": ["--out", "--campaigns"],
    "kernels": [],
}
PATH_OPTIONS = {"--out", "--replay", "--junit", "--campaigns", "--baselines", "--campaign"}
# Values of a given kind, so the mutation reaches past the option's type check now and then.
CHOICES = {"--kernel": ["auto", "scalar", "batched", "avx512", "avx2", "sse2", "generic8", "neon"],
           "--objective": ["all", "tail", "asymptotic", "envelope", "decay", "tail,decay"],
           "--family": ["multisine", "bangbang", "switching", "none"],
           "--variant": ["proof", "printed", "both"], "--format": ["md", "html", "pdf"],
           "--progress": ["auto", "always", "never"], "--allocation": ["split", "pooled"],
           "--python": ["/usr/bin/python3", "/bin/false", "missing-python", ""],
           "--outside": ["rho=2", "kappa=1.5", "Q_M=2", "sigma0=2", "theta=2", "rho=2,rho=3",
                         "rho", "bogus=2", "rho=1", "rho=100", "rho=101"]}


def hostile_value(rng, option):
    pool = rng.random()
    if option in CHOICES and pool < 0.3:
        return rng.choice(CHOICES[option])
    if option in PATH_OPTIONS and pool < 0.7:
        return rng.choice(PATHS)
    return rng.choice(NUMBERS) if pool < 0.85 else rng.choice(TEXTS)


def mutate_structured(rng, value):
    """A part of KEY=LO:HI:N, A:B or rho=F,kappa=F replaced, dropped or doubled."""
    seps = [c for c in "=:," if c in value]
    if not seps or rng.random() < 0.2:
        k = rng.randrange(len(value) + 1)
        return value[:k] + rng.choice(["", ":", "=", ",", "[", "]", "*", " "]) + value[k + 1:]
    sep = rng.choice(seps)
    parts = value.split(sep)
    k = rng.randrange(len(parts))
    what = rng.random()
    if what < 0.6:
        parts[k] = rng.choice(NUMBERS + ["algorithm.gains[0]", "algorithm.gains[9]",
                                         "plant.bogus", "algorithm.gains*", "log", "lin"])
    elif what < 0.8:
        del parts[k]
    else:
        parts.insert(k, parts[k])
    return sep.join(parts)


def option_spans(argv):
    """(index, has_value) of each --option in argv."""
    spans = []
    for i, a in enumerate(argv):
        if a.startswith("--"):
            has_value = i + 1 < len(argv) and not argv[i + 1].startswith("--")
            spans.append((i, has_value))
    return spans


def mutate_argv(rng, command, argv):
    argv = list(argv)
    for _ in range(rng.randint(1, 3)):
        spans = option_spans(argv)
        what = rng.random()
        if what < 0.35 and any(v for _, v in spans):  # a value replaced
            i, _ = rng.choice([s for s in spans if s[1]])
            v = argv[i + 1]
            argv[i + 1] = (mutate_structured(rng, v) if any(c in v for c in "=:,") and
                           rng.random() < 0.6 else hostile_value(rng, argv[i]))
        elif what < 0.45 and argv and not argv[0].startswith("--"):  # the positional replaced
            argv[0] = rng.choice(PATHS + ["plain.txt"])
        elif what < 0.55 and spans:  # an option dropped
            i, has_value = rng.choice(spans)
            if argv[i] not in KEEP:
                del argv[i:i + (2 if has_value else 1)]
        elif what < 0.75 and OPTIONS[command]:  # a known option added (or repeated)
            o = rng.choice(OPTIONS[command])
            argv += [o, hostile_value(rng, o)] if rng.random() < 0.8 else [o]
        elif what < 0.85:  # a flag given a value, an unknown option or an extra positional
            argv.append(rng.choice(["--bogus", "-", "--", "-x", "--force=yes", "--help=1",
                                    "extra", "--json=no", "-h", "--out="]))
        else:  # an option's value moved to another option
            if spans:
                i, _ = rng.choice(spans)
                argv.insert(i + 1, rng.choice(NUMBERS))
    return argv


# ------------------------------------------------------------------ file mutations

def json_paths(j, prefix=()):
    yield prefix
    if isinstance(j, dict):
        for k, v in j.items():
            yield from json_paths(v, prefix + (k,))
    elif isinstance(j, list):
        for k, v in enumerate(j[:6]):
            yield from json_paths(v, prefix + (k,))


def mutate_json(rng, text):
    if rng.random() < 0.25:
        return mutate_bytes(rng, text)
    j = json.loads(text)
    paths = list(json_paths(j))
    path = rng.choice(paths)
    if not path:
        return json.dumps(rng.choice(JSON_VALUES + [[j], "[" * 100000]))
    parent = j
    for k in path[:-1]:
        parent = parent[k]
    key = path[-1]
    what = rng.random()
    if what < 0.2:
        del parent[key]
    elif what < 0.85:
        parent[key] = rng.choice(JSON_VALUES)
    elif what < 0.95:
        parent[key] = [parent[key]] if rng.random() < 0.5 else {"x": parent[key]}
    else:
        return json.dumps(j).replace(json.dumps(parent[key]), "[" * 50000 + "]" * 50000, 1)
    return json.dumps(j, indent=rng.choice([None, 2]))


def mutate_bytes(rng, text):
    data = bytearray(text.encode())
    what = rng.random()
    if what < 0.3 and data:
        return bytes(data[:rng.randrange(len(data))])  # cut short
    if what < 0.5:
        k = rng.randrange(len(data) + 1)
        return bytes(data[:k] + bytes([rng.randrange(256)]) + data[k:])
    if what < 0.7 and data:
        k = rng.randrange(len(data))
        data[k] = rng.randrange(256)
        return bytes(data)
    if what < 0.85 and data:
        a = rng.randrange(len(data))
        b = min(len(data), a + rng.randrange(1, 200))
        return bytes(data[:b] + data[a:b] + data[b:])  # a span repeated
    return rng.choice([b"", b"\x00" * 64, b"\xff\xfe", "\u202e".encode(), b"\n" * 3])


def mutate_toml(rng, text):
    if rng.random() < 0.2:
        return mutate_bytes(rng, text)
    lines = text.split("\n")
    keyed = [i for i, l in enumerate(lines) if "=" in l and not l.lstrip().startswith("#")]
    what = rng.random()
    if what < 0.55 and keyed:
        i = rng.choice(keyed)
        key = lines[i].split("=", 1)[0]
        lines[i] = f"{key}= {rng.choice(TOML_VALUES)}"
    elif what < 0.65 and keyed:
        del lines[rng.choice(keyed)]
    elif what < 0.72 and keyed:
        i = rng.choice(keyed)
        lines.insert(i, lines[i])  # a key twice
    elif what < 0.85:
        tables = [i for i, l in enumerate(lines) if l.startswith("[")] or [0]
        i = rng.choice(tables)
        key = rng.choice(["cases", "seed", "horizon", "dt", "stride", "epsilon", "gains",
                          "amplitudes", "bound_scale", "audit_fraction", "profiles", "dir",
                          "steps_per_period", "nu", "rho", "frequencies", "kind", "bogus",
                          "input_delays", "output_delay", "mu", "kappa", "sigma0", "theta_hat0"])
        lines.insert(i + 1, f"{key} = {rng.choice(TOML_VALUES)}")
    elif what < 0.92:
        tables = [i for i, l in enumerate(lines) if l.startswith("[")]
        if tables:
            i = rng.choice(tables)
            lines[i] = rng.choice(["[bogus]", "[[plant]]", "[plant", "[simulation.delay]",
                                   "[output]", "[checks]", "[sampling]", "[]"])
    else:
        lines.insert(rng.randrange(len(lines) + 1),
                     rng.choice(["x = " + "[" * 20000, "= 1", "[", "a.b.c = 1", '"' * 3,
                                 "key = 1 2"]))
    return "\n".join(lines)


def mutate_csv(rng, text):
    if rng.random() < 0.2:
        return mutate_bytes(rng, text)
    lines = text.split("\n")
    data = [i for i, l in enumerate(lines) if l and not l.startswith("#")]
    what = rng.random()
    if what < 0.5 and len(data) > 1:
        i = rng.choice(data[1:])
        cells = lines[i].split(",")
        cells[rng.randrange(len(cells))] = rng.choice(CSV_VALUES)
        lines[i] = ",".join(cells)
    elif what < 0.6 and data:
        i = rng.choice(data)
        cells = lines[i].split(",")
        del cells[rng.randrange(len(cells))]
        lines[i] = ",".join(cells)
    elif what < 0.7 and data:
        i = rng.choice(data)
        lines.insert(i, lines[i])  # a row (or the header) twice
    elif what < 0.8 and data:
        header = data[0]
        cells = lines[header].split(",")
        a, b = rng.randrange(len(cells)), rng.randrange(len(cells))
        cells[a], cells[b] = cells[b], cells[a]
        lines[header] = ",".join(cells)
    elif what < 0.9:
        lines = [l for l in lines if not l.startswith("#")] if rng.random() < 0.5 else \
            [l.replace("esv=", "esv=9.") if l.startswith("#") else l for l in lines]
    else:
        i = rng.choice(data) if data else 0
        lines[i] = lines[i][:rng.randrange(len(lines[i]) + 1)]
    return "\n".join(lines)


def file_targets(b):
    """(file to mutate, how, command line) with the file in COPY:x folders."""
    c41, c31 = "COPY:c41.toml", "COPY:c31.toml"
    return [
        (c41, "toml", ["bounds", c41, "--json"]),
        (c41, "toml", ["run", c41, "--out", "OUT", "--progress", "never"]),
        (c41, "toml", ["simulate", c41, "--out", "OUT"]),
        (c41, "toml", ["map", c41, "--x", "algorithm.epsilon=0.05:0.06:2", "--cases", "2",
                       "--out", "OUT"]),
        (c41, "toml", ["falsify", c41, "--budget", "4", "--restarts", "1", "--out", "OUT"]),
        (c31, "toml", ["falsify", c31, "--budget", "4", "--objective", "tail", "--horizon",
                       "900", "--restarts", "1", "--out", "OUT"]),
        (c31, "toml", ["bounds", c31]),
        ("COPY:ci/ci_cor3_ex41.toml", "toml",
         ["regress", "--campaigns", "COPY:ci", "--baselines", "COPY:baselines", "--out", "OUT"]),
        ("COPY:baselines/ci_cor3_ex41.json", "json",
         ["regress", "--campaigns", "COPY:ci", "--baselines", "COPY:baselines", "--out", "OUT"]),
        ("COPY:run/campaign.toml", "toml", ["report", "COPY:run"]),
        ("COPY:falsify/best_tail_search.json", "json",
         ["simulate", "--replay", "COPY:falsify/best_tail_search.json", "--out", "OUT"]),
        ("COPY:" + os.path.relpath(b.run_cx, b.dir), "json",
         ["simulate", "--replay", "COPY:" + os.path.relpath(b.run_cx, b.dir), "--out", "OUT"]),
        ("COPY:falsify/best_tail_search.json", "json", ["report", "COPY:falsify"]),
        ("COPY:falsify/falsify.json", "json", ["report", "COPY:falsify"]),
        ("COPY:falsify/trace.csv", "csv", ["report", "COPY:falsify"]),
        ("COPY:outside/outside.json", "json", ["report", "COPY:outside"]),
        ("COPY:map/map.json", "json", ["report", "COPY:map"]),
        ("COPY:map/map.csv", "csv", ["report", "COPY:map"]),
        ("COPY:map2/map.csv", "csv", ["report", "COPY:map2"]),
        ("COPY:map/map.csv", "csv", ["map", c41, "--x", "algorithm.epsilon=0.05:0.06:2",
                                     "--cases", "2", "--out", "COPY:map", "--resume"]),
        ("COPY:run/summary.json", "json", ["report", "COPY:run"]),
        ("COPY:badrun/summary.json", "json", ["report", "COPY:badrun"]),
        ("COPY:run/cases.csv", "csv", ["report", "COPY:run"]),
        ("COPY:run/cases.csv", "csv", ["run", c41, "--out", "COPY:run", "--resume",
                                       "--progress", "never"]),
        ("COPY:" + os.path.relpath(b.run_cx, b.dir), "json", ["report", "COPY:badrun"]),
    ]


# ------------------------------------------------------------------ one input

def materialise(b, argv, here):
    """Replaces OUT and COPY:x (copying base x into the input's folder) in argv."""
    out = []
    for a in argv:
        if a == "OUT":
            a = "out"
        elif a.startswith("COPY:"):
            rel = a[5:]
            top = rel.split("/")[0]
            if not os.path.exists(os.path.join(here, top)):
                src = b.path(top)
                if os.path.isdir(src):
                    shutil.copytree(src, os.path.join(here, top))
                else:
                    shutil.copy(src, os.path.join(here, top))
            a = rel
        out.append(a)
    return out


def make_input(b, seed, index, here):
    """Builds input `index` in folder `here`; returns (description, argv without esv)."""
    rng = random.Random(f"{seed}:{index}")
    os.makedirs(os.path.join(here, "sub dir"))
    with open(os.path.join(here, "plain.txt"), "w") as f:
        f.write("plain\n")
    if rng.random() < 0.5:
        command = rng.choice(sorted(OPTIONS))
        valid = materialise(b, rng.choice(templates(b)[command]), here)
        return f"argv {command}", [command] + mutate_argv(rng, command, valid)
    target, how, argv = rng.choice(file_targets(b))
    argv = materialise(b, argv, here)
    path = os.path.join(here, target[5:])
    if os.path.exists(path) is False:
        materialise(b, [target], here)
    text = open(path, encoding="utf-8").read()
    mutated = {"json": mutate_json, "toml": mutate_toml, "csv": mutate_csv}[how](rng, text)
    if rng.random() < 0.03:
        os.remove(path)
        os.makedirs(path)  # a folder where the file should be
    else:
        with open(path, "wb") as f:
            f.write(mutated if isinstance(mutated, bytes) else mutated.encode())
    return f"file {target[5:]}", argv


def run_one(esv, b, seed, index, work, limit, keep):
    here = os.path.join(work, "w", "x", "y", f"input-{index}")
    if os.path.exists(here):
        shutil.rmtree(here)
    os.makedirs(here)
    what, argv = make_input(b, seed, index, here)
    env = dict(os.environ, ESV_PYTHON="/usr/bin/python3")
    env.pop("ESV_TEST_HOLD", None)
    try:
        r = subprocess.run(["timeout", "-k", "5", str(limit), esv] + argv, cwd=here, env=env,
                           stdin=subprocess.DEVNULL, capture_output=True)
        rc, err = r.returncode, r.stderr.decode("utf-8", "replace")
    finally:
        if not keep:
            shutil.rmtree(here, ignore_errors=True)
    bad = None
    if rc in (124, 137):
        bad = f"hang (over {limit} s)"
    elif rc == 3:
        bad = "exit 3"
    elif rc < 0 or (rc > 128 and rc != 130):
        bad = f"signal (status {rc})"
    elif rc != 0 and err.rstrip("\n").count("\n") > 0:
        bad = f"exit {rc} with {err.rstrip(chr(10)).count(chr(10)) + 1} stderr lines"
    first = err.strip().split("\n")[0][:200] if err.strip() else ""
    return index, what, argv, rc, bad, first


def short(text, limit=60):
    """An argument or message as the report shows it: a long one cut, with its length."""
    return text if len(text) <= limit else f"{text[:limit]}...({len(text)} chars)"


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("esv")
    ap.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    ap.add_argument("--count", type=int, default=150)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=int, default=30, help="seconds before an input is a hang")
    ap.add_argument("--only", type=int, help="only input I (with --keep: its folder stays)")
    ap.add_argument("--keep", action="store_true", help="keep the inputs' folders")
    args = ap.parse_args(argv)
    esv = os.path.abspath(args.esv)
    work = tempfile.mkdtemp(prefix="esv-fuzz-")
    try:
        b = Base(esv, args.root, work)
        indices = [args.only] if args.only is not None else range(args.count)
        with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
            results = list(pool.map(
                lambda i: run_one(esv, b, args.seed, i, work, args.timeout, args.keep), indices))
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    bad = [r for r in results if r[4]]
    kinds = {}
    for r in bad:
        kind = r[4].split(" ")[0]
        kinds[kind] = kinds.get(kind, 0) + 1
    me = f"/usr/bin/python3 {shlex.quote(os.path.abspath(__file__))} {shlex.quote(esv)}"
    statuses = {}
    for r in results:
        statuses[r[3]] = statuses.get(r[3], 0) + 1
    print(f"fuzz_cli: {len(results)} inputs tried (seed {args.seed}, limit {args.timeout} s): "
          f"{len(bad)} bad" + "".join(f", {n} {k}" for k, n in sorted(kinds.items())) +
          "; exit status: " + ", ".join(f"{k}: {n}" for k, n in sorted(statuses.items())))
    if args.only is not None:
        index, what, a, rc, _, first = results[0]
        print(f"input {index} ({what}): exit {rc}: esv {shlex.join(a)}")
        if args.keep:
            print(f"folder: {os.path.join(work, 'w', 'x', 'y', f'input-{index}')}")
        print(f"stderr: {first}")
    for index, what, a, rc, why, first in bad:
        line = (f"BAD {why}: input {index} ({what}): {me} --seed {args.seed} --only {index} --keep"
                f"  # esv {shlex.join(short(x) for x in a)} -> {short(first, 160)}")
        print(line.replace("\n", "\\n"))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
