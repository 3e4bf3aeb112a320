#!/usr/bin/env bash
# Install, build and run the main job: the paper's two scenes, images and stats in out/.
#   Figure 7a: a 40^3 volume of several spheres at theta = 45, phi = 45.
#   Figure 7b: a real MRI (VolPack's brainsmall.den head) with no rotation.
# Through golden, arch and the clocked cycle engine; then the paper's configuration
# (256^3 -> 384^2 on a 384 x 40 ray array, 20/38/25 MHz) through cycle for its frame time,
# and waveforms of a small frame: the machine (cycle) and every PE (rtl).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
scripts/build.sh build
engines=${VRSIM_ENGINES:-golden arch cycle}
brain=/usr/share/doc/libvolpack1-dev/examples/brainsmall.den
mkdir -p out
build/vrsim phantom --kind spheres --size 40 --out out/spheres40.nrrd
for engine in $engines; do
  for mode in surface composite mip; do
    build/vrsim render --engine "$engine" --volume out/spheres40.nrrd --theta 45 --phi 45 \
      --mode "$mode" --out "out/spheres_${engine}_${mode}.png" \
      --stats "out/spheres_${engine}_${mode}.json"
    build/vrsim render --engine "$engine" --volume "$brain" --theta 0 --phi 0 --threshold 40 \
      --tf 24,96,0.2 --mode "$mode" --out "out/brainsmall_${engine}_${mode}.png" \
      --stats "out/brainsmall_${engine}_${mode}.json"
  done
done
# The paper's configuration: the frame time and rate come from the simulation.
build/vrsim render --engine cycle --volume phantom:spheres:256 --theta 45 --phi 45 \
  --out out/paper256_cycle.png --stats out/paper256_cycle.json
python3 -c 'import json; s = json.load(open("out/paper256_cycle.json")); print("run_main: paper configuration 256^3 -> 384^2: %.2f ms a frame, %.2f frames/s (%d system clocks), simulated in %.1f s" % (s["frame_time_ms"], s["fps"], s["cycles"], s["simulation"]["wall_s"]))'
# Waveforms of a small frame: the machine on 16^3 spheres with a ray array 8 wide (3 passes),
# and every PE (rtl, 14 MB) on 12^3 with a ray array 6 wide (3 passes).
build/vrsim render --engine cycle --volume phantom:spheres:16 --theta 45 --phi 45 --ray-width 8 \
  --out out/spheres16_cycle.png --stats out/spheres16_cycle.json --vcd out/spheres16_cycle.vcd
build/vrsim render --engine rtl --volume phantom:spheres:12 --theta 45 --phi 45 --ray-width 6 \
  --out out/spheres12_rtl.png --stats out/spheres12_rtl.json --vcd out/spheres12_rtl.vcd
echo "run_main: wrote $(ls out/*.png | wc -l) images and their stats, and $(ls out/*.vcd | wc -l) waveforms into out/"
