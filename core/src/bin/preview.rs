//! The `preview` command line (docs/cli.md): `preview synth design.json` prints one JSON
//! object with the synthesised controller and its norms. Bad input gives one line on
//! stderr naming the field and the fix, and exit status 2.

use preview_core::design::{Design, synthesise};
use std::io::Read;
use std::process::ExitCode;
use std::time::Instant;

const USAGE: &str = "\
preview — discrete-time optimal preview controller synthesis (H2 and H∞)

Usage:
  preview synth design.json   synthesise the design in design.json and print the result as JSON
  preview synth -             read the design from standard input
  preview plant design.json   print the generalised plant the design builds, as a design in the
                              \"plant\" + \"weights\" form (a \"setup\" written out; `-` for stdin)
  preview scenario NAME       run a worked example of the thesis in closed loop and print its results as JSON:
                                rig-force              §10.2 track-rod force control (Table 10.5)
                                rig-preprocessor       §10.3 rotary preview pre-processor (Table 10.7)
                                bicycle-chicane        §9.9 chicane (Fig. 9.9)
                                bicycle-curvature      §9.9 rising-and-falling curvature (Fig. 9.10)
                                bicycle-tight-chicane  §9.9 tighter chicane, φ_max = 30° (Fig. 9.11)
                                zmp-walking            ZMP preview control of a walking robot (Kajita 2003)
  preview export --lang c|python|matlab design.json [--out DIR] [--name NAME]
                              synthesise the design and write its controller as C (NAME.h, NAME.c), Python
                              (NAME.py) or Octave/MATLAB (NAME.m) code, with NAME_vectors.txt, into DIR
                              (default: the current directory; NAME default preview_controller)
  preview bicycle linearise --speed V [--parameters benchmark|thesis]
                              the bicycle's rigid (M, C1, K0, K2) and relaxed-tyre linearisations at V m/s
  preview bicycle basu-mandal the nonlinear benchmark bicycle's accelerations at the state of Basu-Mandal et al. (2007) Table 1
  preview bicycle coast --speed V --roll DEG [--steer DEG] [--duration S] [--parameters benchmark|thesis]
                              the uncontrolled nonlinear bicycle coasting from a perturbed upright state, at 100 Hz
  preview --help              print this help
  preview --version           print the version

design.json:
  { \"Ts\": 0.001,
    \"plant\": { \"A\": [[..]], \"B\": [[..]], \"C\": [[..]], \"D\": [[..]],
               \"inputs\": {\"r\": 1, \"w\": 1, \"u\": 1}, \"outputs\": {\"z\": 2, \"y\": 1} },
    \"weights\": { \"Wz\": .., \"Wr\": .., \"Ww\": .. },   each optional: a matrix, or {\"A\",\"B\",\"C\",\"D\"}
    \"preview\": 30,
    \"norm\": \"h2\" | \"hinf\",
    \"information\": \"output\" | \"full\",
    \"gamma\": null,                                 hinf: a level, or null for the optimum
    \"method\": \"efficient\" | \"brute-force\" }        default efficient

The plant's inputs are ordered [r, w, u] and its outputs [z, y]; r is previewed N = preview
samples ahead. The result holds closed_loop_norm, the h2 or hinf block, the controller and
seconds. Bad input exits with status 2 and one line on stderr naming the field to fix.";

/// Exit status for bad input or a design that cannot be synthesised.
const BAD_INPUT: u8 = 2;
/// Exit status for an internal failure (a bug: please report it).
const INTERNAL: u8 = 3;

fn main() -> ExitCode {
    // A panic is a bug, never the user's fault: report it in one line, not a backtrace.
    std::panic::set_hook(Box::new(|_| {}));
    let args: Vec<String> = std::env::args().skip(1).collect();
    match std::panic::catch_unwind(|| run(&args)) {
        Ok(Ok(output)) => {
            println!("{output}");
            ExitCode::SUCCESS
        }
        Ok(Err(message)) => {
            eprintln!("preview: {}", one_line(&message));
            ExitCode::from(BAD_INPUT)
        }
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            eprintln!("preview: internal error ({}); please report it with the design", one_line(&what));
            ExitCode::from(INTERNAL)
        }
    }
}

/// The message with its line breaks folded, so that errors are exactly one line.
fn one_line(message: &str) -> String {
    message.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Runs the command line; `Ok` is what to print on stdout, `Err` the error message.
fn run(args: &[String]) -> Result<String, String> {
    match args.iter().map(String::as_str).collect::<Vec<_>>().as_slice() {
        ["--help" | "-h" | "help"] => Ok(USAGE.to_string()),
        ["--version" | "-V"] => Ok(format!("preview {}", env!("CARGO_PKG_VERSION"))),
        ["synth", path] => synth(path),
        ["plant", path] => plant(path),
        ["plant"] => Err("plant: missing the design file; run `preview plant design.json` (or `-` for stdin)".into()),
        ["scenario", name] => scenario(name),
        ["export", rest @ ..] => export(rest),
        ["scenario"] => Err(format!(
            "scenario: missing the scenario name; run `preview scenario NAME` with NAME one of {}",
            preview_core::scenario::NAMES.join(", ")
        )),
        // `linearize`, the American spelling, is accepted too.
        ["bicycle", "linearise" | "linearize", "--speed", speed] => bicycle_linearise(speed, "benchmark"),
        ["bicycle", "linearise" | "linearize", "--speed", speed, "--parameters", set] => bicycle_linearise(speed, set),
        ["bicycle", "basu-mandal"] => bicycle_basu_mandal(),
        ["bicycle", "coast", flags @ ..] => bicycle_coast(flags),
        ["bicycle", ..] => Err(
            "bicycle: run `preview bicycle linearise --speed V`, `preview bicycle basu-mandal` or `preview bicycle coast --speed V --roll DEG`"
                .into(),
        ),
        ["synth"] => Err("synth: missing the design file; run `preview synth design.json` (or `-` for stdin)".into()),
        [] => Err("missing a command; run `preview synth design.json`, or `preview --help`".into()),
        [command, ..] => Err(format!(
            "unknown command or arguments starting at \"{command}\"; run `preview synth design.json`, or `preview --help`"
        )),
    }
}

/// `preview synth PATH`: read, synthesise, print.
fn synth(path: &str) -> Result<String, String> {
    let text = read_design(path)?;
    let design = Design::from_json(&text).map_err(|e| e.to_string())?;
    let origin = Instant::now();
    let clock = || origin.elapsed().as_secs_f64();
    let result = synthesise(&design, &clock).map_err(|e| e.to_string())?;
    serde_json::to_string(&result).map_err(|e| format!("could not write the result as JSON ({e})"))
}

/// `preview plant PATH`: read, print the design's general form.
fn plant(path: &str) -> Result<String, String> {
    let design = Design::from_json(&read_design(path)?).map_err(|e| e.to_string())?;
    let general = design.general_form().map_err(|e| e.to_string())?;
    serde_json::to_string_pretty(&general).map_err(|e| format!("could not write the plant as JSON ({e})"))
}

/// `preview export --lang L design.json [--out DIR] [--name NAME]`: synthesise, write
/// the files (all or none), print their paths.
fn export(args: &[&str]) -> Result<String, String> {
    use preview_core::export::{DEFAULT_NAME, Language, export, write::write_all};
    const HOW: &str = "run `preview export --lang c|python|matlab design.json [--out DIR] [--name NAME]`";
    let (mut lang, mut out, mut name, mut path) = (None, ".", DEFAULT_NAME, None);
    let mut it = args.iter();
    while let Some(&arg) = it.next() {
        let mut value = || it.next().copied().ok_or_else(|| format!("export: {arg} needs a value; {HOW}"));
        match arg {
            "--lang" => lang = Some(value()?),
            "--out" => out = value()?,
            "--name" => name = value()?,
            flag if flag.starts_with("--") => return Err(format!("export: unknown option {flag}; {HOW}")),
            file if path.is_none() => path = Some(file),
            extra => return Err(format!("export: unexpected argument \"{extra}\" (one design file only); {HOW}")),
        }
    }
    let lang =
        Language::parse(lang.ok_or_else(|| format!("export: missing --lang; {HOW}"))?).map_err(|e| e.to_string())?;
    let path = path.ok_or_else(|| format!("export: missing the design file; {HOW}"))?;
    let design = Design::from_json(&read_design(path)?).map_err(|e| e.to_string())?;
    let files = export(&design, lang, name).map_err(|e| e.to_string())?;
    let written = write_all(std::path::Path::new(out), &files).map_err(|e| e.to_string())?;
    Ok(written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join("\n"))
}

/// `preview scenario NAME`: run the named worked example, print its JSON.
fn scenario(name: &str) -> Result<String, String> {
    let value = preview_core::scenario::run(name).map_err(|e| e.to_string())?;
    serde_json::to_string_pretty(&value).map_err(|e| format!("could not write the result as JSON ({e})"))
}

/// `preview bicycle linearise --speed V`: the rigid and relaxed-tyre linearisations.
fn bicycle_linearise(speed: &str, set: &str) -> Result<String, String> {
    use preview_core::bicycle::linearisation;
    let v: f64 = speed
        .parse()
        .map_err(|_| format!("--speed: \"{speed}\" is not a number; give the forward speed in m/s, e.g. --speed 5"))?;
    let at = || format!("--speed: at {} m/s", preview_core::error::short(v));
    let result =
        linearisation(v, parameter_set(set)?).map_err(|e| format!("{} the linearisation fails ({e})", at()))?;
    let text = serde_json::to_string(&result).map_err(|e| format!("could not write the result as JSON ({e})"))?;
    // serde_json writes a NaN or infinite number as null: an overflow in the v² terms.
    if text.contains("null") {
        return Err(format!(
            "{} the linearisation overflows (its matrices grow with v²); give the speed of a ridden bicycle, e.g. --speed 5",
            at()
        ));
    }
    Ok(text)
}

/// The `--parameters` value.
fn parameter_set(set: &str) -> Result<preview_core::bicycle::ParameterSet, String> {
    preview_core::bicycle::ParameterSet::named(set, "--parameters").map_err(|e| e.to_string())
}

/// `preview bicycle basu-mandal`: the model against Basu-Mandal et al. (2007) Table 1.
fn bicycle_basu_mandal() -> Result<String, String> {
    let result = preview_core::bicycle::basu::table_1().map_err(|e| e.to_string())?;
    serde_json::to_string_pretty(&result).map_err(|e| format!("could not write the result as JSON ({e})"))
}

/// `preview bicycle coast --speed V --roll DEG [--steer DEG] [--duration S] [--parameters SET]`.
fn bicycle_coast(flags: &[&str]) -> Result<String, String> {
    use preview_core::bicycle::coast::{Start, coast};
    let mut start = Start { speed: f64::NAN, roll_deg: f64::NAN, steer_deg: 0.0, duration: 10.0 };
    let mut set = "benchmark";
    for pair in flags.chunks(2) {
        let [flag, value] = pair else {
            return Err(format!("bicycle coast: \"{}\" needs a value after it", pair[0]));
        };
        let number = || value.parse::<f64>().map_err(|_| format!("{flag}: \"{value}\" is not a number; e.g. {flag} 5"));
        match *flag {
            "--speed" => start.speed = number()?,
            "--roll" => start.roll_deg = number()?,
            "--steer" => start.steer_deg = number()?,
            "--duration" => start.duration = number()?,
            "--parameters" => set = value,
            other => {
                return Err(format!(
                    "bicycle coast: unknown flag \"{other}\"; use --speed, --roll, --steer, --duration, --parameters"
                ));
            }
        }
    }
    if start.speed.is_nan() || start.roll_deg.is_nan() {
        return Err("bicycle coast: give --speed V (m/s) and --roll DEG, e.g. --speed 5 --roll 1".into());
    }
    let p = parameter_set(set)?.parameters().whipple;
    let result = coast(&p, &start).map_err(|e| e.to_string())?;
    serde_json::to_string(&result).map_err(|e| format!("could not write the result as JSON ({e})"))
}

/// The design text from a file, or from stdin for `-`.
fn read_design(path: &str) -> Result<String, String> {
    let mut text = String::new();
    let read = if path == "-" {
        std::io::stdin().read_to_string(&mut text).map(|_| ())
    } else {
        std::fs::read_to_string(path).map(|t| text = t)
    };
    read.map_err(|e| {
        format!("{path}: cannot read the design ({e}); give the path of a readable JSON file, or - for stdin")
    })?;
    Ok(text)
}
