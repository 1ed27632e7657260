#!/usr/bin/python3
"""bench/distributed: what a distributed lock-step run costs on this machine.

For each vendor, n and law, `--repeats` runs (default 3) of `flocktrack run`;
per run: time until every agent joined, the first step, steady steps/s, CPU
per agent-step, UDP datagrams per agent-step (/proc/net/snmp, so run it on an
otherwise quiet machine), the discovery server's CPU (Fast DDS), peak RSS/PSS
per agent, misses and whether the result equals `flocktrack sim`'s bit for
bit. Before the runs it measures the plain-UDP floor of the same message
pattern (bench target udp_floor: k = 6 neighbours, or all-to-all for
Single-CoM) and prints every rate also as a fraction of it, so that figures
from different machines compare. Prints a table of medians with the
run-to-run range, writes every run to CSV and the medians to a second CSV,
and plots steps/s against n.

  bench/distributed/run_bench.py [--build build] [--dds fastdds,cyclonedds] [--ns 30,60,120]
      [--laws nocom,single,multi] [--steps 300|full] [--single-steps 100] [--repeats 3]
      [--csv docs/results/distributed.csv] [--plot docs/figures/distributed.png]
  bench/distributed/run_bench.py --report-only --csv docs/results/distributed.csv --plot ...
"""
import argparse
import csv
import json
import os
import re
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "lib"))
import flocktrack_runs  # noqa: E402

FLOOR_PORT = 25500  # clear of the DDS port plan of domains 0..26 and 27+ (7400 + 700 d + offsets)
FLOOR_K = 6


def udp_floor(build, n, k, rounds, repeats):
    """Median rounds/s of the plain-UDP floor over `repeats` runs (None if it is not built)."""
    exe = os.path.join(build, "bin", "udp_floor")
    if not os.path.exists(exe):
        print(f"bench: {exe} not built; no floor ratio", file=sys.stderr)
        return None
    rates = []
    for _ in range(repeats):
        try:
            out = subprocess.run([exe, str(n), str(k), str(rounds), str(FLOOR_PORT)], capture_output=True,
                                 text=True, timeout=120, check=True).stdout
        except (subprocess.TimeoutExpired, subprocess.CalledProcessError) as e:
            # udp_floor has no loss handling: a dropped datagram hangs it (its header says so).
            print(f"bench: udp_floor n={n} k={k} failed ({e.__class__.__name__}); run skipped", file=sys.stderr)
            continue
        rates.append(float(re.search(r"([\d.]+) rounds/s", out).group(1)))
    return statistics.median(rates) if rates else None


def one_run(exe, args, dds, n, law, steps, rep):
    out = os.path.join(args.runs, f"{dds}-{law}-{n}-{rep}")
    s, procs, wall, extra = flocktrack_runs.run_measured(exe, args.scenario, law, n, steps, out, dds)
    agents = [p for p in procs if p["name"].startswith("agent")]
    world = next(p for p in procs if p["name"] == "world")
    cpu = sum(float(p["cpu_user_s"]) + float(p["cpu_sys_s"]) for p in agents)
    agent_steps = max(1, n * s["steps"])
    equal = flocktrack_runs.equals_sim(exe, args.scenario, law, n, s["steps"], out) if args.check_sim else ""
    return {
        "dds": dds, "n": n, "law": law, "run": rep, "steps": s["steps"], "completed": s["completed"],
        "join_s": round(s["join_s"], 2), "first_step_s": round(s["first_step_s"], 2),
        "steps_per_s": round(s["steps_per_s_after_first"], 2),
        "agent_cpu_ms_per_agent_step": round(1000 * cpu / agent_steps, 3),
        "world_cpu_s": round(float(world["cpu_user_s"]) + float(world["cpu_sys_s"]), 1),
        "ds_cpu_s": round(extra["ds_cpu_s"], 1) if extra["ds_cpu_s"] is not None else "",
        "udp_out_per_agent_step": round(extra["udp_out"] / agent_steps, 2),
        "udp_in_per_agent_step": round(extra["udp_in"] / agent_steps, 2),
        "udp_rcvbuf_errors": extra["udp_rcvbuf_errors"],
        "agent_rss_mib_max": round(max(int(p["max_rss_kib"]) for p in agents) / 1024, 1),
        "agent_pss_mib_max": round(max(int(p.get("max_pss_kib") or 0) for p in agents) / 1024, 1),
        "neighbour_misses": s["neighbour_misses"], "dropped": len(s.get("dropped_agents", [])),
        "equal_to_sim": equal, "wall_s": round(wall, 1),
    }


def summarise(rows, floors):
    """One row per (dds, n, law): medians, with min-max of the rates."""
    groups = {}
    for r in rows:
        groups.setdefault((r["dds"], int(r["n"]), r["law"]), []).append(r)
    out = []
    for (dds, n, law), g in sorted(groups.items()):
        med = lambda k: statistics.median(float(x[k]) for x in g if x[k] != "")  # noqa: E731
        rate = [float(x["steps_per_s"]) for x in g]
        floor = floors.get((n, law))
        row = {
            "dds": dds, "n": n, "law": law, "runs": len(g), "steps": g[0]["steps"],
            "steps_per_s": round(med("steps_per_s"), 2), "steps_per_s_min": min(rate), "steps_per_s_max": max(rate),
            "floor_rounds_per_s": round(floor, 1) if floor else "",
            "fraction_of_floor": round(med("steps_per_s") / floor, 4) if floor else "",
            "join_s": round(med("join_s"), 2), "first_step_s": round(med("first_step_s"), 2),
            "agent_cpu_ms_per_agent_step": round(med("agent_cpu_ms_per_agent_step"), 3),
            "udp_out_per_agent_step": round(med("udp_out_per_agent_step"), 2),
            "ds_cpu_s": round(med("ds_cpu_s"), 1) if any(x["ds_cpu_s"] != "" for x in g) else "",
            "agent_pss_mib_max": round(med("agent_pss_mib_max"), 1),
            "neighbour_misses_max": max(int(x["neighbour_misses"]) for x in g),
            "all_completed": all(str(x["completed"]) == "True" for x in g),
            "all_equal_to_sim": all(str(x["equal_to_sim"]) == "True" for x in g) if g[0]["equal_to_sim"] != "" else "",
        }
        out.append(row)
    return out


def plot(summary, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("bench: matplotlib missing; no plot", file=sys.stderr)
        return
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for (dds, law) in sorted({(r["dds"], r["law"]) for r in summary}):
        pts = sorted((int(r["n"]), float(r["steps_per_s"]), float(r["steps_per_s_min"]), float(r["steps_per_s_max"]))
                     for r in summary if r["dds"] == dds and r["law"] == law)
        xs = [p[0] for p in pts]
        ys = [p[1] for p in pts]
        err = [[p[1] - p[2] for p in pts], [p[3] - p[1] for p in pts]]
        ax.errorbar(xs, ys, yerr=err, marker="o", capsize=3, label=f"{law} ({dds})",
                    linestyle="-" if dds == "fastdds" else "--")
    floors = sorted({(int(r["n"]), float(r["floor_rounds_per_s"])) for r in summary
                     if r["floor_rounds_per_s"] != "" and r["law"] != "single"})
    if floors:
        ax.plot([f[0] for f in floors], [f[1] for f in floors], color="grey", linestyle=":", label="plain-UDP floor (k=6)")
    ax.set_xlabel("agents (processes)")
    ax.set_ylabel("lock-step steps/s (median, range of runs)")
    ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=120)
    print(f"bench: wrote {path}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--scenario", default="scenarios/sine.pbtxt")
    ap.add_argument("--dds", default="fastdds", help="comma-separated vendors")
    ap.add_argument("--ns", default="30,60,120")
    ap.add_argument("--laws", default="nocom,single,multi")
    ap.add_argument("--steps", default="300", help="steps per run, or 'full' for the scenario's duration")
    ap.add_argument("--single-steps", default="100", help="steps for Single-CoM at n > 60 (all-to-all is slow), or 'full'")
    ap.add_argument("--repeats", type=int, default=3, help="runs per (vendor, n, law); the table shows medians")
    ap.add_argument("--floor-rounds", type=int, default=1000, help="rounds per plain-UDP floor run (0: skip the floor)")
    ap.add_argument("--no-check-sim", dest="check_sim", action="store_false",
                    help="do not compare each run's final state with flocktrack sim")
    ap.add_argument("--runs", default="bench-out/distributed", help="where each run's output folder goes")
    ap.add_argument("--csv", default="bench-out/distributed.csv", help="every run; the medians go to *-summary.csv")
    ap.add_argument("--plot", default="", help="PNG of steps/s against n")
    ap.add_argument("--report-only", action="store_true", help="read --csv and its summary, print and plot")
    args = ap.parse_args()
    summary_path = re.sub(r"\.csv$", "", args.csv) + "-summary.csv"

    if args.report_only:
        with open(summary_path) as f:
            summary = list(csv.DictReader(f))
    else:
        exe = flocktrack_runs.find_bin(args.build)
        ns = [int(x) for x in args.ns.split(",")]
        laws = args.laws.split(",")
        floors = {}
        if args.floor_rounds > 0:
            for n in ns:
                for law in laws:
                    k = n - 1 - (n - 1) % 2 if law == "single" else min(FLOOR_K, n - 1 - (n - 1) % 2)
                    floors[(n, law)] = udp_floor(args.build, n, k, args.floor_rounds, 3)
                    print(f"bench: floor n={n} k={k}: {floors[(n, law)]} rounds/s", file=sys.stderr, flush=True)
        rows = []
        for dds in args.dds.split(","):
            for n in ns:
                for law in laws:
                    steps = args.single_steps if (law == "single" and n > 60) else args.steps
                    steps = 0 if steps == "full" else int(steps)
                    for rep in range(1, args.repeats + 1):
                        rows.append(one_run(exe, args, dds, n, law, steps, rep))
                        flocktrack_runs.print_table(rows[-1:], list(rows[-1].keys()))
                        flocktrack_runs.write_csv(args.csv, rows)  # after every run: nothing lost on a crash
        summary = summarise(rows, floors)
        flocktrack_runs.write_csv(summary_path, summary)
        print(f"bench: wrote {args.csv} and {summary_path}")
    flocktrack_runs.print_table(summary, ["dds", "n", "law", "runs", "steps", "steps_per_s", "steps_per_s_min",
                                          "steps_per_s_max", "fraction_of_floor", "join_s", "first_step_s",
                                          "agent_cpu_ms_per_agent_step", "udp_out_per_agent_step", "ds_cpu_s",
                                          "neighbour_misses_max", "all_equal_to_sim"])
    if args.plot:
        plot(summary, args.plot)


if __name__ == "__main__":
    main()
