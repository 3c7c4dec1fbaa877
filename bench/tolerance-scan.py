#!/usr/bin/env python3
"""Tolerance scan of one method (issue 20 item 2, BENCHMARKS.md "Tolerances of Rodas4"): for
each combination of rtol, atol and state scales, one `afsim_bench` run at the given heart
rates (one CVODES reference per run, rtol and atol 100x tighter), and a Markdown table of
steps per beat, rejected attempts per beat and the worst of the 29 mean indexes against the
reference at each rate. Steps are load-independent; the ms/beat column is one round and rough.

  /usr/bin/python3 bench/tolerance-scan.py [--bench build/bench/afsim_bench] [--method rodas4]
      [--hr 50,75,130] [--beats 200] [--rtol 1e-4,3e-4] [--atol 1e-4,3e-4]
      [--scale angular_velocity_rad_per_s=100,30,10] [--scale flow_ml_per_s=1000,3000] ...

A --scale KIND=S1,S2 option scans solver.state_scale.KIND over S1, S2 (the grid is the product
of every option); kinds not scanned keep the preset's scale.
"""
import argparse
import itertools
import re
import subprocess
import sys


def parse_rows(text, method):
    """The Markdown summary rows of `method`: {hr: (ms, steps, rejected, error %, index, pass)}."""
    rows = {}
    pattern = re.compile(
        r"^\| (\S+) \| " + re.escape(method) + r" \| [^|]+ \| [^|]+ \| \*\*([\d.]+)\*\* \| [^|]+ \| "
        r"([\d.]+) \| ([\d.]+) \| [^|]+ \| [^|]+ \| ([\d.naif]+) % \((\S+)\) (PASS|FAIL) \|$")
    for line in text.splitlines():
        m = pattern.match(line)
        if m:
            hr, ms, steps, rej, err, index, verdict = m.groups()
            rows[float(hr)] = (float(ms), float(steps), float(rej), float(err), index, verdict)
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bench", default="build/bench/afsim_bench")
    ap.add_argument("--method", default="rodas4")
    ap.add_argument("--preset", default="anselmino2015-af")
    ap.add_argument("--hr", default="50,75,130")
    ap.add_argument("--beats", type=int, default=200)
    ap.add_argument("--rtol", default="1e-4")
    ap.add_argument("--atol", default="1e-4")
    ap.add_argument("--scale", action="append", default=[],
                    help="KIND=S1,S2,...: solver.state_scale.KIND values to scan")
    ap.add_argument("--set", action="append", default=[], help="a fixed override KEY=VALUE")
    a = ap.parse_args()

    axes = [("rtol", a.rtol.split(",")), ("atol", a.atol.split(","))]
    for s in a.scale:
        kind, _, values = s.partition("=")
        if not values:
            sys.exit(f"tolerance-scan: --scale '{s}' is not KIND=S1,S2,...")
        axes.append((kind, values.split(",")))
    hrs = [float(h) for h in a.hr.split(",")]

    print(f"`{' '.join(sys.argv)}`, {a.method}, preset {a.preset}, {a.beats} collected beats; "
          f"reference: cvodes at 100x tighter tolerances, same scales\n")
    scale_kinds = [k for k, _ in axes[2:]]
    rate_list = " / ".join(f"{h:g}" for h in hrs)
    print("| rtol | atol | " + "".join(f"{k} | " for k in scale_kinds) +
          f"steps/beat {rate_list} | rejected/beat {rate_list} | "
          f"max index error {rate_list} bpm | ms/beat {rate_list} |")
    print("|---" * (2 + len(scale_kinds) + 4) + "|")
    for combo in itertools.product(*[v for _, v in axes]):
        rtol, atol = combo[0], combo[1]
        cmd = [a.bench, "--preset", a.preset, "--hr", a.hr, "--beats", str(a.beats), "--reps", "1",
               "--no-rk4", "--methods", a.method, "--method-tol", f"{a.method}={rtol}:{atol}"]
        for kv in a.set:
            cmd += ["--set", kv]
        for kind, value in zip(scale_kinds, combo[2:]):
            cmd += ["--set", f"solver.state_scale.{kind}={value}"]
        p = subprocess.run(cmd, capture_output=True, text=True)
        rows = parse_rows(p.stdout, a.method)
        if p.returncode not in (0, 1) or len(rows) != len(hrs):
            sys.exit(f"tolerance-scan: {' '.join(cmd)} gave no summary (exit {p.returncode}): "
                     f"{p.stderr.strip()[:300]}")
        cells = [rows[h] for h in hrs]
        fails = [c[5] == "FAIL" for c in cells]
        err = " / ".join(f"{c[3]:.3f}" for c in cells) + (" % FAIL" if any(fails) else " %")
        print(f"| {rtol} | {atol} | " + "".join(f"{v} | " for v in combo[2:]) +
              " / ".join(f"{c[1]:.1f}" for c in cells) + " | " +
              " / ".join(f"{c[2]:.1f}" for c in cells) + f" | {err} | " +
              " / ".join(f"{c[0]:.3f}" for c in cells) + " |", flush=True)


if __name__ == "__main__":
    main()
