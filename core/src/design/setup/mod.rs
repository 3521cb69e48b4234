//! The `"setup"` alternative to `"plant"` in a design: one of the problems of the
//! thesis' §1.4 ([`crate::setups`]) stated by its plant G and weights, with G given as a
//! transfer function (text), a transfer matrix (rows of text), zero-pole-gain or state
//! space, continuous (discretised by Tustin or ZOH at the design's Ts) or discrete. The
//! keys every kind shares are read here, the kind's own keys in [`kinds`] (and described
//! for users in `docs/setups.md`).
//!
//! ```text
//! "setup": { "kind": "tracking" | "disturbance" | "tracking-integral" | "uncertain-preview"
//!                  | "robust-tracking" | "mixed-sensitivity" | "preprocessing" | "smoothing",
//!            "G": {"tf": "101/(s*(s^2+2*s+101))"} | {"tf": [["1/(s+1)", "2/(s+3)"]]}
//!               | {"zpk": {"zeros": [..], "poles": [1, [1, 10], [1, -10]], "gain": 100}}
//!               | {"A": .., "B": .., "C": .., "D": ..},
//!            "domain": "continuous" | "discrete",          // default "discrete"
//!            "discretise": "tustin" | "zoh",               // default "tustin"
//!            …the kind's keys, e.g. tracking:
//!            "We": "100/(1-z)", "Wu": 1, "Wr": "1",        // each default 1
//!            "disturbance": 20, "noise": 1,                // Do, Dv; default none
//!            "measured": true }                            // false: feedforward, no y
//! ```
//!
//! A weight is text (a transfer function in z, or in s discretised like G) applied to
//! every channel, an array of texts (the diagonal), a number (a static gain on every
//! channel), a matrix, or a discrete `{"A", "B", "C", "D"}`. Every error names the JSON
//! path of the entry at fault, e.g. `setup.G.tf: at character 7: …`.

use super::parse::{Object, choice, count, matrix, number};
use super::{Design, DesignWeights, Inputs, Outputs, Plant, Weight};
use crate::error::{Error, Result};
use crate::linalg::{Matrix, c64, eye, to_rows, zeros};
use crate::lti::{DiscretisationMethod, StateSpace, TimeDomain, TransferFunction, ZeroPoleGain, append};
use crate::preview::check_outer;
use crate::setups::{Setup, SetupKind, scalar_gain};

mod kinds;
pub mod plant_roots;
use serde_json::Value;

const G_FORMS: [&str; 6] = ["tf", "zpk", "A", "B", "C", "D"];

/// Relative tolerance of the minimal realisation of a transfer matrix.
const MINIMAL_TOLERANCE: f64 = 1e-10;

/// `e` re-addressed to the JSON path `path`: the lower layers name things generically
/// ("transfer function", "system.B"); the user needs the field they typed.
fn at(path: &str, e: Error) -> Error {
    match e {
        Error::Input { problem, fix, .. } => Error::Input { field: path.to_string(), problem, fix },
        Error::Dimension { what, expected, found, fix } => Error::Input {
            field: path.to_string(),
            problem: format!("{what}: dimensions do not agree (expected {expected}, found {found})"),
            fix,
        },
        other => Error::input(path, other.to_string(), "correct this entry"),
    }
}

/// How continuous parts are discretised.
fn method(o: &Object) -> Result<DiscretisationMethod> {
    Ok(match o.optional("discretise") {
        None => DiscretisationMethod::Tustin,
        Some(v) => match choice(v, &o.path("discretise"), &["tustin", "zoh"])? {
            "tustin" => DiscretisationMethod::Tustin,
            _ => DiscretisationMethod::ZeroOrderHold,
        },
    })
}

/// The parsing context: the sample time, whether G is continuous, and the method.
struct Context {
    ts: f64,
    continuous: bool,
    method: DiscretisationMethod,
}

impl Context {
    /// The context of the setup object `o` at sample time `ts`: its `domain` and
    /// `discretise` keys.
    fn of(o: &Object, ts: f64) -> Result<Context> {
        let continuous = match o.optional("domain") {
            None => false,
            Some(d) => choice(d, "setup.domain", &["continuous", "discrete"])? == "continuous",
        };
        Ok(Context { ts, continuous, method: method(o)? })
    }

    /// `sys` in the discrete domain: discretised when continuous.
    fn discrete(&self, sys: StateSpace, path: &str) -> Result<StateSpace> {
        match sys.domain {
            TimeDomain::Continuous if sys.order() == 0 => Ok(StateSpace { domain: self.domain(), ..sys }),
            TimeDomain::Continuous => sys.discretise(self.ts, self.method).map_err(|e| at(path, e)),
            TimeDomain::Discrete { .. } => Ok(sys),
        }
    }

    fn domain(&self) -> TimeDomain {
        TimeDomain::Discrete { ts: self.ts }
    }

    /// A transfer function typed as text at `path`, in the domain G is declared in
    /// (weights: `z`, or `s` to be discretised).
    fn tf(&self, v: &Value, path: &str, for_g: bool) -> Result<TransferFunction> {
        let text = v.as_str().ok_or_else(|| {
            Error::input(
                path,
                "expected a transfer function as text",
                "write it as text, e.g. \"1/(s+1)\" or \"0.5/(z-0.9)\"",
            )
        })?;
        let tf = TransferFunction::parse(text, Some(self.ts)).map_err(|e| at(path, e))?;
        if for_g && tf.domain.is_discrete() == self.continuous && text.contains(['s', 'S', 'z', 'Z']) {
            let (given, declared) = if self.continuous { ('z', "continuous") } else { ('s', "discrete") };
            return Err(Error::input(
                path,
                format!("is written in {given} but setup.domain is \"{declared}\""),
                format!(
                    "write G in {} or set setup.domain to \"{}\"",
                    if self.continuous { 's' } else { 'z' },
                    if self.continuous { "discrete" } else { "continuous" }
                ),
            ));
        }
        Ok(tf)
    }

    /// A realised (discrete) transfer function or transfer matrix.
    fn tf_system(&self, v: &Value, path: &str, for_g: bool) -> Result<StateSpace> {
        let sys = match v.as_array() {
            None => self.tf(v, path, for_g)?.to_state_space().map_err(|e| at(path, e))?,
            Some(rows) => {
                let entries = rows
                    .iter()
                    .enumerate()
                    .map(|(i, row)| {
                        let row_path = format!("{path}[{i}]");
                        let cells = row.as_array().ok_or_else(|| {
                            Error::input(
                                &row_path,
                                "expected a row of transfer functions",
                                "write [[\"1/(s+1)\", \"2\"]]",
                            )
                        })?;
                        cells.iter().enumerate().map(|(j, c)| self.tf(c, &format!("{row_path}[{j}]"), for_g)).collect()
                    })
                    .collect::<Result<Vec<Vec<_>>>>()?;
                StateSpace::from_transfer_matrix(&entries)
                    .and_then(|s| s.minimal(MINIMAL_TOLERANCE))
                    .map_err(|e| at(path, e))?
            }
        };
        self.discrete(sys, path)
    }

    /// The plant G from its `tf`, `zpk` or state-space form.
    fn plant(&self, v: &Value, path: &str) -> Result<StateSpace> {
        let o = Object::new(v, path, &G_FORMS)?;
        let forms = ["tf", "zpk", "A"].iter().filter(|k| o.optional(k).is_some()).count();
        if forms != 1 {
            return Err(Error::input(
                path,
                if forms == 0 { "gives no plant" } else { "gives more than one form of the plant" },
                "give exactly one of {\"tf\": \"…\"}, {\"zpk\": {\"zeros\", \"poles\", \"gain\"}} or {\"A\", \"B\", \"C\", \"D\"}",
            ));
        }
        if let Some(tf) = o.optional("tf") {
            return self.tf_system(tf, &o.path("tf"), true);
        }
        if let Some(z) = o.optional("zpk") {
            let zpath = o.path("zpk");
            let sys = self
                .zpk(z, &zpath)?
                .to_transfer_function()
                .and_then(|t| t.to_state_space())
                .map_err(|e| at(&zpath, e))?;
            return self.discrete(sys, &zpath);
        }
        let sys = state_space(&o, path, self.declared())?;
        self.discrete(sys, path)
    }

    /// The domain G is declared in: continuous, or discrete at the sample time.
    fn declared(&self) -> TimeDomain {
        if self.continuous { TimeDomain::Continuous } else { self.domain() }
    }

    /// G's `{"zeros", "poles", "gain"}` at `path`, in the declared domain.
    fn zpk(&self, z: &Value, path: &str) -> Result<ZeroPoleGain> {
        let zo = Object::new(z, path, &["zeros", "poles", "gain"])?;
        let roots = |key: &str| match zo.optional(key) {
            None => Ok(Vec::new()),
            Some(v) => roots(v, &zo.path(key)),
        };
        let gain = number(zo.required("gain", "the gain k of k·Π(x − zᵢ)/Π(x − pⱼ)")?, &zo.path("gain"))?;
        ZeroPoleGain::new(roots("zeros")?, roots("poles")?, gain, self.declared()).map_err(|e| at(path, e))
    }

    /// A weight on `dim` channels (module documentation), `1` when absent.
    fn weight(&self, v: Option<&Value>, path: &str, dim: usize) -> Result<StateSpace> {
        let domain = self.domain();
        let Some(v) = v else { return Ok(scalar_gain(1.0, dim, domain)) };
        if v.is_number() {
            let gain = number(v, path)?;
            super::range::check_gain(gain, path)?;
            return Ok(scalar_gain(gain, dim, domain));
        }
        if v.is_string() {
            let one = self.tf_system(v, path, false)?;
            return append(&vec![&one; dim]).map_err(|e| at(path, e));
        }
        if v.is_object() {
            let o = Object::new(v, path, &["A", "B", "C", "D"])?;
            return state_space(&o, path, domain);
        }
        let is_texts = v.as_array().is_some_and(|a| a.first().is_some_and(Value::is_string));
        if is_texts {
            let entries = v.as_array().map_or(&[][..], Vec::as_slice);
            let parts = entries
                .iter()
                .enumerate()
                .map(|(i, e)| self.tf_system(e, &format!("{path}[{i}]"), false))
                .collect::<Result<Vec<_>>>()?;
            return append(&parts.iter().collect::<Vec<_>>()).map_err(|e| at(path, e));
        }
        let rows = matrix(v, path, false)?;
        Ok(StateSpace::gain(rows_matrix(&rows), domain))
    }
}

/// Zeros or poles: each a real number or `[re, im]`.
fn roots(v: &Value, path: &str) -> Result<Vec<c64>> {
    let items = v.as_array().ok_or_else(|| {
        Error::input(path, "expected an array of roots", "write e.g. [-1, [1, 10], [1, -10]] (a pair is [re, im])")
    })?;
    items
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let p = format!("{path}[{i}]");
            match r.as_array() {
                None => Ok(c64::new(number(r, &p)?, 0.0)),
                Some(pair) if pair.len() == 2 => Ok(c64::new(number(&pair[0], &p)?, number(&pair[1], &p)?)),
                Some(_) => Err(Error::input(p, "a complex root needs two numbers", "write it as [re, im]")),
            }
        })
        .collect()
}

fn rows_matrix(rows: &[Vec<f64>]) -> Matrix {
    let nc = rows.first().map_or(0, Vec::len);
    Matrix::from_fn(rows.len(), nc, |i, j| rows[i][j])
}

/// `{"A", "B", "C", "D"}` at `path` as a state space in `domain`.
fn state_space(o: &Object, path: &str, domain: TimeDomain) -> Result<StateSpace> {
    let mat = |key: &str| -> Result<Matrix> {
        Ok(rows_matrix(&matrix(o.required(key, "a matrix as an array of rows")?, &o.path(key), false)?))
    };
    let (a, b, c, d) = (mat("A")?, mat("B")?, mat("C")?, mat("D")?);
    // An empty A (a static gain) leaves B and C with no columns or rows to read.
    let (b, c) = if a.nrows() == 0 { (zeros(0, d.ncols()), zeros(d.nrows(), 0)) } else { (b, c) };
    StateSpace::named(path, a, b, c, d, domain)
}

/// A gain matrix at `path`: a number is that gain on each of `rows` rows (one column each).
fn gain_matrix(v: Option<&Value>, path: &str, rows: usize) -> Result<Matrix> {
    match v {
        None => Ok(zeros(rows, 0)),
        Some(v) if v.is_number() => Ok(faer::Scale(number(v, path)?) * eye(rows)),
        Some(v) => {
            let m = rows_matrix(&matrix(v, path, false)?);
            if m.nrows() == 0 { Ok(zeros(rows, 0)) } else { Ok(m) }
        }
    }
}

/// Reads `"setup"` (module documentation) into a [`Setup`] with sample time `ts`.
pub fn read_setup(v: &Value, ts: f64) -> Result<Setup> {
    let names: Vec<&str> = SetupKind::ALL.iter().map(|k| k.name()).collect();
    let o = Object::new(v, "setup", &kinds::ALL_KEYS)?;
    let name = choice(
        o.required("kind", "\"kind\": \"tracking\", \"disturbance\", \"tracking-integral\", …")?,
        "setup.kind",
        &names,
    )?;
    let kind = SetupKind::from_name(name).unwrap_or(SetupKind::Tracking);
    let o = Object::new(v, "setup", &kinds::keys(kind))?;
    let cx = Context::of(&o, ts)?;
    let g = cx.plant(o.required("G", "the plant, e.g. {\"tf\": \"1/(s+1)\"}")?, "setup.G")?;
    super::range::check_realisation(&g, "setup.G")?;
    let setup = kinds::read(kind, &kinds::Reader { o, cx, g })?;
    setup.generalised("setup")?;
    Ok(setup)
}

/// A state-space weight in the design's JSON form.
fn weight_json(w: &StateSpace) -> Weight {
    if w.order() == 0 {
        return Weight::Gain(to_rows(w.d.as_ref()));
    }
    Weight::StateSpace {
        a: to_rows(w.a.as_ref()),
        b: to_rows(w.b.as_ref()),
        c: to_rows(w.c.as_ref()),
        d: to_rows(w.d.as_ref()),
    }
}

/// The `"plant"` and `"weights"` equivalent to a setup.
pub(super) fn plant_and_weights(setup: &Setup) -> Result<(Plant, DesignWeights)> {
    let s = setup.generalised("setup")?;
    let ch = s.channels;
    let plant = Plant {
        a: to_rows(s.plant.a.as_ref()),
        b: to_rows(s.plant.b.as_ref()),
        c: to_rows(s.plant.c.as_ref()),
        d: to_rows(s.plant.d.as_ref()),
        inputs: Inputs { r: ch.r, w: ch.w, u: ch.u },
        outputs: Outputs { z: ch.z, y: ch.y },
    };
    let weights = DesignWeights {
        wz: s.weights.wz.as_ref().map(weight_json),
        wr: s.weights.wr.as_ref().map(weight_json),
        ww: None,
    };
    Ok((plant, weights))
}

/// The plant and weights of a design's `"setup"`; `with_plant` says the design also gave
/// `"plant"` or `"weights"`, which a setup replaces (an error).
pub(super) fn from_design(v: &Value, ts: f64, with_plant: bool) -> Result<(Plant, DesignWeights)> {
    if with_plant {
        return Err(Error::input(
            "setup",
            "is given together with \"plant\" or \"weights\"",
            "give either \"setup\" (the plant and weights stated by their roles) or \"plant\" with \"weights\", not both",
        ));
    }
    plant_and_weights(&read_setup(v, ts)?)
}

impl Design {
    /// The kind of the design's setup, `None` when it gives `"plant"`.
    pub fn setup_kind(&self) -> Option<SetupKind> {
        SetupKind::from_name(self.setup.as_ref()?.get("kind")?.as_str()?)
    }

    /// The design in the general form of the schema, `"plant"` and `"weights"` with no
    /// `"setup"`: the generalised plant (3.1) a setup builds, which synthesises to the
    /// same controller (what `preview plant` prints). Noisy preview is refused: its noise
    /// enters the controller's measurement of r(k), which (3.1) has no input for.
    pub fn general_form(&self) -> Result<Value> {
        if self.noisy_preview() {
            return Err(Error::input(
                super::noisy::FIELD,
                "cannot be written in the \"plant\" + \"weights\" form: the noise σ·n(k) enters the controller's measurement of the previewed r(k), and the plant (3.1) has inputs [r, w, u] only",
                "keep the \"setup\" form for this design, or set preview_noise to 0 to see the plant of Fig. 1.8",
            ));
        }
        serde_json::to_value(Design { setup: None, ..self.clone() })
            .map_err(|e| Error::numerical("the design's general form", e.to_string()))
    }

    /// The design as JSON in the form it was given (`"setup"` or `"plant"` with
    /// `"weights"`), with every default written out: what `Design::from_value` reads
    /// back to the same design.
    pub fn to_value(&self) -> Value {
        let mut v = serde_json::to_value(self).unwrap_or(Value::Null);
        if let (Some(map), true) = (v.as_object_mut(), self.setup.is_some()) {
            map.remove("plant");
            map.remove("weights");
        }
        v
    }
}

#[cfg(test)]
mod tests;
