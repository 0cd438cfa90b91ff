#!/usr/bin/env bash
# Find headless Chromium for the browser test of the HTML reports (workflow tier,
# tests/headless_chromium.py); install Debian's `chromium` package when it is missing and
# allowed: as root with DMFCFLOW_BROWSER_INSTALL=1 (what .ci/run sets).
#
# Exit 0: the browser's path on stdout (DMFCFLOW_CHROMIUM, else chromium, chromium-browser,
#   google-chrome on PATH). Exit 77: no browser here; the reason on stderr as "cannot start: ...".
set -euo pipefail

PACKAGE=chromium
LOG=${TMPDIR:-/tmp}/dmfcflow-chromium-apt.log

cannot() {
  echo "cannot start: $*" >&2
  exit 77
}

find_browser() {
  local b
  if [[ -n ${DMFCFLOW_CHROMIUM:-} ]]; then
    [[ -x $DMFCFLOW_CHROMIUM ]] && { echo "$DMFCFLOW_CHROMIUM"; return 0; }
    cannot "DMFCFLOW_CHROMIUM=$DMFCFLOW_CHROMIUM is not an executable"
  fi
  for b in chromium chromium-browser google-chrome google-chrome-stable; do
    command -v "$b" && return 0
  done
  return 1
}

find_browser && exit 0
[[ $EUID -eq 0 ]] || cannot "Chromium is not installed and this is not root (Debian: apt-get install $PACKAGE)"
[[ ${DMFCFLOW_BROWSER_INSTALL:-0} == 1 ]] ||
  cannot "Chromium is not installed; set DMFCFLOW_BROWSER_INSTALL=1 to apt-get install $PACKAGE"
command -v apt-get >/dev/null || cannot "Chromium is not installed and there is no apt-get"
echo "chromium_up: installing $PACKAGE (log: $LOG)" >&2
export DEBIAN_FRONTEND=noninteractive
if ! apt-get install -y -q "$PACKAGE" >"$LOG" 2>&1; then
  { apt-get update -q >>"$LOG" 2>&1 && apt-get install -y -q "$PACKAGE" >>"$LOG" 2>&1; } ||
    cannot "apt-get install $PACKAGE failed (see $LOG)"
fi
find_browser || cannot "apt-get installed $PACKAGE but no chromium binary is on PATH"
