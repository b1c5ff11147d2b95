#!/usr/bin/python3
"""bench_table.py JSON...: the medians of Google Benchmark runs (perf/bench.sh)
as a markdown table, with each pair pass's and step's share of the machine's
measured peak.

The pair passes are compute-bound: their share of peak is pairs/s times the
flops a pair costs, over the measured peak FLOP/s (BM_PeakFlops, one core,
multiplies and adds on 4-wide registers as the build compiles them, no FMA).
Flops per pair, counted in the source with a division or square root as one
(each costs ten to twenty times more), the candidate test (5 per candidate,
2.8 candidates per pair) included for the passes that search the cells:
"""
import json
import sys

# name prefix -> flops per pair (see the docstring; pair_terms.hpp)
FLOPS_PER_PAIR = {
    "BM_ForcePassImproved": 64,  # 14 candidate tests + 8 kernel + 5 geometry + 9 pressure (5) + 20 viscosity + 2 sum
    "BM_ContinuityPass": 40,  # 14 + 8 + 5 + 11 (v_ab . grad W, m/rho) + 2
    "BM_ContinuityReplay": 18,  # 5 + 11 + 2: the kernel comes from the list
    "BM_ContinuityDiffusionReplay": 38,  # + 20 (delta-SPH term with the renormalised gradient)
    "BM_RenormalisationReplay": 42,  # 5 + 8 (W) + 24 (matrix, 3 gradients) + 5 sums
    "BM_FusedPassConventional": 90,  # 14 + 8 + 5 + 9 + 20 + 18 (laminar) + 11 (continuity) + 5
}


def main(paths):
    rows, peak = [], None
    for p in paths:
        d = json.load(open(p))
        ctx = d["context"]
        for b in d["benchmarks"]:
            if b.get("aggregate_name", "median") != "median":
                continue
            name = b["run_name"]
            if name.startswith("BM_PeakFlops"):
                peak = b["flops_per_s"]
            rows.append((name, b))
    print(f"{ctx.get('cpu', '?')}, commit {ctx.get('commit', '?')}, {ctx.get('date', '?')}; medians")
    if peak:
        print(f"measured peak: {peak / 1e9:.1f} GFLOP/s per core")
    print()
    print("| benchmark | real time | particles/s | pairs/s | pairs per particle | share of one core's peak |")
    print("|---|---|---|---|---|---|")
    for name, b in rows:
        ps = b.get("particles_per_s", b.get("particle_steps_per_s"))
        pairs = b.get("pairs_per_s")
        share = ""
        threads = 2 if "threads:2" in name or name.endswith("/2/real_time") else 1
        for prefix, flops in FLOPS_PER_PAIR.items():
            if pairs and name.startswith(prefix + "/") and peak:
                share = f"{pairs * flops / (peak * threads):.0%}"
        extra = ""
        if "bytes_per_s" in b:
            extra = f"{b['bytes_per_s'] / 1e9:.1f} GB/s"
        if "flops_per_s" in b:
            extra = f"{b['flops_per_s'] / 1e9:.1f} GFLOP/s"
        print(
            f"| {name.replace('/real_time', '')} | {b['real_time']:.3g} {b['time_unit']} | "
            f"{(f'{ps / 1e6:.2f} M' if ps else extra)} | {(f'{pairs / 1e6:.1f} M' if pairs else '')} | "
            f"{b.get('pairs_per_particle', '') and round(b['pairs_per_particle'], 1)} | {share} |"
        )


if __name__ == "__main__":
    main(sys.argv[1:])
