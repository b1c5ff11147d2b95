#!/usr/bin/python3
"""`reefsph check`'s estimate of a run's steps and wall time against the run.

For each run of a fixed set (the built-in scenes and the reef tank at the
paper's resolution and half of it, each scheme's integrator and precision;
a few minutes each on two cores), ask `check` for its [estimate], make the
run, and compare: the steps (settling included) and the wall time of the
steps (the settling's and the run proper's, run.json's settle.wall_seconds
and timing.wall_seconds; the set-up is not in the estimate and is reported
apart). The estimate is as good as the calibration it reads: calibrate on
the same machine first, quiet, and run this on the same quiet machine.

Usage (from the project root):
  /usr/bin/python3 perf/check_estimates.py [--bin reefsph] [--threads 2]
      [--calibration FILE] [--other-calibration FILE] [--work DIR]
      [--out CSV] [--only LABEL...]
Prints one CSV row per run (and writes them to --out):
  label,threads,particles,steps_estimated,steps,wall_estimated_s,wall_s,
  wall_ratio,other_wall_ratio,setup_s,calibration
other_wall_ratio: the same estimate from --other-calibration (for example
one of a single size, as calibrations were before 2026-12-25), else empty.
"""
import argparse
import csv
import json
import os
import shutil
import subprocess
import sys
import tomllib

# (label, scene, [KEY=VALUE, ...]): short stretches of production settings.
RUNS = [
    ("dam break", "dam-break", []),
    ("standing wave", "perf/scenes/standing-wave.toml", []),
    ("wave flume, 2 s", "wave-flume", ["time.end=2"]),
    ("reef tank dp=5 mm delta-plus", "reef-tank", ["particles.dp=0.005", "settle.time=0.3", "time.end=0.7"]),
    ("reef tank dp=5 mm delta-plus double", "reef-tank",
     ["particles.dp=0.005", "settle.time=0.3", "time.end=0.7", "scheme.pair_precision=double"]),
    ("reef tank dp=5 mm improved", "reef-tank",
     ["particles.dp=0.005", "settle.time=0.2", "time.end=0.3", "scheme.name=improved"]),
    ("reef tank dp=2.5 mm delta-plus", "reef-tank", ["particles.dp=0.0025", "settle.time=0.05", "time.end=0.1"]),
    ("reef tank dp=2.5 mm conventional", "reef-tank",
     ["particles.dp=0.0025", "settle.time=0.03", "time.end=0.05", "scheme.name=conventional"]),
]

COLUMNS = ["label", "threads", "particles", "steps_estimated", "steps", "wall_estimated_s", "wall_s", "wall_ratio",
           "other_wall_ratio", "setup_s", "calibration"]


def estimate(binary, scene, args, calibration, label):
    """check's [estimate] table for the run, with `calibration` (None: check's own search)."""
    env = dict(os.environ)
    if calibration:
        env["REEFSPH_CALIBRATION"] = os.path.abspath(calibration)
    chk = subprocess.run([binary, "check", scene] + args, env=env, capture_output=True, text=True)
    if chk.returncode != 0:
        sys.exit(f"{label}: check failed (exit {chk.returncode}): {chk.stderr.strip()}")
    est = tomllib.loads(chk.stdout)["estimate"]
    if "wall_seconds" not in est:
        sys.exit(f"{label}: check gave no wall-time estimate (no calibration for this scheme?):\n{chk.stderr}")
    return est


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bin", default="build/release/apps/reefsph")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--calibration", help="calibration file (default: check's own search)")
    ap.add_argument("--other-calibration", help="a second calibration whose estimate is reported beside")
    ap.add_argument("--work", default="perf/check-estimates-runs")
    ap.add_argument("--out", help="CSV to write")
    ap.add_argument("--only", nargs="*", help="labels of the runs to make (default: all)")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    rows = []
    w = csv.DictWriter(sys.stdout, fieldnames=COLUMNS)
    w.writeheader()
    for label, scene, sets in RUNS:
        if a.only and label not in a.only:
            continue
        args = [f"--threads={a.threads}"]
        for kv in sets + ["output.snapshot_interval=0"]:
            args += ["--set", kv]
        est = estimate(a.bin, scene, args, a.calibration, label)
        other = estimate(a.bin, scene, args, a.other_calibration, label) if a.other_calibration else None
        out = os.path.join(a.work, label.replace(" ", "_").replace("=", ""))
        shutil.rmtree(out, ignore_errors=True)
        run = subprocess.run([a.bin, "run", scene, "--quiet", "--out", out] + args)
        if run.returncode != 0:
            sys.exit(f"{label}: the run failed (exit {run.returncode})")
        with open(os.path.join(out, "run.json")) as f:
            meta = json.load(f)
        t, s = meta["timing"], meta.get("settle", {})
        wall = float(t["wall_seconds"]) + float(s.get("wall_seconds", 0.0))
        steps = int(t["steps"]) + int(s.get("steps", 0))
        row = {
            "label": label,
            "threads": a.threads,
            "particles": meta["derived"]["particles"],
            "steps_estimated": est["steps"],
            "steps": steps,
            "wall_estimated_s": round(float(est["wall_seconds"]), 1),
            "wall_s": round(wall, 1),
            "wall_ratio": round(float(est["wall_seconds"]) / wall, 3),
            "other_wall_ratio": round(float(other["wall_seconds"]) / wall, 3) if other else "",
            "setup_s": round(float(t.get("setup_seconds", 0.0)), 2),
            "calibration": est.get("calibration", ""),
        }
        rows.append(row)
        w.writerow(row)
        sys.stdout.flush()
    if a.out:
        with open(a.out, "w", newline="") as f:
            cw = csv.DictWriter(f, fieldnames=COLUMNS)
            cw.writeheader()
            cw.writerows(rows)


if __name__ == "__main__":
    main()
