#!/bin/bash
# A journey's frames as a Slurm job array: each task renders its contiguous share of the
# frames (terrell animate --task env reads SLURM_ARRAY_TASK_ID/_MIN/_STEP/_COUNT). Finished
# frames are skipped, so a requeued or re-run task does only what is missing; frames are
# written atomically, so a task killed mid-frame leaves no half-written file.
#
#   sbatch --array=0-15 deploy/slurm/journey.sbatch SCENE OUT_DIR [animate options...]
#
# then, once every task is done, the contact sheet and the video (one process, no --task):
#   terrell animate SCENE -o OUT_DIR --sheet 12      (skips every frame, encodes the video)
#   terrell animate SCENE -o OUT_DIR --status        (what is finished, what is missing)
#
#SBATCH --job-name=terrell-journey
#SBATCH --requeue
#SBATCH --cpus-per-task=16
#SBATCH --output=terrell-journey-%A_%a.log
set -euo pipefail
scene=$1 out=$2
shift 2
exec "${TERRELL:-terrell}" animate "$scene" -o "$out" --task env --quiet "$@"
