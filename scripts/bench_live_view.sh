#!/usr/bin/env bash
# Frame times of the live view on this machine's GL (llvmpipe here): the live raycast alone
# (exact and hardware-filtered volume reads) at 512^2 and 1024^2 per eye for the default scene
# and, given a volume, the VTK reference scene; and the teaching-scene view (1024x768) with 16x16,
# 32x32 and 48x48 virtual screens and a ~10^5-sample one (64x64 at step 0.5 voxels: 98k visible
# sample spheres on the bundled MRI). Prints medians of N frames; asserts nothing.
# --geometry: instead, the teaching scene's geometry alone for those four screens (no live
# volume; the camera moving a little every frame, so the per-view culling runs each time), through
# the gated benchmark in tests/engine/test_teaching_scene.cpp (TeachingSceneBench): median and min
# wall time, and the CPU time of all threads, which a busy machine disturbs less.
#
#   scripts/bench_live_view.sh [--frames N] [--engine PATH/engine256x256x128.u8.raw] [--vvrt PATH]
#   scripts/bench_live_view.sh --geometry [--frames N] [--build DIR]   (DIR: default build/release)
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
frames=5
engine=""
vvrt="$repo/build/release/vvrt"
geometry=0
build="$repo/build/release"
while [ $# -gt 0 ]; do
  case "$1" in
    --frames) frames="${2:?}"; shift 2 ;;
    --engine) engine="${2:?}"; shift 2 ;;
    --vvrt) vvrt="${2:?}"; shift 2 ;;
    --geometry) geometry=1; shift ;;
    --build) build="${2:?}"; shift 2 ;;
    *) echo "bench_live_view.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
if [ "$geometry" = 1 ]; then
  bench="$build/tests/engine_test_teaching_scene"
  [ -x "$bench" ] || { echo "bench_live_view.sh: $bench is not built" >&2; exit 1; }
  VVRT_TEACHING_BENCH="16:1 32:1 48:1 64:0.5" VVRT_TEACHING_BENCH_FRAMES="$frames" \
    "$bench" --gtest_filter='TeachingSceneBench.*' 2>/dev/null | grep '^bench '
  exit 0
fi
[ -x "$vvrt" ] || { echo "bench_live_view.sh: $vvrt is not built (scripts/build.sh)" >&2; exit 1; }
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

ms() { python3 -c "import json,sys; print('%.1f' % json.load(open(sys.argv[1]))['render_ms'])" "$1"; }
row() {  # label, then vvrt render arguments
  local label="$1"; shift
  "$vvrt" render "$@" --frames "$frames" --out "$out/x.png" --stats "$out/s.json" >/dev/null 2>&1
  printf '%-56s %8s ms\n' "$label" "$(ms "$out/s.json")"
}

echo "live view, median of $frames frames ($("$vvrt" render --backend gl --size 8x8 --volume builtin:sphere --out "$out/i.png" 2>/dev/null | sed 's/.* on //; s/)$//'))"
for size in 512x512 1024x1024; do
  row "default scene $size, gl exact" --backend gl --gl-filter exact --size "$size"
  row "default scene $size, gl hardware" --backend gl --gl-filter hardware --size "$size"
  row "default scene $size, cpu tracer" --backend cpu --size "$size"
  if [ -n "$engine" ]; then
    ref=(--volume "$engine" --dims 256,256,128 --dtype uint8 --tf "$repo/../shared/bench/tf_engine_like.json"
         --lighting off --background 0.68,0.68,0.68 --step 1 --ert on --cutoff 0.99
         --eye 2.153,1.507,1.226 --target 0,0,0 --up 0,0,1 --fov 30 --size "$size")
    row "VTK reference scene $size, gl exact" "${ref[@]}" --backend gl --gl-filter exact
    row "VTK reference scene $size, gl hardware" "${ref[@]}" --backend gl --gl-filter hardware
  fi
done
base="$out/scene.json"
"$vvrt" render --save-scene "$base" --size 8x8 --out "$out/t.png" >/dev/null 2>&1
for screen in 16:1 32:1 48:1 64:0.5; do
  side="${screen%%:*}"; step="${screen##*:}"
  python3 - "$base" "$out/scene$side.json" "$side" "$step" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["virtual_screen"]["width"] = s["virtual_screen"]["height"] = int(sys.argv[3])
s["render"]["step"] = float(sys.argv[4])
json.dump(s, open(sys.argv[2], "w"))
PY
  label="scene view, ${side}x${side} virtual screen"
  [ "$step" = 1 ] || label="$label, step $step"
  # The saved scene's backend is the render default (cpu: Embree's teaching scene, issue 14);
  # the live view is GL, so say it.
  row "$label, 1024x768" --scene "$out/scene$side.json" --view scene --backend gl --size 1024x768
done
