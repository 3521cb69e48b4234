//! The preview gains: how much the controller weighs the reference j samples ahead of
//! the one the plant is tracking, the curve preview-control papers print since Katayama
//! (1985) and Kajita (2003). They are the direct gains of K̄ (4.42) from its window
//! `[r(k−N); …; r(k)]` to u(k): gain j multiplies r(k − N + j), the reference j samples
//! ahead of the plant's r(k − N), for j = 0 … N, so the newest sample r(k) (j = N) is
//! included. For full-information designs they are the blocks of the gain F on
//! `[x_p; η_r]` (F2p and F0r·Dr⁻¹ of Corollary 4.3, eq. 4.26, or of Algorithm 6.1 for
//! H∞); for output feedback they are K̄'s feedthrough on its window, which for H2 is
//! F2p and F0r·Dr⁻¹ again, with −L0y·D21gr on r(k − N) and the D22 loop shift (4.42).

use super::Series;
use crate::h2::PreviewController;
use serde::{Deserialize, Serialize};

/// One line of the chart: the gains from one previewed channel to one control.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GainLine {
    /// E.g. "u ← r" (SISO) or "u2 ← r1".
    pub label: String,
    /// The gain on r(k − N + j) for j = 0 … N.
    pub gains: Series,
}

/// The preview gains of a controller against the samples ahead j = 0 … N (empty for
/// N = 0, which previews nothing).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PreviewGains {
    pub ahead: Series,
    pub lines: Vec<GainLine>,
}

/// The preview gains of `k`, one line per control and previewed channel: the columns of
/// K̄'s feedthrough D̄ (4.42) on r(k − N) … r(k).
pub fn preview_gains(k: &PreviewController) -> PreviewGains {
    let (lr, n, q) = (k.previewed, k.preview, k.measurements);
    if n == 0 {
        return PreviewGains::default();
    }
    let d = k.state_space().d;
    let m = d.nrows();
    let name =
        |base: &str, i: usize, count: usize| if count == 1 { base.to_string() } else { format!("{base}{}", i + 1) };
    let mut lines = Vec::new();
    for row in 0..m {
        for ch in 0..lr {
            lines.push(GainLine {
                label: format!("{} ← {}", name("u", row, m), name("r", ch, lr)),
                gains: Series((0..=n).map(|j| d[(row, q + j * lr + ch)]).collect()),
            });
        }
    }
    PreviewGains { ahead: Series((0..=n).map(|j| j as f64).collect()), lines }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::{Design, Levels, Synthesis};
    use crate::linalg::Matrix;
    use crate::regulator::{h2_full_information, h2_output_feedback, hinf_full_information};

    /// Short enough that the gain on the newest sample is not negligible.
    const N: usize = 3;

    /// A discrete tracking design with two controls and two previewed channels, so that
    /// the rows and channels of the chart are told apart; Wr = I, so r(k) = η_r.
    fn design(norm: &str, information: &str) -> Design {
        Design::from_json(&format!(
            r#"{{ "Ts": 0.1, "preview": {N}, "norm": "{norm}", "information": "{information}",
                 "setup": {{ "kind": "tracking", "domain": "discrete",
                             "G": {{ "A": [[0.9, 0.2], [-0.1, 0.7]], "B": [[0.5, 0.0], [0.1, 0.4]],
                                     "C": [[1.0, 0.0], [0.3, 1.0]], "D": [[0, 0], [0, 0]] }},
                             "We": 1, "Wu": 0.3, "Wr": 1, "disturbance": 0.5, "noise": 0.2,
                             "measured": true }} }}"#
        ))
        .unwrap()
    }

    /// The chart's gains as an m × (N + 1)·lr matrix, column j·lr + ch on r(k − N + j).
    fn chart(d: &Design) -> Matrix {
        let k = Synthesis::of(d, Levels::AsAsked).unwrap().controller;
        let g = preview_gains(&k);
        assert_eq!(g.ahead.as_slice(), (0..=N).map(|j| j as f64).collect::<Vec<_>>().as_slice());
        let (m, lr) = (k.c.nrows(), k.previewed);
        assert_eq!(g.lines.len(), m * lr);
        Matrix::from_fn(m, (N + 1) * lr, |row, col| g.lines[row * lr + col % lr].gains.as_slice()[col / lr])
    }

    fn assert_close(got: &Matrix, want: &Matrix, tol: f64, what: &str) {
        let scale = crate::linalg::max_abs(want);
        let worst = crate::linalg::max_abs(&(got - want));
        let lr = want.ncols() / (N + 1);
        let newest = crate::linalg::max_abs(&crate::linalg::sub(want, 0, N * lr, want.nrows(), lr));
        assert!(newest > 1e-2 * scale, "{what}: the reference gain on r(k) is negligible, {newest:e} of {scale:e}");
        assert!(worst <= tol * scale, "{what}: the chart departs from the reference by {worst:e} of {scale:e}");
    }

    /// The brute-force full-information gain u = F_x·[x_g; x_p] + F_w·[η_r; w] on the
    /// augmented plant (Fig. 1.5 with the delay line as states, no Wr states) read as
    /// the gains on r(k − N) … r(k − 1) (the x_p columns) and r(k) = η_r.
    fn brute_force_window(fx: &Matrix, fw: &Matrix, ng: usize, lr: usize) -> Matrix {
        Matrix::from_fn(fx.nrows(), (N + 1) * lr, |i, c| if c < N * lr { fx[(i, ng + c)] } else { fw[(i, c - N * lr)] })
    }

    #[test]
    fn h2_full_information_gains_are_the_brute_force_gains_on_the_shift_register() {
        let d = design("h2", "full");
        let problem = d.to_problem().unwrap();
        let plant = problem.augmented().unwrap().generalised_plant().unwrap();
        let brute = h2_full_information(&plant).unwrap().gain;
        let want = brute_force_window(&brute.fx, &brute.fw, problem.g.order(), problem.channels.r);
        assert_close(&chart(&d), &want, 1e-8, "H2 full information");
    }

    /// Output feedback: the shift register is known to K̄, so by the separation principle
    /// its taps are the full-information gains on x_p (here L0y·D21gr = 0 and D22 = 0),
    /// and its gain on the measured r(k) is the brute-force output-feedback controller's
    /// feedthrough from r(k), whose filter has nothing to learn about the plant from it.
    #[test]
    fn h2_output_feedback_gains_are_the_brute_force_controllers() {
        let d = design("h2", "output");
        let problem = d.to_problem().unwrap();
        let plant = problem.augmented().unwrap().generalised_plant().unwrap();
        let brute = h2_output_feedback(&plant).unwrap();
        let (ng, lr, q) = (problem.g.order(), problem.channels.r, problem.channels.y);
        let fi = &brute.full_information.gain;
        let mut want = brute_force_window(&fi.fx, &fi.fw, ng, lr);
        for i in 0..want.nrows() {
            for ch in 0..lr {
                want[(i, N * lr + ch)] = brute.controller.d[(i, q + ch)];
            }
        }
        assert_close(&chart(&d), &want, 1e-7, "H2 output feedback");
    }

    /// H∞ full information (Algorithm 6.1) at a level above the optimum, against the
    /// brute-force central controller (6.5) at the same γ.
    #[test]
    fn hinf_full_information_gains_are_the_brute_force_central_gains() {
        let mut d = design("hinf", "full");
        d.gamma = None;
        let optimum = Synthesis::of(&d, Levels::AsAsked).unwrap().closed_loop_norm;
        let gamma = 1.5 * optimum;
        d.gamma = Some(gamma);
        let problem = d.to_problem().unwrap();
        let plant = problem.augmented().unwrap().generalised_plant().unwrap();
        let brute = hinf_full_information(&plant, gamma).unwrap().unwrap().gain;
        let want = brute_force_window(&brute.fx, &brute.fw, problem.g.order(), problem.channels.r);
        assert_close(&chart(&d), &want, 1e-6, "H∞ full information");
    }

    #[test]
    fn no_preview_no_gains() {
        let mut d = design("h2", "full");
        d.preview = 0;
        let k = Synthesis::of(&d, Levels::AsAsked).unwrap().controller;
        assert_eq!(preview_gains(&k), PreviewGains::default());
    }
}
