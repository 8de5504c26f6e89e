#!/usr/bin/env bash
# The frame budget measured (docs/performance.md): the desktop window at 1280x800 on the default
# scene while the observer orbits (--orbit), with the controller (the default 33 ms budget), the
# same without the panels (--no-ui), and at full quality (--frame-budget 0); and the headset mode
# at 2 x 1024^2 against the test runtime while the head turns (a scripted head motion), with the
# controller (the runtime's display period as budget, or --xr-budget MS) and at full quality. The modes alternate run by run
# (interleaved), each run writing --stats; prints per run the median and min wall time per frame
# after the warm-up frames, the GPU pass medians and the levels used, then the median and min
# over the runs per mode. Needs xvfb-run. Asserts nothing.
#
#   scripts/bench_frame_budget.sh [--runs N] [--frames N] [--xr-frames N] [--warmup N]
#                                 [--xr-budget MS] [--vvrt PATH] [--out DIR] [--only desktop|xr]
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
runs=3
frames=40
xrFrames=24
warmup=8
xrBudget=""
vvrt="$repo/build/release/vvrt"
out=""
only=""
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="${2:?}"; shift 2 ;;
    --frames) frames="${2:?}"; shift 2 ;;
    --xr-frames) xrFrames="${2:?}"; shift 2 ;;
    --warmup) warmup="${2:?}"; shift 2 ;;
    --xr-budget) xrBudget="${2:?}"; shift 2 ;;
    --vvrt) vvrt="${2:?}"; shift 2 ;;
    --out) out="${2:?}"; shift 2 ;;
    --only) only="${2:?}"; shift 2 ;;
    *) echo "bench_frame_budget.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[ -x "$vvrt" ] || { echo "bench_frame_budget.sh: $vvrt is not built (scripts/build.sh)" >&2; exit 1; }
runtime="$(dirname "$vvrt")/tests/xr_runtime/vvrt_test_runtime.json"
if [ -z "$out" ]; then out="$(mktemp -d)"; fi
mkdir -p "$out"
# The head turns 40 degrees and steps 0.2 m sideways over 200 frames: it moves every frame.
cat > "$out/head_turns.json" <<'JSON'
{"view": {"size": [1024, 1024]},
 "keyframes": [{"frame": 0, "head": {"position": [0, 1.6, 0], "orientation": [0, 0, 0, 1]}},
               {"frame": 200, "head": {"position": [0.2, 1.6, 0], "orientation": [0, 0.342, 0, 0.940]}}]}
JSON
xvfb() { xvfb-run -a -s "-screen 0 1600x1000x24" "$@"; }
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for run in $(seq 1 "$runs"); do
  if [ "$only" != xr ]; then
    # noui: the controller without the panels (what they cost).
    for mode in controller noui full; do
      budget=(); [ "$mode" = full ] && budget=(--frame-budget 0)
      [ "$mode" = noui ] && budget=(--no-ui)
      xvfb "$vvrt" --window 1280x800 --orbit 1 --frames "$frames" "${budget[@]}" \
        --stats "$out/desktop-$mode-$run.json" >/dev/null 2>"$out/desktop-$mode-$run.log"
    done
  fi
  if [ "$only" != desktop ]; then
    for mode in controller full; do
      budget=(); [ "$mode" = full ] && budget=(--frame-budget 0)
      [ "$mode" = controller ] && [ -n "$xrBudget" ] && budget=(--frame-budget "$xrBudget")
      XR_RUNTIME_JSON="$runtime" VVRT_XR_SCRIPT="$out/head_turns.json" \
        xvfb "$vvrt" --xr --window 1280x800 --frames "$xrFrames" "${budget[@]}" \
        --stats "$out/xr-$mode-$run.json" >/dev/null 2>"$out/xr-$mode-$run.log"
    done
  fi
  echo "run $run done, load average $(cut -d' ' -f1-3 /proc/loadavg)"
done
python3 - "$out" "$warmup" <<'PY'
import glob, json, os, statistics, sys
out, warmup = sys.argv[1], int(sys.argv[2])
summary = {}
for path in sorted(glob.glob(os.path.join(out, "*-*-*.json"))):
    name = os.path.basename(path)[:-5]
    kind, mode, run = name.split("-")
    j = json.load(open(path))
    frames = j["frames"][warmup:]
    if not frames:
        continue
    wall = [f["wall_ms"] for f in frames]
    gpu = {}
    for f in frames:
        for k, v in (f["gpu_ms"] or {}).items():
            gpu.setdefault(k, []).append(v)
    levels = {}
    for f in frames:
        key = "%.2f/x%.3g" % (f["render_scale"], f["step_factor"])
        levels[key] = levels.get(key, 0) + 1
    med, mn = statistics.median(wall), min(wall)
    summary.setdefault((kind, mode), []).append((med, mn))
    g = ", ".join("%s %.1f" % (k, statistics.median(v)) for k, v in gpu.items() if statistics.median(v) > 0)
    print("%-8s %-10s run %s: median %.1f ms, min %.1f ms over %d frames; GPU medians: %s; levels %s"
          % (kind, mode, run, med, mn, len(wall), g or "none", levels))
for (kind, mode), v in sorted(summary.items()):
    print("%-8s %-10s over %d runs: median of medians %.1f ms, min %.1f ms"
          % (kind, mode, len(v), statistics.median(m for m, _ in v), min(n for _, n in v)))
PY
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "stats files in $out"
