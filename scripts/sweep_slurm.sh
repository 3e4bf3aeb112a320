#!/usr/bin/env bash
# Run a vrsim sweep's job file as a Slurm job array, then merge its rows into the CSV.
#
#   build/vrsim sweep --set n=64,128 --views 20 --jobs-file jobs.txt --rows-dir rows/
#   scripts/sweep_slurm.sh --jobs-file jobs.txt --rows-dir rows/ --out sweep.csv [--wait] \
#       [--max-array N] [--dry-run] [-- SBATCH_OPTIONS...]
#
# Task K of the array runs line K + 1 of the job file (a job file longer than the cluster's
# MaxArraySize is split into several arrays, each with its offset); a last job, dependent on
# every array (afterok), runs `vrsim sweep --merge DIR --out FILE.csv` with the vrsim of the
# job file's first line. Each task's log is DIR/slurm-<array>_<task>.log. The job file, DIR
# and vrsim must be on a file system every node sees (the job file's paths are absolute).
#
# --dry-run submits nothing: it prints each array ("array 0-N offset O") and the command
# every task would run ("task K: COMMAND", through the same line selection the tasks use),
# then the merge; ctest sweep_slurm_dry_run compares it with the job file.
# --wait blocks until the merge job ends (sbatch --wait) and exits with its status.
# Exit status: 0 submitted (or printed), 2 bad usage or input, else sbatch's.
set -euo pipefail

usage() { echo "sweep_slurm: $1" >&2; exit 2; }

# The task itself (sbatch runs this script with --task OFFSET FILE): run line
# OFFSET + SLURM_ARRAY_TASK_ID + 1; with VRSIM_SWEEP_DRY=1 print it instead.
if [[ ${1:-} == --task ]]; then
  offset=$2 file=$3
  line=$(sed -n "$((offset + SLURM_ARRAY_TASK_ID + 1))p" "$file")
  [[ -n $line ]] || { echo "sweep_slurm: $file has no line $((offset + SLURM_ARRAY_TASK_ID + 1))" >&2; exit 2; }
  if [[ ${VRSIM_SWEEP_DRY:-} == 1 ]]; then
    printf 'task %d: %s\n' "$((offset + SLURM_ARRAY_TASK_ID))" "$line"
    exit 0
  fi
  exec bash -c "$line"
fi

jobs_file="" rows_dir="" out="" dry=0 wait=0 max_array=""
sbatch_opts=()
while [[ $# -gt 0 ]]; do
  case $1 in
    --jobs-file) jobs_file=${2:?}; shift 2 ;;
    --rows-dir) rows_dir=${2:?}; shift 2 ;;
    --out) out=${2:?}; shift 2 ;;
    --max-array) max_array=${2:?}; shift 2 ;;
    --dry-run) dry=1; shift ;;
    --wait) wait=1; shift ;;
    --) shift; sbatch_opts=("$@"); break ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) usage "unknown option '$1' (see --help)" ;;
  esac
done
[[ -n $jobs_file ]] || usage "needs --jobs-file FILE (vrsim sweep ... --jobs-file FILE --rows-dir DIR)"
[[ -n $rows_dir ]] || usage "needs --rows-dir DIR (the job file's)"
[[ -n $out ]] || usage "needs --out FILE.csv"
[[ $out == *.csv ]] || usage "--out must name a .csv file: $out"
[[ -f $jobs_file ]] || usage "job file $jobs_file does not exist"
[[ -d $rows_dir ]] || usage "rows folder $rows_dir does not exist"
[[ -d $(dirname "$out") ]] || usage "cannot write $out: folder $(dirname "$out") does not exist"
lines=$(grep -c '' "$jobs_file" || true)
[[ $lines -gt 0 ]] || usage "job file $jobs_file is empty"
jobs_file=$(realpath "$jobs_file") rows_dir=$(realpath "$rows_dir")
out=$(realpath -m "$out")
self=$(realpath "$0")

# The vrsim that merges: the job file's own (its first word).
eval "first=( $(head -n 1 "$jobs_file") )"
vrsim=${first[0]}
[[ ${first[1]:-} == sweep ]] || usage "$jobs_file is not a vrsim sweep job file"

# Arrays of at most MaxArraySize - 1 tasks (task ids 0..MaxArraySize-1 are allowed).
if [[ -z $max_array ]]; then
  max_array=$(scontrol show config 2>/dev/null | awk '$1 == "MaxArraySize" {print $3 - 1}')
  max_array=${max_array:-1000}
fi
[[ $max_array =~ ^[0-9]+$ && $max_array -ge 1 ]] || usage "--max-array must be a positive number"

merge_cmd="$(printf '%q' "$vrsim") sweep --merge $(printf '%q' "$rows_dir") --out $(printf '%q' "$out")"
ids=()
for ((offset = 0; offset < lines; offset += max_array)); do
  count=$((lines - offset < max_array ? lines - offset : max_array))
  if [[ $dry == 1 ]]; then
    echo "array 0-$((count - 1)) offset $offset"
    for ((t = 0; t < count; t++)); do
      SLURM_ARRAY_TASK_ID=$t VRSIM_SWEEP_DRY=1 bash "$self" --task "$offset" "$jobs_file"
    done
  else
    ids+=("$(sbatch --parsable --job-name=vrsim-sweep --array="0-$((count - 1))" \
      --output="$rows_dir/slurm-%A_%a.log" "${sbatch_opts[@]}" \
      "$self" --task "$offset" "$jobs_file")")
  fi
done
if [[ $dry == 1 ]]; then
  echo "merge: $merge_cmd"
  exit 0
fi
dep=$(IFS=:; echo "${ids[*]%%;*}")
wait_opt=()
[[ $wait == 1 ]] && wait_opt=(--wait)
merge_id=$(sbatch --parsable --job-name=vrsim-sweep-merge --dependency="afterok:$dep" \
  --output="$rows_dir/slurm-merge-%j.log" "${wait_opt[@]}" "${sbatch_opts[@]}" --wrap "$merge_cmd")
echo "submitted arrays ${ids[*]} ($lines tasks) and merge job $merge_id -> $out"
