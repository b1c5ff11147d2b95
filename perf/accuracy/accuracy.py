#!/usr/bin/python3
"""Speed against accuracy: run a sweep of one problem, record one CSV row per
run (settings, particles, particle-steps, wall seconds, cores, error), and
chart cost (core-seconds per simulated second) against error, one colour per
scheme, with the Pareto front: the runs no cheaper run is more accurate than.

Usage (from the project root, with a release build):
  /usr/bin/python3 perf/accuracy/accuracy.py run PROBLEM [--sweep NAME] [--csv FILE]
        [--bin reefsph] [--work DIR] [--threads N] [--ranks N] [--chart PREFIX] [--check] [--fresh]
  /usr/bin/python3 perf/accuracy/accuracy.py add PROBLEM RUN_DIR... [--csv FILE]
  /usr/bin/python3 perf/accuracy/accuracy.py chart CSV [--out PREFIX]
  /usr/bin/python3 perf/accuracy/accuracy.py list

run: each run of the sweep goes to WORK/LABEL (default perf/accuracy/runs/),
analysed, and appended to the CSV (default
perf/accuracy/results/PROBLEM.csv) as soon as it ends; a run already in the
CSV with the same settings and binary is not made again, so a stopped sweep
continues where it stopped. add: analyse run folders made by hand. chart:
PREFIX.png and PREFIX.md (the cheapest runs within 5% and 1%, the front).
--check (what the test suite runs): exit 1 unless every run of the sweep
gave a finite error within the problem's bounds, the front is exactly the
set of runs that no other run beats on both cost and error, and the chart
was written.

Problems and their measures: perf/accuracy/problems.py.
"""
import argparse
import csv
import datetime
import json
import math
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import problems  # noqa: E402

COLUMNS = ["problem", "label", "scheme", "dp", "h_over_dp", "c0", "dt_factor", "particles", "steps",
           "particle_steps", "wall_seconds", "ranks", "threads", "cores", "simulated_seconds",
           "cost_core_s_per_s", "error", "extra", "sets", "code_version", "cpu", "date", "run"]


def cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown"


def row_of(problem, label, run, sets):
    """One CSV row from a finished run folder."""
    with open(os.path.join(run, "run.json")) as f:
        meta = json.load(f)
    p, t = meta["parameters"], meta["timing"]
    par = meta.get("parallel", {})
    ranks, threads = int(par.get("ranks", 1)), int(par.get("threads", 1))
    # A settling phase (before t = 0) is simulated time the run paid for,
    # and its wall time (kept apart in run.json) is part of the cost.
    settle = float(p.get("settle", {}).get("time", 0.0)) if "settle" in meta else 0.0
    settle_wall = float(meta["settle"].get("wall_seconds", 0.0)) if "settle" in meta else 0.0
    simulated = float(t["simulated_time"]) + settle
    error, extra = problems.PROBLEMS[problem]["error"](run)
    # The pair precision as the run resolved it (delta-plus's default is
    # single since 2026-12-25; before, every run without the key set was
    # double): problems that compare the two read it from here.
    extra["pair_precision"] = p["scheme"].get("pair_precision", "double")
    if settle > 0.0:
        extra["settle_wall_seconds"] = settle_wall
    cores = ranks * threads
    row = {
        "problem": problem,
        "label": label,
        "scheme": p["scheme"]["name"],
        "dp": p["particles"]["dp"],
        "h_over_dp": p["particles"]["h_over_dp"],
        "c0": p["fluid"]["c0"],
        "dt_factor": p["time"]["dt_factor"],
        "particles": meta["derived"]["particles"],
        "steps": t["steps"],
        "particle_steps": int(meta["derived"]["particles"]) * int(t["steps"]),
        "wall_seconds": t["wall_seconds"],
        "ranks": ranks,
        "threads": threads,
        "cores": cores,
        "simulated_seconds": simulated,
        "cost_core_s_per_s": (float(t["wall_seconds"]) + settle_wall) * cores / simulated,
        "error": error,
        "extra": json.dumps(extra, sort_keys=True),
        "sets": " ".join(sets),
        "code_version": meta.get("code_version", ""),
        "cpu": cpu_name(),
        "date": meta.get("finished", datetime.datetime.utcnow().isoformat())[:10],
        "run": os.path.abspath(run),
    }
    row.update({k: v for k, v in extra.items() if k.startswith("ratio_")})
    return row


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def append_row(path, row):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    new = not os.path.exists(path)
    cols = COLUMNS + sorted(k for k in row if k not in COLUMNS)
    if not new:
        with open(path, newline="") as f:
            cols = next(csv.reader(f))
    with open(path, "a", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols, extrasaction="ignore")
        if new:
            w.writeheader()
        w.writerow(row)


def pareto(points):
    """Indices of the front: sorted by cost, each more accurate than every cheaper one."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))
    front, best = [], math.inf
    for i in order:
        if points[i][1] < best:
            front.append(i)
            best = points[i][1]
    return front


def dominated_by_brute_force(points, i):
    c, e = points[i]
    return any((c2 <= c and e2 <= e and (c2 < c or e2 < e)) for c2, e2 in points)


def chart(rows, prefix, problem):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    post = problems.PROBLEMS[problem].get("post")
    if post:
        post(rows)
    # A convergence reference (reef-a4's finest run) has no error of its own:
    # its cost is drawn as a line and it is named under the table.
    refs = [r for r in rows if post and not math.isfinite(float(r["error"]))]
    rows = [r for r in rows if math.isfinite(float(r["error"]))]
    pts = [(float(r["cost_core_s_per_s"]), abs(float(r["error"]))) for r in rows]
    front = pareto(pts)
    fig, ax = plt.subplots(figsize=(7.5, 5))
    schemes = sorted({r["scheme"] for r in rows})
    colours = dict(zip(schemes, plt.rcParams["axes.prop_cycle"].by_key()["color"]))
    for s in schemes:
        sel = [i for i, r in enumerate(rows) if r["scheme"] == s]
        ax.plot([pts[i][0] for i in sel], [pts[i][1] for i in sel], "o", color=colours[s], label=s)
    for i, r in enumerate(rows):
        ax.annotate(r["label"].split(" ", 1)[-1], pts[i], fontsize=6, xytext=(3, 3), textcoords="offset points")
    fx, fy = [pts[i][0] for i in front], [pts[i][1] for i in front]
    ax.step(fx, fy, where="post", color="k", lw=0.8, label="Pareto front")
    for level in (5.0, 1.0):
        ax.axhline(level, color="grey", lw=0.5, ls="--")
    for r in refs:
        ax.axvline(float(r["cost_core_s_per_s"]), color="grey", lw=0.8, ls=":",
                   label=f"reference: {r['label']} (its cost)")
    ax.set_xscale("log")
    if pts and max(p[1] for p in pts) > 20 * max(min(p[1] for p in pts), 1e-3):
        ax.set_yscale("log")
    ax.set_xlabel("cost (core-seconds per simulated second)")
    ax.set_ylabel(problems.PROBLEMS[problem]["measure"])
    ax.set_title(problem)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(prefix + ".png", dpi=110)
    lines = [f"# {problem}: {problems.PROBLEMS[problem]['measure']}", "",
             "| run | particles | cost (core-s per s) | error (%) | on the front |", "|---|---|---|---|---|"]
    for i in sorted(range(len(rows)), key=lambda i: pts[i][0]):
        lines.append(f"| {rows[i]['label']} | {rows[i]['particles']} | {pts[i][0]:.4g} | {pts[i][1]:.3g} | "
                     f"{'yes' if i in front else ''} |")
    for level in (5.0, 1.0):
        ok = [i for i in range(len(rows)) if pts[i][1] <= level]
        best = min(ok, key=lambda i: pts[i][0]) if ok else None
        lines.append("")
        lines.append(f"Cheapest within {level:g}%: " +
                     (f"{rows[best]['label']} ({pts[best][0]:.4g} core-s per s, {pts[best][1]:.3g}%)"
                      if best is not None else "none of these runs"))
    for r in refs:
        lines.append("")
        lines.append(f"Reference (the error is taken against it): {r['label']}, {r['particles']} particles, "
                     f"{float(r['cost_core_s_per_s']):.4g} core-s per s, {r['code_version']}")
    with open(prefix + ".md", "w") as f:
        f.write("\n".join(lines) + "\n")
    return pts, front


def run_sweep(a):
    prob = problems.PROBLEMS[a.problem]
    if a.sweep not in prob["sweeps"]:
        sys.exit(f"accuracy.py: problem {a.problem} has no sweep {a.sweep!r} (it has: {', '.join(prob['sweeps'])})")
    csv_path = a.csv or os.path.join(problems.HERE, "results", f"{a.problem}.csv")
    work = a.work or os.path.join(problems.HERE, "runs", a.problem)
    version = subprocess.run([a.bin, "--version"], capture_output=True, text=True, check=True).stdout.strip()
    if a.fresh and os.path.exists(csv_path):
        os.remove(csv_path)
    done = {(r["sets"], r["code_version"]) for r in read_csv(csv_path)}
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMP_WAIT_POLICY="passive")
    made = []
    for label, sets in prob["sweeps"][a.sweep]:
        sets = prob["base"] + sets
        if (" ".join(sets), version) in done:
            print(f"{label}: in {csv_path} already")
            continue
        out = os.path.join(work, label.replace(" ", "_").replace("=", ""))
        shutil.rmtree(out, ignore_errors=True)
        cmd = [a.bin, "run", prob["scene"], "--quiet", "--threads", str(a.threads), "--out", out]
        for s in sets:
            cmd += ["--set", s]
        if a.ranks > 1:
            cmd = ["mpirun", "--oversubscribe", "-np", str(a.ranks)] + cmd
        print(f"{label}: {' '.join(cmd)}", flush=True)
        r = subprocess.run(cmd, env=env)
        if r.returncode != 0:
            print(f"{label}: exit code {r.returncode}; no row", file=sys.stderr)
            continue
        row = row_of(a.problem, label, out, sets)
        append_row(csv_path, row)
        made.append(row)
        print(f"{label}: error {float(row['error']):.3g}%, {float(row['cost_core_s_per_s']):.4g} core-s per s")
    rows = [r for r in read_csv(csv_path) if r["problem"] == a.problem]
    if not rows:
        # Every run of the sweep failed and the CSV held none before.
        print(f"accuracy.py: {csv_path} holds no run of {a.problem}: no chart", file=sys.stderr)
        return 1
    prefix = a.chart or os.path.splitext(csv_path)[0]
    pts, front = chart(rows, prefix, a.problem)
    if a.check:
        return check(a, prob, csv_path, pts, front, prefix)
    return 0


def check(a, prob, csv_path, pts, front, prefix):
    rows = read_csv(csv_path)
    wanted = {" ".join(prob["base"] + s) for _, s in prob["sweeps"][a.sweep]}
    have = {r["sets"]: r for r in rows}
    bad = []
    for s in wanted:
        if s not in have:
            bad.append(f"no row for run {s}")
        elif not math.isfinite(float(have[s]["error"])) or float(have[s]["cost_core_s_per_s"]) <= 0:
            bad.append(f"run {s}: error {have[s]['error']}, cost {have[s]['cost_core_s_per_s']}")
    for s in wanted & set(have):
        extra = json.loads(have[s]["extra"])
        for key, top in prob.get("bounds", {}).items():
            if not extra.get(key, math.inf) <= top:
                bad.append(f"run {s}: {key} = {extra.get(key)} is past its bound {top}")
    expect = [i for i in range(len(pts)) if not dominated_by_brute_force(pts, i)]
    if sorted(front) != sorted(expect):
        bad.append(f"front {sorted(front)} is not the non-dominated set {expect}")
    if not os.path.exists(prefix + ".png") or not os.path.exists(prefix + ".md"):
        bad.append("chart not written")
    for b in bad:
        print("check: " + b, file=sys.stderr)
    return 1 if bad else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("problem", choices=sorted(problems.PROBLEMS))
    r.add_argument("--sweep", default="full")
    r.add_argument("--csv")
    r.add_argument("--bin", default=os.path.join(problems.ROOT, "build", "release", "apps", "reefsph"))
    r.add_argument("--work")
    r.add_argument("--threads", type=int, default=1)
    r.add_argument("--ranks", type=int, default=1)
    r.add_argument("--chart", help="chart prefix (default: the CSV's path without .csv)")
    r.add_argument("--check", action="store_true")
    r.add_argument("--fresh", action="store_true", help="start a new CSV (default: continue the one there)")
    d = sub.add_parser("add")
    d.add_argument("problem", choices=sorted(problems.PROBLEMS))
    d.add_argument("runs", nargs="+")
    d.add_argument("--csv")
    c = sub.add_parser("chart")
    c.add_argument("csv")
    c.add_argument("--out")
    sub.add_parser("list")
    a = ap.parse_args()
    if a.cmd == "run":
        return run_sweep(a)
    if a.cmd == "add":
        path = a.csv or os.path.join(problems.HERE, "results", f"{a.problem}.csv")
        for run in a.runs:
            with open(os.path.join(run, "run.json")) as f:
                cmdline = json.load(f).get("command", "")
            sets = [w for w in cmdline.split() if "=" in w and not w.startswith("-")]
            append_row(path, row_of(a.problem, os.path.basename(os.path.normpath(run)), run, sets))
        return 0
    if a.cmd == "chart":
        rows = read_csv(a.csv)
        for prob in sorted({r["problem"] for r in rows}):
            sel = [r for r in rows if r["problem"] == prob]
            chart(sel, (a.out or os.path.splitext(a.csv)[0]) + ("" if len(set(x["problem"] for x in rows)) == 1 else "-" + prob), prob)
        return 0
    for name, p in sorted(problems.PROBLEMS.items()):
        print(f"{name}: {p['measure']}; sweeps: " + ", ".join(f"{k} ({len(v)} runs)" for k, v in p["sweeps"].items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
