#!/usr/bin/env bash
# The paper-size frame (spheres 256^3 -> 384^2, theta = phi = 45, the default machine) on
# cycle against arch, alternating in one run so both see the same load, with the simulator's
# shortcuts on and off (VRSIM_NO_SHORTCUTS=1). Prints a Markdown table: per configuration the
# median over the rounds of cycle's simulation wall (simulation.wall_s: elaboration to the
# frame's end) and of arch's frame time (render_wall_s, the median of --repeat 3, both cores),
# and their ratio. With OLD_BUILD, each round first runs that build's cycle too (shortcuts on)
# and a last row gives its median and its ratio to BUILD's (docs/benchmarks.md).
#   scripts/bench_paper_frame.sh [BUILD_DIR] [ROUNDS] [OLD_BUILD]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
rounds=${2:-3}
old=${3:-}
vrsim=$build/vrsim
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
frame=(--volume phantom:spheres:256 --theta 45 --phi 45 --quiet)
for r in $(seq "$rounds"); do
  if [ -n "$old" ]; then
    "$old/vrsim" render --engine cycle "${frame[@]}" --out "$out/o.png" --stats "$out/old_$r.json"
  fi
  for sc in on off; do
    env=()
    [ "$sc" = off ] && env=(VRSIM_NO_SHORTCUTS=1)
    env "${env[@]}" "$vrsim" render --engine cycle "${frame[@]}" --out "$out/c.png" \
      --stats "$out/cycle_${sc}_$r.json"
    env "${env[@]}" "$vrsim" render --engine arch "${frame[@]}" --repeat 3 --out "$out/a.png" \
      --stats "$out/arch_${sc}_$r.json"
  done
done
python3 - "$out" "$rounds" "$old" <<'PY'
import json, statistics, sys
d, rounds, old = sys.argv[1], int(sys.argv[2]), sys.argv[3]
print("| shortcuts | cycle simulation wall (s) | arch frame (s) | cycle / arch | system clocks | rounds |")
print("|---|---:|---:|---:|---:|---:|")
for sc in ("on", "off"):
    c = [json.load(open(f"{d}/cycle_{sc}_{r}.json")) for r in range(1, rounds + 1)]
    a = [json.load(open(f"{d}/arch_{sc}_{r}.json")) for r in range(1, rounds + 1)]
    cw = statistics.median(s["simulation"]["wall_s"] for s in c)
    aw = statistics.median(s["render_wall_s"] for s in a)
    print(f"| {sc} | {cw:.2f} | {aw:.3f} | {cw / aw:.1f}x | {c[0]['cycles']} | {rounds} |")
if old:
    o = [json.load(open(f"{d}/old_{r}.json")) for r in range(1, rounds + 1)]
    ow = statistics.median(s["simulation"]["wall_s"] for s in o)
    c = [json.load(open(f"{d}/cycle_on_{r}.json")) for r in range(1, rounds + 1)]
    cw = statistics.median(s["simulation"]["wall_s"] for s in c)
    print(f"| {old}, on | {ow:.2f} | | new / old {cw / ow:.2f} | {o[0]['cycles']} | {rounds} |")
PY
