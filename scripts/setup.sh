#!/usr/bin/env bash
# Installs what a fresh machine lacks for building and testing Preview Lab, and skips
# whatever is already there. Safe to run any number of times.
#
#   scripts/setup.sh                   everything: build, export-test and browser-test tools
#   scripts/setup.sh --without-browser only what building the page needs
#
# Build tools: the wasm32-unknown-unknown target, wasm-pack, and wasm-bindgen-cli at
# exactly the version wasm/Cargo.toml pins (wasm-pack would otherwise try to download
# one). Export-test tools: Debian's octave with its control package, and numpy in a
# project-local Python virtual environment (.venv/). Browser-test tools: Debian's
# chromium and the npm packages of tests/browser.
set -euo pipefail
cd "$(dirname "$0")/.."

WASM_PACK_VERSION=0.15.1

browser=1
case "${1:-}" in
  "") ;;
  --without-browser) browser=0 ;;
  *) echo "usage: scripts/setup.sh [--without-browser]" >&2; exit 2 ;;
esac

say() { printf '[setup] %s\n' "$*"; }
die() { printf '[setup] error: %s\n' "$*" >&2; exit 1; }

# cargo install puts its programs here; a fresh shell may not have it on PATH yet.
export PATH="${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"
command -v cargo >/dev/null || die "cargo not found: install Rust with rustup (https://rustup.rs)"

# The wasm-bindgen command line must match the crate version pinned in wasm/Cargo.toml.
BINDGEN_VERSION=$(sed -n 's/^wasm-bindgen *= *"=\([0-9.]*\)".*/\1/p' wasm/Cargo.toml)
[ -n "$BINDGEN_VERSION" ] || die "cannot read the pinned wasm-bindgen version (wasm-bindgen = \"=x.y.z\") from wasm/Cargo.toml"

if rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  say "wasm32 target present"
else
  say "adding the wasm32-unknown-unknown target"
  rustup target add wasm32-unknown-unknown
fi

# The test command checks formatting and lints: rustfmt and clippy are required.
for component in rustfmt clippy; do
  if rustup component list --installed | grep -q "^$component"; then
    say "$component present"
  else
    say "adding the $component component"
    rustup component add "$component"
  fi
done

if command -v wasm-pack >/dev/null && [ "$(wasm-pack --version)" = "wasm-pack $WASM_PACK_VERSION" ]; then
  say "wasm-pack $WASM_PACK_VERSION present"
else
  say "building wasm-pack $WASM_PACK_VERSION from crates.io (about 5 minutes)"
  cargo install wasm-pack --version "$WASM_PACK_VERSION" --force
fi

# wasm-bindgen-cli also provides wasm-bindgen-test-runner, which `wasm-pack test` uses.
if command -v wasm-bindgen >/dev/null && command -v wasm-bindgen-test-runner >/dev/null \
  && [ "$(wasm-bindgen --version)" = "wasm-bindgen $BINDGEN_VERSION" ]; then
  say "wasm-bindgen-cli $BINDGEN_VERSION present"
else
  say "building wasm-bindgen-cli $BINDGEN_VERSION from crates.io (about 10 minutes)"
  cargo install wasm-bindgen-cli --version "$BINDGEN_VERSION" --force
fi

if [ "$browser" = 0 ]; then
  say "done (without the browser-test tools)"
  exit 0
fi

# Installs Debian packages (as root, or through sudo); the package lists are updated once.
apt_updated=0
apt_install() {
  local sudo=""
  if [ "$(id -u)" != 0 ]; then
    command -v sudo >/dev/null || die "installing $* needs root: run 'apt-get install $*' as root"
    sudo=sudo
  fi
  if [ "$apt_updated" = 0 ]; then
    $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq
    apt_updated=1
  fi
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$@" >/dev/null
}

# The export tests run the exported controller in GNU Octave (with its control package,
# for ss) and in Python with numpy and python-control (for ss) from the project's own
# virtual environment, .venv/.
if command -v octave-cli >/dev/null && octave-cli --eval "pkg load control" >/dev/null 2>&1; then
  say "octave-cli and its control package present"
else
  say "installing Debian's octave and octave-control (about a minute)"
  apt_install --no-install-recommends octave octave-control
fi
if [ -x .venv/bin/python ] && .venv/bin/python -c "import numpy, control" 2>/dev/null; then
  say "numpy and python-control in .venv present"
else
  say "creating .venv with numpy and python-control from PyPI (about a minute)"
  python3 -m venv .venv
  .venv/bin/pip install --quiet --disable-pip-version-check "numpy>=1.24" "control>=0.10"
fi

if [ -x /usr/bin/chromium ]; then
  say "chromium present"
else
  say "installing Debian's chromium"
  apt_install chromium
fi

command -v npm >/dev/null || die "npm not found: install Node.js 20 or newer"
# Installed packages must match the lock file exactly; `npm ci` reinstalls them if not.
locked=$(node -p "require('./tests/browser/package-lock.json').packages['node_modules/playwright-core'].version")
installed=$(node -p "try { require('./tests/browser/node_modules/playwright-core/package.json').version } catch { '' }")
if [ "$installed" = "$locked" ]; then
  say "playwright-core $locked present"
else
  say "installing the npm packages of tests/browser (playwright-core $locked)"
  (cd tests/browser && npm ci --no-audit --no-fund)
fi
say "done"
