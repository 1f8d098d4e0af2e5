#!/bin/bash
# nightly.sbatch: one array task per shard of tonight's `softik nightly` (docs/nightly.md).
# Submit it with submit-nightly.sh, from the folder that holds scenes/.
#SBATCH --job-name=softik-nightly
#SBATCH --array=1-4
#SBATCH --cpus-per-task=2
#SBATCH --time=00:30:00
NIGHT=${NIGHT:?set NIGHT, e.g. NIGHT=$(date -u +%F)}
# SHARDS: the night's shard count; the array's size unless a task is re-run alone (--array=3)
SHARDS=${SHARDS:-$SLURM_ARRAY_TASK_COUNT}
rc=0
softik nightly scenes/ -o "shards/$NIGHT/$SLURM_ARRAY_TASK_ID" --shard "$SLURM_ARRAY_TASK_ID/$SHARDS" \
  --jobs "$SLURM_CPUS_PER_TASK" --night "$NIGHT" || rc=$?
# A failing scene (exit 1) is a result, not a failed task: the merge reports it. Invalid input (2)
# or a runtime failure (3) fails the task, so squeue and sacct show it.
[ "$rc" -le 1 ] || exit "$rc"
