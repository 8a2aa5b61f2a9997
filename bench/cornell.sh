#!/usr/bin/env bash
# The Cornell box against Blender's Cycles (Debian's `blender`), same machine, same run:
#   bench/cornell.sh MESH_DIR [SIZES] [SPP] [REF_SPP]
# MESH_DIR: Cornell's cbox_*.obj (mitsuba-data's scenes/cbox/meshes). For each size
# (default "256 512"): Cycles and snell at SPP samples (default 64), 8 bounces, 2
# threads, box filter, no denoising, no clamping: wall time and samples per second of
# each (Cycles' own sampling time, from its log; snell's render time); then the means
# of both against a Cycles reference of REF_SPP samples (default 1024), the RMSE of each
# against its own renderer's reference (its noise: two renderers' images also differ by
# how they triangulate the box's non-planar quads) and against Cycles', and snell's RMSE
# when it gets the time Cycles took (--time-limit). Prints a Markdown table.
set -euo pipefail
cd "$(dirname "$0")/.."
mesh_dir=${1:?usage: bench/cornell.sh MESH_DIR [SIZES] [SPP] [REF_SPP]}
sizes=${2:-"256 512"}
spp=${3:-64}
ref_spp=${4:-1024}
out=${OUT:-build/bench-cornell}
mkdir -p "$out"
snell=build/snell
stat=build/bench/snell-imgstat
# The scene's materials are written into the Cycles script; check they agree.
for m in "0.738, 0.7362, 0.7351" "0.4722, 0.0472, 0.0488" "0.0879, 0.3983, 0.0845" \
         "17.199, 11.4715, 3.0445"; do
  grep -q "$m" scenes/cornell.yaml || { echo "scenes/cornell.yaml lacks $m" >&2; exit 1; }
  grep -q "$m" bench/cycles/cornell.py || { echo "cornell.py lacks $m" >&2; exit 1; }
done
cycles() {  # size samples threads seed out.exr -> prints seconds of sampling
  blender -b --factory-startup -P bench/cycles/cornell.py -- "$mesh_dir" "$5" "$1" "$2" 8 "$3" "$4" \
    > "$out/cycles.log" 2>&1
  # "Time:MM:SS.ss" of the first and the last sample lines.
  python3 - "$out/cycles.log" <<'PY'
import re, sys
lines = [l for l in open(sys.argv[1]) if "| Sample " in l]
def t(l):
    m = re.search(r"Time:(\d+):(\d+\.\d+)", l)
    return int(m.group(1)) * 60 + float(m.group(2))
print("%.3f" % (t(lines[-1]) - t(lines[0])))
PY
}
snell_time() {  # size samples out.exr [extra args] -> seconds
  "$snell" render scenes/cornell.yaml --width "$1" --height "$1" --samples "$2" --threads 2 \
    -o "$3" "${@:4}" 2>&1 | sed -n 's/.* in \([0-9.]*\) s on.*/\1/p'
}
echo "| size | spp | Cycles s | snell s | Cycles samples/s | snell samples/s | snell/Cycles | snell's mean vs Cycles' reference (R G B) | Cycles' mean vs its reference | RMSE snell (own ref; Cycles' ref) | RMSE Cycles (own ref) | RMSE snell at Cycles' time (own ref) |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
for size in $sizes; do
  ref="$out/ref_$size.exr"
  sref="$out/sref_$size.exr"
  if [ ! -f "$ref" ]; then cycles "$size" "$ref_spp" 2 7 "$ref" > /dev/null; fi
  if [ ! -f "$sref" ]; then snell_time "$size" "$ref_spp" "$sref" --seed 99 > /dev/null; fi
  # Interleaved: Cycles, snell, Cycles, snell; the medians of two are their means.
  c1=$(cycles "$size" "$spp" 2 1 "$out/c_$size.exr"); s1=$(snell_time "$size" "$spp" "$out/s_$size.exr")
  c2=$(cycles "$size" "$spp" 2 1 "$out/c_$size.exr"); s2=$(snell_time "$size" "$spp" "$out/s_$size.exr")
  ct=$(python3 -c "print(($c1 + $c2) / 2)"); st=$(python3 -c "print(($s1 + $s2) / 2)")
  px=$((size * size * spp))
  "$snell" render scenes/cornell.yaml --width "$size" --height "$size" --time-limit "$ct" \
    --samples 1000000 --threads 2 -o "$out/st_$size.exr" --quiet
  sm=$("$stat" "$out/s_$size.exr" "$ref" | sed -n 's/relative mean difference //p')
  cm=$("$stat" "$out/c_$size.exr" "$ref" | sed -n 's/relative mean difference //p')
  sr="$("$stat" "$out/s_$size.exr" "$sref" | sed -n 's/rmse //p'); $("$stat" "$out/s_$size.exr" "$ref" | sed -n 's/rmse //p')"
  cr=$("$stat" "$out/c_$size.exr" "$ref" | sed -n 's/rmse //p')
  tr=$("$stat" "$out/st_$size.exr" "$sref" | sed -n 's/rmse //p')
  python3 - "$size" "$spp" "$ct" "$st" "$px" "$sm" "$cm" "$sr" "$cr" "$tr" <<'PY'
import sys
size, spp, ct, st, px, sm, cm, sr, cr, tr = sys.argv[1:]
ct, st, px = float(ct), float(st), int(px)
print("| %s | %s | %.2f | %.2f | %.3g | %.3g | %.2fx | %s | %s | %s | %s | %s |" % (
    size, spp, ct, st, px / ct, px / st, ct / st, sm, cm, sr, cr, tr))
PY
done
