#!/usr/bin/python3
"""Pressure error of a hydrostatic-tank run against rho0 g (H - y).

Usage: perf/hydrostatic_pressure.py RUN_DIR [RUN_DIR ...] --out PREFIX

For each run folder (a `reefsph run hydrostatic ...` output) and each
snapshot: the pressure summed over the lower half of the water away from the
side walls (x in [2h, L - 2h]), over the bed layer (y < dp) away from the side
walls, and over the side strips (within 2h of a side wall), divided by the
hydrostatic pressure summed over the same particles, minus one. Writes
PREFIX.csv and PREFIX.png.
"""
import argparse
import json
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def analyse(run):
    with open(os.path.join(run, "run.json")) as f:
        meta = json.load(f)
    par = meta["parameters"]
    rho0, g = par["fluid"]["rho0"], par["fluid"]["g"]
    dp, h = par["particles"]["dp"], meta["derived"]["h"]
    water = par["water"][0]
    H = water["surface"]
    xs = [p[0] for p in water["polygon"]]
    x0, x1 = min(xs), max(xs)
    rows = []
    with h5py.File(os.path.join(run, "snapshots.h5"), "r") as f:
        for k in sorted(f["snapshots"]):
            s = f["snapshots"][k]
            pos, p = s["position"][:], s["pressure"][:]
            x, y = pos[:, 0], pos[:, 1]
            ph = rho0 * g * (H - y)
            lower = y < 0.5 * H
            side = (x < x0 + 2 * h) | (x > x1 - 2 * h)
            inner = lower & ~side
            bed = inner & (y < y.min() + dp)
            err = lambda m: p[m].sum() / ph[m].sum() - 1.0  # noqa: E731
            rows.append((s.attrs["time"], err(inner), err(bed), err(lower & side), err(lower)))
    return meta, np.array(rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    fig, axes = plt.subplots(1, 3, figsize=(14, 4), sharex=True)
    with open(a.out + ".csv", "w") as csv:
        csv.write("run,scheme,shepard_correction,density_diffusion,time,lower_half_inner,bed_inner,side_strips,lower_half_all\n")
        for run in a.runs:
            meta, r = analyse(run)
            sch = meta["parameters"]["scheme"]
            label = f"{sch['name']}, shepard={sch['shepard_interval']}/{sch['shepard_correction']}, dd={sch['density_diffusion']}"
            for row in r:
                csv.write(f"{run},{sch['name']},{sch['shepard_correction']},{sch['density_diffusion']}," +
                          ",".join(f"{v:.6g}" for v in row) + "\n")
            for ax, col, title in zip(axes, (1, 2, 3), ("lower half (interior)", "bed layer (interior)", "side strips (2h)")):
                ax.plot(r[:, 0], 100 * r[:, col], label=label)
                ax.set_title(title)
    for ax in axes:
        ax.axhline(0, color="k", lw=0.5)
        ax.set_xlabel("t (s)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("p / (rho0 g (H - y)) - 1  (%)")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(a.out + ".png", dpi=120)


if __name__ == "__main__":
    main()
