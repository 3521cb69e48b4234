//! The page preset format, `www/presets/<name>.json`: one typed owner for what the page
//! loads, the generator writes and the tests read.
//!
//! ```text
//! {"name": "…", "description": "…",
//!  "design": {…},            // the `preview synth` design (docs/cli.md)
//!  "steps": [0, 10, 20],     // the previews N of the step-response chart
//!  "simulation": {"kind": "reference" | "rig" | "walk", …}   // what Play runs, or
//!  "recording": {"kind": "bicycle", …},                      // a run recorded offline
//!  "walkthrough": ["…"],     // optional: the design in steps, as text
//!  "runs": {…}}              // optional: the `preview scenario` numbers of the design
//! ```

use super::bicycle_run::BicycleRun;
use crate::error::{Error, Result};
use crate::view::simulation::Simulation;
use serde::{Deserialize, Serialize};
use serde_json::Value;

/// A run recorded offline, which the page plays back instead of simulating, tagged by
/// `kind`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum RecordedRun {
    /// The nonlinear bicycle under its gain schedule (thesis §9.9).
    Bicycle(BicycleRun),
}

/// One page preset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Preset {
    /// The menu label.
    pub name: String,
    /// What the preset shows, with its thesis section.
    pub description: String,
    /// The `preview synth` design JSON, read by [`crate::design::Design::from_value`].
    pub design: Value,
    /// The previews N of the page's step-response chart.
    pub steps: Vec<usize>,
    /// What Play simulates (absent for a recorded run).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub simulation: Option<Simulation>,
    /// What Play plays back (absent for a simulation).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub recording: Option<RecordedRun>,
    /// The design in steps, as text (the page lists them under the description).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub walkthrough: Vec<String>,
    /// What `preview scenario` prints for the preset's design, for reference.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub runs: Option<Value>,
}

impl Preset {
    /// Reads a preset file's text; the error names the file's field and the fix.
    pub fn from_json(text: &str) -> Result<Self> {
        let preset: Preset = serde_json::from_str(text).map_err(|e| {
            Error::input("preset", format!("is not a page preset ({e})"), "write the preset format of docs/presets.md")
        })?;
        preset.validate()?;
        Ok(preset)
    }

    /// An error naming the field unless Play has exactly one thing to show.
    pub fn validate(&self) -> Result<()> {
        match (&self.simulation, &self.recording) {
            (Some(_), Some(_)) => Err(Error::input(
                "recording",
                "is given beside a simulation",
                "give either a simulation or a recording",
            )),
            (None, None) => Err(Error::input(
                "simulation",
                "is missing (and there is no recording)",
                "give the simulation Play runs, e.g. {\"kind\": \"reference\", …}",
            )),
            (None, Some(RecordedRun::Bicycle(run))) => run.validate(),
            (Some(_), None) => Ok(()),
        }
    }

    /// The file's text: JSON indented by two spaces, with each list of numbers on one
    /// line (a matrix row, a series), and a final newline.
    pub fn to_json(&self) -> Result<String> {
        let value = serde_json::to_value(self)
            .map_err(|e| Error::numerical("the preset", format!("does not serialise ({e})")))?;
        let mut text = String::new();
        write_json(&value, 0, &mut text);
        Ok(text + "\n")
    }
}

/// Appends `value` at nesting depth `depth` to `out`: objects and lists one entry a line,
/// except lists of numbers, which stay on one line.
fn write_json(value: &Value, depth: usize, out: &mut String) {
    let indent = |depth: usize| "  ".repeat(depth);
    let entries: Vec<(Option<&String>, &Value)> = match value {
        Value::Array(items) if items.iter().all(Value::is_number) => {
            let numbers: Vec<String> = items.iter().map(Value::to_string).collect();
            return out.push_str(&format!("[{}]", numbers.join(", ")));
        }
        Value::Array(items) => items.iter().map(|v| (None, v)).collect(),
        Value::Object(map) if !map.is_empty() => map.iter().map(|(k, v)| (Some(k), v)).collect(),
        _ => return out.push_str(&value.to_string()),
    };
    let (open, close) = if value.is_object() { ('{', '}') } else { ('[', ']') };
    out.push(open);
    for (i, (key, item)) in entries.iter().enumerate() {
        out.push_str(if i == 0 { "\n" } else { ",\n" });
        out.push_str(&indent(depth + 1));
        if let Some(key) = key {
            out.push_str(&Value::String(key.to_string()).to_string());
            out.push_str(": ");
        }
        write_json(item, depth + 1, out);
    }
    out.push('\n');
    out.push_str(&indent(depth));
    out.push(close);
}
