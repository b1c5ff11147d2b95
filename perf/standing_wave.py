#!/usr/bin/python3
"""Free decay of the standing wave of perf/scenes/standing-wave.toml.

For each run folder: the amplitudes at the centre antinode (gauge "centre"),
one per half cycle between zero crossings, and the kinetic-energy peaks, one
per half period. The decay rate is fitted to log(amplitude) and reported as
amplitude loss per period, with the run's speed, so that accuracy can be
charted against cost. The kinetic-energy rate (half the energy rate) is
given beside it: it agrees with the gauge where the flow stays ordered, and
reads low (even negative) where particle noise adds kinetic energy.

Usage: /usr/bin/python3 perf/standing_wave.py RUN... --out PREFIX
Writes PREFIX.csv and PREFIX.png.
"""
import argparse
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def half_cycle_amplitudes(t, e):
    """The largest |e| between each pair of zero crossings, its time, and the
    crossings' indices. The first half cycle (from rest, before the first
    crossing) is left out."""
    cross = np.where(np.diff(np.sign(e)) != 0)[0]
    amps, amp_t = [], []
    for i0, i1 in zip(cross[:-1], cross[1:]):
        j = i0 + 1 + np.argmax(np.abs(e[i0 + 1 : i1 + 1]))
        amps.append(abs(e[j]))
        amp_t.append(t[j])
    return amps, amp_t, cross


def analyse(run):
    with open(os.path.join(run, "run.json")) as f:
        meta = json.load(f)
    period = 0.85  # s, mode 2 of the box (linear theory, K depth = 1.0)
    d = np.genfromtxt(os.path.join(run, "diagnostics.csv"), delimiter=",", names=True)
    t, ke = d["time"], d["kinetic_energy"]
    peaks, times = [], []
    n = 0
    while (n + 1) * period / 2 <= t[-1] + 1e-9:
        m = (t >= n * period / 2) & (t < (n + 1) * period / 2)
        if m.sum() > 3:
            i = np.argmax(np.where(m, ke, -np.inf))
            peaks.append(ke[i])
            times.append(t[i])
        n += 1
    peaks, times = np.array(peaks), np.array(times)
    ke_rate = -np.polyfit(times, np.log(peaks), 1)[0] / 2 if len(peaks) >= 3 else math.nan  # amplitude, 1/s
    g = np.genfromtxt(os.path.join(run, "gauges.csv"), delimiter=",", names=True)
    amps, amp_t, _ = half_cycle_amplitudes(g["time"], g["centre"])
    rate = -np.polyfit(amp_t, np.log(amps), 1)[0] if len(amps) >= 3 else math.nan
    p = meta["parameters"]
    return {
        "run": os.path.basename(os.path.normpath(run)),
        "scheme": p["scheme"]["name"],
        "dp": p["particles"]["dp"],
        "c0": p["fluid"]["c0"],
        "dt_factor": p["time"]["dt_factor"],
        "shepard_interval": p["scheme"]["shepard_interval"],
        "density_diffusion": p["scheme"]["density_diffusion"],
        "beta_av": p["scheme"]["beta_av"],
        "particles": meta["derived"]["particles"],
        "particle_steps_per_s": meta["timing"]["particle_steps_per_second"],
        "wall_s": meta["timing"]["wall_seconds"],
        "amplitude_decay_per_s": rate,
        "amplitude_loss_per_period": 1 - math.exp(-rate * period),
        "ke_amplitude_loss_per_period": 1 - math.exp(-ke_rate * period),
        "half_cycles": len(amps),
        "ke_peaks": peaks,
        "ke_times": times,
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    rows = [analyse(r) for r in a.runs]
    cols = [k for k in rows[0] if k not in ("ke_peaks", "ke_times")]
    with open(a.out + ".csv", "w") as f:
        f.write(",".join(cols) + "\n")
        for r in rows:
            f.write(",".join(str(r[c]) for c in cols) + "\n")
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for r in rows:
        ax[0].semilogy(r["ke_times"], r["ke_peaks"], "o-", ms=3, label=r["run"])
        ax[1].plot(r["wall_s"], 100 * r["amplitude_loss_per_period"], "o")
        ax[1].annotate(r["run"], (r["wall_s"], 100 * r["amplitude_loss_per_period"]), fontsize=7)
    ax[0].set_xlabel("t (s)")
    ax[0].set_ylabel("kinetic energy peak per half period (J/m)")
    ax[0].legend(fontsize=7)
    ax[1].set_xlabel("wall time of the run (s)")
    ax[1].set_ylabel("amplitude loss per period (%)")
    ax[1].set_ylim(bottom=0)
    fig.tight_layout()
    fig.savefig(a.out + ".png", dpi=110)
    for r in rows:
        print(f"{r['run']:>14}: {100 * r['amplitude_loss_per_period']:.1f}% per period "
              f"(kinetic energy: {100 * r['ke_amplitude_loss_per_period']:.1f}%), "
              f"{r['particle_steps_per_s'] / 1e6:.2f} M particle-steps/s, {r['wall_s']:.0f} s")


if __name__ == "__main__":
    main()
