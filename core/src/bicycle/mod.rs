//! The bicycle of thesis §9.9 and Appendix C.
//!
//! - `parameters.rs` ([`BicycleParameters`], [`WhippleParameters`]): Table C.1 — the 25 benchmark parameters of Meijaard et al. (2007)
//!   and the six tyre parameters of (C.1)–(C.2).
//! - `whipple.rs` ([`WhippleMatrices`]): the linearised Whipple model M q̈ + v C1 q̇ + (g K0 + v² K2) q = f with
//!   rigid non-slipping wheels, its eigenvalues and self-stable speed range.
//! - `tyres.rs` ([`TyreModel`]): the App. C extension with side-slipping, relaxing tyres: state
//!   x_b = [δ, δ̇, φ̇, φ, v_f, v_l, ρ, F_r, F_f], inputs [T_d, T_δ, T_φ].
//! - [`jet`], [`multibody`], [`motion`]: the nonlinear Whipple–Carvallo bicycle — exact
//!   kinematics on second-order Taylor jets, the pitch from the contact constraint by
//!   Newton's method, Kane's equations with rolling constraints (rigid knife edges, or
//!   longitudinal rolling only for relaxed tyres).
//! - [`basu`]: the published nonlinear benchmark state (Basu-Mandal et al. 2007, Table 1).
//! - [`linearise`]: numerical linearisation (the benchmark's M, C1, K0, K2 recovered).
//! - [`integrate`], [`coast`]: adaptive Dormand–Prince integration, uncontrolled coasting.
//! - `nonlinear.rs` ([`Bicycle`]): the simulation model — the multibody bicycle with relaxed tyres — as
//!   a vehicle of the class (9.3)–(9.5).
//! - [`steady_turn`]: steady turns of the simulation model (trims with ρ ≠ 0) by Newton's method.
//! - [`design_lean`]: the roll the upright designs hold in a bend, for the planner.
//! - [`scenarios`]: the closed-loop manoeuvres of Figs. 9.9–9.11.
//! - [`stability`]: the rigid model's eigenvalues against speed by mode (Meijaard et al.
//!   2007, Fig. 3) and its weave and capsize speeds.

pub mod basu;
pub mod coast;
pub mod design_lean;
pub mod integrate;
pub mod jet;
pub mod linearise;
pub mod motion;
pub mod multibody;
mod nonlinear;
mod parameters;
pub mod scenarios;
pub mod stability;
pub mod steady_turn;
mod tyres;
mod whipple;

pub use nonlinear::{Bicycle, check_speed};
pub use parameters::{BicycleParameters, Body, Tyre, Wheel, WhippleParameters};
pub use tyres::{INPUTS, Input, STATES, State, TyreModel, index};
pub use whipple::{MassMoments, WhippleMatrices};

use crate::error::Result;
use crate::linalg::convert::from_nalgebra;
use crate::linalg::eigenvalues;
use serde::Serialize;

/// The output of `preview bicycle linearise --speed V`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct Linearisation {
    /// The forward speed v (m/s).
    pub speed: f64,
    /// Which parameter set: "benchmark" or "thesis".
    pub parameters: String,
    /// M, C1, K0, K2 of the rigid-tyre Whipple model, rows of 2×2.
    pub M: [[f64; 2]; 2],
    pub C1: [[f64; 2]; 2],
    pub K0: [[f64; 2]; 2],
    pub K2: [[f64; 2]; 2],
    /// The four eigenvalues [re, im] of the rigid model at v, sorted.
    pub eigenvalues_rigid: Vec<[f64; 2]>,
    /// The nine eigenvalues [re, im] of the relaxed-tyre model's x_b at v, sorted (one is
    /// the zero of the speed equation).
    pub eigenvalues_relaxed: Vec<[f64; 2]>,
}

/// The parameter sets the command line offers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParameterSet {
    /// Meijaard et al. (2007) Table 1 with the thesis' tyres.
    Benchmark,
    /// The thesis' Table C.1 as simulated ([`BicycleParameters::thesis`]).
    Thesis,
}

impl ParameterSet {
    /// The full parameters of the set.
    pub fn parameters(self) -> BicycleParameters {
        let thesis = BicycleParameters::thesis();
        match self {
            ParameterSet::Benchmark => BicycleParameters { whipple: WhippleParameters::benchmark(), ..thesis },
            ParameterSet::Thesis => thesis,
        }
    }

    /// The set called `name` ("benchmark" or "thesis"); another name is an error naming
    /// `field`.
    pub fn named(name: &str, field: &str) -> Result<Self> {
        match name {
            "benchmark" => Ok(ParameterSet::Benchmark),
            "thesis" => Ok(ParameterSet::Thesis),
            other => Err(crate::error::Error::input(
                field,
                format!("\"{other}\" is not a parameter set"),
                "use benchmark (Meijaard et al. 2007) or thesis (Table C.1)",
            )),
        }
    }

    /// The set's name, as [`Self::named`] reads it.
    pub fn name(self) -> &'static str {
        match self {
            ParameterSet::Benchmark => "benchmark",
            ParameterSet::Thesis => "thesis",
        }
    }
}

/// The rigid and relaxed linearisations at forward speed `speed` (≥ 0; at 0 the
/// bicycle is an inverted double pendulum and the tyres are pure stiffness).
pub fn linearisation(speed: f64, set: ParameterSet) -> Result<Linearisation> {
    if !(speed.is_finite() && speed >= 0.0) {
        return Err(crate::error::Error::input(
            "speed",
            format!("{speed} m/s is not a forward speed"),
            "give a speed of 0 m/s or more (e.g. --speed 5); riding backwards is not modelled",
        ));
    }
    let p = set.parameters();
    let rigid = WhippleMatrices::new(&p.whipple)?;
    let rows = |m: &nalgebra::Matrix2<f64>| [[m[(0, 0)], m[(0, 1)]], [m[(1, 0)], m[(1, 1)]]];
    let pairs = |v: Vec<faer::c64>| v.iter().map(|e| [e.re, e.im]).collect();
    let (a, _) = TyreModel::new(&p)?.linearise(speed)?;
    Ok(Linearisation {
        speed,
        parameters: set.name().into(),
        M: rows(&rigid.m),
        C1: rows(&rigid.c1),
        K0: rows(&rigid.k0),
        K2: rows(&rigid.k2),
        eigenvalues_rigid: pairs(rigid.eigenvalues(speed)?),
        eigenvalues_relaxed: pairs(whipple::sorted(eigenvalues(&from_nalgebra(&a))?)),
    })
}
