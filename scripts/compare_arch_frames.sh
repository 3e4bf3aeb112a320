#!/usr/bin/env bash
# Two builds of tb/bench/arch_frames against each other: every image hash and every counter
# (arch_frames prints a hash of each) of brainsmall and the phantoms in every mode, over the
# option sets the arch shortcut distinguishes, with the simulator's shortcuts on and off
# (VRSIM_NO_SHORTCUTS=1). A speed change of arch must leave them all as they were.
#
#   scripts/compare_arch_frames.sh OLD_ARCH_FRAMES NEW_ARCH_FRAMES [--quick]
#
# --quick leaves out the sweep of 112 views at 64^2. Exit 0 when all agree, 1 when one
# differs (printed), 2 on bad usage.
set -euo pipefail
[[ $# -ge 2 && -x $1 && -x $2 ]] || { echo "compare_arch_frames: need two arch_frames binaries" >&2; exit 2; }
A=$1 B=$2 quick=${3:-}
brain=/usr/share/doc/libvolpack1-dev/examples/brainsmall.den
[[ -f $brain ]] || { echo "compare_arch_frames: no $brain" >&2; exit 2; }
modes=(--modes surface,composite,mip --threshold 40 --tf 0,24,1 --gradient-opacity)
runs=(
  "--volume $brain --size 256 --views 0:0,130:75,45:45 ${modes[*]}"
  "--volume $brain --size 256 --views 0:0,130:75 --modes composite --tf 10,60,0.5"
  "--volume $brain --size 256 --views 0:0,130:75 ${modes[*]} --skip 3"
  "--volume $brain --size 128 --views 0:0,130:75,20:110 --modes surface,composite,mip --threshold 80 --tf 0,24,1 --gradient-opacity --paper-pe"
  "--volume $brain --size 128 --views 0:0,130:75 ${modes[*]} --slots 1"
  "--volume $brain --size 128 --views 0:0,130:75 ${modes[*]} --slots 3"
  "--volume $brain --size 128 --views 0:0,130:75,60:10 ${modes[*]} --accuracy 1"
  "--volume $brain --size 128 --views 0:0,130:75 ${modes[*]} --accuracy 2"
  "--volume $brain --size 128 --views 0:0,130:75 ${modes[*]} --accuracy 3 --skip 2 --slots 3"
  "--volume $brain --size 128 --views 0:0,130:75 ${modes[*]} --skip 1"
  "--volume $brain --size 128 --views 0:0,130:75 ${modes[*]} --skip 2"
  "--volume phantom:spheres:40 --size 64 --views 0:0,45:45,130:75 --modes surface,composite,mip --threshold 100 --tf 20,200,0.3 --skip 3"
  "--volume phantom:shepp-logan:40 --size 64 --views 0:0,45:45,130:75 --modes surface,composite,mip --threshold 100 --tf 20,200,0.9 --gradient-opacity"
  "--volume phantom:box:40 --size 64 --views 0:0,45:45,130:75 --modes surface,composite,mip --threshold 100 --tf 0,255,1 --gradient-opacity --skip 3"
)
if [[ $quick != --quick ]]; then
  views=$(python3 -c "print(','.join(f'{t}:{p}' for t in range(0, 360, 23) for p in (0, 7, 41, 90, 123, 155, 180)))")
  for opt in "" "--skip 3" "--slots 3" "--slots 1" "--accuracy 3" "--paper-pe"; do
    runs+=("--volume $brain --size 64 --views $views ${modes[*]} $opt")
  done
fi
n=0 fail=0
for line in "${runs[@]}"; do
  for env in "" "VRSIM_NO_SHORTCUTS=1"; do
    # shellcheck disable=SC2086
    oa=$(env $env "$A" $line 2>&1 | sed 's/  [0-9.]* ms//') || true
    # shellcheck disable=SC2086
    ob=$(env $env "$B" $line 2>&1 | sed 's/  [0-9.]* ms//') || true
    n=$((n + $(grep -c ' view ' <<<"$ob")))
    if [[ $oa != "$ob" ]] || ! grep -q ' view ' <<<"$ob"; then
      echo "differs [${env:-shortcuts on}]: $line"
      diff <(echo "$oa") <(echo "$ob") | head -20 || true
      fail=$((fail + 1))
    fi
  done
done
echo "compare_arch_frames: $n frames compared, $fail runs differ"
[[ $fail -eq 0 ]]
