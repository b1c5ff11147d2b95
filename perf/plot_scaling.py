#!/usr/bin/python3
"""Chart of a perf/scaling.sh CSV: particle-steps per second and parallel
efficiency against cores (ranks x threads), one marker per ranks/threads mix.
Usage: /usr/bin/python3 perf/plot_scaling.py scaling.csv scaling.png"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1])))
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
base = next((float(r["particle_steps_per_s"]) for r in rows if r["ranks"] == "1" and r["threads"] == "1"), None)
for r in rows:
    cores = int(r["ranks"]) * int(r["threads"])
    rate = float(r["particle_steps_per_s"]) / 1e6
    label = f'{r["ranks"]} rank(s) x {r["threads"]} thread(s)'
    marker = "o" if r["threads"] == "1" else "s"
    ax1.plot(cores, rate, marker, markersize=8, label=label)
    ax2.plot(cores, float(r["efficiency"]), marker, markersize=8, label=label)
cores = sorted({int(r["ranks"]) * int(r["threads"]) for r in rows})
if base:
    ax1.plot(cores, [base / 1e6 * c for c in cores], "k:", label="ideal")
ax2.axhline(1.0, color="k", linestyle=":")
ax1.set_xlabel("cores (ranks x threads)")
ax1.set_ylabel("million particle-steps per second")
ax2.set_xlabel("cores (ranks x threads)")
ax2.set_ylabel("efficiency against 1 x 1")
ax2.set_ylim(0, 1.2)
n = rows[0]["particles"]
fig.suptitle(f'reef tank, {n} particles, {rows[0]["steps"]} steps; {rows[0]["machine"]}, {rows[0]["commit"]}, {rows[0]["date"]}',
             fontsize=9)
for ax in (ax1, ax2):
    ax.set_xticks(cores)
    ax.grid(alpha=0.3)
ax1.legend(fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
