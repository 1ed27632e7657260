#!/usr/bin/python3
"""Tests of tools/report/flocktrack_report.py on tiny synthetic run folders.

Run directly (`python3 tests/tools/test_report.py`) or via
`python3 -m unittest` from tests/tools. The script under test is taken from
$FLOCKTRACK_REPORT_SCRIPT, else from the source tree next to this file; it is
run with the same interpreter as this test.
"""

import json
import math
import os
import struct
import subprocess
import sys
import tempfile
import importlib.util
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.environ.get(
    "FLOCKTRACK_REPORT_SCRIPT",
    os.path.join(HERE, "..", "..", "tools", "report", "flocktrack_report.py"))

AGENTS = 5
STEPS = 20
SNAPSHOT_EVERY = 5
DT = 0.01
OBSTACLES = [{"centre": [4.0, 6.0], "radius": 1.0}, {"centre": [4.0, 1.0], "radius": 1.0}]

# Pixel sizes the report promises (figsize * dpi in the script).
ERROR_PNG = (1000, 500)
LOAD_PNG = (1200, 500)


def snapshots_png(rows):
    return (1600, 400 * rows + 50)


def png_size(path):
    """(width, height) from the PNG signature + IHDR chunk."""
    with open(path, "rb") as fh:
        head = fh.read(24)
    if len(head) < 24 or head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        raise AssertionError(f"{path} is not a PNG")
    return struct.unpack(">II", head[16:24])


def target_at(t):
    return 1.0 + 10.0 * t, 3.5 + math.sin(t)


def agent_at(i, step, law):
    """Agents spread apart at first (several components), then gather behind the target."""
    t = step * DT
    spread = 6.0 if step < 8 else 1.5
    tx, ty = target_at(t)
    lag = 0.5 if law == "multi" else 1.0
    return tx - lag + 0.3 * i, ty + spread * (i - 2) / 2.0


def write_run(folder, law, gap_time, dims=2, scenario="synthetic"):
    """A run folder like `flocktrack sim` writes; in 3-D every z is 0.5 (com_z, target_z, qz,
    the obstacles' centres)."""
    os.makedirs(folder)
    z = ",0.5" if dims == 3 else ""
    with open(os.path.join(folder, "metrics.csv"), "w") as fh:
        fh.write("t,com_x,com_y" + (",com_z" if dims == 3 else "") + ",target_x,target_y"
                 + (",target_z" if dims == 3 else "")
                 + ",err,min_pair_dist,components,min_obstacle_clearance\n")
        for step in range(STEPS + 1):
            t = step * DT
            q = [agent_at(i, step, law) for i in range(AGENTS)]
            cx = sum(p[0] for p in q) / AGENTS
            cy = sum(p[1] for p in q) / AGENTS
            tx, ty = target_at(t)
            err = math.hypot(cx - tx, cy - ty)
            comps = AGENTS if step < 8 else 1
            fh.write(f"{t:.17g},{cx:.17g},{cy:.17g}{z},{tx:.17g},{ty:.17g}{z},{err:.17g},"
                     f"0.75,{comps},nan\n")
    with open(os.path.join(folder, "snapshots.csv"), "w") as fh:
        fh.write("step,t,id,qx,qy" + (",qz" if dims == 3 else "") + ",px,py"
                 + (",pz" if dims == 3 else "") + "\n")
        for step in range(0, STEPS + 1, SNAPSHOT_EVERY):
            for i in range(AGENTS):
                x, y = agent_at(i, step, law)
                fh.write(f"{step},{step * DT:.17g},{i},{x:.17g},{y:.17g}{z},10,0"
                         + (",0" if dims == 3 else "") + "\n")
    summary = {
        "scenario": scenario, "law": law, "agents": AGENTS, "seed": 7, "dimensions": dims,
        "dt": DT, "steps": STEPS, "interaction_range": 2.0,
        "obstacles": OBSTACLES if dims == 2 else [dict(o, centre=o["centre"] + [0.5]) for o in OBSTACLES],
        "gap_time": gap_time, "err_mean_last30": 0.5, "err_max_last30": 0.9, "err_final": 0.4,
        "min_pair_dist": 0.75, "min_pair_dist_after_1s": 0.75, "components_final": 1,
        "largest_component_final": AGENTS, "gap_count": 3 if gap_time is not None else None,
        "wall_s": 0.01, "some_future_key": {"ignored": True},
    }
    with open(os.path.join(folder, "summary.json"), "w") as fh:
        json.dump(summary, fh)


def write_load(path):
    with open(path, "w") as fh:
        fh.write("n,law,dds,steps,state_rx_per_agent_step_mean,state_rx_per_agent_step_p95,"
                 "true_neighbours_per_agent_step,bytes_rx_per_agent_step,wire_bytes_per_agent_step,"
                 "discovery_events,wall_s\n")
        for law in ("nocom", "multi"):
            for dds in ("fastdds", "cyclonedds"):
                for n in (10, 20, 40):
                    wire = "" if dds == "cyclonedds" else f"{200.0 * n:g}"
                    fh.write(f"{n},{law},{dds},100,{n - 1},{n},{min(6, n - 1)},{100.0 * n:g},"
                             f"{wire},{n * n},1.5\n")


def report_module():
    """The report script imported as a module, to look inside its figures."""
    spec = importlib.util.spec_from_file_location("flocktrack_report", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def run_report(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True,
                          timeout=300)


class ReportSynthetic(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="flocktrack_report_test_")
        root = cls.tmp.name
        cls.runs = [os.path.join(root, "run_nocom"), os.path.join(root, "run_multi")]
        write_run(cls.runs[0], "nocom", gap_time=0.1)
        write_run(cls.runs[1], "multi", gap_time=None)
        cls.load = os.path.join(root, "load.csv")
        write_load(cls.load)
        cls.out = os.path.join(root, "out")
        cls.result = run_report(*cls.runs, "--out", cls.out, "--load", cls.load)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_exit_code_and_progress(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        self.assertIn("writing", self.result.stderr)

    def test_error_png(self):
        self.assertEqual(png_size(os.path.join(self.out, "error_synthetic.png")), ERROR_PNG)

    def test_snapshots_png(self):
        self.assertEqual(png_size(os.path.join(self.out, "snapshots_synthetic.png")), snapshots_png(2))

    def test_load_png(self):
        self.assertEqual(png_size(os.path.join(self.out, "load.png")), LOAD_PNG)

    def test_report_md(self):
        with open(os.path.join(self.out, "report.md")) as fh:
            md = fh.read()
        for needle in ("error_synthetic.png", "snapshots_synthetic.png", "load.png",
                       "No-CoM (eq. 9)", "Multi-CoM (eq. 14)", "err_mean_last30", "gap_count"):
            self.assertIn(needle, md)

    def test_help(self):
        r = run_report("--help")
        self.assertEqual(r.returncode, 0)
        self.assertIn("--load", r.stdout)

    def test_missing_summary_json(self):
        bad = os.path.join(self.tmp.name, "bad_run")
        write_run(bad, "single", gap_time=None)
        os.remove(os.path.join(bad, "summary.json"))
        r = run_report(bad, "--out", os.path.join(self.tmp.name, "out_bad"))
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("summary.json", r.stderr)

    def test_three_d_single_run(self):
        run3 = os.path.join(self.tmp.name, "run3d")
        write_run(run3, "single", gap_time=0.15, dims=3, scenario="sine3d")
        out = os.path.join(self.tmp.name, "out3d")
        r = run_report(run3, "--out", out, "--logy")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(png_size(os.path.join(out, "error_sine3d.png")), ERROR_PNG)
        self.assertEqual(png_size(os.path.join(out, "snapshots_sine3d.png")), snapshots_png(1))
        self.assertFalse(os.path.exists(os.path.join(out, "load.png")))

    def test_three_d_snapshots_are_drawn_on_3d_axes(self):
        report = report_module()
        run3 = os.path.join(self.tmp.name, "run3d_axes")
        write_run(run3, "multi", gap_time=None, dims=3, scenario="sine3d")
        fig = report.snapshot_figure("sine3d", [report.load_run(run3)])
        self.assertEqual([ax.name for ax in fig.axes], ["3d"] * 4)
        for ax in fig.axes:  # each a cube around the flock, which is at z = 0.5
            lo, hi = ax.get_zlim()
            self.assertLess(lo, 0.5)
            self.assertGreater(hi, 0.5)
            self.assertAlmostEqual(hi - lo, ax.get_xlim()[1] - ax.get_xlim()[0])
        fig2 = report.snapshot_figure("synthetic", [report.load_run(self.runs[1])])
        self.assertEqual([ax.name for ax in fig2.axes], ["rectilinear"] * 4)

    def test_missing_load_column(self):
        path = os.path.join(self.tmp.name, "bad_load.csv")
        with open(path, "w") as fh:
            fh.write("n,law,dds,steps\n10,multi,fastdds,100\n")
        r = run_report("--load", path, "--out", os.path.join(self.tmp.name, "out_bad_load"))
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("state_rx_per_agent_step_mean", r.stderr)

    def test_missing_column(self):
        bad = os.path.join(self.tmp.name, "bad_column")
        write_run(bad, "single", gap_time=None)
        path = os.path.join(bad, "metrics.csv")
        with open(path) as fh:
            text = fh.read()
        with open(path, "w") as fh:
            fh.write(text.replace(",err,", ",error,", 1))
        r = run_report(bad, "--out", os.path.join(self.tmp.name, "out_bad_col"))
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("metrics.csv", r.stderr)
        self.assertIn("err", r.stderr)

    def test_invalid_utf8_summary_is_a_clear_exit_2(self):
        # A regression test: this gave a traceback and exit 1.
        bad = os.path.join(self.tmp.name, "bad_utf8")
        write_run(bad, "single", gap_time=None)
        path = os.path.join(bad, "summary.json")
        with open(path, "rb") as fh:
            raw = fh.read()
        with open(path, "wb") as fh:
            fh.write(raw.replace(b'"synthetic"', b'"synth\xffetic"', 1))
        r = run_report(bad, "--out", os.path.join(self.tmp.name, "out_utf8"))
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("summary.json: not valid UTF-8", r.stderr)
        self.assertNotIn("Traceback", r.stderr)

    def test_invalid_utf8_csv_is_a_clear_exit_2(self):
        bad = os.path.join(self.tmp.name, "bad_utf8_csv")
        write_run(bad, "single", gap_time=None)
        with open(os.path.join(bad, "metrics.csv"), "ab") as fh:
            fh.write(b"\xfe\n")
        r = run_report(bad, "--out", os.path.join(self.tmp.name, "out_utf8_csv"))
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("metrics.csv: not valid UTF-8", r.stderr)
        self.assertNotIn("Traceback", r.stderr)

    def test_an_unforeseen_bad_value_is_a_clear_exit_2(self):
        bad = os.path.join(self.tmp.name, "bad_range")
        write_run(bad, "single", gap_time=None)
        path = os.path.join(bad, "summary.json")
        with open(path) as fh:
            summary = json.load(fh)
        summary["interaction_range"] = "far"
        with open(path, "w") as fh:
            json.dump(summary, fh)
        r = run_report(bad, "--out", os.path.join(self.tmp.name, "out_range"))
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("error: cannot report on this input", r.stderr)
        self.assertNotIn("Traceback", r.stderr)

    def test_crashed_run_says_where_it_stops(self):
        # A crashed run: completed false, metrics.csv and snapshots.csv ending early in a cut line.
        crashed = os.path.join(self.tmp.name, "crashed")
        write_run(crashed, "multi", gap_time=None)
        path = os.path.join(crashed, "summary.json")
        with open(path) as fh:
            summary = json.load(fh)
        summary.update(completed=False, reason="world died", steps=12)
        with open(path, "w") as fh:
            json.dump(summary, fh)
        for name, keep in (("metrics.csv", 14), ("snapshots.csv", 1 + 3 * AGENTS)):
            p = os.path.join(crashed, name)
            with open(p) as fh:
                lines = fh.read().splitlines(keepends=True)
            with open(p, "w") as fh:
                fh.write("".join(lines[:keep]) + lines[keep][:7])  # a cut last line
        out = os.path.join(self.tmp.name, "out_crashed")
        r = run_report(crashed, "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("metrics.csv: the last line is cut", r.stderr)
        self.assertIn("incomplete run (completed: false): world died; metrics.csv stops at t = 0.12 s (step 12)",
                      r.stderr)
        with open(os.path.join(out, "report.md")) as fh:
            self.assertIn("incomplete run (completed: false): world died", fh.read())
        self.assertEqual(png_size(os.path.join(out, "error_synthetic.png")), ERROR_PNG)


if __name__ == "__main__":
    unittest.main()
