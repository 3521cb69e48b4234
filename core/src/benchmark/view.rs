//! The page's pipeline benchmark (`--only view`): for every preset of the page and each
//! N ≤ 1000, the synthesis, each part of the view (step responses, Bode magnitudes,
//! poles and zeros) and the whole view, from scratch and as an edit of N (a
//! [`Session`] that has just computed N − 1, as when the N slider moves), with the
//! growth exponent of the edit over N. The presets are compiled in from `www/presets/`
//! so that the native and the WebAssembly runs measure the same designs.

use super::{Clock, Log, Options, Table, Timing, exponent_line, measure, timing_cell};
use crate::design::{Design, Levels, Synthesis};
use crate::error::{Error, Result};
use crate::lti::log_frequency_grid;
use crate::view::closed_loop::OutputSignal;
use crate::view::{Session, default_steps, frequency, pole_zero, step};

/// The page's presets (`www/presets/`, menu order), as their JSON text.
const PRESETS: [(&str, &str); 9] = [
    ("§1.2 SISO (H2)", include_str!("../../../www/presets/siso_h2.json")),
    ("§1.2 SISO (H∞)", include_str!("../../../www/presets/siso_hinf.json")),
    ("ch. 8, We = 1000", include_str!("../../../www/presets/ch8_we1000.json")),
    ("ch. 8, low-pass Wr", include_str!("../../../www/presets/ch8_wr_lowpass.json")),
    ("ch. 8, We = 100/(1 − Z)", include_str!("../../../www/presets/ch8_we_integral.json")),
    ("toolbox demo", include_str!("../../../www/presets/toolbox_demo.json")),
    ("rig force control", include_str!("../../../www/presets/rig-force.json")),
    ("rig pre-processor", include_str!("../../../www/presets/rig-preprocessor.json")),
    ("bicycle chicane", include_str!("../../../www/presets/bicycle-chicane.json")),
];

/// The page's N slider ends here.
const MAX_PAGE_PREVIEW: usize = 1000;

/// The design of a preset at preview length `n`, with the page's step list (0, N/4,
/// N/2, N).
fn preset_design(text: &str, n: usize) -> Result<Design> {
    let value: serde_json::Value = serde_json::from_str(text)
        .map_err(|e| Error::numerical("a compiled-in preset", format!("is not JSON ({e})")))?;
    Ok(Design { preview: n, ..Design::from_value(&value["design"])? })
}

/// The timings of one preset at one N.
struct Cell {
    synthesis: Timing,
    steps: Timing,
    bode: Timing,
    pole_zero: Timing,
    fresh: Timing,
    edit: Timing,
}

fn measure_cell(text: &str, n: usize, budget: f64, clock: Clock) -> Result<Cell> {
    let design = preset_design(text, n)?;
    let steps = default_steps(n);
    let synthesis = measure(clock, budget, || Synthesis::of(&design, Levels::WithOptimum))?;
    let mut session = Session::default();
    session.compute(&design, &steps, &|| 0.0)?;
    let ks = steps
        .iter()
        .map(|&m| session.synthesis(&design, m, if m == n { Levels::WithOptimum } else { Levels::AsAsked }))
        .collect::<Result<Vec<_>>>()?;
    let refs: Vec<&Synthesis> = ks.iter().map(|k| &**k).collect();
    let output = OutputSignal::of(&design);
    let step_time = measure(clock, budget, || step::step_runs(&design, &refs, output))?;
    let main = &ks[ks.len() - 1].controller;
    let nyquist = std::f64::consts::PI / design.ts;
    let omega = log_frequency_grid(1e-4 * nyquist, nyquist, 240)?;
    let bode = measure(clock, budget, || frequency::frequency_response(&design, main, &omega))?;
    let pole_zero = measure(clock, budget, || pole_zero::pole_zero(main))?;
    let fresh = measure(clock, budget, || Session::default().compute(&design, &steps, &|| 0.0))?;
    let before = Design { preview: n.saturating_sub(1), ..design.clone() };
    let mut warm = Session::default();
    warm.compute(&before, &default_steps(before.preview), &|| 0.0)?;
    let edit = measure(clock, budget, || warm.clone().compute(&design, &steps, &|| 0.0))?;
    Ok(Cell { synthesis, steps: step_time, bode, pole_zero, fresh, edit })
}

/// The pipeline table over the presets and the sizes of `options` up to N = 1000.
pub fn run(options: &Options, clock: Clock, log: Log) -> Result<Table> {
    let sizes: Vec<usize> = options.sizes.iter().copied().filter(|&n| n <= MAX_PAGE_PREVIEW).collect();
    let budget = options.budget / 4.0;
    let mut rows = Vec::new();
    let mut summary = Vec::new();
    for (name, text) in PRESETS {
        let mut edits = Vec::new();
        for &n in &sizes {
            let c = measure_cell(text, n, budget, clock)?;
            log(&format!("view: {name}, N = {n}: edit {}", timing_cell(&c.edit)));
            edits.push((n, c.edit.seconds));
            rows.push(vec![
                name.to_string(),
                n.to_string(),
                timing_cell(&c.synthesis),
                timing_cell(&c.steps),
                timing_cell(&c.bode),
                timing_cell(&c.pole_zero),
                timing_cell(&c.fresh),
                timing_cell(&c.edit),
            ]);
        }
        summary.extend(exponent_line(&format!("the edit of N, {name}"), &edits, super::FIT_FROM));
    }
    Ok(Table {
        title: format!(
            "The page's pipeline per preset and N ({}; synthesis with the optimum γ for H∞, the view's parts, the whole view from scratch and as an edit from N − 1)",
            options.time.describe()
        ),
        headers: ["preset", "N", "synthesis", "step responses", "Bode", "poles, zeros", "view, fresh", "view, edit"]
            .map(String::from)
            .to_vec(),
        rows,
        summary,
    })
}
