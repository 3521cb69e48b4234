// Runs the synthesis-time benchmarks compiled to WebAssembly in Node.js and prints the
// markdown tables on stdout (progress on stderr). The same measurements as the native
// `cargo bench -p preview-core --features bench --bench synthesis`; arguments are passed on unchanged:
//
//   wasm-pack build wasm --release --target nodejs --out-dir bench/pkg -- --features bench
//   node wasm/bench/run.mjs [--quick] [--sizes 10,100,1000] [--brute-max N] [--budget S] [--only h2|hinf|rig|view|bicycle]
//
// scripts/bench.sh does both. wasm/bench/pkg/ is build output (gitignored).
import { createRequire } from 'node:module';
import { existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

const pkg = fileURLToPath(new URL('./pkg/preview_wasm.js', import.meta.url));
if (!existsSync(pkg)) {
  console.error(`${pkg} is missing: build it first with\n` +
    '  wasm-pack build wasm --release --target nodejs --out-dir bench/pkg -- --features bench');
  process.exit(2);
}
const { runBenchmarks } = createRequire(import.meta.url)(pkg);
if (typeof runBenchmarks !== 'function') {
  console.error(`${pkg} has no runBenchmarks: rebuild it with "-- --features bench"`);
  process.exit(2);
}
try {
  process.stdout.write(runBenchmarks(process.argv.slice(2).join(' ')));
} catch (e) {
  console.error(`benchmark failed: ${e.message ?? e}`);
  process.exit(1);
}
