//! The plant-sized H2 estimator of Lemma 4.8 (thesis §4.3.2).
//!
//! The estimation DARE (4.32) of the augmented plant has the solution Y = diag(Yg, 0)
//! with Yg from the ng-sized DARE (4.38), because the controller knows the shift register
//! and reconstructs η_r and x_r exactly through Wr⁻¹. With no measurement y (feedforward,
//! Lemma 4.12) the same holds with Yg the open-loop state covariance of w, which exists
//! when Ag is stable; the estimator gain L2g is then empty.

use crate::error::{Assumption, Error, Result};
use crate::linalg::{Matrix, spectral_radius, transpose, zeros};
use crate::preview::PlantPartitions;
use crate::riccati::{Dare, SolutionReport, solve_stein};

/// The plant-sized estimator of Lemma 4.8.
#[derive(Debug, Clone)]
pub struct Estimator {
    /// Yg, the stabilising solution of (4.38) (open-loop covariance when q = 0).
    pub yg: Matrix,
    /// S̄g = D21gw D21gw' + C2g Yg C2g' (q × q).
    pub s_bar_g: Matrix,
    /// L2g = −(Ag Yg C2g' + B1gw D21gw') S̄g⁻¹ (ng × q).
    pub l2g: Matrix,
    /// The DARE solution's diagnostics and condition estimate (`None` without y).
    pub report: Option<SolutionReport>,
}

impl Estimator {
    /// Solves the estimation problem of G: the DARE (4.38) when there is a measurement,
    /// the Lyapunov equation Yg = Ag Yg Ag' + B1gw B1gw' when there is none (§4.4).
    pub fn solve(p: &PlantPartitions) -> Result<Self> {
        let (ng, q) = (p.ag.nrows(), p.c2g.nrows());
        let bbt = &p.b1gw * transpose(&p.b1gw);
        if q == 0 {
            let rho = spectral_radius(&p.ag)?;
            if rho >= 1.0 {
                return Err(Error::Assumption {
                    assumption: Assumption::A4,
                    detail: format!(
                        "with no measurement y (feedforward, Lemma 4.12) the plant G must be stable, but it has a pole of modulus {rho:.6}"
                    ),
                });
            }
            let yg = solve_stein(&transpose(&p.ag), &bbt, "open-loop covariance of w (feedforward, §4.4)")?.x;
            return Ok(Estimator { yg, s_bar_g: zeros(0, 0), l2g: zeros(ng, 0), report: None });
        }
        let d21t = transpose(&p.d21gw);
        let (at, ct) = (transpose(&p.ag), transpose(&p.c2g));
        let r = &p.d21gw * &d21t;
        let l = &p.d21gw * transpose(&p.b1gw);
        let dare = Dare { a: &at, b: &ct, q: &bbt, r: &r, l: &l };
        let sol = dare.solve(
            "H2 estimation DARE (4.38) of the plant G (it needs (A4g) (Ag, C2g) detectable and (A6g) no zeros from w to y on the unit circle)",
        )?;
        let report = Some(dare.report("H2 estimation DARE (4.38)", &sol));
        Ok(Estimator { yg: sol.x, s_bar_g: sol.r_bar, l2g: -transpose(&sol.gain), report })
    }
}
