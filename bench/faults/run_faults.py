#!/usr/bin/python3
"""bench/faults: the three laws in real-time mode under UDP loss and delay.

For each vendor and law: the lock-step reference (`flocktrack sim`, which
lock-step `flocktrack run` equals bit for bit), then real-time runs
(`flocktrack run --mode realtime`) at loss P in --loss (no delay) and at
delay D in --delay (no loss; `--delay D`, simulated ms, held by the
launcher's NFQUEUE process). Per run: tracking error (err_mean_last30: mean
over the last 30 % of the steps), minimum pair distance after the first
second (min_pair_dist_after_1s; the seeded start has pairs closer than d),
recall, state and control ages, controls missed, world lag. One CSV row per
run; two figures (error and minimum distance against loss, and against
delay; one line per law, one column per vendor, the lock-step value as a
dotted line). Needs root (network namespaces, iptables).

The CSV holds every agent count: a sweep replaces the rows of the points it
measures (same vendor, law, n, mode, loss, delay) and keeps the others, so
n = 30 and n = 120 live side by side; the figures have a pair of rows
(error, minimum distance) per n.

  bench/faults/run_faults.py [--build build] [--dds fastdds,cyclonedds] [--laws nocom,single,multi]
      [--agents 30] [--steps 1000] [--time-scale 0.1] [--loss 0,0.01,0.05,0.1,0.3] [--delay 5,20,50]
      [--domain 70] [--join-timeout 300] [--csv docs/results/faults.csv] [--figures docs/figures]
  bench/faults/run_faults.py --plot-only [--csv A.csv[,B.csv...]] [--figures ...]
"""
import argparse
import csv
import json
import os
import signal
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
FIELDS = ["dds", "law", "agents", "steps", "mode", "time_scale", "loss", "delay_ms", "completed", "err_mean_last30",
          "min_pair_dist_after_1s", "neighbour_recall_mean", "state_age_ms_p95", "control_age_ms_p95",
          "controls_missed", "world_lag_ms_p95", "agents_final", "wall_s", "load1"]


def summary(out):
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def row(dds, law, args, mode, loss, delay, s, wall):
    r = {"dds": dds, "law": law, "agents": args.agents, "steps": args.steps, "mode": mode,
         "time_scale": args.time_scale if mode == "realtime" else "", "loss": loss, "delay_ms": delay,
         "wall_s": f"{wall:.1f}", "load1": f"{os.getloadavg()[0]:.0f}"}  # the machine's load at the run's end
    for k in FIELDS:
        if k not in r:
            r[k] = s.get(k, "")
    return r


def lockstep(args, dds, law):
    out = os.path.join(args.runs, f"{dds}-{law}-n{args.agents}-lockstep")
    t = time.monotonic()
    subprocess.run([os.path.join(args.build, "bin", "flocktrack"), "sim", "--scenario", args.scenario, "--law", law,
                    "--agents", str(args.agents), "--steps", str(args.steps), "--out", out], check=True,
                   stdout=subprocess.DEVNULL, timeout=600)
    return row(dds, law, args, "lockstep", 0, 0, summary(out), time.monotonic() - t)


def realtime(args, dds, law, loss, delay):
    out = os.path.join(args.runs, f"{dds}-{law}-n{args.agents}-loss{loss}-delay{delay}")
    cmd = [os.path.join(args.build, "bin", "flocktrack"), "run", "--scenario", args.scenario, "--law", law,
           "--agents", str(args.agents), "--steps", str(args.steps), "--dds", dds, "--out", out, "--mode", "realtime",
           "--time-scale", str(args.time_scale), "--control-hz", str(args.control_hz), "--domain", str(args.domain),
           "--join-timeout", str(args.join_timeout)]
    if loss > 0:
        cmd += ["--loss", str(loss)]
    if delay > 0:
        cmd += ["--delay", str(delay)]
    t = time.monotonic()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        text, _ = p.communicate(timeout=900)
    except (KeyboardInterrupt, subprocess.TimeoutExpired):
        # the launcher's own Ctrl-C path stops its world and agents (a SIGKILL would orphan them)
        p.send_signal(signal.SIGINT)
        p.communicate(timeout=120)
        raise
    wall = time.monotonic() - t
    if p.returncode != 0 or not os.path.exists(os.path.join(out, "summary.json")):
        print(f"faults: {dds} {law} loss {loss} delay {delay}: exit {p.returncode}: {text[-400:]}", file=sys.stderr)
        return row(dds, law, args, "realtime", loss, delay, {"completed": False}, wall)
    return row(dds, law, args, "realtime", loss, delay, summary(out), wall)


def point(r):
    """What a row measured: a rerun of the same point replaces it."""
    return (r["dds"], r["law"], int(r["agents"]), r["mode"], number(r["loss"]), number(r["delay_ms"]))


def merged(old, new):
    """old's rows with those new measures again replaced in place, then new's other rows."""
    fresh = {point(r): r for r in new}
    out = [fresh.pop(point(r), r) for r in old]
    return out + [r for r in new if point(r) in fresh]


def read_rows(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def number(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return float("nan")


def plot(rows, figures):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    vendors = sorted({r["dds"] for r in rows})
    laws = [l for l in ("nocom", "single", "multi", "consensus") if any(r["law"] == l for r in rows)]
    colours = {"nocom": "tab:blue", "single": "tab:orange", "multi": "tab:green", "consensus": "tab:red"}
    counts = sorted({int(r["agents"]) for r in rows})
    for sweep, key, label, scale in (("loss", "loss", "UDP loss [%]", 100.0), ("delay", "delay_ms", "delay [ms, simulated]", 1.0)):
        fig, axes = plt.subplots(2 * len(counts), len(vendors), figsize=(5.5 * len(vendors), 3.5 * 2 * len(counts)),
                                 squeeze=False)
        for k, n in enumerate(counts):
            err_ax, dist_ax = axes[2 * k], axes[2 * k + 1]
            for c, dds in enumerate(vendors):
                mine = [r for r in rows if r["dds"] == dds and int(r["agents"]) == n]
                for law in laws:
                    ref = [r for r in mine if r["law"] == law and r["mode"] == "lockstep"]
                    # the sweep's points: the other fault at 0 (the 0/0 point belongs to both sweeps)
                    other = "delay_ms" if key == "loss" else "loss"
                    pts = sorted(((number(r[key]), r) for r in mine if r["law"] == law and
                                  r["mode"] == "realtime" and number(r[other]) == 0), key=lambda p: p[0])
                    for ax, metric in ((err_ax[c], "err_mean_last30"), (dist_ax[c], "min_pair_dist_after_1s")):
                        ax.plot([x * scale for x, _ in pts], [number(r[metric]) for _, r in pts], "o-",
                                color=colours[law], label=f"{law} real-time")
                        if ref:
                            ax.axhline(number(ref[0][metric]), color=colours[law], ls=":", lw=1,
                                       label=f"{law} lock-step")
                scales = sorted({r["time_scale"] for r in mine if r["mode"] == "realtime"})
                err_ax[c].set_title(f"{dds}, n = {n}, time scale {'/'.join(scales)}")
                err_ax[c].set_ylabel("tracking error, mean of last 30 % [m]")
                dist_ax[c].set_ylabel("min pair distance after 1 s [m]")
                dist_ax[c].set_xlabel(label)
                if key == "loss":
                    for ax in (err_ax[c], dist_ax[c]):
                        ax.set_xscale("symlog", linthresh=1.0)
                        ax.set_xlim(left=0)
        axes[0][0].legend(fontsize=7)
        fig.suptitle(f"Real-time mode under {sweep} (dotted: lock-step, no fault)")
        fig.tight_layout()
        path = os.path.join(figures, f"faults_{sweep}.png")
        fig.savefig(path, dpi=110)
        print(f"faults: wrote {path}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--scenario", default=os.path.join(ROOT, "scenarios", "sine.pbtxt"))
    ap.add_argument("--dds", default="fastdds,cyclonedds")
    ap.add_argument("--laws", default="nocom,single,multi")
    ap.add_argument("--agents", type=int, default=30)
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--time-scale", type=float, default=0.1)
    ap.add_argument("--control-hz", type=float, default=50)
    ap.add_argument("--domain", type=int, default=70,
                    help="DDS domain of every `flocktrack run` (default 70: clear of other people's runs)")
    ap.add_argument("--join-timeout", type=float, default=300,
                    help="seconds the world waits for all agents (outside the measured steps; n = 120 on a loaded "
                         "machine took over 120)")
    ap.add_argument("--loss", default="0,0.01,0.05,0.1,0.3")
    ap.add_argument("--delay", default="5,20,50")
    ap.add_argument("--runs", default=os.path.join(ROOT, "out", "bench-faults"))
    ap.add_argument("--csv", default=os.path.join(ROOT, "docs", "results", "faults.csv"))
    ap.add_argument("--figures", default=os.path.join(ROOT, "docs", "figures"))
    ap.add_argument("--plot-only", action="store_true")
    args = ap.parse_args()
    csv_paths = args.csv.split(",")  # a sweep writes the first; --plot-only reads them all
    if not args.plot_only:
        # SIGTERM (or SIGINT, ignored in a background job) stops the sweep cleanly: the CSV has every point so far
        signal.signal(signal.SIGTERM, signal.default_int_handler)
        signal.signal(signal.SIGINT, signal.default_int_handler)
        os.makedirs(args.runs, exist_ok=True)
        kept = read_rows(csv_paths[0])
        rows = []
        losses = [float(x) for x in args.loss.split(",") if x]
        delays = [float(x) for x in args.delay.split(",") if x and float(x) > 0]
        points = [(p, 0) for p in losses] + [(0, d) for d in delays]
        for dds in args.dds.split(","):
            for law in args.laws.split(","):
                rows.append(lockstep(args, dds, law))
                for loss, delay in points:
                    r = realtime(args, dds, law, loss, delay)
                    rows.append(r)
                    print(f"faults: {dds} {law} loss {loss} delay {delay}: err {r['err_mean_last30']}, "
                          f"min dist {r['min_pair_dist_after_1s']}, recall {r['neighbour_recall_mean']}, "
                          f"missed {r['controls_missed']}, world lag p95 {r['world_lag_ms_p95']} ms, "
                          f"agents final {r['agents_final']} ({r['wall_s']} s, load {r['load1']})",
                          flush=True)
                    # written as it goes: a long sweep cut short keeps what it measured
                    with open(csv_paths[0], "w", newline="") as f:
                        w = csv.DictWriter(f, FIELDS)
                        w.writeheader()
                        w.writerows(merged(kept, rows))
    rows = [r for path in csv_paths for r in read_rows(path)]
    os.makedirs(args.figures, exist_ok=True)
    plot(rows, args.figures)
    # real time at no fault against lock-step
    for r in rows:
        if r["mode"] == "realtime" and number(r["loss"]) == 0 and number(r["delay_ms"]) == 0:
            ref = next(x for x in rows if x["mode"] == "lockstep" and x["dds"] == r["dds"] and x["law"] == r["law"]
                       and x["agents"] == r["agents"])
            a, b = number(r["err_mean_last30"]), number(ref["err_mean_last30"])
            print(f"faults: n = {r['agents']} {r['dds']} {r['law']}: no fault, real-time err {a:.2f} m vs lock-step {b:.2f} m "
                  f"({100 * (a - b) / b:+.1f} %)")


if __name__ == "__main__":
    main()
