#!/usr/bin/env bash
# OpenImageIO's idiff as a pass/fail gate between arch and golden at one view: the paper's
# Figure 7a scene (spheres 40^3, theta = phi = 45, surface). The gate must pass arch's image
# and fail a wrong one (golden mirrored left-right, a blank image).
#   tests/idiff_gate_test.sh VRSIM
# Thresholds, measured (2026-12-16, `idiff -fail 0.1` on arch against golden, spheres 40^3,
# surface): 4.69% of the pixels differ by more than 0.1 (25 grey levels) at 45:45, and
# 4.58 / 4.72 / 5.28% at 30:60, 200:120, 120:30; the largest difference is 0.67 (a sphere's
# silhouette pixel). So -failpercent 6 and -hardfail 0.9. Golden mirrored differs in 13.4% at
# 45:45; a view 10 degrees off in 4 to 8% (so this gate catches gross errors only: the RMSE
# bounds of arch_accuracy_test and machine_tb hold the fine ones).
set -euo pipefail
vrsim=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
command -v idiff >/dev/null || fail "idiff (openimageio-tools) is not installed"
view=(--volume phantom:spheres:40 --theta 45 --phi 45 --quiet)
"$vrsim" render "${view[@]}" --engine arch --out "$tmp/arch.png"
"$vrsim" render "${view[@]}" --engine golden --out "$tmp/golden.png"
gate=(-fail 0.1 -failpercent 6 -hardfail 0.9 -warn 0.1 -warnpercent 6)
idiff "${gate[@]}" "$tmp/arch.png" "$tmp/golden.png" >"$tmp/idiff.txt" || fail "idiff fails arch against golden (exit $?)"
# The gate can fail: a mirrored image and a blank one.
oiiotool "$tmp/golden.png" --flop -o "$tmp/mirrored.png"
oiiotool "$tmp/golden.png" --mulc 0 -o "$tmp/blank.png"
for wrong in mirrored blank; do
  if idiff "${gate[@]}" "$tmp/$wrong.png" "$tmp/golden.png" >/dev/null; then
    fail "idiff passes a $wrong image"
  fi
done
echo "ok: idiff passes arch against golden and fails a mirrored and a blank image"
