"""The problems of the accuracy chart: scene, sweeps and error measure.

Each problem runs one scene with --set overrides and measures its error in
percent against an outside reference, from the run folder's own files
(run.json, diagnostics.csv, gauges.csv, waves.json, snapshots.h5):

- standing-wave: amplitude loss per period at the centre antinode (the
  half-cycle extremes of gauge "centre", fitted by an exponential), and the
  period against linear theory (mode 2 of the box, 0.85 s);
- flume: height loss per wavelength along the long flume's gauge array and
  the phase speed against linear dispersion (perf/long_flume.py);
- dam-break: RMS error of the surge front (in column widths a) and of the
  residual column height (in 2a) against Martin & Moyce (1952), n^2 = 2;
- hydrostatic: the mean pressure of the lower half, away from the side
  walls, against rho0 g (H - y) over the last second of a 20 s run;
- reef-a4: the heights (Hm0) at W4, W5 and W6 over W2's, against those of
  the finest run of the sweep (a convergence reference, so the error is
  taken when the chart is drawn).

A sweep is a list of (label, [KEY=VALUE, ...]) runs; "small" sweeps take
minutes and are what the test suite runs, the others are studies. "bounds"
(measure -> largest value) are what `accuracy.py run --check` holds every
run of a sweep to.
"""
import json
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.dirname(HERE))  # perf/: long_flume.py, standing_wave.py
import standing_wave  # noqa: E402


def _grid(schemes, dps, hs, extra=()):
    """Every scheme x dp x h/dp (h/dp None: the scheme's default)."""
    runs = []
    for s in schemes:
        for dp in dps:
            for h in hs.get(s, [None]):
                sets = [f"scheme.name={s}", f"particles.dp={dp}"] + list(extra)
                label = f"{s} dp={dp}"
                if h is not None:
                    sets.append(f"particles.h_over_dp={h}")
                    label += f" h={h}dp"
                runs.append((label, sets))
    return runs


# ---------------------------------------------------------------- standing wave
SW_PERIOD = 0.85  # s: mode 2 of the box, K depth = 1.0 (linear theory)


def standing_wave_error(run):
    g = np.genfromtxt(os.path.join(run, "gauges.csv"), delimiter=",", names=True)
    t, e = g["time"], g["centre"]
    ok = np.isfinite(e)
    t, e = t[ok], e[ok]
    amps, amp_t, cross = standing_wave.half_cycle_amplitudes(t, e)
    if len(amps) < 3:
        return math.nan, {"period_error": math.nan}
    rate = -np.polyfit(amp_t, np.log(amps), 1)[0]
    loss = 1.0 - math.exp(-rate * SW_PERIOD)
    # Period: the mean spacing of the up-crossings (linear interpolation).
    up = [i for i in cross if e[i] < 0 <= e[i + 1]]
    tu = [t[i] - e[i] * (t[i + 1] - t[i]) / (e[i + 1] - e[i]) for i in up]
    period = (tu[-1] - tu[0]) / (len(tu) - 1) if len(tu) >= 2 else math.nan
    return 100.0 * loss, {"period_error": 100.0 * (period / SW_PERIOD - 1.0), "half_cycles": len(amps)}


# ---------------------------------------------------------------------- flume
def flume_error(run):
    import long_flume

    res, _ = long_flume.analyse(run, 4.0)
    return 100.0 * res["loss_per_wavelength_zc"], {
        "speed_error_linear": 100.0 * res["speed_error_linear"],
        "speed_error_stokes3": 100.0 * res["speed_error_stokes3"],
        "travel_wavelengths": res["travel_wavelengths"],
    }


# ------------------------------------------------------------------ dam break
MM_A, G = 0.146, 9.81  # the built-in dam break's column width, m


def _table(name):
    rows = []
    with open(os.path.join(ROOT, "tests", "data", "martin_moyce_1952", name)) as f:
        for line in f:
            line = line.split("#")[0].split()
            if len(line) >= 2:
                rows.append((float(line[0]), float(line[1])))
    return np.array(rows)


def dam_break_error(run):
    import h5py

    with open(os.path.join(run, "run.json")) as f:
        dp = json.load(f)["parameters"]["particles"]["dp"]
    T, Z, tau, H = [], [], [], []
    with h5py.File(os.path.join(run, "snapshots.h5"), "r") as f:
        for k in sorted(f["snapshots"], key=lambda k: f["snapshots"][k].attrs["time"]):
            s = f["snapshots"][k]
            t = float(s.attrs["time"])
            x, y = s["position"][:, 0], s["position"][:, 1]
            T.append(t * math.sqrt(2 * G / MM_A))
            Z.append(x.max() / MM_A)
            tau.append(t * math.sqrt(G / MM_A))
            H.append(y[x < 2.0 * dp].max() / (2 * MM_A))
    front, height = _table("mm_table2_surge_ocellaris.txt"), _table("mm_table6_height_ocellaris.txt")
    front = front[(front[:, 0] <= 2.5) & (front[:, 0] <= T[-1])]
    height = height[(height[:, 0] <= 1.3) & (height[:, 0] <= tau[-1])]
    ef = np.interp(front[:, 0], T, Z) - front[:, 1]
    eh = np.interp(height[:, 0], tau, H) - height[:, 1]
    rms_f, rms_h = math.sqrt(np.mean(ef**2)), math.sqrt(np.mean(eh**2))
    return 100.0 * max(rms_f, rms_h), {"front_rms": 100.0 * rms_f, "height_rms": 100.0 * rms_h}


# ---------------------------------------------------------------- hydrostatic
def hydrostatic_error(run):
    import hydrostatic_pressure

    _, rows = hydrostatic_pressure.analyse(run)
    last = rows[rows[:, 0] >= rows[-1, 0] - 1.0 - 1e-9]
    return 100.0 * abs(float(np.mean(last[:, 1]))), {
        "bed_error": 100.0 * float(np.mean(last[:, 2])),
        "side_error": 100.0 * float(np.mean(last[:, 3])),
        "at_time": float(rows[-1, 0]),
    }


# ------------------------------------------------------------ reef tank A4
A4_GAUGES = ("W4", "W5", "W6")


def reef_ratios(run):
    """Hm0 (4 standard deviations of the record over each gauge's window) at
    W4-W6 over W2's: the measure compared. The mean zero up-crossing height
    over W2's (waves.json, the paper's normalisation) is kept beside it as
    zc_ratio_*: over the crown and behind the reef, where the waves break
    and the reef releases harmonics, how many ripples count as waves changes
    from run to run (5 to 15 at W6 for the same case), and with it the mean
    height by 20 to 30%, while Hm0 moves by a few percent."""
    import a4_records  # noqa: E402 (perf/, on the path above)

    out, _, _ = a4_records.summary(run, ["W2"] + list(A4_GAUGES))
    ratios = {}
    for name in A4_GAUGES:
        ratios["ratio_" + name] = out[name][2] / out["W2"][2]
        ratios["zc_ratio_" + name] = out[name][1]
    # The error needs the finest run: chart() fills it in (convergence()).
    return math.nan, ratios


def pair_precision(row):
    """A row's pair precision: as its run resolved it (the extra column), or,
    for rows recorded before that was kept, as its settings asked (double
    was then the default)."""
    try:
        kept = json.loads(row.get("extra") or "{}").get("pair_precision")
    except ValueError:
        kept = None
    if kept:
        return kept
    return "single" if "pair_precision=single" in row.get("sets", "") else "double"


def convergence(rows):
    """reef-a4: each row's largest |ratio / finest run's ratio - 1| (%). The
    reference is the finest run in double precision (a single-precision run
    at the same dp is one of the runs compared against it)."""
    double = [r for r in rows if pair_precision(r) == "double"]
    finest = min(double or rows, key=lambda r: float(r["dp"]))
    for r in rows:
        errs = [abs(float(r["ratio_" + n]) / float(finest["ratio_" + n]) - 1.0) for n in A4_GAUGES]
        r["error"] = 100.0 * max(errs) if r is not finest else math.nan


PROBLEMS = {
    "standing-wave": {
        "scene": os.path.join(ROOT, "perf", "scenes", "standing-wave.toml"),
        "error": standing_wave_error,
        "measure": "amplitude loss per period (%)",
        "base": ["output.snapshot_interval=0"],
        "sweeps": {
            # Two periods at H/dp = 4: a few seconds a run.
            "small": _grid(["improved", "delta-plus"], [0.01], {"delta-plus": [2.0]}, ["time.end=1.7"]),
            # Five periods at H/dp = 4 and 8, every scheme and kernel; H/dp =
            # 16 for delta-plus at 2 dp (1e9 particle-steps).
            "full": _grid(
                ["conventional", "improved", "delta-plus"],
                [0.01, 0.005],
                {"improved": [1.25, 2.0], "delta-plus": [1.5, 2.0, 2.5]},
                ["time.end=4.25"],
            )
            + _grid(["delta-plus"], [0.0025], {"delta-plus": [2.0]}, ["time.end=4.25"]),
            # Sound speed and time step, delta-plus at 2 dp, H/dp = 8.
            "c0": [(f"delta-plus c0={c}", ["scheme.name=delta-plus", "particles.h_over_dp=2.0", f"fluid.c0={c}",
                                           "time.end=4.25"]) for c in (8, 12, 18, 24)],
            # Lower sound speeds, and c0 = 8 m/s over ten periods.
            "c0-low": [(f"delta-plus c0={c}", ["scheme.name=delta-plus", "particles.h_over_dp=2.0", f"fluid.c0={c}",
                                               "time.end=4.25"]) for c in (6, 10)]
            + [("delta-plus c0=8 10 periods", ["scheme.name=delta-plus", "particles.h_over_dp=2.0", "fluid.c0=8",
                                               "time.end=8.5"])],
            # What a scene gets that names delta-plus and sets nothing else
            # (h = 2.5 dp, c0 "auto", dt twice eq. (11)), over ten periods.
            # What "auto" gives depends on the binary: 16.6 m/s with the
            # first rule (10 sqrt(2 g H)), 23.4 with a floor of 20 sqrt(g D)
            # and 37.6 with today's 30 sqrt(g D); the CSV's rows labelled
            # "..., c0 floor" and "..., c0 floor 30" were this sweep under
            # the latter two.
            "defaults": [("delta-plus defaults 10 periods", ["scheme.name=delta-plus", "particles.h_over_dp=2.5",
                                                             "fluid.c0=auto", "time.dt_factor=0.2",
                                                             "time.end=8.5"])],
            # particles.mass = "initial-density" at c0 = 15 sqrt(g D) = 18.8
            # m/s (D = 0.16 m), ten periods: does the mass change the wave?
            "mass": [("delta-plus mass=initial-density c0=18.8 10 periods",
                      ["scheme.name=delta-plus", "particles.h_over_dp=2.5", "fluid.c0=18.8", "time.dt_factor=0.2",
                       "particles.mass=initial-density", "time.end=8.5"]),
                     ("delta-plus mass=initial-density lambda=0.99 c0=18.8 10 periods",
                      ["scheme.name=delta-plus", "particles.h_over_dp=2.5", "fluid.c0=18.8", "time.dt_factor=0.2",
                       "particles.mass=initial-density", "scheme.shifting_surface_lambda=0.99", "time.end=8.5"])],
            "dt": [(f"delta-plus dt_factor={f}", ["scheme.name=delta-plus", "particles.h_over_dp=2.0",
                                                  f"time.dt_factor={f}", "time.end=4.25"]) for f in (0.1, 0.3, 0.4)],
            # The same over ten periods at the "mass" sweep's settings (0.487%
            # per period at eq. (11)'s factor 0.2): 1.5 and 2 times that step.
            "dt-mass": [(f"delta-plus mass=initial-density c0=18.8 dt_factor={f} 10 periods",
                         ["scheme.name=delta-plus", "particles.h_over_dp=2.5", "fluid.c0=18.8",
                          f"time.dt_factor={f}", "particles.mass=initial-density", "time.end=8.5"])
                        for f in (0.3, 0.35, 0.4)],
            # scheme.integrator = "leap-frog" (one pair pass a step; Antuono's
            # diffusion with the step before's gradients) at the "mass"
            # sweep's settings; "leap-frog-fourtakas": the leap-frog and
            # symplectic Euler with Fourtakas' diffusion instead.
            "leap-frog": [("delta-plus leap-frog antuono c0=18.8 10 periods",
                           ["scheme.name=delta-plus", "scheme.integrator=leap-frog", "scheme.density_diffusion=antuono",
                            "particles.h_over_dp=2.5", "fluid.c0=18.8", "time.dt_factor=0.2",
                            "particles.mass=initial-density", "time.end=8.5"])],
            # scheme.pair_precision: the leap-frog sweep's run with its pair
            # terms in double and in single precision, side by side.
            "single": [(f"delta-plus leap-frog {p} c0=18.8 10 periods",
                        ["scheme.name=delta-plus", "scheme.integrator=leap-frog", "scheme.density_diffusion=antuono",
                         "particles.h_over_dp=2.5", "fluid.c0=18.8", "time.dt_factor=0.2",
                         "particles.mass=initial-density", "time.end=8.5", f"scheme.pair_precision={p}"])
                       for p in ("double", "single")],
            "leap-frog-fourtakas": [(f"delta-plus {i} {d} c0=18.8 10 periods",
                                     ["scheme.name=delta-plus", f"scheme.integrator={i}", f"scheme.density_diffusion={d}",
                                      "particles.h_over_dp=2.5", "fluid.c0=18.8", "time.dt_factor=0.2",
                                      "particles.mass=initial-density", "time.end=8.5"])
                                    for i, d in (("leap-frog", "fourtakas"), ("symplectic-euler", "fourtakas"))],
            # Delta-SPH's diffusion (delta h c0) at the scene's c0 = 12 m/s:
            # is it what the lower sound speed takes away?
            "diffusion": [(f"delta-plus delta={d}", ["scheme.name=delta-plus", "particles.h_over_dp=2.0",
                                                    f"scheme.diffusion_delta={d}", "time.end=4.25"])
                          for d in (0.025, 0.05)],
        },
    },
    "flume": {
        "scene": os.path.join(ROOT, "perf", "scenes", "long-flume.toml"),
        "error": flume_error,
        "measure": "height loss per wavelength (%)",
        "base": ["output.snapshot_interval=0"],
        "sweeps": {
            "full": _grid(["improved", "delta-plus"], [0.0077777], {"improved": [1.5], "delta-plus": [2.0, 2.5]}),
            # The sound speed: c0 = 8 m/s (7.8 times the celerity, 40 times
            # the largest orbital speed) against the scene's 12, at H/dp =
            # 5.1; "fine": H/dp = 10 at h = 2.5 dp (6.7e9 particle-steps).
            "c0": [(f"delta-plus c0=8 h={h}dp", ["scheme.name=delta-plus", f"particles.h_over_dp={h}",
                                                 "particles.dp=0.0077777", "fluid.c0=8"]) for h in (2.0, 2.5)],
            "fine": [("delta-plus c0=8 h=2.5dp H/dp=10", ["scheme.name=delta-plus", "particles.h_over_dp=2.5",
                                                          "particles.dp=0.004", "fluid.c0=8"])],
            # The reef tank's scheme as it runs there (delta-plus's defaults:
            # the leap-frog, Antuono's diffusion, pairs in single precision;
            # h = 2 dp) at H/dp = 10, c0 = 8 as "fine" (8.3e9 particle-steps).
            "fine-h2": [("delta-plus c0=8 h=2.0dp H/dp=10", ["scheme.name=delta-plus", "particles.h_over_dp=2.0",
                                                             "particles.dp=0.004", "fluid.c0=8"])],
            # The same at H/dp = 20 (385,000 particles, 6.6e10 particle-steps:
            # about five hours on one core here).
            "fine-h2-20": [("delta-plus c0=8 h=2.0dp H/dp=20", ["scheme.name=delta-plus", "particles.h_over_dp=2.0",
                                                                "particles.dp=0.002", "fluid.c0=8"])],
            # particles.mass = "initial-density", with shifting's surface
            # threshold at 0.99 and as it is, at the scene's c0 = 12, H/dp = 5.1.
            "mass": [("delta-plus mass=initial-density lambda=0.99", ["scheme.name=delta-plus", "particles.h_over_dp=2.5",
                                                                     "particles.dp=0.0077777",
                                                                     "particles.mass=initial-density",
                                                                     "scheme.shifting_surface_lambda=0.99"]),
                     ("delta-plus mass=initial-density", ["scheme.name=delta-plus", "particles.h_over_dp=2.5",
                                                          "particles.dp=0.0077777", "particles.mass=initial-density"]),
                     # The reef tank's kernel, h = 2 dp (c0 = 8 as in the c0 sweep's 1.49%).
                     ("delta-plus mass=initial-density c0=8 h=2.0dp",
                      ["scheme.name=delta-plus", "particles.h_over_dp=2.0", "particles.dp=0.0077777", "fluid.c0=8",
                       "particles.mass=initial-density"])],
            # The time step: delta-plus as the scene has it (h = 2.5 dp, c0 =
            # 12, initial-density masses; 0.535% per wavelength at eq. (11)'s
            # factor 0.2) at 1.5 and 2 times that step.
            "dt": [(f"delta-plus dt_factor={f}", ["scheme.name=delta-plus", "particles.h_over_dp=2.5",
                                                  "particles.dp=0.0077777", f"time.dt_factor={f}"])
                   for f in (0.3, 0.4)],
            # scheme.integrator = "leap-frog" (Antuono's diffusion with the step
            # before's gradients) as the scene has delta-plus (h = 2.5 dp, c0 =
            # 12, initial-density masses; 0.535% per wavelength with
            # symplectic Euler), and at the reef tank's h = 2 dp with c0 = 8 as
            # in the "mass" sweep's 1.54%.
            "leap-frog": [("delta-plus leap-frog h=2.5dp", ["scheme.name=delta-plus", "scheme.integrator=leap-frog",
                                                            "scheme.density_diffusion=antuono", "particles.h_over_dp=2.5",
                                                            "particles.dp=0.0077777"]),
                          ("delta-plus leap-frog c0=8 h=2.0dp", ["scheme.name=delta-plus", "scheme.integrator=leap-frog",
                                                                 "scheme.density_diffusion=antuono",
                                                                 "particles.h_over_dp=2.0", "particles.dp=0.0077777",
                                                                 "fluid.c0=8"])],
            # scheme.pair_precision: the reef tank's kernel (the leap-frog
            # sweep's second run) in double and in single precision.
            "single": [(f"delta-plus leap-frog {p} c0=8 h=2.0dp",
                        ["scheme.name=delta-plus", "scheme.integrator=leap-frog", "scheme.density_diffusion=antuono",
                         "particles.h_over_dp=2.0", "particles.dp=0.0077777", "fluid.c0=8",
                         f"scheme.pair_precision={p}"])
                       for p in ("double", "single")],
            # The paper's scheme on the same flume: its own h = 1.25 dp and the
            # reef tank's former 1.5 dp at H/dp = 5.1 (the scene's c0 = 12),
            # and 1.5 dp at H/dp = 10 (c0 = 8 as "fine"; 1.1e10 particle-steps).
            "paper": [(f"improved h={h}dp", ["scheme.name=improved", f"particles.h_over_dp={h}",
                                             "particles.dp=0.0077777"]) for h in (1.25, 1.5)]
            + [("improved c0=8 h=1.5dp H/dp=10", ["scheme.name=improved", "particles.h_over_dp=1.5",
                                                  "particles.dp=0.004", "fluid.c0=8"])],
        },
    },
    "dam-break": {
        "scene": "dam-break",
        "error": dam_break_error,
        "measure": "RMS error against Martin & Moyce (% of a)",
        "base": ["output.snapshot_interval=0.005", "time.end=0.23"],
        # The engine's Martin & Moyce bounds (tests/test_dam_break.cpp): the
        # front leads the experiment by at most 0.4 a at every point of
        # their table (so its RMS too), the column height within 0.05 (2a).
        "bounds": {"front_rms": 40.0, "height_rms": 5.0},
        "sweeps": {
            # a/dp = 20: a few seconds a run.
            "small": _grid(["improved", "delta-plus"], [0.0073], {}),
            "full": _grid(["conventional", "improved", "delta-plus"], [0.0073, 0.00365, 0.001825], {}),
        },
    },
    "hydrostatic": {
        "scene": "hydrostatic",
        "error": hydrostatic_error,
        "measure": "pressure error, lower half (%)",
        "base": ["output.snapshot_interval=0.25", "time.end=20"],
        "sweeps": {
            # dp = 6.25 mm (3,200 particles, 4e9 particle-steps for 20 s) is
            # the "fine" sweep.
            "full": _grid(["improved", "delta-plus"], [0.025, 0.0125], {"delta-plus": [1.25, 2.0]}),
            "fine": _grid(["improved", "delta-plus"], [0.00625], {"delta-plus": [1.25, 2.0]}),
            # A still tank that names delta-plus and sets nothing else (h =
            # 2.5 dp, c0 "auto", dt twice eq. (11)), for a minute. "auto"
            # gave 22.1 m/s here with its first rule and 31.3 with a floor
            # of 20 sqrt(g D) (the CSV's row "..., c0 floor"); today's 30
            # sqrt(g D) gives 47.0.
            "defaults": [("delta-plus defaults 60 s", ["scheme.name=delta-plus", "particles.dp=0.0125",
                                                       "particles.h_over_dp=2.5", "fluid.c0=auto",
                                                       "time.dt_factor=0.2", "time.end=60"])],
            # scheme.integrator = "leap-frog" for a minute at the still tank's
            # c0 of the "mass" study, 15 sqrt(g D): Antuono's diffusion with
            # the step before's gradients; "leap-frog-fourtakas": Fourtakas'
            # diffusion with either integrator.
            "leap-frog": [("delta-plus leap-frog antuono 60 s",
                           ["scheme.name=delta-plus", "scheme.integrator=leap-frog", "scheme.density_diffusion=antuono",
                            "particles.dp=0.0125", "particles.h_over_dp=2.5", "fluid.c0=23.5", "time.dt_factor=0.2",
                            "time.end=60"])],
            # scheme.pair_precision: the leap-frog sweep's minute in double and
            # in single precision.
            "single": [(f"delta-plus leap-frog {p} 60 s",
                        ["scheme.name=delta-plus", "scheme.integrator=leap-frog", "scheme.density_diffusion=antuono",
                         "particles.dp=0.0125", "particles.h_over_dp=2.5", "fluid.c0=23.5", "time.dt_factor=0.2",
                         "time.end=60", f"scheme.pair_precision={p}"])
                       for p in ("double", "single")],
            "leap-frog-fourtakas": [(f"delta-plus {i} fourtakas 60 s",
                                     ["scheme.name=delta-plus", f"scheme.integrator={i}",
                                      "scheme.density_diffusion=fourtakas", "particles.dp=0.0125",
                                      "particles.h_over_dp=2.5", "fluid.c0=23.5", "time.dt_factor=0.2", "time.end=60"])
                                    for i in ("leap-frog", "symplectic-euler")],
            # Which of the three defaults moves the pressure (20 s).
            "defaults-parts": [
                ("delta-plus h=2.5dp c0=50", ["scheme.name=delta-plus", "particles.dp=0.0125", "particles.h_over_dp=2.5",
                                              "fluid.c0=50", "time.dt_factor=0.1"]),
                ("delta-plus h=2dp c0=auto", ["scheme.name=delta-plus", "particles.dp=0.0125", "particles.h_over_dp=2.0",
                                              "fluid.c0=auto", "time.dt_factor=0.2"]),
            ],
        },
    },
    "reef-a4": {
        "scene": "reef-tank",
        "error": reef_ratios,
        "measure": "Hm0 at W4-W6 over W2's against the finest run (%)",
        "base": ["wave.case=A4", "output.snapshot_interval=0"],
        "sweeps": {
            "full": _grid(["improved", "delta-plus"], [0.01, 0.005, 0.0025], {}),
            # A sqrt(2) ladder that one core runs in an afternoon: 3, 4.2 and 6
            # particle rows over the crown's 0.03 m of water; the dearest first
            # is last. delta-plus at dp = 5 mm is about 2.8 hours on one core,
            # the improved scheme there about twice that.
            "ladder": [(f"{s} dp={dp}", [f"scheme.name={s}", f"particles.dp={dp}"])
                       for dp in (0.01, 0.00707) for s in ("delta-plus", "improved")]
            + [("delta-plus dp=0.005", ["scheme.name=delta-plus", "particles.dp=0.005"])],
            # Single-precision pair terms against the ladder's double rows of
            # the same resolutions (the preview, then dp = 5 mm: about 1.5
            # hours on one free core).
            "single": [(f"delta-plus dp={dp} single", ["scheme.name=delta-plus", f"particles.dp={dp}",
                                                        "scheme.pair_precision=single"]) for dp in (0.01, 0.005)],
            # Longer steps at the preview's dp (delta-plus's default precision,
            # single): against the "single" sweep's dp = 10 mm row (0.2, the
            # scene's factor). About 7 minutes each on two free cores.
            "dt": [(f"delta-plus dp=0.01 dt={f}", ["scheme.name=delta-plus", "particles.dp=0.01",
                                                    f"time.dt_factor={f}"]) for f in (0.25, 0.3)],
            # The deciding run for the longer step: dp = 5 mm at 0.3, against
            # the "single" sweep's dp = 5 mm row (0.2). About an hour on one
            # free core; on 2026-12-25 the health check stopped it at t =
            # 15.2 s (the run-up on the beach), so it has no row.
            "dt5": [("delta-plus dp=0.005 dt=0.3", ["scheme.name=delta-plus", "particles.dp=0.005",
                                                     "time.dt_factor=0.3"])],
        },
        "post": convergence,
    },
}
