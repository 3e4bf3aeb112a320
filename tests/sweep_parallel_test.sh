#!/usr/bin/env bash
# A sweep beyond one machine, end to end: the job file run by GNU parallel, merged, equals
# the local sweep's CSV (wall_s, the child's own run time, aside); and the Slurm script's job
# array (its --dry-run, through the tasks' own line selection) runs exactly the job file.
#   tests/sweep_parallel_test.sh VRSIM SOURCE_DIR parallel|slurm
set -euo pipefail
vrsim=$1 src=$2 what=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
# Four rows of the cycle engine: two keys, two views, tiny frames.
sweep=(sweep --set n=8 --set mem_lines=2,3 --views 30:60,200:120.5 --set fifo_depth=4)

case $what in
parallel)
  command -v parallel >/dev/null || fail "GNU parallel is not installed (scripts/install_deps.sh)"
  "$vrsim" "${sweep[@]}" --jobs 2 --out "$tmp/local.csv"
  "$vrsim" "${sweep[@]}" --jobs-file "$tmp/jobs.txt" --rows-dir "$tmp/rows"
  [[ $(wc -l <"$tmp/jobs.txt") == 4 ]] || fail "the job file has $(wc -l <"$tmp/jobs.txt") lines, not 4"
  parallel --will-cite --jobs 2 --joblog "$tmp/joblog" <"$tmp/jobs.txt"
  # The joblog: one line a row, every one exit 0.
  [[ $(awk 'NR > 1 && $7 == 0' "$tmp/joblog" | wc -l) == 4 ]] || fail "joblog: $(cat "$tmp/joblog")"
  # --resume-failed reruns nothing when every job succeeded.
  parallel --will-cite --jobs 2 --joblog "$tmp/joblog" --resume-failed <"$tmp/jobs.txt"
  [[ $(awk 'NR > 1' "$tmp/joblog" | wc -l) == 4 ]] || fail "--resume-failed ran jobs again"
  "$vrsim" sweep --merge "$tmp/rows" --out "$tmp/merged.csv"
  drop_wall() { sed 's/,[^,]*$//' "$1"; }
  [[ $(head -1 "$tmp/local.csv") == *,wall_s ]] || fail "wall_s is not the last column"
  [[ $(wc -l <"$tmp/merged.csv") == 5 ]] || fail "the merged CSV has $(wc -l <"$tmp/merged.csv") lines"
  diff <(drop_wall "$tmp/local.csv") <(drop_wall "$tmp/merged.csv") ||
    fail "the merged CSV differs from the local sweep's"
  # A row lost: the merge says which, writes nothing.
  rm "$tmp/rows/row-000002.json"
  if "$vrsim" sweep --merge "$tmp/rows" --out "$tmp/bad.csv" 2>"$tmp/err"; then fail "merged a partial folder"; fi
  grep -q "lacks 1 of 4 rows (2)" "$tmp/err" || fail "merge message: $(cat "$tmp/err")"
  [[ ! -e $tmp/bad.csv ]] || fail "a partial merge wrote a CSV"
  ;;
slurm)
  "$vrsim" "${sweep[@]}" --jobs-file "$tmp/jobs.txt" --rows-dir "$tmp/rows"
  for max in 1000 3; do
    bash "$src/scripts/sweep_slurm.sh" --jobs-file "$tmp/jobs.txt" --rows-dir "$tmp/rows" \
      --out "$tmp/s.csv" --max-array $max --dry-run >"$tmp/dry.txt"
    # Every task K runs line K + 1, once, across the arrays.
    diff <(sed -n 's/^task [0-9]*: //p' "$tmp/dry.txt") "$tmp/jobs.txt" ||
      fail "--max-array $max: the array's tasks do not run the job file"
    diff <(sed -n 's/^task \([0-9]*\): .*/\1/p' "$tmp/dry.txt") <(seq 0 3) ||
      fail "--max-array $max: task numbers"
    arrays=$(grep -c '^array ' "$tmp/dry.txt")
    [[ $arrays == $(((4 + max - 1) / max)) ]] || fail "--max-array $max: $arrays arrays"
    grep -q "^merge: .* sweep --merge $tmp/rows --out $tmp/s.csv\$" "$tmp/dry.txt" ||
      fail "no merge: $(tail -1 "$tmp/dry.txt")"
  done
  grep -q '^array 0-2 offset 0$' "$tmp/dry.txt" && grep -q '^array 0-0 offset 3$' "$tmp/dry.txt" ||
    fail "arrays of 3: $(grep '^array' "$tmp/dry.txt")"
  # Bad usage: exit 2 and one line.
  set +e
  bash "$src/scripts/sweep_slurm.sh" --jobs-file "$tmp/none.txt" --rows-dir "$tmp/rows" \
    --out "$tmp/s.csv" --dry-run 2>"$tmp/err"
  rc=$?
  set -e
  [[ $rc == 2 && $(wc -l <"$tmp/err") == 1 ]] || fail "missing job file: exit $rc, $(cat "$tmp/err")"
  ;;
*) fail "unknown check '$what'" ;;
esac
echo "ok: $what"
