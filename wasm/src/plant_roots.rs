//! The bindings of the page's plant pole-zero map (www/plant-map.js): one channel of a
//! setup's G as roots, and G rebuilt from moved roots
//! ([`preview_core::design::setup::plant_roots`]). Both are fast enough to run on the
//! main thread at every pointer move.

use crate::{from_js, js_error, to_js, view::Complex};
use preview_core::design::setup::plant_roots::{self, Channel, ChannelRoots, PlantForm};
use preview_core::linalg::c64;
use preview_core::lti::GainLock;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use wasm_bindgen::prelude::*;

/// A channel as the page names it: `{output, input}`, counted from 0.
#[derive(Deserialize)]
struct ChannelJs {
    output: usize,
    input: usize,
}

impl From<ChannelJs> for Channel {
    fn from(c: ChannelJs) -> Self {
        Channel { output: c.output, input: c.input }
    }
}

/// What `plantRoots` returns.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct PlantRootsJs {
    /// "tf", "tf-matrix", "zpk" or "ss".
    form: &'static str,
    editable: bool,
    continuous: bool,
    outputs: usize,
    inputs: usize,
    first_control: usize,
    output: usize,
    input: usize,
    zeros: Vec<Complex>,
    poles: Vec<Complex>,
    gain: f64,
    /// The gains the two locks hold (`GainLock::Dc`, `GainLock::HighFrequency`).
    dc_gain: f64,
    high_frequency_gain: f64,
    /// The discretised channel's roots (the same as above for a discrete G); empty when
    /// the channel has no realisation.
    discrete_zeros: Vec<Complex>,
    discrete_poles: Vec<Complex>,
    realisable: bool,
}

fn complexes(roots: &[c64]) -> Vec<Complex> {
    roots.iter().copied().map(Complex::from).collect()
}

impl From<ChannelRoots> for PlantRootsJs {
    fn from(g: ChannelRoots) -> Self {
        let (discrete_poles, discrete_zeros) = g.discrete.clone().unwrap_or_default();
        PlantRootsJs {
            form: match g.form {
                PlantForm::Tf => "tf",
                PlantForm::TfMatrix => "tf-matrix",
                PlantForm::Zpk => "zpk",
                PlantForm::StateSpace => "ss",
            },
            editable: g.form.editable(),
            continuous: !g.zpk.domain.is_discrete(),
            outputs: g.outputs,
            inputs: g.inputs,
            first_control: g.first_control,
            output: g.channel.output,
            input: g.channel.input,
            zeros: complexes(&g.zpk.zeros),
            poles: complexes(&g.zpk.poles),
            gain: g.zpk.gain,
            dc_gain: g.zpk.gain_at(GainLock::Dc),
            high_frequency_gain: g.zpk.gain_at(GainLock::HighFrequency),
            realisable: g.discrete.is_some(),
            discrete_zeros: complexes(&discrete_zeros),
            discrete_poles: complexes(&discrete_poles),
        }
    }
}

/// The poles and zeros of one channel of `setup`'s G (a design's `setup` object) at the
/// sample time `ts`; `channel` `{output, input}` or `null` for the first output and the
/// first control input. Returns [`PlantRootsJs`]'s fields; an `Error` with `field` when
/// G cannot be read.
#[wasm_bindgen(js_name = plantRoots)]
pub fn plant_roots(setup: JsValue, ts: f64, channel: JsValue) -> Result<JsValue, JsValue> {
    let setup: Value = from_js(setup, "setup", "a setup object {\"kind\", \"G\", …}")?;
    let channel: Option<ChannelJs> = from_js(channel, "channel", "a channel {output, input} or null")?;
    let g = plant_roots::channel_roots(&setup, ts, channel.map(Channel::from)).map_err(|e| js_error(&e, true))?;
    to_js(&PlantRootsJs::from(g))
}

/// The moved roots and the gain to hold: `{zeros: [{re, im}], poles, lock: "dc" | "high",
/// value}` (each complex root with its conjugate).
#[derive(Deserialize)]
struct MovedJs {
    zeros: Vec<Complex>,
    poles: Vec<Complex>,
    lock: String,
    value: f64,
}

/// `setup`'s G (its `"G"` value, in the form it was given in) with the channel's roots
/// replaced by `moved` ([`MovedJs`]), the gain chosen so that the lock holds its value.
#[wasm_bindgen(js_name = plantWithRoots)]
pub fn plant_with_roots(setup: JsValue, ts: f64, channel: JsValue, moved: JsValue) -> Result<JsValue, JsValue> {
    let setup: Value = from_js(setup, "setup", "a setup object {\"kind\", \"G\", …}")?;
    let channel: ChannelJs = from_js(channel, "channel", "a channel {output, input}")?;
    let moved: MovedJs = from_js(moved, "moved", "the moved roots {zeros, poles, lock, value}")?;
    let lock = if moved.lock == "high" { GainLock::HighFrequency } else { GainLock::Dc };
    let roots = |list: &[Complex]| list.iter().map(|r| c64::new(r.re, r.im)).collect::<Vec<_>>();
    let g = plant_roots::with_roots(
        &setup,
        ts,
        channel.into(),
        (roots(&moved.zeros), roots(&moved.poles)),
        lock,
        moved.value,
    )
    .map_err(|e| js_error(&e, true))?;
    to_js(&g)
}
