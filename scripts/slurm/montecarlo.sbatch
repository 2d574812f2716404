#!/bin/bash
#SBATCH --job-name=asvnav-montecarlo
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
#SBATCH --output=%x-%A_%a.log
# A sharded Monte Carlo study on Slurm (docs/evaluation.md, "Sharded studies"): a job array of
# N shards, task K running `asvnav montecarlo ARGS --shard K/N --out OUT/shard-K`, then a merge
# job that starts when every task has succeeded (afterok) and writes the study to OUT/study.
#
# On the login node (not through sbatch), with OUT on the cluster's shared file system:
#   scripts/slurm/montecarlo.sbatch N OUT -- ARGS...
# submits both jobs; pass sbatch options (partition, account, time) in SBATCH_ARGS, e.g.
#   SBATCH_ARGS="--partition=short --time=01:00:00" scripts/slurm/montecarlo.sbatch 20 ...
# ARGS: those of asvnav montecarlo without --shard and --out. Each shard runs on
# --cpus-per-task threads unless ARGS has --threads. ASVNAV names the program
# (default: asvnav on PATH). Shards whose OUT/shard-K/partial.bin exists are not submitted
# again: after a failed or cancelled task, the same command runs the missing shards and merges.
set -euo pipefail
asvnav="${ASVNAV:-asvnav}"

if [ -z "${SLURM_JOB_ID:-}" ]; then # submit
  if [ $# -lt 3 ] || [ "$3" != "--" ]; then
    sed -n '6,17p' "$0" | sed 's/^# \{0,1\}//' >&2
    exit 2
  fi
  n="$1"
  case "$n" in
  '' | *[!0-9]* | 0) echo "montecarlo.sbatch: N '$n' is not a positive integer" >&2; exit 2 ;;
  esac
  mkdir -p "$2"
  out="$(cd "$2" && pwd)"
  shift 3
  todo=""
  for ((k = 0; k < n; k++)); do
    [ -f "$out/shard-$k/partial.bin" ] || todo="${todo:+$todo,}$k"
  done
  dep=()
  # shellcheck disable=SC2086 # SBATCH_ARGS are words
  if [ -n "$todo" ]; then
    jid=$(ASVNAV="$asvnav" sbatch --parsable --export=ALL --chdir="$out" ${SBATCH_ARGS:-} \
      --array="$todo" "$0" shard "$n" "$out" -- "$@")
    jid="${jid%%;*}"
    echo "montecarlo.sbatch: shards $todo of $n: job array $jid" >&2
    dep=(--dependency="afterok:$jid")
  fi
  # shellcheck disable=SC2086
  mid=$(ASVNAV="$asvnav" sbatch --parsable --export=ALL --chdir="$out" ${SBATCH_ARGS:-} \
    --cpus-per-task=1 --job-name=asvnav-montecarlo-merge --output=%x-%j.log "${dep[@]}" \
    "$0" merge "$n" "$out" -- "$@")
  echo "montecarlo.sbatch: merge: job ${mid%%;*} (into $out/study)" >&2
  exit 0
fi

mode="$1"
n="$2"
out="$3"
shift 4 # mode N OUT --
if [ "$mode" = shard ]; then
  k="$SLURM_ARRAY_TASK_ID"
  threads=(--threads "${SLURM_CPUS_PER_TASK:-1}")
  for a in "$@"; do [ "$a" != --threads ] || threads=(); done
  exec "$asvnav" montecarlo "$@" "${threads[@]}" --shard "$k/$n" --out "$out/shard-$k"
fi
shards=()
for ((k = 0; k < n; k++)); do shards+=("$out/shard-$k"); done
keep=()
for a in "$@"; do
  case "$a" in --no-figures | --quiet) keep+=("$a") ;; esac
done
exec "$asvnav" montecarlo-merge "${shards[@]}" --out "$out/study" "${keep[@]}"
