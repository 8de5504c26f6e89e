#!/usr/bin/env bash
# Whether a change to the tracer kept its images bit for bit: renders 31 CPU scenes (the bundled
# MRI lit and unlit, under the headlight and a point light, with each render setting that takes
# another path through the march, every compositing, the built-in volumes, the grey-matter map
# and a raw file) with two vvrt binaries, each on its native SIMD copy and on the baseline one
# (VVRT_SIMD=baseline), and compares the PNGs byte for byte. Prints each differing case and
# `pairs=N fail=M`; exits 1 when M > 0.
#
#   scripts/compare_renders.sh NEW_VVRT OLD_VVRT      (ONLY=REGEX picks cases by name)
#
# GL=exact or GL=hardware renders the same cases on the GL path instead (OSMesa, that filter), once
# each: a change to the shaders or to the textures they read is checked the same way.
#
# OLD_VVRT is usually main's binary copied aside before the change (cp build/release/vvrt ...).
set -u
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[ $# -eq 2 ] || { echo "usage: scripts/compare_renders.sh NEW_VVRT OLD_VVRT" >&2; exit 2; }
NEW=$1; OLD=$2
for b in "$NEW" "$OLD"; do [ -x "$b" ] || { echo "compare_renders.sh: $b is not an executable" >&2; exit 2; }; done
S="$repo/assets/scenes/default.json"
data="${VVRT_SHARED:-$repo/../shared}/data"
D=$(mktemp -d /tmp/compare_renders.XXXXXX)
trap 'rm -rf "$D"' EXIT
# The default scene with a point light (a scene-file setting only: render.point_light), its paths
# made absolute so that it can live in $D.
python3 - "$S" "$D/point_light.json" <<'PY'
import json, os, sys
scene = json.load(open(sys.argv[1]))
here = os.path.dirname(os.path.abspath(sys.argv[1]))
scene["volume"]["source"] = os.path.join(here, scene["volume"]["source"])
scene["transfer_function"]["file"] = os.path.join(here, scene["transfer_function"]["file"])
scene["render"]["point_light"] = [1.2, 1.6, 0.9]
json.dump(scene, open(sys.argv[2], "w"))
PY
PL="$D/point_light.json"
cases=(
 "mri_lit|--scene $S --size 192x192"
 "mri_unlit|--scene $S --size 192x192 --lighting off"
 "mri_lit_step05|--scene $S --size 128x128 --step 0.5"
 "mri_lit_step2|--scene $S --size 128x128 --step 2"
 "mri_lit_noskip|--scene $S --size 128x128 --skip-empty off"
 "mri_lit_noert|--scene $S --size 128x128 --ert off"
 "mri_lit_jitter|--scene $S --size 128x128 --jitter on"
 "mri_lit_clip|--scene $S --size 128x128 --clip-plane 1,0.3,0,0.1"
 "mri_lit_box|--scene $S --size 128x128 --clip-box -0.3,-0.3,-0.3,0.2,0.3,0.25"
 "mri_lit_ss2|--scene $S --size 96x96 --supersample 2"
 "mri_lit_inside|--scene $S --size 128x128 --eye 0.05,0.1,0.02"
 "mri_lit_spacing|--scene $S --size 128x128 --spacing 1,1.6,0.7"
 "mri_lit_odd|--scene $S --size 301x17 --jitter on"
 "mri_lit_wide_inside|--scene $S --size 128x128 --eye 0.05,0.1,0.02 --fov 100"
 "mri_lit_near|--scene $S --size 128x128 --near 2.2"
 "mri_lit_far|--scene $S --size 128x128 --eye 16,19,11 --fov 4"
 "mri_point_light|--scene $PL --size 128x128"
 "mri_point_light_inside|--scene $PL --size 128x128 --eye 0.05,0.1,0.02 --fov 100"
 "mri_avg|--scene $S --size 128x128 --compositing average"
 "mri_max|--scene $S --size 128x128 --compositing maximum"
 "mri_first|--scene $S --size 128x128 --compositing first --iso 0.3"
 "mri_first_unlit|--scene $S --size 128x128 --compositing first --iso 0.3 --lighting off"
 "mri_nocorr|--scene $S --size 128x128 --opacity-correction off"
 "bucky_lit|--scene $S --volume builtin:buckyball --size 128x128"
 "ml_lit|--scene $S --volume builtin:marschner-lobb --size 128x128"
 "head_lit|--scene $S --volume builtin:head-phantom --size 128x128"
 "head_unlit|--scene $S --volume builtin:head-phantom --size 128x128 --lighting off"
 "shells_lit|--scene $S --volume builtin:shells --size 128x128"
 "sphere_lit|--scene $S --volume builtin:sphere --size 128x128"
 "gm_lit|--scene $S --volume $data/mni152_gm_197x233x189.nii.gz --size 128x128"
 "bucky_raw|--scene $S --volume $data/bucky32x32x32.raw --dims 32,32,32 --dtype uint8 --size 128x128"
)
fail=0; n=0
for c in "${cases[@]}"; do
  name=${c%%|*}; args=${c#*|}
  [[ -n "${ONLY:-}" && ! "$name" =~ $ONLY ]] && continue
  variants=(native baseline); backend=(--backend cpu)
  [[ -n "${GL:-}" ]] && { variants=(gl); backend=(--backend gl --gl-filter "$GL"); }
  for variant in "${variants[@]}"; do
    env=(); [[ $variant == baseline ]] && env=(VVRT_SIMD=baseline)
    env "${env[@]}" "$NEW" render "${backend[@]}" $args --out $D/new_${name}_${variant}.png >$D/log 2>&1 || { echo "NEW FAILED $name $variant"; cat $D/log; fail=$((fail+1)); continue; }
    env "${env[@]}" "$OLD" render "${backend[@]}" $args --out $D/old_${name}_${variant}.png >$D/log 2>&1 || { echo "OLD FAILED $name $variant"; cat $D/log; fail=$((fail+1)); continue; }
    n=$((n+1))
    if ! cmp -s $D/new_${name}_${variant}.png $D/old_${name}_${variant}.png; then echo "DIFF $name $variant"; fail=$((fail+1)); fi
  done
done
echo "pairs=$n fail=$fail"
[ "$fail" -eq 0 ]
