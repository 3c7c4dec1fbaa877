#!/usr/bin/env python3
"""Sweep the mean heart rate of AF and plot the ejection fraction (mean +- SD over beats).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/sweep_hr_ef.py ef.png \
        [--hr 50,60,...,130] [--beats 500] [--seed 1] [--threads 2]

Each heart rate is one afsim.run; they run in a thread pool, in parallel, because afsim releases
the GIL while it simulates. Prints one line per heart rate (hr_bpm, EF mean, EF SD, beats) and
writes the figure to the given PNG. Run by tests/python/test_examples.py.
"""

import argparse
from concurrent.futures import ThreadPoolExecutor

import afsim
import afsim.plot  # noqa: F401  (selects the Agg backend without a display)
import matplotlib.pyplot as plt


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("png", help="output figure (PNG)")
    ap.add_argument("--hr", default="50,60,70,80,90,100,110,120,130",
                    help="comma-separated mean heart rates [bpm]")
    ap.add_argument("--beats", type=int, default=500, help="collected beats per heart rate")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=2)
    args = ap.parse_args()
    rates = [float(h) for h in args.hr.split(",")]

    with ThreadPoolExecutor(max_workers=args.threads) as pool:
        runs = list(pool.map(lambda hr: afsim.run(hr=hr, beats=args.beats, seed=args.seed),
                             rates))

    ef = [r.index("EF") for r in runs]
    print("hr_bpm,EF_mean_pct,EF_sd_pct,beats")
    for hr, e, r in zip(rates, ef, runs):
        print(f"{hr:g},{e['mean']:.6g},{e['sd']:.6g},{len(r.beats)}")

    fig, ax = plt.subplots(figsize=(6, 4), layout="constrained")
    ax.errorbar(rates, [e["mean"] for e in ef], yerr=[e["sd"] for e in ef], marker="o",
                capsize=3, lw=2, color=afsim.plot.AFSIM_COLOUR, label=f"afsim, {args.beats} beats")
    ref = afsim.reference_table1().set_index("key").loc["EF"]
    paper_hr = [50, 70, 90, 110, 130]
    ax.errorbar([h + 1.5 for h in paper_hr], [ref[f"mean_{h}"] for h in paper_hr],
                yerr=[ref[f"sd_{h}"] for h in paper_hr], marker="s", mfc="none", ls="none",
                capsize=3, color=afsim.plot.PAPER_COLOUR, label="Anselmino et al. 2015")
    ax.set_xlabel("mean heart rate in AF [bpm]")
    ax.set_ylabel("ejection fraction EF [%]")
    ax.set_title("Ejection fraction against heart rate (AF)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.savefig(args.png, dpi=100)


if __name__ == "__main__":
    main()
