#!/usr/bin/env bash
# Benchmark (not a test; scripts/test.sh does not run it): the page's edit → redraw time.
# Builds the release page (as scripts/serve.sh does), serves www/ on a free local port and
# drives it in headless Chromium (tests/browser/bench-page.mjs), which prints a markdown
# table per preset and N. Arguments go to the driver:
#
#   scripts/bench-page.sh [--edits 15] [--sizes 10,100,300,1000] [--only siso_h2,rig-force] [--walk]
#       [--drag siso_h2,toolbox_demo | none] [--drag-moves 120]   (dragging a plant root)
#
# Needs scripts/setup.sh to have run once (wasm-pack, Chromium, tests/browser/node_modules).
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"

if [ "${BENCH_PAGE_NO_BUILD:-}" = "" ]; then
  wasm-pack build wasm --release --target web --out-dir ../www/pkg >&2
fi
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
python3 -m http.server "$port" --bind 127.0.0.1 --directory "${BENCH_PAGE_WWW:-www}" >/dev/null 2>&1 &
server=$!
trap 'kill "$server"' EXIT
for _ in $(seq 50); do
  python3 -c "import urllib.request; urllib.request.urlopen('http://127.0.0.1:$port/')" 2>/dev/null && break
  sleep 0.1
done
printf -- '- %s, %s cores; load average %s; %s\n\n' "$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n1)" \
  "$(nproc)" "$(cut -d' ' -f1-3 /proc/loadavg)" "$(date -u '+%Y-%m-%d %H:%M UTC')"
cd tests/browser
PREVIEW_URL="http://127.0.0.1:$port/" node bench-page.mjs "$@"
