#!/usr/bin/env bash
# compare-af-nsr: what the loss of the atrial kick in AF costs, for the reference heart and for
# a virtual patient with a stiff left ventricle (examples/virtual-patient-stiff-lv.toml).
#
# `afsim compare` runs AF (passive atria, EMG RR) and sinus rhythm (active atria, Gaussian RR)
# with the same heart at each heart rate (README.md, "AF beside sinus rhythm"). A stiff
# ventricle fills less passively, so it depends more on the atrial contraction: expect AF to
# lower the stroke volume more in the stiff heart (at 75 bpm and the default 2000 beats,
# `HRS=75 examples/compare-af-nsr.sh OUT` prints -8.7 % for the reference heart and -11.4 % for
# the stiff one; checked by scripts/check-doc-numbers.py, the markers below).
# <!-- doc-run cmp-example: HRS=75 examples/compare-af-nsr.sh {out} -->
# <!-- doc-block cmp-example stdout -->
# reference SV in AF vs sinus rhythm:  75 bpm -8.7 %
# stiff-lv  SV in AF vs sinus rhythm:  75 bpm -11.4 %
#
# Run:  examples/compare-af-nsr.sh results/compare-af-nsr
# Environment: AFSIM (the binary; default build/afsim of this checkout, found from any working
# directory), BEATS (default 2000), HRS (default 60,75,90,110).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
AFSIM=${AFSIM:-$here/../build/afsim}
BEATS=${BEATS:-2000}
HRS=${HRS:-60,75,90,110}
OUT=${1:-results/compare-af-nsr}

"$AFSIM" compare --hr "$HRS" --beats "$BEATS" --out "$OUT/reference" --quiet
"$AFSIM" compare --config "$here/virtual-patient-stiff-lv.toml" --hr "$HRS" --beats "$BEATS" \
  --out "$OUT/stiff-lv" --quiet

# compare.csv: key,unit, then af_mean,af_sd,nsr_mean,nsr_sd,diff_pct per heart rate.
for heart in reference stiff-lv; do
  awk -F, -v heart="$heart" '
    /^key,/ { for (i = 3; i <= NF; i += 5) { hr[i] = substr($i, 9) } }
    $1 == "SV" {
      printf "%-9s SV in AF vs sinus rhythm:", heart
      for (i = 3; i <= NF; i += 5) printf "  %s bpm %+.1f %%", hr[i], $(i + 4)
      printf "\n"
    }' "$OUT/$heart/compare.csv"
done
