#!/bin/bash
# Joins the shards of tools/slurm/sweep.sbatch once all have succeeded (docs/sweep.md):
#   sbatch --dependency=afterok:<array job id> tools/slurm/merge.sbatch OUT
# writes OUT/sweep.csv, sweep.json, sweep.md and the maps, as the unsharded sweep does.
#SBATCH --job-name=actccs-merge
#SBATCH --time=00:05:00
set -euo pipefail
exec actccs sweep merge "$1" --out "$1"
