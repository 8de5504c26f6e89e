#!/usr/bin/env bash
# Real window screenshots for docs/figures/ (issue 11, "look at it"): the desktop window under
# Xvfb at 1280x800 and 1920x1080, driven with xdotool (clicks where the default layout puts a
# widget; keys), grabbed with ImageMagick's import. Each state is a fresh window:
#   default        the window as it opens on the bundled MRI
#   ray            pixel (1,1) selected in the Render preview: its ray, the table, the voxel grid
#   camera         Settings ▸ Camera
#   help           F1: the help
#   grid           pixel (1,1) selected, seen from beside its ray where it crosses the air above
#                  the head: the voxel grid along the ray and the (empty) samples in it
#   supersample    --supersample 2, pixel (1,1) selected: its four rays
#   dense          a 64x64 virtual screen (4096 rays) at the teaching step
#   gizmo          G: the gizmo's arrows on the volume, its toolbar at the view's bottom left
# Each run keeps no panel layout (--layout none), so a layout kept by the user's own runs does
# not move the widgets the clicks aim at.
# Usage: scripts/screenshots.sh [BUILD_DIR] [OUT_DIR]   (defaults: build/release, docs/figures)
# Needs xvfb, xdotool and imagemagick (scripts/setup.sh installs them).
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build/release}"
out="${2:-docs/figures}"
vvrt="$build/vvrt"
[ -x "$vvrt" ] || vvrt="$build/app/vvrt"
mkdir -p "$out"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# A 64x64 screen on the bundled scene (its paths are relative to the scene file's folder).
sed -e 's/"width": 3, "height": 3/"width": 64, "height": 64/' assets/scenes/default.json >"$work/dense.json"
sed -i -e "s#\"\\.\\./#\"$PWD/assets/#g" "$work/dense.json"

display=":$((90 + RANDOM % 100))"
settle="${VVRT_SCREENSHOT_SETTLE:-25}"  # seconds for software GL to draw a few frames

# The pointer first, then (a few software-GL frames later) the click: the panels pick what a
# click hits from where the pointer was the frame before.
clickAt() {
  DISPLAY="$display" xdotool mousemove "$1" "$2"
  sleep 8
  DISPLAY="$display" xdotool click 1
}

shoot() {  # size state args... ; actions come from the state name
  local size="$1" state="$2"
  shift 2
  local w="${size%x*}" h="${size#*x}"
  Xvfb "$display" -screen 0 "${w}x${h}x24" -nolisten tcp >/dev/null 2>&1 &
  local xvfb=$!
  sleep 2
  DISPLAY="$display" "$vvrt" --window "$size" --layout none "$@" >"$work/log" 2>&1 &
  local app=$!
  DISPLAY="$display" xdotool search --sync --onlyvisible --name "VVRT" >/dev/null 2>&1 || true
  sleep "$settle"
  # Where the default layout puts the preview's middle pixel of a 3x3 screen (ui/teaching_ui.cpp
  # defaultLayout: the right column as wide as the ray table, the preview at its top), read off
  # the default shots.
  local px=850 py=160
  [ "$w" -ge 1900 ] && px=1510 && py=186
  case "$state" in
    grid)
      # The view is close to the volume: software GL takes seconds a frame here.
      sleep "$settle"
      clickAt "$px" "$py"
      sleep "$settle"
      DISPLAY="$display" xdotool mousemove $((w / 2)) $((h / 3)) ;;
    ray | supersample)
      # One click: the preview's layout is the same before and after a pixel is selected, with
      # or without super-sampling (tests/ui/test_ui_window.cpp clicks a super-sampled preview's
      # pixel 1,1 at 1920x1080 through the X server and checks that it is the one selected).
      clickAt "$px" "$py"
      sleep 2
      DISPLAY="$display" xdotool mousemove $((w / 2)) $((h / 3)) ;;
    camera)
      # Then the pointer off the tab, whose tooltip would cover the tab bar.
      clickAt 124 60
      sleep 2
      DISPLAY="$display" xdotool mousemove $((w / 2)) $((h / 3)) ;;
    help)
      DISPLAY="$display" xdotool mousemove $((w / 2)) $((h / 3)) key F1 ;;
    gizmo)
      DISPLAY="$display" xdotool mousemove $((w / 2)) $((h / 3)) key g ;;
  esac
  sleep "$settle"
  DISPLAY="$display" import -window root "$out/window_${state}_${size}.png"
  echo "wrote $out/window_${state}_${size}.png"
  kill "$app" 2>/dev/null || true
  wait "$app" 2>/dev/null || true
  kill "$xvfb" 2>/dev/null || true
  wait "$xvfb" 2>/dev/null || true
}

# VVRT_SCREENSHOT_SIZES and VVRT_SCREENSHOT_STATES pick a part (a space-separated list each).
for size in ${VVRT_SCREENSHOT_SIZES:-1280x800 1920x1080}; do
  for state in ${VVRT_SCREENSHOT_STATES:-default ray grid camera help supersample dense gizmo}; do
    case "$state" in
      supersample) shoot "$size" "$state" --supersample 2 ;;
      grid) shoot "$size" "$state" --eye 0.266,0.311,0.102 --target 0.07,0.35,0.052 ;;
      dense) shoot "$size" "$state" --scene "$work/dense.json" ;;
      *) shoot "$size" "$state" ;;
    esac
  done
done
