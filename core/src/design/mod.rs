//! The JSON design of the `preview` command line and the page (docs/cli.md): its schema,
//! its validation with errors that name the JSON field and the fix, its conversion to a
//! [`PreviewProblem`], and the JSON result.
//!
//! ```text
//! { "Ts": 0.001,
//!   "plant": { "A": [[..]], "B": [[..]], "C": [[..]], "D": [[..]],
//!              "inputs": {"r": 1, "w": 1, "u": 1}, "outputs": {"z": 2, "y": 1} },
//!   "weights": { "Wz": .., "Wr": .., "Ww": .. },  // each optional: a matrix or {"A","B","C","D"}
//!   "preview": 30, "norm": "h2" | "hinf", "information": "output" | "full",
//!   "gamma": null, "method": "efficient" | "brute-force" }
//! ```
//!
//! Instead of `"plant"` and `"weights"` a design may give a `"setup"`: one of the problems
//! of the thesis' §1.4 stated by its plant and weights ([`setup`], [`crate::setups`]).

mod budget;
mod check;
mod json;
pub mod noisy;
mod output;
mod parse;
mod pipeline;
mod range;
pub mod setup;
mod synth;
mod units;

pub use budget::{Budget, Cost, estimate};
pub use output::{Controller, H2Summary, HinfSummary, PointSetLevel, RiccatiSummary, SignalBlock, SynthesisResult};
pub use pipeline::{H2Plant, HinfLevels, Levels, Synthesis};
pub use synth::{full_information_blocks, synthesise};
pub use units::IoScaling;

use crate::error::{Error, Result, short};
use crate::linalg::balance::unscale_columns;
use crate::linalg::{Matrix, zeros};
use crate::lti::{StateSpace, TimeDomain};
use crate::preview::{Channels, Information, PreviewProblem, Weights};
use parse::{Object, choice, count, join, matrix, number};
use serde::{Deserialize, Deserializer, Serialize};
use serde_json::Value;

/// A matrix as rows, the JSON form.
pub type Rows = Vec<Vec<f64>>;

/// The largest preview length a design may ask for (10⁶ samples).
pub const MAX_PREVIEW: u64 = 1_000_000;

/// The sample times a design may use, in seconds (a picosecond to 30 000 years): the
/// discretisation divides by Ts, and the plant's poles must stay inside the doubles.
const SAMPLE_TIMES: (f64, f64) = (1e-12, 1e12);

/// The largest level γ a design may ask for: γ² stays far inside the doubles.
const LARGEST_GAMMA: f64 = 1e75;

/// A preview design (docs/cli.md).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Design {
    /// Sample time in seconds.
    #[serde(rename = "Ts")]
    pub ts: f64,
    pub plant: Plant,
    pub weights: DesignWeights,
    /// The preview length N ≥ 0 in samples.
    pub preview: usize,
    pub norm: Norm,
    pub information: Information,
    /// H∞ only: the level to design for, or `None` for the optimum.
    pub gamma: Option<f64>,
    pub method: Method,
    /// The `"setup"` the plant and weights were built from, as given (`None` when the
    /// design gives `"plant"`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub setup: Option<Value>,
    /// σ of `setup.preview_noise` (`uncertain-preview` only, else 0): the controller
    /// measures r(k) + σ·n(k), and σ > 0 is solved by brute force ([`noisy`]). The
    /// setup carries it in the JSON.
    #[serde(skip)]
    pub preview_noise: f64,
}

/// The plant G: `(A, B, C, D)` with inputs `[r, w, u]` and outputs `[z, y]`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Plant {
    #[serde(rename = "A")]
    pub a: Rows,
    #[serde(rename = "B")]
    pub b: Rows,
    #[serde(rename = "C")]
    pub c: Rows,
    #[serde(rename = "D")]
    pub d: Rows,
    pub inputs: Inputs,
    pub outputs: Outputs,
}

/// The sizes of the plant's input channels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Inputs {
    pub r: usize,
    pub w: usize,
    pub u: usize,
}

/// The sizes of the plant's output channels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Outputs {
    pub z: usize,
    pub y: usize,
}

/// The optional weights; `None` is the identity.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct DesignWeights {
    #[serde(rename = "Wz", skip_serializing_if = "Option::is_none")]
    pub wz: Option<Weight>,
    #[serde(rename = "Wr", skip_serializing_if = "Option::is_none")]
    pub wr: Option<Weight>,
    #[serde(rename = "Ww", skip_serializing_if = "Option::is_none")]
    pub ww: Option<Weight>,
}

/// A weight: a static gain matrix, or a discrete state space with the plant's Ts.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Weight {
    Gain(Rows),
    StateSpace {
        #[serde(rename = "A")]
        a: Rows,
        #[serde(rename = "B")]
        b: Rows,
        #[serde(rename = "C")]
        c: Rows,
        #[serde(rename = "D")]
        d: Rows,
    },
}

/// The closed-loop norm to minimise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Norm {
    #[serde(rename = "h2")]
    H2,
    #[serde(rename = "hinf")]
    Hinf,
}

/// How to synthesise: the efficient algorithms of chapters 4 and 6, or the brute-force
/// generalised regulator on the augmented plant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Method {
    #[serde(rename = "efficient")]
    Efficient,
    #[serde(rename = "brute-force")]
    BruteForce,
}

const TOP_KEYS: [&str; 9] = ["Ts", "plant", "setup", "weights", "preview", "norm", "information", "gamma", "method"];
const PLANT_KEYS: [&str; 6] = ["A", "B", "C", "D", "inputs", "outputs"];
const SS_KEYS: [&str; 4] = ["A", "B", "C", "D"];

impl Design {
    /// Parses and checks a design. Malformed JSON is reported with its line and column;
    /// every other error names the JSON field.
    /// A key given twice in one object is an error naming it; a leading byte-order mark
    /// is skipped.
    pub fn from_json(text: &str) -> Result<Design> {
        Design::from_value(&json::parse(text)?)
    }

    /// Reads a design from a parsed JSON value (see [`Design::from_json`]).
    pub fn from_value(v: &Value) -> Result<Design> {
        let top = Object::new(v, "", &TOP_KEYS)?;
        let ts = number(top.required("Ts", "the sample time in seconds, e.g. \"Ts\": 0.001")?, "Ts")?;
        if ts <= 0.0 {
            return Err(Error::input(
                "Ts",
                format!("{} is not positive", short(ts)),
                "give the sample time in seconds, e.g. 0.001",
            ));
        }
        if !(SAMPLE_TIMES.0..=SAMPLE_TIMES.1).contains(&ts) {
            return Err(Error::input(
                "Ts",
                format!(
                    "{} s is outside the sample times a design can use ({} s to {} s): discretisation divides by it and the plant's poles would overflow or vanish",
                    short(ts),
                    short(SAMPLE_TIMES.0),
                    short(SAMPLE_TIMES.1)
                ),
                "give the sample time in seconds, e.g. 0.001",
            ));
        }
        let setup = top.optional("setup");
        let (plant, weights) = match setup {
            Some(s) => setup::from_design(s, ts, top.optional("plant").is_some() || top.optional("weights").is_some())?,
            None => (
                read_plant(top.required(
                    "plant",
                    "the plant {\"A\", \"B\", \"C\", \"D\", \"inputs\", \"outputs\"}, or a \"setup\"",
                )?)?,
                top.optional("weights").map(read_weights).transpose()?.unwrap_or_default(),
            ),
        };
        let preview = count(
            top.required("preview", "the preview length N in samples, e.g. \"preview\": 30")?,
            "preview",
            MAX_PREVIEW,
        )?;
        let norm = match choice(top.required("norm", "\"norm\": \"h2\" or \"hinf\"")?, "norm", &["h2", "hinf"])? {
            "h2" => Norm::H2,
            _ => Norm::Hinf,
        };
        let information = match choice(
            top.required("information", "\"information\": \"output\" or \"full\"")?,
            "information",
            &["output", "full"],
        )? {
            "output" => Information::Output,
            _ => Information::Full,
        };
        let gamma = top.optional("gamma").map(|g| read_gamma(g, norm, range::wr_unit(&weights.wr))).transpose()?;
        let given = top
            .optional("method")
            .map(|m| {
                choice(m, "method", &["efficient", "brute-force"])
                    .map(|m| if m == "efficient" { Method::Efficient } else { Method::BruteForce })
            })
            .transpose()?;
        let preview_noise = noisy::read(setup)?;
        let method = noisy::method(preview_noise, given)?;
        noisy::check(preview_noise, norm, information)?;
        Ok(Design {
            ts,
            plant,
            weights,
            preview,
            norm,
            information,
            gamma,
            method,
            setup: setup.cloned(),
            preview_noise,
        })
    }

    /// Whether the design has noise on its measured preview (σ > 0, [`noisy`]).
    pub fn noisy_preview(&self) -> bool {
        self.preview_noise > 0.0
    }

    /// The discrete time domain of the design.
    pub fn domain(&self) -> TimeDomain {
        TimeDomain::Discrete { ts: self.ts }
    }

    /// The signal dimensions.
    pub fn channels(&self) -> Channels {
        let (i, o) = (self.plant.inputs, self.plant.outputs);
        Channels { r: i.r, w: i.w, u: i.u, z: o.z, y: o.y }
    }

    /// The preview problem: the plant and weights with their dimensions checked (errors
    /// name `plant.B`, `weights.Wr.C`, …), Wz and Ww absorbed, Wr checked to be outer.
    pub fn to_problem(&self) -> Result<PreviewProblem> {
        self.to_problem_with_preview(self.preview)
    }

    /// As [`Design::to_problem`] with another preview length (e.g. N = 0 for the
    /// zero-preview reference cost). Entries whose products would overflow are refused
    /// by name, and so is a synthesis that would not fit [`Budget::DEFAULT`].
    pub fn to_problem_with_preview(&self, preview: usize) -> Result<PreviewProblem> {
        range::check_design(self)?;
        budget::estimate_with_preview(self, preview).within(&Budget::DEFAULT)?;
        let ch = self.channels();
        ch.validate()?;
        let domain = self.domain();
        let p = &self.plant;
        let (m, q) = (ch.r + ch.w + ch.u, ch.z + ch.y);
        let n = p.a.len();
        let ins = format!("r + w + u = {} + {} + {} from plant.inputs", ch.r, ch.w, ch.u);
        let outs = format!("z + y = {} + {} from plant.outputs", ch.z, ch.y);
        let g = StateSpace::named(
            "plant",
            shaped(&p.a, "plant.A", n, n, "n × n, n = the number of rows of A")?,
            shaped(&p.b, "plant.B", n, m, &format!("n × ({ins})"))?,
            shaped(&p.c, "plant.C", q, n, &format!("({outs}) × n"))?,
            shaped(&p.d, "plant.D", q, m, &format!("({outs}) × ({ins})"))?,
            domain,
        )?;
        let weight = |w: &Option<Weight>, field: &str, dim: usize| {
            w.as_ref().map(|w| w.to_state_space(field, dim, domain)).transpose()
        };
        // Wr divided by the unit of η_r on its input side (B and D), so that r and Wr's
        // state are the design's.
        let eta_unit = range::wr_unit(&self.weights.wr);
        let per_unit = |m: &Matrix| unscale_columns(m, &vec![eta_unit; m.ncols()]);
        let wr = weight(&self.weights.wr, "weights.Wr", ch.r)?.map(|wr| StateSpace {
            b: per_unit(&wr.b),
            d: per_unit(&wr.d),
            ..wr
        });
        let weights = Weights {
            wz: weight(&self.weights.wz, "weights.Wz", ch.z)?,
            wr,
            ww: weight(&self.weights.ww, "weights.Ww", ch.w)?,
        };
        Ok(PreviewProblem { eta_unit, ..PreviewProblem::weighted(g, ch, &weights, preview)? })
    }
}

impl Weight {
    /// The weight as a `dim × dim` state space in `domain`; `field` names it in errors.
    fn to_state_space(&self, field: &str, dim: usize, domain: TimeDomain) -> Result<StateSpace> {
        match self {
            Weight::Gain(d) => {
                Ok(StateSpace::gain(shaped(d, field, dim, dim, "square, one row and column per channel")?, domain))
            }
            Weight::StateSpace { a, b, c, d } => {
                let n = a.len();
                StateSpace::named(
                    field,
                    shaped(a, &join(field, "A"), n, n, "n × n")?,
                    shaped(b, &join(field, "B"), n, dim, "n × (channels)")?,
                    shaped(c, &join(field, "C"), dim, n, "(channels) × n")?,
                    shaped(d, &join(field, "D"), dim, dim, "square, one row and column per channel")?,
                    domain,
                )
            }
        }
    }
}

/// `rows` as a `nr × nc` matrix, or a [`Error::Dimension`] naming `field`. An empty
/// array `[]` stands for any matrix with no rows or no columns.
fn shaped(rows: &Rows, field: &str, nr: usize, nc: usize, rule: &str) -> Result<Matrix> {
    if rows.is_empty() && (nr == 0 || nc == 0) {
        return Ok(zeros(nr, nc));
    }
    let found_cols = rows.first().map_or(0, Vec::len);
    if rows.len() != nr || found_cols != nc {
        return Err(Error::dimension(
            field,
            format!("{nr}×{nc} ({rule})"),
            format!("{}×{}", rows.len(), found_cols),
            format!("give {field} {nr} rows of {nc} entries"),
        ));
    }
    Ok(Matrix::from_fn(nr, nc, |i, j| rows[i][j]))
}

fn read_plant(v: &Value) -> Result<Plant> {
    let o = Object::new(v, "plant", &PLANT_KEYS)?;
    let mat = |key: &str| matrix(o.required(key, "a matrix as an array of rows")?, &o.path(key), false);
    let (a, b, c, d) = (mat("A")?, mat("B")?, mat("C")?, mat("D")?);
    let ins = Object::new(
        o.required("inputs", "\"inputs\": {\"r\": 1, \"w\": 0, \"u\": 1}")?,
        "plant.inputs",
        &["r", "w", "u"],
    )?;
    let outs = Object::new(o.required("outputs", "\"outputs\": {\"z\": 2, \"y\": 1}")?, "plant.outputs", &["z", "y"])?;
    let size = |obj: &Object, key: &str| -> Result<usize> {
        match obj.optional(key) {
            Some(v) => count(v, &obj.path(key), 10_000),
            None => Err(Error::input(obj.path(key), "is missing", "add the number of channels (0 if there are none)")),
        }
    };
    let inputs = Inputs { r: size(&ins, "r")?, w: size(&ins, "w")?, u: size(&ins, "u")? };
    let outputs = Outputs { z: size(&outs, "z")?, y: size(&outs, "y")? };
    Ok(Plant { a, b, c, d, inputs, outputs })
}

fn read_weights(v: &Value) -> Result<DesignWeights> {
    let o = Object::new(v, "weights", &["Wz", "Wr", "Ww"])?;
    let read = |key: &str| o.optional(key).map(|w| read_weight(w, &o.path(key))).transpose();
    Ok(DesignWeights { wz: read("Wz")?, wr: read("Wr")?, ww: read("Ww")? })
}

fn read_weight(v: &Value, path: &str) -> Result<Weight> {
    if v.is_object() {
        let o = Object::new(v, path, &SS_KEYS)?;
        let mat = |key: &str| matrix(o.required(key, "a matrix as an array of rows")?, &o.path(key), false);
        return Ok(Weight::StateSpace { a: mat("A")?, b: mat("B")?, c: mat("C")?, d: mat("D")? });
    }
    Ok(Weight::Gain(matrix(v, path, true)?))
}

/// γ, checked to be positive and at most [`LARGEST_GAMMA`] in the unit `eta_unit` of η_r
/// ([`range::wr_unit`]), where the synthesis runs.
fn read_gamma(v: &Value, norm: Norm, eta_unit: f64) -> Result<f64> {
    let gamma = number(v, "gamma")?;
    if norm == Norm::H2 {
        return Err(Error::input(
            "gamma",
            "is only used with \"norm\": \"hinf\"",
            "remove it or set it to null for an H2 design",
        ));
    }
    if gamma <= 0.0 {
        return Err(Error::input(
            "gamma",
            format!("{} is not positive", short(gamma)),
            "give a positive H∞ level, or null for the optimum",
        ));
    }
    if gamma / eta_unit > LARGEST_GAMMA {
        return Err(Error::input(
            "gamma",
            format!(
                "{} is too large: γ² enters the Riccati equations (R = D'D − γ²I) and products with it overflow",
                short(gamma)
            ),
            format!(
                "give a level of at most {} (the central controller at so high a level is practically the H2 one: \"norm\": \"h2\")",
                short(LARGEST_GAMMA * eta_unit)
            ),
        ));
    }
    Ok(gamma)
}

impl<'de> Deserialize<'de> for Design {
    /// Deserialises through [`Design::from_value`], so every format (JSON text, a
    /// JavaScript object via serde-wasm-bindgen) gets the same checks and messages.
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> std::result::Result<Self, D::Error> {
        let value = json::from_deserializer(deserializer)?;
        Design::from_value(&value).map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests;
