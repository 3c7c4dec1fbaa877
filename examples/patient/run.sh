#!/bin/sh
# A worked case (docs/calibration.md, "A worked case"): from one patient's measurements to that
# patient's rate-control table with its uncertainty. The measurements are MADE UP.
#   1. calibrate the model to the patient's BP and echo, driven by the patient's Holter RR series;
#   2. draw parameter sets from the fit's uncertainty (--posterior-samples);
#   3. run each set, and the estimate itself, in AF at every candidate rate (afsim sweep);
#   4. tabulate and plot each index against the rate: the estimate and the 5-95 % band.
#
#   examples/patient/run.sh [OUT]    (default results/patient; AFSIM=path/to/afsim)
# SAMPLES (default 40), BEATS (collected beats per case, default 500), RATES (default
# 50:130:5, a --grid axis LO:HI:N) and THREADS change the size; the defaults take about a
# minute on 2 cores.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-results/patient}
afsim=${AFSIM:-build/afsim}
python=${PYTHON:-/usr/bin/python3}
samples=${SAMPLES:-40}
beats=${BEATS:-500}
rates=${RATES:-50:130:5}
threads=${THREADS:-2}

"$afsim" calibrate "$here/calibration.toml" --out "$out/fit" --posterior-samples "$samples" \
  --threads "$threads" --force --quiet
# The rate table runs AF from the AF generator (cv 0.24; the patient's RR series has 0.237) at
# each rate: the fitted heart without its recorded rhythm.
"$afsim" sweep --config "$out/fit/calibrated.toml" --rhythm af --set 'rhythm.rr_file=""' \
  --grid "hr=$rates" --beats "$beats" --threads "$threads" --out "$out/estimate" --quiet
"$afsim" sweep --config "$out/fit/calibrated.toml" --rhythm af --set 'rhythm.rr_file=""' \
  --design "$out/fit/samples.csv" --grid "hr=$rates" --beats "$beats" --threads "$threads" \
  --out "$out/samples" --quiet
"$python" "$here/rate_table.py" "$out"
