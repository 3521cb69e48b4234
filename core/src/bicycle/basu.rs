//! The published nonlinear benchmark: Basu-Mandal, Chatterjee & Papadopoulos (2007),
//! "Hands-free circular motions of a benchmark bicycle", Proc. R. Soc. A 463, Table 1 —
//! a state of the Meijaard et al. (2007) benchmark bicycle far from upright (about 36°
//! of lean and 13° of steer) and the accelerations it implies, to 12–14 significant
//! figures.
//!
//! The paper's coordinates differ from [`super::multibody`]'s: (x, y, z) is the rear
//! wheel centre in axes (−x, y, −z) of ours (z up); θ is minus our yaw ψ, its ψ is
//! π/2 − φ (the rear wheel plane's angle from the ground), its φ is π − θ (the rear
//! frame's pitch), ψ_f = −δ, β_r = −β_R and β_f = −β_F.

use super::motion::{Contact, Dynamics, Loads, Solution};
use super::multibody::{DOF, Geometry, index};
use super::parameters::WhippleParameters;
use crate::error::Result;
use serde::Serialize;
use std::f64::consts::{FRAC_PI_2, PI};

/// A state in the paper's coordinates: [x, y, z, θ, ψ, φ, ψ_f, β_r, β_f].
pub type Coordinates = [f64; 9];

/// The names of the paper's coordinates, in the order of [`Coordinates`].
pub const NAMES: [&str; 9] = ["x", "y", "z", "theta", "psi", "phi", "psif", "betar", "betaf"];

/// Table 1's configuration and speeds.
pub const TABLE_1_STATE: (Coordinates, Coordinates) = (
    [0.0, 0.0, 0.2440472102925, 0.0, 0.9501292851472, 3.1257073014894, 0.2311385135743, 0.0, 0.0],
    [
        -2.8069345714545,
        -0.1480982396001,
        0.1058778746261,
        0.7830033527065,
        0.6068425835418,
        -0.0119185528069,
        0.4859824687093,
        8.9129896614890,
        8.0133620584155,
    ],
);

/// Table 1's accelerations.
pub const TABLE_1_ACCELERATIONS: Coordinates = [
    -0.5041626315047,
    -0.3449706619454,
    -1.4604528332980,
    0.8353281706379,
    -7.8555281128244,
    0.1205543897884,
    -4.6198904039403,
    1.8472554144217,
    2.4548072904550,
];

/// The output of `preview bicycle basu-mandal`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// The model's accelerations at Table 1's state, by coordinate name + "dd".
    pub accelerations: std::collections::BTreeMap<String, f64>,
    /// Table 1's accelerations.
    pub published: std::collections::BTreeMap<String, f64>,
    /// The model's speeds from the three independent ones (v_f, φ̇, δ̇) and the rolling
    /// constraints, against Table 1's nine (the largest difference, rad/s or m/s).
    pub max_speed_difference: f64,
    /// The model's pitch from the contact constraint minus Table 1's (rad).
    pub pitch_difference: f64,
    /// The fewest significant figures on which an acceleration agrees with Table 1.
    pub agreeing_digits: f64,
}

/// The solved benchmark bicycle at a state given in the paper's coordinates: the pitch
/// from the contact constraint and every speed from v_f, φ̇, δ̇ (our independent
/// speeds, taken from the given state).
pub fn solve(q: &Coordinates, qd: &Coordinates) -> Result<(Dynamics, Solution)> {
    let p = WhippleParameters::benchmark();
    let rr = p.rear_wheel.radius;
    let dynamics = Dynamics::new(Geometry::new(&p), Contact::rigid());
    let (psi, phi) = (-q[3], FRAC_PI_2 - q[4]);
    let (psi_d, phi_d) = (-qd[3], -qd[4]);
    let (sp, cp, sf, cf) = (psi.sin(), psi.cos(), phi.sin(), phi.cos());
    // Rear contact = rear wheel centre + r_R b₃, b₃ = (sin ψ sin φ, −cos ψ sin φ, cos φ).
    let mut ours = [0.0; DOF];
    ours[index::X] = -q[0] + rr * sp * sf;
    ours[index::Y] = q[1] - rr * cp * sf;
    ours[index::YAW] = psi;
    ours[index::ROLL] = phi;
    ours[index::PITCH] = PI - q[5];
    ours[index::STEER] = -q[6];
    ours[index::REAR_WHEEL] = -q[7];
    ours[index::FRONT_WHEEL] = -q[8];
    let xd = -qd[0] + rr * (cp * psi_d * sf + sp * cf * phi_d);
    let yd = qd[1] + rr * (sp * psi_d * sf - cp * cf * phi_d);
    let forward = cp * xd + sp * yd;
    let solution = dynamics.solve(&ours, &[forward, phi_d, -qd[6]], &Loads::default())?;
    Ok((dynamics, solution))
}

/// A solution's coordinates, speeds and accelerations in the paper's coordinates.
pub fn to_paper(dynamics: &Dynamics, s: &Solution) -> [Coordinates; 3] {
    let centre = dynamics.geometry.motion(&s.q, &s.u, &s.ud).bodies[0].centre;
    let angles = |v: &[f64; DOF], offset: [f64; 3]| {
        [
            offset[0] - v[index::YAW],
            offset[1] - v[index::ROLL],
            offset[2] - v[index::PITCH],
            -v[index::STEER],
            -v[index::REAR_WHEEL],
            -v[index::FRONT_WHEEL],
        ]
    };
    let assemble = |p: nalgebra::Vector3<f64>, a: [f64; 6]| [-p.x, p.y, -p.z, a[0], a[1], a[2], a[3], a[4], a[5]];
    [
        assemble(centre.value(), angles(&s.q, [0.0, FRAC_PI_2, PI])),
        assemble(centre.rate(), angles(&s.u, [0.0; 3])),
        assemble(centre.second(), angles(&s.ud, [0.0; 3])),
    ]
}

/// The model at Table 1's state against Table 1.
pub fn table_1() -> Result<Comparison> {
    let (q, qd) = TABLE_1_STATE;
    let (dynamics, solution) = solve(&q, &qd)?;
    let [ours_q, ours_qd, ours_qdd] = to_paper(&dynamics, &solution);
    let named = |v: &Coordinates| NAMES.iter().zip(v).map(|(n, x)| (format!("{n}dd"), *x)).collect();
    let max_speed_difference = ours_qd.iter().zip(&qd).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    let agreeing_digits = ours_qdd
        .iter()
        .zip(&TABLE_1_ACCELERATIONS)
        .map(|(a, b)| -((a - b).abs() / b.abs()).max(1e-17).log10())
        .fold(f64::INFINITY, f64::min);
    Ok(Comparison {
        accelerations: named(&ours_qdd),
        published: named(&TABLE_1_ACCELERATIONS),
        max_speed_difference,
        pitch_difference: ours_q[5] - q[5],
        agreeing_digits,
    })
}
