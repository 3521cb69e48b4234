//! The test-vector file `NAME_vectors.txt`: a seeded input sequence (y, r_new) and the
//! outputs u of the Rust controller ([`crate::h2::ControllerRuntime`]) from rest, one
//! sample per line, so that an exported controller can be checked where it runs.
//!
//! Lines starting with `#` are comments; every other line holds NY + NR + NU numbers
//! separated by spaces: y(k), r_new(k), u(k). C (`strtod`), numpy (`loadtxt`) and
//! Octave (`load`) read it as it is; every number reads back to the exact double.

use super::text::number;
use super::{File, Runnable};
use crate::error::{Error, Result};
use crate::random::SplitMix64;

/// The samples in the file.
pub const STEPS: usize = 2000;

/// The seed of the input sequence.
pub const SEED: u64 = 0x5EED_2008;

/// Outputs beyond this size end the file early (an unstable controller's response
/// grows without bound; the file keeps the samples before it would overflow).
const LIMIT: f64 = 1e150;

/// A run of the controller: inputs and outputs, one row per sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Vectors {
    pub y: Vec<Vec<f64>>,
    pub r_new: Vec<Vec<f64>>,
    pub u: Vec<Vec<f64>>,
}

/// `steps` samples of uniform inputs in [−1, 1) from `seed`, and the Rust controller's
/// outputs from rest (fewer samples if the outputs pass 1e150).
pub fn run(r: &Runnable, seed: u64, steps: usize) -> Result<Vectors> {
    let k = &r.controller;
    let (q, lr, m) = (k.measurements, k.previewed, r.controls());
    let mut rng = SplitMix64::new(seed);
    let mut uniform = |n: usize| (0..n).map(|_| 2.0 * rng.unit() - 1.0).collect::<Vec<f64>>();
    let mut runtime = k.runtime();
    let mut v = Vectors { y: Vec::new(), r_new: Vec::new(), u: Vec::new() };
    for _ in 0..steps {
        let (y, r_new) = (uniform(q), uniform(lr));
        let mut u = vec![0.0; m];
        runtime.step(&y, &r_new, &mut u)?;
        if !u.iter().all(|x| x.abs() < LIMIT) {
            break;
        }
        v.y.push(y);
        v.r_new.push(r_new);
        v.u.push(u);
    }
    if v.u.is_empty() {
        return Err(Error::numerical("controller test vectors", "the controller's first output is not finite"));
    }
    Ok(v)
}

/// The file of [`STEPS`] samples from [`SEED`].
pub fn file(r: &Runnable, name: &str) -> Result<File> {
    let v = run(r, SEED, STEPS)?;
    let k = &r.controller;
    let (q, lr, m) = (k.measurements, k.previewed, r.controls());
    let mut text = format!(
        "# {name}: test vectors of the exported controller (Preview Lab {version}, design hash {hash}).\n\
         # {steps} samples from rest; inputs uniform in [-1, 1) from SplitMix64 seed {SEED:#x}; u from the Rust controller.\n\
         # Columns: y (NY = {q}), r_new (NR = {lr}), u (NU = {m}).\n",
        version = r.provenance.version,
        hash = r.provenance.design_hash,
        steps = v.u.len(),
    );
    if v.u.len() < STEPS {
        text += &format!(
            "# The controller is unstable: its output would pass {LIMIT:e} after sample {}, so the file ends there.\n",
            v.u.len()
        );
    }
    for i in 0..v.u.len() {
        let row: Vec<String> = v.y[i].iter().chain(&v.r_new[i]).chain(&v.u[i]).map(|&x| number(x)).collect();
        text += &row.join(" ");
        text += "\n";
    }
    Ok(File { name: format!("{name}_vectors.txt"), contents: text })
}

/// The largest error of `got` against `want`, each sample's |got − want| divided by the
/// largest |want| of its channel up to that sample (an unstable controller's growing
/// output is judged on its own scale at every step); a NaN counts as infinite. This is
/// the relative error the exported builds are held to (docs/export.md).
pub fn relative_error(want: &[Vec<f64>], got: &[Vec<f64>]) -> f64 {
    let mut scale = vec![f64::MIN_POSITIVE; want.first().map_or(0, Vec::len)];
    let mut worst = if want.len() == got.len() { 0.0f64 } else { f64::INFINITY };
    for (w, g) in want.iter().zip(got) {
        if w.len() != g.len() || w.len() != scale.len() {
            return f64::INFINITY;
        }
        for (i, (a, b)) in w.iter().zip(g).enumerate() {
            scale[i] = scale[i].max(a.abs());
            let e = (a - b).abs() / scale[i];
            worst = worst.max(if e.is_nan() { f64::INFINITY } else { e });
        }
    }
    worst
}
