//! A seeded, time-bounded structured fuzzer of the design reader and the synthesis: every
//! preset of `www/presets/` and every design of `tests/data/designs/` is mutated (deleted
//! keys, wrong types, ragged and empty matrices, extreme and subnormal numbers, NaN and
//! Infinity as text, odd preview lengths and levels γ, unstable plants, damaged text,
//! repeated keys, deep nesting, long strings) and run through `Design::from_json` and
//! then, case by case in turn, `synthesise` (what `preview synth` prints) or
//! `view::compute` (what the page shows), in this process. Every case must end in a
//! finite answer or an error;
//! a panic, a NaN in an answer, an error message that echoes more than a short quote of
//! the input, or a case far slower than the resource estimate fails the test.
//!
//! `cargo test -p preview-core --test fuzz` runs it for about a minute. The soak
//! (docs/robustness.md): `PREVIEW_FUZZ_SECONDS=1800 PREVIEW_FUZZ_SEED=7 cargo test
//! --release -p preview-core --test fuzz -- --nocapture`, which prints the counts per
//! mutation class and outcome.

use preview_core::Error;
use preview_core::design::{Budget, Design, estimate, synthesise};
use preview_core::random::SplitMix64;
use preview_core::view::{self, default_steps};
use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;
use std::time::Instant;

mod support;

use support::cli::has_long_decimal;

/// What a case may cost by the estimate before it is run (the rest count as refused):
/// small enough that a debug build runs a few thousand cases a minute.
const CASE_BUDGET: Budget = Budget { bytes: 64e6, seconds: 0.05 };

/// A case slower than this (seconds) is a hang.
const HANG_SECONDS: f64 = 30.0;

/// The longest error message accepted (a message quotes at most ~80 characters of the
/// user's text).
const MESSAGE_LIMIT: usize = 1200;

/// The designs the mutations start from.
fn seeds() -> Vec<(String, Value)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut out = Vec::new();
    for dir in ["www/presets", "tests/data/designs"] {
        let mut files: Vec<_> = std::fs::read_dir(root.join(dir)).unwrap().map(|e| e.unwrap().path()).collect();
        files.sort();
        for file in files.into_iter().filter(|f| f.extension().is_some_and(|e| e == "json")) {
            let v: Value = serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
            let design = v.get("design").cloned().unwrap_or(v);
            if design.get("Ts").is_some() {
                out.push((file.file_name().unwrap().to_string_lossy().into_owned(), design));
            }
        }
    }
    assert!(out.len() >= 10, "found only {} seed designs", out.len());
    out
}

/// The mutation classes.
const CLASSES: [&str; 12] = [
    "delete key",
    "wrong type",
    "ragged or empty matrix",
    "extreme number",
    "NaN or Infinity",
    "odd preview",
    "odd gamma",
    "unstable or unstabilisable plant",
    "damaged text",
    "repeated key or BOM",
    "deep nesting or long string",
    "switches only",
];

/// The JSON pointers of every node below `v`.
fn pointers(v: &Value, at: String, out: &mut Vec<String>) {
    match v {
        Value::Object(m) => m.iter().for_each(|(k, c)| pointers(c, format!("{at}/{}", escape(k)), out)),
        Value::Array(a) => a.iter().enumerate().for_each(|(i, c)| pointers(c, format!("{at}/{i}"), out)),
        _ => {}
    }
    out.push(at);
}

fn escape(key: &str) -> String {
    key.replace('~', "~0").replace('/', "~1")
}

fn nodes(v: &Value, keep: impl Fn(&Value) -> bool) -> Vec<String> {
    let mut all = Vec::new();
    pointers(v, String::new(), &mut all);
    all.into_iter().filter(|p| v.pointer(p).is_some_and(&keep)).collect()
}

/// Replaces a random node for which `keep` holds by `make()`; false when there is none.
fn replace(v: &mut Value, rng: &mut SplitMix64, keep: impl Fn(&Value) -> bool, make: Value) -> bool {
    let found = nodes(v, keep);
    if found.is_empty() {
        return false;
    }
    let at = rng.pick(&found);
    *v.pointer_mut(&at).unwrap() = make;
    true
}

/// Numbers far outside the accepted range, and on either side of its limits
/// (`design/range.rs`: entries up to 1e75 in size, no subnormals, Wr's D at least 1e-75).
const EXTREMES: [f64; 22] = [
    1e308,
    -1e308,
    1e300,
    -1e300,
    5e-324,
    -5e-324,
    1e-300,
    1e154,
    5e149,
    1e-154,
    0.0,
    -0.0,
    1e74,
    -1e74,
    1e75,
    1.01e75,
    1e-74,
    -1e-74,
    1e-75,
    9.9e-76,
    f64::MIN_POSITIVE,
    2.225e-308,
];

/// The design text of one case of `class`.
fn mutate(class: &str, mut v: Value, rng: &mut SplitMix64) -> String {
    if rng.chance(0.5) {
        switch(&mut v, rng);
    }
    match class {
        "delete key" => {
            let keys = nodes(&v, |_| true).into_iter().filter(|p| !p.is_empty()).collect::<Vec<_>>();
            let at = rng.pick(&keys);
            let (parent, key) = at.rsplit_once('/').unwrap();
            match v.pointer_mut(parent).unwrap() {
                Value::Object(m) => {
                    m.remove(&key.replace("~1", "/").replace("~0", "~"));
                }
                Value::Array(a) => {
                    a.remove(key.parse::<usize>().unwrap());
                }
                _ => {}
            }
        }
        "wrong type" => {
            let make =
                rng.pick(&[json!("text"), json!(true), json!(null), json!({}), json!([]), json!(7), json!([[1, "x"]])]);
            replace(&mut v, rng, |_| true, make);
        }
        "ragged or empty matrix" => {
            let matrices = nodes(&v, |n| n.as_array().is_some_and(|a| !a.is_empty() && a.iter().all(Value::is_array)));
            if let Some(at) = (!matrices.is_empty()).then(|| rng.pick(&matrices)) {
                let m = v.pointer_mut(&at).unwrap().as_array_mut().unwrap();
                match rng.below(5) {
                    0 => *m = vec![],
                    1 => *m = vec![json!([])],
                    2 => m.push(json!([1.0])),
                    3 => m.truncate(m.len() - 1),
                    _ => {
                        let i = rng.below(m.len());
                        m[i].as_array_mut().unwrap().push(json!(0.5));
                    }
                }
            }
        }
        "extreme number" => {
            let x = rng.pick(&EXTREMES);
            if !replace(&mut v, rng, Value::is_f64, json!(x)) {
                replace(&mut v, rng, Value::is_number, json!(x));
            }
        }
        "NaN or Infinity" => {
            let text = rng.pick(&["NaN", "Infinity", "-Infinity", "nan", "1e999"]);
            if rng.chance(0.5) {
                replace(&mut v, rng, Value::is_number, json!(text));
            } else {
                // As bare text: not JSON at all.
                replace(&mut v, rng, Value::is_number, json!("@@BARE@@"));
                return v.to_string().replace("\"@@BARE@@\"", text);
            }
        }
        "odd preview" => {
            let (long, short) = (rng.below(400), rng.below(40));
            let n = rng.pick(&[
                json!(1e7),
                json!(1e300),
                json!(2.5),
                json!(-1),
                json!(30.0),
                json!(3e1),
                json!(-0.0),
                json!(1e6),
                json!(u64::MAX),
                json!(1_000_000),
                json!("30"),
                json!(long),
                json!(short),
            ]);
            v["preview"] = n;
        }
        "odd gamma" => {
            v["norm"] = json!("hinf");
            v["gamma"] = rng.pick(&[
                json!(0),
                json!(-1),
                json!(1e-300),
                json!(1e300),
                json!(5e-324),
                json!(1.0),
                json!(1e3),
                json!("abc"),
                json!(null),
                json!(1e154),
            ]);
        }
        "unstable or unstabilisable plant" => {
            let scale = rng.pick(&[10.0, -7.0, 1e3, 0.0, 1e100]);
            let matrices = nodes(&v, |n| n.as_array().is_some_and(|a| !a.is_empty() && a.iter().all(Value::is_array)));
            if !matrices.is_empty() {
                let at = rng.pick(&matrices);
                scale_numbers(v.pointer_mut(&at).unwrap(), scale);
            } else if let Some(tf) = nodes(&v, Value::is_string).first() {
                *v.pointer_mut(tf).unwrap() = json!("1/(z - 3)");
            }
        }
        "damaged text" => {
            let mut text = v.to_string();
            match rng.below(3) {
                0 => text.truncate(floor_char(&text, rng.below(text.len()))),
                1 => {
                    let at = floor_char(&text, rng.below(text.len()));
                    text.insert(at, rng.pick(&['{', '}', ',', '"', '[', '\\', 'x', ':']));
                }
                _ => text = text.replace(':', if rng.chance(0.5) { "=" } else { ": :" }),
            }
            return text;
        }
        "repeated key or BOM" => {
            let text = v.to_string();
            return match rng.below(3) {
                0 => format!("\u{feff}{text}"),
                1 => text.replacen('{', "{\"norm\": \"h2\", ", 1),
                _ => {
                    let body = &text[1..];
                    format!("{{\"preview\": 3, {body}")
                }
            };
        }
        "deep nesting or long string" => {
            let filler = match rng.below(3) {
                0 => json!("x".repeat(1 << 20)),
                1 => serde_json::from_str(&format!("{}1{}", "[".repeat(100), "]".repeat(100))).unwrap(),
                _ => Value::Object([("k".repeat(100_000), json!(1))].into_iter().collect()),
            };
            if rng.chance(0.3) {
                let text = v.to_string();
                let depth = 1 + rng.below(200_000);
                return format!("{}{text}{}", "[".repeat(depth), "]".repeat(depth));
            }
            replace(&mut v, rng, |_| true, filler);
        }
        _ => {}
    }
    v.to_string()
}

/// Random norm, information, method and γ (the well-posed variations).
fn switch(v: &mut Value, rng: &mut SplitMix64) {
    let Some(o) = v.as_object_mut() else { return };
    o.insert("norm".into(), json!(rng.pick(&["h2", "hinf"])));
    o.insert("information".into(), json!(rng.pick(&["output", "full"])));
    o.insert("method".into(), json!(rng.pick(&["efficient", "efficient", "brute-force"])));
    o.remove("gamma");
    if o["norm"] == "hinf" && rng.chance(0.3) {
        o.insert("gamma".into(), json!(rng.pick(&[2.0, 10.0, 1e3])));
    }
    if rng.chance(0.3) {
        o.insert("preview".into(), json!(rng.below(30)));
    }
}

fn scale_numbers(v: &mut Value, k: f64) {
    match v {
        Value::Array(a) => a.iter_mut().for_each(|x| scale_numbers(x, k)),
        Value::Number(n) => *v = json!(n.as_f64().unwrap() * k),
        _ => {}
    }
}

fn floor_char(s: &str, mut i: usize) -> usize {
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// The entry points a case is run through after the design is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Route {
    /// `synthesise`, what `preview synth` prints.
    Synth,
    /// `view::compute` with the page's default step lengths, what the page shows.
    View,
}

/// How a case ended.
fn outcome(text: &str, route: Route) -> Result<String, String> {
    let started = Instant::now();
    // Ok(Some(where)): an answer with a number that is not finite.
    let run = catch_unwind(AssertUnwindSafe(|| -> Result<Option<String>, Error> {
        let design = Design::from_json(text)?;
        estimate(&design).within(&CASE_BUDGET)?;
        match route {
            Route::Synth => synthesise(&design, &|| 0.0).map(|r| non_finite(&r)),
            Route::View => view::compute(&design, &default_steps(design.preview), &|| 0.0).map(|v| non_finite(&v)),
        }
    }));
    let seconds = started.elapsed().as_secs_f64();
    if seconds > HANG_SECONDS {
        return Err(format!("hang: {seconds:.1} s"));
    }
    match run {
        Err(panic) => Err(format!(
            "internal error (panic: {})",
            panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default()
        )),
        Ok(Ok(Some(at))) => Err(format!("an answer with a NaN or infinite number: {at}")),
        Ok(Ok(None)) => Ok("answer".into()),
        Ok(Err(e)) => {
            let message = e.to_string();
            if message.len() > MESSAGE_LIMIT {
                return Err(format!(
                    "a {}-byte error message: {}…",
                    message.len(),
                    &message[..floor_char(&message, 200)]
                ));
            }
            if has_long_decimal(&message) {
                return Err(format!("a number printed in long form: {message}"));
            }
            Ok(format!("refused: {}", kind(&e)))
        }
    }
}

fn kind(e: &Error) -> &'static str {
    match e {
        Error::Input { .. } => "input",
        Error::Dimension { .. } => "dimension",
        Error::NonFinite { .. } => "non-finite",
        Error::Assumption { .. } => "assumption",
        Error::NotOuter { .. } => "Wr not outer",
        Error::Riccati { .. } => "Riccati",
        Error::GammaTooLow { .. } => "gamma too low",
        Error::TooLarge { .. } => "too large",
        Error::Numerical { .. } => "numerical",
    }
}

/// Where an answer holds a number that is not finite, if it does. JSON has no NaN or
/// infinity: serde writes them as `null`, as it writes an absent optional number. So an
/// answer whose every number is finite reads back from its JSON unchanged, and one with
/// a NaN does not (a `null` where a number is due fails to read, a NaN in an optional
/// number reads back as absent, and NaN ≠ NaN); the answer's `null`s say where to look.
fn non_finite<T: Serialize + DeserializeOwned + PartialEq>(answer: &T) -> Option<String> {
    let json = serde_json::to_value(answer).expect("an answer is JSON");
    if serde_json::from_value::<T>(json.clone()).ok().as_ref() == Some(answer) {
        return None;
    }
    let mut nulls = Vec::new();
    null_paths(&json, String::new(), &mut nulls);
    Some(format!("it does not read back from its JSON; its nulls: {}", nulls.join(", ")))
}

/// The JSON pointers of the `null`s in `v`.
fn null_paths(v: &Value, at: String, out: &mut Vec<String>) {
    match v {
        Value::Null => out.push(at),
        Value::Object(m) => m.iter().for_each(|(k, c)| null_paths(c, format!("{at}/{}", escape(k)), out)),
        Value::Array(a) => a.iter().enumerate().for_each(|(i, c)| null_paths(c, format!("{at}/{i}"), out)),
        _ => {}
    }
}

fn env(name: &str, default: u64) -> u64 {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

#[test]
fn mutated_designs_give_a_finite_answer_or_a_reason() {
    let (seconds, seed) = (env("PREVIEW_FUZZ_SECONDS", 60) as f64, env("PREVIEW_FUZZ_SEED", 16));
    let max_cases = env("PREVIEW_FUZZ_CASES", u64::MAX);
    let seeds = seeds();
    let mut rng = SplitMix64::new(seed);
    let mut counts: BTreeMap<(&str, Route, String), usize> = BTreeMap::new();
    let mut failures = Vec::new();
    let started = Instant::now();
    let mut cases = 0u64;
    while started.elapsed().as_secs_f64() < seconds && cases < max_cases {
        let classes = CLASSES.len() as u64;
        let class = CLASSES[(cases % classes) as usize];
        // Each round of the classes takes the other route.
        let route = if (cases / classes) % 2 == 0 { Route::Synth } else { Route::View };
        let (name, design) = rng.pick(&seeds);
        let text = mutate(class, design, &mut rng);
        let result = outcome(&text, route);
        let label = result.clone().unwrap_or_else(|e| format!("FAILED: {}", e.split(':').next().unwrap_or("")));
        *counts.entry((class, route, label)).or_default() += 1;
        if let Err(why) = result {
            let shown = if text.len() > 600 { format!("{}…", &text[..floor_char(&text, 600)]) } else { text };
            failures.push(format!("case {cases} ({class}, {route:?}, from {name}): {why}\n  design: {shown}"));
        }
        cases += 1;
    }
    println!("{cases} cases in {:.0} s (seed {seed})", started.elapsed().as_secs_f64());
    for ((class, route, label), n) in &counts {
        println!("  {class:34} {:6} {label:28} {n:6}", format!("{route:?}"));
    }
    assert!(cases >= 2 * CLASSES.len() as u64, "only {cases} cases ran");
    assert!(failures.is_empty(), "{} failing cases:\n{}", failures.len(), failures.join("\n"));
}

/// The view of a design, checked to hold finite numbers only.
fn finite_view(design: Value) -> preview_core::view::View {
    let design = Design::from_json(&design.to_string()).unwrap();
    let view = view::compute(&design, &default_steps(design.preview), &|| 0.0).unwrap();
    assert_eq!(non_finite(&view), None);
    view
}

#[test]
fn step_responses_that_leave_the_range_of_doubles_stop_there_with_a_note() {
    // A full-information K̄ on a copy of a strongly unstable plant (|λ| ≈ 20): its
    // rounding errors grow as 20^k and the simulated u overflows after a few hundred
    // samples; and a smoothing design, whose unstable plant no control acts on.
    let unstable = json!({"Ts": 0.01, "information": "full", "norm": "hinf", "preview": 5,
        "plant": {"A": [[-8.3, -21.3, 6.3], [7.8, -3.2, 3.8], [17.9, 11.1, 7.4]],
            "B": [[-0.86, 0.96, -1.65], [-0.33, -0.44, -1.73], [-0.11, 1.64, -0.34]],
            "C": [[-1.21, -0.09, 0.85], [0.19, 0.0, -1.41], [0.5, 0.49, 1.34]],
            "D": [[0.0, 0.15, 0.0], [0.0, 0.07, 1.0], [0.0, 0.84, 0.0]],
            "inputs": {"r": 1, "u": 1, "w": 1}, "outputs": {"y": 1, "z": 2}}});
    let smoothing = json!({"Ts": 1, "information": "full", "norm": "h2", "preview": 10,
        "setup": {"kind": "smoothing", "G": {"A": [[9.5, 1.0], [-1.0, 9.0]], "B": [[1.0, 0.0], [0.3, 0.5]],
            "C": [[1.0, 0.5], [0.5, 1.0]], "D": [[0.0, 0.0], [0.0, 0.0]]}, "estimated": 1, "noise": 1.0}});
    for design in [unstable, smoothing] {
        let view = finite_view(design);
        let note = view.notes.iter().find(|n| n.contains("grows beyond the range of doubles"));
        assert!(note.is_some(), "{:?}", view.notes);
        assert!(view.steps.iter().all(|s| !s.t.is_empty()));
    }
}

#[test]
fn a_plant_with_entries_at_the_smallest_normal_double_has_finite_poles() {
    let design = json!({"Ts": 0.1, "information": "output", "norm": "h2", "preview": 10,
        "setup": {"kind": "uncertain-preview", "G": {"A": [[2.2250738585072014e-308]], "B": [[1.0, 0.5]],
            "C": [[1.0]], "D": [[0.0, 0.0]]}, "We": 1, "Wmu": 0.5, "Wr": 1, "Wu": 0.3, "noise": 0.1,
            "previewed_inputs": 1}});
    assert!(!finite_view(design).poles.is_empty());
}

/// A found case: the test design made strongly unstable (A[0][1] = 7) under full
/// information, whose step responses leave the doubles; a response that diverged has
/// no final value, so its rise time, overshoot and settling time are absent, not NaN.
#[test]
fn a_step_response_that_diverges_has_no_figures_relative_to_a_final_value() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/data/designs/h2_of_ng4_lr3_n100.json");
    let mut design: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    design["plant"]["A"][0][1] = json!(7);
    design["information"] = json!("full");
    design["method"] = json!("efficient");
    let view = finite_view(design);
    let diverged: Vec<_> = view.notes.iter().filter(|n| n.contains("grows beyond the range of doubles")).collect();
    assert_eq!(diverged.len(), view.steps.len(), "{:?}", view.notes);
    for s in &view.steps {
        let f = s.figures;
        assert_eq!((f.rise_time, f.overshoot_percent, f.settling_time), (None, None, None), "N = {}", s.preview);
    }
}

/// A found case: an extreme Wr (1e308) whose H2 norm, which grows with it, exceeds the
/// largest double: the page's view is refused naming `weights.Wr`, as `preview synth` is.
#[test]
fn an_h2_norm_beyond_the_doubles_is_refused_by_wr_on_the_page() {
    let design = json!({"Ts": 1.0, "preview": 3, "norm": "h2", "information": "output", "weights": {"Wr": [[1.7e308]]},
        "plant": {"A": [[0.5]], "B": [[0.0, 0.3, 1.0]], "C": [[55.0], [0.0], [1.0]],
                  "D": [[100.0, 20.0, -100.0], [0.0, 0.0, 0.1], [0.0, 0.5, 0.0]],
                  "inputs": {"r": 1, "w": 1, "u": 1}, "outputs": {"z": 2, "y": 1}}});
    let design = Design::from_json(&design.to_string()).unwrap();
    let e = view::compute(&design, &default_steps(3), &|| 0.0).unwrap_err().to_string();
    assert!(e.starts_with("weights.Wr: ") && e.contains("largest double"), "{e}");
}
