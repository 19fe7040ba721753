"""esv from Python: the same engine and commands as the esv executable, with NumPy and pandas out.

Each function mirrors a command (`esv bounds`, `simulate`, `run`, `falsify`, `map`) and runs it in
this process through the same parser and code, so its results are bitwise the CLI's for the same
campaign and seed. A campaign `spec` is a path to a campaign file or a dict with the campaign
file's tables and keys (validated by the same reader). Bad input raises `InputError` carrying the
file, key and reason of the CLI's one-line message.

Results go to `out` when it is given (a results folder, with the CLI's lock, identity and
--resume/--force rules); otherwise to a temporary folder that is read back and removed. Long calls
release the GIL, use `threads` OpenMP threads, and stop on Ctrl-C as the CLI does: the cases or
points done are kept, and KeyboardInterrupt is raised with them attached (`.partial`).
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from dataclasses import dataclass, field
from typing import Any, Callable, Optional

import numpy as np
import pandas as pd

from . import _esv

__all__ = ["InputError", "RunResult", "MapResult", "bounds", "simulate", "run", "falsify", "map",
           "command"]


class InputError(ValueError):
    """Bad input: the one line `esv` prints, as file, key and reason."""

    def __init__(self, file: str, key: str, reason: str):
        self.file, self.key, self.reason = file, key, reason
        where = file or "<input>"
        super().__init__(f"{where}: {key}: {reason}" if key else f"{where}: {reason}")


@dataclass
class RunResult:
    rows: pd.DataFrame       # cases.csv, one row per case, by id
    summary: dict            # summary.json
    folder: Optional[str]    # the results folder (None when it was temporary)
    status: int = 0          # the CLI's exit status: 0 all passed, 1 a violation or divergence


@dataclass
class MapResult:
    rows: pd.DataFrame       # map.csv, one row per grid point, by point
    summary: dict            # map.json
    folder: Optional[str]
    status: int = 0


@dataclass
class _Workspace:
    """Where a call writes: `out`, or a temporary folder removed afterwards."""
    out: Optional[str]
    tmp: str = field(default_factory=lambda: tempfile.mkdtemp(prefix="esv-"))
    dict_path: Optional[str] = None

    @property
    def folder(self) -> str:
        return os.fspath(self.out) if self.out is not None else os.path.join(self.tmp, "results")

    def spec_path(self, spec: Any) -> str:
        if isinstance(spec, (str, os.PathLike)):
            return os.fspath(spec)
        if isinstance(spec, dict):
            try:
                text = json.dumps(spec, allow_nan=False, default=_plain)
            except (TypeError, ValueError) as e:
                raise InputError("<dict>", "", f"not a campaign table: {e}") from None
            toml = _call(_esv.campaign_toml, text, "<dict>")
            self.dict_path = os.path.join(self.tmp, "campaign.toml")
            with open(self.dict_path, "w", encoding="utf-8") as f:
                f.write(toml)
            return self.dict_path
        raise TypeError(f"spec must be a campaign file path or a dict, not {type(spec).__name__}")

    def close(self) -> None:
        shutil.rmtree(self.tmp, ignore_errors=True)

    def __enter__(self) -> "_Workspace":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _plain(x: Any) -> Any:
    """NumPy scalars and arrays as JSON values."""
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, np.generic):
        return x.item()
    raise TypeError(f"{type(x).__name__} is not a campaign value")


def _call(fn: Callable, *args, ws: Optional[_Workspace] = None, **kwargs):
    """Calls into _esv; an InputError about the dict's temporary file names "<dict>"."""
    try:
        return fn(*args, **kwargs)
    except InputError as e:
        if ws is not None and ws.dict_path and e.file.startswith(ws.dict_path):
            raise InputError("<dict>", e.key, e.reason) from None
        raise


def command(*args: str, progress: Optional[Callable[[int, int], None]] = None) -> int:
    """Runs `esv ARGS...` in this process (output on this process's stdout) and returns its exit
    status; bad input raises InputError."""
    return _call(_esv.command, ["esv", *[str(a) for a in args]], progress)


def _run_command(ws: _Workspace, args: list, progress=None) -> int:
    return _call(_esv.command, ["esv", *[str(a) for a in args]], progress, ws=ws)


def _interrupted(what: str, partial: Any) -> KeyboardInterrupt:
    e = KeyboardInterrupt(f"esv {what} interrupted (SIGINT); the results so far are in .partial")
    e.partial = partial
    return e


def bounds(spec: Any, epsilon: Optional[float] = None) -> dict:
    """`esv bounds --json`: every analytic quantity of the campaign's theorem, as a dict."""
    with _Workspace(None) as ws:
        path = ws.spec_path(spec)
        return json.loads(_call(_esv.bounds_json, path, epsilon, ws=ws))


def simulate(spec: Any, horizon: Optional[float] = None, stride: Optional[int] = None,
             replay: Optional[str] = None, epsilon: Optional[float] = None,
             kernel: str = "scalar", out: Optional[str] = None) -> dict:
    """`esv simulate`: one closed-loop run (the nominal case, or a counterexample's with `replay`).

    Returns NumPy arrays t, theta_hat, theta_err, vartheta_err (n x T each), y, the envelope B
    (n x T; NaN without a guarantee) and delta_D at the recorded times, plus "figures" (what the
    command prints, computed from every step) and "meta" (trajectory.json). `kernel` "scalar"
    (the command's default: the reference loops) or a lanes kernel ("auto", "avx2", ...), which
    agrees with it to 1e-12 relative."""
    with _Workspace(out) as ws:
        path = ws.spec_path(spec)
        args = ["simulate", path, "--out", ws.folder, "--kernel", kernel]
        if horizon is not None:
            args += ["--horizon", repr(float(horizon))]
        if stride is not None:
            args += ["--stride", int(stride)]
        if replay is not None:
            args += ["--replay", os.fspath(replay)]
        if epsilon is not None:
            args += ["--epsilon", repr(float(epsilon))]
        status = _run_command(ws, args)
        with open(os.path.join(ws.folder, "trajectory.json"), encoding="utf-8") as f:
            meta = json.load(f)
        table = pd.read_csv(os.path.join(ws.folder, "trajectory.csv"))
        n = int(meta["n"])
        cols = lambda name: table[[f"{name}_{i}" for i in range(1, n + 1)]].to_numpy().T
        t = table["t"].to_numpy()
        B, dD = _call(_esv.case_curves, path, float(meta["epsilon"]),
                      os.fspath(replay) if replay else "", t, ws=ws)
        return {"t": t, "theta_hat": cols("theta_hat"), "theta_err": cols("theta_err"),
                "vartheta_err": cols("vartheta_err"), "y": table["y"].to_numpy(),
                "envelope": B, "delta_D": dD, "figures": meta.get("figures", {}), "meta": meta,
                "status": status, "folder": os.fspath(out) if out is not None else None}


def _read_rows(path: str, key: str) -> pd.DataFrame:
    """A row file whose first line is its identity (# esv rows ...), then a CSV header; sorted by
    `key` (the file holds rows in the order they finished, which depends on the threads)."""
    with open(path, encoding="utf-8") as f:
        first = f.readline()
    rows = pd.read_csv(path, skiprows=1 if first.startswith("#") else 0)
    return rows.sort_values(key, kind="stable").reset_index(drop=True)


def _rows_command(ws: _Workspace, args: list, progress, resume: bool, force: bool, out, result_type,
                  rows: str, key: str, summary: str, what: str):
    """Runs a command that leaves a row file and a summary (run, map) with --resume / --force,
    and returns result_type(rows sorted by key, summary, out, status); SIGINT raises with it."""
    if resume:
        args.append("--resume")
    if force:
        args.append("--force")
    status = _run_command(ws, args, progress)
    result = result_type(_read_rows(os.path.join(ws.folder, rows), key),
                         _read_json(os.path.join(ws.folder, summary)),
                         os.fspath(out) if out is not None else None, status)
    if status == 130:
        raise _interrupted(what, result)
    return result


def run(spec: Any, cases: Optional[tuple] = None, threads: int = 0, kernel: str = "auto",
        out: Optional[str] = None, resume: bool = False, force: bool = False,
        progress: Optional[Callable[[int, int], None]] = None) -> RunResult:
    """`esv run`: the Monte Carlo campaign. `cases` = (A, B) runs ids A..B-1; `progress(done,
    total)` is called as cases finish. Returns the rows (cases.csv) and summary.json."""
    with _Workspace(out) as ws:
        path = ws.spec_path(spec)
        args = ["run", path, "--out", ws.folder, "--threads", int(threads), "--kernel", kernel,
                "--progress", "never"]
        if cases is not None:
            args += ["--cases", f"{int(cases[0])}:{int(cases[1])}"]
        return _rows_command(ws, args, progress, resume, force, out, RunResult, "cases.csv", "id",
                             "summary.json", "run")


def falsify(spec: Any, budget: int = 2000, objective: str = "all", seed: int = 1,
            restarts: int = 3, threads: int = 0, horizon: Optional[float] = None,
            out: Optional[str] = None) -> dict:
    """`esv falsify`: the worst-case search. Returns falsify.json as a dict, with its trace
    (trace.csv) as a DataFrame under "trace"."""
    with _Workspace(out) as ws:
        path = ws.spec_path(spec)
        args = ["falsify", path, "--out", ws.folder, "--budget", int(budget), "--objective",
                objective, "--seed", int(seed), "--restarts", int(restarts), "--threads",
                int(threads)]
        if horizon is not None:
            args += ["--horizon", repr(float(horizon))]
        status = _run_command(ws, args)
        result = _read_json(os.path.join(ws.folder, "falsify.json"))
        trace = os.path.join(ws.folder, "trace.csv")
        if os.path.exists(trace):
            result["trace"] = pd.read_csv(trace)
        result["status"] = status
        if status == 130:
            raise _interrupted("falsify", result)
        return result


def map(spec: Any, x: str, y: Optional[str] = None, cases: int = 20, threads: int = 0,
        kernel: str = "auto", search: Optional[int] = None, horizon: Optional[float] = None,
        out: Optional[str] = None, resume: bool = False, force: bool = False,
        progress: Optional[Callable[[int, int], None]] = None) -> MapResult:
    """`esv map`: where the theorem certifies against where the sampled loop converges, over
    `x` = "KEY=LO:HI:N[:log]" (and `y`). Returns map.csv and map.json."""
    with _Workspace(out) as ws:
        path = ws.spec_path(spec)
        args = ["map", path, "--x", x, "--cases", int(cases), "--out", ws.folder, "--threads",
                int(threads), "--kernel", kernel, "--progress", "never"]
        if y is not None:
            args += ["--y", y]
        if search is not None:
            args += ["--search", int(search)]
        if horizon is not None:
            args += ["--horizon", repr(float(horizon))]
        return _rows_command(ws, args, progress, resume, force, out, MapResult, "map.csv", "point",
                             "map.json", "map")


def _read_json(path: str) -> dict:
    with open(path, encoding="utf-8") as f:
        return json.load(f)
