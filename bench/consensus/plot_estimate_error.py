#!/usr/bin/python3
"""Draws the consensus law's CoM estimate error against time.

usage: /usr/bin/python3 bench/consensus/plot_estimate_error.py [--bin BUILD/bin] [--out docs/figures/consensus_estimate_error.png]

Runs bench_consensus_error on the sine and circle scenarios (and their free
variants) and plots, for each, the mean and the max over the agents of
||x_i,q - q_bar|| against t, beside the CoM-to-target error.
"""
import argparse
import csv
import io
import pathlib
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def series(binary, scenario):
    out = subprocess.run([str(binary), "--scenario", str(ROOT / "scenarios" / f"{scenario}.pbtxt"), "--every", "5"],
                         check=True, capture_output=True, text=True).stdout
    rows = list(csv.DictReader(io.StringIO(out)))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", default=str(ROOT / "build" / "bin"))
    ap.add_argument("--out", default=str(ROOT / "docs" / "figures" / "consensus_estimate_error.png"))
    args = ap.parse_args()
    binary = pathlib.Path(args.bin) / "bench_consensus_error"
    if not binary.exists():
        sys.exit(f"no {binary}: build the target bench_consensus_error first")
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    for ax, trajectory in zip(axes, ["sine", "circle"]):
        for scenario, style in [(trajectory, "-"), (trajectory + "_free", ":")]:
            d = series(binary, scenario)
            ax.semilogy(d["t"], d["est_q_mean"], "C0" + style, label=f"{scenario}: mean over agents")
            ax.semilogy(d["t"], d["est_q_max"], "C3" + style, label=f"{scenario}: max over agents")
            if scenario == trajectory:
                ax.semilogy(d["t"], d["com_err"], "k-", lw=0.8, alpha=0.6, label=f"{scenario}: CoM to target")
        ax.set_title(trajectory)
        ax.set_xlabel("t [s]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("||estimate of q_bar - q_bar|| [m]")
    fig.suptitle("Law consensus: each agent's estimate of the flock's CoM against the true CoM (120 agents)")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
