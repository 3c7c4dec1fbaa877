"""afsim.calibrate against `afsim calibrate`: the same numbers as the CLI's files for the same
file (every cell as printed, summary.json exactly but for wall_seconds), the same results from a
file and from the equivalent dict, the CLI's messages for bad input (a dict's naming the entry),
the CLI's warnings as UserWarnings, Ctrl-C. The case of tests/calibration/test_calibrate_cli.cpp:
one parameter (heart.lv.E_active_mmHg_per_ml in [1.5, 3.5]), one target (SV 62 +- 2 ml at 75
bpm), 20 beats after 10 transient: well under a second a fit."""

import json
import os
import re
import signal
import subprocess
import sys
import textwrap
import threading
import time
import warnings

import numpy as np
import pandas as pd
import pytest

import afsim
from conftest import cli_error, run_cli

try:
    import tomllib  # Python 3.11
except ImportError:
    tomllib = None

CALIBRATION = """base = "base.toml"
beats = 20
seed = 3
hr_bpm = [75]

[[parameter]]
key = "heart.lv.E_active_mmHg_per_ml"
lower = 1.5
upper = 3.5

[[target]]
index = "SV"
value = 62
sd = 2
"""

BASE = 'base = "anselmino2015-af"\n[simulation]\ntransient_beats = 10\n'


def calibration_dict(**changes):
    """CALIBRATION as a dict; `changes` replace top-level entries."""
    d = {
        "base": "base.toml",
        "beats": 20,
        "seed": 3,
        "hr_bpm": [75],
        "parameter": [{"key": "heart.lv.E_active_mmHg_per_ml", "lower": 1.5, "upper": 3.5}],
        "target": [{"index": "SV", "value": 62, "sd": 2}],
    }
    d.update(changes)
    return d


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    """A directory with base.toml and cal.toml (CALIBRATION)."""
    root = tmp_path_factory.mktemp("calibration")
    (root / "base.toml").write_text(BASE)
    (root / "cal.toml").write_text(CALIBRATION)
    return root


OPTIONS = dict(starts=3, posterior_samples=20, threads=1)


@pytest.fixture(scope="module")
def cli_out(case, afsim_cli):
    out = case / "out"
    run_cli(afsim_cli, "calibrate", str(case / "cal.toml"), "--out", str(out), "--no-figures",
            "--starts", "3",
            "--posterior-samples", "20", "--threads", "1", "--quiet")
    return out


@pytest.fixture(scope="module")
def from_file(case):
    return afsim.calibrate(str(case / "cal.toml"), **OPTIONS)


@pytest.fixture(scope="module")
def from_dict(case):
    return afsim.calibrate(calibration_dict(), directory=case, **OPTIONS)


def printed(v) -> str:
    """A cell as calibration_outputs prints it: numbers with 6 significant digits (csv_cells),
    "nan" for non-finite, yes/no for flags."""
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    if isinstance(v, str):
        return v
    return "%.6g" % v if np.isfinite(v) else "nan"


def assert_frame_as_file(frame: pd.DataFrame, path, **read):
    """Every cell of `frame` prints as the CLI's file `path` has it."""
    cells = pd.read_csv(path, dtype=str, keep_default_na=False, **read)
    if "index_col" in read:
        assert list(frame.index) == list(cells.index)
    assert list(frame.columns) == list(cells.columns)
    assert len(frame) == len(cells)
    for c in cells.columns:
        assert [printed(v) for v in frame[c]] == cells[c].tolist(), c


def test_values_equal_the_cli_files(from_file, cli_out):
    r = from_file
    assert_frame_as_file(r.fit, cli_out / "fit.csv")
    assert_frame_as_file(r.parameters, cli_out / "parameters.csv")
    assert_frame_as_file(r.correlation, cli_out / "correlation.csv", index_col="key")
    assert_frame_as_file(r.starts, cli_out / "starts.csv")
    assert_frame_as_file(r.history, cli_out / "history.csv")
    assert r.calibrated_toml == (cli_out / "calibrated.toml").read_text()
    assert r.report == (cli_out / "fit.md").read_text()
    cli = json.loads((cli_out / "summary.json").read_text())
    for s in (cli, r.summary):
        s.pop("wall_seconds")
    assert r.summary == cli
    # samples.csv: the shortest text of each double, so equal as numbers, bit for bit.
    cli_samples = pd.read_csv(cli_out / "samples.csv", comment="#", float_precision="round_trip")
    pd.testing.assert_frame_equal(r.samples, cli_samples, check_exact=True)


def test_types_and_the_unrounded_estimate(from_file):
    r = from_file
    key = "heart.lv.E_active_mmHg_per_ml"
    assert list(r.fit.columns) == ["index", "statistic", "unit", "hr_bpm", "value", "sd", "start",
                                   "fitted", "start_residual_sd", "residual_sd"]
    assert r.fit["index"].tolist() == ["SV"] and r.fit["unit"].tolist() == ["ml"]
    assert abs(r.fit["fitted"][0] - 62) < 0.2  # one parameter for one target: the fit meets it
    assert r.parameters["at_bound"].dtype == bool and not r.parameters["at_bound"][0]
    assert r.correlation.index.name == "key" and r.correlation.loc[key, key] == 1
    assert r.history["kind"].tolist()[:2] == ["point", "jacobian"]
    assert r.history["column"].tolist()[:2] == ["", key]
    assert r.history["error"].eq("").all() and r.history["status"].eq("ok").all()
    # The estimate with every digit: summary.json's, which parameters.csv prints to 6.
    assert list(r.estimate) == [key]
    assert r.estimate[key] == r.summary["parameters"][0]["estimate"]
    assert printed(r.estimate[key]) == printed(r.parameters["estimate"][0])
    assert 2.42 < r.estimate[key] < 3.5  # a larger stroke volume needs a stronger ventricle


def test_starts_and_posterior_samples(from_file, case):
    r = from_file
    assert len(r.starts) == 3
    assert r.starts["origin"].tolist() == ["file", "hypercube", "hypercube"]
    assert r.starts["best"].dtype == bool and r.starts["best"].sum() == 1
    assert r.summary["best_start"] == int(r.starts.index[r.starts["best"]][0]) + 1
    assert list(r.samples.columns) == ["heart.lv.E_active_mmHg_per_ml"]
    assert len(r.samples) == 20
    x = r.samples["heart.lv.E_active_mmHg_per_ml"]
    assert x.between(1.5, 3.5).all()
    assert x.nunique() == 20
    # One start, no samples: one row, samples None; the first start's fit is the same.
    one = afsim.calibrate(calibration_dict(), directory=case, threads=1)
    assert len(one.starts) == 1 and one.samples is None
    pd.testing.assert_frame_equal(one.starts, r.starts.iloc[[0]].assign(best=True))


def test_a_dict_gives_the_results_of_the_file(from_file, from_dict, case):
    f, d = from_file, from_dict
    for name in ("fit", "parameters", "correlation", "starts", "history", "samples"):
        pd.testing.assert_frame_equal(getattr(d, name), getattr(f, name), check_exact=True)
    assert d.estimate == f.estimate
    source = str(case / "cal.toml")
    assert f.summary["file"] == source and d.summary["file"] == "<dict>"
    assert d.calibrated_toml == f.calibrated_toml.replace(source, "<dict>")
    assert d.report == f.report.replace(source, "<dict>")
    strip = lambda s: {k: v for k, v in s.items() if k not in ("file", "wall_seconds")}
    assert strip(d.summary) == strip(f.summary)


def test_calibration_toml_writes_one_entry_a_line():
    d = {
        "base": 'my "base".toml',
        "beats": np.int64(20),
        "hr_bpm": np.array([75.0, 90.5]),
        "fit": {"step": 1e-05, "max_iterations": 3},
        "parameter": [{"key": "a.b", "lower": 0.1, "upper": 2, "scale": "log"}],
        "target": [{"index": "SV", "value": 62.0, "sd": 2, "hr_bpm": 75},
                   {"index": "EF", "statistic": "sd", "value": 1.5, "sd": 0.5, "hr_bpm": 90.5}],
        "weird key": True,
    }
    text = afsim.calibration_toml(d)
    assert text == textwrap.dedent("""\
        base = "my \\"base\\".toml"
        beats = 20
        hr_bpm = [75.0, 90.5]
        "weird key" = true
        [fit]
        step = 1e-05
        max_iterations = 3
        [[parameter]]
        key = "a.b"
        lower = 0.1
        upper = 2
        scale = "log"
        [[target]]
        index = "SV"
        value = 62.0
        sd = 2
        hr_bpm = 75
        [[target]]
        index = "EF"
        statistic = "sd"
        value = 1.5
        sd = 0.5
        hr_bpm = 90.5
        """)
    if tomllib:
        back = tomllib.loads(text)
        assert back["hr_bpm"] == [75.0, 90.5] and back["fit"] == d["fit"]
        assert back["target"] == d["target"] and back["base"] == d["base"]
    with pytest.raises(TypeError, match=r"calibration\['beats'\]: cannot pass a NoneType"):
        afsim.calibration_toml({"beats": None})


def test_bad_input_in_a_file_has_the_cli_message(case, afsim_cli, tmp_path):
    (tmp_path / "base.toml").write_text(BASE)
    bad = tmp_path / "cal.toml"
    bad.write_text(CALIBRATION.replace("sd = 2", "sd = -1"))
    expected = cli_error(afsim_cli, "calibrate", str(bad), "--out", str(tmp_path / "o"))
    assert expected == f"{bad}:14: 'sd' = -1 must be > 0 (the measurement's uncertainty, in ml)"
    with pytest.raises(afsim.ConfigError) as e:
        afsim.calibrate(bad)  # a pathlib.Path
    assert isinstance(e.value, ValueError)
    assert str(e.value) == expected
    missing = str(tmp_path / "nope.toml")
    with pytest.raises(afsim.ConfigError) as e:
        afsim.calibrate(missing)
    assert str(e.value) == cli_error(afsim_cli, "calibrate", missing)
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("changes, message", [
    ({"target": [{"index": "SV", "value": 62, "sd": -1}]},
     "calibration['target'][0]['sd']: 'sd' = -1 must be > 0 (the measurement's uncertainty, "
     "in ml)"),
    ({"beat": 20},
     "calibration['beat']: unknown key 'beat' in the file (did you mean 'beats'?)"),
    ({"parameter": [{"key": "heart.lv.E_activ_mmHg_per_ml", "lower": 1.5, "upper": 3.5}]},
     "calibration['parameter'][0]['key']: unknown key 'heart.lv.E_activ_mmHg_per_ml' (did you "
     "mean 'heart.lv.E_active_mmHg_per_ml'?)"),
    ({"parameter": [{"key": "heart.lv.E_active_mmHg_per_ml", "lower": 1.5}]},
     "calibration['parameter'][0]: [[parameter]] 'heart.lv.E_active_mmHg_per_ml' needs 'upper'"),
    ({"beats": 20.0},
     "calibration['beats']: 'beats' must be an integer, got a float"),
    ({"beats": 0},
     "calibration['beats']: key 'simulation.beats' = 0 is out of range: must be [1, 1e+08]"),
    ({"base": "nope.toml"},
     "calibration['base']: base config file 'nope.toml' not found"),
    ({"target": []},
     "calibration: no [[target]]: give at least one measured index"),
])
def test_bad_input_in_a_dict_names_the_entry(changes, message):
    with pytest.raises(afsim.ConfigError) as e:
        afsim.calibrate(calibration_dict(**{"base": "anselmino2015-af", **changes}))
    assert str(e.value) == message


@pytest.mark.parametrize("call, message", [
    (lambda: afsim.calibrate(calibration_dict(), starts=0),
     "starts: 0 is out of range: must be [1, 1000]"),
    (lambda: afsim.calibrate(calibration_dict(), starts=1.5), "starts: must be an integer, got 1.5"),
    (lambda: afsim.calibrate(calibration_dict(), threads=0),
     "threads: 0 is out of range: must be [1, 256]"),
    (lambda: afsim.calibrate(calibration_dict(), posterior_samples=-1),
     "posterior_samples: -1 is out of range: must be [0, 1e+06]"),
    (lambda: afsim.calibrate("cal.toml", directory="."),
     "directory: only with a dict (a file's relative base is found next to the file)"),
    (lambda: afsim.calibrate(3),
     "calibration: must be the path of a calibration file or a dict, got 3"),
    (lambda: afsim.calibrate({"beats": 20}),
     "calibration: missing 'base' (a preset name or a file)"),
])
def test_bad_options(call, message):
    with pytest.raises(afsim.ConfigError) as e:
        call()
    assert str(e.value) == message


def cli_warnings(cli, path, *args):
    p = run_cli(cli, "calibrate", str(path), "--out", str(path.parent / (path.stem + "-out")),
                "--quiet", "--no-figures", *args)
    prefix = "afsim: warning: "
    return [l[len(prefix):] for l in p.stderr.splitlines() if l.startswith(prefix)]


def caught_warnings(call):
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        call()
    assert all(x.category is UserWarning for x in w)
    assert all(x.filename == __file__ for x in w)  # the caller's line
    return [str(x.message) for x in w]


TWO_RESISTANCES = calibration_dict(
    parameter=[
        {"key": "systemic.arterioles_R_mmHg_s_per_ml", "lower": 0.2, "upper": 1.0},
        {"key": "systemic.capillaries_R_mmHg_s_per_ml", "lower": 0.3, "upper": 0.9,
         "scale": "log"},
    ],
    target=[{"index": "P_sas", "value": 105, "sd": 3}, {"index": "SV", "value": 55, "sd": 3}],
)


def test_not_identifiable_is_a_user_warning_with_the_cli_words(case, afsim_cli):
    path = case / "two.toml"
    path.write_text(afsim.calibration_toml(TWO_RESISTANCES))
    with pytest.warns(UserWarning, match="the targets do not identify the parameters"):
        r = afsim.calibrate(TWO_RESISTANCES, directory=case, threads=2)
    assert not r.summary["identifiability"]["identifiable"]
    assert r.correlation.iloc[0, 1] < -0.999
    got = caught_warnings(lambda: afsim.calibrate(path, threads=2))
    assert got == cli_warnings(afsim_cli, path, "--threads", "2")
    # The condition number of this near-singular fit is finite-difference noise (3.29e+04 and
    # 9.29e+04 from round-off changes of the solver): the words are fixed, the number only > 1e3.
    assert len(got) == 1
    m = re.fullmatch(r"the targets do not identify the parameters \(condition (\S+) > 1e\+03\): "
                     r"systemic\.arterioles_R_mmHg_s_per_ml and "
                     r"systemic\.capillaries_R_mmHg_s_per_ml trade off: fix or measure one", got[0])
    assert m, got[0]
    assert float(m.group(1)) > 1e3


def test_no_convergence_and_a_bound_are_user_warnings_with_the_cli_words(case, afsim_cli):
    # SV 80 ml is beyond E_active's upper bound 3.5, and one iteration does not converge.
    d = calibration_dict(fit={"max_iterations": 1},
                         target=[{"index": "SV", "value": 80, "sd": 2}])
    path = case / "bound.toml"
    path.write_text(afsim.calibration_toml(d))
    got = caught_warnings(lambda: afsim.calibrate(path, threads=1))
    assert got == cli_warnings(afsim_cli, path, "--threads", "1")
    assert got[0].startswith("the fit did not converge (Maximum number of iterations reached.")
    assert got[1] == ("heart.lv.E_active_mmHg_per_ml = 3.5 is at a bound of [1.5, 3.5]: its "
                      "interval is one-sided; widen the bounds or fix it")
    assert caught_warnings(lambda: afsim.calibrate(d, directory=case, threads=1)) == got


def test_a_failed_start_is_a_user_warning_and_every_start_failed_a_simulation_error(
        case, afsim_cli):
    # Below E_active ~ 0.5 mmHg/ml the heart does not beat: on a log scale down to 0.001, the
    # third start (a hypercube point at 0.0019) fails, the others fit.
    weak = {"key": "heart.lv.E_active_mmHg_per_ml", "lower": 0.001, "upper": 3.5,
            "scale": "log"}
    d = calibration_dict(parameter=[weak])
    path = case / "weak.toml"
    path.write_text(afsim.calibration_toml(d))
    got = caught_warnings(lambda: afsim.calibrate(path, starts=3, threads=1))
    assert got == cli_warnings(afsim_cli, path, "--starts", "3", "--threads", "1")
    failure = ": the start point fails: no collected beat is complete: "
    assert len(got) == 1 and got[0].startswith(f"start 3 failed: {path}{failure}")
    # A dict's warning names the calibration, not the line of its TOML text.
    with pytest.warns(UserWarning, match=f"^start 3 failed: calibration{failure}"):
        r = afsim.calibrate(d, directory=case, starts=3, threads=1)
    assert r.starts["status"].tolist() == ["converged", "converged", "failed"]
    assert np.isnan(r.starts["cost"][2])
    # Every start fails: SimulationError (a RuntimeError) with the CLI's message (exit 1).
    d = calibration_dict(parameter=[{**weak, "upper": 0.002, "start": 0.001}])
    path.write_text(afsim.calibration_toml(d))
    expected = cli_error(afsim_cli, "calibrate", str(path), "--out", str(case / "weak-out"))
    with pytest.raises(afsim.SimulationError) as e:
        afsim.calibrate(path, threads=1)
    assert isinstance(e.value, RuntimeError)
    assert str(e.value) == expected and expected.startswith(f"{path}{failure}")
    with pytest.raises(afsim.SimulationError) as e:
        afsim.calibrate(d, directory=case, threads=1)
    assert str(e.value) == expected.replace(str(path), "calibration")


def test_a_solver_looser_than_validated_is_a_user_warning(case, afsim_cli):
    # The CLI's calibrate says it too, worded for the base config (there is no --set).
    (case / "dopri5.toml").write_text(BASE + '[solver]\nmethod = "dopri5"\n')
    d = calibration_dict(base="dopri5.toml", fit={"max_iterations": 1})
    got = caught_warnings(lambda: afsim.calibrate(d, directory=case, threads=1))
    (case / "dopri5-cal.toml").write_text(afsim.calibration_toml(d))
    assert cli_warnings(afsim_cli, case / "dopri5-cal.toml", "--threads", "1")[0] == got[0]
    assert got[0] == (
        'solver.method = "dopri5" runs at rtol 0.0001, atol 0.0001, looser than its validated '
        'rtol 1e-06, atol 1e-06 (every mean index within 0.1 % of the reference; '
        'docs/model-choices.md, "Integration method"): set solver.rtol = 1e-06 and '
        'solver.atol = 1e-06 in the base config')


def test_the_gil_is_released_during_the_fit(case):
    done, ticks = [], []
    t = threading.Thread(target=lambda: done.append(
        afsim.calibrate(calibration_dict(), directory=case, threads=1)))
    t.start()
    while t.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.005)
    t.join()
    assert done and len(ticks) >= 5  # the main thread ran Python while the fit ran


def test_ctrl_c_interrupts_a_fit(case):
    script = textwrap.dedent(
        f"""
        import sys, time, afsim
        d = dict(base="base.toml", beats=1_000_000, seed=3, hr_bpm=[75],
                 parameter=[dict(key="heart.lv.E_active_mmHg_per_ml", lower=1.5, upper=3.5)],
                 target=[dict(index="SV", value=62, sd=2)])
        print("start", flush=True)
        try:
            afsim.calibrate(d, directory={str(case)!r}, threads=1)
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(7)
        sys.exit(0)
        """
    )
    p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True,
                         env=dict(os.environ))
    assert p.stdout.readline().strip() == "start"
    time.sleep(1.0)  # inside the first evaluation (a million beats take ten minutes)
    sent = time.perf_counter()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=30)
    assert p.returncode == 7, out
    assert out.startswith("interrupted")
    assert time.perf_counter() - sent < 5.0
