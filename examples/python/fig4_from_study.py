#!/usr/bin/env python3
# %% [markdown]
# # Fig 4 of Anselmino et al. 2015 from `afsim.study`
#
# The mechanic and energetic indexes of the left ventricle against the mean heart rate in AF:
# stroke volume, ejection fraction, stroke work, rate pressure product, tension time index per
# minute, pressure-volume area per minute and the efficiency SW/PVA; afsim's mean +- SD beside
# the paper's (Table 1). The same panels as `afsim study`'s fig4_lv_mechano_energetics
# (src/afsim/figures/study_figures.cpp).
#
#     PYTHONPATH=build/python /usr/bin/python3 examples/python/fig4_from_study.py \
#         [--beats 5000] [--threads 2] [--out fig4.png]
#
# Runs as a script, or cell by cell (`# %%`) in an editor that knows the format. Run by
# tests/python/test_examples.py with a few beats.

# %%
import argparse
import sys

import afsim
import afsim.plot
import matplotlib.pyplot as plt

ap = argparse.ArgumentParser(description="Fig 4 of Anselmino et al. 2015 from afsim.study")
ap.add_argument("--beats", type=int, default=5000, help="collected beats per heart rate")
ap.add_argument("--threads", type=int, default=2)
ap.add_argument("--seed", type=int, default=None, help="default: the preset's")
ap.add_argument("--out", default="fig4.png", help="output figure (PNG)")
args = ap.parse_args(sys.argv[1:])

# %% [markdown]
# ## The study: AF at 50, 70, 90, 110 and 130 bpm

# %%
study = afsim.study(beats=args.beats, threads=args.threads, seed=args.seed)
print(f"{len(study.heart_rates_bpm)} heart rates x {args.beats} beats in "
      f"{study.wall_seconds:.1f} s")

# %% [markdown]
# ## The seven indexes of Fig 4, and the paper's maximum % variation

# %%
PANELS = [
    ("SV", "stroke volume"),
    ("EF", "ejection fraction"),
    ("SW", "stroke work"),
    ("RPP", "rate pressure product"),
    ("TTI_min", "tension time index per minute"),
    ("PVA_min", "pressure volume area per minute"),
    ("SW_PVA", "left ventricular efficiency"),
]
keys = [k for k, _ in PANELS]
table = study.table.set_index("key").loc[keys]
paper = afsim.reference_table1().set_index("key").loc[keys]
summary = table[["unit", "max_var_pct"]].rename(columns={"max_var_pct": "afsim_max_var_pct"})
summary["paper_max_var_pct"] = paper["max_var_pct"]
print(summary.to_string())

# %% [markdown]
# ## The figure: one panel per index, the legend in the eighth cell

# %%
fig, axes = plt.subplots(4, 2, figsize=(10, 14.5), layout="constrained")
for ax, (key, title), letter in zip(axes.flat, PANELS, "abcdefg"):
    afsim.plot.index_vs_hr(study, key, ax=ax)
    ax.set_title(f"({letter}) {title}")
    ax.get_legend().remove()
legend_ax = axes.flat[7]
legend_ax.axis("off")
handles, labels = axes.flat[0].get_legend_handles_labels()
legend_ax.legend(handles, labels, loc="center", fontsize="large")
fig.suptitle("Mechanic and energetic indexes of the left heart (mean ± SD)", fontsize=15)
fig.savefig(args.out, dpi=100)
print(f"wrote {args.out}")
