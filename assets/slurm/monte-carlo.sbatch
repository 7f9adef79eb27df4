#!/bin/bash
# A Monte Carlo study as a Slurm job array: each task runs its own shard (synseek reads
# SLURM_ARRAY_TASK_ID, _COUNT and _MIN; arrays may start at 0 or 1), then merge once.
#SBATCH --array=1-16
#SBATCH --cpus-per-task=4
synseek sweep monte-carlo sphere --runs "${RUNS:-100000}" --seed 7 --no-record --out shards
# afterwards, once: synseek sweep merge shards/sphere.monte-carlo.shard-*.json --out results
