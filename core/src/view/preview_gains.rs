//! The preview gains: how much the controller weighs the reference j samples ahead of
//! the one the plant is tracking, the curve preview-control papers print since Katayama
//! (1985) and Kajita (2003). They are K̄'s FIR taps on the shift register (Fig. 4.1):
//! tap j multiplies r(k − N + j), the reference j samples ahead of the plant's r(k − N).
//! For full-information H2 designs the taps are F2p of Corollary 4.3 (eq. 4.26); for
//! output feedback, and for H∞, they are the gains of K̄ (4.42) on the shift register.

use super::Series;
use crate::h2::PreviewController;
use serde::{Deserialize, Serialize};

/// One line of the chart: the taps from one previewed channel to one row of the FIR part.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GainLine {
    /// E.g. "u ← r" (SISO) or "u2 ← r1".
    pub label: String,
    /// The gain on r(k − N + j) for j = 0 … N − 1.
    pub gains: Series,
}

/// The preview gains of a controller against the samples ahead j = 0 … N − 1.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PreviewGains {
    pub ahead: Series,
    pub lines: Vec<GainLine>,
}

/// The preview gains of `k`, one line per FIR row and previewed channel. A K̄ given as a
/// state space feeds its taps to states as well as to u; those rows are labelled by
/// their index in K̄'s compact form.
pub fn preview_gains(k: &PreviewController) -> PreviewGains {
    let (rows, lr, n) = (k.fir.nrows(), k.previewed, k.preview);
    let to_u = rows == k.c.nrows();
    let name =
        |base: &str, i: usize, count: usize| if count == 1 { base.to_string() } else { format!("{base}{}", i + 1) };
    let mut lines = Vec::new();
    for row in 0..rows {
        for ch in 0..lr {
            let target = if to_u { name("u", row, rows) } else { format!("K̄ row {}", row + 1) };
            lines.push(GainLine {
                label: format!("{target} ← {}", name("r", ch, lr)),
                gains: Series((0..n).map(|j| k.fir[(row, j * lr + ch)]).collect()),
            });
        }
    }
    PreviewGains { ahead: Series((0..n).map(|j| j as f64).collect()), lines }
}
