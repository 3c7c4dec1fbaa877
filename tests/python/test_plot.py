"""afsim.plot: each figure renders to a non-empty PNG, and draws the numbers it is given (the
PV loops are the trace's V_lv/P_lv of each beat, index_vs_hr the study's and the paper's
means)."""

import os
import subprocess
import sys

import matplotlib
import numpy as np
import pytest

import afsim
import afsim.plot as aplot


@pytest.fixture(scope="module")
def traced_run():
    return afsim.run(hr=75, beats=6, seed=7, trace_beats=4)


@pytest.fixture(scope="module")
def short_study():
    return afsim.study(hr=[50, 90, 130], beats=20, seed=1, transient=5, threads=2)


def save(ax, path):
    assert isinstance(ax, matplotlib.axes.Axes)
    ax.figure.savefig(path, dpi=60)
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000
    matplotlib.pyplot.close(ax.figure)


def test_backend_is_agg_without_a_display():
    env = {k: v for k, v in os.environ.items()
           if k not in ("DISPLAY", "WAYLAND_DISPLAY", "MPLBACKEND")}
    code = "import afsim.plot, matplotlib; print(matplotlib.get_backend())"
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True).stdout
    assert out.strip().lower() == "agg"


def test_pv_loops_are_the_traced_beats(traced_run, tmp_path):
    ax = aplot.pv_loops(traced_run)
    assert len(ax.lines) == 4  # every complete beat of the trace
    loop = aplot.beat_trace(traced_run, 2)
    assert np.array_equal(ax.lines[1].get_xdata(), loop["V_lv_ml"].to_numpy())
    assert np.array_equal(ax.lines[1].get_ydata(), loop["P_lv_mmHg"].to_numpy())
    # One beat: from its onset to the next onset, at the trace's 1 ms.
    rr = traced_run.beats.loc[1, "RR_s"]
    assert len(loop) == pytest.approx(rr / 1e-3, abs=2)
    # A left-ventricular loop: end-systolic ~50 ml, end-diastolic ~120 ml, peak ~110 mmHg.
    assert 30 < loop["V_lv_ml"].min() < 70 < 100 < loop["V_lv_ml"].max() < 160
    assert 0 <= loop["P_lv_mmHg"].min() < 15 and 80 < loop["P_lv_mmHg"].max() < 140
    save(ax, tmp_path / "pv.png")


def test_pv_loops_are_labelled_with_the_rr_that_filled_them(traced_run):
    ax = aplot.pv_loops(traced_run)
    rr = traced_run.beats["RR_s"].to_numpy()
    labels = [l.get_label() for l in ax.lines]
    # Beat n ejects what filled during the interval before it (RR_s of beat n - 1).
    assert labels == ["beat 1 (after the transient)"] + [
        f"beat {n} (preceding RR {rr[n - 2]:.3f} s)" for n in (2, 3, 4)]
    # That interval sets where the loop starts (its end-diastolic volume at the onset): the
    # longer the preceding RR, the fuller the ventricle, in the order of the labels' RRs.
    start = [aplot.beat_trace(traced_run, n)["V_lv_ml"].iloc[0] for n in (2, 3, 4)]
    assert np.argsort(start).tolist() == np.argsort(rr[0:3]).tolist()
    matplotlib.pyplot.close(ax.figure)
    assert aplot.pv_loop_label(afsim.run(hr=75, beats=2, transient=0, trace_beats=1), 1) == \
        "beat 1 (from the initial state)"


def test_pv_loops_of_chosen_beats_into_a_given_axes(traced_run, tmp_path):
    fig, (a, b) = matplotlib.pyplot.subplots(1, 2)
    assert aplot.pv_loops(traced_run, beats=[1, 3], ax=b) is b
    assert len(b.lines) == 2 and len(a.lines) == 0
    save(b, tmp_path / "pv2.png")
    with pytest.raises(ValueError, match="not in the trace"):
        aplot.pv_loops(traced_run, beats=[6])
    with pytest.raises(ValueError, match="trace_beats > 0"):
        aplot.pv_loops(afsim.run(hr=75, beats=2))


def test_pressure_and_volume_traces(traced_run, tmp_path):
    ax = aplot.pressure_traces(traced_run)
    assert [l.get_label() for l in ax.lines][:3] == [
        "P_la (left atrium)", "P_lv (left ventricle)", "P_sas (aortic sinus)"]
    assert np.array_equal(ax.lines[1].get_ydata(), traced_run.trace["P_lv_mmHg"].to_numpy())
    assert ax.get_ylabel() == "pressure [mmHg]"
    save(ax, tmp_path / "p.png")
    ax = aplot.volume_traces(traced_run)
    assert ax.get_ylabel() == "volume [ml]"
    save(ax, tmp_path / "v.png")
    with pytest.raises(ValueError, match="not trace columns"):
        aplot.traces(traced_run, ["P_nowhere"])


def test_index_vs_hr_with_the_papers_values(short_study, tmp_path):
    ax = aplot.index_vs_hr(short_study, "EF")
    afsim_line, paper_line = ax.containers  # the two errorbar plots
    assert np.array_equal(afsim_line.lines[0].get_xdata(), [50.0, 90.0, 130.0])
    ef = short_study.table.set_index("key").loc["EF"]
    assert np.array_equal(afsim_line.lines[0].get_ydata(),
                          [ef["mean_50"], ef["mean_90"], ef["mean_130"]])
    ref = afsim.reference_table1().set_index("key").loc["EF"]
    assert paper_line.lines[0].get_ydata()[0] == ref["mean_50"]  # 61.08 %
    assert ax.get_ylabel() == "EF [%]"
    save(ax, tmp_path / "ef.png")
    ax = aplot.index_vs_hr(short_study.table, "SW_PVA", reference=False)
    assert len(ax.containers) == 1
    save(ax, tmp_path / "swpva.png")
    with pytest.raises(ValueError, match="no index 'XYZ'"):
        aplot.index_vs_hr(short_study, "XYZ")
