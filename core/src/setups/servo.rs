//! The servo formulation of preview tracking (Katayama et al. 1985; the ZMP preview
//! control of Kajita et al. 2003): integral action from weighting the control's
//! increments, stated in Fig. 1.5's form by augmenting the plant.
//!
//! G (x⁺ = Ax + Bu, zg = Cx, strictly proper, as many outputs as controls) is written in
//! its increments Δx(k) = x(k) − x(k−1), Δu(k) = u(k) − u(k−1), with the error state
//! ε(k) = zg(k) − r_d(k−1) against the tracked reference r_d:
//!
//! ```text
//! ε⁺  = ε + CA·Δx + CB·Δu − Δr_d        Δr_d(k) = r_d(k) − r_d(k−1), the previewed signal
//! Δx⁺ = A·Δx + B·Δu                     Δu, the control of the augmented plant
//! e   = zg − r_d = ε − Δr_d             the tracking error
//! z   = [We·e; Wx·Δx; Wu·Δu]            Qe = We'We, Qx = Wx'Wx, R = Wu'Wu
//! ```
//!
//! so the previewed input is the reference's increment (a previewed disturbance of
//! Fig. 1.5 entering the augmented plant) and the cost is Katayama's
//! Σ e'Qe e + Δx'Qx Δx + Δu'R Δu. Because the future increments beyond the preview are
//! zero in expectation, the controller assumes the reference holds its last previewed
//! value, as Katayama's does. The state is full information; the controller's summed
//! form u(k) = −Gi·Σᵢ≤ₖ e(i) − Gx·x(k) − Σⱼ Gp(j)·r_d(k + j) is [`ServoGains`].

use super::{GeneralisedSetup, ensure_discrete, ensure_square};
use crate::error::{Error, Result};
use crate::h2::FullInformation;
use crate::linalg::{Matrix, block, eye, max_abs, sub, zeros};
use crate::lti::{StateSpace, append};
use crate::preview::{Channels, Weights};

/// A servo tracking problem (module documentation).
#[derive(Debug, Clone)]
pub struct Servo {
    /// The discrete plant u → zg, strictly proper, square (dim zg = dim u).
    pub g: StateSpace,
    /// We, on the error e (p × p).
    pub we: StateSpace,
    /// Wx, on the state increment Δx (n × n); `None` leaves Δx unweighted (Qx = 0).
    pub wx: Option<StateSpace>,
    /// Wu, on the control increment Δu (m × m).
    pub wu: StateSpace,
}

impl Servo {
    fn check(&self, field: &str) -> Result<()> {
        let (n, p, m) = (self.g.order(), self.g.outputs(), self.g.inputs());
        ensure_discrete(&self.g, &format!("{field}.G"))?;
        if p != m {
            return Err(Error::input(
                format!("{field}.G"),
                format!("has {p} outputs and {m} inputs"),
                "the servo form tracks one output per control: give G as many outputs as inputs",
            ));
        }
        if max_abs(&self.g.d) != 0.0 {
            return Err(Error::input(
                format!("{field}.G"),
                "has a direct feedthrough (D ≠ 0)",
                "the servo form needs a strictly proper G (zg = Cx); add the actuator's lag or a sample of delay",
            ));
        }
        ensure_square(&self.we, &format!("{field}.We"), p, "one channel per output of G")?;
        if let Some(wx) = &self.wx {
            ensure_square(wx, &format!("{field}.Wx"), n, "one channel per state of G")?;
        }
        ensure_square(&self.wu, &format!("{field}.Wu"), m, "one channel per control")
    }

    /// The augmented plant of the module documentation: inputs `[Δr_d, Δu]` (no w),
    /// outputs `[e; Δx; Δu]` before weighting (`Δx` only when Wx is given), state `[ε; Δx]`.
    pub fn generalised(&self, field: &str) -> Result<GeneralisedSetup> {
        self.check(field)?;
        let g = &self.g;
        let (n, p) = (g.order(), g.outputs());
        let (ca, cb) = (&g.c * &g.a, &g.c * &g.b);
        let a = block(&[&[&eye(p), &ca], &[&zeros(n, p), &g.a]]);
        let b = block(&[&[&-eye(p), &cb], &[&zeros(n, p), &g.b]]);
        let nx = if self.wx.is_some() { n } else { 0 };
        let c = block(&[
            &[&eye(p), &zeros(p, n)],
            &[&zeros(nx, p), &sub(&eye(n), 0, 0, nx, n)],
            &[&zeros(p, p), &zeros(p, n)],
        ]);
        let d = block(&[&[&-eye(p), &zeros(p, p)], &[&zeros(nx, p), &zeros(nx, p)], &[&zeros(p, p), &eye(p)]]);
        let plant = StateSpace::named("servo plant", a, b, c, d, g.domain)?;
        let channels = Channels { r: p, w: 0, u: p, z: 2 * p + nx, y: 0 };
        let mut wz = vec![&self.we];
        wz.extend(self.wx.as_ref());
        wz.push(&self.wu);
        let weights = Weights { wz: Some(append(&wz)?), wr: None, ww: None };
        Ok(GeneralisedSetup { plant, channels, weights })
    }
}

/// The servo controller in its summed form (Katayama et al. 1985, Kajita et al. 2003):
/// `u(k) = −Gi·Σᵢ≤ₖ e(i) − Gx·x(k) − Σⱼ₌₁..N Gp(j)·r_d(k + j)`, e = zg − r_d.
#[derive(Debug, Clone)]
pub struct ServoGains {
    /// Gi (m × p), on the summed error.
    pub integral: Matrix,
    /// Gx (m × n), on the plant's state.
    pub state: Matrix,
    /// Gp(1) … Gp(N), each m × p.
    pub preview: Vec<Matrix>,
}

impl ServoGains {
    /// The summed form of the full-information gains of the augmented plant, whose
    /// control is Δu(k) = F2g·[ε; Δx] + Σⱼ F2p,j·Δr_d(k + j) + F0r·Δr_d(k + N) (Corollary
    /// 4.3; Wr = I, so η_r is the newest increment). Writing ε = e + Δr_d(k) and summing
    /// over time gives Gi = −F2g on ε, Gx = −F2g on Δx, Gp(j) = −F2p,j (j < N),
    /// Gp(N) = −F0r; and F2p,0, the gain on Δr_d(k) itself, must be Gi, which is checked.
    pub fn from_full_information(fi: &FullInformation, p: usize) -> Result<Self> {
        Self::from_gain(&fi.gain(), p, fi.preview)
    }

    /// As [`ServoGains::from_full_information`], from the gain `[F2g, F2p, F0r]` on
    /// `[ε; Δx; x_p; η_r]` of preview length `n` (the servo plant has no w and Wr = I).
    pub fn from_gain(gain: &Matrix, p: usize, n: usize) -> Result<Self> {
        let (m, cols) = (gain.nrows(), gain.ncols());
        if cols < (n + 2) * p {
            return Err(Error::numerical("servo gains", format!("a gain with {cols} columns is not a servo design's")));
        }
        let ng = cols - (n + 1) * p;
        let columns = |c0: usize, w: usize| sub(gain, 0, c0, m, w);
        let integral = -columns(0, p);
        let state = -columns(p, ng - p);
        let tap = |j: usize| columns(ng + j * p, p);
        let mismatch = max_abs(&(&tap(0) - &integral));
        if !(mismatch <= 1e-8 * (1.0 + max_abs(&integral))) {
            return Err(Error::numerical(
                "servo gains",
                format!("the gain on the current reference increment differs from Gi by {mismatch:.3e}"),
            ));
        }
        let preview = (1..=n).map(|j| -tap(j)).collect();
        Ok(ServoGains { integral, state, preview })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::{from_row_slice, to_rows};
    use crate::lti::TimeDomain;
    use crate::setups::scalar_gain;

    const TS: TimeDomain = TimeDomain::Discrete { ts: 0.1 };

    fn one(v: f64) -> Matrix {
        from_row_slice(1, 1, &[v])
    }

    /// x⁺ = 0.5x + 2u, zg = 3x, with Wx: the matrices written out by hand.
    #[test]
    fn plant_matches_the_hand_derivation() {
        let g = StateSpace::new(one(0.5), one(2.0), one(3.0), one(0.0), TS).unwrap();
        let setup =
            Servo { g, we: scalar_gain(1.0, 1, TS), wx: Some(scalar_gain(0.5, 1, TS)), wu: scalar_gain(0.1, 1, TS) };
        let s = setup.generalised("setup").unwrap();
        assert_eq!(s.channels, Channels { r: 1, w: 0, u: 1, z: 3, y: 0 });
        // ε⁺ = ε + 1.5Δx + 6Δu − Δr; Δx⁺ = 0.5Δx + 2Δu.
        assert_eq!(to_rows(s.plant.a.as_ref()), vec![vec![1.0, 1.5], vec![0.0, 0.5]]);
        assert_eq!(to_rows(s.plant.b.as_ref()), vec![vec![-1.0, 6.0], vec![0.0, 2.0]]);
        // [e; Δx; Δu] = [ε − Δr; Δx; Δu].
        assert_eq!(to_rows(s.plant.c.as_ref()), vec![vec![1.0, 0.0], vec![0.0, 1.0], vec![0.0, 0.0]]);
        assert_eq!(to_rows(s.plant.d.as_ref()), vec![vec![-1.0, 0.0], vec![0.0, 0.0], vec![0.0, 1.0]]);
        let without = Servo { wx: None, ..setup.clone() }.generalised("setup").unwrap();
        assert_eq!(without.channels.z, 2, "no Δx rows without Wx");
    }

    #[test]
    fn improper_or_non_square_plants_name_the_fix() {
        let w = scalar_gain(1.0, 1, TS);
        let direct = StateSpace::new(one(0.5), one(1.0), one(1.0), one(0.2), TS).unwrap();
        let err = Servo { g: direct, we: w.clone(), wx: None, wu: w.clone() }.generalised("setup").unwrap_err();
        assert!(err.to_string().contains("strictly proper"), "{err}");
        let wide = StateSpace::new(one(0.5), from_row_slice(1, 2, &[1.0, 1.0]), one(1.0), zeros(1, 2), TS).unwrap();
        let err = Servo { g: wide, we: w.clone(), wx: None, wu: w }.generalised("setup").unwrap_err();
        assert!(err.to_string().starts_with("setup.G"), "{err}");
    }
}
