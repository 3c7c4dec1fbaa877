#!/usr/bin/env bash
# Measures what each uncertain model choice (SPEC.md confidence tags) does to the fidelity
# against Table 1 of Anselmino et al. 2015: the default study and one alternative at a time.
# Usage: scripts/measure-model-choices.sh [BEATS] [OUTDIR]   (default 1000 beats per HR)
# Prints a Markdown table; docs/model-choices.md quotes its output.
set -euo pipefail
BEATS=${1:-1000}
OUT=${2:-build/model-choices}
AFSIM=${AFSIM:-build/afsim}
mkdir -p "$OUT"

run() {  # name, description, --set arguments...
  local name=$1 desc=$2; shift 2
  local args=()
  for s in "$@"; do args+=(--set "$s"); done
  "$AFSIM" study --beats "$BEATS" --quiet --out "$OUT/$name" "${args[@]}" >/dev/null
  local line
  line=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['fidelity']['summary'])" "$OUT/$name/summary.json")
  printf '| %s | %s | %s |\n' "$name" "$desc" "$line"
}

echo "Fidelity at $BEATS beats per heart rate, seed from the preset ($(date -u +%F), afsim $("$AFSIM" --version | cut -d' ' -f2))"
echo
echo "| variant | change from the default preset | fidelity |"
echo "|---|---|---|"
run default "none (anselmino2015-af)"
run closure-flow "es/ed = end of forward flow, not leaflet at theta_min" 'simulation.closure="flow"'
run ed-preceding "ed = mitral closure before the beat's own ejection" 'simulation.end_diastole="preceding"'
run modulation "mean-preserving E_max(RR_{n-1}/RR_{n-2}) modulation" 'contractility.modulation="mean_preserving"'
run linear-timing "systolic durations scale with RR, not sqrt(RR)" 'activation.systole_scaling="linear_rr"'
run no-p0 "Scarsoglio chamber law, p0 = 0" heart.pressure_offset_mmHg=0.0
run la-scarsoglio "LA E_passive 0.09 (Scarsoglio [M]) instead of 0.15" heart.la.E_passive_mmHg_per_ml=0.09
run lv-emax-scarsoglio "LV E_active 2.75 (E_max 2.82) instead of 2.42" heart.lv.E_active_mmHg_per_ml=2.75
run lv-emin-scarsoglio "LV E_passive 0.08 (Scarsoglio [M]) instead of 0.07" heart.lv.E_passive_mmHg_per_ml=0.08
run pulm-r-ks "pulmonary capillary R 0.25 (KS) instead of 0.07" pulmonary.capillaries_R_mmHg_s_per_ml=0.25
run spec-default "SPEC section 10 as recommended: Scarsoglio heart, p0 0, KS pulmonary R, 1177.4 ml, flow closure, preceding ed" \
  heart.pressure_offset_mmHg=0.0 heart.la.E_active_mmHg_per_ml=0.07 heart.la.E_passive_mmHg_per_ml=0.09 \
  heart.lv.E_active_mmHg_per_ml=2.75 heart.lv.E_passive_mmHg_per_ml=0.08 \
  pulmonary.capillaries_R_mmHg_s_per_ml=0.25 initial.V_lv_ml=425.0 initial.V_rv_ml=425.0 \
  'simulation.closure="flow"' 'simulation.end_diastole="preceding"'
