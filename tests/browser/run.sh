#!/usr/bin/env bash
# The browser tests of `prism serve` (tests/browser/test_serve.py) against a
# debug build. Needs Chromium and its WebDriver (Debian: chromium,
# chromium-driver); without them it says so and exits 0.
# Usage: tests/browser/run.sh [SCREENSHOT_DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
driver=$(command -v chromedriver || true)
if [[ -z "$driver" || -z "$(command -v chromium || command -v chromium-browser || true)" ]]; then
    echo "skipped: the browser tests need chromium and chromedriver (apt-get install chromium chromium-driver)"
    exit 0
fi
cargo build -p prism-cli --locked --quiet
exec python3 tests/browser/test_serve.py "$PWD/target/debug/prism" "$driver" "$@"
