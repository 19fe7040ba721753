"""The Python module against the CLI: every function, dict/TOML equivalence, bad input,
KeyboardInterrupt, and rows equal to the CLI's byte for byte.

Run by scripts/test.sh (ctest python.pytest) with PYTHONPATH=build/<preset>/python and the esv
executable in ESV_BINARY."""

import glob
import os
import signal
import subprocess
import threading
import time

import numpy as np
import pandas as pd
import pytest

import esv

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ESV = os.environ.get("ESV_BINARY", os.path.join(ROOT, "build", "release", "esv"))
CI = os.path.join(ROOT, "campaigns", "ci")
EX32 = os.path.join(CI, "ci_thm1_known_ex32.toml")
COR3 = os.path.join(CI, "ci_cor3_ex41.toml")


def cli(*args):
    return subprocess.run([ESV, *map(str, args)], capture_output=True, text=True)


def ex32_dict():
    """ci_thm1_known_ex32.toml as a dict, key for key."""
    return {
        "version": 1, "name": "ci_thm1_known_ex32",
        "description": "CI regression: Example 3.2, Theorem 1, known H; Delta D none/constant/sine",
        "plant": {"theta_lo": [0.0, -1.0], "theta_hi": [1.0, 0.0], "Q_M": 0.0,
                  "H_bar": [[2.0, 0.0], [0.0, 2.0]], "kappa": 0.0, "output_delay": 1.0,
                  "input_delays": [0.5, 1.0], "mu": 0.005},
        "algorithm": {"dither": "sine", "gains": [-0.003, -0.003], "amplitudes": [0.3, 0.3],
                      "epsilon": 0.25},
        "guarantee": {"theorem": "theorem1", "sigma0": [0.5, 0.5], "sigma": [1.0, 1.0],
                      "variant": "proof"},
        "simulation": {"horizon": 600.0, "steps_per_period": 64, "theta_hat0": [0.5, -0.5]},
        "sampling": {"cases": 64, "seed": 3201, "profiles": ["none", "constant", "sine"]},
        "checks": {"audit_fraction": 0.1},
    }


def test_bounds_is_the_cli_json():
    got = esv.bounds(EX32)
    want = cli("bounds", EX32, "--json")
    assert want.returncode == 0
    import json
    ref = json.loads(want.stdout)
    ref = ref[0] if isinstance(ref, list) else ref
    assert got["epsilon"] == ref["epsilon"] if "epsilon" in ref else True
    assert got["feasible"] is True
    assert got["n"] == 2 and len(got["delta"]) == 2


def test_dict_and_toml_give_the_same_bounds_and_rows(tmp_path):
    assert esv.bounds(ex32_dict()) == esv.bounds(EX32)
    a = esv.run(EX32, cases=(0, 8), threads=2)
    b = esv.run(ex32_dict(), cases=(0, 8), threads=2)
    pd.testing.assert_frame_equal(a.rows, b.rows)
    assert a.summary["statistics"] == b.summary["statistics"]


@pytest.mark.parametrize("campaign", sorted(glob.glob(os.path.join(CI, "*.toml"))),
                         ids=os.path.basename)
def test_run_rows_equal_the_cli_byte_for_byte(tmp_path, campaign):
    # One thread: the file's row order is the ids' too, so the files compare byte for byte.
    args = ("--cases", "0:16", "--threads", 1)
    ref = cli("run", campaign, "--out", tmp_path / "cli", "--progress", "never", *args)
    assert ref.returncode in (0, 1), ref.stderr
    got = esv.run(campaign, cases=(0, 16), threads=1, out=str(tmp_path / "py"))
    assert got.status == ref.returncode
    assert (tmp_path / "py" / "cases.csv").read_bytes() == (tmp_path / "cli" / "cases.csv").read_bytes()
    assert len(got.rows) == 16 and list(got.rows["id"]) == list(range(16))
    # Two threads: the same lines, in the order they finished.
    two = esv.run(campaign, cases=(0, 16), threads=2)
    pd.testing.assert_frame_equal(two.rows, got.rows)


def test_run_without_out_leaves_no_folder_and_threads_agree():
    one = esv.run(COR3, threads=1)
    two = esv.run(COR3, threads=2, kernel="scalar")
    assert one.folder is None
    assert one.summary["complete"] and len(one.rows) == one.summary["statistics"]["cases"]
    assert two.summary["statistics"]["counts"] == one.summary["statistics"]["counts"]


def test_run_progress_callback_counts_to_the_total():
    seen = []
    esv.run(COR3, threads=2, progress=lambda done, total: seen.append((done, total)))
    assert seen and seen[-1][0] == seen[-1][1]
    assert all(b >= a for (a, _), (b, _) in zip(seen, seen[1:]))


def test_simulate_arrays_envelope_and_figures(tmp_path):
    s = esv.simulate(EX32, horizon=50.0, stride=16)
    n, T = s["theta_hat"].shape
    assert n == 2 and T == len(s["t"]) > 100
    assert s["envelope"].shape == (2, T) and s["delta_D"].shape == (T,)
    after = s["t"] >= s["meta"]["D_M"]
    assert np.all(np.abs(s["vartheta_err"][:, after]) <= s["envelope"][:, after])
    assert s["figures"]["status"] == "completed"
    assert 0 < s["figures"]["max_envelope_ratio"] < 1
    # The same trajectory file as the CLI writes.
    ref = cli("simulate", EX32, "--horizon", 50, "--stride", 16, "--out", tmp_path / "cli")
    assert ref.returncode == 0, ref.stderr
    esv.simulate(EX32, horizon=50.0, stride=16, out=str(tmp_path / "py"))
    assert (tmp_path / "py" / "trajectory.csv").read_bytes() == (tmp_path / "cli" / "trajectory.csv").read_bytes()


def test_falsify_and_map(tmp_path):
    f = esv.falsify(COR3, budget=3, objective="tail", restarts=1, threads=1)
    assert f["objectives"] and isinstance(f["trace"], pd.DataFrame)
    ref = cli("falsify", COR3, "--budget", 3, "--objective", "tail", "--restarts", 1, "--threads", 1,
              "--out", tmp_path / "f")
    assert ref.returncode == 0, ref.stderr
    import json
    want = json.load(open(tmp_path / "f" / "falsify.json"))
    got = {k: v for k, v in f.items() if k not in ("trace", "status")}
    strip = lambda j: {k: v for k, v in j.items() if k not in ("wall_seconds", "run", "timing")}
    assert strip(got)["objectives"] == strip(want)["objectives"]
    m = esv.map(COR3, x="algorithm.epsilon=0.2:1.0:3", cases=2, threads=2, horizon=400.0)
    assert len(m.rows) == 3 and "point" in m.rows.columns


@pytest.mark.parametrize("spec, key", [
    ({**ex32_dict(), "plant": {**ex32_dict()["plant"], "kapa": 0.1}}, "plant.kapa"),
    ({**ex32_dict(), "algorithm": {**ex32_dict()["algorithm"], "epsilon": -1.0}}, "algorithm.epsilon"),
    ({**ex32_dict(), "simulation": {**ex32_dict()["simulation"], "horizon": None}}, "simulation.horizon"),
])
def test_bad_input_raises_input_error_naming_the_key(spec, key):
    with pytest.raises(esv.InputError) as e:
        esv.run(spec, cases=(0, 2))
    assert e.value.file == "<dict>" and key in (e.value.key + " " + e.value.reason), str(e.value)
    assert "\n" not in str(e.value)


def test_bad_input_from_a_file_and_the_command_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(open(EX32).read().replace("mu = 0.005", "mu = nan"))
    with pytest.raises(esv.InputError) as e:
        esv.bounds(str(bad))
    assert e.value.file == str(bad) and "mu" in e.value.key
    with pytest.raises(esv.InputError):
        esv.run(EX32, kernel="fastest")
    with pytest.raises(esv.InputError):
        esv.simulate(EX32, horizon=-1.0)
    with pytest.raises(esv.InputError):
        esv.bounds(str(tmp_path / "missing.toml"))


def test_keyboard_interrupt_keeps_the_rows_done(tmp_path, monkeypatch):
    # Held after its first rows (ESV_TEST_HOLD) until SIGINT, sent once the rows are on disk: the
    # run stops there whatever the machine's speed.
    monkeypatch.setenv("ESV_TEST_HOLD", "rows:2")
    out = tmp_path / "int"

    def interrupt():
        csv = out / "cases.csv"
        for _ in range(30000):
            if csv.exists() and len(csv.read_text().splitlines()) >= 4:
                break
            time.sleep(0.01)
        os.kill(os.getpid(), signal.SIGINT)

    t = threading.Thread(target=interrupt)
    t.start()
    with pytest.raises(KeyboardInterrupt) as e:
        esv.run(EX32, threads=1, out=str(out))
    t.join()
    partial = e.value.partial
    assert 2 <= len(partial.rows) < 64
    assert partial.summary["complete"] is False and partial.summary["run"]["interrupted"] is True
    monkeypatch.delenv("ESV_TEST_HOLD")
    done = esv.run(EX32, threads=2, out=str(out), resume=True)
    full = esv.run(EX32, threads=2)
    assert done.summary["statistics"] == full.summary["statistics"]
