#!/usr/bin/env bash
#SBATCH --job-name=irvic
#SBATCH --output=irvic-%j.out
# A learner and its actors as one SLURM job: the learner on the job's first
# node, the actors with srun on the others (deploy/launch.sh --slurm).
#   sbatch [--nodes=N ...] deploy/slurm/irvic.sbatch CONFIG --actors K --run-dir DIR [launch.sh options]
# Submit from the repository root (or set IRVIC_ROOT): SLURM runs a copy of
# this script, so its own path says nothing. DIR must be on a filesystem all
# nodes share; it gets the learner's URL (endpoint) and the CURVE keys (keys/).
# Dead actors are restarted; a finished run's job exits with the learner's status.
set -uo pipefail
root="${IRVIC_ROOT:-${SLURM_SUBMIT_DIR:-.}}"
[ -x "$root/deploy/launch.sh" ] || {
  echo "irvic.sbatch: no deploy/launch.sh under $root: submit from the repository root or set IRVIC_ROOT" >&2
  exit 2
}
cd "$root" || exit 2
exec deploy/launch.sh "$@" --slurm
