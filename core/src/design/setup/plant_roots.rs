//! A setup's plant G as the page's plant pole-zero map shows and edits it: the poles,
//! zeros and gain of one channel (from an input of G to an output), in G's own domain
//! and after the setup's discretisation, and G written back with moved roots in the form
//! it was given in — a transfer function's text, one entry of a transfer matrix, or
//! zero-pole-gain. A transfer function is written back factored
//! ([`ZeroPoleGain::factored`]), so that every root the user placed reads off the text.
//!
//! A state-space G is shown but not edited: moved roots of one channel have no unique
//! state-space counterpart.

use super::kinds::ALL_KEYS;
use super::{Context, G_FORMS, MINIMAL_TOLERANCE, at, state_space};
use crate::design::parse::{Object, count};
use crate::error::{Error, Result};
use crate::linalg::{c64, sub};
use crate::lti::{GainLock, StateSpace, TransferFunction, ZeroPoleGain, round_significant};
use serde_json::{Value, json};

/// One channel of G: an output (row) and an input (column), counted from 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Channel {
    pub output: usize,
    pub input: usize,
}

/// The form G is given in, which decides how moved roots are written back.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlantForm {
    /// `{"tf": "…"}`: one transfer function as text.
    Tf,
    /// `{"tf": [["…", …], …]}`: a transfer matrix, rows of text.
    TfMatrix,
    /// `{"zpk": {"zeros", "poles", "gain"}}`.
    Zpk,
    /// `{"A", "B", "C", "D"}`: shown, not edited.
    StateSpace,
}

impl PlantForm {
    /// Whether moved roots can be written back in this form.
    pub fn editable(self) -> bool {
        self != PlantForm::StateSpace
    }
}

/// One channel of a setup's G.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelRoots {
    pub form: PlantForm,
    pub outputs: usize,
    pub inputs: usize,
    /// The first input of G that is a control (the ones before it are the previewed
    /// disturbance of the `disturbance` and `uncertain-preview` kinds).
    pub first_control: usize,
    pub channel: Channel,
    /// The channel in G's declared domain (continuous or discrete).
    pub zpk: ZeroPoleGain,
    /// The poles and zeros of the channel after the setup's discretisation at Ts (those
    /// of `zpk` for a discrete G); `None` when the channel has no realisation (improper).
    pub discrete: Option<(Vec<c64>, Vec<c64>)>,
}

/// G of the setup `setup` at sample time `ts`, read far enough to find its form.
struct Plant<'a> {
    cx: Context,
    g: Object<'a>,
    form: PlantForm,
    first_control: usize,
}

impl<'a> Plant<'a> {
    fn read(setup: &'a Value, ts: f64) -> Result<Self> {
        if !(ts.is_finite() && ts > 0.0) {
            return Err(Error::input(
                "Ts",
                format!("the sample time {ts} is not a positive number"),
                "give the sample time in seconds, e.g. 0.001",
            ));
        }
        let o = Object::new(setup, "setup", &ALL_KEYS)?;
        let cx = Context::of(&o, ts)?;
        let g = Object::new(o.required("G", "the plant, e.g. {\"tf\": \"1/(s+1)\"}")?, "setup.G", &G_FORMS)?;
        let form = match (g.optional("tf"), g.optional("zpk")) {
            (Some(tf), _) if tf.is_array() => PlantForm::TfMatrix,
            (Some(_), _) => PlantForm::Tf,
            (None, Some(_)) => PlantForm::Zpk,
            (None, None) => PlantForm::StateSpace,
        };
        let previews = matches!(o.optional("kind").and_then(Value::as_str), Some("disturbance" | "uncertain-preview"));
        let first_control = match (previews, o.optional("previewed_inputs")) {
            (false, _) => 0,
            (true, None) => 1,
            (true, Some(v)) => count(v, "setup.previewed_inputs", u32::MAX as u64)?,
        };
        Ok(Plant { cx, g, form, first_control })
    }

    /// The rows of a transfer matrix.
    fn rows(&self) -> Result<Vec<Vec<Value>>> {
        let path = self.g.path("tf");
        let rows = self.g.optional("tf").and_then(Value::as_array).map_or(&[][..], Vec::as_slice);
        rows.iter()
            .enumerate()
            .map(|(i, row)| {
                row.as_array().cloned().ok_or_else(|| {
                    Error::input(
                        format!("{path}[{i}]"),
                        "expected a row of transfer functions",
                        "write [[\"1/(s+1)\", \"2\"]]",
                    )
                })
            })
            .collect()
    }

    /// G's outputs and inputs.
    fn size(&self) -> Result<(usize, usize)> {
        Ok(match self.form {
            PlantForm::Tf | PlantForm::Zpk => (1, 1),
            PlantForm::TfMatrix => {
                let rows = self.rows()?;
                (rows.len(), rows.first().map_or(0, Vec::len))
            }
            PlantForm::StateSpace => {
                let sys = self.state_space()?;
                (sys.outputs(), sys.inputs())
            }
        })
    }

    fn state_space(&self) -> Result<StateSpace> {
        state_space(&self.g, "setup.G", self.cx.declared())
    }

    /// `channel`, or an error naming the row or column G does not have.
    fn check(&self, channel: Channel) -> Result<()> {
        let (outputs, inputs) = self.size()?;
        let out_of = |what: &str, index: usize, count: usize| {
            Error::input(
                "channel",
                format!("G has {count} {what}{}, so it has no {what} {}", if count == 1 { "" } else { "s" }, index + 1),
                format!("pick an {what} from 1 to {count}"),
            )
        };
        if channel.output >= outputs {
            return Err(out_of("output", channel.output, outputs));
        }
        if channel.input >= inputs {
            return Err(out_of("input", channel.input, inputs));
        }
        Ok(())
    }

    /// A transfer function's text at `path`, in G's declared domain (a constant too).
    fn tf(&self, v: &Value, path: &str) -> Result<ZeroPoleGain> {
        let tf = self.cx.tf(v, path, true)?;
        let tf = TransferFunction { domain: self.cx.declared(), ..tf };
        tf.to_zero_pole_gain().map_err(|e| at(path, e))
    }

    /// The channel's zeros, poles and gain in G's declared domain.
    fn zpk(&self, channel: Channel) -> Result<ZeroPoleGain> {
        self.check(channel)?;
        match self.form {
            PlantForm::Tf => self.tf(self.g.required("tf", "a transfer function")?, &self.g.path("tf")),
            PlantForm::TfMatrix => {
                let cell = &self.rows()?[channel.output][channel.input];
                self.tf(cell, &format!("{}[{}][{}]", self.g.path("tf"), channel.output, channel.input))
            }
            PlantForm::Zpk => self.cx.zpk(self.g.required("zpk", "zeros, poles and gain")?, &self.g.path("zpk")),
            PlantForm::StateSpace => {
                let sys = self.state_space()?;
                let one = StateSpace {
                    b: sub(&sys.b, 0, channel.input, sys.order(), 1),
                    c: sub(&sys.c, channel.output, 0, 1, sys.order()),
                    d: sub(&sys.d, channel.output, channel.input, 1, 1),
                    ..sys
                };
                siso_zero_pole_gain(&one.minimal(MINIMAL_TOLERANCE)?).map_err(|e| at("setup.G", e))
            }
        }
    }
}

/// The zeros, poles and gain of a minimal SISO system: its transmission zeros, the
/// eigenvalues of A, and `k = G(x)·Π(x − pⱼ)/Π(x − zᵢ)` at a point `x` beyond every root.
fn siso_zero_pole_gain(sys: &StateSpace) -> Result<ZeroPoleGain> {
    let (zeros, poles) = (sys.zeros()?, sys.poles()?);
    let reach = zeros.iter().chain(&poles).map(|r| r.norm()).fold(1.0, f64::max);
    let x = c64::from_polar(2.0 * reach, 0.7);
    let product = |roots: &[c64]| roots.iter().fold(c64::new(1.0, 0.0), |acc, r| acc * (x - r));
    let gain = (sys.evaluate(x)?[(0, 0)] * product(&poles) / product(&zeros)).re;
    ZeroPoleGain::new(zeros, poles, round_significant(gain), sys.domain)
}

/// The poles and zeros of `g` after the setup's discretisation, or `None` when `g` has no
/// realisation (it is improper).
fn discretised(cx: &Context, g: &ZeroPoleGain) -> Result<Option<(Vec<c64>, Vec<c64>)>> {
    if g.domain.is_discrete() {
        return Ok(Some((g.poles.clone(), g.zeros.clone())));
    }
    let Ok(sys) = g.to_transfer_function().and_then(|tf| tf.to_state_space()) else { return Ok(None) };
    let sys = cx.discrete(sys, "setup.G")?;
    Ok(Some((sys.poles()?, sys.zeros()?)))
}

/// One channel of the setup's G at sample time `ts` (the setup object of a design, as
/// [`super::read_setup`] reads it); `channel` `None` picks the first output and the
/// first control input.
pub fn channel_roots(setup: &Value, ts: f64, channel: Option<Channel>) -> Result<ChannelRoots> {
    let plant = Plant::read(setup, ts)?;
    let (outputs, inputs) = plant.size()?;
    let first_control = plant.first_control.min(inputs.saturating_sub(1));
    let channel = channel.unwrap_or(Channel { output: 0, input: first_control });
    let zpk = plant.zpk(channel)?;
    let discrete = discretised(&plant.cx, &zpk)?;
    Ok(ChannelRoots { form: plant.form, outputs, inputs, first_control, channel, zpk, discrete })
}

/// The setup's G (its `"G"` value) with the channel's zeros and poles replaced, and the
/// gain chosen so that `lock` keeps `value` ([`ZeroPoleGain::with_gain_at`]), written in
/// the form G was given in. The other entries of a transfer matrix are kept as they are.
pub fn with_roots(
    setup: &Value,
    ts: f64,
    channel: Channel,
    roots: (Vec<c64>, Vec<c64>),
    lock: GainLock,
    value: f64,
) -> Result<Value> {
    let plant = Plant::read(setup, ts)?;
    plant.check(channel)?;
    let (zeros, poles) = roots;
    let path = plant.g.path(if plant.form == PlantForm::Zpk { "zpk" } else { "tf" });
    let zpk = ZeroPoleGain::new(zeros, poles, 1.0, plant.cx.declared())
        .and_then(|g| g.with_gain_at(lock, value))
        .map_err(|e| at(&path, e))?;
    match plant.form {
        PlantForm::Tf => Ok(json!({"tf": zpk.factored()?})),
        PlantForm::TfMatrix => {
            let mut rows = plant.rows()?;
            rows[channel.output][channel.input] = Value::String(zpk.factored()?);
            Ok(json!({"tf": rows}))
        }
        PlantForm::Zpk => {
            let list = |roots: &[c64]| -> Vec<Value> {
                roots.iter().map(|r| if r.im == 0.0 { json!(r.re) } else { json!([r.re, r.im]) }).collect()
            };
            Ok(
                json!({"zpk": {"zeros": list(&zpk.zeros), "poles": list(&zpk.poles), "gain": round_significant(zpk.gain)}}),
            )
        }
        PlantForm::StateSpace => Err(Error::input(
            "setup.G",
            "is in state-space form, whose roots cannot be moved one channel at a time",
            "switch the plant's form to transfer function or zero-pole-gain to move its poles and zeros",
        )),
    }
}

#[cfg(test)]
#[path = "plant_roots_tests.rs"]
mod tests;
