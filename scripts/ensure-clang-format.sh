#!/usr/bin/env bash
# The generated C and C++ are checked against the committed .clang-format
# (tests/test_codegen_readability.py). Install clang-format (Debian) when missing
# and we are root, as in CI; otherwise say why its test will be skipped.
set -euo pipefail
command -v clang-format >/dev/null 2>&1 && exit 0
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "installing clang-format (apt-get) for the generated code's style check"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends clang-format >/dev/null
elif [ -n "${CI:-}" ]; then
    echo "error: CI needs clang-format for the style check and cannot install it" >&2
    exit 1
else
    echo "warning: clang-format missing and not root: the style check will be skipped" >&2
fi
