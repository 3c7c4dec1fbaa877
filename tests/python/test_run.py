"""afsim.run against `afsim run`: the same numbers to the printed precision of the CSV files
(10 significant digits, BeatsCsvWriter/TraceCsvWriter), and summary.json exactly."""

import json

import numpy as np
import pandas as pd
import pytest

import afsim
from conftest import run_cli


def read_csv_text(path):
    """A CSV file of afsim (after its '#' lines) as strings, exactly as printed."""
    return pd.read_csv(path, comment="#", dtype=str, keep_default_na=False)


def printed(v) -> str:
    """A number as the CSV writers print it (ostream, precision 10; "nan")."""
    return "nan" if not np.isfinite(v) else "%.10g" % v


def assert_frame_as_printed(frame: pd.DataFrame, csv: pd.DataFrame):
    assert list(frame.columns) == list(csv.columns)
    assert len(frame) == len(csv)
    for column in csv.columns:
        got = [printed(v) for v in frame[column].to_numpy(dtype=float)]
        assert got == csv[column].tolist(), column


@pytest.fixture(scope="module")
def cli_run(afsim_cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli-run")
    run_cli(afsim_cli, "run", "--hr", "75", "--beats", "20", "--seed", "7", "--trace-beats", "2",
            "--out", str(out), "--quiet")
    return out


@pytest.fixture(scope="module")
def py_run():
    return afsim.run(hr=75, beats=20, seed=7, trace_beats=2)


def test_beats_equal_the_cli_beats_csv(py_run, cli_run):
    assert len(py_run.beats) == 20
    assert py_run.beats["beat"].dtype == np.int64
    assert py_run.beats["beat"].tolist() == list(range(1, 21))
    assert_frame_as_printed(py_run.beats, read_csv_text(cli_run / "beats.csv"))


def test_trace_equals_the_cli_trace_csv(py_run, cli_run):
    assert len(py_run.trace) > 1000  # two beats of ~0.8 s at 1 ms
    assert_frame_as_printed(py_run.trace, read_csv_text(cli_run / "trace.csv"))


def test_summary_equals_the_cli_summary_json(py_run, cli_run):
    cli = json.loads((cli_run / "summary.json").read_text())
    for s in (cli, py_run.summary):
        s.pop("wall_seconds")
    assert py_run.summary == cli
    assert py_run.parameters == cli["parameters"]
    assert py_run.index("EF")["unit"] == "%"


def test_beats_hold_the_29_indexes_of_the_catalog(py_run):
    keys = afsim.index_catalog()["key"].tolist()
    assert len(keys) == 29
    assert list(py_run.beats.columns) == ["beat", "onset_s", "RR_s", "HR_bpm"] + keys
    # The summary's per-beat means are the means of the beat rows (Welford vs numpy).
    assert py_run.index("EF")["mean"] == pytest.approx(py_run.beats["EF"].mean(), rel=1e-12)


def test_without_trace_beats_the_trace_is_empty_with_its_columns(py_run):
    r = afsim.run(hr=75, beats=2, seed=7)
    assert r.trace.empty
    assert list(r.trace.columns) == list(py_run.trace.columns)


def test_the_seed_fixes_the_numbers_and_another_seed_changes_them():
    a = afsim.run(hr=90, beats=5, seed=11, transient=5)
    b = afsim.run(hr=90, beats=5, seed=11, transient=5)
    c = afsim.run(hr=90, beats=5, seed=12, transient=5)
    pd.testing.assert_frame_equal(a.beats, b.beats)
    assert not np.array_equal(a.beats["RR_s"], c.beats["RR_s"])


def test_set_dict_and_strings_are_the_cli_overrides(afsim_cli, tmp_path):
    kwargs = dict(rhythm="nsr", hr=60, beats=3, seed=1, transient=2)
    a = afsim.run(set={"heart.lv.E_active_mmHg_per_ml": 2.0}, **kwargs)
    b = afsim.run(set=["heart.lv.E_active_mmHg_per_ml=2.0"], **kwargs)
    pd.testing.assert_frame_equal(a.beats, b.beats)
    assert a.parameters["heart"]["lv"]["E_active_mmHg_per_ml"] == 2.0
    run_cli(afsim_cli, "run", "--rhythm", "nsr", "--hr", "60", "--beats", "3", "--seed", "1",
            "--transient", "2", "--set", "heart.lv.E_active_mmHg_per_ml=2.0", "--out",
            str(tmp_path), "--quiet")
    assert_frame_as_printed(a.beats, read_csv_text(tmp_path / "beats.csv"))


def test_rr_array_plays_back_every_interval(afsim_cli, tmp_path):
    rng = np.random.default_rng(5)
    rr = rng.uniform(0.55, 1.1, size=25)
    r = afsim.run(rr=rr, seed=3)
    assert len(r.beats) == len(rr)
    assert np.array_equal(r.beats["RR_s"].to_numpy(), rr)
    assert r.summary["rhythm"] == "recorded"
    assert r.summary["hr_bpm"] == pytest.approx(60 / rr.mean(), rel=1e-15)
    rec = r.summary["recorded_rr"]
    assert rec["file"] == "<rr array>"
    assert rec["count"] == 25 and rec["size_bytes"] == 25 * 8
    assert rec["min_s"] == rr.min() and rec["max_s"] == rr.max()
    # The same series from a file through the CLI gives the same beats.
    f = tmp_path / "rr.txt"
    f.write_text("".join("%.17g\n" % v for v in rr))
    run_cli(afsim_cli, "run", "--rr-file", str(f), "--seed", "3", "--out", str(tmp_path / "o"),
            "--quiet")
    assert_frame_as_printed(r.beats, read_csv_text(tmp_path / "o" / "beats.csv"))


def test_rr_accepts_a_list_and_rejects_what_the_cli_rejects():
    r = afsim.run(rr=[0.8, 0.9, 0.7])
    assert r.beats["RR_s"].tolist() == [0.8, 0.9, 0.7]
    with pytest.raises(ValueError, match=r"rr\[1\] = 800 s is implausible.*milliseconds"):
        afsim.run(rr=[0.8, 800.0])
    with pytest.raises(ValueError, match="rr excludes hr"):
        afsim.run(rr=[0.8, 0.9], hr=70)
    with pytest.raises(ValueError, match="rr excludes beats"):
        afsim.run(rr=[0.8, 0.9], beats=2)
    with pytest.raises(ValueError, match="no RR intervals"):
        afsim.run(rr=[])


def test_presets_params_and_toml_equal_the_cli(afsim_cli):
    assert afsim.presets() == run_cli(afsim_cli, "presets").stdout.split()
    for preset in afsim.presets():
        assert afsim.params_toml(preset=preset) == run_cli(afsim_cli, "params", "--preset",
                                                           preset).stdout
    toml = run_cli(afsim_cli, "params", "--hr", "90", "--set", "simulation.seed=4").stdout
    assert afsim.params_toml(hr=90, set={"simulation.seed": 4}) == toml
    p = afsim.params(preset="nsr", hr=90)
    assert p["name"] == "nsr" and p["rhythm"]["kind"] == "nsr" and p["rhythm"]["hr_bpm"] == 90.0
    assert "heart.lv.V0_ml" in afsim.parameter_keys()


def test_a_rhythm_brings_its_atria():
    # rhythm="nsr" over the AF preset is the nsr preset; "af" over nsr is the AF preset
    # (docs/model.md section 7.2a), unless the atria are set with it.
    nsr = afsim.run(rhythm="nsr", beats=5, transient=2, seed=3)
    preset = afsim.run(preset="nsr", beats=5, transient=2, seed=3)
    assert nsr.parameters["activation"]["atria_active"] is True
    assert nsr.beats.equals(preset.beats)
    af = afsim.run(preset="nsr", rhythm="af", beats=5, transient=2, seed=3)
    assert af.parameters["activation"]["atria_active"] is False
    assert af.beats.equals(afsim.run(beats=5, transient=2, seed=3).beats)
    kept = afsim.run(rhythm="nsr", set={"activation.atria_active": False}, beats=5, transient=2)
    assert kept.parameters["activation"]["atria_active"] is False


def test_a_heart_that_does_not_beat_is_a_simulation_error():
    with pytest.raises(afsim.SimulationError, match="no collected beat is complete"):
        afsim.run(set={"heart.lv.E_passive_mmHg_per_ml": 14}, beats=10, transient=2)


def test_a_method_outside_its_validated_tolerance_warns():
    with pytest.warns(UserWarning, match=r'solver.method = "dopri5" runs at rtol 0.0001.*'
                                         r'pass set=\{"solver.rtol": 1e-06, "solver.atol": 1e-06\}'):
        afsim.run(set={"solver.method": "dopri5"}, beats=3, transient=1)
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        afsim.run(beats=3, transient=1)  # Rodas4 at its validated 1e-4: no warning


def test_version_and_commit_are_the_programs(afsim_cli):
    """afsim.__version__ and afsim.__commit__ are what `afsim --version` prints (one version,
    written in CMakeLists.txt's project(); the commit of the build)."""
    import subprocess
    printed = subprocess.run([str(afsim_cli), "--version"], capture_output=True, text=True,
                             check=True).stdout.strip()
    expected = f"afsim {afsim.__version__}"
    if afsim.__commit__:
        expected += f" (commit {afsim.__commit__})"
    assert printed == expected
