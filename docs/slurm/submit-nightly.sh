#!/bin/bash
# submit-nightly.sh [SBATCH_OPTIONS...]: tonight's shards as a job array (nightly.sbatch, beside
# this script; the options go to that sbatch, e.g. --array=1-8) and the merge after them, which
# runs even when a task failed or was cancelled (afterany). Run it in the folder holding scenes/.
set -euo pipefail
NIGHT=${NIGHT:-$(date -u +%F)}
array=$(sbatch --parsable --export=ALL,NIGHT="$NIGHT" "$@" "$(dirname "$0")/nightly.sbatch")
array=${array%%;*}
# The shards that finished: a task cancelled or killed while it ran leaves a folder without
# nightly.json; the merge reports the scenes of a missing shard as errors (the shard count is in
# the others' nightly.json)
merge=$(sbatch --parsable --job-name=softik-merge --dependency=afterany:"$array" \
  --wrap "softik nightly --merge nightly-out \$(dirname shards/$NIGHT/*/nightly.json)")
echo "night $NIGHT: array job $array, merge job ${merge%%;*}"
