#!/usr/bin/python3
"""Height loss per wavelength and phase speed along a flume's gauge array.

For each run folder (perf/scenes/long-flume.toml, or any wave-maker run with
a gauge array named "x=<position>"): at every array gauge, the same number of
periods of record from the moment the first full-height wave arrives (the
`analysed_from` of the run's waves.json: the ramp's end plus the travel time
at the linear group velocity). In that window:

- the mean zero up-crossing height (waves.json's waves that start and end in
  the window) and the first-harmonic amplitude (least-squares fit of
  c + a cos(wt) + b sin(wt) at the wave maker's frequency);
- the first harmonic's phase, unwrapped along x.

log(height) is fitted by a straight line in x: the loss per wavelength is
1 - exp(slope L) with the linear wavelength L. The phase's slope is the
measured wave number k, so the phase speed is omega / k; it is compared with
linear dispersion and with Stokes' third order at zero mean mass flux (a
closed flume; Fenton 1985, J. Waterway Port Coastal Ocean Eng. 111: the
speed c_lin (1 + (Ka)^2 (2 + 7 S^2) / (4 (1 - S)^2)) with S = sech(2 K d),
less the return current Q/d, Q = omega a^2 coth(K d) / 2).

Usage: /usr/bin/python3 perf/long_flume.py RUN... --out PREFIX [--periods N]
Writes PREFIX.csv (one row per run) and PREFIX.png (heights over W2's and the
phase residual along the flume).
"""
import argparse
import csv
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def stokes3_speed(omega, K, depth, a, g=9.81):
    """Phase speed at Stokes' third order with zero mean mass flux, m/s."""
    c_lin = omega / K
    S = 1.0 / math.cosh(2.0 * K * depth)
    c_e = c_lin * (1.0 + (K * a) ** 2 * (2.0 + 7.0 * S * S) / (4.0 * (1.0 - S) ** 2))
    return c_e - omega * a * a / (2.0 * math.tanh(K * depth)) / depth


def analyse(run, periods):
    with open(os.path.join(run, "run.json")) as f:
        meta = json.load(f)
    with open(os.path.join(run, "waves.json")) as f:
        waves = json.load(f)
    target = waves["target"]
    T, depth, K = target["period"], target["depth"], target["wave_number"]
    omega, L = 2.0 * math.pi / T, 2.0 * math.pi / K
    rec = np.genfromtxt(os.path.join(run, "gauges.csv"), delimiter=",", names=True, deletechars="")
    t = rec["time"]
    rows = []
    for name, g in waves["gauges"].items():
        if not name.startswith("x="):
            continue
        t0 = g["analysed_from"]
        t1 = t0 + periods * T
        if t1 > t[-1] + 1e-9:
            continue  # the run ended before this gauge saw the window
        m = (t >= t0) & (t <= t1) & np.isfinite(rec[name])
        A = np.column_stack([np.ones(m.sum()), np.cos(omega * t[m]), np.sin(omega * t[m])])
        c, a, b = np.linalg.lstsq(A, rec[name][m], rcond=None)[0]
        heights = [w["height"] for w in g["zero_upcrossing"] if w["start"] >= t0 and w["start"] + w["period"] <= t1]
        rows.append((g["x"], np.mean(heights) if heights else np.nan, 2.0 * math.hypot(a, b), math.atan2(b, a)))
    rows.sort()
    x = np.array([r[0] for r in rows])
    zc = np.array([r[1] for r in rows])
    h1 = np.array([r[2] for r in rows])
    phase = np.unwrap(np.array([r[3] for r in rows]))
    # eta = A cos(k x - omega t): the fitted phase atan2(b, a) is k x.
    k_fit = np.polyfit(x, phase, 1)[0]
    sl_zc = np.polyfit(x[np.isfinite(zc)], np.log(zc[np.isfinite(zc)]), 1)[0]
    sl_h1 = np.polyfit(x, np.log(h1), 1)[0]
    c_lin = omega / K
    c_meas = omega / k_fit
    a_ref = 0.5 * zc[0] if np.isfinite(zc[0]) else 0.5 * target["height"]
    c_st = stokes3_speed(omega, K, depth, a_ref)
    timing = meta.get("timing", {})
    derived = meta.get("derived", {})
    params = meta["parameters"]
    res = {
        "run": os.path.basename(os.path.normpath(run)),
        "scheme": params["scheme"]["name"],
        "dp": params["particles"]["dp"],
        "h_over_dp": params["particles"]["h_over_dp"],
        "H_over_dp": derived.get("wave_height_over_dp", float("nan")),
        "particles": derived.get("particles", 0),
        "steps": timing.get("steps", derived.get("steps", 0)),
        "wall_s": timing.get("wall_seconds", float("nan")),
        "particle_steps_per_s": timing.get("particle_steps_per_second", float("nan")),
        "gauges": len(x),
        "travel_wavelengths": (x[-1] - x[0]) / L,
        "H_first": zc[0],
        "H_last": zc[-1],
        "loss_per_wavelength_zc": 1.0 - math.exp(sl_zc * L),
        "loss_per_wavelength_h1": 1.0 - math.exp(sl_h1 * L),
        "phase_speed": c_meas,
        "phase_speed_linear": c_lin,
        "phase_speed_stokes3": c_st,
        "speed_error_linear": c_meas / c_lin - 1.0,
        "speed_error_stokes3": c_meas / c_st - 1.0,
    }
    lag = phase - K * x  # the phase gained on linear theory: falls along x when the wave is faster
    prof = {"x": x, "zc": zc, "h1": h1, "phase_res": lag - lag[0], "L": L}
    return res, prof


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--out", required=True, help="output prefix (PREFIX.csv, PREFIX.png)")
    ap.add_argument("--periods", type=float, default=4.0, help="periods of record analysed at each gauge (default 4)")
    args = ap.parse_args()
    results, profiles = [], []
    for run in args.runs:
        r, p = analyse(run, args.periods)
        results.append(r)
        profiles.append(p)
        print(
            f"{r['run']}: {r['scheme']} H/dp {r['H_over_dp']:.1f} h/dp {r['h_over_dp']}, {r['gauges']} gauges over "
            f"{r['travel_wavelengths']:.1f} L: loss per wavelength {100 * r['loss_per_wavelength_zc']:.2f}% (zero "
            f"up-crossing), {100 * r['loss_per_wavelength_h1']:.2f}% (first harmonic); phase speed "
            f"{r['phase_speed']:.4f} m/s, {100 * r['speed_error_linear']:+.2f}% against linear "
            f"{r['phase_speed_linear']:.4f}, {100 * r['speed_error_stokes3']:+.2f}% against Stokes 3rd order "
            f"{r['phase_speed_stokes3']:.4f}"
        )
    with open(args.out + ".csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(results[0].keys()))
        w.writeheader()
        w.writerows(results)
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    for r, p in zip(results, profiles):
        label = f"{r['run']} ({r['scheme']}, H/dp {r['H_over_dp']:.0f}, h/dp {r['h_over_dp']})"
        xl = (p["x"] - p["x"][0]) / p["L"]
        ax1.plot(xl, p["zc"] / p["zc"][0], "o-", ms=3, label=label)
        ax2.plot(xl, p["phase_res"], "o-", ms=3, label=label)
    ax1.set_ylabel("zero up-crossing height / first gauge's")
    ax1.grid(True, alpha=0.3)
    ax1.legend(fontsize=7)
    ax2.set_xlabel("distance from the first gauge, wavelengths (linear theory)")
    ax2.set_ylabel("phase - K x (rad), from the first gauge")
    ax2.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.out + ".png", dpi=120)


if __name__ == "__main__":
    main()
