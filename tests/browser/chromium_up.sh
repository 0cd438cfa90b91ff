#!/usr/bin/env bash
# Find headless Chromium and its ChromeDriver for the browser test of the HTML reports
# (workflow tier, tests/test_browser.py, driven by Selenium); install Debian's `chromium`
# and `chromium-driver` packages when they are missing and allowed: as root with
# DMFCFLOW_BROWSER_INSTALL=1 (what .ci/run sets).
#
# Exit 0: the browser's path on the first line of stdout (DMFCFLOW_CHROMIUM, else chromium,
#   chromium-browser, google-chrome on PATH), the driver's on the second
#   (DMFCFLOW_CHROMEDRIVER, else chromedriver on PATH).
# Exit 77: no browser here; the reason on stderr as "cannot start: ...".
set -euo pipefail

PACKAGES=(chromium chromium-driver)
# `--packages`: print the Debian packages this script installs and exit (.ci/run installs
# them in the background while its first steps run)
[[ ${1:-} == --packages ]] && { echo "${PACKAGES[*]}"; exit 0; }
LOG=${TMPDIR:-/tmp}/dmfcflow-chromium-apt.log

cannot() {
  echo "cannot start: $*" >&2
  exit 77
}

find_one() { # find_one VARIABLE NAME...: the executable VARIABLE names, else the first NAME on PATH
  local var=$1 b
  shift
  if [[ -n ${!var:-} ]]; then
    [[ -x ${!var} ]] && { echo "${!var}"; return 0; }
    cannot "$var=${!var} is not an executable"
  fi
  for b in "$@"; do
    command -v "$b" && return 0
  done
  return 1
}

find_both() {
  local browser driver
  browser=$(find_one DMFCFLOW_CHROMIUM chromium chromium-browser google-chrome google-chrome-stable) &&
    driver=$(find_one DMFCFLOW_CHROMEDRIVER chromedriver) &&
    printf '%s\n%s\n' "$browser" "$driver"
}

find_both && exit 0
[[ $EUID -eq 0 ]] ||
  cannot "Chromium or ChromeDriver is not installed and this is not root (Debian: apt-get install ${PACKAGES[*]})"
[[ ${DMFCFLOW_BROWSER_INSTALL:-0} == 1 ]] ||
  cannot "Chromium or ChromeDriver is not installed; set DMFCFLOW_BROWSER_INSTALL=1 to apt-get install ${PACKAGES[*]}"
command -v apt-get >/dev/null || cannot "Chromium is not installed and there is no apt-get"
echo "chromium_up: installing ${PACKAGES[*]} (log: $LOG)" >&2
export DEBIAN_FRONTEND=noninteractive
if ! apt-get install -y -q "${PACKAGES[@]}" >"$LOG" 2>&1; then
  { apt-get update -q >>"$LOG" 2>&1 && apt-get install -y -q "${PACKAGES[@]}" >>"$LOG" 2>&1; } ||
    cannot "apt-get install ${PACKAGES[*]} failed (see $LOG)"
fi
find_both || cannot "apt-get installed ${PACKAGES[*]} but chromium or chromedriver is not on PATH"
