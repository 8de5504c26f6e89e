#!/usr/bin/env bash
# Writes vvrt's man page (gzipped) from its --help texts: help2man for the top level, with the
# subcommands' --help appended as sections. Usage: man_page.sh VVRT_BINARY OUT.1.gz
set -euo pipefail
vvrt=$1
out=$2
command -v help2man >/dev/null || { echo "man_page.sh: needs help2man (sudo apt-get install help2man)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# Run as plain `vvrt` (through PATH), so that the usage lines say "vvrt", not the build path.
mkdir "$work/bin"
ln -s "$(realpath "$vvrt")" "$work/bin/vvrt"
export PATH="$work/bin:$PATH"
vvrt=vvrt
{
  for command in render trace bench exhibit; do
    echo "[COMMAND: vvrt $command]"
    # Shown as it is printed (no fill); backslashes and leading '.' or "'" escaped for roff.
    echo ".nf"
    "$vvrt" "$command" --help | sed -e 's/\\/\\e/g' -e "s/^\([.']\)/\\\\\&\1/"
    echo ".fi"
  done
  cat <<'TEXT'
[FILES]
.TP
.I /usr/share/vvrt/scenes/default.json
The scene `vvrt` and `vvrt render` show when no --scene or --volume is given (an MNI152 T1 brain).
.TP
.I /usr/share/vvrt/volumes/
The bundled volumes (see NOTICE.md there for their licence).
.TP
.I /usr/share/vvrt/tf/
Transfer functions for --tf.
.TP
.I /usr/share/vvrt/exhibit/exhibit.json
An example exhibit (vvrt exhibit): its datasets, tour, stories and strings files (English, German).
[SEE ALSO]
The documentation in the source tree: docs/cli.md (every flag), docs/scene-format.md (scene files),
docs/formats.md (the volume files vvrt reads), docs/exhibit.md (the museum installation).
TEXT
} > "$work/vvrt.h2m"
help2man --no-info --locale=C.UTF-8 --no-discard-stderr --section=1 --name="volume raycasting teaching tool" \
  --include="$work/vvrt.h2m" --output="$work/vvrt.1" "$vvrt"
# The help text is UTF-8 (an em dash): read so by help2man (--locale), and declared for man-db.
{ echo "'\\\" -*- coding: UTF-8 -*-"; cat "$work/vvrt.1"; } | gzip -9n -c > "$out"
