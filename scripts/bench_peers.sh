#!/usr/bin/env bash
# Issue 15's figures in one run: vvrt against VTK's mappers and what lighting costs, each timed
# interleaved (docs/performance.md quotes these). In order:
#   1. the tracer against vtkFixedPointVolumeRayCastMapper, engine-like scene, 21 rounds
#   2. the same on the MNI T1, 21 rounds
#   3. the live GL path (hardware filter) against vtkOpenGLGPUVolumeRayCastMapper, engine, 11 rounds
#   4. the exact GL path against the GPU mapper, engine, 7 rounds
#   5. lit against unlit on the default scene (the bundled MRI, 512²): the tracer, 11 rounds
#   6. the same on the live GL path and on the exact one, 5 rounds each
# then a summary table. Steps 1-4 are scripts/vtk_compare.sh, 5-6 scripts/bench_lit.py.
#
#   scripts/bench_peers.sh [--vvrt PATH] [--baseline PATH] [--out DIR] [--only 1,2,...]
#
# --baseline PATH: a second vvrt binary (the commit before a change) timed in the same rounds.
# Needs ../shared/bench and its venv (vtk_compare.sh makes it); about 2 minutes on the idle
# 2-core VM (1 min 55 s, 2026-12-24). Prints figures, asserts nothing.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"
vvrt=build/release/vvrt
baseline=""
out=build/bench_peers
only=1,2,3,4,5,6
while [ $# -gt 0 ]; do
  case "$1" in
    --vvrt) vvrt="${2:?--vvrt needs a path}"; shift 2 ;;
    --baseline) baseline="${2:?--baseline needs a path}"; shift 2 ;;
    --out) out="${2:?--out needs a folder}"; shift 2 ;;
    --only) only="${2:?--only needs a list such as 1,5}"; shift 2 ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    *) echo "bench_peers.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[ -x "$vvrt" ] || { echo "bench_peers.sh: $vvrt is not built (scripts/build.sh)" >&2; exit 1; }
mkdir -p "$out"
base=(); [ -z "$baseline" ] || base=(--baseline "$baseline")
wants() { [[ ",$only," == *",$1,"* ]]; }
step() { echo; echo "=== $1 (load average $(cut -d' ' -f1 /proc/loadavg), $(date -u +%H:%M:%S) UTC)"; }

if wants 1; then step "1: tracer vs fixed-point, engine"
  scripts/vtk_compare.sh --scene engine --frames 21 --vvrt "$vvrt" "${base[@]}" --out "$out/cpu_engine"; fi
if wants 2; then step "2: tracer vs fixed-point, MNI T1"
  scripts/vtk_compare.sh --scene mni --frames 21 --vvrt "$vvrt" "${base[@]}" --out "$out/cpu_mni"; fi
if wants 3; then step "3: GL live (hardware) vs VTK GPU, engine"
  scripts/vtk_compare.sh --scene engine --gpu --frames 11 --backend gl --gl-filter hardware --vvrt "$vvrt" \
    "${base[@]}" --out "$out/gl_live"; fi
if wants 4; then step "4: GL exact vs VTK GPU, engine"
  scripts/vtk_compare.sh --scene engine --gpu --frames 7 --backend gl --gl-filter exact --vvrt "$vvrt" \
    "${base[@]}" --out "$out/gl_exact"; fi
if wants 5; then step "5: lit vs unlit, tracer, default scene"
  scripts/bench_lit.py --vvrt "$vvrt" "${base[@]}" --rounds 11 --json "$out/lit_cpu.json"; fi
if wants 6; then step "6: lit vs unlit, GL live and exact, default scene"
  scripts/bench_lit.py --vvrt "$vvrt" "${base[@]}" --backend gl --gl-filter hardware --rounds 5 --json "$out/lit_gl_live.json"
  scripts/bench_lit.py --vvrt "$vvrt" "${base[@]}" --backend gl --gl-filter exact --rounds 5 --json "$out/lit_gl_exact.json"; fi

echo; echo "=== summary (median / min; asked: CPU <= 0.5, GL live <= 0.5, GL exact <= 0.7, lit/unlit <= 1.5)"
python3 - "$out" <<'EOF'
import json, os, sys
out = sys.argv[1]
for name, peer in (("cpu_engine", "fixed"), ("cpu_mni", "fixed"), ("gl_live", "gpu"), ("gl_exact", "gpu")):
    p = os.path.join(out, name, "errors.json")
    if not os.path.exists(p):
        continue
    e = json.load(open(p))
    t = e["timing"][peer]
    vs = e["timing"]["vs"]
    rmse = next(r["rmse"] for r in e["errors"] if r["label"] == "vvrt")
    print("%-10s vvrt %.1f / %.1f ms, vtk %s %.1f / %.1f ms: ratio %.3f / %.3f; vvrt RMSE %.1e" % (
        name, vs["median_ms"], vs["min_ms"], peer, t["median_ms"], t["min_ms"], t["vs_over_this_median"],
        t["vs_over_this_min"], rmse))
for name in ("lit_cpu", "lit_gl_live", "lit_gl_exact"):
    p = os.path.join(out, name + ".json")
    if os.path.exists(p):
        r = json.load(open(p))
        for b, v in r["binaries"].items():
            print("%-12s %-8s lit / unlit %.2fx wall, %.2fx CPU" % (name, b, v["ratio_wall"], v["ratio_cpu"]))
EOF
