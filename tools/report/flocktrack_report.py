#!/usr/bin/python3
"""flocktrack report: figures like Fig. 3 / Fig. 4 of La & Sheng, and message load.

Reads run folders written by `flocktrack sim` or the distributed world
(metrics.csv, summary.json, snapshots.csv) and writes into OUTDIR:

  error_<scenario>.png      CoM-to-target error vs time, one curve per run (Fig. 3)
  snapshots_<scenario>.png  one row per run: start / connected / at the obstacles / end (Fig. 4);
                            3-D runs get matplotlib 3-D axes, each panel a cube around the flock
  load.png                  received NeighbourState samples and bytes per agent per step vs n
                            (only with --load)
  report.md                 the list of figures and a table of each run's summary

A crashed run's folder is reported too, saying where it stops: its
summary.json says completed: false, or it has none and the summary is taken
from record.pb (through `flocktrack record --json`, $FLOCKTRACK_BIN); a
last line cut by the crash is left out.

Exit codes: 0 success, 1 output not writable, 2 bad input (missing file,
column or key; unreadable number; not UTF-8), 3 matplotlib/numpy not importable.
"""

import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys

DEBIAN_PYTHON = "/usr/bin/python3"
EXIT_BAD_INPUT = 2
EXIT_NO_PLOTTING = 3
EXIT_WRITE_FAILED = 1


def _import_plotting():
    """Import numpy + matplotlib (Agg); re-exec under Debian's python3 if absent here."""
    try:
        import numpy  # noqa: F401
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot  # noqa: F401
    except ImportError as exc:
        here = os.path.realpath(sys.executable or "")
        if (os.path.exists(DEBIAN_PYTHON) and here != os.path.realpath(DEBIAN_PYTHON)
                and not os.environ.get("FLOCKTRACK_REPORT_REEXEC")):
            os.environ["FLOCKTRACK_REPORT_REEXEC"] = "1"
            os.execv(DEBIAN_PYTHON, [DEBIAN_PYTHON, os.path.abspath(__file__)] + sys.argv[1:])
        sys.stderr.write(f"flocktrack report: error: {exc}; install the Debian packages "
                         "python3-matplotlib and python3-numpy (scripts/setup.sh)\n")
        sys.exit(EXIT_NO_PLOTTING)


_import_plotting()

import numpy as np  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Line3DCollection  # noqa: E402  (registers the "3d" projection)
from matplotlib.ticker import FuncFormatter  # noqa: E402

# ---------------------------------------------------------------------------
# Figure geometry (inches at DPI). Pixel sizes are part of the contract the
# tests check: error 1000x500, snapshots 1600 x (400*rows + 50), load 1200x500.
DPI = 100
ERROR_FIGSIZE = (10.0, 5.0)
SNAP_PANEL_IN = 4.0
SNAP_TITLE_IN = 0.5
SNAP_COLUMNS = 4
LOAD_FIGSIZE = (12.0, 5.0)

LAW_ORDER = ("nocom", "single", "multi")
LAW_LABELS = {
    "nocom": "No-CoM (eq. 9)",
    "single": "Single-CoM (eq. 13)",
    "multi": "Multi-CoM (eq. 14)",
}
LAW_COLOURS = {"nocom": "tab:red", "single": "tab:blue", "multi": "tab:green"}
SNAP_COLUMN_TITLES = ("start", "connected", "at the obstacles", "end")


class InputError(Exception):
    """Bad or missing input; reported with exit code 2."""


def log(msg):
    sys.stderr.write(f"flocktrack report: {msg}\n")
    sys.stderr.flush()


# ---------------------------------------------------------------------------
# Reading inputs

def law_label(law):
    return LAW_LABELS.get(law, law)


def law_rank(law):
    return LAW_ORDER.index(law) if law in LAW_ORDER else len(LAW_ORDER)


def read_text(path):
    """The file's text; InputError if it is missing or not UTF-8."""
    if not os.path.isfile(path):
        raise InputError(f"missing file {path}")
    with open(path, "rb") as fh:
        raw = fh.read()
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}: not valid UTF-8 (byte {exc.start}: {raw[exc.start:exc.start + 1]!r})") from None


def whole_lines(path, text):
    """The lines of `text`; a last line without its newline (cut by a crash) is left out."""
    lines = text.split("\n")
    if lines[-1] != "":
        log(f"{path}: the last line is cut (a crashed run?); left out")
    return lines[:-1]


def read_numeric_csv(path, required):
    """Read a numeric CSV with a header; return {column: float array}.

    Raises InputError naming the file if it is missing, empty or not UTF-8,
    and naming the column if one of `required` is absent.
    """
    lines = whole_lines(path, read_text(path))
    if not lines or not lines[0].strip():
        raise InputError(f"{path}: empty file (no header)")
    header = [h.strip() for h in lines[0].strip().split(",")]
    missing = [c for c in required if c not in header]
    if missing:
        raise InputError(f"{path}: missing column(s) {', '.join(missing)} "
                         f"(header: {','.join(header)})")
    try:
        data = np.loadtxt(lines[1:], delimiter=",", ndmin=2, dtype=float)
    except ValueError as exc:
        raise InputError(f"{path}: unreadable number: {exc}") from exc
    if data.shape[0] == 0:
        raise InputError(f"{path}: no data rows")
    if data.shape[1] != len(header):
        raise InputError(f"{path}: {data.shape[1]} values per row but {len(header)} columns in header")
    return {name: data[:, i] for i, name in enumerate(header)}


def check_summary(summary, path):
    if not isinstance(summary, dict):
        raise InputError(f"{path}: expected a JSON object")
    for key in ("scenario", "law", "interaction_range"):
        if key not in summary:
            raise InputError(f"{path}: missing key \"{key}\"")
    return summary


def read_summary(path):
    try:
        summary = json.loads(read_text(path))
    except json.JSONDecodeError as exc:
        raise InputError(f"{path}: not valid JSON: {exc}") from exc
    return check_summary(summary, path)


def summary_from_record(run_dir):
    """The summary of a folder without summary.json (a crashed run), from its
    record.pb through `flocktrack record --json`; InputError if it cannot be had."""
    summary_path = os.path.join(run_dir, "summary.json")
    record = os.path.join(run_dir, "record.pb")
    flocktrack = os.environ.get("FLOCKTRACK_BIN")
    if not os.path.isfile(record):
        raise InputError(f"missing file {summary_path} (and no record.pb to read the run from)")
    if not flocktrack:
        raise InputError(f"missing file {summary_path} (`flocktrack report` would read the run from record.pb)")
    try:
        done = subprocess.run([flocktrack, "record", "--json", record], capture_output=True, timeout=300)
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise InputError(f"missing file {summary_path}, and `flocktrack record` failed: {exc}") from None
    if done.returncode not in (0, 1):  # 1: truncated, as a crashed run's record is
        err = done.stderr.decode("utf-8", "replace").strip()
        raise InputError(f"missing file {summary_path}, and {record} is not readable: {err}")
    try:
        summary = json.loads(done.stdout.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InputError(f"{record}: unreadable summary from `flocktrack record`: {exc}") from None
    log(f"{run_dir}: no summary.json (a crashed run?): the run is read from record.pb")
    return check_summary(summary, record)


def axis_names(prefix, dims):
    return [f"{prefix}{a}" for a in "xyz"[:dims]]


def metrics_columns(dims):
    return (["t"] + axis_names("com_", dims) + axis_names("target_", dims)
            + ["err", "min_pair_dist", "components", "min_obstacle_clearance"])


def snapshot_columns(dims):
    return ["step", "t", "id"] + axis_names("q", dims) + axis_names("p", dims)


def where_it_stops(summary, metrics):
    """'' for a completed run, else a sentence saying why and where it stops."""
    if summary.get("completed", True) is True:
        return ""
    reason = summary.get("reason") or "no reason recorded"
    t_last = float(metrics["t"][-1])
    dt = summary.get("dt")
    step = f"step {round(t_last / dt)}" if isinstance(dt, (int, float)) and dt > 0 else f"row {len(metrics['t'])}"
    return f"incomplete run (completed: false): {reason}; metrics.csv stops at t = {t_last:g} s ({step})"


def load_run(run_dir):
    """Load one run folder into a dict: dir, name, summary, dims, metrics, snapshots, stops."""
    if not os.path.isdir(run_dir):
        raise InputError(f"not a directory: {run_dir}")
    summary_path = os.path.join(run_dir, "summary.json")
    summary = read_summary(summary_path) if os.path.exists(summary_path) else summary_from_record(run_dir)
    dims = summary.get("dimensions", 2)
    dims = int(dims) if isinstance(dims, (int, float)) and dims in (2, 3) else dims
    if dims not in (2, 3):
        raise InputError(f"{run_dir}/summary.json: dimensions must be 2 or 3, got {dims!r}")
    metrics = read_numeric_csv(os.path.join(run_dir, "metrics.csv"), metrics_columns(dims))
    snapshots = read_numeric_csv(os.path.join(run_dir, "snapshots.csv"), snapshot_columns(dims))
    stops = where_it_stops(summary, metrics)
    if stops:
        log(f"{run_dir}: {stops}")
    return {
        "dir": run_dir,
        "name": os.path.basename(os.path.normpath(run_dir)),
        "summary": summary,
        "scenario": str(summary["scenario"]),
        "law": str(summary["law"]),
        "dims": dims,
        "metrics": metrics,
        "snapshots": snapshots,
        "stops": stops,
    }


def file_stem(scenario):
    """Scenario name made safe for a file name (error_<stem>.png)."""
    stem = re.sub(r"[^A-Za-z0-9_.-]+", "_", scenario).strip("._")
    return stem or "scenario"


def group_by_scenario(runs):
    """{scenario: [runs sorted by law order]} in first-seen scenario order."""
    groups = {}
    for run in runs:
        groups.setdefault(run["scenario"], []).append(run)
    for lst in groups.values():
        lst.sort(key=lambda r: (law_rank(r["law"]), r["name"]))
    return groups


def run_labels(runs):
    """Legend labels: the law's label, plus the folder name when a law repeats."""
    counts = {}
    for r in runs:
        counts[r["law"]] = counts.get(r["law"], 0) + 1
    return [law_label(r["law"]) + (f" [{r['name']}]" if counts[r["law"]] > 1 else "")
            for r in runs]


def describe_values(runs, key):
    vals = sorted({str(r["summary"].get(key, "?")) for r in runs})
    return "/".join(vals)


# ---------------------------------------------------------------------------
# (a) error vs time

def plot_error(scenario, runs, out_path, logy=False):
    fig, ax = plt.subplots(figsize=ERROR_FIGSIZE, dpi=DPI)
    for run, label in zip(runs, run_labels(runs)):
        m = run["metrics"]
        ax.plot(m["t"], m["err"], lw=1.4, label=label,
                color=LAW_COLOURS.get(run["law"]) if label == law_label(run["law"]) else None)
    if logy:
        ax.set_yscale("log")
    else:
        ax.set_ylim(bottom=0.0)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(r"$\Vert\bar{q} - q_{mt}\Vert$ [m]")
    ax.set_title(f"CoM-to-target error, scenario {scenario} "
                 f"(n = {describe_values(runs, 'agents')}, seed {describe_values(runs, 'seed')})")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out_path, dpi=DPI)
    plt.close(fig)


# ---------------------------------------------------------------------------
# (b) snapshots

def snapshot_steps(snapshots):
    """Sorted unique steps and the time of each."""
    steps, first = np.unique(snapshots["step"], return_index=True)
    return steps, snapshots["t"][first]


def nearest_index(values, x):
    return int(np.argmin(np.abs(np.asarray(values) - x)))


def components_at(metrics, t):
    return metrics["components"][nearest_index(metrics["t"], t)]


def pick_connected(times, metrics):
    """Index of the first snapshot after the start with one component; else the
    earliest snapshot with the fewest components."""
    comps = np.array([components_at(metrics, t) for t in times])
    later = np.arange(1, len(times)) if len(times) > 1 else np.arange(len(times))
    hits = [i for i in later if comps[i] == 1]
    if hits:
        return int(hits[0]), True
    best = int(later[np.argmin(comps[later])])
    return best, False


def pick_snapshot_indices(run):
    """Indices into the snapshot step list for start, connected, obstacles, end."""
    steps, times = snapshot_steps(run["snapshots"])
    last = len(steps) - 1
    connected, _ = pick_connected(times, run["metrics"])
    gap_time = run["summary"].get("gap_time")
    obstacles = obstacle_list(run["summary"])
    if gap_time is not None and math.isfinite(float(gap_time)):
        obstacle = nearest_index(times, float(gap_time))
    elif obstacles:  # no gap count (3-D): when the CoM passes closest to the obstacles' centroid
        m = run["metrics"]
        centroid = np.mean([(cx, cy) for cx, cy, _ in obstacles], axis=0)
        dist = np.hypot(m["com_x"] - centroid[0], m["com_y"] - centroid[1])
        obstacle = nearest_index(times, m["t"][int(np.argmin(dist))])
    else:
        obstacle = last // 2
    return steps, times, [0, connected, obstacle, last]


def agents_at(snapshots, step, dims):
    sel = snapshots["step"] == step
    return np.column_stack([snapshots[c][sel] for c in axis_names("q", dims)])


def neighbour_segments(q, r, dims=2):
    """Segments between agent pairs with distance <= r (in 2-D, or the x-y projection
    of 3-D positions when dims is 2; whole 3-D segments when dims is 3)."""
    diff = q[:, None, :] - q[None, :, :]
    dist = np.sqrt((diff ** 2).sum(axis=2))
    i, j = np.nonzero(np.triu(dist <= r, k=1))
    return np.stack([q[i, :dims], q[j, :dims]], axis=1)


def obstacle_list(summary):
    out = []
    for ob in summary.get("obstacles") or []:
        try:
            out.append((float(ob["centre"][0]), float(ob["centre"][1]), float(ob["radius"])))
        except (KeyError, IndexError, TypeError, ValueError):
            raise InputError(f"summary.json: bad obstacle entry {ob!r} "
                             "(want {\"centre\": [x, y], \"radius\": r})")
    return out


def sphere_list(summary):
    """Obstacles of a 3-D run as (centre [x, y, z], radius)."""
    out = []
    for ob in summary.get("obstacles") or []:
        try:
            centre, radius = [float(c) for c in ob["centre"]], float(ob["radius"])
        except (KeyError, IndexError, TypeError, ValueError):
            centre = None
        if centre is None or len(centre) != 3:
            raise InputError(f"summary.json: bad obstacle entry {ob!r} in a 3-D run "
                             "(want {\"centre\": [x, y, z], \"radius\": r})")
        out.append((np.array(centre), radius))
    return out


def scenario_extent(runs):
    """Common x/y limits for every panel of a scenario: agents, target path, obstacles."""
    xs, ys = [], []
    for run in runs:
        s, m = run["snapshots"], run["metrics"]
        xs += [np.nanmin(s["qx"]), np.nanmax(s["qx"]), np.nanmin(m["target_x"]), np.nanmax(m["target_x"])]
        ys += [np.nanmin(s["qy"]), np.nanmax(s["qy"]), np.nanmin(m["target_y"]), np.nanmax(m["target_y"])]
        for cx, cy, rad in obstacle_list(run["summary"]):
            xs += [cx - rad, cx + rad]
            ys += [cy - rad, cy + rad]
    x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
    pad = 0.05 * max(x1 - x0, y1 - y0, 1.0)
    return (x0 - pad, x1 + pad), (y0 - pad, y1 + pad)


def draw_panel(ax, run, step, t, extent):
    dims, summary, metrics = run["dims"], run["summary"], run["metrics"]
    q = agents_at(run["snapshots"], step, dims)
    for cx, cy, rad in obstacle_list(summary):
        ax.add_patch(Circle((cx, cy), rad, color="0.55", alpha=0.8, zorder=1))
    ax.plot(metrics["target_x"], metrics["target_y"], ls="--", lw=0.8, color="0.3", zorder=2)
    segs = neighbour_segments(q, float(summary["interaction_range"]))
    if len(segs):
        ax.add_collection(LineCollection(segs, colors="tab:blue", linewidths=0.4, alpha=0.6, zorder=3))
    ax.plot(q[:, 0], q[:, 1], ".", ms=3, color="k", zorder=4)
    k = nearest_index(metrics["t"], t)
    ax.plot(metrics["target_x"][k], metrics["target_y"][k], marker="*", ms=11,
            color="tab:red", mec="k", mew=0.5, ls="none", zorder=5)
    ax.plot(metrics["com_x"][k], metrics["com_y"][k], marker="+", ms=9, mew=1.5,
            color="tab:orange", ls="none", zorder=5)
    ax.set_xlim(*extent[0])
    ax.set_ylim(*extent[1])
    ax.set_aspect("equal", adjustable="box")
    ax.tick_params(labelsize=7)
    ax.set_xlabel("x [m]", fontsize=8)
    ax.set_ylabel("y [m]", fontsize=8)


# 3-D panels. The scenario's whole extent (hundreds of metres in x and y, 90 in
# z) would flatten the flock to a smear, so each 3-D panel is a cube around
# the flock at that instant, with equal scales on the three axes; obstacles,
# target path, target and CoM are drawn where they fall inside it.

SPHERE_MESH = 24  # points per great circle of a drawn sphere


def flock_cube(q, r):
    """(lo, hi) corners of a cube around the agents q, at least 2r wide, padded 5 %."""
    lo, hi = q.min(axis=0), q.max(axis=0)
    centre = 0.5 * (lo + hi)
    half = 0.5 * max(float((hi - lo).max()), 2.0 * r) * 1.05
    return centre - half, centre + half


def inside(points, lo, hi):
    return np.all((points >= lo) & (points <= hi), axis=-1)


def masked_to_cube(points, lo, hi):
    """Points outside the cube set to NaN, so lines and surfaces stop at its faces."""
    out = np.array(points, dtype=float, copy=True)
    out[~inside(out, lo, hi)] = np.nan
    return out


def draw_panel_3d(ax, run, step, t):
    summary, metrics = run["summary"], run["metrics"]
    r = float(summary["interaction_range"])
    q = agents_at(run["snapshots"], step, 3)
    lo, hi = flock_cube(q, r)
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, SPHERE_MESH), np.linspace(0, np.pi, SPHERE_MESH // 2))
    unit = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)], axis=-1)
    for centre, radius in sphere_list(summary):
        surface = masked_to_cube(centre + radius * unit, lo, hi)
        if np.isfinite(surface).any():
            ax.plot_wireframe(surface[..., 0], surface[..., 1], surface[..., 2],
                              color="0.55", linewidth=0.4, alpha=0.8)
    path = masked_to_cube(np.column_stack([metrics["target_x"], metrics["target_y"], metrics["target_z"]]), lo, hi)
    ax.plot(path[:, 0], path[:, 1], path[:, 2], ls="--", lw=0.8, color="0.3")
    segs = neighbour_segments(q, r, dims=3)
    if len(segs):
        ax.add_collection3d(Line3DCollection(segs, colors="tab:blue", linewidths=0.4, alpha=0.6))
    ax.scatter(q[:, 0], q[:, 1], q[:, 2], s=4, color="k", depthshade=False)
    k = nearest_index(metrics["t"], t)
    for (x, y, z), style in (((metrics["target_x"][k], metrics["target_y"][k], metrics["target_z"][k]),
                              dict(marker="*", ms=11, color="tab:red", mec="k", mew=0.5)),
                             ((metrics["com_x"][k], metrics["com_y"][k], metrics["com_z"][k]),
                              dict(marker="+", ms=9, mew=1.5, color="tab:orange"))):
        if inside(np.array([x, y, z]), lo, hi):
            ax.plot([x], [y], [z], ls="none", **style)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect((1, 1, 1))
    ax.tick_params(labelsize=6, pad=0)
    for set_label, name in ((ax.set_xlabel, "x"), (ax.set_ylabel, "y"), (ax.set_zlabel, "z")):
        set_label(f"{name} [m]", fontsize=7, labelpad=-4)


def snapshot_figure(scenario, runs):
    """The snapshot figure (one row per run); 3-D runs' panels are 3-D axes."""
    rows = len(runs)
    height = SNAP_PANEL_IN * rows + SNAP_TITLE_IN
    fig = plt.figure(figsize=(SNAP_PANEL_IN * SNAP_COLUMNS, height), dpi=DPI)
    extent = scenario_extent(runs)
    for row, (run, label) in enumerate(zip(runs, run_labels(runs))):
        steps, times, picks = pick_snapshot_indices(run)
        for col, idx in enumerate(picks):
            three_d = run["dims"] == 3
            ax = fig.add_subplot(rows, SNAP_COLUMNS, row * SNAP_COLUMNS + col + 1,
                                 projection="3d" if three_d else None)
            if three_d:
                draw_panel_3d(ax, run, steps[idx], times[idx])
            else:
                draw_panel(ax, run, steps[idx], times[idx], extent)
            ax.set_title(f"{label}: {SNAP_COLUMN_TITLES[col]}, t = {times[idx]:.2f} s", fontsize=9)
    if any(r["dims"] == 3 for r in runs):
        what = ("3-D, each panel a cube around the flock: agents (dots), alpha-links, obstacle spheres, "
                "target path (dashed), target (star) and CoM (+) where inside")
    else:
        what = "agents (dots), alpha-links, obstacles, target path (dashed), target (star), CoM (+)"
    fig.suptitle(f"Snapshots, scenario {scenario}: {what}", fontsize=11)
    fig.tight_layout(rect=(0, 0, 1, 1 - SNAP_TITLE_IN / height))
    return fig


def plot_snapshots(scenario, runs, out_path):
    fig = snapshot_figure(scenario, runs)
    fig.savefig(out_path, dpi=DPI)
    plt.close(fig)


# ---------------------------------------------------------------------------
# (c) load

LOAD_COLUMNS = ("n", "law", "dds", "steps", "state_rx_per_agent_step_mean",
                "state_rx_per_agent_step_p95", "true_neighbours_per_agent_step",
                "bytes_rx_per_agent_step", "wire_bytes_per_agent_step",
                "discovery_events", "wall_s")
LOAD_NUMERIC = ("n", "state_rx_per_agent_step_mean", "state_rx_per_agent_step_p95",
                "true_neighbours_per_agent_step", "bytes_rx_per_agent_step",
                "wire_bytes_per_agent_step")


def parse_float(text, path, lineno, column):
    text = (text or "").strip()
    if text == "" or text.lower() == "nan":
        return float("nan")
    try:
        return float(text)
    except ValueError:
        raise InputError(f"{path}:{lineno}: column {column}: not a number: {text!r}")


def read_load_csv(path):
    if not os.path.isfile(path):
        raise InputError(f"missing file {path}")
    with open(path, newline="") as fh:
        reader = csv.DictReader(fh)
        header = [h.strip() for h in (reader.fieldnames or [])]
        missing = [c for c in LOAD_COLUMNS if c not in header]
        if missing:
            raise InputError(f"{path}: missing column(s) {', '.join(missing)}")
        rows = []
        for lineno, raw in enumerate(reader, start=2):
            raw = {k.strip(): v for k, v in raw.items() if k is not None}
            row = {"law": raw["law"].strip(), "dds": raw["dds"].strip()}
            for c in LOAD_NUMERIC:
                row[c] = parse_float(raw[c], path, lineno, c)
            rows.append(row)
    if not rows:
        raise InputError(f"{path}: no data rows")
    return rows


def load_series(rows):
    """{(law, dds): rows sorted by n}, ordered by law then dds."""
    series = {}
    for row in rows:
        series.setdefault((row["law"], row["dds"]), []).append(row)
    for lst in series.values():
        lst.sort(key=lambda r: r["n"])
    return dict(sorted(series.items(), key=lambda kv: (law_rank(kv[0][0]), kv[0])))


def column(rows, name):
    return np.array([r[name] for r in rows], dtype=float)


DDS_STYLES = (("o", "-"), ("s", "--"), ("^", "-."), ("D", ":"))


def plain_log_ticks(axis):
    """Log axis with plain numbers (10, 20, 50) instead of 2x10^1."""
    fmt = FuncFormatter(lambda v, _pos: f"{v:g}")
    axis.set_major_formatter(fmt)
    axis.set_minor_formatter(fmt)


def set_log_if_positive(ax, xs, ys):
    """Log axes where every value is positive (NaNs ignored), linear otherwise."""
    xs = np.asarray(xs, dtype=float)
    ys = np.asarray(ys, dtype=float)
    xs, ys = xs[np.isfinite(xs)], ys[np.isfinite(ys)]
    if len(xs) and np.all(xs > 0) and xs.max() > xs.min():
        ax.set_xscale("log")
        if xs.max() / xs.min() < 100:
            plain_log_ticks(ax.xaxis)
    if len(ys) and np.all(ys > 0) and ys.max() > ys.min():
        ax.set_yscale("log")
        if ys.max() / ys.min() < 100:
            plain_log_ticks(ax.yaxis)


def true_neighbour_reference(rows):
    """(n values, mean true neighbour count per agent per step at each n)."""
    ns = np.array(sorted({r["n"] for r in rows}))
    means = []
    for v in ns:
        vals = np.array([r["true_neighbours_per_agent_step"] for r in rows if r["n"] == v])
        vals = vals[np.isfinite(vals)]
        means.append(vals.mean() if len(vals) else np.nan)
    return ns, np.array(means)


def plot_load(rows, out_path):
    """Left: NeighbourState samples received per agent per step (mean, p95 as upper bar)
    with the true neighbour count; right: payload and wire bytes per agent per step.
    Colour = law, marker/line style = DDS vendor."""
    series = load_series(rows)
    vendors = sorted({r["dds"] for r in rows})
    several_dds = len(vendors) > 1
    fig, (ax_rx, ax_b) = plt.subplots(1, 2, figsize=LOAD_FIGSIZE, dpi=DPI)
    all_n, all_rx, all_b = [], [], []
    for (law, dds), lst in series.items():
        label = law_label(law) + (f", {dds}" if several_dds else "")
        marker, ls = DDS_STYLES[vendors.index(dds) % len(DDS_STYLES)]
        colour = LAW_COLOURS.get(law)
        n = column(lst, "n")
        rx = column(lst, "state_rx_per_agent_step_mean")
        p95 = column(lst, "state_rx_per_agent_step_p95")
        upper = np.where(np.isfinite(p95), np.maximum(p95 - rx, 0.0), 0.0)
        line = ax_rx.errorbar(n, rx, yerr=[np.zeros_like(upper), upper], marker=marker, ls=ls,
                              color=colour, capsize=3, label=label)
        colour = line[0].get_color()
        b = column(lst, "bytes_rx_per_agent_step")
        wire = column(lst, "wire_bytes_per_agent_step")
        ax_b.plot(n, b, marker=marker, ls=ls, color=colour, label=label + " (payload)")
        if np.any(np.isfinite(wire)):
            ax_b.plot(n, wire, marker=marker, ls=ls, color=colour, mfc="none", lw=0.8,
                      label=label + " (wire)")
        all_n += list(n)
        all_rx += list(rx) + list(p95)
        all_b += list(b) + list(wire)
    ns, true_nb = true_neighbour_reference(rows)
    ax_rx.plot(ns, true_nb, "k--", lw=1.5, label="true neighbours (reference)")
    all_rx += list(true_nb)
    set_log_if_positive(ax_rx, all_n, all_rx)
    set_log_if_positive(ax_b, all_n, all_b)
    ax_rx.set_xlabel("n (agents)")
    ax_rx.set_ylabel("NeighbourState samples received / agent / step")
    ax_rx.set_title("Received state samples (mean, bar to p95)")
    ax_b.set_xlabel("n (agents)")
    ax_b.set_ylabel("bytes received / agent / step")
    ax_b.set_title("Bytes per agent per step (filled: payload, open: wire)")
    for ax in (ax_rx, ax_b):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out_path, dpi=DPI)
    plt.close(fig)


# ---------------------------------------------------------------------------
# report.md

SUMMARY_TABLE_KEYS = ("err_mean_last30", "err_max_last30", "gap_count", "min_pair_dist",
                      "min_pair_dist_after_1s", "components_final")


def format_value(v):
    if v is None:
        return "–"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def write_report_md(out_dir, figures, runs, load_path):
    lines = ["# flocktrack report", "", "## Figures", ""]
    for fname, what in figures:
        lines.append(f"- [{fname}]({fname}): {what}")
    lines += ["", "## Runs", "",
              "| run | scenario | law | n | seed | " + " | ".join(SUMMARY_TABLE_KEYS) + " |",
              "|---" * (5 + len(SUMMARY_TABLE_KEYS)) + "|"]
    for run in runs:
        s = run["summary"]
        cells = [run["name"], run["scenario"], law_label(run["law"]),
                 format_value(s.get("agents")), format_value(s.get("seed"))]
        cells += [format_value(s.get(k)) for k in SUMMARY_TABLE_KEYS]
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", "Run folders:", ""] + [f"- `{r['name']}`: {os.path.abspath(r['dir'])}"
                                         + (f" — **{r['stops']}**" if r["stops"] else "") for r in runs]
    if load_path:
        lines += ["", f"Load data: {os.path.abspath(load_path)}"]
    path = os.path.join(out_dir, "report.md")
    with open(path, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    return path


# ---------------------------------------------------------------------------
# CLI

def parse_args(argv):
    p = argparse.ArgumentParser(
        prog="flocktrack report",
        description="Plot CoM-to-target error (Fig. 3), snapshots (Fig. 4) and message load "
                    "from flocktrack run folders.",
        epilog="Each DIR holds metrics.csv, summary.json and snapshots.csv. "
               "Exit codes: 0 ok, 1 cannot write OUTDIR, 2 bad input, 3 matplotlib/numpy missing.")
    p.add_argument("dirs", nargs="*", metavar="DIR", help="run output folder(s)")
    p.add_argument("--out", default="report", metavar="OUTDIR",
                   help="output folder (default: ./report)")
    p.add_argument("--load", metavar="CSV", help="load benchmark CSV; adds load.png")
    p.add_argument("--logy", action="store_true", help="log-scale y axis on the error figures")
    args = p.parse_args(argv)
    if not args.dirs and not args.load:
        p.error("give at least one run DIR or --load CSV")
    return args


def make_report(args):
    runs = []
    for d in args.dirs:
        log(f"reading {d}")
        runs.append(load_run(d))
    load_rows = read_load_csv(args.load) if args.load else None
    os.makedirs(args.out, exist_ok=True)
    figures = []
    for scenario, group in group_by_scenario(runs).items():
        name = f"error_{file_stem(scenario)}.png"
        log(f"writing {os.path.join(args.out, name)} ({len(group)} run(s))")
        plot_error(scenario, group, os.path.join(args.out, name), logy=args.logy)
        figures.append((name, f"CoM-to-target error vs time, scenario {scenario}"))
        name = f"snapshots_{file_stem(scenario)}.png"
        log(f"writing {os.path.join(args.out, name)}")
        plot_snapshots(scenario, group, os.path.join(args.out, name))
        figures.append((name, f"snapshots (start, connected, at the obstacles, end), scenario {scenario}"))
    if load_rows is not None:
        log(f"writing {os.path.join(args.out, 'load.png')} ({len(load_rows)} row(s))")
        plot_load(load_rows, os.path.join(args.out, "load.png"))
        figures.append(("load.png", "received NeighbourState samples and bytes per agent per step vs n"))
    md = write_report_md(args.out, figures, runs, args.load)
    log(f"wrote {md}")


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        make_report(args)
    except InputError as exc:
        log(f"error: {exc}")
        return EXIT_BAD_INPUT
    except OSError as exc:
        log(f"error: cannot write output: {exc}")
        return EXIT_WRITE_FAILED
    except Exception as exc:  # noqa: BLE001 -- an input no check foresaw: a clear message, no traceback
        log(f"error: cannot report on this input ({type(exc).__name__}: {exc})")
        return EXIT_BAD_INPUT
    return 0


if __name__ == "__main__":
    sys.exit(main())
