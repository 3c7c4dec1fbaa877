#!/usr/bin/env python3
"""Accepted and rejected Rosenbrock attempts of one beat, in 40 ms bins, with the state whose
scaled error is the largest in each attempt (the one that limits the step). Reads the stderr of
a run built with step-log.patch (bench/diagnostics/README.md):

  AFSIM_STEPLOG=1 build/afsim run --hr 75 --beats 20 --transient 30 \
      --set 'rhythm.kind="fixed"' --out /tmp/steplog 2> /tmp/steplog.txt
  /usr/bin/python3 bench/diagnostics/steps-by-phase.py /tmp/steplog.txt --rr 0.8 --beat 40
"""
import argparse
import collections

NAMES = ("V_la V_lv V_ra V_rv P_sas Q_sas P_sat Q_sat P_svn P_pas Q_pas P_pat Q_pat P_pvn "
         "theta_mi theta_ao theta_ti theta_po omega_mi omega_ao omega_ti omega_po").split()

ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
ap.add_argument("log")
ap.add_argument("--rr", type=float, default=0.8, help="the fixed RR interval [s]")
ap.add_argument("--beat", type=int, default=40, help="which beat (from t = 0) to show")
ap.add_argument("--bin-ms", type=float, default=40)
a = ap.parse_args()

t0, t1 = a.rr * a.beat, a.rr * (a.beat + 1)
bins = collections.defaultdict(lambda: [0, 0, collections.Counter(), collections.Counter()])
accepted = rejected = 0
for line in open(a.log):
    if not line.startswith("STEP "):
        continue
    _, kind, t, _h, _err, state, _since = line.split()
    t = float(t)
    if not t0 <= t < t1:
        continue
    b = bins[int((t - t0) * 1000 / a.bin_ms)]
    if kind == "A":
        accepted += 1
        b[0] += 1
        b[2][NAMES[int(state)]] += 1
    else:
        rejected += 1
        b[1] += 1
        b[3][NAMES[int(state)]] += 1
print(f"beat {a.beat} (t = {t0:g}-{t1:g} s): {accepted} accepted, {rejected} rejected attempts\n")
print("| ms into the beat | accepted | rejected | states limiting the accepted | the rejected |")
print("|---|---|---|---|---|")
for i in sorted(bins):
    acc, rej, ca, cr = bins[i]
    fmt = lambda c: ", ".join(f"{k} {n}" for k, n in c.most_common(3))
    print(f"| {i * a.bin_ms:g}-{(i + 1) * a.bin_ms:g} | {acc} | {rej} | {fmt(ca)} | {fmt(cr)} |")
