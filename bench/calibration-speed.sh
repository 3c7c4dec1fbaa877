#!/bin/sh
# The speed of afsim calibrate (issue 18, "Speed"; BENCHMARKS.md, "Calibration"): a 6-parameter
# fit to 12 targets at one rate, 1000 beats per evaluation, one start, on THREADS threads
# (default 2), beside its baseline in the same run: one `afsim run` of the same 1000 beats (the
# cost of one evaluation). Prints evaluations, iterations, wall time, seconds per evaluation
# against the baseline, and the recovered values beside the truth of the file's comments.
#   bench/calibration-speed.sh [build/afsim]
set -eu
afsim=${1:-build/afsim}
threads=${THREADS:-2}
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
now() { date +%s.%N; }
echo "# $afsim calibrate bench/calibration-6x12.toml --threads $threads --no-figures ($(date -u +%F), $(nproc) cores)"
t0=$(now)
"$afsim" run --hr 75 --beats 1000 --seed 5 --out "$tmp/run" --quiet
t1=$(now)
"$afsim" calibrate "$here/calibration-6x12.toml" --out "$tmp/fit" --threads "$threads" \
  --no-figures --quiet
t2=$(now)
/usr/bin/python3 - "$tmp" "$t0" "$t1" "$t2" "$here/calibration-6x12.toml" <<'PY'
import json, re, sys
tmp, t0, t1, t2, toml = sys.argv[1], *map(float, sys.argv[2:5]), sys.argv[5]
s = json.load(open(f"{tmp}/fit/summary.json"))
run_s, fit_s = t1 - t0, t2 - t1
ev = s["evaluations"]
print(f"baseline: afsim run, 1000 beats at 75 bpm: {run_s:.2f} s")
print(f"calibrate: {ev} evaluations, {s['iterations']} iterations, {fit_s:.1f} s wall "
      f"({fit_s / ev:.2f} s per evaluation = {fit_s / ev / run_s:.2f} x the baseline run; "
      f"cost {s['cost']['start']:.4g} -> {s['cost']['estimate']:.3g}, "
      f"{'converged' if s['converged'] else 'NOT converged'})")
truth = [float(t) for t in re.findall(r"# truth ([0-9.eE+-]+)", open(toml).read())]
for p, t in zip(s["parameters"], truth):
    print(f"  {p['key']:42s} truth {t:<8g} estimate {p['estimate']:.5g} +- {p['sd']:.3g}")
PY
