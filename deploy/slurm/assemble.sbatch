#!/bin/bash
# Merges the tiles of still-tiles.sbatch into OUT.png and OUT.exr; give it the scene and the
# options the tiles were rendered with (it refuses tiles of anything else, overlaps and
# missing tiles, each in one line).
#
#   sbatch --dependency=afterok:$job deploy/slurm/assemble.sbatch SCENE OUT [options...]
#
#SBATCH --job-name=terrell-assemble
#SBATCH --cpus-per-task=1
#SBATCH --output=terrell-assemble-%j.log
set -euo pipefail
scene=$1 out=$2
shift 2
exec "${TERRELL:-terrell}" assemble "$scene" -o "$out" "$@"
