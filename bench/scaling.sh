#!/usr/bin/env bash
# Time per ray against scene size: a tessellated sphere of 10^3 .. 10^7 triangles
# (make_sphere.py) filling the view, and, given the Stanford dragon, 1 .. 1,000
# instances of it (8.7 * 10^5 .. 8.7 * 10^8 triangles) on a grid. Each scene is rendered
# by the Whitted integrator at 640x480 (primary and shadow rays) on 2 threads; the time
# per ray is 1 / (rays per second) from --stats. Prints a table and a least-squares fit
# of the time against log10(triangles) per series, and draws docs/images/scaling.png
# when gnuplot is installed (apt-get install gnuplot-nox).
#   bench/scaling.sh [DRAGON.ply] [--max-sphere N] [--png FILE]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
snell="${SNELL:-$root/build/snell}"
dragon="" max_sphere=10000000 png="$root/docs/images/scaling.png"
while [ $# -gt 0 ]; do
  case "$1" in
    --max-sphere) max_sphere="$2"; shift 2 ;;
    --png) png="$2"; shift 2 ;;
    -*) echo "scaling.sh: unknown option $1" >&2; exit 2 ;;
    *) dragon="$(realpath "$1")"; shift ;;
  esac
done
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
measure() {  # scene -> "rays_per_second build_ms"
  local log
  log=$("$snell" render "$1" --width 640 --height 480 --threads 2 --stats --quiet -o "$work/out.png" 2>&1)
  local rate build
  rate=$(echo "$log" | sed -n 's/^rays per second: \([0-9.e+]*\) .*/\1/p')
  build=$(echo "$log" | sed -n 's/^accelerator: .*, build \([0-9.]*\) ms.*/\1/p')
  echo "$rate $build"
}
: > "$work/sphere.dat"
: > "$work/dragon.dat"
echo "| series | triangles | rays per second | ns per ray | build ms |"
echo "|---|---:|---:|---:|---:|"
for ((n = 1000; n <= max_sphere; n *= 10)); do
  tris=$(python3 "$root/bench/make_sphere.py" $n "$work/sphere.ply")
  cat > "$work/sphere.yaml" <<YAML
version: 1
camera: {position: [0, 0.4, 2.6], look_at: [0, 0, 0], fov: 55}
render: {ambient: 1, background: [0.5, 0.6, 0.8]}
lights: [{type: directional, direction: [-1, -2, -1]}]
objects:
  - {type: mesh, file: sphere.ply, material: {color: [0.8, 0.5, 0.3]}}
YAML
  read -r rate build < <(measure "$work/sphere.yaml")
  echo "$tris $rate" >> "$work/sphere.dat"
  awk -v t=$tris -v r=$rate -v b=$build 'BEGIN { printf "| sphere | %d | %.3g | %.1f | %.0f |\n", t, r, 1e9 / r, b }'
done
if [ -n "$dragon" ]; then
  for k in 1 10 100 1000; do
    side=$(python3 -c "import math; print(math.ceil(math.sqrt($k)))")
    {
      echo "version: 1"
      echo "camera: {position: [0, $(python3 -c "print(0.6 * $side + 0.5)"), $(python3 -c "print(0.9 * $side + 0.6)")], look_at: [0, 0, $(python3 -c "print(-0.3 * $side)")], fov: 60}"
      echo "render: {ambient: 1, background: [0.5, 0.6, 0.8]}"
      echo "lights: [{type: directional, direction: [-1, -2, -1]}]"
      echo "definitions:"
      echo "  dragon: {type: mesh, file: \"$dragon\", material: {color: [0.7, 0.6, 0.4]}, transform: [{scale: 4}]}"
      echo "objects:"
      python3 - "$k" "$side" <<'PY'
import sys
k, side = int(sys.argv[1]), int(sys.argv[2])
for i in range(k):
    x, z = i % side - (side - 1) / 2, -(i // side)
    print(f"  - {{type: instance, of: dragon, transform: [{{rotate_y: {(i * 37) % 360}}}, {{translate: [{x}, 0, {z}]}}]}}")
PY
    } > "$work/dragons.yaml"
    read -r rate build < <(measure "$work/dragons.yaml")
    tris=$((871414 * k))
    echo "$tris $rate" >> "$work/dragon.dat"
    awk -v t=$tris -v r=$rate -v b=$build 'BEGIN { printf "| dragon instances | %d | %.3g | %.1f | %.0f |\n", t, r, 1e9 / r, b }'
  done
fi
echo
for s in sphere dragon; do
  [ -s "$work/$s.dat" ] || continue
  # ns per ray = a + b log10(triangles), least squares.
  awk -v s=$s '{ x = log($1) / log(10); y = 1e9 / $2; n++; sx += x; sy += y; sxx += x * x; sxy += x * y }
    END { b = (n * sxy - sx * sy) / (n * sxx - sx * sx); a = (sy - b * sx) / n;
          printf "%s: ns per ray = %.1f + %.1f log10(triangles)\n", s, a, b }' "$work/$s.dat"
done
if command -v gnuplot >/dev/null; then
  plot="'$work/sphere.dat' using 1:(1e9/\$2) with linespoints lw 2 pt 7 title 'tessellated sphere'"
  [ -s "$work/dragon.dat" ] && plot="$plot, '$work/dragon.dat' using 1:(1e9/\$2) with linespoints lw 2 pt 5 title 'instanced dragons'"
  gnuplot <<GP
set terminal png size 720,420
set output '$png'
set logscale x 10
set format x '10^{%L}'
set xlabel 'triangles'
set ylabel 'ns per ray (2 threads)'
set yrange [0:*]
set key left top
set grid
set title 'snell BVH: time per ray against scene size (640x480, primary and shadow rays)'
plot $plot
GP
  echo "wrote $png"
else
  echo "gnuplot not found: no plot (apt-get install gnuplot-nox)"
fi
