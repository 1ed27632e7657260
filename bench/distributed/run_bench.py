#!/usr/bin/python3
"""bench/distributed: what a distributed run costs on this machine.

For each n and law: time until every agent joined (join_s), the first step
(which waits for every neighbour to be discovered), steady steps/s, and CPU
and peak RSS per agent process. Prints a table and writes a CSV.

  bench/distributed/run_bench.py [--build build] [--ns 30,60,120] [--laws nocom,single,multi]
                                 [--steps 300] [--dds fastdds] [--out bench-out/distributed.csv]
"""
import argparse
import os
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "lib"))
import flocktrack_runs  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--scenario", default="scenarios/sine.pbtxt")
    ap.add_argument("--ns", default="30,60,120")
    ap.add_argument("--laws", default="nocom,single,multi")
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--single-steps", type=int, default=100, help="steps for Single-CoM at n > 60 (all-to-all is slow)")
    ap.add_argument("--dds", default="fastdds")
    ap.add_argument("--domain", type=int, help="DDS domain for every run (default: each run claims a free one)")
    ap.add_argument("--runs", default="bench-out/runs", help="where each run's output folder goes")
    ap.add_argument("--out", default="bench-out/distributed.csv")
    args = ap.parse_args()
    exe = flocktrack_runs.find_bin(args.build)

    rows = []
    for n in [int(x) for x in args.ns.split(",")]:
        for law in args.laws.split(","):
            steps = args.single_steps if (law == "single" and n > 60) else args.steps
            out = os.path.join(args.runs, f"distributed-{args.dds}-{law}-{n}")
            s, procs, wall = flocktrack_runs.run(exe, args.scenario, law, n, steps, out, args.dds, args.domain)
            agents = [p for p in procs if p["name"].startswith("agent")]
            world = next(p for p in procs if p["name"] == "world")
            cpu = [float(p["cpu_user_s"]) + float(p["cpu_sys_s"]) for p in agents]
            rss = [int(p["max_rss_kib"]) / 1024 for p in agents]
            # PSS shares the library pages out among the processes; private is each one's own.
            pss = [int(p.get("max_pss_kib") or 0) / 1024 for p in agents]
            private = [int(p.get("max_private_kib") or 0) / 1024 for p in agents]
            rows.append({
                "dds": args.dds, "n": n, "law": law, "steps": s["steps"],
                "join_s": round(s["join_s"], 2), "first_step_s": round(s["first_step_s"], 2),
                "discovery_s": round(s["join_s"] + s["first_step_s"], 2),
                "stepping_s": round(s["stepping_s"], 2), "steps_per_s": round(s["steps_per_s_after_first"], 1),
                "agent_cpu_s_per_step": round(statistics.mean(cpu) / s["steps"], 4),
                "agent_rss_mib_mean": round(statistics.mean(rss), 1), "agent_rss_mib_max": round(max(rss), 1),
                "agent_pss_mib_max": round(max(pss), 1), "agent_private_mib_max": round(max(private), 1),
                "world_rss_mib": round(int(world["max_rss_kib"]) / 1024, 1),
                "neighbour_misses": s["neighbour_misses"], "wall_s": round(wall, 1),
            })
            flocktrack_runs.print_table(rows[-1:], list(rows[-1].keys()))
    flocktrack_runs.write_csv(args.out, rows)
    print(f"\nbench/distributed ({args.dds}, {args.scenario}); steps_per_s excludes step 0:")
    flocktrack_runs.print_table(rows, list(rows[0].keys()))
    targets = [r for r in rows if r["n"] == 120]
    for r in targets:
        print(f"n=120 {r['law']}: discovery {r['discovery_s']} s (target <= 15 s), "
              f"4250 steps would take {4250 / r['steps_per_s']:.0f} s (target <= 60 s), "
              f"RSS/agent {r['agent_rss_mib_max']} MiB (target <= 20 MiB; PSS {r['agent_pss_mib_max']} MiB, "
              f"private {r['agent_private_mib_max']} MiB)")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
