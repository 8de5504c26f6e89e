#!/usr/bin/env bash
# A short libFuzzer run for CI: configures build/fuzz with clang-14 (-DVVRT_FUZZ=ON), builds
# the fuzz targets below (tests/fuzz/) and runs each for FUZZ_SECONDS (default 20; scripts/test,
# that is CI, gives 4) over its committed corpus (tests/data/corpus/<target>/), one process at a
# time. Fails on any crash, sanitizer report, leak or timeout. New inputs go to a temporary
# folder, never into the repository. No network needed. Cost in CI: the cold build of the
# targets (the raycast sources once more under clang-14 with ASan + UBSan) took 236 s of CPU
# (228 user + 8 sys; 640 s wall on a 2-core machine at load 12, about 2 min on 2 free cores),
# then 7 x FUZZ_SECONDS. Built at -O1 with line tables only (what ASan's and UBSan's reports
# need for file:line), not -O2 -g: less compile time for CI, and fuzzing speed hardly matters
# at 4 s a target. The march (tracer.cpp), which no target runs, is built at -O0: at -O1 it alone
# took 190 s of the build's CPU (tests/fuzz/CMakeLists.txt).
set -euo pipefail

cd "$(dirname "$0")/.."
seconds="${FUZZ_SECONDS:-20}"
build=build/fuzz

cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DVVRT_FUZZ=ON -DVVRT_BUILD_BENCHMARKS=OFF >/dev/null
# The targets CI runs: every fuzz target of tests/fuzz.
targets=(raw nrrd nifti scene tf tiff dicom gltf)
ninja -C "$build" -j2 "${targets[@]/#/fuzz_}" >/dev/null

scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT

status=0
for target in "${targets[@]}"; do
  case "$target" in
    nrrd) dict=(-dict=tests/fuzz/nrrd.dict) ;;
    nifti | dicom | tiff) dict=() ;;
    *) dict=(-dict=tests/fuzz/json.dict) ;;
  esac
  mkdir -p "$scratch/$target"
  log="$scratch/$target.log"
  if "$build/tests/fuzz/fuzz_$target" "${dict[@]}" -max_total_time="$seconds" -timeout=10 \
       -print_final_stats=1 -artifact_prefix="$scratch/crash-$target-" \
       "$scratch/$target" "tests/data/corpus/$target" >"$log" 2>&1; then
    runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")"
    echo "fuzz_$target: ok, ${runs:-?} executions in ${seconds} s"
  else
    status=1
    echo "fuzz_$target: FAILED; the end of its log:" >&2
    tail -n 40 "$log" >&2
    for artifact in "$scratch"/crash-"$target"-*; do
      [ -e "$artifact" ] || continue
      mkdir -p "$build/fuzz-artifacts"
      cp "$artifact" "$build/fuzz-artifacts/"
      echo "reproducer kept in $build/fuzz-artifacts/$(basename "$artifact")" >&2
    done
  fi
done
exit "$status"
