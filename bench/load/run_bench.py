#!/usr/bin/python3
"""bench/load: message load per agent per step against n, per law.

Runs the sine scenario distributed for every n and law and reads the world's
load accounting (summary.json, from the counters of the transport layer):
NeighbourState samples received per agent per step (mean, p95), the true
neighbour count from ground truth, payload bytes received, discovery events.
With --wire it also runs each case in network namespaces (bench/load/netns_run.sh)
and adds the bytes that crossed each host's interface.

Checks the load targets and prints them: Multi-CoM and No-CoM samples
<= 2x the true neighbour count and flat within 25% from n = 30 up; Single-CoM
= n - 1. Writes a CSV and a PNG plot.

  bench/load/run_bench.py [--build build] [--ns 15,30,60,120,240] [--laws nocom,single,multi]
                          [--steps 200] [--dds fastdds] [--out bench-out/load.csv] [--wire]
                          [--constant-density] [--cells SIDE,MARGIN,SLACK[,REGION]]
  bench/load/run_bench.py --report-only A.csv B.csv --out merged.csv [--constant-density]

--constant-density scales the scenario's initial box with sqrt(n / scenario n), so
every n starts at the paper's density (120 agents in 90 m x 90 m); otherwise the
box is the scenario's and larger n are denser (more true neighbours each).

--wire (root only) runs every (n, law) a second time with bench/load/netns_run.sh,
the world and each agent in a network namespace of its own, and fills
wire_bytes_per_agent_step: bytes received on the agents' interfaces per agent per
step, over the whole run (discovery and join included), and adds
wire_bytes_steady_per_agent_step: the same during the stepping only.
See docs/wire-bytes.md.
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "lib"))
import flocktrack_runs  # noqa: E402


def steps_for(n, law, base):
    # Shorter runs for the large n (stated in the output): all-to-all costs n^2 per step.
    if law == "single" and n >= 120:
        return max(20, base // 4)
    if n >= 240:
        return max(50, base // 2)
    return base


NETNS_RUN = os.path.join(os.path.dirname(os.path.abspath(__file__)), "netns_run.sh")


def wire_run(args, scenario, law, n, steps):
    """Runs one case in network namespaces; returns wire.json (dict) or None on failure."""
    out = os.path.join(args.runs, f"wire-{args.dds}-{law}-{n}")
    cmd = [NETNS_RUN, "--agents", str(n), "--law", law, "--steps", str(steps), "--dds", args.dds,
           "--out", out, "--build", args.build, "--scenario", scenario, "--timeout", "3000"]
    if args.domain is not None:
        cmd += ["--domain", str(args.domain)]
    print(f"bench: {' '.join(cmd)}", file=sys.stderr, flush=True)
    try:
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=3600)
    except subprocess.TimeoutExpired:
        print(f"bench: n={n} {law}: netns run timed out", file=sys.stderr)
        return None
    path = os.path.join(out, "wire.json")
    if proc.returncode != 0 or not os.path.exists(path):
        print(proc.stdout[-2000:], file=sys.stderr)
        print(f"bench: n={n} {law}: netns run failed (exit {proc.returncode})", file=sys.stderr)
        return None
    with open(path) as f:
        return json.load(f)


def scaled_scenario(path, n, out_dir):
    """Writes a copy of the scenario whose initial box holds n agents at the scenario's own density."""
    text = open(path).read()
    agents = int(re.search(r"^agents:\s*(\d+)", text, re.M).group(1))
    box = re.search(r"initial_box\s*\{\s*lo:\s*([-\d.eE+]+)\s+hi:\s*([-\d.eE+]+)\s*\}", text)
    if not box:
        sys.exit(f"bench: --constant-density needs 'initial_box {{ lo: .. hi: .. }}' in {path}")
    lo, hi = float(box.group(1)), float(box.group(2))
    side = (hi - lo) * math.sqrt(n / agents)
    text = text[:box.start()] + f"initial_box {{ lo: {lo!r} hi: {lo + side!r} }}" + text[box.end():]
    os.makedirs(out_dir, exist_ok=True)
    scaled = os.path.join(out_dir, f"{os.path.splitext(os.path.basename(path))[0]}-density-{n}.pbtxt")
    with open(scaled, "w") as f:
        f.write(text)
    return scaled


def check_targets(rows):
    lines, ok = [], True
    for law in ("nocom", "multi"):
        rs = sorted((r for r in rows if r["law"] == law), key=lambda r: r["n"])
        for r in rs:
            ratio = r["state_rx_per_agent_step_mean"] / max(r["true_neighbours_per_agent_step"], 1e-9)
            good = ratio <= 2.0
            ok &= good
            lines.append(f"{law} n={r['n']}: {r['state_rx_per_agent_step_mean']:.2f} received vs "
                         f"{r['true_neighbours_per_agent_step']:.2f} true neighbours = {ratio:.2f}x "
                         f"({'ok' if good else 'over'} 2x)")
        flat = [r["state_rx_per_agent_step_mean"] for r in rs if r["n"] >= 30]
        if len(flat) >= 2:
            spread = (max(flat) - min(flat)) / min(flat)
            ok &= spread <= 0.25
            lines.append(f"{law}: received per agent per step varies {100 * spread:.0f}% over n >= 30 "
                         f"({'ok' if spread <= 0.25 else 'over'} 25%)")
            ratios = [r["rx_over_true"] for r in rs if r["n"] >= 30]
            lines.append(f"{law}: received / true neighbours varies {100 * (max(ratios) - min(ratios)) / min(ratios):.0f}%"
                         f" over n >= 30 ({min(ratios):.2f}x to {max(ratios):.2f}x)")
    for r in (r for r in rows if r["law"] == "single"):
        good = abs(r["state_rx_per_agent_step_mean"] - (r["n"] - 1)) < 1e-9
        ok &= good
        why = "" if good or not r["neighbour_misses"] else \
            f": the run broke down, {r['neighbour_misses']} neighbour misses and agents dropped past the deadline"
        lines.append(f"single n={r['n']}: {r['state_rx_per_agent_step_mean']:.2f} received, n-1 = {r['n'] - 1} "
                     f"({'ok' if good else 'DIFFERENT'}{why})")
    return ok, lines


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.5))
    names = {"nocom": "No-CoM (eq. 9)", "single": "Single-CoM (eq. 13)", "multi": "Multi-CoM (eq. 14)"}
    broken = []  # runs that missed neighbours: their counts are not the law's cost
    for law in ("nocom", "single", "multi"):
        rs = sorted((r for r in rows if r["law"] == law), key=lambda r: r["n"])
        broken += [r for r in rs if r["neighbour_misses"]]
        rs = [r for r in rs if not r["neighbour_misses"]]
        if not rs:
            continue
        ns = [r["n"] for r in rs]
        a.plot(ns, [r["state_rx_per_agent_step_mean"] for r in rs], "o-", label=names[law])
        b.plot(ns, [r["bytes_rx_per_agent_step"] for r in rs], "o-", label=names[law] + " payload")
        if any(r.get("wire_bytes_per_agent_step") not in (None, "", "nan") for r in rs):
            b.plot(ns, [float(r["wire_bytes_per_agent_step"] or "nan") for r in rs], "s--", label=names[law] + " wire")
    if broken:
        a.plot([r["n"] for r in broken], [r["state_rx_per_agent_step_mean"] for r in broken], "rx", markersize=9,
               label="run broke down (" + ", ".join(f"{r['law']} n={r['n']}" for r in broken) + ")")
    ns = sorted({r["n"] for r in rows})
    a.plot(ns, [n - 1 for n in ns], color="grey", linestyle="--", linewidth=0.8, label="n − 1")
    truth = sorted({(r["n"], r["true_neighbours_per_agent_step"]) for r in rows if r["law"] == "multi"})
    if truth:
        a.plot([t[0] for t in truth], [t[1] for t in truth], "k:", label="true neighbours (Multi-CoM run)")
    a.set(xscale="log", yscale="log", xlabel="agents n", ylabel="NeighbourState samples received / agent / step",
          title="Received samples per agent per step")
    b.set(xscale="log", yscale="log", xlabel="agents n", ylabel="bytes received / agent / step",
          title="Received bytes per agent per step")
    for ax in (a, b):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"flocktrack message load, sine scenario, {rows[0]['dds']}")
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def read_rows(path):
    """Rows of an earlier run's CSV, numbers as numbers (for --plot-only)."""
    import csv
    rows = []
    with open(path) as f:
        for r in csv.DictReader(f):
            for k, v in r.items():
                try:
                    r[k] = int(v)
                except ValueError:
                    try:
                        r[k] = float(v)
                    except ValueError:
                        pass
            rows.append(r)
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--scenario", default="scenarios/sine.pbtxt")
    ap.add_argument("--ns", default="15,30,60,120,240")
    ap.add_argument("--laws", default="nocom,single,multi")
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--dds", default="fastdds")
    ap.add_argument("--domain", type=int,
                    help="DDS domain for every run (default: each `flocktrack run` claims a free one; "
                         "netns runs have a network of their own and use netns_run.sh's default)")
    ap.add_argument("--runs", default="bench-out/runs", help="where each run's output folder goes")
    ap.add_argument("--out", default="bench-out/load.csv")
    ap.add_argument("--constant-density", action="store_true",
                    help="scale the initial box with sqrt(n), so every n starts at the scenario's density")
    ap.add_argument("--join-timeout", type=int, default=600, help="seconds the world waits for all agents (large n)")
    ap.add_argument("--cells", help="agents' discovery cells SIDE,MARGIN,SLACK[,REGION] (default: the agent's)")
    ap.add_argument("--wire", action="store_true",
                    help="also run each case in network namespaces (bench/load/netns_run.sh, root only) and fill "
                         "wire_bytes_per_agent_step")
    ap.add_argument("--report-only", nargs="+", metavar="CSV",
                    help="run nothing: merge these CSVs of earlier runs into --out, check the targets, plot")
    args = ap.parse_args()
    if args.report_only:
        rows = [r for path in args.report_only for r in read_rows(path)]
        rows.sort(key=lambda r: (r["n"], ["nocom", "single", "multi"].index(r["law"])))
        report(args, rows)
        return
    exe = flocktrack_runs.find_bin(args.build)
    if args.wire and os.geteuid() != 0:
        sys.exit("bench: --wire creates network namespaces and must run as root")

    rows = []
    for n in [int(x) for x in args.ns.split(",")]:
        for law in args.laws.split(","):
            steps = steps_for(n, law, args.steps)
            out = os.path.join(args.runs, f"load-{args.dds}-{law}-{n}")
            scenario = scaled_scenario(args.scenario, n, args.runs) \
                if args.constant_density else args.scenario
            extra = ("--join-timeout", str(args.join_timeout)) + (("--cells", args.cells) if args.cells else ())
            try:
                s, _, wall = flocktrack_runs.run(exe, scenario, law, n, steps, out, args.dds, args.domain,
                                                 extra=extra)
            except Exception as e:  # a size discovery cannot reach is reported, not hidden
                print(f"bench: n={n} {law}: {e}", file=sys.stderr)
                continue
            row = {
                "n": n, "law": law, "dds": args.dds, "steps": s["steps"],
                "state_rx_per_agent_step_mean": s["neighbour_samples_rx_per_agent_step"]["mean"],
                "state_rx_per_agent_step_p95": s["neighbour_samples_rx_per_agent_step"]["p95"],
                "true_neighbours_per_agent_step": s["true_neighbours_per_agent_step"],
                "rx_over_true": s["neighbour_samples_rx_per_agent_step"]["mean"]
                / max(s["true_neighbours_per_agent_step"], 1e-9),
                "bytes_rx_per_agent_step": s["bytes_rx_per_agent_step"],
                "wire_bytes_per_agent_step": "",
                "discovery_events": s["discovery_events"],
                "neighbour_misses": s["neighbour_misses"],
                "join_s": round(s.get("join_s", float("nan")), 1),
                "steps_per_s": round(s.get("steps_per_s_after_first", float("nan")), 2),
                "wall_s": round(wall, 1),
            }
            if args.wire:
                w = wire_run(args, scenario, law, n, steps)
                row["wire_bytes_per_agent_step"] = w["wire_bytes_rx_per_agent_step"] if w else ""
                steady = (w or {}).get("steady")
                row["wire_bytes_steady_per_agent_step"] = steady["wire_bytes_rx_per_agent_step"] if steady else ""
            rows.append(row)
    if not rows:
        sys.exit("bench: no run completed")
    report(args, rows)


def report(args, rows):
    flocktrack_runs.write_csv(args.out, rows)
    shown = dict(rows[0])
    density = "constant density (initial box scaled with sqrt(n))" if args.constant_density else "the scenario's box"
    print(f"\nbench/load ({args.dds}, {args.scenario}, {density}; steps per run in the 'steps' column):")
    flocktrack_runs.print_table([{k: (round(v, 2) if isinstance(v, float) else v) for k, v in r.items()} for r in rows],
                                list(shown.keys()))
    ok, lines = check_targets(rows)
    print("\ntargets:")
    for line in lines:
        print("  " + line)
    png = os.path.splitext(args.out)[0] + ".png"
    plot(rows, png)
    print(f"wrote {args.out} and {png}; targets {'met' if ok else 'NOT all met'}")


if __name__ == "__main__":
    main()
