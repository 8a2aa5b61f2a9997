#!/usr/bin/env bash
# Strong scaling of a distributed render on this machine: one process against MPI jobs
# of 2 and 3 ranks, threads per rank as given; the median of RUNS runs of each, wall
# time of the whole command (start-up, scene load and the final merge included) and the
# render time snell reports. Prints a Markdown table for docs/distributed.md.
#   bench/mpi_scaling.sh [SCENE] [RUNS]    default: scenes/cornell.yaml, 3 runs
set -euo pipefail
cd "$(dirname "$0")/.."
scene=${1:-scenes/cornell.yaml}
runs=${2:-3}
args=(--width 192 --height 192 --samples 64)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
measure() {  # label, command...
  local label=$1; shift
  : > "$tmp/wall"; : > "$tmp/render"
  for _ in $(seq "$runs"); do
    local t0 t1
    t0=$(date +%s.%N)
    "$@" "${args[@]}" -o "$tmp/out.exr" 2> "$tmp/log"
    t1=$(date +%s.%N)
    echo "$t1 - $t0" | bc >> "$tmp/wall"
    sed -n 's/.* in \([0-9.]*\) s on.*/\1/p' "$tmp/log" >> "$tmp/render"
  done
  echo "| $label | $(median < "$tmp/wall") s | $(median < "$tmp/render") s |"
}
echo "| processes x threads | wall | render |"
echo "|---|---:|---:|"
measure "1 x 1" build/snell render "$scene" --threads 1
measure "1 x 2" build/snell render "$scene" --threads 2
measure "2 x 1 (MPI)" mpirun --bind-to none -np 2 build/snell render "$scene" --threads 1
measure "2 x 2 (MPI, oversubscribed)" mpirun --bind-to none -np 2 build/snell render "$scene" --threads 2
measure "3 x 1 (MPI, oversubscribed)" mpirun --bind-to none --oversubscribe -np 3 build/snell render "$scene" --threads 1
