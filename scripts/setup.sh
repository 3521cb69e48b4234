#!/usr/bin/env bash
# Installs what a fresh machine lacks for building and testing Preview Lab, and skips
# whatever is already there. Safe to run any number of times.
#
#   - the wasm32-unknown-unknown target
#   - wasm-pack, and wasm-bindgen-cli at exactly the version wasm/Cargo.toml pins
#   - Debian's chromium (browser tests) and the npm packages in tests/browser
set -euo pipefail
cd "$(dirname "$0")/.."

say() { printf '[setup] %s\n' "$*"; }

# The wasm-bindgen command line must match the crate version pinned in wasm/Cargo.toml.
BINDGEN_VERSION=$(sed -n 's/^wasm-bindgen *= *"=\([0-9.]*\)".*/\1/p' wasm/Cargo.toml)
[ -n "$BINDGEN_VERSION" ] || { echo "cannot read the pinned wasm-bindgen version from wasm/Cargo.toml" >&2; exit 1; }

if rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  say "wasm32 target present"
else
  say "adding wasm32-unknown-unknown target"
  rustup target add wasm32-unknown-unknown
fi

if command -v wasm-pack >/dev/null 2>&1; then
  say "wasm-pack present: $(wasm-pack --version)"
else
  say "building wasm-pack from crates.io (a few minutes)"
  cargo install wasm-pack
fi

if command -v wasm-bindgen >/dev/null 2>&1 && wasm-bindgen --version | grep -q " $BINDGEN_VERSION\$"; then
  say "wasm-bindgen-cli $BINDGEN_VERSION present"
else
  say "building wasm-bindgen-cli $BINDGEN_VERSION from crates.io (several minutes)"
  cargo install wasm-bindgen-cli --version "$BINDGEN_VERSION" --force
fi

if [ "${PREVIEW_SKIP_BROWSER:-0}" = 1 ]; then
  say "PREVIEW_SKIP_BROWSER=1: not installing chromium or npm packages"
  exit 0
fi

if [ -x /usr/bin/chromium ]; then
  say "chromium present"
else
  say "installing Debian's chromium"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq chromium >/dev/null
fi

if [ -d tests/browser/node_modules/playwright-core ]; then
  say "playwright-core present"
else
  say "installing npm packages for the browser tests"
  (cd tests/browser && npm ci --no-audit --no-fund)
fi
say "done"
