#!/usr/bin/env bash
# Runs every test of Preview Lab; fails on the first failure.
#
#   0. scripts/check-*.py           no import circles between files; README/docs links resolve
#   1. scripts/setup.sh             installs what a fresh machine lacks
#   2. cargo fmt --check            the code is formatted as rustfmt.toml says
#   3. cargo clippy                 no lint warnings (-D warnings), tests and benches included
#   4. cargo test --workspace       native unit and integration tests (charts via SVG),
#      --all-features               the benchmarks' own included
#   5. wasm-pack test --node wasm   the bindings compiled to WebAssembly, run in Node.js
#   6. wasm-pack build (dev)        the page's WebAssembly, into www/pkg/
#   7. node --test tests/browser    the page in headless Chromium, served on loopback
#
# The page is built with --dev for the browser test: the dev profile shares compiled
# dependencies with stage 3 (same profile, same target), where --release would compile
# them all again. scripts/serve.sh builds --release.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"

timings=()
stage() {
  local name=$1; shift
  printf '\n[test] === %s: %s\n' "$name" "$*"
  local start=$SECONDS
  "$@"
  timings+=("$(printf '%-26s %4ds' "$name" $((SECONDS - start)))")
}

server_pid=""
stop_server() { [ -z "$server_pid" ] || kill "$server_pid" 2>/dev/null || true; }
trap stop_server EXIT

# Serves www/ on a free loopback port (the kernel picks it) and exports its URL.
serve_www() {
  local log
  log=$(mktemp)
  python3 -u -m http.server 0 --bind 127.0.0.1 --directory www >"$log" 2>&1 &
  server_pid=$!
  local port=""
  for _ in $(seq 100); do
    port=$(sed -n 's/.* port \([0-9]*\).*/\1/p' "$log" | head -n1)
    [ -n "$port" ] && break
    kill -0 "$server_pid" 2>/dev/null || { cat "$log" >&2; return 1; }
    sleep 0.1
  done
  [ -n "$port" ] || { echo "the static server did not start" >&2; cat "$log" >&2; return 1; }
  export PREVIEW_URL="http://127.0.0.1:$port/"
  echo "serving www/ at $PREVIEW_URL"
}

browser_tests() {
  serve_www
  (cd tests/browser && node --test)
}

# rustfmt and clippy are required (scripts/setup.sh adds them with rustup): a toolchain
# without them fails here rather than skipping the check.
require() {
  "$@" --version >/dev/null 2>&1 || { echo "$* is not installed: run scripts/setup.sh (rustup component add)" >&2; return 1; }
}
check_format() {
  require cargo fmt
  cargo fmt --all --check
}
check_lints() {
  require cargo clippy
  cargo clippy --workspace --all-targets --all-features -- -D warnings
}

stage "import circles" python3 scripts/check-imports.py
stage "links" python3 scripts/check-links.py
stage setup bash scripts/setup.sh
stage "cargo fmt --check" check_format
stage "cargo clippy" check_lints
stage "cargo test" cargo test --workspace --all-features
stage "wasm-pack test --node" wasm-pack test --node wasm
stage "wasm-pack build --dev" wasm-pack build wasm --dev --target web --out-dir ../www/pkg
stage "browser tests" browser_tests

printf '\n[test] all tests passed; seconds per stage:\n'
printf '  %s\n' "${timings[@]}"
