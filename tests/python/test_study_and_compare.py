"""afsim.study against `afsim study --no-figures` (table1.csv: numbers to its printed precision,
6 significant digits and max_var_pct to 0.1) and afsim.compare against the study and against
`afsim compare --no-figures` (compare.csv). The in-memory studies sample no trace and the CLI
traces its default 10 beats: a trace is an observer (tests/solver/test_trace_sampling.cpp), so
the numbers are the same."""

import math

import numpy as np
import pandas as pd
import pytest

import afsim
from conftest import run_cli

OPTIONS = dict(hr=[70, 110], beats=30, seed=3, transient=10)
CLI_OPTIONS = ["--hr", "70,110", "--beats", "30", "--seed", "3", "--transient", "10",
               "--threads", "2", "--quiet"]


def six(v: float) -> float:
    """v as table1.csv / compare.csv print it (6 significant digits, csv_cells.hpp)."""
    return float("%.6g" % v)


def assert_table_as_printed(frame: pd.DataFrame, csv: pd.DataFrame, fixed1=()):
    assert list(frame.columns) == list(csv.columns)
    assert frame["key"].tolist() == csv["key"].tolist()
    assert frame["unit"].astype(str).tolist() == csv["unit"].astype(str).tolist()
    for column in frame.columns[2:]:
        for key, got, want in zip(frame["key"], frame[column], csv[column]):
            printed = float("%.1f" % got) if column in fixed1 else six(got)
            assert (math.isnan(printed) and math.isnan(want)) or printed == want, (column, key)


@pytest.fixture(scope="module")
def py_study():
    return afsim.study(threads=2, **OPTIONS)


def test_study_table_equals_the_cli_table1_csv(py_study, afsim_cli, tmp_path):
    run_cli(afsim_cli, "study", *CLI_OPTIONS, "--no-figures", "--out", str(tmp_path))
    csv = pd.read_csv(tmp_path / "table1.csv", comment="#")
    assert list(py_study.table.columns) == ["key", "unit", "mean_70", "sd_70", "mean_110",
                                            "sd_110", "max_var_pct"]
    assert len(py_study.table) == 29
    assert_table_as_printed(py_study.table, csv, fixed1=("max_var_pct",))


def test_study_runs_are_the_per_heart_rate_summaries(py_study):
    assert py_study.heart_rates_bpm == [70.0, 110.0]
    assert [s["hr_bpm"] for s in py_study.runs] == [70.0, 110.0]
    ef = py_study.table.set_index("key").loc["EF"]
    assert py_study.summary(110)["indexes"]["EF"]["mean"] == ef["mean_110"]
    assert py_study.summary(70)["beats"] == 30
    assert py_study.parameters["rhythm"]["kind"] == "af"
    with pytest.raises(KeyError):
        py_study.summary(90)


def test_tidy_is_the_table_in_long_form(py_study):
    tidy = py_study.tidy
    assert list(tidy.columns) == ["key", "unit", "hr_bpm", "mean", "sd", "max_var_pct"]
    assert len(tidy) == 29 * 2
    row = tidy[(tidy["key"] == "SV") & (tidy["hr_bpm"] == 110.0)].iloc[0]
    wide = py_study.table.set_index("key").loc["SV"]
    assert row["mean"] == wide["mean_110"] and row["sd"] == wide["sd_110"]


def test_study_does_not_depend_on_threads_or_the_other_heart_rates(py_study):
    one = afsim.study(threads=1, hr=[110], beats=30, seed=3, transient=10)
    a = py_study.table.set_index("key")
    b = one.table.set_index("key")
    assert np.array_equal(a["mean_110"].to_numpy(), b["mean_110"].to_numpy())
    assert np.array_equal(a["sd_110"].to_numpy(), b["sd_110"].to_numpy())


def test_study_run_equals_a_run_with_the_study_stream():
    # rate_study.hpp: heart rate h draws from random stream round(1000 h); a plain run uses
    # stream 0, so the study's 70 bpm is not afsim.run(hr=70) but has its parameters.
    s = afsim.study(hr=[70], beats=5, seed=3, transient=2, threads=1)
    r = afsim.run(hr=70, beats=5, seed=3, transient=2)
    assert s.runs[0]["parameters"] == r.parameters


@pytest.fixture(scope="module")
def py_compare():
    return afsim.compare(threads=2, **OPTIONS)


def test_compare_af_half_is_the_study_and_diff_is_relative_to_nsr(py_compare, py_study):
    pd.testing.assert_frame_equal(py_compare.af.table, py_study.table)
    assert py_compare.nsr.parameters["rhythm"]["kind"] == "nsr"
    t = py_compare.table.set_index("key")
    assert list(py_compare.table.columns[:7]) == ["key", "unit", "af_mean_70", "af_sd_70",
                                                  "nsr_mean_70", "nsr_sd_70", "diff_pct_70"]
    nsr = py_compare.nsr.table.set_index("key")
    for key in ("SV", "EF", "P_sas", "CO"):
        assert t.loc[key, "nsr_mean_110"] == nsr.loc[key, "mean_110"]
        a, n = t.loc[key, "af_mean_110"], t.loc[key, "nsr_mean_110"]
        assert t.loc[key, "diff_pct_110"] == pytest.approx(100 * (a - n) / abs(n), rel=1e-12)


def test_compare_halves_parameters_are_the_base_through_the_loader_with_each_rhythm():
    # Each half's parameter set is a set the loader accepts: a base at a rate the AF law does not
    # admit has no AF counterpart, and is refused (before anything runs) naming the AF half.
    with pytest.raises(afsim.ConfigError, match="^AF: .*49.4"):
        afsim.compare(hr=[70], beats=5, transient=1, preset="nsr", set={"rhythm.hr_bpm": 170})


def test_compare_table_equals_the_cli_compare_csv(py_compare, afsim_cli, tmp_path):
    run_cli(afsim_cli, "compare", *CLI_OPTIONS, "--no-figures", "--out", str(tmp_path))
    csv = pd.read_csv(tmp_path / "compare.csv", comment="#")
    assert_table_as_printed(py_compare.table, csv)


def test_reference_table1_is_the_papers_table():
    ref = afsim.reference_table1()
    assert len(ref) == 29
    assert list(ref.columns) == ["key", "unit"] + [
        f"{s}_{h}" for h in (50, 70, 90, 110, 130) for s in ("mean", "sd")] + ["max_var_pct"]
    assert ref["key"].tolist() == afsim.index_catalog()["key"].tolist()
