#!/bin/bash
# One shard of an `actccs sweep` per array task (docs/sweep.md):
#   sbatch --array=1-N [--cpus-per-task=C] tools/slurm/sweep.sbatch OUT [sweep options...]
# Task I of N runs the cells with index % N == I-1 into OUT/shard-I-of-N.csv, on as many
# threads as the task has CPUs. `actccs` must be on the PATH the job inherits.
#SBATCH --job-name=actccs-sweep
#SBATCH --time=00:30:00
set -euo pipefail
out=$1
shift
exec actccs sweep --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" \
    --jobs "${SLURM_CPUS_PER_TASK:-1}" --quiet --out "$out" "$@"
