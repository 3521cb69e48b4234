//! The synthesis-time benchmarks of `preview_core::benchmark`, compiled to WebAssembly
//! (feature `bench`, off in the page's build) so that they can be run in Node.js by
//! `wasm/bench/run.mjs`: the same measurements as the native
//! `cargo bench -p preview-core --features bench --bench synthesis`, timed with `performance.now()`
//! (`--clock wall`) or Node's `process.cpuUsage()` (`--clock cpu`).

use preview_core::benchmark::{Options, TimeKind, run};
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
extern "C" {
    /// Milliseconds since the time origin (a global in Node.js ≥ 16 and in browsers).
    #[wasm_bindgen(js_namespace = performance, js_name = now)]
    fn performance_now() -> f64;

    /// `{ user, system }`: microseconds of CPU time of the Node.js process.
    type CpuUsage;
    #[wasm_bindgen(catch, js_namespace = process, js_name = cpuUsage)]
    fn cpu_usage() -> Result<CpuUsage, JsValue>;
    #[wasm_bindgen(method, getter)]
    fn user(this: &CpuUsage) -> f64;
    #[wasm_bindgen(method, getter)]
    fn system(this: &CpuUsage) -> f64;

    /// Progress lines go to stderr, keeping stdout for the tables.
    #[wasm_bindgen(js_namespace = console, js_name = error)]
    fn console_error(line: &str);
}

/// Seconds of CPU time of the process, if `process.cpuUsage` exists (Node.js).
fn cpu_seconds() -> Option<f64> {
    cpu_usage().ok().map(|u| (u.user() + u.system()) * 1e-6)
}

/// Runs the benchmarks that `args` select (the native bench's arguments, separated by
/// white space, e.g. `"--quick --only h2"`) and returns the tables as markdown.
/// Progress lines are printed with `console.error` as each N completes.
#[wasm_bindgen(js_name = runBenchmarks)]
pub fn run_benchmarks(args: &str) -> Result<String, JsError> {
    let options = Options::parse(args.split_whitespace()).map_err(|e| JsError::new(&e.to_string()))?;
    let clock: Box<dyn Fn() -> f64> = match options.time {
        TimeKind::Wall => Box::new(|| performance_now() * 1e-3),
        TimeKind::Cpu => {
            cpu_seconds()
                .ok_or_else(|| JsError::new("--clock cpu needs Node.js's process.cpuUsage(); use --clock wall"))?;
            Box::new(|| cpu_seconds().unwrap_or(f64::NAN))
        }
    };
    let tables = run(&options, &*clock, &mut |line| console_error(line)).map_err(|e| JsError::new(&e.to_string()))?;
    Ok(tables.iter().map(|t| t.to_markdown()).collect::<Vec<_>>().join("\n"))
}
