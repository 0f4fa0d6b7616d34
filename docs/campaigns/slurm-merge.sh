#!/usr/bin/env bash
# Joins the shards of slurm-array.sh into the campaign's report, once they have all succeeded
# (submitted with --dependency=afterok on the array).
#
#SBATCH --job-name=mopl-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:05:00
#SBATCH --output=results/slurm-merge-%j.out
set -euo pipefail

./mopl report merge results/kuka_cabinet.shard*.json --out results/kuka_cabinet.json
