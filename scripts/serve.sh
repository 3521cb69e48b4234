#!/usr/bin/env bash
# Builds the playground and serves it on this machine:
#
#   scripts/serve.sh [PORT]      (default 8000)
#
# Installs the build tools if missing (scripts/setup.sh --without-browser), compiles the
# bindings to WebAssembly into www/pkg/, and serves www/ until Ctrl-C.
set -euo pipefail
cd "$(dirname "$0")/.."

port=${1:-8000}
case "$port" in
  ''|*[!0-9]*) echo "usage: scripts/serve.sh [PORT]" >&2; exit 2 ;;
esac

bash scripts/setup.sh --without-browser
export PATH="${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"
wasm-pack build wasm --release --target web --out-dir ../www/pkg

echo "Preview Lab: http://127.0.0.1:$port/   (Ctrl-C stops the server)"
exec python3 -m http.server "$port" --bind 127.0.0.1 --directory www
