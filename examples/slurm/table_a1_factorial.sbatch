#!/bin/bash
# The 18,000-case Table A1 factorial (examples/table_a1_factorial.toml) as a Slurm
# array of 16 shards, then one merge job that starts when every shard succeeded.
#
# Submit from the repository root (a folder every node sees):
#   bash examples/slurm/table_a1_factorial.sbatch
# This script submits itself twice: the array (each task runs one shard) and the
# merge, with --dependency=afterok on the array's job id.
#
# Shards: task K of the array runs the cases with id mod SHARDS = K - FIRST into
# out/factorial-shards/K (deasim reads SLURM_ARRAY_TASK_ID, _COUNT and _MIN, so
# FIRST=1 (--array=1-16) and FIRST=0 (--array=0-15) both work). Every task runs with --resume, which
# starts an empty folder afresh and continues an interrupted one: a task killed by its
# time limit or a preemption loses no finished case. After such a failure the merge
# job can never start (afterok): `scancel` it and run this script again; complete
# shards end at once, the others run their missing cases, and a new merge follows.
# (Not `sbatch --array=K` alone: K and N come from the array, and a one-task array is
# shard 1/1, which deasim refuses to resume shard K's folder as.) The merge refuses an
# incomplete shard, naming it.
#
# Results do not depend on the sharding: out/factorial is identical, file for file
# (`diff -r`), to `deasim study examples/table_a1_factorial.toml --out out/factorial
# --threads 1`. A task's interruption message names the shard it ran as
# `--shard K/N`, so the command it prints also works from a shell.

#SBATCH --job-name=deasim-a1

set -euo pipefail
# Every number of the run, in one place (override any of them from the environment:
# `SHARDS=8 CPUS=2 bash examples/slurm/table_a1_factorial.sbatch`).
STUDY=${STUDY:-examples/table_a1_factorial.toml}
SHARDS=${SHARDS:-16}          # array tasks, one shard each
CPUS=${CPUS:-4}               # threads of each task, and of the merge
FIRST=${FIRST:-1}             # the array's first task id: 1 (--array=1-16) or 0
DIR=${DIR:-out/factorial-shards}
OUT=${OUT:-out/factorial}
MEM=${MEM:-1G}                # memory per CPU (a case holds a few MB)
TIME=${TIME:-02:00:00}        # time limit of each task and of the merge
DEASIM=${DEASIM:-deasim}
LAST=$((FIRST + SHARDS - 1))

case "${1:-submit}" in
submit)
    mkdir -p out "$DIR"
    jobid=$(sbatch --parsable --array="$FIRST-$LAST" --cpus-per-task="$CPUS" \
        --mem-per-cpu="$MEM" --time="$TIME" --output="out/slurm-%x-%A_%a.log" "$0" shard)
    # The merge is no array task: its log is named by its own job id.
    sbatch --dependency=afterok:"$jobid" --job-name=deasim-a1-merge \
        --cpus-per-task="$CPUS" --mem-per-cpu="$MEM" --time="$TIME" \
        --output="out/slurm-%x-%j.log" "$0" merge
    echo "submitted array $jobid ($SHARDS tasks, $FIRST-$LAST) and its merge"
    ;;
shard)
    # --resume: a requeued or re-submitted task continues its journal.
    "$DEASIM" study "$STUDY" --shard-from-env --out "$DIR/$SLURM_ARRAY_TASK_ID" \
        --threads "${SLURM_CPUS_PER_TASK:-1}" --quiet --resume
    ;;
merge)
    # Exactly this split's folders (not "$DIR"/*, which would take the stale
    # folders of an earlier split too). --force: a merge job that was itself cut
    # short (time limit, preemption) is run again over its incomplete folder (only
    # files deasim wrote are replaced).
    shards=()
    for k in $(seq "$FIRST" "$LAST"); do shards+=("$DIR/$k"); done
    "$DEASIM" merge "$OUT" "${shards[@]}" --threads "${SLURM_CPUS_PER_TASK:-1}" --quiet --force
    ;;
*)
    echo "usage: $0 [submit|shard|merge]" >&2
    exit 2
    ;;
esac
