"""afsim.calibrate: `afsim calibrate` from Python (docs/python.md, "Calibration").

A calibration is a file (read by the C++ reader as the CLI reads it) or a dict of the file's
structure, which calibration_toml() writes as TOML text, one line per entry, for the same reader
(load_calibration_text). The reader's messages name the dict's entries: the line numbers of the
text, "<dict>:LINE", become the entry on that line, "calibration['target'][0]['sd']".
The results are the CLI's files as text (made by the functions that write them,
calibration/calibration_outputs.hpp) read into DataFrames.
"""

from __future__ import annotations

import json
import math
import os
import re
import warnings
from dataclasses import dataclass
from io import StringIO
from typing import Any, Mapping

import numpy as np
import pandas as pd

from . import _afsim, _integer, _threads
from ._afsim import ConfigError, SimulationError

#: The source name of a dict's TOML text: summary.json's "file", the '#' lines of
#: calibrated.toml and samples.csv, and "<dict>:LINE" in messages before they name the entry.
DICT_SOURCE = "<dict>"
#: How messages name the dict (the entry on a line: calibration['parameter'][0]['lower']).
_DICT_NAME = "calibration"
_INT64 = (-(2**63), 2**63 - 1)
_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+\Z")


def _toml_string(s: str) -> str:
    """A TOML basic string: quotes and backslashes escaped, control characters as \\uXXXX."""
    out = ['"']
    for c in s:
        if c in '"\\':
            out.append("\\" + c)
        elif ord(c) < 0x20 or ord(c) == 0x7F:
            out.append("\\u%04X" % ord(c))
        else:
            out.append(c)
    out.append('"')
    return "".join(out)


def _toml_key(key: Any, where: str) -> str:
    if not isinstance(key, str):
        raise TypeError(f"{where}: keys must be strings, got {key!r}")
    return key if _BARE_KEY.match(key) else _toml_string(key)


def _toml_value(v: Any, where: str) -> str:
    """One value on one line (arrays and tables inline), as TOML; the reader checks its type."""
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        i = int(v)
        if not _INT64[0] <= i <= _INT64[1]:
            raise ConfigError(f"{where}: {i} is out of range: must be a 64-bit integer")
        return str(i)
    if isinstance(v, (float, np.floating)):
        x = float(v)
        if math.isnan(x):
            return "nan"
        if math.isinf(x):
            return "inf" if x > 0 else "-inf"
        return repr(x)  # the shortest text that reads back as x, valid TOML ("1e-05", "2.0")
    if isinstance(v, str):
        return _toml_string(v)
    if isinstance(v, os.PathLike):
        return _toml_string(os.fsdecode(v))
    if isinstance(v, Mapping):
        items = [f"{_toml_key(k, where)} = {_toml_value(x, f'{where}[{k!r}]')}"
                 for k, x in v.items()]
        return "{ " + ", ".join(items) + " }" if items else "{}"
    if isinstance(v, (list, tuple, np.ndarray)):
        items = v.tolist() if isinstance(v, np.ndarray) else v
        return "[" + ", ".join(_toml_value(x, f"{where}[{i}]") for i, x in enumerate(items)) + "]"
    raise TypeError(f"{where}: cannot pass a {type(v).__name__} in a calibration: {v!r}")


def _is_tables(v: Any) -> bool:
    return isinstance(v, (list, tuple)) and len(v) > 0 and all(isinstance(e, Mapping) for e in v)


def _toml_lines(calibration: Mapping[str, Any]) -> tuple[list[str], list[str]]:
    """The TOML lines of a calibration dict and, for each, the entry it holds."""
    lines: list[str] = []
    entries: list[str] = []

    def add(text: str, entry: str) -> None:
        lines.append(text)
        entries.append(entry)

    tables = []
    for k, v in calibration.items():
        where = f"{_DICT_NAME}[{k!r}]"
        if isinstance(v, Mapping) or _is_tables(v):
            tables.append((k, v, where))  # after the top-level values, as TOML needs
        else:
            add(f"{_toml_key(k, _DICT_NAME)} = {_toml_value(v, where)}", where)
    for k, v, where in tables:
        key = _toml_key(k, _DICT_NAME)
        for i, table in enumerate([v] if isinstance(v, Mapping) else v):
            at = where if isinstance(v, Mapping) else f"{where}[{i}]"
            add(f"[{key}]" if isinstance(v, Mapping) else f"[[{key}]]", at)
            for tk, tv in table.items():
                add(f"{_toml_key(tk, at)} = {_toml_value(tv, f'{at}[{tk!r}]')}", f"{at}[{tk!r}]")
    return lines, entries


def calibration_toml(calibration: Mapping[str, Any]) -> str:
    """The calibration file of a dict (the text afsim.calibrate reads for it): top-level values
    first, then a dict as a table ([fit]) and a list of dicts as tables ([[parameter]],
    [[target]]), one entry per line. Saved to a file, ``afsim calibrate`` reads the same
    calibration."""
    if not isinstance(calibration, Mapping):
        raise TypeError(f"{_DICT_NAME}: expected a dict, got {calibration!r}")
    lines, _ = _toml_lines(calibration)
    return "".join(line + "\n" for line in lines)


_SOURCE_LINE = re.compile(re.escape(DICT_SOURCE) + r"(?::(\d+))?")


def _name_entries(message: str, entries: list[str]) -> str:
    """A message about a dict's TOML text with "<dict>:LINE" as the entry on that line."""

    def entry(m: re.Match) -> str:
        if m.group(1) is None:
            return _DICT_NAME
        line = int(m.group(1))
        return entries[line - 1] if 1 <= line <= len(entries) else m.group(0)

    return _SOURCE_LINE.sub(entry, message)


@dataclass
class CalibrationResult:
    """A calibration, the outputs of ``afsim calibrate`` (docs/calibration.md, "Outputs") as
    Python objects, every number as in the CLI's files. ``fit``: fit.csv (each target: index,
    statistic, unit, hr_bpm, value, sd, start, fitted, start_residual_sd, residual_sd).
    ``parameters``: parameters.csv (key, scale, lower, upper, start, estimate, sd, ci95_lower,
    ci95_upper, at_bound as bool). ``correlation``: correlation.csv, indexed by key.
    ``starts``: starts.csv (one row per start; best as bool). ``history``: history.csv (every
    evaluation of every start). ``summary``: summary.json. ``calibrated_toml``: calibrated.toml,
    a config of the estimate. ``samples``: samples.csv (posterior_samples parameter sets, one
    column per key) or None. ``estimate``: {key: value} of the best start, unrounded (the CSV
    files print 6 significant digits; summary.json every digit). ``report``: fit.md."""

    fit: pd.DataFrame
    parameters: pd.DataFrame
    correlation: pd.DataFrame
    starts: pd.DataFrame
    history: pd.DataFrame
    summary: dict
    calibrated_toml: str
    samples: pd.DataFrame | None
    estimate: dict
    report: str


def _csv(text: str, strings: tuple[str, ...] = (), flags: tuple[str, ...] = (), **kw):
    """A CSV text of calibration_outputs: "nan" (the writers' non-finite numbers) as NaN, an
    empty cell of a text column as "", yes/no columns as bool, numbers read back exactly."""
    df = pd.read_csv(StringIO(text), keep_default_na=False, na_values=["nan"],
                     dtype={c: str for c in strings}, float_precision="round_trip", **kw)
    for c in flags:
        df[c] = df[c].map({"yes": True, "no": False}).astype(bool)
    return df


def _count(x: Any, name: str) -> int:
    v = _integer(x, name)
    if v is None:
        raise ConfigError(f"{name}: must be an integer, got None")
    return v


def calibrate(
    calibration: str | os.PathLike | Mapping[str, Any],
    *,
    starts: int = 1,
    threads: int | None = None,
    posterior_samples: int = 0,
    directory: str | os.PathLike | None = None,
) -> CalibrationResult:
    """Fit parameters to measured targets, as ``afsim calibrate FILE --starts K --threads T
    --posterior-samples N`` (without files; docs/calibration.md).

    calibration: the path of a calibration file (TOML), or a dict of the same structure
    ({"base": ..., "beats": ..., "hr_bpm": [...], "fit": {...}, "parameter": [{"key", "lower",
    "upper", ...}], "target": [{"index", "value", "sd", ...}]}). directory (a dict only): where
    a relative base config file is found (default: the current directory). starts: the file's
    start and starts - 1 Latin-hypercube points, [1, 1000]. threads: Jacobian columns in
    parallel (default: all cores; the results do not depend on it). posterior_samples: draw N
    parameter sets from the Laplace approximation into ``.samples`` (0: none).

    Bad input raises ConfigError with the CLI's message (for a dict, naming the entry); a
    calibration whose every start fails raises SimulationError. The CLI's warnings (a failed
    start, no convergence, not identifiable, an estimate at a bound) are UserWarnings.
    """
    starts_v = _count(starts, "starts")
    threads_v = _threads(threads)
    samples_v = _count(posterior_samples, "posterior_samples")
    if isinstance(calibration, Mapping):
        lines, entries = _toml_lines(calibration)
        text = "".join(line + "\n" for line in lines)
        folder = "" if directory is None else os.fsdecode(directory)
        try:
            d = _afsim.calibrate(None, text, DICT_SOURCE, folder, starts_v, threads_v, samples_v)
        except (ConfigError, SimulationError, RuntimeError) as e:
            message = _name_entries(str(e), entries)
            if message == str(e):
                raise
            raise type(e)(message) from None
    elif isinstance(calibration, (str, os.PathLike)):
        if directory is not None:
            raise ConfigError("directory: only with a dict (a file's relative base is found "
                              "next to the file)")
        entries = None
        d = _afsim.calibrate(os.fsdecode(calibration), None, "", "", starts_v, threads_v,
                             samples_v)
    else:
        raise ConfigError(f"{_DICT_NAME}: must be the path of a calibration file or a dict, got "
                          f"{calibration!r}")
    for w in d["warnings"]:
        warnings.warn(w if entries is None else _name_entries(w, entries), UserWarning,
                      stacklevel=2)
    return CalibrationResult(
        fit=_csv(d["fit_csv"], strings=("index", "statistic", "unit")),
        parameters=_csv(d["parameters_csv"], strings=("key", "scale"), flags=("at_bound",)),
        correlation=_csv(d["correlation_csv"], strings=("key",), index_col="key"),
        starts=_csv(d["starts_csv"], strings=("origin", "status", "termination"),
                    flags=("best",)),
        history=_csv(d["history_csv"], strings=("kind", "column", "status", "error")),
        summary=json.loads(d["summary_json"]),
        calibrated_toml=d["calibrated_toml"],
        samples=None if d["samples_csv"] is None else _csv(d["samples_csv"], comment="#"),
        estimate=dict(d["estimate"]),
        report=d["fit_md"],
    )
