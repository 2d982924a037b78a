#!/usr/bin/env bash
# OS packages the test suite uses, from Debian's registry:
#   espeak-ng        real speech for the pitch, recogniser and browser tests
#   sox              resampling and measuring that speech
#   redis-server     the scale-out store's integration and fault tests
#   chromium, chromium-driver   the browser platform's tests (Selenium, headless)
#   firefox-esr      the platform's second browser (WebDriver BiDi, no driver download)
# Idempotent and quiet; never fails CI: where apt is missing or offline the dependent tests
# skip themselves with a reason.
set -u
PACKAGES=(espeak-ng sox redis-server chromium chromium-driver firefox-esr)
COMMANDS=(espeak-ng sox redis-server chromium chromedriver firefox-esr)

missing=()
for i in "${!PACKAGES[@]}"; do
    command -v "${COMMANDS[$i]}" >/dev/null 2>&1 || missing+=("${PACKAGES[$i]}")
done
if [ "${#missing[@]}" -eq 0 ]; then
    exit 0
fi
if ! command -v apt-get >/dev/null 2>&1; then
    echo "os-packages: apt-get not available; tests needing ${missing[*]} will be skipped" >&2
    exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then SUDO="sudo -n"; else
        echo "os-packages: not root and no sudo; tests needing ${missing[*]} will be skipped" >&2
        exit 0
    fi
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq >/dev/null 2>&1 || echo "os-packages: apt-get update failed" >&2
for package in "${missing[@]}"; do
    $SUDO apt-get install -y -qq --no-install-recommends "$package" >/dev/null 2>&1 \
        || echo "os-packages: could not install $package; its tests will be skipped" >&2
done
exit 0
