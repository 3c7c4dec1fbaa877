#!/usr/bin/env python3
"""The parameter space (issue 22 item 4, docs/reliability.md): a Latin hypercube of CASES
cases over the schema's admissible range of every numeric key (parameter_space_design), each
run as `afsim run --beats BEATS --transient 0` in its own process under a time limit, and each
outcome classified:

  completed  exit 0, every index's mean and SD finite, no nan/inf in summary.json, none in
             beats.csv but the rows of the incomplete beats (a beat without an ejection, whose
             es/ed indexes are NaN as documented: docs/model.md 10.1), the blood volume conserved (max drift <= 1e-6 of the initial volume)
  refused    exit 2 with one line "afsim: error: ..." (validation), grouped by its message
  failed     exit 1 with one line "afsim: error: simulation failed: ...", grouped by its message
  hang       still running after TIMEOUT s (killed)
  crash      killed by a signal
  other      anything else (a nan, a drift, a second line, an unknown exit code, ...)

Prints a Markdown table of the outcomes with the message groups and writes OUT/cases.csv (one
row per case: number, outcome, exit code, seconds, message). Exits 1 if any case is a hang, a
crash or other.

  nice bench/parameter-space.py [--afsim build/afsim] [--design-tool
      build/bench/parameter_space_design] [--preset P] [--set KEY=VALUE ...] [--cases 500]
      [--beats 20] [--seed 2026] [--timeout 300] [--out DIR]
"""
import argparse
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from collections import Counter, defaultdict


def run_case(afsim, preset, fixed, beats, keys, values, out, timeout):
    cmd = [afsim, "run", "--preset", preset, "--beats", str(beats), "--transient", "0",
           "--quiet", "--out", out]
    for kv in fixed:
        cmd += ["--set", kv]
    for k, v in zip(keys, values):
        cmd += ["--set", f"{k}={v}"]
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return "hang", None, time.monotonic() - t0, f"still running after {timeout} s"
    seconds = time.monotonic() - t0
    err = p.stderr.strip()
    lines = [l for l in err.splitlines() if l.strip()]
    if p.returncode < 0:
        return "crash", p.returncode, seconds, f"signal {-p.returncode}: {err[:200]}"
    if p.returncode == 0:
        return check_completed(out, seconds, lines)
    errors = [l for l in lines if l.startswith("afsim: error: ")]
    if len(errors) != 1:
        return "other", p.returncode, seconds, f"{len(errors)} error lines: {err[:300]}"
    msg = errors[0][len("afsim: error: "):]
    if p.returncode == 2 and not msg.startswith("simulation failed: "):
        return "refused", 2, seconds, msg
    if p.returncode == 1 and msg.startswith("simulation failed: "):
        return "failed", 1, seconds, msg
    return "other", p.returncode, seconds, msg


def non_finite_text(path):
    with open(path) as f:
        return re.search(r"(?i)(?<![A-Za-z_])(nan|inf|infinity)(?![A-Za-z_])", f.read()) is not None


def check_completed(out, seconds, stderr_lines):
    warnings = "; ".join(stderr_lines)
    try:
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
    except (OSError, ValueError) as e:
        return "other", 0, seconds, f"summary.json: {e}"
    # An SD over fewer than two complete beats has no value: null in summary.json.
    one_beat = s["beats"] - s["incomplete_beats"] < 2

    def finite(v, sd):
        return (v is None and sd and one_beat) or (v is not None and math.isfinite(v))

    bad = [k for k, v in s["indexes"].items()
           if not (finite(v["mean"], False) and finite(v["sd"], v["kind"] == "per_beat"))]
    if bad:
        return "other", 0, seconds, "non-finite index " + ", ".join(bad)
    if non_finite_text(os.path.join(out, "summary.json")):
        return "other", 0, seconds, "nan or inf in summary.json"
    # A beat without an ejection has no es/ed: its es/ed-based indexes are NaN in beats.csv and
    # summary.json counts it in incomplete_beats (docs/model.md 10.1). Any other nan is a defect.
    with open(os.path.join(out, "beats.csv")) as f:
        rows = [l for l in f if not l.startswith("#") and not l.startswith("beat")]
    nan_rows = sum(1 for l in rows if re.search(r"(?i)\b(nan|inf)\b", l))
    if nan_rows != s["incomplete_beats"]:
        return "other", 0, seconds, (f"{nan_rows} beats.csv rows with nan or inf, "
                                     f"{s['incomplete_beats']} incomplete beats")
    bv = s["blood_volume"]
    drift = bv["max_drift_ml"] / bv["initial_ml"] if bv["initial_ml"] > 0 else bv["max_drift_ml"]
    if not drift <= 1e-6:
        return "other", 0, seconds, f"blood volume drift {drift:.3g} of the initial volume"
    return "completed", 0, seconds, (f"drift {drift:.2g}, {s['incomplete_beats']} incomplete beats"
                                     + (f"; {warnings}" if warnings else ""))


def message_group(msg):
    """The message with its numbers and quoted values replaced, so that cases group."""
    g = re.sub(r"-?\d+(\.\d+)?(e[-+]?\d+)?", "#", msg)
    g = re.sub(r"state: .*", "state: ...", g)
    return g[:160]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--afsim", default="build/afsim")
    ap.add_argument("--design-tool", default="build/bench/parameter_space_design")
    ap.add_argument("--preset", default="anselmino2015-af")
    ap.add_argument("--set", dest="fixed", action="append", default=[], metavar="KEY=VALUE",
                    help="a non-numeric key every case sets (e.g. rhythm.af_law=...)")
    ap.add_argument("--cases", type=int, default=500)
    ap.add_argument("--beats", type=int, default=20)
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--timeout", type=float, default=300)
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = a.out or tempfile.mkdtemp(prefix="afsim-parameter-space-")
    os.makedirs(out, exist_ok=True)
    box = os.path.join(out, "box.csv")
    design = subprocess.run([a.design_tool, "--preset", a.preset, "--cases", str(a.cases),
                             "--seed", str(a.seed), "--box", box],
                            check=True, capture_output=True, text=True).stdout
    with open(os.path.join(out, "design.csv"), "w") as f:
        f.write(design)
    rows = list(csv.reader(design.splitlines()))
    keys, rows = rows[0], rows[1:]

    t_start = time.monotonic()
    results = []
    run_dir = os.path.join(out, "run")
    for i, values in enumerate(rows, 1):
        shutil.rmtree(run_dir, ignore_errors=True)
        outcome, rc, seconds, msg = run_case(os.path.abspath(a.afsim), a.preset, a.fixed, a.beats, keys,
                                             values, run_dir, a.timeout)
        results.append((i, outcome, rc, seconds, msg))
        print(f"case {i}/{len(rows)}: {outcome} ({seconds:.2f} s) {msg[:120]}", file=sys.stderr)
    shutil.rmtree(run_dir, ignore_errors=True)
    wall = time.monotonic() - t_start
    with open(os.path.join(out, "cases.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["case", "outcome", "exit_code", "seconds", "message"])
        for r in results:
            w.writerow([r[0], r[1], r[2], f"{r[3]:.3f}", r[4]])

    counts = Counter(r[1] for r in results)
    groups = defaultdict(list)
    for r in results:
        if r[1] in ("refused", "failed"):
            groups[(r[1], message_group(r[4]))].append(r)
    print(f"afsim parameter space: {len(rows)} cases (Latin hypercube, design seed {a.seed}) over "
          f"{len(keys)} numeric keys of {a.preset}"
          + "".join(f" --set {kv}" for kv in a.fixed) + f", {a.beats} beats each (transient 0), "
          f"{os.cpu_count()} cores, load {open('/proc/loadavg').read().split()[0]}, "
          f"wall {wall:.0f} s; outputs in {out}")
    print()
    print("| outcome | cases | slowest s |")
    print("|---|---|---|")
    for o in ("completed", "refused", "failed", "hang", "crash", "other"):
        times = [r[3] for r in results if r[1] == o]
        print(f"| {o} | {len(times)} | {max(times):.2f} |" if times else f"| {o} | 0 | |")
    print()
    print("| outcome | cases | message (numbers as #; first case) |")
    print("|---|---|---|")
    for (o, g), rs in sorted(groups.items(), key=lambda kv: (kv[0][0], -len(kv[1]))):
        print(f"| {o} | {len(rs)} | `{g}` (case {rs[0][0]}) |")
    for r in results:
        if r[1] in ("hang", "crash", "other"):
            print(f"| {r[1]} | case {r[0]} | `{r[4][:200]}` |")
    return 1 if counts["hang"] + counts["crash"] + counts["other"] else 0


if __name__ == "__main__":
    sys.exit(main())
