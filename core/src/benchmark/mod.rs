//! Synthesis-time benchmarks of the efficient preview syntheses against the brute force
//! (thesis §1.3, Fig. 1.6 and Fig. 6.7), shared by the native bench
//! (`cargo bench -p preview-core --features bench --bench synthesis`) and the WebAssembly build run in
//! Node.js (`preview-wasm` with feature `bench`, `wasm/bench/run.mjs`), so that both
//! measure exactly the same thing. Time comes from a caller-supplied clock (seconds):
//! `std::time::Instant` natively, `performance.now()` in JavaScript. Beside them, the
//! rig controllers against their 1 ms sample ([`rig`]), the page's pipeline ([`view`])
//! and the cost of a simulated second of the nonlinear bicycle ([`bicycle`]).
//!
//! Timing is robust to a loaded machine: one warm-up call, then as many repeats as fit
//! in a time budget (at least [`MIN_RUNS`], at most [`MAX_RUNS`]), and the median. A call
//! longer than [`SINGLE_RUN_ABOVE`] is timed once (its warm-up), and the table says so.

pub mod bicycle;
pub mod h2;
pub mod hinf;
pub mod plant;
pub mod rig;
pub mod view;

use crate::error::{Error, Result};

/// The clock: seconds since any fixed origin.
pub type Clock<'a> = &'a dyn Fn() -> f64;

/// Receives one progress line at a time (the tables are returned at the end).
pub type Log<'a> = &'a mut dyn FnMut(&str);

/// Repeats after the warm-up, at least.
pub const MIN_RUNS: usize = 3;
/// Seconds: a warm-up call longer than this is the only run.
pub const SINGLE_RUN_ABOVE: f64 = 2.0;
/// Repeats after the warm-up, at most.
pub const MAX_RUNS: usize = 101;

/// Preview lengths of the full run (thesis §1.3 goes to N = 1000; we go 10× further).
pub const SIZES: [usize; 8] = [10, 30, 100, 200, 300, 1000, 3000, 10000];
/// Preview lengths of `--quick`.
pub const QUICK_SIZES: [usize; 4] = [10, 100, 200, 1000];
/// The growth exponent is fitted over N ≥ this (below it the N-independent plant-sized
/// work dominates).
pub const FIT_FROM: usize = 100;

/// Which benchmark to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Which {
    H2,
    Hinf,
    Both,
    /// The rig controllers against the 1 ms sample ([`rig`]).
    Rig,
    /// The page's pipeline per preset and N ([`view`]).
    View,
    /// A simulated second of the nonlinear bicycle ([`bicycle`]).
    Bicycle,
}

/// What the caller's clock measures (the entry points supply the clock).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimeKind {
    /// Elapsed real time.
    Wall,
    /// CPU time of the measuring thread (natively) or process (Node.js): on a shared,
    /// loaded machine close to what an idle machine's wall clock would show, since the
    /// syntheses are single-threaded.
    Cpu,
}

impl TimeKind {
    /// How the tables name it.
    pub fn describe(self) -> &'static str {
        match self {
            TimeKind::Wall => "wall-clock times",
            TimeKind::Cpu => "CPU times",
        }
    }
}

/// What to measure.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Preview lengths N, ascending.
    pub sizes: Vec<usize>,
    /// The brute force runs for N ≤ this only.
    pub brute_max: usize,
    /// Seconds of repeats per measured quantity (after one warm-up call).
    pub budget: f64,
    pub which: Which,
    /// What the clock measures (`--clock wall|cpu`).
    pub time: TimeKind,
}

impl Default for Options {
    fn default() -> Self {
        Options { sizes: SIZES.to_vec(), brute_max: 300, budget: 1.0, which: Which::Both, time: TimeKind::Wall }
    }
}

impl Options {
    /// `--quick`: fewer N, brute force to N = 200 (where the speed-up target is read),
    /// a short budget.
    pub fn quick() -> Self {
        Options { sizes: QUICK_SIZES.to_vec(), brute_max: 200, budget: 0.2, ..Options::default() }
    }

    /// A smoke run (N = 10 only, no time budget): what `cargo test --benches` runs
    /// when it executes the bench binary in test mode.
    pub fn smoke() -> Self {
        Options { sizes: vec![10], brute_max: 10, budget: 0.0, ..Options::default() }
    }

    /// Reads command-line arguments: `--quick`, `--sizes 10,100,1000`,
    /// `--brute-max N`, `--budget SECONDS`, `--only h2|hinf|rig|view|bicycle`, `--clock wall|cpu`.
    /// `--bench` (which `cargo bench` passes) is ignored. Later arguments override
    /// earlier ones (`--quick` resets all but `--only` and `--clock`).
    pub fn parse<S: AsRef<str>>(args: impl IntoIterator<Item = S>) -> Result<Self> {
        let mut options = Options::default();
        let mut args = args.into_iter();
        while let Some(arg) = args.next() {
            let arg = arg.as_ref();
            let mut value = || {
                args.next()
                    .map(|v| v.as_ref().to_string())
                    .ok_or_else(|| bad_argument(arg, "has no value", "give a value after it"))
            };
            match arg {
                "--bench" => {}
                "--quick" => {
                    options = Options { which: options.which, time: options.time, ..Options::quick() };
                }
                "--sizes" => options.sizes = parse_sizes(&value()?)?,
                "--brute-max" => options.brute_max = parse_number(arg, &value()?)?,
                "--budget" => options.budget = parse_number(arg, &value()?)?,
                "--only" => {
                    options.which = match value()?.as_str() {
                        "h2" => Which::H2,
                        "hinf" => Which::Hinf,
                        "rig" => Which::Rig,
                        "view" => Which::View,
                        "bicycle" => Which::Bicycle,
                        other => {
                            return Err(bad_argument(
                                arg,
                                &format!("is {other:?}"),
                                "use --only h2, hinf, rig, view or bicycle",
                            ));
                        }
                    }
                }
                "--clock" => {
                    options.time = match value()?.as_str() {
                        "wall" => TimeKind::Wall,
                        "cpu" => TimeKind::Cpu,
                        other => {
                            return Err(bad_argument(arg, &format!("is {other:?}"), "use --clock wall or --clock cpu"));
                        }
                    }
                }
                other => {
                    return Err(bad_argument(
                        other,
                        "is not an option",
                        "use --quick, --sizes 10,100,1000, --brute-max N, --budget SECONDS, --only h2|hinf|rig|view|bicycle or --clock wall|cpu",
                    ));
                }
            }
        }
        Ok(options)
    }
}

fn bad_argument(arg: &str, problem: &str, fix: &str) -> Error {
    Error::input(format!("benchmark argument {arg}"), problem, fix)
}

fn parse_number<T: std::str::FromStr>(arg: &str, text: &str) -> Result<T> {
    text.trim()
        .parse()
        .map_err(|_| bad_argument(arg, &format!("{text:?} is not a number"), "give a non-negative number"))
}

fn parse_sizes(text: &str) -> Result<Vec<usize>> {
    let mut sizes = text.split(',').map(|s| parse_number("--sizes", s)).collect::<Result<Vec<usize>>>()?;
    sizes.sort_unstable();
    sizes.dedup();
    Ok(sizes)
}

/// A measured duration: the median of `runs` timed calls (1: the warm-up call alone).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    pub seconds: f64,
    pub runs: usize,
}

impl Timing {
    /// The duration of one of `count` equal parts.
    pub fn per(self, count: usize) -> Timing {
        Timing { seconds: self.seconds / count as f64, runs: self.runs }
    }
}

/// Times `f`: one warm-up call, then as many repeats as fit in `budget` seconds (at
/// least [`MIN_RUNS`], at most [`MAX_RUNS`]; none when the warm-up alone took longer
/// than [`SINGLE_RUN_ABOVE`]), and returns the median. Each result passes through
/// `black_box` so the work cannot be optimised away.
pub fn measure<T>(clock: Clock, budget: f64, mut f: impl FnMut() -> Result<T>) -> Result<Timing> {
    let mut timed = || -> Result<f64> {
        let start = clock();
        std::hint::black_box(f()?);
        Ok(clock() - start)
    };
    let warm_up = timed()?;
    let runs =
        if warm_up > SINGLE_RUN_ABOVE { 0 } else { ((budget / warm_up.max(1e-9)) as usize).clamp(MIN_RUNS, MAX_RUNS) };
    if runs == 0 {
        return Ok(Timing { seconds: warm_up, runs: 1 });
    }
    let samples = (0..runs).map(|_| timed()).collect::<Result<Vec<f64>>>()?;
    Ok(Timing { seconds: median(samples), runs })
}

/// The median (mean of the middle two for an even count); NaN for none.
pub fn median(mut samples: Vec<f64>) -> f64 {
    if samples.is_empty() {
        return f64::NAN;
    }
    samples.sort_by(f64::total_cmp);
    let mid = samples.len() / 2;
    if samples.len() % 2 == 1 { samples[mid] } else { 0.5 * (samples[mid - 1] + samples[mid]) }
}

/// The least-squares slope k of log t against log N (t ∝ N^k) over the points with
/// N ≥ `from`; `None` with fewer than two such points.
pub fn growth_exponent(points: &[(usize, f64)], from: usize) -> Option<f64> {
    let (xs, ys): (Vec<f64>, Vec<f64>) =
        points.iter().filter(|p| p.0 >= from && p.0 > 0).map(|p| ((p.0 as f64).ln(), p.1.ln())).unzip();
    if xs.len() < 2 {
        return None;
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (mx, my) = (mean(&xs), mean(&ys));
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    Some(sxy / sxx)
}

/// `seconds` with a unit and three significant digits: `0.412 ms`, `2.70 s`.
pub fn format_seconds(seconds: f64) -> String {
    let (value, unit) = match seconds {
        s if s < 1e-6 => (s * 1e9, "ns"),
        s if s < 1e-3 => (s * 1e6, "µs"),
        s if s < 1.0 => (s * 1e3, "ms"),
        s => (s, "s"),
    };
    format!("{} {unit}", significant(value, 3))
}

/// A timing cell: the median, with `(1 run)` when it is a single cold call.
fn timing_cell(t: &Timing) -> String {
    if t.runs == 1 { format!("{} (1 run)", format_seconds(t.seconds)) } else { format_seconds(t.seconds) }
}

/// A ratio such as `1 234×` or `9.8×`.
pub fn format_ratio(ratio: f64) -> String {
    format!("{}×", significant(ratio, 3))
}

/// `value` (≥ 0) with `digits` significant digits, thousands separated by thin spaces
/// once it has no decimals.
fn significant(value: f64, digits: usize) -> String {
    if !value.is_finite() || value == 0.0 {
        return format!("{value}");
    }
    let magnitude = value.abs().log10().floor() as i32;
    let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
    let text = format!("{value:.decimals$}");
    if decimals > 0 {
        return text;
    }
    let digits: Vec<char> = text.chars().collect();
    let mut grouped = String::new();
    for (i, c) in digits.iter().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            grouped.push('\u{2009}');
        }
        grouped.push(*c);
    }
    grouped
}

/// A table of results with a title and summary lines, printed as markdown.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub title: String,
    pub headers: Vec<String>,
    pub rows: Vec<Vec<String>>,
    /// Lines printed under the table as a list.
    pub summary: Vec<String>,
}

impl Table {
    /// The table in GitHub markdown: a bold title line, the table with right-aligned
    /// columns, then the summary as a list.
    pub fn to_markdown(&self) -> String {
        let line = |cells: &[String]| format!("| {} |\n", cells.join(" | "));
        let mut out = format!("**{}**\n\n", self.title);
        out += &line(&self.headers);
        out += &line(&vec!["---:".to_string(); self.headers.len()]);
        for row in &self.rows {
            out += &line(row);
        }
        if !self.summary.is_empty() {
            out.push('\n');
            for s in &self.summary {
                out += &format!("- {s}\n");
            }
        }
        out
    }
}

/// Runs the benchmarks `options` select and returns their tables. A smoke run of the
/// same benchmarks goes first and is discarded: it warms caches and, in WebAssembly,
/// lets the engine compile the hot code with its optimising tier before anything is
/// timed (a cold first call in Node.js was measured 50× slower).
pub fn run(options: &Options, clock: Clock, log: Log) -> Result<Vec<Table>> {
    let smoke = Options { which: options.which, time: options.time, ..Options::smoke() };
    if *options != smoke {
        run_once(&smoke, clock, &mut |_| {})?;
    }
    run_once(options, clock, log)
}

fn run_once(options: &Options, clock: Clock, log: Log) -> Result<Vec<Table>> {
    let mut tables = Vec::new();
    if matches!(options.which, Which::H2 | Which::Both) {
        tables.push(h2::run(options, clock, log)?);
    }
    if matches!(options.which, Which::Hinf | Which::Both) {
        tables.push(hinf::run(options, clock, log)?);
    }
    if options.which == Which::Rig {
        tables.push(rig::run(options, clock, log)?);
    }
    if options.which == Which::View {
        tables.push(view::run(options, clock, log)?);
    }
    if options.which == Which::Bicycle {
        tables.push(bicycle::run(options, clock, log)?);
    }
    Ok(tables)
}

/// The value at preview length `n` in `points`, if measured.
fn at(points: &[(usize, f64)], n: usize) -> Option<f64> {
    points.iter().find(|p| p.0 == n).map(|p| p.1)
}

/// "t(N = 1000) / t(N = 100) = 9.8× (linear: 10×)" when both were measured.
fn scaling_line(what: &str, points: &[(usize, f64)], from: usize, to: usize) -> Option<String> {
    let (a, b) = (at(points, from)?, at(points, to)?);
    Some(format!(
        "{what}: t(N = {to}) / t(N = {from}) = {} (linear growth would give {})",
        format_ratio(b / a),
        format_ratio(to as f64 / from as f64)
    ))
}

/// "growth exponent of …: k = 1.02 (N ≥ 100)" when there are two points to fit.
fn exponent_line(what: &str, points: &[(usize, f64)], from: usize) -> Option<String> {
    let k = growth_exponent(points, from)?;
    let (lo, hi) = (points.iter().map(|p| p.0).filter(|&n| n >= from).min()?, points.iter().map(|p| p.0).max()?);
    Some(format!("growth exponent of {what} (least squares on log t vs log N, N = {lo}…{hi}): k = {k:.2}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    #[test]
    fn growth_exponent_recovers_a_power_law() {
        let points: Vec<(usize, f64)> =
            [10, 100, 300, 1000, 10000].iter().map(|&n| (n, 3e-6 * (n as f64).powf(1.5))).collect();
        assert!((growth_exponent(&points, 100).unwrap() - 1.5).abs() < 1e-12);
        assert!(growth_exponent(&points, 10000).is_none());
        // A constant offset below N = 100 does not enter the fit.
        let mut bent = points.clone();
        bent[0].1 = 1.0;
        assert!((growth_exponent(&bent, 100).unwrap() - 1.5).abs() < 1e-12);
    }

    #[test]
    fn median_of_odd_and_even_counts() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 2.0, 3.0]), 2.5);
        assert!(median(vec![]).is_nan());
    }

    /// A fake clock that advances by the given steps, one per reading.
    fn fake_clock(steps: Vec<f64>) -> impl Fn() -> f64 {
        let (now, i) = (Cell::new(0.0), Cell::new(0));
        move || {
            now.set(now.get() + steps.get(i.get()).copied().unwrap_or(0.0));
            i.set(i.get() + 1);
            now.get()
        }
    }

    #[test]
    fn measure_takes_the_median_after_a_warm_up() {
        // Readings in pairs (start, end): warm-up 0.1 s, then 0.1, 0.5, 0.2 s.
        let clock = fake_clock(vec![0.0, 0.1, 0.0, 0.1, 0.0, 0.5, 0.0, 0.2]);
        let mut calls = 0;
        let t = measure(&clock, 0.35, || {
            calls += 1;
            Ok(calls)
        })
        .unwrap();
        assert_eq!(calls, 4);
        assert_eq!(t.runs, 3);
        assert!((t.seconds - 0.2).abs() < 1e-12);
    }

    #[test]
    fn measure_times_a_long_call_once() {
        let clock = fake_clock(vec![0.0, 5.0]);
        let mut calls = 0;
        let t = measure(&clock, 1.0, || {
            calls += 1;
            Ok(())
        })
        .unwrap();
        assert_eq!((calls, t.runs, t.seconds), (1, 1, 5.0));
        assert_eq!(timing_cell(&t), "5.00 s (1 run)");
    }

    #[test]
    fn measure_passes_errors_on() {
        let clock = fake_clock(vec![]);
        let r: Result<Timing> = measure(&clock, 1.0, || Err::<(), _>(Error::input("x", "bad", "fix")));
        assert!(r.is_err());
    }

    #[test]
    fn durations_and_ratios_read_well() {
        assert_eq!(format_seconds(4.12e-4), "412 µs");
        assert_eq!(format_seconds(2.7e-3), "2.70 ms");
        assert_eq!(format_seconds(3.3e-7), "330 ns");
        assert_eq!(format_seconds(12.34), "12.3 s");
        assert_eq!(format_ratio(6645.2), "6\u{2009}645×");
        assert_eq!(format_ratio(9.84), "9.84×");
    }

    #[test]
    fn options_parse_flags_and_reject_unknown_ones() {
        assert_eq!(Options::parse(["--bench"]).unwrap(), Options::default());
        let o = Options::parse([
            "--only",
            "hinf",
            "--clock",
            "cpu",
            "--quick",
            "--sizes",
            "1000,10,10",
            "--brute-max",
            "30",
        ])
        .unwrap();
        assert_eq!(
            (o.sizes, o.brute_max, o.which, o.budget, o.time),
            (vec![10, 1000], 30, Which::Hinf, 0.2, TimeKind::Cpu)
        );
        for bad in [&["--fast"][..], &["--sizes", "10,x"], &["--only", "h3"], &["--budget"], &["--clock", "sun"]] {
            let e = Options::parse(bad.iter().copied()).unwrap_err().to_string();
            assert!(e.contains("benchmark argument"), "{e}");
        }
    }

    #[test]
    fn tables_print_as_markdown() {
        let t = Table {
            title: "T".into(),
            headers: vec!["N".into(), "t".into()],
            rows: vec![vec!["10".into(), "1 ms".into()]],
            summary: vec!["k = 1".into()],
        };
        assert_eq!(t.to_markdown(), "**T**\n\n| N | t |\n| ---: | ---: |\n| 10 | 1 ms |\n\n- k = 1\n");
    }

    #[test]
    fn summary_lines_quote_ratios_and_exponents() {
        let points = [(100, 1e-3), (1000, 1e-2)];
        assert_eq!(
            scaling_line("x", &points, 100, 1000).unwrap(),
            "x: t(N = 1000) / t(N = 100) = 10.0× (linear growth would give 10.0×)"
        );
        assert!(scaling_line("x", &points, 100, 200).is_none());
        assert!(exponent_line("x", &points, 100).unwrap().ends_with("N = 100…1000): k = 1.00"));
    }
}
