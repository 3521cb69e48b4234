//! Working units for the controls and measurements: every synthesis runs on the problem
//! with u = S_u·ũ and ỹ = S_y·y, S_u and S_y diagonal powers of two, and its controller
//! is brought back to the user's units exactly.
//!
//! The assumptions (A2) D12'D12 > 0 and (A5) D21D21' > 0 are rank decisions, and rank is
//! judged relative to the largest entry: with one control in newtons and another in
//! meganewtons, or one measurement in metres and another in micrometres, a problem of
//! full rank reads as rank-deficient, and D12'D12, whose entries square the ratio,
//! becomes singular to working precision. The scaling brings every control's column
//! [B2; D12] of G to within a factor √2 of the geometric mean of the controls' norms,
//! and every measurement's row [C2, D21] to within √2 of the geometric mean of the
//! measurements' and of r(k)'s (the controller measures both). A change of units scales such
//! a column or row as a whole, so the working problem, and with it those decisions and
//! the Riccati weights R = D12'D12 and S = D21D21', does not depend on the relative units
//! chosen. The common size is kept: the PBH tests weigh B2 and C2 against A, and a
//! control that acts through ordinary gains but is barely weighted (D12 ~ 1e-300) is not
//! blown up to the overflow range.
//! Norms and optimal levels do not change: z and the exogenous inputs are left as they
//! are, and a controller K̃ of the scaled problem is K = S_u·K̃·S_y of the original.
//! With powers of two, scaling and unscaling are exact.

use crate::h2::PreviewController;
use crate::linalg::Matrix;
use crate::lti::StateSpace;
use crate::preview::PreviewProblem;

/// The diagonals of S_u (one per control) and S_y (one per measurement).
#[derive(Debug, Clone, PartialEq)]
pub struct IoScaling {
    pub u: Vec<f64>,
    pub y: Vec<f64>,
}

impl IoScaling {
    /// S_u from G's control columns [B2g; D12; D22g] and S_y from its measurement rows
    /// [C2g, D21gr, D21gw, D22g] and Wr's rows [Cr, Dr]; a zero column or row keeps its
    /// unit.
    pub fn of(problem: &PreviewProblem) -> Self {
        let ch = problem.channels;
        let g = &problem.g;
        let (u0, y0) = (ch.r + ch.w, ch.z);
        let u: Vec<f64> = (0..ch.u).map(|j| column_norm(&g.b, u0 + j).hypot(column_norm(&g.d, u0 + j))).collect();
        let y: Vec<f64> = (0..ch.y).map(|i| row_norm(&g.c, y0 + i).hypot(row_norm(&g.d, y0 + i))).collect();
        // The controller also measures r(k) = Cr·x_r + Dr·η_r, in its own units: the
        // measurements are made comparable to it too.
        let wr = &problem.wr;
        let r: Vec<f64> = (0..ch.r).map(|i| row_norm(&wr.c, i).hypot(row_norm(&wr.d, i))).collect();
        let y_and_r = units(&[y, r].concat());
        IoScaling { u: units(&u), y: y_and_r[..ch.y].to_vec() }
    }

    /// The problem in the working units: G's u columns times S_u, its y rows times S_y.
    pub fn apply(&self, problem: &PreviewProblem) -> PreviewProblem {
        let ch = problem.channels;
        let (u0, y0) = (ch.r + ch.w, ch.z);
        let column = |j: usize| if j >= u0 { self.u[j - u0] } else { 1.0 };
        let row = |i: usize| if i >= y0 { self.y[i - y0] } else { 1.0 };
        let g = &problem.g;
        let g = StateSpace {
            a: g.a.clone(),
            b: Matrix::from_fn(g.b.nrows(), g.b.ncols(), |i, j| g.b[(i, j)] * column(j)),
            c: Matrix::from_fn(g.c.nrows(), g.c.ncols(), |i, j| g.c[(i, j)] * row(i)),
            d: Matrix::from_fn(g.d.nrows(), g.d.ncols(), |i, j| g.d[(i, j)] * row(i) * column(j)),
            domain: g.domain,
        };
        PreviewProblem { g, ..problem.clone() }
    }

    /// A gain onto ũ as one onto u: its rows times S_u.
    pub fn restore_gain(&self, gain: &Matrix) -> Matrix {
        Matrix::from_fn(gain.nrows(), gain.ncols(), |i, j| gain[(i, j)] * self.u[i])
    }

    /// A controller from `[ỹ; …]` to ũ as one from `[y; …]` to u: the first q input
    /// columns of B and D times S_y, the rows of C and D times S_u.
    pub fn restore_controller(&self, k: &StateSpace) -> StateSpace {
        StateSpace {
            a: k.a.clone(),
            b: self.measurement_columns(&k.b),
            c: self.restore_gain(&k.c),
            d: self.restore_gain(&self.measurement_columns(&k.d)),
            domain: k.domain,
        }
    }

    /// K̄ of a synthesis in the working units as K̄ in the user's (the same rule as
    /// [`IoScaling::restore_controller`]; the FIR taps act on r and are unchanged).
    pub fn restore_preview_controller(&self, k: &PreviewController) -> PreviewController {
        PreviewController {
            b: self.measurement_columns(&k.b),
            c: self.restore_gain(&k.c),
            d: self.restore_gain(&self.measurement_columns(&k.d)),
            ..k.clone()
        }
    }

    /// `m` with its first q columns (the measurements') times S_y.
    fn measurement_columns(&self, m: &Matrix) -> Matrix {
        let q = self.y.len();
        Matrix::from_fn(m.nrows(), m.ncols(), |i, j| if j < q { m[(i, j)] * self.y[j] } else { m[(i, j)] })
    }
}

/// For each norm the power of two that brings it to within a factor √2 of the
/// geometric mean of the nonzero norms (1 for a zero or non-finite norm): the channels
/// are made comparable to each other, and their common size, which the rank tests of
/// [A − λI, B2] weigh against A, is left as it is (a single control is never rescaled).
fn units(norms: &[f64]) -> Vec<f64> {
    let usable = |n: f64| n > 0.0 && n.is_finite();
    let logs: Vec<f64> = norms.iter().copied().filter(|&n| usable(n)).map(f64::log2).collect();
    let mean = logs.iter().sum::<f64>() / logs.len().max(1) as f64;
    norms.iter().map(|&n| if usable(n) { (mean - n.log2()).round().exp2() } else { 1.0 }).collect()
}

fn column_norm(m: &Matrix, j: usize) -> f64 {
    (0..m.nrows()).map(|i| m[(i, j)]).fold(0.0, f64::hypot)
}

fn row_norm(m: &Matrix, i: usize) -> f64 {
    (0..m.ncols()).map(|j| m[(i, j)]).fold(0.0, f64::hypot)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;
    use serde_json::json;

    /// A design whose second control acts and is weighted 2^20 times more than the first
    /// (column norms [B2; D12] √10 and √10·2^20) and whose one measurement is of order
    /// 1e-6.
    fn design() -> Design {
        Design::from_value(&json!({
            "Ts": 0.1, "preview": 2, "norm": "h2", "information": "output",
            "plant": {"A": [[0.5, 0.1], [0.0, 0.8]],
                      "B": [[1.0, 0.0, 1.0, 0.0], [0.0, 1.0, 0.0, 3145728.0]],
                      "C": [[1.0, 0.0], [0.0, 1.0], [1.0, 1.0], [0.0, 1e-6]],
                      "D": [[0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 3.0, 0.0], [0.0, 0.0, 0.0, 1048576.0],
                            [0.0, 1e-6, 0.0, 0.0]],
                      "inputs": {"r": 1, "w": 1, "u": 2}, "outputs": {"z": 3, "y": 1}}
        }))
        .unwrap()
    }

    #[test]
    fn control_columns_come_out_comparable() {
        let problem = design().to_problem().unwrap();
        let s = IoScaling::of(&problem);
        // The controls' norms have geometric mean 2^11.66; the measurement (norm 1.4e-6)
        // is brought within √2 of its geometric mean with r(k)'s (Wr = 1), 2^-9.7.
        assert_eq!(s, IoScaling { u: vec![2f64.powi(10), 2f64.powi(-10)], y: vec![2f64.powi(10)] });
        let scaled = s.apply(&problem);
        let mean = 10f64.sqrt().log2() + 10.0;
        for j in 2..4 {
            let norm = column_norm(&scaled.g.b, j).hypot(column_norm(&scaled.g.d, j));
            assert!((norm.log2() - mean).abs() <= 0.5, "control {j}: {norm}");
        }
        let p = scaled.partitions();
        // The r and w columns and the z rows are untouched.
        let original = problem.partitions();
        assert_eq!((p.b1gr.clone(), p.b1gw.clone(), p.c1g.clone()), (original.b1gr, original.b1gw, original.c1g));
    }

    /// Three controls and two measurements, each channel's norm a power of two set by one
    /// block: control 0 by B2 (2^8), control 1 by D12 (2^-4), control 2 by both (1 = |(0.6,
    /// 0.8)|); measurement 0 by C2 (2^6), measurement 1 by D21 (2^-6); Wr = 1. The r and
    /// w columns and the z rows have norms of their own, so a channel read from the
    /// wrong column or row changes the units.
    fn three_controls() -> PreviewProblem {
        Design::from_value(&json!({
            "Ts": 0.1, "preview": 1, "norm": "h2", "information": "output",
            "plant": {"A": [[0.5, 0.0], [0.0, 0.25]],
                      "B": [[3.0, 5.0, 256.0, 0.0, 0.6], [7.0, 0.0, 0.0, 0.0, 0.0]],
                      "C": [[9.0, 0.0], [0.0, 11.0], [64.0, 0.0], [0.0, 0.0]],
                      "D": [[0.0, 0.0, 0.0, 0.0, 0.8], [0.0, 0.0, 0.0, 0.0625, 0.0],
                            [0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.015625, 0.0, 0.0, 0.0]],
                      "inputs": {"r": 1, "w": 1, "u": 3}, "outputs": {"z": 2, "y": 2}}
        }))
        .unwrap()
        .to_problem()
        .unwrap()
    }

    #[test]
    fn each_channel_is_read_from_its_own_column_and_row() {
        let s = IoScaling::of(&three_controls());
        // Controls: log2 norms 8, −4, 0, mean 4/3: units 2^round(4/3 − 8) = 2^−7,
        // 2^round(4/3 + 4) = 2^5, 2^round(4/3) = 2. Measurements with r: log2 norms 6, −6
        // and 0, mean 0: units 2^−6 and 2^6.
        let p = |e: i32| 2f64.powi(e);
        assert_eq!(s, IoScaling { u: vec![p(-7), p(5), p(1)], y: vec![p(-6), p(6)] });
        // In the working units every control's column has norm 2 and every measurement's
        // row norm 1, exactly; the r and w columns and the z rows are as they were.
        let problem = three_controls();
        let g = s.apply(&problem).g;
        for j in 2..5 {
            assert_eq!(column_norm(&g.b, j).hypot(column_norm(&g.d, j)), 2.0, "control {}", j - 2);
        }
        for i in 2..4 {
            assert_eq!(row_norm(&g.c, i).hypot(row_norm(&g.d, i)), 1.0, "measurement {}", i - 2);
        }
        let kept = |m: &Matrix, rows: usize, cols: usize| Matrix::from_fn(rows, cols, |i, j| m[(i, j)]);
        assert_eq!(kept(&g.b, 2, 2), kept(&problem.g.b, 2, 2));
        assert_eq!(kept(&g.c, 2, 2), kept(&problem.g.c, 2, 2));
    }

    #[test]
    fn a_preview_controller_is_brought_back_like_a_state_space_one() {
        let s = IoScaling { u: vec![2.0, 0.5], y: vec![4.0] };
        let m = |r, c, v: &[f64]| crate::linalg::from_row_slice(r, c, v);
        let k = PreviewController {
            a: m(1, 1, &[0.5]),
            b: m(1, 2, &[1.0, 3.0]),
            c: m(2, 1, &[1.0, 1.0]),
            d: m(2, 2, &[1.0, 2.0, 3.0, 4.0]),
            fir: m(2, 1, &[5.0, 6.0]),
            measurements: 1,
            previewed: 1,
            preview: 1,
            domain: crate::lti::TimeDomain::Discrete { ts: 0.1 },
        };
        let back = s.restore_preview_controller(&k);
        assert_eq!(back.b, m(1, 2, &[4.0, 3.0]));
        assert_eq!(back.c, m(2, 1, &[2.0, 0.5]));
        assert_eq!(back.d, m(2, 2, &[8.0, 4.0, 6.0, 2.0]));
        assert_eq!((back.a, back.fir), (k.a, k.fir));
    }

    #[test]
    fn a_controller_is_brought_back_exactly() {
        let s = IoScaling { u: vec![2.0, 0.5], y: vec![4.0] };
        let m = |r, c, v: &[f64]| crate::linalg::from_row_slice(r, c, v);
        let domain = crate::lti::TimeDomain::Discrete { ts: 0.1 };
        let k = StateSpace::new(
            m(1, 1, &[0.5]),
            m(1, 2, &[1.0, 3.0]),
            m(2, 1, &[1.0, 1.0]),
            m(2, 2, &[1.0, 2.0, 3.0, 4.0]),
            domain,
        )
        .unwrap();
        let back = s.restore_controller(&k);
        assert_eq!(back.b, m(1, 2, &[4.0, 3.0]));
        assert_eq!(back.c, m(2, 1, &[2.0, 0.5]));
        assert_eq!(back.d, m(2, 2, &[8.0, 4.0, 6.0, 2.0]));
        assert_eq!(back.a, k.a);
    }

    #[test]
    fn channels_are_made_comparable_and_a_single_one_is_left_alone() {
        assert_eq!(units(&[3.0]), [1.0]);
        assert_eq!(units(&[1.0, 4.0]), [2.0, 0.5]);
        assert_eq!(units(&[0.0, 1.0, 4.0]), [1.0, 2.0, 0.5]);
        assert_eq!(units(&[f64::INFINITY, 1e-6, 1e6]), [1.0, 2f64.powi(20), 2f64.powi(-20)]);
    }
}
