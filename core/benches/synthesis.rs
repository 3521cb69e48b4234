//! The synthesis-time tables of docs/benchmarks.md: H2 and H∞ preview
//! synthesis against N for the thesis' §1.3 plant, efficient beside brute force, with
//! the fitted growth exponents and the H2 controller's step time. The measurements live
//! in `preview_core::benchmark`, shared with the WebAssembly run (`wasm/bench/run.mjs`).
//!
//! `cargo bench -p preview-core --features bench --bench synthesis -- [--quick] [--sizes 10,100,1000]
//! [--brute-max N] [--budget SECONDS] [--only h2|hinf|rig|view|bicycle] [--clock wall|cpu]`;
//! `scripts/bench.sh` runs it and the wasm twin. Progress goes to stderr, the markdown
//! tables to stdout. Run without `--bench` (as `cargo test --benches` does) it is a
//! quick smoke run at N = 10.

use preview_core::benchmark::{Options, TimeKind, run};
use preview_core::{Error, Result};
use std::process::ExitCode;
use std::time::Instant;

/// CPU time of this thread in seconds (`clock_gettime(CLOCK_THREAD_CPUTIME_ID)`, ns
/// resolution; /proc's schedstat only advances at scheduler ticks).
#[cfg(target_os = "linux")]
fn thread_cpu_seconds() -> Option<f64> {
    let t = rustix::time::clock_gettime(rustix::time::ClockId::ThreadCPUTime);
    Some(t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9)
}

/// No thread CPU-time clock elsewhere: `--clock cpu` is refused.
#[cfg(not(target_os = "linux"))]
fn thread_cpu_seconds() -> Option<f64> {
    None
}

/// The clock `kind` asks for.
fn clock(kind: TimeKind) -> Result<Box<dyn Fn() -> f64>> {
    match kind {
        TimeKind::Wall => {
            let origin = Instant::now();
            Ok(Box::new(move || origin.elapsed().as_secs_f64()))
        }
        TimeKind::Cpu => {
            thread_cpu_seconds().ok_or_else(|| {
                Error::input(
                    "benchmark argument --clock",
                    "cpu: no thread CPU-time clock on this system",
                    "use --clock wall",
                )
            })?;
            Ok(Box::new(|| thread_cpu_seconds().unwrap_or(f64::NAN)))
        }
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let options = if args.iter().any(|a| a == "--bench") { Options::parse(&args) } else { Ok(Options::smoke()) };
    let tables = options.and_then(|o| run(&o, &*clock(o.time)?, &mut |line| eprintln!("{line}")));
    match tables {
        Ok(tables) => {
            for t in tables {
                println!("{}", t.to_markdown());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("benchmark failed: {e}");
            ExitCode::FAILURE
        }
    }
}
