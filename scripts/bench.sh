#!/usr/bin/env bash
# Benchmarks (not tests; scripts/test.sh does not run them): the H2 and H∞ synthesis-time
# tables of the README, natively, then compiled to WebAssembly and run in Node.js.
# Arguments go to both runs unchanged:
#
#   scripts/bench.sh [--quick] [--sizes 10,100,1000] [--brute-max N] [--budget S] [--only h2|hinf|rig|view|bicycle]
#
# The tables (markdown) go to stdout, progress and build output to stderr, e.g.
#   scripts/bench.sh > bench.md
# The full run takes about 10 minutes on 2 cores (most of it the brute force: to N = 300
# natively, to N = 200 in wasm); --quick about 3. Nothing is downloaded: run scripts/setup.sh once first.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"

load() { printf -- '- load average at %s: %s\n' "$1" "$(cut -d' ' -f1-3 /proc/loadavg)"; }

echo "## Machine"
echo
printf -- '- %s, %s cores (nproc)\n' "$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n1)" "$(nproc)"
printf -- '- %s; node %s\n' "$(rustc --version)" "$(node --version)"
printf -- '- measured %s\n' "$(date -u '+%Y-%m-%d %H:%M UTC')"
echo

echo "## Native (cargo bench, release)"
echo
cargo bench -p preview-core --features bench --bench synthesis --no-run >&2
load "start of the native run"
echo
cargo bench -p preview-core --features bench --bench synthesis -- "$@"
load "end of the native run"
echo

echo "## WebAssembly in Node.js (wasm-pack --release, wasm32-unknown-unknown)"
echo
wasm-pack build wasm --release --target nodejs --out-dir bench/pkg -- --features bench >&2
load "start of the wasm run"
echo
# The brute force is ~15× slower in wasm than natively (faer without SIMD): stop it at
# N = 200 there unless the arguments say otherwise.
node wasm/bench/run.mjs --brute-max 200 "$@"
load "end of the wasm run"
