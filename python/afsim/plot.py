"""Figures of afsim results with matplotlib (docs/python.md, "afsim.plot").

    pv_loops(run, beats=None, ax=None)         LV pressure-volume loops of traced beats,
                                               each labelled with the RR that filled it
    traces(run, columns, ax=None)              signals of the trace against time
    pressure_traces(run, ax=None)              P_la, P_lv, P_sas (the left heart and aorta)
    volume_traces(run, ax=None)                V_la, V_lv
    index_vs_hr(study, key, ax=None, reference=True)
                                               an index (mean +- SD) against heart rate,
                                               beside the paper's Table 1

``run`` is an afsim.RunResult from afsim.run(..., trace_beats=K) (the PV loops and traces need
K > 0); ``study`` an afsim.StudyResult, or a DataFrame in the layout of table1.csv. Each function
draws into ``ax`` when given, else into a new figure, and returns the Axes (its figure is
``ax.figure``). Without a display (no DISPLAY or WAYLAND_DISPLAY on Linux, and no MPLBACKEND),
matplotlib's Agg backend is selected, so figures can be saved on servers and in tests.
"""

from __future__ import annotations

import os
import sys
from typing import Iterable, Sequence

import matplotlib

if (
    sys.platform.startswith("linux")
    and "MPLBACKEND" not in os.environ
    and not os.environ.get("DISPLAY")
    and not os.environ.get("WAYLAND_DISPLAY")
    and "matplotlib.pyplot" not in sys.modules
):
    matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

import afsim  # noqa: E402

__all__ = ["pv_loops", "pv_loop_label", "traces", "pressure_traces", "volume_traces", "index_vs_hr", "beat_trace"]

AFSIM_COLOUR = "#0072B2"
PAPER_COLOUR = "#D55E00"


def _axes(ax, figsize=(6.4, 4.8)):
    if ax is not None:
        return ax
    _, ax = plt.subplots(figsize=figsize, layout="constrained")
    return ax


def _require_trace(run) -> pd.DataFrame:
    if run.trace is None or run.trace.empty:
        raise ValueError("the run has no trace: run it with trace_beats > 0, e.g. "
                         "afsim.run(..., trace_beats=5)")
    return run.trace


def beat_trace(run, beat: int) -> pd.DataFrame:
    """The trace rows of collected beat ``beat`` (1-based, as run.beats["beat"]): the samples
    from its onset up to the next beat's onset."""
    trace = _require_trace(run)
    row = run.beats.loc[run.beats["beat"] == beat]
    if row.empty:
        raise ValueError(f"no beat {beat} in the run (beats 1 to {len(run.beats)})")
    t0 = float(row["onset_s"].iloc[0])
    t1 = t0 + float(row["RR_s"].iloc[0])
    t = trace["t_s"].to_numpy()
    # The sample at the next onset closes the loop (it starts the next beat's samples).
    part = trace[(t >= t0 - 1e-12) & (t <= t1 + 1e-12)]
    if part.empty:
        raise ValueError(f"beat {beat} is not in the trace (the trace holds the first "
                         f"trace_beats collected beats, {trace['t_s'].iloc[0]:.3f} to "
                         f"{trace['t_s'].iloc[-1]:.3f} s)")
    return part


def _traced_beats(run) -> list[int]:
    trace = _require_trace(run)
    t = trace["t_s"].to_numpy()
    # A beat is complete in the trace when it ends within one sampling interval of its end.
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
    b = run.beats
    return b.loc[b["onset_s"] + b["RR_s"] <= t[-1] + 1.5 * dt, "beat"].astype(int).tolist()


def pv_loop_label(run, beat: int) -> str:
    """The legend entry of beat ``beat``'s PV loop: the interval that filled the volume it
    ejects, the RR *before* it (RR_s of beat - 1), not its own RR_s, which is the filling at
    the loop's end (docs/python.md, "PV loops and beats.csv"). The first collected beat's
    filling interval is not among the collected beats."""
    prev = run.beats.loc[run.beats["beat"] == beat - 1, "RR_s"]
    if not prev.empty:
        return f"beat {beat} (preceding RR {float(prev.iloc[0]):.3f} s)"
    transient = (run.summary or {}).get("transient_beats", 0)
    return f"beat {beat} (after the transient)" if transient else \
        f"beat {beat} (from the initial state)"


def pv_loops(run, beats: Iterable[int] | None = None, ax=None, cmap: str = "viridis"):
    """Left-ventricular pressure-volume loops (P_lv against V_lv) of the chosen collected
    beats (default: every beat of the trace), one colour per beat, labelled with the RR
    interval that filled it, the one before the beat (pv_loop_label)."""
    chosen = list(beats) if beats is not None else _traced_beats(run)
    if not chosen:
        raise ValueError("no complete beat in the trace: use a larger trace_beats")
    ax = _axes(ax)
    colours = matplotlib.colormaps[cmap](np.linspace(0.0, 0.9, len(chosen)))
    for colour, beat in zip(colours, chosen):
        part = beat_trace(run, beat)
        ax.plot(part["V_lv_ml"], part["P_lv_mmHg"], color=colour, lw=1.5,
                label=pv_loop_label(run, beat))
    ax.set_xlabel("LV volume [ml]")
    ax.set_ylabel("LV pressure [mmHg]")
    hr = run.summary.get("hr_bpm")
    rhythm = run.summary.get("rhythm", "")
    ax.set_title(f"LV pressure-volume loops ({rhythm}, {hr:.4g} bpm)" if hr else
                 "LV pressure-volume loops")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", loc="upper right")
    return ax


_LABELS = {
    "P_la_mmHg": "P_la (left atrium)",
    "P_lv_mmHg": "P_lv (left ventricle)",
    "P_sas_mmHg": "P_sas (aortic sinus)",
    "P_sat_mmHg": "P_sat (systemic arteries)",
    "P_ra_mmHg": "P_ra (right atrium)",
    "P_rv_mmHg": "P_rv (right ventricle)",
    "P_pas_mmHg": "P_pas (pulmonary sinus)",
    "V_la_ml": "V_la (left atrium)",
    "V_lv_ml": "V_lv (left ventricle)",
    "V_ra_ml": "V_ra (right atrium)",
    "V_rv_ml": "V_rv (right ventricle)",
}


def traces(run, columns: Sequence[str], ax=None, ylabel: str | None = None):
    """Signals of the trace (columns of trace.csv, e.g. "P_lv_mmHg") against time, with the
    beat onsets as faint vertical lines."""
    trace = _require_trace(run)
    missing = [c for c in columns if c not in trace.columns]
    if missing:
        raise ValueError(f"not trace columns: {missing} (columns: {list(trace.columns)})")
    ax = _axes(ax, figsize=(8, 4))
    t = trace["t_s"]
    for c in columns:
        ax.plot(t, trace[c], lw=1.2, label=_LABELS.get(c, c))
    t0, t1 = float(t.iloc[0]), float(t.iloc[-1])
    for onset in run.beats["onset_s"]:
        if t0 <= onset <= t1:
            ax.axvline(onset, color="0.8", lw=0.6, zorder=0)
    ax.set_xlabel("time [s]")
    if ylabel is None:
        units = {c.rsplit("_", 1)[-1] for c in columns}
        ylabel = {"mmHg": "pressure [mmHg]", "ml": "volume [ml]", "mlps": "flow [ml/s]"}.get(
            units.pop(), "") if len(units) == 1 else ""
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", loc="upper right")
    return ax


def pressure_traces(run, ax=None):
    """Left atrial, left ventricular and aortic-sinus pressure against time."""
    return traces(run, ["P_la_mmHg", "P_lv_mmHg", "P_sas_mmHg"], ax=ax)


def volume_traces(run, ax=None):
    """Left atrial and left ventricular volume against time."""
    return traces(run, ["V_la_ml", "V_lv_ml"], ax=ax)


def _table(study) -> pd.DataFrame:
    if isinstance(study, pd.DataFrame):
        return study
    return study.table


def _series(table: pd.DataFrame, key: str):
    rows = table.loc[table["key"] == key]
    if rows.empty:
        raise ValueError(f"no index '{key}' in the table (keys: {table['key'].tolist()})")
    row = rows.iloc[0]
    rates = [c[len("mean_"):] for c in table.columns if c.startswith("mean_")]
    hr = np.array([float(r) for r in rates])
    mean = np.array([float(row["mean_" + r]) for r in rates])
    sd = np.array([float(row["sd_" + r]) for r in rates])
    return hr, mean, sd, str(row["unit"])


def index_vs_hr(study, key: str, ax=None, reference: bool = True, label: str = "afsim"):
    """Index ``key`` (mean +- SD) against heart rate from a study, and, with ``reference``,
    the paper's values (Anselmino et al. 2015, Table 1: afsim.reference_table1()) beside it."""
    hr, mean, sd, unit = _series(_table(study), key)
    ax = _axes(ax)
    ax.errorbar(hr, mean, yerr=sd, color=AFSIM_COLOUR, marker="o", lw=2, capsize=3, label=label)
    if reference:
        ref = afsim.reference_table1()
        if (ref["key"] == key).any():
            rhr, rmean, rsd, _ = _series(ref, key)
            dx = 1.5  # side by side, not on top of each other
            ax.errorbar(rhr + dx, rmean, yerr=rsd, color=PAPER_COLOUR, marker="s", ls="none",
                        mfc="none", capsize=3, label="Anselmino et al. 2015")
    ax.set_xlabel("heart rate [bpm]")
    ax.set_ylabel(f"{key} [{unit}]" if unit and unit != "1" else key)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax
