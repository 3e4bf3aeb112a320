#!/usr/bin/env bash
# Install, build and run the main job: the paper's two scenes, images and stats in out/.
#   Figure 7a: a 40^3 volume of several spheres at theta = 45, phi = 45.
#   Figure 7b: a real MRI (VolPack's brainsmall.den head) with no rotation.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
scripts/build.sh build
engines=${VRSIM_ENGINES:-golden arch}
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
echo "run_main: wrote $(ls out/*.png | wc -l) images and their stats into out/"
