#!/usr/bin/env python3
"""Splits the captured wire bytes of secure_lockstep.sh runs into set-up (join
and step 0: discovery, authentication, key exchange) and stepping (steps 1..K).

usage: wire_phases.py WORKDIR...   (each a secure_lockstep.sh $WORK: wire.pcap, run/)
prints: dir,setup_bytes_per_agent,stepping_bytes_per_agent_step,stepping_datagrams_per_agent_step

The stepping phase is the last stepping_s seconds (summary.json) before the
world's "completed" log line; both clocks are this host's.
"""
import datetime
import json
import re
import subprocess
import sys


def world_end(log_path):
    end = None
    with open(log_path) as f:
        for line in f:
            if "world: completed" in line:
                stamp = re.match(r"\[(\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d+)\]", line).group(1)
                end = datetime.datetime.strptime(stamp, "%Y-%m-%d %H:%M:%S.%f").timestamp()
    return end


def main():
    print("dir,setup_bytes_per_agent,stepping_bytes_per_agent_step,stepping_datagrams_per_agent_step")
    for work in sys.argv[1:]:
        s = json.load(open(f"{work}/run/summary.json"))
        end = world_end(f"{work}/run/logs/world.log")
        start = end - s["stepping_s"]
        dump = subprocess.run(["tcpdump", "-r", f"{work}/wire.pcap", "-n", "-tt"], capture_output=True, text=True).stdout
        setup = stepping = datagrams = 0
        for line in dump.splitlines():
            m = re.search(r"length (\d+)", line)
            if not m:
                continue
            t, n = float(line.split()[0]), int(m.group(1))
            if t < start:
                setup += n
            elif t <= end:
                stepping += n
                datagrams += 1
        agent_steps = s["agents"] * (s["steps"] - 1)
        print(f"{work},{setup // s['agents']},{stepping // agent_steps},{datagrams / agent_steps:.1f}")


if __name__ == "__main__":
    main()
