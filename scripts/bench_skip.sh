#!/bin/sh
# The skipping options' frame times (docs/benchmarks.md, "Skipping what a scene does not
# need"): each scene through the cycle engine with each of --skip none, bypass, space,
# space+bypass, space+ert+bypass; one markdown row a scene and option.
# Usage: scripts/bench_skip.sh [BUILD_DIR] > table.md   (SKIPS="none space" to choose options,
# SCENES=pattern to run only the scenes whose name matches)
set -eu
B=${1:-build}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
BRAIN=/usr/share/doc/libvolpack1-dev/examples/brainsmall.den
echo "| scene | view (T:P) | mode | skip | system clocks | frame ms | f/s | mem accesses read | columns read | samples | shade jobs | passes skipped | planes skipped | rays stopped (ert) |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
run() {  # name volume mode extra view
  case "$1" in ${SCENES:-*}) ;; *) return ;; esac
  for s in ${SKIPS:-none bypass space space+bypass space+ert+bypass}; do
    "$B/vrsim" render --engine cycle --volume "$2" --mode "$3" $4 --theta "${5%:*}" --phi "${5#*:}" \
      --skip "$s" --out "$T/i.png" --stats "$T/s.json"
    python3 - "$T/s.json" "$1" "$5" "$3" "$s" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
print(f"| {sys.argv[2]} | {sys.argv[3]} | {sys.argv[4]} | {sys.argv[5]} | {j['cycles']} | "
      f"{j['frame_time_ms']:.2f} | {j['fps']:.1f} | {j['mem_accesses_read']} | {j['columns_read']} | "
      f"{j['samples']} | {j['shade_jobs']} | {j['skip_passes_skipped']} | {j['skip_planes_skipped']} | {j['ert_rays_stopped']} |")
PY
  done
}
for v in 45:45 0:0 130:75; do run "spheres 256^3" phantom:spheres:256 surface "" $v; done
for v in 45:45 130:75; do run "box 256^3" phantom:box:256 surface "" $v; done
for v in 45:45 130:75; do run "Shepp-Logan 256^3" phantom:shepp-logan:256 surface "--threshold 60" $v; done
for v in 0:0 45:45 130:75; do run "brainsmall" "$BRAIN" composite "--tf 24,96,0.2" $v; done
