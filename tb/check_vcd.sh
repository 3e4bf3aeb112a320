#!/usr/bin/env bash
# The waveform test: run an array testbench that writes a VCD, then check that GTKWave's
# vcd2fst reads all of it (its FST, written back as VCD by fst2vcd, declares as many
# variables and ends at the same time) and that every signal the GTKWave save file shows is
# in the dump.
#
#   check_vcd.sh DUMP.vcd SAVEFILE.gtkw COMMAND [ARGS...]   (COMMAND writes DUMP.vcd)
#
# Exit 77 (ctest: skipped) when vcd2fst is missing.
set -euo pipefail
vcd=$1 gtkw=$2
shift 2
if ! command -v vcd2fst >/dev/null; then
  echo "SKIPPED: vcd2fst not found (Debian package gtkwave); the dump is not checked"
  exit 77
fi
mkdir -p "$(dirname "$vcd")"
rm -f "$vcd" "${vcd%.vcd}.fst"
"$@"
[ -s "$vcd" ] || { echo "FAIL: $vcd was not written"; exit 1; }
fst=${vcd%.vcd}.fst
vcd2fst "$vcd" "$fst"
[ -s "$fst" ] || { echo "FAIL: vcd2fst wrote no $fst"; exit 1; }

# Hierarchical names (GTKWave's spelling: scope.scope.name[msb:lsb]) of a VCD's header.
names() {
  awk '/^\$scope/ { scope[++depth] = $3; next }
       /^\$upscope/ { --depth; next }
       /^\$var/ { n = ""; for (i = 1; i <= depth; ++i) n = n scope[i] "."
                  n = n $5; if ($6 ~ /^\[/) n = n $6; print n; next }
       /^\$enddefinitions/ { exit }' "$1"
}
last_time() { grep -a '^#[0-9]' "$1" | tail -n 1; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
names "$vcd" >"$tmp/names"
vars=$(wc -l <"$tmp/names")
[ "$vars" -gt 0 ] || { echo "FAIL: $vcd declares no variables"; exit 1; }
if command -v fst2vcd >/dev/null; then
  back=$tmp/back.vcd
  fst2vcd "$fst" >"$back"
  vars_back=$(names "$back" | wc -l)
  if [ "$vars_back" != "$vars" ] || [ "$(last_time "$back")" != "$(last_time "$vcd")" ]; then
    echo "FAIL: vcd2fst read $vars_back of $vars variables, up to $(last_time "$back")" \
         "of $(last_time "$vcd")"
    exit 1
  fi
fi

# The save file's signals: the lines that are neither directives, flags nor comments.
missing=0
while IFS= read -r sig; do
  if ! grep -qxF -- "$sig" "$tmp/names"; then
    echo "FAIL: $gtkw shows $sig, which $vcd does not hold"
    missing=1
  fi
done < <(grep -v -e '^\[' -e '^@' -e '^-' -e '^\*' "$gtkw" | sed '/^$/d')
[ "$missing" = 0 ] || exit 1
echo "OK: $vcd ($vars variables, $(du -h "$vcd" | cut -f1)) -> $fst ($(du -h "$fst" | cut -f1));" \
     "every signal of $(basename "$gtkw") present"
