#!/usr/bin/env python3
"""The patient's rate-control table with its uncertainty (examples/patient/run.sh).

    /usr/bin/python3 examples/patient/rate_table.py OUT

Reads OUT/estimate/cases.csv (the fitted heart in AF at each rate) and OUT/samples/cases.csv
(every posterior sample at each rate), writes OUT/rate_table.csv and OUT/rate_table.md (per
rate: the estimate and the 5 %, 50 % and 95 % quantiles over the samples of each index's mean
over beats) and the figure OUT/rate_table.png. Needs only pandas and matplotlib (Debian).
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

# The indexes of the table: what rate control trades (output and pressures against the work
# and oxygen demand of the ventricle), as in Anselmino et al. 2015.
INDEXES = [
    ("CO", "l/min", "cardiac output"),
    ("SV", "ml", "stroke volume"),
    ("P_sas", "mmHg", "mean arterial pressure"),
    ("P_la", "mmHg", "mean left atrial pressure"),
    ("SW_PVA", "%", "LV efficiency SW/PVA"),
    ("TTI_min", "mmHg s/min", "tension time index per minute"),
]


def column(key: str, unit: str) -> str:
    return f"{key}_mean[{unit}]"


def main() -> None:
    out = Path(sys.argv[1])
    est = pd.read_csv(out / "estimate" / "cases.csv", comment="#")
    smp = pd.read_csv(out / "samples" / "cases.csv", comment="#")
    failed = int((smp["status"] != "ok").sum())
    smp = smp[smp["status"] == "ok"]
    rows = []
    for hr, group in smp.groupby("hr"):
        e = est[est["hr"] == hr].iloc[0]
        row = {"hr_bpm": hr, "samples": len(group)}
        for key, unit, _ in INDEXES:
            q = group[column(key, unit)].quantile([0.05, 0.5, 0.95])
            row[f"{key}[{unit}]"] = e[column(key, unit)]
            row[f"{key}_q05"], row[f"{key}_q50"], row[f"{key}_q95"] = q.iloc[0], q.iloc[1], q.iloc[2]
        rows.append(row)
    table = pd.DataFrame(rows)
    table.to_csv(out / "rate_table.csv", index=False)

    lines = [
        "# The patient's rate table (examples/patient; made-up measurements)",
        "",
        f"The fitted heart in AF at each rate, and in brackets the 5-95 % range over "
        f"{int(table['samples'].max())} parameter sets drawn from the fit's uncertainty"
        + (f" ({failed} sample cases failed and are left out)." if failed else "."),
        "",
        "| HR [bpm] | " + " | ".join(f"{k} [{u}]" for k, u, _ in INDEXES) + " |",
        "|---" * (len(INDEXES) + 1) + "|",
    ]
    for _, r in table.iterrows():
        cells = [f"{r[f'{k}[{u}]']:.3g} [{r[f'{k}_q05']:.3g}, {r[f'{k}_q95']:.3g}]"
                 for k, u, _ in INDEXES]
        lines.append(f"| {r['hr_bpm']:.0f} | " + " | ".join(cells) + " |")
    (out / "rate_table.md").write_text("\n".join(lines) + "\n")

    fig, axes = plt.subplots(2, 3, figsize=(11, 6.5), sharex=True)
    for ax, (key, unit, name) in zip(axes.flat, INDEXES):
        ax.fill_between(table["hr_bpm"], table[f"{key}_q05"], table[f"{key}_q95"],
                        color="#0072B2", alpha=0.25, lw=0, label="5-95 % of the samples")
        ax.plot(table["hr_bpm"], table[f"{key}[{unit}]"], "o-", color="#0072B2",
                label="the estimate")
        ax.set_title(name, fontsize=10)
        ax.set_ylabel(f"{key} [{unit}]")
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("mean ventricular rate in AF [bpm]")
    axes[0][0].legend(fontsize=8)
    fig.suptitle("afsim: this patient's indexes against the rate-control target "
                 "(made-up measurements)", fontsize=11)
    fig.tight_layout()
    fig.savefig(out / "rate_table.png", dpi=110)
    print((out / "rate_table.md").read_text(), end="")


if __name__ == "__main__":
    main()
