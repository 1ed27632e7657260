#!/usr/bin/env bash
# Orphans: `flocktrack run` killed with SIGKILL mid-run leaves nothing behind.
# Its children (world, agents, the Fast DDS discovery server when there is
# one) get SIGTERM from the kernel when it dies (PR_SET_PDEATHSIG) and must
# all be gone within 5 s; the world, whose progress pipe closed, must end by
# that SIGTERM (a clean exit, "stopped at step ..."), not by SIGPIPE.
# The test's driver makes itself a child subreaper, so the orphans become
# its children and it sees how each one ended.
# usage: launcher_killed.sh DOMAIN DDS [AGENTS] [DISCOVERY: auto|server]
source "$(dirname "$0")/faults_lib.sh"
DOMAIN=$1 DDS=$2 AGENTS=${3:-30} DISCOVERY=${4:-server}
fresh_work
export FLOCKTRACK_FASTDDS_DISCOVERY=$DISCOVERY
/usr/bin/python3 - "$BIN/flocktrack" "$SRC/scenarios/sine.pbtxt" "$WORK/run" "$DOMAIN" "$DDS" "$AGENTS" \
  > "$WORK/result.txt" 2> "$WORK/driver.txt" <<'PY' || fail "$(cat "$WORK/driver.txt")"
import ctypes, os, re, signal, subprocess, sys, time
flocktrack, scenario, out, domain, dds, agents = sys.argv[1:]
libc = ctypes.CDLL(None, use_errno=True)
PR_SET_CHILD_SUBREAPER = 36
if libc.prctl(PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0) != 0:
    sys.exit("prctl(PR_SET_CHILD_SUBREAPER) failed")

def fail(why):
    print(why, file=sys.stderr)
    sys.exit(1)

owned = {}  # pid -> start time (field 22 of /proc/pid/stat)
def start_time(pid):
    try:
        return open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()[19]
    except OSError:
        return None
def own(pid):
    owned.setdefault(pid, start_time(pid))
def is_owned(pid):
    return owned.get(pid) is not None and start_time(pid) == owned[pid]
def our_children():  # as a subreaper, every orphan of the run is one of them
    me, pids = str(os.getpid()), set()
    for d in os.listdir("/proc"):
        try:
            fields = open(f"/proc/{d}/stat").read().rsplit(")", 1)[1].split()
        except (OSError, IndexError):
            continue
        if fields[1] == me and fields[0] != "Z":
            pids.add(int(d))
    return pids
def kill_all():  # by PID: our children and the run's processes we listed; SIGTERM, then SIGKILL
    for sig, grace in ((signal.SIGTERM, 3.0), (signal.SIGKILL, 2.0)):
        for pid in our_children() | {p for p in owned if is_owned(p)}:
            try: os.kill(pid, signal.SIGCONT); os.kill(pid, sig)
            except OSError: pass
        until = time.monotonic() + grace
        while time.monotonic() < until and (our_children() or any(is_owned(p) for p in owned)):
            reap(0.1)

statuses = {}
def reap(seconds):
    until = time.monotonic() + seconds
    while time.monotonic() < until:
        try:
            pid, status = os.waitpid(-1, os.WNOHANG)
        except ChildProcessError:
            return
        if pid == 0:
            time.sleep(0.02)
            continue
        statuses[pid] = (status, time.monotonic())

def main():
    launcher_log = open(os.path.join(os.path.dirname(out), "launcher.txt"), "w")
    launcher = subprocess.Popen([flocktrack, "run", "--scenario", scenario, "--law", "multi", "--agents", agents,
                                 "--steps", "4000", "--domain", domain, "--dds", dds, "--out", out],
                                stdout=launcher_log, stderr=subprocess.STDOUT)
    own(launcher.pid)
    n = int(agents)
    pids_txt = os.path.join(out, "logs", "pids.txt")
    metrics = os.path.join(out, "metrics.csv")
    def ids_known():
        try: rows = [l.split() for l in open(pids_txt)]
        except OSError: return []
        return rows if sum(1 for r in rows if r[0].startswith("agent-") and len(r) > 2 and r[2] != "-") == n else []
    def steps():
        try: return sum(1 for _ in open(metrics)) - 1
        except OSError: return 0
    deadline = time.monotonic() + 600
    while not ids_known() or steps() < 20:
        if launcher.poll() is not None: fail(f"the launcher exited {launcher.returncode} early: " + open(launcher_log.name).read()[-500:])
        if time.monotonic() > deadline: fail("the run never reached step 20")
        time.sleep(0.2)
    children = {int(r[1]): r[0] for r in ids_known()}
    text = open(launcher_log.name).read()
    m = re.search(r"discovery server [0-9.]+:([0-9]+) \(pid ([0-9]+)\)", text)
    server_port = None
    if m:
        server_port = m.group(1)
        children[int(m.group(2))] = "discovery-server"
    elif dds == "fastdds" and os.environ.get("FLOCKTRACK_FASTDDS_DISCOVERY") == "server":
        fail("no discovery server was started: " + text[-300:])
    for pid in children: own(pid)
    step_at_kill = steps()
    os.kill(launcher.pid, signal.SIGKILL)
    killed = time.monotonic()
    launcher.wait()
    # The orphans are ours now: reap them for up to 5 s.
    until = killed + 5.0
    while time.monotonic() < until and any(pid not in statuses for pid in children):
        reap(0.1)
    left = {pid: name for pid, name in children.items() if pid not in statuses}
    # Anything of this run still running, whoever its parent is.
    patterns = [re.escape(out), rf"flocktrack-(world|agent) .*--domain {domain}( |$)"]
    if server_port: patterns.append(rf"fast-discovery-server .*-p {server_port}( |$)")
    strays = set()
    for p in patterns:
        r = subprocess.run(["pgrep", "-f", "--", p], capture_output=True, text=True)
        strays |= {int(x) for x in r.stdout.split()} - {os.getpid()}

    def how(status):
        if os.WIFSIGNALED(status): return "signal " + signal.Signals(os.WTERMSIG(status)).name
        return f"exit {os.WEXITSTATUS(status)}"
    report = []
    world = next(pid for pid, name in children.items() if name == "world")
    for pid, name in sorted(children.items(), key=lambda kv: kv[1]):
        if pid in statuses:
            status, at = statuses[pid]
            report.append(f"{name} {pid} {how(status)} after {at - killed:.2f} s")
        else:
            report.append(f"{name} {pid} STILL RUNNING after 5 s")
    print("\n".join(report))
    problems = []
    if left: problems.append("still running 5 s after the launcher's SIGKILL: " + ", ".join(f"{n} (pid {p})" for p, n in sorted(left.items())))
    if strays - set(statuses): problems.append(f"pgrep still finds processes of the run: {sorted(strays - set(statuses))}")
    if world in statuses:
        status = statuses[world][0]
        if os.WIFSIGNALED(status) and os.WTERMSIG(status) == signal.SIGPIPE: problems.append("the world died of SIGPIPE")
        elif os.WIFSIGNALED(status): problems.append(f"the world died of {how(status)}, not by its SIGTERM handler")
    print(f"step at kill: {step_at_kill}")
    if problems: fail("; ".join(problems) + "\n" + "\n".join(report))

# Whatever happens (a failure, an exception, SIGTERM from ctest), nothing we own outlives us.
signal.signal(signal.SIGTERM, lambda *_: sys.exit("terminated"))
try:
    main()
finally:
    kill_all()
PY
grep -qE "world: stopped after [0-9]+ steps" "$WORK/run/logs/world.log" ||
  fail "the world did not stop on its SIGTERM: $(tail -3 "$WORK/run/logs/world.log")"
[ "$(json "$WORK/run/summary.json" "d['completed']")" = False ] || fail "summary.json: completed"
json "$WORK/run/summary.json" "d['reason']" | grep -q "^stopped at step" ||
  fail "summary.json reason: $(json "$WORK/run/summary.json" "d.get('reason')")"
what=$DDS
[ "$DDS" = fastdds ] && what="$DDS ($DISCOVERY discovery)"
echo "PASS: $what, $AGENTS agents: after the launcher's SIGKILL at step" \
  "$(sed -n 's/^step at kill: //p' "$WORK/result.txt"), every process of the run ended within 5 s" \
  "(world: $(awk '$1 == "world" {print $3, $4, $5, $6, $7}' "$WORK/result.txt"))"
