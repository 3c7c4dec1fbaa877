#!/usr/bin/env python3
"""README's Table 1 from a study's fidelity.csv (afsim study --out DIR writes DIR/fidelity.csv).

    scripts/table1-markdown.py results/fidelity.csv > table.md

Cell: afsim mean ± SD (paper mean ± SD). Numbers >= 1000 print as %.0f, >= 100 as %.1f, else
%.2f. A mean more than 5 % off is bold and marked ✗; the max-variation column is marked ✗
where afsim's bold class (|max var| significant) differs from the paper's.
"""
import csv
import sys


def num(x):
    x = float(x)
    if abs(x) >= 1000:
        return "%.0f" % x
    if abs(x) >= 100:
        return "%.1f" % x
    return "%.2f" % x


def signed(x):
    return "%+.0f" % round(float(x))


def main(path):
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    hrs = sorted({int(float(r["hr_bpm"])) for r in rows})
    keys = []
    for r in rows:
        if r["key"] not in keys:
            keys.append(r["key"])
    by = {(r["key"], int(float(r["hr_bpm"]))): r for r in rows}
    head = "| index | unit | " + " | ".join("%d bpm: afsim (paper)" % h for h in hrs)
    print(head + " | max var % afsim (paper) |")
    print("|---|---|" + "---|" * len(hrs) + "---|")
    for k in keys:
        cells = []
        for h in hrs:
            r = by[(k, h)]
            c = "%s ± %s (%s ± %s)" % (num(r["afsim_mean"]), num(r["afsim_sd"]),
                                      num(r["paper_mean"]), num(r["paper_sd"]))
            if r["mean_ok"] != "1":
                c = "**%s** ✗" % c
            cells.append(c)
        r0 = by[(k, hrs[0])]
        var = "%s (%s)" % (signed(r0["afsim_max_var_pct"]), signed(r0["paper_max_var_pct"]))
        if r0["bold_ok"] != "1":
            var += " ✗"
        print("| %s | %s | %s | %s |" % (k, r0["unit"], " | ".join(cells), var))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "results/fidelity.csv")
