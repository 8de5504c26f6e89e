#!/usr/bin/env bash
# The .deb (scripts/package.sh): builds it, checks its file list (dpkg-deb -c) and control
# fields, unpacks it into a temporary root (dpkg-deb -x, nothing is installed on this machine)
# and runs the unpacked /usr/bin/vvrt from another folder: it must render the bundled scene from
# the unpacked /usr/share/vvrt, found relative to the binary, not from the source tree.
#   test_package.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
source_dir=$1
build_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$source_dir/scripts/package.sh" "$build_dir"
deb=$(ls "$build_dir"/package/vvrt_*.deb)

# 1. The file list: what must be there, and nothing outside /usr or of the build (tests,
#    libraries, headers).
dpkg-deb -c "$deb" | awk '{print $6}' | sed 's|^\./|/|' > "$work/files"
for f in /usr/bin/vvrt \
         /usr/share/vvrt/scenes/default.json \
         /usr/share/vvrt/tf/brain.json \
         /usr/share/vvrt/volumes/mni152_t1_197x233x189_uint8.nii.gz \
         /usr/share/vvrt/volumes/NOTICE.md \
         /usr/share/applications/vvrt.desktop \
         /usr/share/icons/hicolor/scalable/apps/vvrt.svg \
         /usr/share/man/man1/vvrt.1.gz \
         /usr/share/doc/vvrt/copyright; do
  grep -qx "$f" "$work/files" || fail "$f is not in the package"
done
if grep -v '^/usr/' "$work/files" | grep -v '^/$' | grep -q .; then
  fail "files outside /usr: $(grep -v '^/usr/' "$work/files" | grep -v '^/$' | tr '\n' ' ')"
fi
if grep -E '\.(a|so|h|hpp|o)$|/test_|_test_|bench' "$work/files" | grep -q .; then
  fail "build files in the package: $(grep -E '\.(a|so|h|hpp|o)$|/test_|_test_|bench' "$work/files" | tr '\n' ' ')"
fi

# 2. The control fields: name, version, and dependencies from the linked libraries.
control=$(dpkg-deb -f "$deb" Package Version Architecture Depends)
echo "$control"
grep -q '^Package: vvrt$' <<<"$control" || fail "package name"
grep -q '^Depends: .*libglfw3' <<<"$control" || fail "Depends lacks libglfw3 (shlibdeps)"
grep -q '^Depends: .*libgl1' <<<"$control" || fail "Depends lacks libgl1"
# The DICOM and TIFF loaders' libraries (issue 16): GDCM and libtiff, from shlibdeps.
grep -q '^Depends: .*libgdcm' <<<"$control" || fail "Depends lacks libgdcm (the DICOM loader)"
grep -q '^Depends: .*libtiff6' <<<"$control" || fail "Depends lacks libtiff6 (the TIFF loader)"

# 3. Unpacked elsewhere and run from a third folder, it renders the bundled MRI scene.
root="$work/root"
dpkg-deb -x "$deb" "$root"
mkdir "$work/elsewhere"
cd "$work/elsewhere"
"$root/usr/bin/vvrt" --version | grep -q '^vvrt [0-9]' || fail "vvrt --version"
"$root/usr/bin/vvrt" render --size 48x48 --out x.png --stats stats.json
[ -s x.png ] || fail "no image"
name=$(grep '"name"' stats.json)
grep -q "$root/usr/share/vvrt/.*mni152_t1_197x233x189_uint8.nii.gz" <<<"$name" ||
  fail "the render did not use the unpacked assets: $name"

# 3b. The unpacked binary reads a DICOM slice (GDCM) and a TIFF stack (libtiff) from the
#     source tree's fuzz seeds: the libraries it depends on are the ones it loads.
#     The DICOM seed is copied into a folder of its own: a .dcm names its folder's series, and the
#     corpus folder holds other series and broken files beside it.
mkdir "$work/dicom"
cp "$source_dir/tests/data/corpus/dicom/seed_ct.dcm" "$work/dicom/"
"$root/usr/bin/vvrt" render --size 16x16 --volume "$work/dicom/seed_ct.dcm" --out dicom.png
[ -s dicom.png ] || fail "no image of the DICOM seed"
"$root/usr/bin/vvrt" render --size 16x16 --volume "$source_dir/tests/data/corpus/tiff/seed_u8_2pages.tif" --out tiff.png
[ -s tiff.png ] || fail "no image of the TIFF seed"

# 4. The man page holds the top level and the subcommands' flags.
zcat "$root/usr/share/man/man1/vvrt.1.gz" > vvrt.1
grep -q '^\.TH VVRT' vvrt.1 || fail "man page header"
grep -qi '^\.SH "COMMAND: VVRT RENDER"' vvrt.1 || fail "man page lacks the render command"
grep -q -- '--frame' vvrt.1 || fail "man page lacks --frame"
grep -q -- '--series' vvrt.1 || fail "man page lacks --series"
if command -v man >/dev/null; then
  MANWIDTH=80 man -l vvrt.1 2>&1 | grep -q "volume raycasting teaching tool" || fail "man -l cannot show it"
fi
if command -v desktop-file-validate >/dev/null; then
  desktop-file-validate "$root/usr/share/applications/vvrt.desktop"
fi
echo "package: OK ($deb, $(wc -l < "$work/files") entries)"
