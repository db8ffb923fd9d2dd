#!/bin/bash
# One still as a Slurm job array of tiles: each task renders its band of rows
# (terrell render --tile env) into OUT.tile-X0-X1-Y0-Y1.exr. A pixel's samples depend only on
# the scene, the seed and the pixel, so the assembled image equals the one-process render bit
# for bit, whatever the number of tasks and whichever processor each ran on.
#
# With --checkpoint (and --checkpoint-every SECONDS), a task stopped by Slurm (SIGTERM, on
# preemption or requeue) writes its exact sums; the requeued task resumes from them.
#
#   job=$(sbatch --parsable --array=0-63 deploy/slurm/still-tiles.sbatch SCENE OUT [options...])
#   sbatch --dependency=afterok:$job deploy/slurm/assemble.sbatch SCENE OUT [the same options]
#
#SBATCH --job-name=terrell-tiles
#SBATCH --requeue
#SBATCH --cpus-per-task=16
#SBATCH --output=terrell-tiles-%A_%a.log
set -euo pipefail
scene=$1 out=$2
shift 2
exec "${TERRELL:-terrell}" render "$scene" -o "$out" --tile env --quiet "$@"
