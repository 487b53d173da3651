#!/usr/bin/env bash
# The Octave backend's tests need octave-cli. Install it (Debian) when missing
# and we are root, as in CI; otherwise say why its tests will be skipped.
set -euo pipefail
command -v octave-cli >/dev/null 2>&1 && exit 0
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "installing GNU Octave (apt-get) for the Octave backend's tests"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends octave >/dev/null
elif [ -n "${CI:-}" ]; then
    echo "error: CI needs octave-cli for the Octave tests and cannot install it" >&2
    exit 1
else
    echo "warning: octave-cli missing and not root: the Octave tests will be skipped" >&2
fi
