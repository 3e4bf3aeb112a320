#!/usr/bin/env bash
# The golden caster's early ray termination and empty-space skipping: brainsmall at 256^2,
# head-on and oblique, each mode with both on (the default), each off alone, and both off,
# alternating in one run. Prints a Markdown table of the median render_wall_s (--repeat 5)
# over the rounds and the speed-up over both off. (docs/benchmarks.md)
#   scripts/bench_golden_accel.sh [BUILD_DIR] [ROUNDS]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
rounds=${2:-1}
brain=/usr/share/doc/libvolpack1-dev/examples/brainsmall.den
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
declare -A margs=([composite]="--mode composite --tf 0,24,1 --gradient-opacity"
                  [surface]="--mode surface --threshold 40" [mip]="--mode mip")
declare -A cargs=([both]="" [no_ert]="--no-early-termination" [no_skip]="--no-skipping"
                  [none]="--no-early-termination --no-skipping")
for r in $(seq "$rounds"); do
  for view in "0 0" "130 75"; do
    set -- $view
    for mode in composite surface mip; do
      for c in both no_ert no_skip none; do
        # shellcheck disable=SC2086
        "$build/vrsim" render --engine golden --volume "$brain" --theta "$1" --phi "$2" \
          --image-size 256 ${margs[$mode]} ${cargs[$c]} --repeat 5 --quiet \
          --out "$out/i.png" --stats "$out/${1}_${2}_${mode}_${c}_$r.json"
      done
    done
  done
done
python3 - "$out" "$rounds" <<'PY'
import json, statistics, sys
d, rounds = sys.argv[1], int(sys.argv[2])
print("| view | mode | both on (ms) | no termination (ms) | no skipping (ms) | both off (ms) | speed-up of both | samples on / off |")
print("|---|---|---:|---:|---:|---:|---:|---:|")
for view in ("0_0", "130_75"):
    for mode in ("composite", "surface", "mip"):
        t = {c: 1e3 * statistics.median(json.load(open(f"{d}/{view}_{mode}_{c}_{r}.json"))["render_wall_s"]
                                         for r in range(1, rounds + 1))
             for c in ("both", "no_ert", "no_skip", "none")}
        n = {c: json.load(open(f"{d}/{view}_{mode}_{c}_1.json"))["samples"] for c in ("both", "none")}
        print(f"| {view.replace('_', ', ')} | {mode} | {t['both']:.1f} | {t['no_ert']:.1f} | "
              f"{t['no_skip']:.1f} | {t['none']:.1f} | {t['none'] / t['both']:.2f}x | "
              f"{n['both']:,} / {n['none']:,} |")
PY
