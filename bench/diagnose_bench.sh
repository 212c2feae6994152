#!/usr/bin/env bash
# make bench (run by bench/run.sh): the wall time of `boomsim diagnose` on 20 s release
# tests recorded at 1 kHz on the default scene, every candidate of the library, as many
# child processes as processors. The recordings are synthetic, with sensor noise,
# offsets, a time shift and a release amplitude 4 % off:
#   1. the frame friction the model lacks (the roll: the frame damper's LVDT, the tip's
#      vertical), the wing pulled down by 20 N;
#   2. rubber springs hardening 1.5 times the model's cubic term (the yaw: the rubber
#      LVDT, the tip's horizontal), the wing pulled back by 100 N.
# Target: at most 60 s each on this machine. Figures only; nothing here passes or fails.
set -u
boomsim=${1:-build/boomsim}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# bench_case NAME FORCE TRUTH_JSON [--set ...]: synth, diagnose, one paragraph of figures
bench_case() {
    local name=$1 force=$2 truth=$3
    shift 3
    local sets=(--set "test={\"type\": \"release\", \"beam\": \"boom\", \"wing\": \"left\", \"force\": $force, \"duration\": 20}"
                --set 'terrain={"type": "flat"}' "$@")
    local d="$out/$name"
    mkdir -p "$d"
    printf '%s\n' "$truth" > "$d/truth.json"
    if ! "$boomsim" synth "$d/truth.json" -o "$d/rec.csv" "${sets[@]}" --quiet > /dev/null 2>&1; then
        echo "diagnose bench ($name): synth failed"; return
    fi
    /usr/bin/time -f '%e %U %M' -o "$d/time" "$boomsim" diagnose "$d/rec.csv" "${sets[@]}" -o "$d/diag" \
        --no-plots --quiet > /dev/null 2>&1 || { echo "diagnose bench ($name): diagnose failed"; return; }
    python3 - "$name" "$d/diag/report.json" "$d/time" "$(nproc)" "$(cut -d' ' -f1-3 /proc/loadavg)" <<'PY'
import json, sys
name, rep, tf, nproc, load = sys.argv[1:6]
r = json.load(open(rep)); wall, user, rss = open(tf).read().split()
found = "; ".join(f"{f['candidate']} {f['where']}: {f['value']:.4g} {f['unit']}" for f in r["found"]) or "nothing"
print(f"\ndiagnose, {name}: 20 s release test at 1 kHz, default scene, all candidates, {nproc} processes "
      f"(load average {load} after):")
st = r["wall_time_by_stage_s"]
print(f"  wall {float(wall):.1f} s (target 60 s; alignment {st['alignment']:.1f} s, screens {st['screens']:.1f} s, "
      f"candidate fits {st['candidate_fits']:.1f} s), {r['simulations']} simulations, "
      f"{len(r['candidates'])} candidate screens over the rounds, peak memory {int(rss) / 1024:.0f} MB")
print(f"  {float(user):.1f} s of processor time over the processes")
print(f"  error {r['baseline_error_percent']:.2f} % -> {r['final_error_percent']:.2f} % of the recording's SD; found: {found}")
PY
}

bench_case "frame friction missing" "[0, 0, -20]" \
'{"_about": "the default scene'"'"'s frame friction, which the model lacks",
 "set": {"force_elements[7].scale": 1},
 "sensors": ["lvdt_damper", "tip_left_vertical"],
 "noise": {"lvdt_damper": 5e-5, "tip_left_vertical": 5e-4},
 "offset": {"lvdt_damper": 0.0004, "tip_left_vertical": -0.003},
 "time_shift": 0.004, "release_scale": 1.04, "seed": 2}' --set 'force_elements[7].scale=0'

bench_case "hardening rubber springs" "[100, 0, 0]" \
'{"_about": "rubber springs with 1.5 times the model'"'"'s cubic term",
 "set": {"force_elements[0].coefficients[2]": 1.08e8, "force_elements[1].coefficients[2]": 1.08e8},
 "sensors": ["lvdt_rubber", "tip_left_horizontal"],
 "noise": {"lvdt_rubber": 5e-5, "tip_left_horizontal": 5e-4},
 "offset": {"lvdt_rubber": 0.0002, "tip_left_horizontal": 0.002},
 "time_shift": 0.004, "release_scale": 1.04, "seed": 2}'
