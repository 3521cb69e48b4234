//! Track-rod force control by H2 output-feedback preview (thesis §10.2, Fig. 10.6,
//! Table 10.4): the linear-motor currents u track the previewed track-rod force demands r
//! while the existing PID holds the rotary motor.
//!
//! The generalised plant, built on Gc (inputs [IMotorl, IMotorr, θd], outputs
//! [Ftl, Ftr, xl, xr]) of [`closed_loop`](super::closed_loop):
//!
//! ```text
//! inputs  [r (2): demanded Ftl, Ftr;  w (8): wr = θd, wd (2), wy (5);  u (2): currents]
//! z1 = Φr − [Ftl; Ftr]                      (weighted by Wze)
//! z2 = u                                    (weighted by Wzu)
//! y  = [xl; xr; Ftl; Ftr; θd] + wy          (Table 10.4: positions, forces, demanded angle)
//! Gc is driven by [u + wd; θd = wr]
//! ```
//!
//! Weights (§10.2.2, as read from the garbled print; each checked against its
//! described role in the tests of `core/tests/rig_designs.rs`):
//! - Wwr = 5.1015e-5/((z−0.01)²(z−0.99)²): the rotary demand, a double pole at 0.99
//!   (1.6 Hz corner) with DC gain 0.52 rad — "the spectrum of the steering angle demand".
//! - Wwd = 0.0503(z+3.57)(z+0.256)/(z²−1.823z+0.837) on each motor: the input
//!   disturbance standing for model error (force ripple), DC gain 20.6 A falling to
//!   0.026 A at Nyquist — "mostly low frequency" (§10.2.2).
//! - Wwy = diag(1e-3, 1e-3, 100, 100): white position noise of 1 mm and force noise of
//!   100 N. Table 10.4 also lists the demanded rotary angle among the measurements but
//!   Wwy has no entry for it; a noise-free θd would make D21 rank deficient, which the
//!   H2 output-feedback solution (assumption A5) excludes, so we give it a 1e-3 rad
//!   (0.06°) noise of its own ([`ROTARY_DEMAND_NOISE`]): our one addition.
//! - Wze = 1/(z−0.999): large at very low frequency (DC gain 1000) — "ensuring good DC
//!   tracking" — but only partly "flat for moderate-to-high frequencies": it falls as
//!   1/ω from its 0.16 Hz corner (16 at 10 Hz, 1.6 at 100 Hz) and levels out only above
//!   ~100 Hz (0.5 at Nyquist). A numerator zero lost in the extraction would make it flat
//!   earlier; the print shows none, so we keep the printed reading.
//! - Wzu = 49800(z−1)²(z−0.9)/(z(z²−1.991z+0.9912)): zero at DC ("low frequency controls
//!   are not penalised"), rising through 2 Hz to ≈ 9.5e4 at Nyquist ("large at high
//!   frequencies").
//! - Wr: not printed for this problem; with N = 25 the preview is long enough that Wr
//!   does not affect the controller (Corollary 4.10, §10.3.2), so Wr = I.
//!
//! N = 25 at Ts = 1 ms (§10.2.2: "sufficient to achieve γ%,prev = 100.0 %").

use super::design::{RigDesign, transfer_function};
use super::model::{RigModel, Signal};
use super::pid::{RotaryPid, SAMPLE_TIME, closed_loop};
use crate::error::Result;
use crate::linalg::{Matrix, block, eye, from_row_slice, sub, zeros};
use crate::lti::{StateSpace, TimeDomain, append};
use crate::preview::Channels;

/// The preview length of §10.2.2.
pub const PREVIEW: usize = 25;
/// The noise weight on the measured rotary demand (rad), see the module documentation.
pub const ROTARY_DEMAND_NOISE: f64 = 1e-3;
/// The outputs of Gc used here.
pub const GC_OUTPUTS: [Signal; 4] =
    [Signal::LeftForce, Signal::RightForce, Signal::LeftPosition, Signal::RightPosition];
/// Signal sizes of the force-control problem.
pub const CHANNELS: Channels = Channels { r: 2, w: 8, u: 2, z: 4, y: 5 };

/// The printed filters of §10.2.2 as text (z-domain, Ts = 1 ms).
pub const WWR: &str = "5.1015e-5/((z-0.01)^2(z-0.99)^2)";
pub const WWD: &str = "0.0503(z+3.57)(z+0.256)/(z^2-1.823z+0.837)";
pub const WZE: &str = "1/(z-0.999)";
pub const WZU: &str = "49800(z-1)^2(z-0.9)/(z(z^2-1.991z+0.9912))";
/// The diagonal of Wwy: position noise (m), force noise (N); then [`ROTARY_DEMAND_NOISE`].
pub const WWY: [f64; 4] = [1e-3, 1e-3, 100.0, 100.0];

/// The shaping filters of Fig. 10.6 as discrete systems.
#[derive(Debug, Clone)]
pub struct ForceWeights {
    pub wwr: StateSpace,
    pub wwd: StateSpace,
    pub we: StateSpace,
    pub wu: StateSpace,
}

impl ForceWeights {
    /// The filters of §10.2.2.
    pub fn thesis() -> Result<Self> {
        Ok(ForceWeights {
            wwr: transfer_function(WWR)?,
            wwd: transfer_function(WWD)?,
            we: transfer_function(WZE)?,
            wu: transfer_function(WZU)?,
        })
    }

    /// Wz = diag(We, We, Wu, Wu).
    pub fn wz(&self) -> Result<StateSpace> {
        append(&[&self.we, &self.we, &self.wu, &self.wu])
    }

    /// Ww = diag(Wwr, Wwd, Wwd, Wwy) with Wwy = diag(1e-3, 1e-3, 100, 100, 1e-3 rad).
    pub fn ww(&self) -> Result<StateSpace> {
        let domain = self.wwr.domain;
        let mut wwy = zeros(5, 5);
        for (i, v) in WWY.iter().chain([ROTARY_DEMAND_NOISE].iter()).enumerate() {
            wwy[(i, i)] = *v;
        }
        append(&[&self.wwr, &self.wwd, &self.wwd, &StateSpace::gain(wwy, domain)])
    }
}

/// The unweighted generalised plant of the module documentation from Gc
/// (inputs [IMotorl, IMotorr, θd], outputs [`GC_OUTPUTS`]).
pub fn generalised_plant(gc: &StateSpace) -> Result<StateSpace> {
    let n = gc.order();
    let cols = |m: &Matrix, c0: usize, nc: usize| sub(m, 0, c0, m.nrows(), nc);
    let rows = |m: &Matrix, r0: usize, nr: usize| sub(m, r0, 0, nr, m.ncols());
    let (bu, bth) = (cols(&gc.b, 0, 2), cols(&gc.b, 2, 1));
    let (cf, cx) = (rows(&gc.c, 0, 2), rows(&gc.c, 2, 2));
    let (df, dx) = (rows(&gc.d, 0, 2), rows(&gc.d, 2, 2));
    let (dfu, dfth, dxu, dxth) = (cols(&df, 0, 2), cols(&df, 2, 1), cols(&dx, 0, 2), cols(&dx, 2, 1));
    let noise = |first: usize, count: usize| {
        let mut m = zeros(count, 5);
        for i in 0..count {
            m[(i, first + i)] = 1.0;
        }
        m
    };
    let one = from_row_slice(1, 1, &[1.0]);
    // Columns: r (2) | wr (1) | wd (2) | wy (5) | u (2).
    let b = block(&[&[&zeros(n, 2), &bth, &bu, &zeros(n, 5), &bu]]);
    let c = block(&[&[&-&cf], &[&zeros(2, n)], &[&cx], &[&cf], &[&zeros(1, n)]]);
    let d = block(&[
        &[&eye(2), &-&dfth, &-&dfu, &zeros(2, 5), &-&dfu],
        &[&zeros(2, 2), &zeros(2, 1), &zeros(2, 2), &zeros(2, 5), &eye(2)],
        &[&zeros(2, 2), &dxth, &dxu, &noise(0, 2), &dxu],
        &[&zeros(2, 2), &dfth, &dfu, &block(&[&[&zeros(2, 2), &eye(2), &zeros(2, 1)]]), &dfu],
        &[&zeros(1, 2), &one, &zeros(1, 2), &noise(4, 1), &zeros(1, 2)],
    ]);
    StateSpace::named("force-control plant", gc.a.clone(), b, c, d, gc.domain)
}

/// Gc of the force problem: the thesis rig and PID at 1 ms with outputs [`GC_OUTPUTS`].
pub fn force_closed_loop() -> Result<StateSpace> {
    closed_loop(&RigModel::thesis(), &RotaryPid::thesis(), &GC_OUTPUTS, SAMPLE_TIME)
}

/// The §10.2 design: plant, weights, N = 25, H2, output feedback.
pub fn design() -> Result<RigDesign> {
    let gc = force_closed_loop()?;
    let weights = ForceWeights::thesis()?;
    let wr = StateSpace::gain(eye(CHANNELS.r), TimeDomain::Discrete { ts: SAMPLE_TIME });
    RigDesign::new(&generalised_plant(&gc)?, CHANNELS, Some(weights.wz()?), Some(weights.ww()?), wr, PREVIEW)
}
