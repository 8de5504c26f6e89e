#!/usr/bin/env bash
# Builds the Debian package of vvrt with CPack: BUILD/package/vvrt_<version>_<arch>.deb.
#   scripts/package.sh [BUILD_DIR]      (default build/release, configured when missing)
# The package installs /usr/bin/vvrt, the bundled assets in /usr/share/vvrt (the binary finds
# them from its own path), a desktop entry and icon, and a man page made from --help
# (needs help2man). Install it with `sudo apt-get install ./vvrt_*.deb`, remove it with
# `sudo apt-get remove vvrt`. tests/package/test_package.sh checks what it holds.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
for tool in help2man dpkg-deb dpkg-shlibdeps cpack; do
  command -v "$tool" >/dev/null || {
    echo "package: needs $tool (scripts/setup.sh installs help2man and dpkg-dev)" >&2
    exit 1
  }
done
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake --preset release >/dev/null
fi
# The man page is only set up when help2man was there at configure time.
if ! grep -q '^HELP2MAN_PROGRAM:FILEPATH=/' "$build/CMakeCache.txt"; then
  cmake "$build" -U HELP2MAN_PROGRAM >/dev/null
fi
cmake --build "$build" -j2 --target vvrt vvrt_man
rm -f "$build"/package/vvrt_*.deb
(cd "$build" && cpack -G DEB >/dev/null)
deb=$(ls "$build"/package/vvrt_*.deb)
echo "package: wrote $deb"
