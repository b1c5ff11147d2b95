#!/usr/bin/python3
"""Slab-decomposition model of a run: from the particles of a snapshot, the
particles per cell column, then for each rank count K the best slab split
(the same rule as parallel/slabs.hpp), its load imbalance (max/mean), the
halo each rank imports (the columns next to its slab) against what it owns,
and a predicted efficiency

    E(K) = T(1) / (K T(K)),  T(K) = max_load / r + t_msg(K) + halo_bytes / b

with r the particle-steps per second of one rank (measured), t_msg the
latency of a step's messages and b the bandwidth of one link.

Usage: /usr/bin/python3 perf/slab_model.py RUN_DIR --rate R [--latency S]
       [--bandwidth B] [--ranks 2,4,...] [--out PREFIX]
RUN_DIR holds snapshots.h5 and run.json (the cell size 2h comes from it).
Writes PREFIX.csv (one row per K) when --out is given."""
import argparse
import json
import math

import h5py
import numpy as np


def best_split(cost, parts):
    """Smallest-maximum split into non-empty contiguous slabs (slabs.hpp)."""
    n = len(cost)

    def fill(bound):
        starts, c = [], 0
        for k in range(parts - 1):
            starts.append(c)
            load = cost[c]
            c += 1
            while c < n - (parts - 1 - k) and load + cost[c] <= bound:
                load += cost[c]
                c += 1
        starts.append(c)
        if cost[c:].sum() > bound:
            return None
        return starts + [n]

    lo, hi = max(int(cost.max()), math.ceil(cost.sum() / parts)), int(cost.sum())
    while lo < hi:
        mid = (lo + hi) // 2
        if fill(mid) is None:
            lo = mid + 1
        else:
            hi = mid
    return fill(lo)


ap = argparse.ArgumentParser()
ap.add_argument("run")
ap.add_argument("--rate", type=float, required=True, help="particle-steps/s of one rank (measured)")
ap.add_argument("--latency", type=float, default=2e-6, help="s per message (default 2 us)")
ap.add_argument("--bandwidth", type=float, default=10e9, help="bytes/s per link (default 10 GB/s)")
ap.add_argument("--ranks", default="1,2,4,8,16,32,64,128,256")
ap.add_argument("--out")
a = ap.parse_args()
run = json.load(open(a.run + "/run.json"))
cell = 2.0 * run["derived"]["h"]
with h5py.File(a.run + "/snapshots.h5") as f:
    last = sorted(f["snapshots"])[-1]
    x = f["snapshots"][last]["position"][:, 0]
cols = np.floor((x - x.min()) / cell).astype(int)
cost = np.bincount(cols)
n = cost.sum()
# Bytes per step across one slab boundary, each way: the halo rebuild sends
# every field of a column's particles (17 doubles), the continuity pass's
# velocity refresh 2 doubles; Shepard (every 20 steps) 2 more; migration is
# a few particles.
per_particle = 8 * (17 + 2 + 2 / 20)
# Messages per step and neighbour: counts + halo, velocity refresh, migration
# counts + data, plus the reductions (a few, log2 K deep).
rows = []
t1 = n / a.rate
print(f"{n} particles, {len(cost)} cell columns of {cell * 1000:.2f} mm; "
      f"particles per column: max {cost.max()}, median {int(np.median(cost[cost > 0]))}")
print("K, imbalance, halo/owned (worst rank), predicted efficiency")
for k in [int(s) for s in a.ranks.split(",")]:
    if k > len(cost):
        break
    s = best_split(cost, k)
    loads = np.array([cost[s[i]:s[i + 1]].sum() for i in range(k)])
    imb = loads.max() / loads.mean()
    halo = [(cost[s[i] - 1] if i > 0 else 0) + (cost[s[i + 1]] if i + 1 < k else 0) for i in range(k)]
    halo_frac = max(h / max(l, 1) for h, l in zip(halo, loads))
    if k == 1:
        tk = t1
    else:
        msgs = 6 * 2 + 3 * math.ceil(math.log2(k))
        tk = loads.max() / a.rate + msgs * a.latency + max(halo) * per_particle / a.bandwidth
    eff = t1 / (k * tk)
    rows.append((k, imb, halo_frac, eff))
    print(f"{k}, {imb:.3f}, {halo_frac:.3f}, {eff:.3f}")
if a.out:
    with open(a.out + ".csv", "w") as o:
        o.write("ranks,imbalance,halo_over_owned,predicted_efficiency\n")
        for r in rows:
            o.write("%d,%.4f,%.4f,%.4f\n" % r)
