#!/usr/bin/env bash
# Installs the exhibit as a systemd user service of the current user (docs/exhibit.md):
#   scripts/install_exhibit_service.sh /path/to/exhibit.json [/path/to/vvrt]
# The unit starts with the user's graphical session (an auto-login kiosk user starts it at
# boot), restarts after a crash, logs to ~/.local/state/vvrt-exhibit/exhibit.log (rotated at
# 1 MiB, three old files kept) and keeps the daily counters beside it. Undo with
#   systemctl --user disable --now vvrt-exhibit && rm ~/.config/systemd/user/vvrt-exhibit.service
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
config="${1:?usage: $0 CONFIG.json [VVRT_BINARY]}"
config="$(realpath "$config")"
vvrt="${2:-$(command -v vvrt || echo "$here/build/release/vvrt")}"
vvrt="$(realpath "$vvrt")"
[ -f "$config" ] || { echo "$0: no config at $config" >&2; exit 1; }
[ -x "$vvrt" ] || { echo "$0: no vvrt binary at $vvrt (build it, or install the .deb)" >&2; exit 1; }
# The config is checked now, not at the first boot: a typo is said here.
"$vvrt" exhibit "$config" --check
unit_dir="${XDG_CONFIG_HOME:-$HOME/.config}/systemd/user"
mkdir -p "$unit_dir" "$HOME/.local/state/vvrt-exhibit"
sed -e "s|@VVRT@|$vvrt|" -e "s|@CONFIG@|$config|" "$here/packaging/exhibit/vvrt-exhibit.service" \
  >"$unit_dir/vvrt-exhibit.service"
echo "wrote $unit_dir/vvrt-exhibit.service"
if [ "${VVRT_NO_SYSTEMCTL:-0}" = 1 ]; then exit 0; fi
systemctl --user daemon-reload
systemctl --user enable vvrt-exhibit.service
echo "enabled: it starts with your graphical session; now: systemctl --user start vvrt-exhibit"
