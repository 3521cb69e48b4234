//! A simulation trace: the samples the page's simulation chart draws, and their names.

use serde::{Deserialize, Serialize};

use super::series::Series;

/// Samples of a simulation: time (s), the plant's reference r_d, the output and u; and
/// optionally what they are (for the chart).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Trace {
    pub t: Series,
    pub r: Series,
    pub z: Series,
    pub u: Series,
    /// A second line in the upper panel (the walk's centre of mass), when not empty.
    #[serde(default, skip_serializing_if = "Series::is_empty")]
    pub extra: Series,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub labels: Option<TraceLabels>,
}

/// The names of a trace's series on the chart.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TraceLabels {
    /// Title of the upper panel (reference and output).
    pub title: String,
    pub reference: String,
    /// The output's line and the upper panel's axis.
    pub output: String,
    /// The lower panel's axis.
    pub control: String,
    /// The name of the upper panel's second line (`Trace::extra`).
    #[serde(default)]
    pub extra: String,
}

impl Default for TraceLabels {
    fn default() -> Self {
        TraceLabels {
            title: "Closed-loop simulation".into(),
            reference: "reference".into(),
            output: "output".into(),
            control: "u".into(),
            extra: String::new(),
        }
    }
}
