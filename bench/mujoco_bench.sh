#!/usr/bin/env bash
# The default scene's boom (2 x 20 segments, both bending axes) as a MuJoCo
# model, timed over as many steps as the whole track, against boomsim's full
# default scene at 20 segments (issue 3, Speed). Figures only; nothing here
# passes or fails. Needs Debian's libmujoco-dev (make bench installs it:
# scripts/install-deps.sh bench); without it, one line says it was skipped.
#   bench/mujoco_bench.sh [BOOMSIM]      (bench/run.sh passes build/boomsim)
set -u
boomsim=${1:-build/boomsim}
case $boomsim in /*) ;; *) boomsim=$PWD/$boomsim ;; esac
cd "$(dirname "$0")/.."
if [ "$(dpkg-query -W -f='${Status}' libmujoco-dev 2>/dev/null)" != "install ok installed" ]; then
    echo "mujoco: libmujoco-dev not installed, skipped"
    exit 0
fi
mkdir -p build
if ! cc -std=c11 -O2 -Wall -Wextra -Werror -o build/mujoco_bench bench/mujoco_bench.c -lmujoco -lcjson -lm; then
    echo "mujoco: bench/mujoco_bench.c did not compile"
    exit 1
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# boomsim's clamped first horizontal and vertical frequencies at 20 segments, for the check
refs=()
if "$boomsim" modes --set 'beams[0].segments=20' --no-mounted -o "$out/modes" >/dev/null 2>"$out/err"; then
    mapfile -t refs < <(python3 - "$out/modes/modes.csv" <<'PY'
import csv, sys
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#"))
        if r["condition"] == "clamped" and r["order"] == "1"]
for plane in ("horizontal", "vertical"):
    print(next(r["frequency_hz"] for r in rows if r["plane"] == plane))
PY
    )
else
    echo "mujoco: boomsim modes failed ($(tail -1 "$out/err")): no boomsim frequencies in the check"
fi

echo "mujoco: machine load before the timing: $(cut -d' ' -f1-3 /proc/loadavg) (1, 5, 15 min), $(nproc) cores"
if ! build/mujoco_bench scenes/kappaun2021.json "${refs[@]}" | tee "$out/mujoco"; then
    echo "mujoco: the MuJoCo run failed"
    exit 1
fi

if ! "$boomsim" run --quiet --no-analyze -o "$out/run" --set 'beams[0].segments=20' >/dev/null 2>"$out/err"; then
    echo "mujoco: boomsim run failed: $(tail -1 "$out/err")"
    exit 1
fi
python3 - "$out/mujoco" "$out/run/summary.json" <<'PY'
import json, re, sys
m = re.search(r"^MuJoCo wall time ([0-9.]+) s .*real-time factor ([0-9.]+)", open(sys.argv[1]).read(), re.M)
s = json.load(open(sys.argv[2]))
print(f"boomsim wall time {s['wall_time_s']:.3f} s, real-time factor {s['realtime_factor']:.2f} "
      f"(default scene, segments 20, {s['simulated_time_s']:.3f} s simulated at step {s['step_s']:g} s)")
print(f"boomsim / MuJoCo real-time factor: {s['realtime_factor'] / float(m.group(2)):.1f}x")
print("  boomsim's wall time includes the whole vehicle (ODE tractor, tires, suspension linkage) over the track and\n"
      "  the static-equilibrium search; MuJoCo's includes only the boom on a sprung base (no vehicle, no tires,\n"
      "  no equilibrium search), so the ratio understates boomsim's advantage on the boom itself.")
PY
