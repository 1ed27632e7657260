"""Runs `flocktrack run` for benchmark sweeps and reads what it wrote.

Shared by bench/distributed and bench/load. Each run gets its own output
folder; its DDS domain is the one `flocktrack run` claims (a free one, unless
the caller pins one). Nothing here times anything itself except wall time
around the launcher.
"""
import csv
import json
import os
import subprocess
import sys
import time


def find_bin(build_dir):
    exe = os.path.join(build_dir, "bin", "flocktrack")
    if not os.path.exists(exe):
        sys.exit(f"bench: {exe} not found; build first (cmake --build --preset release)")
    return exe


def run(flocktrack, scenario, law, n, steps, out, dds, domain=None, agent_dds=None, timeout=3600, extra=()):
    """Runs one distributed run; returns (summary dict, processes rows, wall seconds).

    domain None: `flocktrack run` claims a free one (it holds it until every
    process of the run exited, so consecutive runs may reuse a pinned one).
    """
    cmd = [flocktrack, "run", "--scenario", scenario, "--law", law, "--agents", str(n),
           "--steps", str(steps), "--out", out, "--dds", dds, *extra]
    if domain is not None:
        cmd += ["--domain", str(domain)]
    if agent_dds:
        cmd += ["--agent-dds", agent_dds]
    print(f"bench: {' '.join(cmd[1:])}", file=sys.stderr, flush=True)
    start = time.monotonic()
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=timeout)
    wall = time.monotonic() - start
    summary_path = os.path.join(out, "summary.json")
    if proc.returncode != 0 or not os.path.exists(summary_path):
        print(proc.stdout[-2000:], file=sys.stderr)
        raise RuntimeError(f"run failed (exit {proc.returncode}): n={n} law={law} dds={dds}")
    with open(summary_path) as f:
        summary = json.load(f)
    with open(os.path.join(out, "logs", "processes.csv")) as f:
        processes = list(csv.DictReader(f))
    return summary, processes, wall


def write_csv(path, rows):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)


def print_table(rows, columns):
    widths = {c: max(len(c), *(len(str(r[c])) for r in rows)) for c in columns}
    print("  ".join(c.rjust(widths[c]) for c in columns))
    for r in rows:
        print("  ".join(str(r[c]).rjust(widths[c]) for c in columns))
