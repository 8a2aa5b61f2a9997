#!/usr/bin/env bash
# Time to a given error on caustics: `path` against `bdpt` on scenes/caustics.yaml (or
# SCENE), at 160x100 on 2 threads. A reference comes first (bdpt, REF_SPP samples, default
# 2048, another seed); then each integrator renders at 4, 16, 64 and 256 samples (path
# also at 1024), and the script prints samples, seconds and the RMSE against the
# reference, and the time each takes to reach bdpt's error at 64 samples (path's
# interpolated in log-log between its runs, or "not reached").
#   bench/caustics.sh [SCENE] [REF_SPP]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
snell="${SNELL:-$root/build/snell}"
stat="${IMGSTAT:-$root/build/bench/snell-imgstat}"
scene="${1:-$root/scenes/caustics.yaml}"
ref_spp="${2:-2048}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
size=(--width 160 --height 100 --threads 2 --quiet)
seconds() {  # command... -> wall seconds
  local t0 t1
  t0=$(date +%s.%N)
  "$@"
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }'
}
echo "reference: bdpt, $ref_spp spp, seed 12345"
seconds "$snell" render "$scene" "${size[@]}" --integrator bdpt --samples "$ref_spp" \
  --seed 12345 -o "$work/ref.exr" >/dev/null
printf "%-6s %6s %9s %10s\n" integrator spp seconds rmse
for integ in path bdpt; do
  spps="4 16 64 256"
  [ "$integ" = path ] && spps="$spps 1024"
  for spp in $spps; do
    t=$(seconds "$snell" render "$scene" "${size[@]}" --integrator $integ --samples $spp \
      -o "$work/$integ-$spp.exr")
    e=$("$stat" "$work/$integ-$spp.exr" "$work/ref.exr" | sed -n "s/^rmse //p")
    printf "%-6s %6d %9s %10s\n" $integ $spp "$t" "$e"
    echo "$integ $spp $t $e" >> "$work/table"
  done
done
awk '
  { integ[NR] = $1; t[NR] = $3; e[NR] = $4 }
  $1 == "bdpt" && $2 == 64 { target = $4; tb = $3 }
  END {
    for (i = 1; i < NR; ++i)
      if (integ[i] == "path" && integ[i + 1] == "path" && e[i] > target && e[i + 1] <= target) {
        f = (log(target) - log(e[i])) / (log(e[i + 1]) - log(e[i]))
        tp = exp(log(t[i]) + f * (log(t[i + 1]) - log(t[i])))
      }
    printf "to RMSE %s: bdpt %.2f s, path %s\n", target, tb, tp ? sprintf("%.2f s (%.1fx bdpt)", tp, tp / tb) : "not reached"
  }' "$work/table"
