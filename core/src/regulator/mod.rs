//! The generalised regulator of the thesis' Preliminaries (Fig. 1), solved by brute force
//! on any discrete generalised plant P: the reference every efficient preview algorithm
//! is tested against.
//!
//! ```text
//!        ┌───────┐
//!  w ───►│       ├───► z        x(k+1) = A x + B1 w + B2 u
//!        │   P   │              z      = C1 x + D11 w + D12 u
//!  u ───►│       ├───► y        y      = C2 x + D21 w + D22 u
//!        └───────┘
//!     u = K y   (closed loop Fl(P, K) = P11 + P12 K (I − P22 K)⁻¹ P21)
//! ```
//!
//! - [`GeneralisedPlant`]: P with its channel counts and partition accessors, and its
//!   full-information variant (y = [x; w]).
//! - [`check_assumption`]: the standard assumptions (A1)–(A6).
//! - [`h2_full_information`], [`h2_output_feedback`]: thesis §4.2.1 and §4.3.1 (Zhou,
//!   Doyle & Glover's discrete H2 theory).
//! - [`hinf_full_information`], [`hinf_output_feedback`]: thesis §6.2.1 and §6.3.1
//!   (Green & Limebeer's discrete central controller) at a given γ, with the existence
//!   tests and a typed [`Infeasibility`].
//! - [`optimal_hinf_full_information`], [`optimal_hinf_output_feedback`]: the optimal γ
//!   by bisection.
//! - [`closed_loop`], [`closed_loop_full_information`]: Fl(P, K) as a state space.

mod assumptions;
mod connect;
mod gamma;
mod h2;
mod hinf;

pub use assumptions::{
    FULL_INFORMATION_ASSUMPTIONS, OUTPUT_FEEDBACK_ASSUMPTIONS, RANK_TOLERANCE, UNIT_CIRCLE_TOLERANCE, check_assumption,
    check_assumptions,
};
pub(crate) use connect::absorb_d22;
pub use connect::{closed_loop, closed_loop_full_information};
pub(crate) use gamma::decided_trial;
pub use gamma::{
    CERTIFICATE_TOLERANCE, GAMMA_RELATIVE_TOLERANCE, GammaOptimum, gamma_lower_bound_full_information,
    gamma_lower_bound_output_feedback, optimal_hinf_full_information, optimal_hinf_output_feedback,
};
pub use h2::{H2FullInformation, H2OutputFeedback, h2_full_information, h2_output_feedback};
pub(crate) use hinf::validate_gamma;
pub use hinf::{
    HinfFullInformation, HinfOutputFeedback, Infeasibility, NONNEGATIVITY_TOLERANCE, hinf_full_information,
    hinf_output_feedback,
};

use crate::error::{Error, Result};
use crate::linalg::balance::{unscale_columns, unscale_rows};
use crate::linalg::{Matrix, eye, sub, vstack, zeros};
use crate::lti::{StateSpace, TimeDomain};

/// A discrete generalised plant P with inputs ordered `[w, u]` and outputs `[z, y]`.
///
/// The partitions follow the thesis (§4.3.1, §6.3.1): `A` is n×n, `B1` n×nw, `B2` n×nu,
/// `C1` nz×n, `C2` ny×n, `D11` nz×nw, `D12` nz×nu, `D21` ny×nw, `D22` ny×nu.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralisedPlant {
    system: StateSpace,
    nw: usize,
    nu: usize,
    nz: usize,
    ny: usize,
}

impl GeneralisedPlant {
    /// Wraps a discrete state space whose inputs are `[w (nw), u (nu)]` and outputs
    /// `[z (nz), y (ny)]`. Fails when the system is continuous or the channel counts do
    /// not add up to its inputs and outputs.
    pub fn new(system: StateSpace, nw: usize, nu: usize, nz: usize, ny: usize) -> Result<Self> {
        if !system.domain.is_discrete() {
            return Err(Error::input(
                "plant",
                "the generalised plant is continuous-time",
                "discretise it first (zero-order hold or Tustin); the regulator theory here is discrete-time",
            ));
        }
        let fix = "the plant's inputs must be [w, u] and its outputs [z, y]; check the channel counts";
        if nw + nu != system.inputs() {
            return Err(Error::dimension(
                "plant inputs",
                format!("nw + nu = {nw} + {nu} = {}", nw + nu),
                format!("{} inputs", system.inputs()),
                fix,
            ));
        }
        if nz + ny != system.outputs() {
            return Err(Error::dimension(
                "plant outputs",
                format!("nz + ny = {nz} + {ny} = {}", nz + ny),
                format!("{} outputs", system.outputs()),
                fix,
            ));
        }
        Ok(GeneralisedPlant { system, nw, nu, nz, ny })
    }

    /// Assembles P from its nine partitions (each validated against `A`, `B1`, `B2`, `C1`
    /// and `C2`), in the discrete `domain`.
    #[allow(clippy::too_many_arguments)]
    pub fn from_blocks(
        a: Matrix,
        b1: Matrix,
        b2: Matrix,
        c1: Matrix,
        c2: Matrix,
        d11: Matrix,
        d12: Matrix,
        d21: Matrix,
        d22: Matrix,
        domain: TimeDomain,
    ) -> Result<Self> {
        let n = a.nrows();
        let (nw, nu, nz, ny) = (b1.ncols(), b2.ncols(), c1.nrows(), c2.nrows());
        let shapes = [
            ("A", &a, n, n),
            ("B1", &b1, n, nw),
            ("B2", &b2, n, nu),
            ("C1", &c1, nz, n),
            ("C2", &c2, ny, n),
            ("D11", &d11, nz, nw),
            ("D12", &d12, nz, nu),
            ("D21", &d21, ny, nw),
            ("D22", &d22, ny, nu),
        ];
        for (name, m, r, c) in shapes {
            if m.nrows() != r || m.ncols() != c {
                return Err(Error::dimension(
                    format!("plant.{name}"),
                    format!("{r}×{c}"),
                    format!("{}×{}", m.nrows(), m.ncols()),
                    "A is n×n, B1 n×nw, B2 n×nu, C1 nz×n, C2 ny×n, D11 nz×nw, D12 nz×nu, D21 ny×nw, D22 ny×nu",
                ));
            }
        }
        let b = crate::linalg::hstack(&[&b1, &b2]);
        let c = vstack(&[&c1, &c2]);
        let d = crate::linalg::block(&[&[&d11, &d12], &[&d21, &d22]]);
        let system = StateSpace::named("plant", a, b, c, d, domain)?;
        GeneralisedPlant::new(system, nw, nu, nz, ny)
    }

    /// The full-information variant of P (thesis §6.2.1): the same `A, B1, B2, C1, D11,
    /// D12`, with the measurement replaced by y = [x; w] (C2 = [I; 0], D21 = [0; I],
    /// D22 = 0).
    pub fn full_information(&self) -> GeneralisedPlant {
        let (n, nw, nu) = (self.order(), self.nw, self.nu);
        let c2 = vstack(&[&eye(n), &zeros(nw, n)]);
        let d21 = vstack(&[&zeros(n, nw), &eye(nw)]);
        let d22 = zeros(n + nw, nu);
        let c = vstack(&[&self.c1(), &c2]);
        let d = crate::linalg::block(&[&[&self.d11(), &self.d12()], &[&d21, &d22]]);
        let system = StateSpace { a: self.a(), b: self.system.b.clone(), c, d, domain: self.system.domain };
        GeneralisedPlant { system, nw, nu, nz: self.nz, ny: n + nw }
    }

    /// P in the Osborne-balanced state coordinates x = D·x̃ of its whole system matrix
    /// `[A, B1, B2; C1, C2, ·]` ([`StateSpace::balanced`]): `D⁻¹AD`, `D⁻¹B`, `CD`, the D terms
    /// unchanged; and the diagonal of D. D holds powers of two, so this is exact and
    /// changes no transfer function, rank condition or norm, while rank tests, Riccati
    /// equations and γ searches on the result stop depending on how the states of P
    /// happen to be scaled. Each brute-force result maps back with its `in_original`.
    pub fn balanced(&self) -> (GeneralisedPlant, Vec<f64>) {
        let (system, d) = self.system.balanced();
        (GeneralisedPlant { system, ..*self }, d)
    }

    /// The underlying state space (inputs `[w, u]`, outputs `[z, y]`).
    pub fn system(&self) -> &StateSpace {
        &self.system
    }

    /// The time domain (always discrete).
    pub fn domain(&self) -> TimeDomain {
        self.system.domain
    }

    /// The number of states n.
    pub fn order(&self) -> usize {
        self.system.order()
    }

    /// The number of exogenous inputs w.
    pub fn nw(&self) -> usize {
        self.nw
    }

    /// The number of control inputs u.
    pub fn nu(&self) -> usize {
        self.nu
    }

    /// The number of regulated outputs z.
    pub fn nz(&self) -> usize {
        self.nz
    }

    /// The number of measurements y.
    pub fn ny(&self) -> usize {
        self.ny
    }

    /// A (n×n).
    pub fn a(&self) -> Matrix {
        self.system.a.clone()
    }

    /// B1 (n×nw).
    pub fn b1(&self) -> Matrix {
        sub(&self.system.b, 0, 0, self.order(), self.nw)
    }

    /// B2 (n×nu).
    pub fn b2(&self) -> Matrix {
        sub(&self.system.b, 0, self.nw, self.order(), self.nu)
    }

    /// C1 (nz×n).
    pub fn c1(&self) -> Matrix {
        sub(&self.system.c, 0, 0, self.nz, self.order())
    }

    /// C2 (ny×n).
    pub fn c2(&self) -> Matrix {
        sub(&self.system.c, self.nz, 0, self.ny, self.order())
    }

    /// D11 (nz×nw).
    pub fn d11(&self) -> Matrix {
        sub(&self.system.d, 0, 0, self.nz, self.nw)
    }

    /// D12 (nz×nu).
    pub fn d12(&self) -> Matrix {
        sub(&self.system.d, 0, self.nw, self.nz, self.nu)
    }

    /// D21 (ny×nw).
    pub fn d21(&self) -> Matrix {
        sub(&self.system.d, self.nz, 0, self.ny, self.nw)
    }

    /// D22 (ny×nu).
    pub fn d22(&self) -> Matrix {
        sub(&self.system.d, self.nz, self.nw, self.ny, self.nu)
    }
}

/// A controller whose state is an estimate of the balanced state x̃ of
/// [`GeneralisedPlant::balanced`] (scaling `d`), as one whose state estimates x: the
/// similarity x̂ = D·x̂̃ (`D·A·D⁻¹`, `D·B`, `C·D⁻¹`); the transfer function y → u is the same.
pub(crate) fn estimator_in_original(k: StateSpace, d: &[f64]) -> StateSpace {
    StateSpace {
        a: unscale_rows(&unscale_columns(&k.a, d), d),
        b: unscale_rows(&k.b, d),
        c: unscale_columns(&k.c, d),
        ..k
    }
}

/// A static full-information control law u = F_x x + F_w w (the K_FI of eq. (4.7) and
/// (6.5)).
#[derive(Debug, Clone, PartialEq)]
pub struct FullInformationGain {
    /// The state-feedback gain F_x (nu×n).
    pub fx: Matrix,
    /// The exogenous-input gain F_w (nu×nw).
    pub fw: Matrix,
}

impl FullInformationGain {
    /// K = [F_x, F_w], acting on [x; w].
    pub fn matrix(&self) -> Matrix {
        crate::linalg::hstack(&[&self.fx, &self.fw])
    }

    /// The gain of the balanced coordinates x̃ of [`GeneralisedPlant::balanced`] (scaling
    /// `d`) as one on x: F_x = F̃_x·D⁻¹.
    pub fn in_original(self, d: &[f64]) -> Self {
        FullInformationGain { fx: unscale_columns(&self.fx, d), fw: self.fw }
    }

    /// K as a static-gain state space on [x; w] in `domain`.
    pub fn as_controller(&self, domain: TimeDomain) -> StateSpace {
        StateSpace::gain(self.matrix(), domain)
    }
}
