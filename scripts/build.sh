#!/usr/bin/env bash
# Configures and builds VVRT (Release) in build/release. Used by scripts/demo and scripts/test.
set -euo pipefail
cd "$(dirname "$0")/.."
"$PWD/scripts/setup.sh"
preset="${VVRT_PRESET:-release}"
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$(nproc)"
