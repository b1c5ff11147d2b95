#!/bin/sh
# Do two builds give bitwise the same results? Short runs of every scheme
# (the dam break, the reef tank with its wall images, wave maker and gauges,
# the standing wave with the gradient correction; delta-plus on the leap-frog,
# in single precision and with delta-plus's shift), one and two threads, each integrator named
# (delta-plus's default moved from symplectic Euler to the leap-frog on
# 2026-12-22: binaries on either side of that compare), with each binary;
# every row of the CSV files and every dataset of the HDF5 files (snapshots
# and the final checkpoint) must be equal to the bit. Wall times
# and versions live in run.json, which is not compared, and in the
# checkpoint's metadata, compared without them (and its wall-clock times).
#
# Usage: perf/same_bits.sh OLD_BINARY NEW_BINARY [WORK_DIR]
# SAME_BITS_DROPPED="checkpoint.h5:particles/ax ...": datasets a format
# change dropped (or added), compared no further; every other must match.
# SAME_BITS_FLOAT="checkpoint.h5:particles/grad_rho_x_lagged ...": datasets
# one binary holds in float and the other in double, compared rounded to
# float (every other must match as stored).
# SAME_BITS_ADDED="scheme.pair_precision ...": scene keys the newer binary
# added, left out of the checkpoint's recorded parameters (run at the value
# that behaves as before).
# Exit 0 when every run matches, 1 when one differs.
set -eu
old=$1
new=$2
work=${3:-$(mktemp -d)}
here=$(cd "$(dirname "$0")" && pwd)
export OMP_WAIT_POLICY=passive
mkdir -p "$work"

run() {  # run NAME THREADS SCENE KEY=VALUE...
  name=$1 threads=$2 scene=$3
  shift 3
  sets=""
  for kv in "$@"; do sets="$sets --set $kv"; done
  for which in old new; do
    eval bin=\$$which
    # shellcheck disable=SC2086
    "$bin" run "$scene" --quiet --force --threads "$threads" --out "$work/$name-$which" $sets >"$work/$name-$which.log" 2>&1 ||
      { echo "$name: the $which binary failed (see $work/$name-$which.log)"; exit 1; }
  done
  /usr/bin/python3 - "$work/$name-old" "$work/$name-new" "$name" <<'EOF'
import json, os, pathlib, sys
import h5py
a, b, name = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), sys.argv[3]
files = sorted(p.name for p in a.iterdir() if p.suffix in (".csv", ".h5"))
if files != sorted(p.name for p in b.iterdir() if p.suffix in (".csv", ".h5")):
    sys.exit(f"{name}: the runs wrote different files")
def datasets(f):
    out = {}
    f.visititems(lambda k, v: out.__setitem__(k, v[()]) if isinstance(v, h5py.Dataset) else None)
    return out
for fn in files:
    if fn.endswith(".csv"):
        if (a / fn).read_bytes() != (b / fn).read_bytes():
            sys.exit(f"{name}: {fn} differs")
        continue
    with h5py.File(a / fn) as fa, h5py.File(b / fn) as fb:
        da, db = datasets(fa), datasets(fb)
        # A format change that drops datasets names them in SAME_BITS_DROPPED
        # ("file:dataset ..."); the rest must match.
        dropped = set(os.environ.get("SAME_BITS_DROPPED", "").split())
        only = {f"{fn}:{k}" for k in da.keys() ^ db.keys()}
        if only - dropped:
            sys.exit(f"{name}: {fn} holds different datasets ({', '.join(sorted(only - dropped))})")
        for k in da.keys() & db.keys():
            x, y = da[k], db[k]
            if k.split("/")[-1] == "meta":  # the checkpoint's JSON: versions and dates apart
                added = [q.split(".", 1) for q in os.environ.get("SAME_BITS_ADDED", "").split()]
                def strip(m):
                    m = {q: v for q, v in json.loads(bytes(m)).items()
                         if q not in ("code_version", "written") and not q.endswith("wall_seconds")}
                    for section, key in added:  # keys the newer binary added, at their old behaviour
                        m.get("parameters", {}).get(section, {}).pop(key, None)
                    return m
                x, y = json.dumps(strip(x), sort_keys=True), json.dumps(strip(y), sort_keys=True)
            if f"{fn}:{k}" in os.environ.get("SAME_BITS_FLOAT", "").split():
                import numpy
                x, y = numpy.asarray(x, dtype=numpy.float32), numpy.asarray(y, dtype=numpy.float32)
            same = x.tobytes() == y.tobytes() if hasattr(x, "tobytes") else x == y
            if not same:
                sys.exit(f"{name}: {fn}:{k} differs")
print(f"{name}: {len(files)} files bitwise equal ({', '.join(files)})")
EOF
}

scenes=$here/scenes
run dam-break-improved 1 dam-break scheme.name=improved time.end=0.05
run dam-break-conventional 1 dam-break scheme.name=conventional time.end=0.05
run dam-break-delta-plus 2 dam-break scheme.name=delta-plus scheme.integrator=symplectic-euler time.end=0.05
run reef-tank-delta-plus 1 reef-tank scheme.integrator=symplectic-euler settle.time=0.01 time.end=0.03
run reef-tank-delta-plus-2threads 2 reef-tank scheme.integrator=symplectic-euler settle.time=0.01 time.end=0.03
run reef-tank-improved 2 reef-tank scheme.name=improved particles.h_over_dp=1.5 settle.time=0.01 time.end=0.03
# The leap-frog's runs name their pair precision: delta-plus's default on it
# became single on 2026-12-25, so a binary from before and one from after
# compare the same runs.
run reef-tank-leap-frog 2 reef-tank scheme.integrator=leap-frog scheme.pair_precision=double settle.time=0.01 \
  time.end=0.03
run reef-tank-single 2 reef-tank scheme.pair_precision=single settle.time=0.01 time.end=0.03
run dam-break-single 1 dam-break scheme.name=delta-plus scheme.integrator=leap-frog scheme.pair_precision=single \
  time.end=0.05
run reef-tank-anti-clustering 1 reef-tank scheme.integrator=symplectic-euler scheme.shifting=delta-plus \
  settle.time=0.01 time.end=0.03
run reef-tank-leap-frog-anti-clustering 1 reef-tank scheme.integrator=leap-frog scheme.shifting=delta-plus \
  scheme.pair_precision=double settle.time=0.01 time.end=0.03
run standing-wave-corrected 2 "$scenes/standing-wave.toml" scheme.name=delta-plus scheme.gradient_correction=surface \
  scheme.gradient_correction_depth=0.05 time.end=0.05
echo "all runs bitwise equal ($work)"
