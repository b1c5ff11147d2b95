#!/usr/bin/python3
"""Figures of reef-tank runs (the paper's Figs. 3-8).

Usage: apps/plot_tank.py RUN_DIR [RUN_DIR ...] [--out DIR]

RUN_DIR is a `reefsph run reef-tank ...` (or `reefsph tank ...`) output
folder; give an improved and a conventional run of the same case to overlay
them. Writes into --out (default: the first RUN_DIR):
  particles.png       particles near the reef front and behind the reef,
                      coloured by speed, with velocity arrows (Figs. 3-4)
  elevation.png       elevation at W4, W5, W6 divided by the mean wave height
                      at W2 (Figs. 5-8)
  height_profile.png  mean wave height along the tank, H(x)/H(W2), over the bed
and prints their paths.
"""
import argparse
import csv
import json
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(run):
    with open(os.path.join(run, "run.json")) as f:
        meta = json.load(f)
    with open(os.path.join(run, "waves.json")) as f:
        waves = json.load(f)
    with open(os.path.join(run, "gauges.csv")) as f:
        rows = list(csv.reader(f))
    names = rows[0][1:]
    data = np.array([[float(v) for v in r] for r in rows[1:]])
    return {"dir": run, "meta": meta, "waves": waves, "names": names, "t": data[:, 0],
            "eta": {n: data[:, i + 1] for i, n in enumerate(names)},
            "label": meta["parameters"]["scheme"]["name"]}


def bed_polyline(meta):
    for line in meta["parameters"]["walls"]["line"]:
        if line["name"] == "bed":
            return np.array(line["points"])
    return None


def ref_height(run):
    g = run["waves"]["gauges"].get("W2", {})
    return g.get("mean_height", float("nan"))


def plot_particles(run, out):
    with h5py.File(os.path.join(run["dir"], "snapshots.h5"), "r") as f:
        keys = sorted(f["snapshots"])
        s = f["snapshots"][keys[-1]]
        t = s.attrs["time"]
        pos, vel = s["position"][:], s["velocity"][:]
    speed = np.hypot(vel[:, 0], vel[:, 1])
    bed = bed_polyline(run["meta"])
    fig, axes = plt.subplots(2, 1, figsize=(11, 6))
    vmax = max(np.percentile(speed, 99.5), 1e-6)
    for ax, (x0, x1), title in zip(axes, ((2.4, 3.6), (4.3, 5.7)), ("front of the reef", "behind the reef")):
        m = (pos[:, 0] > x0) & (pos[:, 0] < x1)
        sc = ax.scatter(pos[m, 0], pos[m, 1], c=speed[m], s=2, cmap="jet", vmin=0, vmax=vmax)
        step = max(1, m.sum() // 600)
        idx = np.flatnonzero(m)[::step]
        ax.quiver(pos[idx, 0], pos[idx, 1], vel[idx, 0], vel[idx, 1], scale=15 * vmax, width=0.0015)
        if bed is not None:
            ax.plot(bed[:, 0], bed[:, 1], "k-", lw=1.5)
        ax.set_xlim(x0, x1)
        ax.set_ylim(0.15, 0.45)
        ax.set_aspect("equal")
        ax.set_title(f"{run['label']}: {title}, t = {t:.2f} s")
        ax.set_ylabel("y (m)")
        fig.colorbar(sc, ax=ax, label="speed (m/s)")
    axes[-1].set_xlabel("x (m)")
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)


def plot_elevation(runs, out):
    fig, axes = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
    for ax, g in zip(axes, ("W4", "W5", "W6")):
        for r in runs:
            if g in r["eta"]:
                ax.plot(r["t"], r["eta"][g] / ref_height(r), label=r["label"], lw=1)
        ax.set_ylabel(f"eta / H(W2) at {g}")
        ax.grid(alpha=0.3)
    axes[0].legend()
    case = runs[0]["waves"].get("target", {}).get("case", "")
    axes[0].set_title(f"Elevation normalised by the mean wave height at W2 (case {case})")
    axes[-1].set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)


def plot_profile(runs, out):
    fig, ax = plt.subplots(figsize=(11, 4.5))
    for r in runs:
        xs, hs = [], []
        for name, g in r["waves"]["gauges"].items():
            if "mean_height" in g:
                xs.append(g["x"])
                hs.append(g["mean_height"] / ref_height(r))
        o = np.argsort(xs)
        ax.plot(np.array(xs)[o], np.array(hs)[o], "o-", ms=3, label=r["label"])
    ax.axhline(1.0, color="k", lw=0.5)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("H(x) / H(W2)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right")
    bed = bed_polyline(runs[0]["meta"])
    if bed is not None:
        ax2 = ax.twinx()
        ax2.fill_between(bed[:, 0], 0, bed[:, 1], color="0.8", zorder=0)
        ax2.axhline(runs[0]["meta"]["parameters"]["gauges"]["still_level"], color="b", lw=0.5, ls="--")
        ax2.set_ylim(0, 1.2)
        ax2.set_ylabel("bed (m)")
        # The bed behind the heights (a twin axis is drawn on top by default,
        # and its fill hid the points over the reef crown).
        ax.set_zorder(ax2.get_zorder() + 1)
        ax.patch.set_visible(False)
    ax.set_title("Mean zero up-crossing wave height along the tank")
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--out")
    a = ap.parse_args()
    runs = [load(r) for r in a.runs]
    out = a.out or a.runs[0]
    os.makedirs(out, exist_ok=True)
    paths = [os.path.join(out, n) for n in ("particles.png", "elevation.png", "height_profile.png")]
    plot_particles(runs[0], paths[0])
    plot_elevation(runs, paths[1])
    plot_profile(runs, paths[2])
    for p in paths:
        print(p)


if __name__ == "__main__":
    main()
