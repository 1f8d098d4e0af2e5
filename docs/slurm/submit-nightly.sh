#!/bin/bash
# submit-nightly.sh [SBATCH_OPTIONS...]: tonight's shards as a job array (nightly.sbatch, beside
# this script; the options go to that sbatch, e.g. --array=1-8) and the merge after them, which
# runs even when a task failed or was cancelled (afterany). Run it in the folder holding scenes/.
set -euo pipefail
NIGHT=${NIGHT:-$(date -u +%F)}
array=$(sbatch --parsable --export=ALL,NIGHT="$NIGHT" "$@" "$(dirname "$0")/nightly.sbatch")
array=${array%%;*}
merge=$(sbatch --parsable --job-name=softik-merge --dependency=afterany:"$array" \
  --wrap "softik nightly --merge nightly-out shards/$NIGHT/*")
echo "night $NIGHT: array job $array, merge job ${merge%%;*}"
