#!/usr/bin/env bash
# Installs the Debian packages VVRT needs, and nothing when they are all there (silent then).
# Idempotent; safe to run before every build.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config
  libglm-dev libglfw3-dev libopenxr-dev libopenxr-loader1 libtinygltf-dev libembree-dev
  libosmesa6-dev libgl-dev libimgui-dev libstb-dev nlohmann-json3-dev libcli11-dev
  libnifti2-dev zlib1g-dev libbz2-dev libgdcm-dev libcharls-dev libtiff-dev libjpeg-dev libgtest-dev libgmock-dev libbenchmark-dev glslang-tools
  xvfb xserver-xorg-core xserver-xorg-video-dummy libopenxr-utils openxr-layer-corevalidation
  libx11-dev python3 python3-numpy python3-matplotlib
  qemu-user  # the test that runs vvrt on a CPU without AVX2 (qemu-x86_64 -cpu Nehalem)
  xdotool imagemagick  # scripts/screenshots.sh: the window driven and grabbed under Xvfb
  help2man dpkg-dev  # the man page and the .deb (scripts/package.sh)
  clang-14 libclang-rt-14-dev  # libFuzzer and its sanitizer runtimes (scripts/fuzz_smoke.sh)
  nodejs  # the Khronos glTF-Validator the export tests run (tools/gltf-validator, installed below)
)

missing=()
for p in "${packages[@]}"; do
  # dpkg-query prints "install ok installed" only for a fully installed package.
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
apt_install() {
  # Update the package lists once, only when a package cannot be found in the current ones.
  if ! apt-cache show "$@" >/dev/null 2>&1; then
    $sudo apt-get update -qq
  fi
  $sudo apt-get install -y -qq --no-install-recommends "$@" >/dev/null
}

if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  apt_install "${missing[@]}"
  echo "setup: done"
fi

# The Khronos glTF-Validator (npm package gltf-validator, pinned by tools/gltf-validator's lock
# file) into tools/gltf-validator/node_modules, once; nothing at build time. Debian's nodejs comes
# without npm (its own package); a nodejs that bundles npm needs none.
validator="$(cd "$(dirname "$0")/.." && pwd)/tools/gltf-validator"
if [ ! -f "$validator/node_modules/gltf-validator/package.json" ]; then
  echo "setup: installing the glTF-Validator (npm ci in tools/gltf-validator)"
  command -v npm >/dev/null 2>&1 || apt_install npm
  (cd "$validator" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
  echo "setup: done"
fi
