#!/usr/bin/env bash
# Time to a given error on caustics: `path`, `bdpt` and `sppm` on scenes/caustics.yaml (or
# SCENE), at 160x100 on 2 threads. A reference comes first (bdpt, REF_SPP samples, default
# 2048, another seed); then each integrator renders at 4, 16, 64 and 256 samples (path
# also at 1024), and the script prints samples, seconds and the RMSE against the
# reference, and the time path and sppm take to reach bdpt's error at 256 samples
# (interpolated in log-log between their runs; past the last run, extrapolated from it
# by error ~ 1/sqrt(time), and marked so). sppm is consistent,
# not unbiased: its error includes the bias of its radii.
# The error is measured over CROP (x0 y0 x1 y1 in pixels; default the glass ball's
# caustic on the table, "45 55 100 85"), away from the paths that only camera paths can
# find (a lamp seen through glass), whose fireflies would swamp any method's error.
#   bench/caustics.sh [SCENE] [REF_SPP] [CROP]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
snell="${SNELL:-$root/build/snell}"
stat="${IMGSTAT:-$root/build/bench/snell-imgstat}"
scene="${1:-$root/scenes/caustics.yaml}"
ref_spp="${2:-2048}"
read -r -a crop <<<"${3:-45 55 100 85}"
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
for integ in path bdpt sppm; do
  spps="4 16 64 256"
  [ "$integ" = path ] && spps="$spps 1024"
  for spp in $spps; do
    t=$(seconds "$snell" render "$scene" "${size[@]}" --integrator $integ --samples $spp \
      -o "$work/$integ-$spp.exr")
    e=$("$stat" "$work/$integ-$spp.exr" "$work/ref.exr" --crop "${crop[@]}" |
      sed -n "s/^rmse //p")
    printf "%-6s %6d %9s %10s\n" $integ $spp "$t" "$e"
    echo "$integ $spp $t $e" >> "$work/table"
  done
done
awk '
  { integ[NR] = $1; t[NR] = $3; e[NR] = $4 }
  $1 == "bdpt" && $2 == 256 { target = $4; tb = $3 }
  END {
    printf "to RMSE %s: bdpt %.2f s", target, tb
    split("path sppm", names, " ")
    for (k = 1; k <= 2; ++k) {
      tp = 0
      for (i = 1; i < NR; ++i)
        if (integ[i] == names[k] && integ[i + 1] == names[k] && e[i] > target && e[i + 1] <= target) {
          f = (log(target) - log(e[i])) / (log(e[i + 1]) - log(e[i]))
          tp = exp(log(t[i]) + f * (log(t[i + 1]) - log(t[i])))
        }
      for (i = 1; i <= NR; ++i)
        if (!tp && integ[i] == names[k] && e[i] <= target) tp = t[i]
      extra = ""
      if (!tp) {
        for (i = 1; i <= NR; ++i) if (integ[i] == names[k]) last = i
        tp = t[last] * (e[last] / target) ^ 2
        extra = ", extrapolated"
      }
      printf ", %s %.2f s (%.1fx bdpt%s)", names[k], tp, tp / tb, extra
    }
    printf "\n"
  }' "$work/table"
