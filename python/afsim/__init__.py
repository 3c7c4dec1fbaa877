"""afsim: the cardiovascular system in atrial fibrillation, from Python (docs/python.md).

The simulation is afsim's C++ core (the extension ``afsim._afsim``); this package turns its
results into pandas DataFrames and dicts laid out as the CLI's files:

    run(...)       one run (``afsim run``): .beats (beats.csv), .summary (summary.json),
                   .trace (trace.csv), .parameters
    study(...)     the rate study (``afsim study``): .table (table1.csv), .tidy, .runs
    compare(...)   AF beside sinus rhythm (``afsim compare``): .table (compare.csv), .af, .nsr
    calibrate(...) a calibration (``afsim calibrate``) from a file or a dict: .fit (fit.csv),
                   .parameters, .correlation, .starts, .history, .summary, .estimate, ...
    params(...)    a resolved parameter set (``afsim params``) as a dict; params_toml: as TOML
    presets()      the shipped presets (``afsim presets``)
    reference_table1()  the paper's Table 1 (data/reference/anselmino2015_table1.csv)
    index_catalog()     key, unit, kind and description of the 29 indexes

Parameters are built as the CLI builds them: ``preset`` (--preset), ``set`` (--set: a dict
{key: value} or a list of "key=value" strings), and the shortcuts ``rhythm``, ``hr``,
``beats``, ``transient``, ``seed``. Bad input raises ConfigError (a ValueError) and a failed
simulation SimulationError (a RuntimeError), with the CLI's messages. The GIL is released
while simulating (Python threads run cases in parallel) and Ctrl-C stops a run within a beat.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass
from io import StringIO
from typing import Any, Iterable, Mapping, Sequence

import numpy as np
import pandas as pd

from . import _afsim
from ._afsim import ConfigError, SimulationError

__version__ = _afsim.__version__
#: The git commit the module was built from ("622942c", "-dirty" with local changes; "" from a
#: source archive), as `afsim --version` and every output's provenance name it.
__commit__ = _afsim.__commit__

__all__ = [
    "ConfigError",
    "SimulationError",
    "RunResult",
    "StudyResult",
    "ComparisonResult",
    "CalibrationResult",
    "run",
    "study",
    "compare",
    "calibrate",
    "calibration_toml",
    "params",
    "params_toml",
    "presets",
    "parameter_keys",
    "reference_table1",
    "index_catalog",
    "DEFAULT_HEART_RATES",
]

#: The heart rates of the paper's study (and of ``afsim study``).
DEFAULT_HEART_RATES = (50.0, 70.0, 90.0, 110.0, 130.0)


def _set_value(key: str, value: Any) -> bool | int | float | str:
    """A dict value of ``set`` as the typed value of an override (bool, int, float or str)."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value)
    if isinstance(value, str):
        return value
    raise TypeError(f"set['{key}']: cannot pass a {type(value).__name__} as a parameter value: "
                    f"{value!r}")


def _overrides(set: Mapping[str, Any] | Iterable[str] | None) -> list[tuple]:
    """The entries of ``set`` (--set), in order, as the extension takes them: (key, value, text,
    origin). A dict gives typed values {key: value} named set['key'] in messages; a string or a
    list of strings gives TOML text "key=value" named set[i] 'key=value'."""
    if set is None:
        return []
    if isinstance(set, Mapping):
        out = []
        for key, value in set.items():
            if not isinstance(key, str):
                raise TypeError(f"set: keys must be strings (dotted configuration keys), got "
                                f"{key!r}")
            out.append((key, _set_value(key, value), "", f"set['{key}']"))
        return out
    if isinstance(set, str):
        return [("", None, set, f"set {set!r}")]
    out = []
    for i, text in enumerate(set):
        if not isinstance(text, str):
            raise TypeError(f"set[{i}]: expected a 'key=value' string, got {text!r}")
        out.append(("", None, text, f"set[{i}] {text!r}"))
    return out


def _string(x: Any, name: str) -> str | None:
    if x is None or isinstance(x, str):
        return x
    raise ConfigError(f"{name}: must be a string, got {x!r}")


def _number(x: Any, name: str) -> float | None:
    if x is None:
        return None
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, (int, float, np.integer, np.floating)):
        raise ConfigError(f"{name}: must be a number, got {x!r}")
    return float(x)


_INT64 = (-(2**63), 2**63 - 1)


def _integer(x: Any, name: str) -> int | None:
    if x is None:
        return None
    if isinstance(x, (int, np.integer)) and not isinstance(x, (bool, np.bool_)):
        v = int(x)
    elif isinstance(x, (float, np.floating)) and math.isfinite(x) and float(x).is_integer():
        v = int(x)
    else:
        raise ConfigError(f"{name}: must be an integer, got {x!r}")
    if not _INT64[0] <= v <= _INT64[1]:
        raise ConfigError(f"{name}: {v} is out of range: must be a 64-bit integer")
    return v


def _seed(x: Any) -> int | None:
    """``seed``: a negative one gets the config loader's range message (naming seed), as does
    one above int64, which cannot cross to it."""
    if isinstance(x, (int, np.integer)) and not isinstance(x, (bool, np.bool_)) and x > _INT64[1]:
        raise ConfigError(f"seed: key 'simulation.seed' = {int(x)} is out of range: must be "
                          "[0, 9.2e+18]")
    return _integer(x, "seed")


def _threads(threads: Any) -> int:
    if threads is None:
        return max(1, os.cpu_count() or 1)
    v = _integer(threads, "threads")
    if not 1 <= v <= 256:
        raise ConfigError(f"threads: {v} is out of range: must be [1, 256]")
    return v


def _heart_rates(hr: Any) -> list[float]:
    """``hr`` of study and compare: one rate or a one-dimensional sequence of rates [bpm]."""
    if isinstance(hr, (str, bytes)):
        raise ConfigError(f"hr: must be a number or a sequence of numbers [bpm], got {hr!r}")
    a = np.asarray(hr, dtype=object)
    if a.ndim == 0:
        return [_number(hr, "hr")]
    if a.ndim != 1:
        raise ConfigError(f"hr: must be one heart rate or a one-dimensional sequence of them, "
                          f"got an array of shape {a.shape}")
    return [_number(h, f"hr[{i}]") for i, h in enumerate(a.tolist())]


def _rr(rr: Any) -> list[float] | None:
    """``rr`` of run: a one-dimensional sequence of RR intervals [s]."""
    if rr is None:
        return None
    try:
        a = np.asarray(rr, dtype=np.float64)
    except (TypeError, ValueError):
        raise ConfigError("rr: must be a one-dimensional sequence of RR intervals [s] "
                          f"(numbers), got {rr!r}") from None
    if a.ndim != 1:
        raise ConfigError("rr: must be a one-dimensional sequence of RR intervals [s], got "
                          + (f"an array of shape {a.shape}" if a.ndim else f"{rr!r}"))
    return a.tolist()


@dataclass
class RunResult:
    """One run. ``beats``: one row per collected beat, the columns of beats.csv (beat, onset_s,
    RR_s, HR_bpm, the 29 index keys; temporal indexes hold the beat mean of the signal).
    ``trace``: the first ``trace_beats`` collected beats sampled every ``trace_dt`` s, the
    columns of trace.csv (t_s, the 22 states, the algebraic pressures and valve flows; empty
    without trace_beats). ``summary``: summary.json as a dict (``summary["indexes"][key]`` has
    mean, sd, unit, kind). ``parameters``: the resolved parameter set (summary["parameters"])."""

    beats: pd.DataFrame
    summary: dict
    trace: pd.DataFrame
    parameters: dict

    def index(self, key: str) -> dict:
        """``summary["indexes"][key]``: mean, sd, unit and kind of one index."""
        return self.summary["indexes"][key]


@dataclass
class StudyResult:
    """A rate study. ``table``: Table 1 in the layout of table1.csv, one row per index
    (key, unit, mean_<hr>, sd_<hr> for each heart rate, max_var_pct), numbers unrounded.
    ``runs``: summary.json of each heart rate (in the order of heart_rates_bpm).
    ``parameters``: the base parameter set."""

    table: pd.DataFrame
    runs: list[dict]
    heart_rates_bpm: list[float]
    parameters: dict
    wall_seconds: float

    @property
    def tidy(self) -> pd.DataFrame:
        """Table 1 in long form: one row per (index, heart rate) with key, unit, hr_bpm, mean,
        sd, and max_var_pct of the index."""
        return _tidy_table1(self.table)

    def summary(self, hr_bpm: float) -> dict:
        """summary.json of the run at heart rate ``hr_bpm``."""
        for hr, s in zip(self.heart_rates_bpm, self.runs):
            if abs(hr - hr_bpm) < 1e-9:
                return s
        raise KeyError(f"no run at {hr_bpm} bpm (heart rates: {self.heart_rates_bpm})")


@dataclass
class ComparisonResult:
    """AF beside sinus rhythm. ``table``: the layout of compare.csv, one row per index (key,
    unit, then af_mean_<hr>, af_sd_<hr>, nsr_mean_<hr>, nsr_sd_<hr>, diff_pct_<hr> per heart
    rate; diff_pct = 100 (af_mean - nsr_mean) / |nsr_mean|). ``af``, ``nsr``: the two studies."""

    table: pd.DataFrame
    af: StudyResult
    nsr: StudyResult
    wall_seconds: float


def _frame(columns: Sequence[str], values: np.ndarray) -> pd.DataFrame:
    return pd.DataFrame(np.asarray(values).reshape(-1, len(columns)), columns=list(columns))


def _beats_frame(columns: Sequence[str], values: np.ndarray) -> pd.DataFrame:
    df = _frame(columns, values)
    df["beat"] = df["beat"].astype(np.int64)
    return df


def _tidy_table1(table: pd.DataFrame) -> pd.DataFrame:
    rows = []
    rates = [c[len("mean_"):] for c in table.columns if c.startswith("mean_")]
    for _, r in table.iterrows():
        for rate in rates:
            rows.append(
                {
                    "key": r["key"],
                    "unit": r["unit"],
                    "hr_bpm": float(rate),
                    "mean": r["mean_" + rate],
                    "sd": r["sd_" + rate],
                    "max_var_pct": r["max_var_pct"],
                }
            )
    return pd.DataFrame(rows, columns=["key", "unit", "hr_bpm", "mean", "sd", "max_var_pct"])


def _study_result(d: dict) -> StudyResult:
    return StudyResult(
        table=pd.DataFrame(d["table"]),
        runs=[json.loads(s) for s in d["runs"]],
        heart_rates_bpm=list(d["heart_rates_bpm"]),
        parameters=json.loads(d["parameters"]),
        wall_seconds=float(d["wall_seconds"]),
    )


def run(
    preset: str | None = None,
    rhythm: str | None = None,
    hr: float | None = None,
    beats: int | None = None,
    seed: int | None = None,
    set: Mapping[str, Any] | Iterable[str] | None = None,
    rr: Sequence[float] | np.ndarray | None = None,
    trace_beats: int = 0,
    transient: int | None = None,
    trace_dt: float = 1e-3,
) -> RunResult:
    """Simulate one rhythm at one heart rate, as ``afsim run`` (without files).

    preset: a shipped preset (``presets()``; default anselmino2015-af). rhythm: af, nsr, ...
    (--rhythm). hr: mean heart rate [bpm] (--hr). beats: collected beats (--beats).
    seed: seed of the random RR stream (--seed). set: overrides (--set), {key: value} or
    ["key=value", ...]. rr: a recorded series of RR intervals [s] to play back (in place of
    --rr-file; excludes rhythm, hr and beats: the beats are len(rr), the rate 60 / mean(rr)).
    trace_beats: sample the first K collected beats into ``.trace`` (--trace-beats), every
    trace_dt s (--trace-dt). transient: beats simulated and discarded first (--transient).
    """
    d = _afsim.run(
        *_model_args(preset, rhythm, hr, beats, seed, set, transient),
        _rr(rr),
        _integer(trace_beats, "trace_beats") or 0,
        _number(trace_dt, "trace_dt"),
    )
    return RunResult(
        beats=_beats_frame(d["beat_columns"], d["beats"]),
        summary=json.loads(d["summary"]),
        trace=_frame(d["trace_columns"], d["trace"]),
        parameters=json.loads(d["parameters"]),
    )


def study(
    hr: float | Iterable[float] = DEFAULT_HEART_RATES,
    beats: int | None = None,
    threads: int | None = None,
    preset: str | None = None,
    rhythm: str | None = None,
    seed: int | None = None,
    set: Mapping[str, Any] | Iterable[str] | None = None,
    transient: int | None = None,
) -> StudyResult:
    """The rate study, as ``afsim study --no-figures`` (without files): one run per heart rate
    (default 50, 70, 90, 110, 130 bpm; AF unless ``rhythm`` says otherwise), ``threads`` of
    them at a time (default: all cores). Heart rate h draws from random stream round(1000 h)
    of the seed, so the numbers do not depend on threads or on the other heart rates.
    Returns a StudyResult (``.table`` as table1.csv, ``.tidy``, ``.runs``)."""
    d = _afsim.study(
        *_model_args(preset, rhythm, hr, beats, seed, set, transient, _heart_rates),
        _threads(threads),
    )
    return _study_result(d)


def compare(
    hr: float | Iterable[float] = DEFAULT_HEART_RATES,
    beats: int | None = None,
    threads: int | None = None,
    preset: str | None = None,
    seed: int | None = None,
    set: Mapping[str, Any] | Iterable[str] | None = None,
    transient: int | None = None,
) -> ComparisonResult:
    """AF beside sinus rhythm with the same heart, as ``afsim compare`` (without files): the
    rate study twice over the same heart rates, AF (passive atria) and NSR (active atria of the
    nsr preset), everything else shared. Returns a ComparisonResult (``.table`` as compare.csv;
    ``.af``, ``.nsr`` as study())."""
    # No rhythm: the comparison sets both itself (afsim compare has no --rhythm).
    d = _afsim.compare(
        *_model_args(preset, None, hr, beats, seed, set, transient, _heart_rates),
        _threads(threads),
    )
    return ComparisonResult(
        table=pd.DataFrame(d["table"]),
        af=_study_result(d["af"]),
        nsr=_study_result(d["nsr"]),
        wall_seconds=float(d["wall_seconds"]),
    )


def _model_args(preset, rhythm, hr, beats, seed, set, transient, heart_rate=None):
    """The leading arguments of every _afsim function that builds a parameter set, checked in
    this order: preset, overrides, rhythm, heart rate (``heart_rate``: one number by default,
    _heart_rates for the list of a study), beats, transient, seed."""
    return (
        _string(preset, "preset"),
        _overrides(set),
        _string(rhythm, "rhythm"),
        heart_rate(hr) if heart_rate else _number(hr, "hr"),
        _integer(beats, "beats"),
        _integer(transient, "transient"),
        _seed(seed),
    )


def params(
    preset: str | None = None,
    rhythm: str | None = None,
    hr: float | None = None,
    beats: int | None = None,
    seed: int | None = None,
    set: Mapping[str, Any] | Iterable[str] | None = None,
    transient: int | None = None,
) -> dict:
    """The resolved parameter set (as summary.json's "parameters"): {"name": preset, section:
    {key: value}}, e.g. params()["rhythm"]["hr_bpm"]."""
    return json.loads(_afsim.params_json(*_model_args(preset, rhythm, hr, beats, seed, set, transient)))


def params_toml(
    preset: str | None = None,
    rhythm: str | None = None,
    hr: float | None = None,
    beats: int | None = None,
    seed: int | None = None,
    set: Mapping[str, Any] | Iterable[str] | None = None,
    transient: int | None = None,
) -> str:
    """The resolved parameter set as the TOML of ``afsim params`` (loadable with --config)."""
    return _afsim.params_toml(*_model_args(preset, rhythm, hr, beats, seed, set, transient))


def presets() -> list[str]:
    """Names of the shipped presets (``afsim presets``)."""
    return list(_afsim.presets())


def parameter_keys() -> list[str]:
    """Every configuration key, dotted ("heart.lv.V0_ml")."""
    return list(_afsim.parameter_keys())


def reference_table1() -> pd.DataFrame:
    """Table 1 of Anselmino et al. 2015 (data/reference/anselmino2015_table1.csv, compiled
    into the library), in the layout of table1.csv: key, unit, mean_<hr>, sd_<hr>, ...,
    max_var_pct."""
    return pd.read_csv(StringIO(_afsim.reference_table1_csv()), comment="#")


def index_catalog() -> pd.DataFrame:
    """The 29 indexes in Table 1 order: key, unit, kind (temporal or per_beat), description."""
    return pd.DataFrame(_afsim.index_catalog(), columns=["key", "unit", "kind", "description"])


# After the helpers it uses (_integer, _threads).
from ._calibration import CalibrationResult, calibrate, calibration_toml  # noqa: E402
