#!/usr/bin/env bash
# What empty-space skipping saves: `vvrt render` with --skip-empty on and off, interleaved round by
# round (the order alternating), on one scene; per setting the median and minimum of the rounds'
# render_ms (wall) and, for the GL backend, render_cpu_ms (the process's CPU time per frame, which
# moves less with the machine's load), and the load average before and after. The images of each
# round are compared byte for byte (cmp): skipping must not change them.
#
#   scripts/bench_skip.sh [--backend gl|cpu] [--rounds N] [--frames N] [--out DIR] [-- SCENE FLAGS...]
#
# Default scene: builtin:buckyball with preset:bucky at 512x512 (sparse: most of the box is
# empty). Writes DIR/skip_{on,off}_N.{png,json} (default build/bench_skip).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"
backend=gl
rounds=5
frames=3
out="build/bench_skip"
scene=(--volume builtin:buckyball --tf preset:bucky --size 512x512)
while [ $# -gt 0 ]; do
  case "$1" in
    --backend) backend="${2:?--backend needs gl or cpu}"; shift 2 ;;
    --rounds) rounds="${2:?--rounds needs a number}"; shift 2 ;;
    --frames) frames="${2:?--frames needs a number}"; shift 2 ;;
    --out) out="${2:?--out needs a folder}"; shift 2 ;;
    --) shift; scene=("$@"); break ;;
    -h|--help) sed -n '2,11p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench_skip.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
vvrt="${VVRT_BIN:-build/release/vvrt}"
[ -x "$vvrt" ] || { echo "bench_skip.sh: $vvrt not built (scripts/build.sh)" >&2; exit 1; }
mkdir -p "$out"
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
for ((i = 0; i < rounds; i++)); do
  if ((i % 2 == 0)); then order=(on off); else order=(off on); fi
  for s in "${order[@]}"; do
    "$vvrt" render --backend "$backend" "${scene[@]}" --skip-empty "$s" --frames "$frames" \
      --out "$out/skip_${s}_$i.png" --stats "$out/skip_${s}_$i.json" >/dev/null
  done
  cmp "$out/skip_on_$i.png" "$out/skip_off_$i.png" || { echo "bench_skip.sh: images differ in round $i" >&2; exit 1; }
done
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
python3 - "$out" "$rounds" <<'EOF'
import json, statistics, sys
out, rounds = sys.argv[1], int(sys.argv[2])
for key in ("render_ms", "render_cpu_ms", "samples"):
    rows = {}
    for s in ("on", "off"):
        values = [json.load(open(f"{out}/skip_{s}_{i}.json")).get(key) for i in range(rounds)]
        if None in values:
            break
        rows[s] = values
    if len(rows) < 2:
        continue
    on, off = rows["on"], rows["off"]
    print(f"{key:14s} skip on  median {statistics.median(on):10.1f}  min {min(on):10.1f}")
    print(f"{key:14s} skip off median {statistics.median(off):10.1f}  min {min(off):10.1f}  "
          f"on/off {statistics.median(on) / statistics.median(off):.2f} (median) {min(on) / min(off):.2f} (min)")
print(f"images identical in all {rounds} rounds")
EOF
