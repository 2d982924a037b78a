#!/usr/bin/env bash
# OS packages the test suite uses: espeak-ng (a real speech recording for the pitch tests).
# Idempotent and quiet; never fails CI: where apt is missing or offline the test skips itself.
set -u
if command -v espeak-ng >/dev/null 2>&1; then
    exit 0
fi
if ! command -v apt-get >/dev/null 2>&1; then
    echo "os-packages: apt-get not available; espeak-ng tests will be skipped" >&2
    exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then SUDO="sudo -n"; else
        echo "os-packages: not root and no sudo; espeak-ng tests will be skipped" >&2
        exit 0
    fi
fi
export DEBIAN_FRONTEND=noninteractive
if ! $SUDO apt-get install -y -qq --no-install-recommends espeak-ng >/dev/null 2>&1; then
    $SUDO apt-get update -qq >/dev/null 2>&1 || true
    $SUDO apt-get install -y -qq --no-install-recommends espeak-ng >/dev/null 2>&1 \
        || echo "os-packages: could not install espeak-ng; its tests will be skipped" >&2
fi
exit 0
