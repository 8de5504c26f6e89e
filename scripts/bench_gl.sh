#!/usr/bin/env bash
# The live GLSL raycaster's speed-accuracy sweep on the VTK reference scene (../shared/bench:
# the engine-like 256x256x128 uint8 volume, tf_engine_like.json, 512x512, unlit), with VTK's
# fixed-point and GPU mappers measured in the same run and drawn as points on its plot:
#   1. vvrt bench --backend gl (the steps and cutoffs; --gl-filter, default hardware)
#   2. scripts/vtk_compare.sh --gpu --backend gl (VTK and vvrt interleaved, step 1, ERT 0.99)
#   3. scripts/plot_bench.py --peers (error against time, one picture)
#
#   scripts/bench_gl.sh [--out DIR] [--runs N] [--frames N] [--gl-filter hardware|exact]
#
# Writes DIR/bench_gl.csv, DIR/bench_gl.png and vtk_compare.sh's files in DIR (default
# build/bench_gl). Needs what vtk_compare.sh needs (the bench venv, which also has matplotlib).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"
out="build/bench_gl"
runs=3
frames=9
filter=hardware
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="${2:?--out needs a folder}"; shift 2 ;;
    --runs) runs="${2:?--runs needs a number}"; shift 2 ;;
    --frames) frames="${2:?--frames needs a number}"; shift 2 ;;
    --gl-filter) filter="${2:?--gl-filter needs hardware or exact}"; shift 2 ;;
    -h|--help) sed -n '2,12p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench_gl.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
vvrt="${VVRT_BIN:-build/release/vvrt}"
[ -x "$vvrt" ] || { echo "bench_gl.sh: $vvrt is not built (scripts/build.sh)" >&2; exit 1; }
mkdir -p "$out"
out="$(cd "$out" && pwd)"
# vtk_compare.sh makes the volume (and the venv) on first use; the sweep reads the same file.
scripts/vtk_compare.sh --gpu --backend gl --gl-filter "$filter" --frames "$frames" --vvrt "$vvrt" --out "$out"
venv="${VTKBENCH_VENV:-$repo/../.venv-vtkbench}"
"$vvrt" bench --backend gl --gl-filter "$filter" --volume "$out/volumes/engine256x256x128.u8.raw" \
  --dims 256,256,128 --dtype uint8 --tf "${VVRT_SHARED:-$repo/../shared}/bench/tf_engine_like.json" \
  --lighting off --opacity-correction on --background 0.68,0.68,0.68 \
  --eye 2.153,1.507,1.226 --target 0,0,0 --up 0,0,1 --fov 30 --sizes 512x512 --runs "$runs" \
  --csv "$out/bench_gl.csv"
"$venv/bin/python" scripts/plot_bench.py "$out/bench_gl.csv" -o "$out/bench_gl.png" --peers "$out/errors.json" \
  --title "VTK reference scene, 512x512, vvrt GL ($filter reads) against VTK, $(uname -m) $(nproc) cores"
