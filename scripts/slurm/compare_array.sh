#!/bin/bash
# One comparison suite as a Slurm job array: array task K of M runs shard K/M of the suite into
# $COMPARE_OUT/K (g4motion compare --suite ... --shard K/M --resume), so a task that is killed
# (preempted, out of time, requeued) continues after its last completed problem when it runs again.
#
#   sbatch scripts/slurm/compare_array.sh                     # the defaults below
#   sbatch --array=1-3 --export=ALL,COMPARE_SUITE=12,COMPARE_SHARDS=3 scripts/slurm/compare_array.sh
#   # afterwards (refused, naming the missing shards, if any task did not finish):
#   g4motion compare --merge shards/* --out suite --figures
#
# Environment (sbatch passes the submitting shell's; defaults in brackets):
#   G4MOTION         the g4motion executable [g4motion]
#   COMPARE_SUITE    problems in the suite [100000]       COMPARE_SEED   its seed [7]
#   COMPARE_SHARDS   M, the number of shards: keep it equal to the size of --array [50]
#   COMPARE_METHODS  the --methods list [g4_bezier,screw_bezier,product_bezier,belta_kumar,
#                    zefran_kumar]; "default" for the program's default methods
#   COMPARE_OUT      the directory of the shard directories [shards]
#SBATCH --array=1-50
#SBATCH --cpus-per-task=2
#SBATCH --job-name=g4motion-compare
set -euo pipefail
g4motion=${G4MOTION:-g4motion}
suite=${COMPARE_SUITE:-100000}
seed=${COMPARE_SEED:-7}
shards=${COMPARE_SHARDS:-50}
methods=${COMPARE_METHODS:-g4_bezier,screw_bezier,product_bezier,belta_kumar,zefran_kumar}
out=${COMPARE_OUT:-shards}
k=${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch --array}
if [ "$k" -lt 1 ] || [ "$k" -gt "$shards" ]; then
  echo "compare_array.sh: array task $k is not one of the shards 1..$shards (COMPARE_SHARDS)" >&2
  exit 2
fi
method_args=(--methods "$methods")
if [ "$methods" = default ]; then method_args=(); fi
mkdir -p "$out"
exec "$g4motion" compare --suite "$suite" --seed "$seed" "${method_args[@]}" --shard "$k/$shards" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" --resume --out "$out/$k"
