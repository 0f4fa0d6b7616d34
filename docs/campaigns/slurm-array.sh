#!/usr/bin/env bash
# One mopl benchmark campaign as a Slurm job array: 8 shards of KUKA CABINET's 200 runs, one
# core each. Submit from the folder that holds the `mopl` binary and `results/`:
#
#   jid=$(sbatch --parsable docs/campaigns/slurm-array.sh)
#   sbatch --dependency=afterok:$jid docs/campaigns/slurm-merge.sh
#
#SBATCH --job-name=mopl-kuka-cabinet
#SBATCH --array=0-7
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --output=results/slurm-%A_%a.out
set -euo pipefail

# Slurm numbers the array's tasks 0-7 (from --array) and says how many there are.
./mopl bench kuka_cabinet --runs 200 --timeout 180 --threads 1 \
    --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" \
    --json "results/kuka_cabinet.shard${SLURM_ARRAY_TASK_ID}.json"
