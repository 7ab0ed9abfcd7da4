#!/usr/bin/env bash
# Renders a deasim report in headless Chromium, as a reader would open it, and checks
# that the page loads with every figure present. Installs Debian's chromium if absent.
#   scripts/check-report.sh REPORT.html [SCREENSHOT.png]
set -euo pipefail
report=$(realpath "$1")
shot=${2:-$(dirname "$report")/screenshot.png}
if ! command -v chromium >/dev/null 2>&1; then
    echo "check-report: installing chromium (Debian package)" >&2
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq >/dev/null || echo "check-report: apt-get update failed; trying the install anyway" >&2
    apt-get install -y -qq chromium >/dev/null
fi
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
flags=(--headless --no-sandbox --disable-gpu --disable-background-networking --no-first-run
       --disable-component-update --disable-sync --disable-quic --user-data-dir="$profile")
dom=$(timeout 120 chromium "${flags[@]}" --virtual-time-budget=5000 --dump-dom "file://$report" 2>/dev/null)
expected=$(grep -o '<figure class="plot"' "$report" | wc -l)
rendered=$(grep -o '<figure class="plot"' <<<"$dom" | wc -l)
svgs=$(grep -o '<svg' <<<"$dom" | wc -l)
echo "check-report: $expected figures in the file, $rendered rendered, $svgs inline SVG"
if [ "$expected" -lt 1 ] || [ "$rendered" -ne "$expected" ] || [ "$svgs" -lt "$expected" ]; then
    echo "check-report: the rendered page lacks figures" >&2
    exit 1
fi
if grep -qiE '<script|src="https?:|href="https?:' "$report"; then
    echo "check-report: the report fetches from the network or runs scripts" >&2
    exit 1
fi
timeout 120 chromium "${flags[@]}" --hide-scrollbars --window-size=1500,2400 \
    --screenshot="$shot" "file://$report" >/dev/null 2>&1
size=$(stat -c %s "$shot")
# A PNG starts with \x89PNG; a blank page compresses to a few kB.
if [ "$(head -c 4 "$shot" | tail -c 3)" != "PNG" ] || [ "$size" -lt 20000 ]; then
    echo "check-report: screenshot $shot missing or blank ($size bytes)" >&2
    exit 1
fi
echo "check-report: ok (screenshot $shot, $size bytes)"
