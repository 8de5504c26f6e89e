#!/usr/bin/env bash
# Our CPU tracer against VTK's ray casters on a reference scene of shared/bench/README.md: the
# engine-like 256x256x128 uint8 volume with tf_engine_like.json (--scene engine, the default) or
# the MNI152 T1 with tf_mni.json (--scene mni), 512x512, step 1, accumulate, early termination at
# 0.99 (VTK always terminates). Times both interleaved with vtk_compare.py, then measures both
# images against OUR converged reference (step 1/16 voxel, no early termination).
#
#   scripts/vtk_compare.sh [--scene engine|mni] [--out DIR] [--frames N] [--gpu] [--threads N] [--vvrt PATH]
#                          [--baseline PATH] [--backend cpu|gl] [--gl-filter hardware|exact] [--warmup N]
#
# Like for like: VTK renders every timed frame in one process after 2 untimed warm-up frames
# (vtk_compare.py), so its frames find the volume, its tables and its image buffers in memory and
# in cache. vvrt runs as one `vvrt render` process per round; with the tracer (--backend cpu) each
# process renders --warmup N untimed frames first (default 1) and then one timed frame, so the
# frame timed is a warm one too. --warmup 0 times a fresh process's first frame (what this script
# did before 2026-12-24), which could pay what VTK's timed frames do not (cold caches, the image's
# first page faults); measured on 2026-12-24 it cost the same CPU time as a warm frame
# (docs/performance.md). Neither side's timed frame counts building its empty-space structure
# (vvrt: prepare_ms, reported apart; VTK: in its warm-up).
#
# --baseline PATH: a second vvrt binary (the commit before a change, say) rendered in every round
# beside --vvrt, the two in alternating order, so before and after are timed interleaved with VTK.
# --backend gl times vvrt's live GLSL raycaster (headless, llvmpipe here) instead of the tracer,
# with --gl-filter's volume reads (default hardware, the live view's); each of its rounds renders
# 3 frames and reports their median (the first draw of a process compiles llvmpipe's variant).
# errors.json then feeds scripts/plot_bench.py --peers, next to `vvrt bench --backend gl`.
#
# Environment: VTKBENCH_VENV (the bench venv; default <repo>/../.venv-vtkbench, created with
# shared/bench/setup.sh when missing), VVRT_SHARED (default <repo>/../shared), VVRT_BIN (default
# build/release/vvrt). Owns nothing but the orchestration; the timing is vtk_compare.py's.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"

out=""
scene_name=engine
frames=15
mappers="fixed"
threads=0
vvrt="${VVRT_BIN:-build/release/vvrt}"
baseline=""
reference_step=0.0625
backend=cpu
gl_filter=hardware
warmup=1
usage() { awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "${BASH_SOURCE[0]}"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --scene) scene_name="${2:?--scene needs engine or mni}"; shift 2 ;;
    --out) out="${2:?--out needs a folder}"; shift 2 ;;
    --frames) frames="${2:?--frames needs a number}"; shift 2 ;;
    --gpu) mappers="fixed,gpu"; shift ;;
    --threads) threads="${2:?--threads needs a number}"; shift 2 ;;
    --vvrt) vvrt="${2:?--vvrt needs a path}"; shift 2 ;;
    --backend) backend="${2:?--backend needs cpu or gl}"; shift 2 ;;
    --gl-filter) gl_filter="${2:?--gl-filter needs hardware or exact}"; shift 2 ;;
    --baseline) baseline="${2:?--baseline needs a path}"; shift 2 ;;
    --warmup) warmup="${2:?--warmup needs a number}"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "vtk_compare.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
case "$scene_name" in
  engine|mni) ;;
  *) echo "vtk_compare.sh: --scene: expected engine or mni, got '$scene_name'" >&2; exit 2 ;;
esac
[ -n "$out" ] || out="build/vtk_compare$([ "$scene_name" = engine ] || echo "_$scene_name")"
[[ "$frames" =~ ^[1-9][0-9]*$ ]] || { echo "vtk_compare.sh: --frames: expected a positive integer, got '$frames'" >&2; exit 2; }
[[ "$threads" =~ ^[0-9]+$ ]] || { echo "vtk_compare.sh: --threads: expected 0 or more, got '$threads'" >&2; exit 2; }
[[ "$warmup" =~ ^[0-9]+$ ]] || { echo "vtk_compare.sh: --warmup: expected 0 or more, got '$warmup'" >&2; exit 2; }
case "$backend" in cpu|gl) ;; *) echo "vtk_compare.sh: --backend: expected cpu or gl, got '$backend'" >&2; exit 2 ;; esac
case "$gl_filter" in hardware|exact) ;; *) echo "vtk_compare.sh: --gl-filter: expected hardware or exact, got '$gl_filter'" >&2; exit 2 ;; esac
# The renderer timed: the tracer (--threads; --warmup untimed frames, then one timed), or the GL
# raycaster (3 frames a round, their median).
if [ "$backend" = gl ]; then
  backend_flags="--backend gl --gl-filter $gl_filter --frames 3"
else
  backend_flags="--threads $threads"
  [ "$warmup" -eq 0 ] || backend_flags="$backend_flags --warmup $warmup"
fi

shared="${VVRT_SHARED:-$repo/../shared}"
bench="$shared/bench"
[ -f "$bench/vtk_compare.py" ] || { echo "vtk_compare.sh: $bench/vtk_compare.py not found (set VVRT_SHARED)" >&2; exit 1; }
[ -x "$vvrt" ] || { echo "vtk_compare.sh: $vvrt is not built (scripts/build.sh, or --vvrt PATH / VVRT_BIN)" >&2; exit 1; }
vvrt="$(cd "$(dirname "$vvrt")" && pwd)/$(basename "$vvrt")"
if [ -n "$baseline" ]; then
  [ -x "$baseline" ] || { echo "vtk_compare.sh: --baseline $baseline is not an executable" >&2; exit 1; }
  baseline="$(cd "$(dirname "$baseline")" && pwd)/$(basename "$baseline")"
  # Both binaries are timed the same way, or not at all.
  if [ "$backend" = cpu ] && [ "$warmup" -gt 0 ] && ! "$baseline" render --help 2>/dev/null | grep -q -- --warmup; then
    echo "vtk_compare.sh: --baseline $baseline has no 'render --warmup' (older than 2026-12-24); pass --warmup 0 to time both binaries' first frames" >&2
    exit 1
  fi
fi

# The bench venv: VTKBENCH_VENV as given, else the checkout's neighbour, created on first use.
if [ -n "${VTKBENCH_VENV:-}" ]; then
  venv="$VTKBENCH_VENV"
  [ -x "$venv/bin/python" ] || { echo "vtk_compare.sh: VTKBENCH_VENV=$venv has no bin/python" >&2; exit 1; }
else
  venv="$repo/../.venv-vtkbench"
  [ -x "$venv/bin/python" ] || "$bench/setup.sh" "$venv"
fi
venv="$(cd "$venv" && pwd)"
py="$venv/bin/python"

mkdir -p "$out"
out="$(cd "$out" && pwd)"
eye=2.153,1.507,1.226; target=0,0,0; up=0,0,1; fov=30; size=512x512; step=1
if [ "$scene_name" = engine ]; then
  dims=256,256,128
  volume="$out/volumes/engine256x256x128.u8.raw"
  tf="$bench/tf_engine_like.json"
  if [ ! -f "$volume" ]; then
    echo "== generating the engine-like volume"
    "$py" "$bench/gen_volumes.py" --only engine --dims 256x256x128 --out "$out/volumes"
  fi
  [ -f "$volume" ] || { echo "vtk_compare.sh: gen_volumes.py did not write $volume" >&2; exit 1; }
  raw=(--dims "$dims" --dtype uint8)
  raw_vs='--dims {dims} --dtype uint8'
else
  volume="$shared/data/mni152_t1_197x233x189_uint8.nii.gz"
  tf="$bench/tf_mni.json"
  [ -f "$volume" ] || { echo "vtk_compare.sh: $volume not found (shared/data)" >&2; exit 1; }
  raw=()
  raw_vs=''
fi

scene=(--volume "$volume" "${raw[@]}" --tf "$tf" --compositing accumulate
       --eye "$eye" --target "$target" --up "$up" --fov "$fov" --size "$size")
# vvrt gets every setting: its default scene (the bundled MRI) has lighting on and a dark
# background, which VTK's comparison scene does not.
ours=(--lighting off --opacity-correction on --background 0.68,0.68,0.68)

# Fail early, with vvrt's own message, if it cannot load the volume.
echo "== checking that vvrt renders the scene"
"$vvrt" render "${scene[@]}" "${ours[@]}" --step "$step" --ert on --cutoff 0.99 --threads "$threads" \
  --out "$out/vvrt_check.png" >/dev/null

echo "== vtk_compare.py (mapper $mappers, $frames frames; vvrt: $backend_flags)"
render_vs="--volume {volume} $raw_vs --tf {tf} --compositing accumulate --lighting off --opacity-correction on --background 0.68,0.68,0.68 --step {step} --ert on --cutoff 0.99 --eye {eye} --target {target} --up {up} --fov {fov} --size {size} $backend_flags"
if [ -z "$baseline" ]; then
  printf -v vs '%q render %s --out {out}/vvrt.png --stats {out}/vvrt_stats.json' "$vvrt" "$render_vs"
else
  # One round: both binaries, the first of them alternating; the baseline's render_ms go to
  # baseline_ms.txt (its first line is vtk_compare.py's untimed warm-up run).
  rm -f "$out/baseline_ms.txt" "$out/round"
  cat > "$out/vs_round.sh" <<'ROUND'
#!/usr/bin/env bash
set -euo pipefail
out=$1 vvrt=$2 baseline=$3; shift 3
n=$(cat "$out/round" 2>/dev/null || echo 0); echo $((n + 1)) > "$out/round"
ours() { "$vvrt" render "$@" --out "$out/vvrt.png" --stats "$out/vvrt_stats.json" >/dev/null; }
theirs() {
  "$baseline" render "$@" --out "$out/baseline.png" --stats "$out/baseline_stats.json" >/dev/null
  sed -n 's/.*"render_ms": *\([0-9.eE+-]*\).*/\1/p' "$out/baseline_stats.json" >> "$out/baseline_ms.txt"
}
if [ $((n % 2)) -eq 0 ]; then ours "$@"; theirs "$@"; else theirs "$@"; ours "$@"; fi
ROUND
  printf -v vs 'bash %q %q %q %q %s' "$out/vs_round.sh" "$out" "$vvrt" "$baseline" "$render_vs"
fi
VTKBENCH_VENV="$venv" "$py" "$bench/vtk_compare.py" --venv "$venv" "${scene[@]}" --step "$step" \
  --frames "$frames" --mapper "$mappers" --out "$out" --vs "$vs" --vs-stats "$out/vvrt_stats.json"

if [ -n "$baseline" ]; then
  echo "== the baseline binary ($baseline), timed in the same rounds"
  "$py" - "$out" <<'EOF2'
import json, os, sys
import numpy as np
out = sys.argv[1]
base = [float(x) for x in open(os.path.join(out, "baseline_ms.txt")).read().split()][1:]  # [0]: warm-up
res = {r["contender"]: r for r in json.load(open(os.path.join(out, "results.json")))["results"]}
print("baseline  median %.1f ms, min %.1f ms over %d runs" % (np.median(base), min(base), len(base)))
print("vvrt      median %.1f ms, min %.1f ms" % (res["vs"]["median_ms"], res["vs"]["min_ms"]))
print("vvrt / baseline: median %.3f, min %.3f" % (res["vs"]["median_ms"] / np.median(base), res["vs"]["min_ms"] / min(base)))
for m in ("fixed", "gpu"):
    if m in res and "median_ms" in res[m]:
        print("baseline / vtk %-5s median %.3f, min %.3f" % (m, np.median(base) / res[m]["median_ms"], min(base) / res[m]["min_ms"]))
json.dump({"baseline_ms": base, "median_ms": float(np.median(base)), "min_ms": min(base)},
          open(os.path.join(out, "baseline.json"), "w"), indent=1)
EOF2
fi

echo "== our converged reference (step $reference_step, no early termination)"
"$vvrt" render "${scene[@]}" "${ours[@]}" --step "$reference_step" --ert off --threads "$threads" \
  --out "$out/vvrt_reference.png" --stats "$out/vvrt_reference_stats.json"

echo "== errors against the reference, and the timing summary"
"$py" - "$out" <<'EOF'
import json, os, sys
import numpy as np
from PIL import Image

out = sys.argv[1]
def load(name):
    return np.asarray(Image.open(os.path.join(out, name)).convert("RGB"), dtype=np.int32)

ref = load("vvrt_reference.png")
rows = []
for label, name in (("vvrt", "vvrt.png"), ("vtk fixed", "vtk_fixed.png"), ("vtk gpu", "vtk_gpu.png")):
    if not os.path.exists(os.path.join(out, name)):
        continue
    img = load(name)
    if img.shape != ref.shape:
        sys.exit("vtk_compare.sh: %s is %s, the reference %s" % (name, img.shape, ref.shape))
    d = np.abs(img - ref)                       # 8-bit steps, per channel
    rmse = float(np.sqrt(np.mean((d / 255.0) ** 2)))
    over = int(np.count_nonzero(d.max(axis=2) > 1))
    rows.append({"image": name, "label": label, "rmse": rmse, "max_abs": float(d.max() / 255.0),
                 "psnr": 20 * np.log10(1 / rmse) if rmse > 0 else float("inf"),
                 "pixels_over_1": over, "fraction_over_1": over / (d.shape[0] * d.shape[1])})

res = json.load(open(os.path.join(out, "results.json")))["results"]
by = {r["contender"]: r for r in res}
print("%-10s %10s %9s %10s %9s %8s %9s" % ("", "median ms", "min ms", "rmse", "max abs", "psnr dB", ">1/255"))
key = {"vvrt": "vs", "vtk fixed": "fixed", "vtk gpu": "gpu"}
for r in rows:
    t = by.get(key[r["label"]], {})
    print("%-10s %10s %9s %10.4f %9.3f %8.2f %8.2f%%" % (
        r["label"], "%.1f" % t["median_ms"] if "median_ms" in t else "-",
        "%.1f" % t["min_ms"] if "min_ms" in t else "-", r["rmse"], r["max_abs"], r["psnr"],
        100 * r["fraction_over_1"]))
for m in ("fixed", "gpu"):
    if m in by and "vs_over_this_median" in by[m]:
        print("vvrt / vtk %-5s median ratio %.3f, min ratio %.3f  (> 1: vvrt slower)"
              % (m, by[m]["vs_over_this_median"], by[m]["vs_over_this_min"]))
print("(errors in 8-bit PNG values against vvrt at step 1/16 voxel, no early termination; VTK's fixed-point"
      " image is misregistered by up to ~1/2 px at the rim, see shared/bench/README.md)")
tmp = os.path.join(out, ".errors.json.tmp")
with open(tmp, "w") as fh:
    json.dump({"errors": rows, "timing": {k: {f: v.get(f) for f in ("median_ms", "min_ms", "vs_over_this_median",
               "vs_over_this_min")} for k, v in by.items()}}, fh, indent=1)
os.replace(tmp, os.path.join(out, "errors.json"))
print("wrote %s/errors.json" % out)
EOF
