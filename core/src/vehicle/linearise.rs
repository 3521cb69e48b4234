//! The family of discrete linearisations Σ of §9.6 and its yaw-independent form Σt.
//!
//! About a trim (x̄_b, ū) with ρ̄ = 0 the plant (9.3)–(9.5) linearises to
//!
//!   δẋ_b = A_b δx_b + B_b δu,   δψ̇ = e_ρ' δx_b,   δṗ = T(ψ̄) δv + T(ψ̄ + π/2) v̄ δψ,
//!
//! and with δp_t = T(ψ̄)⁻¹ δp (and the same for δr, δe, δx_p) the rotation drops out:
//! δṗ_t = δv + T(π/2) v̄ δψ. Sampling with a zero-order hold at Ts gives Σt,
//!
//!   qδx_b = A_b δx_b + B_2b δu,  qδψ = A_ψb δx_b + δψ,  qδp_t = A_eb δx_b + T(π/2) A_eψ δψ + δp_t,
//!
//! the form printed in §9.6 (the blocks are read off the sampled matrices). Σ for any ψ̄
//! follows by rotating δp_t back; only Σt is needed for the design (§9.7).

use super::{Trim, VehicleModel, check_model, rotation};
use crate::error::{Error, Result};
use crate::linalg::convert::from_nalgebra;
use crate::linalg::{Matrix, block, eye, zeros};
use crate::lti::{DiscretisationMethod, StateSpace, TimeDomain};
use crate::preview::{Channels, PreviewProblem};
use nalgebra::{DMatrix, Vector2};
use std::f64::consts::FRAC_PI_2;

/// Σt at one trim: x_g = [δx_b; δψ; δp_t], input δu, sample time Ts.
#[derive(Debug, Clone)]
pub struct SigmaT {
    pub trim: Trim,
    /// The sampled A_g (ng × ng, ng = dim x_b + 3).
    pub a_g: Matrix,
    /// The sampled B_2g (ng × m).
    pub b_2g: Matrix,
    pub ts: f64,
}

/// The tracking weights of Fig. 9.4: z = [W1 δe_t; W2 δu].
#[derive(Debug, Clone)]
pub struct TrackingWeights {
    /// W1 (2 × 2) on the position error.
    pub w1: Matrix,
    /// W2 (m × m) on the control.
    pub w2: Matrix,
}

impl TrackingWeights {
    /// The weights printed in §9.9.3, W1 = diag(100, 100), W2 = diag(30, 0.2, 1.5) for
    /// u = [T_d, T_δ, T_φ], read in SI units: position error in metres, torques in N m.
    /// So read, the drive weight 30 makes the H2 optimum trade metres of along-track lag
    /// for drive torque (braking from 10 m/s needs ≈ 120 N m at the rear wheel, costed at
    /// 30 per N m against 100 per metre of error), and the bicycle leaves the linear
    /// range in the first bend of the chicane; [`TrackingWeights::bicycle`] is what the
    /// scenarios use.
    pub fn thesis_printed() -> Self {
        TrackingWeights { w1: diag(&[100.0, 100.0]), w2: diag(&[30.0, 0.2, 1.5]) }
    }

    /// The weights the bicycle scenarios use: the printed matrices with the position
    /// error counted in millimetres, W1 = 100 per mm, W2 = diag(30, 0.2, 1.5) per N m.
    ///
    /// This is a tuning, not a reading the thesis supports: App. C's Autosim model has
    /// its lengths in metres (R_rw = 0.3) and its three inputs in "F*L" (N m), and §9.9.4
    /// reports errors of "a few centimetres", not millimetres. The printed weights read
    /// in SI lose the chicane ([`TrackingWeights::thesis_printed`]); W1 and W2 fix the
    /// controller only through their ratio, and this one common factor of 1000 between
    /// them keeps every ratio inside W1 and inside W2 as printed. With it the multibody
    /// bicycle follows the braking plan and tracks the chicane and the curvature path
    /// within 13 mm and φ_max + 1° of roll, with up to ≈ 150 N m of lean and 17 N m of
    /// steer torque (docs/bicycle.md); the tight chicane is lost.
    ///
    /// Stored scaled by 1/1000 (W1 = diag(100, 100) per metre, W2 = diag(0.03, 2e-4,
    /// 1.5e-3) per N m): a common factor on z leaves the H2-optimal controller
    /// unchanged, and the unscaled form (W1 = 1e5 per metre) trips the regulator's
    /// unit-circle rank test (assumption A3) on the position integrators.
    pub fn bicycle() -> Self {
        let printed = [30.0, 0.2, 1.5];
        TrackingWeights { w1: diag(&[100.0, 100.0]), w2: diag(&printed.map(|w| w / MILLIMETRES_PER_METRE)) }
    }
}

/// The factor between W1 and W2 of [`TrackingWeights::bicycle`]: millimetres per metre.
const MILLIMETRES_PER_METRE: f64 = 1000.0;

/// A diagonal matrix.
pub fn diag(values: &[f64]) -> Matrix {
    Matrix::from_fn(values.len(), values.len(), |i, j| if i == j { values[i] } else { 0.0 })
}

impl SigmaT {
    /// Linearises `model` about `trim` and samples it with a zero-order hold at `ts`.
    pub fn new<M: VehicleModel + ?Sized>(model: &M, trim: &Trim, ts: f64) -> Result<Self> {
        check_model(model)?;
        let n = model.states();
        let rho = model.yaw_rate_index();
        if trim.x_b.len() != n || trim.u.len() != model.inputs() {
            return Err(Error::dimension(
                "vehicle trim",
                format!("x_b of {n}, u of {}", model.inputs()),
                format!("x_b of {}, u of {}", trim.x_b.len(), trim.u.len()),
                "build the trim with the model's straight_trim",
            ));
        }
        if trim.x_b[rho] != 0.0 {
            return Err(Error::input(
                "vehicle trim",
                format!("has yaw rate ρ̄ = {} rad/s", trim.x_b[rho]),
                "design about straight-running trims (ρ̄ = 0), as §9.9.3 does",
            ));
        }
        let (a_b, b_b) = model.jacobians(trim)?;
        let [f, l] = model.velocity_indices();
        let v_bar = Vector2::new(trim.x_b[f], trim.x_b[l]);
        let turned = rotation(FRAC_PI_2) * v_bar;
        let mut a = DMatrix::zeros(n + 3, n + 3);
        a.view_mut((0, 0), (n, n)).copy_from(&a_b);
        a[(n, rho)] = 1.0;
        a[(n + 1, f)] = 1.0;
        a[(n + 2, l)] = 1.0;
        a[(n + 1, n)] = turned[0];
        a[(n + 2, n)] = turned[1];
        let mut b = DMatrix::zeros(n + 3, model.inputs());
        b.view_mut((0, 0), (n, model.inputs())).copy_from(&b_b);
        let continuous = StateSpace::named(
            "vehicle linearisation",
            from_nalgebra(&a),
            from_nalgebra(&b),
            zeros(0, n + 3),
            zeros(0, model.inputs()),
            TimeDomain::Continuous,
        )?;
        let sampled = continuous.discretise(ts, DiscretisationMethod::ZeroOrderHold)?;
        Ok(SigmaT { trim: trim.clone(), a_g: sampled.a, b_2g: sampled.b, ts })
    }

    /// The order ng of Σt's plant state x_g.
    pub fn order(&self) -> usize {
        self.a_g.nrows()
    }

    /// The preview problem of Fig. 9.4 for preview length `n`: G with inputs
    /// [δr_t (2); δu], outputs z = [W1(δp_t − δr_t(k − N)); W2 δu], no w, full
    /// information, Wr = I.
    pub fn preview_problem(&self, weights: &TrackingWeights, n: usize) -> Result<PreviewProblem> {
        let ng = self.order();
        let m = self.b_2g.ncols();
        if weights.w1.nrows() != 2 || weights.w1.ncols() != 2 || weights.w2.nrows() != m || weights.w2.ncols() != m {
            return Err(Error::dimension(
                "tracking weights",
                format!("W1 2×2 and W2 {m}×{m}"),
                format!(
                    "W1 {}×{}, W2 {}×{}",
                    weights.w1.nrows(),
                    weights.w1.ncols(),
                    weights.w2.nrows(),
                    weights.w2.ncols()
                ),
                "weight the two position errors with W1 and every input with W2",
            ));
        }
        let position = block(&[&[&zeros(2, ng - 2), &eye(2)]]);
        let c1 = block(&[&[&(&weights.w1 * &position)], &[&zeros(m, ng)]]);
        let d = block(&[&[&(-&weights.w1), &zeros(2, m)], &[&zeros(m, 2), &weights.w2]]);
        let b = block(&[&[&zeros(ng, 2), &self.b_2g]]);
        let g = StateSpace::named("vehicle Σt", self.a_g.clone(), b, c1, d, TimeDomain::Discrete { ts: self.ts })?;
        let channels = Channels { r: 2, w: 0, u: m, z: 2 + m, y: 0 };
        PreviewProblem::new(g, channels, StateSpace::gain(eye(2), TimeDomain::Discrete { ts: self.ts }), n)
    }
}
