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
    """Runs one distributed run; returns (summary dict, processes rows, wall seconds)."""
    summary, processes, wall, _ = run_measured(flocktrack, scenario, law, n, steps, out, dds, domain, agent_dds,
                                               timeout, extra)
    return summary, processes, wall


def udp_counters():
    """The Udp line of /proc/net/snmp (this network namespace, every process in it)."""
    with open("/proc/net/snmp") as f:
        lines = [line.split() for line in f if line.startswith("Udp:")]
    return dict(zip(lines[0][1:], (int(v) for v in lines[1][1:])))


def descendants(pid):
    """Every live descendant pid of pid (from /proc)."""
    children = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                ppid = int(f.read().rsplit(")", 1)[1].split()[1])
        except (OSError, IndexError, ValueError):
            continue
        children.setdefault(ppid, []).append(int(entry))
    out, todo = [], [pid]
    while todo:
        for c in children.get(todo.pop(), []):
            out.append(c)
            todo.append(c)
    return out


def cpu_seconds_named(pids, name):
    """CPU seconds (user + system) of the processes among pids whose comm starts with name, by pid."""
    tick = os.sysconf("SC_CLK_TCK")
    found = {}
    for pid in pids:
        try:
            with open(f"/proc/{pid}/stat") as f:
                text = f.read()
        except OSError:
            continue
        comm = text[text.index("(") + 1:text.rindex(")")]
        if comm.startswith(name):
            fields = text.rsplit(")", 1)[1].split()
            found[pid] = (int(fields[11]) + int(fields[12])) / tick
    return found


def run_measured(flocktrack, scenario, law, n, steps, out, dds, domain=None, agent_dds=None, timeout=3600, extra=()):
    """Like run(), and also returns a dict of what the launcher does not record:
    UDP datagrams in/out and receive-buffer errors in this network namespace
    during the run (/proc/net/snmp), and the Fast DDS discovery server's CPU
    seconds (sampled every 0.5 s while it lives; None without one).

    steps 0: the scenario's duration. domain None: `flocktrack run` claims a
    free one (it holds it until every process of the run exited, so
    consecutive runs may reuse a pinned one).
    """
    cmd = [flocktrack, "run", "--scenario", scenario, "--law", law, "--agents", str(n),
           "--out", out, "--dds", dds, *extra]
    if steps:
        cmd += ["--steps", str(steps)]
    if domain is not None:
        cmd += ["--domain", str(domain)]
    if agent_dds:
        cmd += ["--agent-dds", agent_dds]
    print(f"bench: {' '.join(cmd[1:])}", file=sys.stderr, flush=True)
    udp_before = udp_counters()
    start = time.monotonic()
    ds_cpu = {}
    with subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True) as proc:
        try:
            while proc.poll() is None:
                if time.monotonic() - start > timeout:
                    proc.kill()  # its children die with it (PR_SET_PDEATHSIG)
                    raise RuntimeError(f"run timed out after {timeout} s: n={n} law={law} dds={dds}")
                ds_cpu.update(cpu_seconds_named(descendants(proc.pid), "fast-discovery"))
                time.sleep(0.5)
            output = proc.stdout.read()
        finally:
            if proc.poll() is None:
                proc.kill()
    wall = time.monotonic() - start
    udp_after = udp_counters()
    summary_path = os.path.join(out, "summary.json")
    if proc.returncode != 0 or not os.path.exists(summary_path):
        print(output[-2000:], file=sys.stderr)
        raise RuntimeError(f"run failed (exit {proc.returncode}): n={n} law={law} dds={dds}")
    with open(summary_path) as f:
        summary = json.load(f)
    with open(os.path.join(out, "logs", "processes.csv")) as f:
        processes = list(csv.DictReader(f))
    measured = {
        "udp_in": udp_after["InDatagrams"] - udp_before["InDatagrams"],
        "udp_out": udp_after["OutDatagrams"] - udp_before["OutDatagrams"],
        "udp_rcvbuf_errors": udp_after["RcvbufErrors"] - udp_before["RcvbufErrors"],
        "ds_cpu_s": sum(ds_cpu.values()) if ds_cpu else None,
    }
    return summary, processes, wall, measured


def equals_sim(flocktrack, scenario, law, n, steps, run_out):
    """True when `flocktrack sim` of the same scenario, law, n and steps ends
    in a final_state.csv identical byte for byte to the run's."""
    sim_out = run_out.rstrip("/") + "-sim"
    subprocess.run([flocktrack, "sim", "--scenario", scenario, "--law", law, "--agents", str(n),
                    "--steps", str(steps), "--out", sim_out], check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(sim_out, "final_state.csv"), "rb") as a, \
            open(os.path.join(run_out, "final_state.csv"), "rb") as b:
        return a.read() == b.read()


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
