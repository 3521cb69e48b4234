//! The one error type of the crate.
//!
//! Every failure a user can cause — a malformed design, a plant that breaks an
//! assumption, a γ below what is achievable — comes back as an [`Error`] whose message
//! names the cause and says what to change. Nothing in the crate panics on user input.

use std::fmt;

/// Result alias used throughout the crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// A number for a message, short: as written between 10⁻³ and 10⁶ (`0.25`, `30`,
/// `3.7`), else in scientific notation with the fewest digits that give it back exactly
/// (`1e-300`, `1.8e308`), never a 300-digit decimal.
pub fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-3..1e6).contains(&x.abs()) { format!("{x}") } else { format!("{x:e}") }
}

/// A number for a message with six decimals: fixed below 10⁶ in size (`0.612364`), in
/// scientific notation beyond (`3.123945e35`), never dozens of digits.
fn six_decimals(x: f64) -> String {
    if x.abs() < 1e6 { format!("{x:.6}") } else { format!("{x:.6e}") }
}

/// A complex number for a message (an eigenvalue, a zero): `0.612364-0.250000j`, or
/// the real part alone when it is real, each part as [`six_decimals`] writes it.
pub fn short_complex(re: f64, im: f64) -> String {
    match im {
        0.0 => six_decimals(re),
        _ => format!("{}{}{}j", six_decimals(re), if im < 0.0 { '-' } else { '+' }, six_decimals(im.abs())),
    }
}

/// The standard assumptions of the generalised regulator (thesis §6.2.1, §6.3.1, and
/// their H2 counterparts in §4.2.1, §4.3.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Assumption {
    /// (A1) (A, B2) is stabilisable.
    A1,
    /// (A2) D12'D12 > 0.
    A2,
    /// (A3) [A − e^{jθ}I, B2; C1, D12] has full column rank on the unit circle.
    A3,
    /// (A4) (A, C2) is detectable.
    A4,
    /// (A5) D21 D21' > 0.
    A5,
    /// (A6) [A − e^{jθ}I, B1; C2, D21] has full row rank on the unit circle.
    A6,
}

impl Assumption {
    /// The statement of the assumption, as the thesis gives it.
    pub fn statement(self) -> &'static str {
        match self {
            Assumption::A1 => "(A1) (A, B2) stabilisable",
            Assumption::A2 => "(A2) D12'D12 > 0",
            Assumption::A3 => "(A3) [A - e^jθ I, B2; C1, D12] full column rank for all θ",
            Assumption::A4 => "(A4) (A, C2) detectable",
            Assumption::A5 => "(A5) D21 D21' > 0",
            Assumption::A6 => "(A6) [A - e^jθ I, B1; C2, D21] full row rank for all θ",
        }
    }

    /// What is wrong when the assumption fails, in plain words, and the part of the
    /// design to change: what a message says before the symbols.
    pub fn plain(self) -> &'static str {
        match self {
            Assumption::A1 => "an unstable mode cannot be steered by the controls u: change the plant or its weights",
            Assumption::A2 => "a control input is not weighted in the regulated output z: change the weights",
            Assumption::A3 => {
                "the path from the controls u to the regulated output z has a zero on the unit circle: change the plant or the weights"
            }
            Assumption::A4 => {
                "an unstable mode is not seen in the measurements y: change the plant's measurements or use full information"
            }
            Assumption::A5 => "a measurement has no noise on it: change the noise model",
            Assumption::A6 => {
                "the path from the disturbances w to the measurements y has a zero on the unit circle: change the noise model"
            }
        }
    }

    /// What a designer typically changes to satisfy the assumption.
    pub fn fix(self) -> &'static str {
        match self {
            Assumption::A1 => {
                "make every unstable mode of the plant reachable from u (check B2, or remove uncontrollable unstable weight states)"
            }
            Assumption::A2 => {
                "weight every control input in z (add a control weight Wu so that D12 has full column rank)"
            }
            Assumption::A3 => {
                "avoid plant zeros on the unit circle between u and z (e.g. do not weight the error with a pure integrator that the plant cannot cancel)"
            }
            Assumption::A4 => "make every unstable mode observable from y (add a measurement, or use full information)",
            Assumption::A5 => "add measurement noise to every measurement (D21 must have full row rank)",
            Assumption::A6 => "avoid zeros on the unit circle between w and y (add noise on the affected measurements)",
        }
    }
}

impl fmt::Display for Assumption {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.statement())
    }
}

/// Why a Riccati (or Lyapunov/Stein) equation has no acceptable solution.
#[derive(Debug, Clone, PartialEq)]
pub enum RiccatiFailure {
    /// The (extended) symplectic pencil has eigenvalues on, or numerically on, the unit
    /// circle: no stabilising solution exists.
    UnitCircleEigenvalues { closest_modulus: f64 },
    /// A solution was found but its closed loop is not stable.
    NotStabilising { spectral_radius: f64 },
    /// The iteration produced a singular or non-finite intermediate (the pencil is not
    /// disconjugate, or R + B'XB is singular).
    Breakdown { detail: String },
    /// The solvers themselves failed (e.g. the QZ iteration did not converge): this says
    /// nothing about whether a solution exists.
    SolverFailed { detail: String },
    /// The iteration did not converge in the allowed number of steps.
    NotConverged { iterations: usize, residual: f64 },
    /// The residual of the returned solution is too large to trust, even after scaling.
    Inaccurate { relative_residual: f64 },
    /// The data span too many orders of magnitude to be balanced.
    BadScaling { detail: String },
    /// The H∞ sign condition ∇ < 0 of eq. (6.4) fails.
    NotFeasible { max_eigenvalue: f64 },
    /// The solution is not non-negative, eq. (6.2).
    NotNonnegative { min_eigenvalue: f64 },
    /// The coefficient matrix of a Stein or Lyapunov equation is not stable, so the
    /// equation has no unique bounded solution; `measure` states how it fails (e.g. its
    /// spectral radius or spectral abscissa).
    NotStable { measure: String },
}

impl RiccatiFailure {
    /// Whether the failure is a verdict on the equation (no stabilising solution
    /// exists, or the one found fails a sign condition) rather than a failure of the
    /// solvers to compute it: a γ search may take a verdict as "infeasible", but must
    /// move γ aside and try again after a solver failure.
    pub fn decides_existence(&self) -> bool {
        !matches!(
            self,
            RiccatiFailure::SolverFailed { .. }
                | RiccatiFailure::NotConverged { .. }
                | RiccatiFailure::Inaccurate { .. }
                | RiccatiFailure::BadScaling { .. }
        )
    }
}

impl fmt::Display for RiccatiFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RiccatiFailure::UnitCircleEigenvalues { closest_modulus } => write!(
                f,
                "the extended symplectic pencil (6.6) has an eigenvalue on the unit circle (closest |λ| = {closest_modulus:.12}), so no stabilising solution exists; for an H∞ equation raise γ, for an H2 equation make sure no plant mode or zero on the unit circle is unweighted or uncontrollable (assumptions A1, A3)"
            ),
            RiccatiFailure::NotStabilising { spectral_radius } => write!(
                f,
                "the solution found does not stabilise the closed loop (spectral radius {spectral_radius:.6} ≥ 1); for an H∞ equation raise γ; in a design whose assumptions passed (they are checked before solving) this is a solver failure — please report the design; for a bare equation check that (A, B) is stabilisable"
            ),
            RiccatiFailure::Breakdown { detail } => write!(
                f,
                "no stabilising solution: {detail}; for an H∞ equation move γ (a point value of γ can make the pencil non-disconjugate); in a design whose assumptions passed (they are checked before solving) this is a solver failure — please report the design; for a bare equation check that (A, B) is stabilisable"
            ),
            RiccatiFailure::SolverFailed { detail } => write!(
                f,
                "the solvers failed ({detail}); this is a numerical failure, not a property of the problem: a nearby γ or weight usually avoids it — please report the design"
            ),
            RiccatiFailure::NotConverged { iterations, residual } => write!(
                f,
                "the solver did not converge in {iterations} iterations (last change {residual:.3e}); the problem is at or near the boundary of solvability — move γ or the weights away from it"
            ),
            RiccatiFailure::Inaccurate { relative_residual } => write!(
                f,
                "the solution is inaccurate (relative residual {relative_residual:.3e}) even after balancing and Newton refinement; the problem is too ill-conditioned — move γ away from the optimum or rescale the plant"
            ),
            RiccatiFailure::BadScaling { detail } => write!(
                f,
                "the data are too badly scaled: {detail}; express the plant in units that bring its entries within a few dozen orders of magnitude of each other"
            ),
            RiccatiFailure::NotFeasible { max_eigenvalue } => write!(
                f,
                "the feasibility condition ∇ < 0 of eq. (6.4) fails (largest eigenvalue of ∇ is {max_eigenvalue:.6e}); γ is too low — raise it"
            ),
            RiccatiFailure::NotNonnegative { min_eigenvalue } => write!(
                f,
                "the solution is not non-negative, eq. (6.2) (smallest eigenvalue {min_eigenvalue:.6e}); γ is too low — raise it"
            ),
            RiccatiFailure::NotStable { measure } => write!(
                f,
                "the coefficient matrix is not stable ({measure}), so the equation has no unique solution; the system whose Gramian or norm is wanted must be stable"
            ),
        }
    }
}

/// Every error the crate returns.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A field of the user's design is malformed or out of range.
    #[error("{field}: {problem}; {fix}")]
    Input { field: String, problem: String, fix: String },

    /// Matrix dimensions do not agree.
    #[error("{what}: dimensions do not agree (expected {expected}, found {found}); {fix}")]
    Dimension { what: String, expected: String, found: String, fix: String },

    /// A matrix holds NaN or ±∞.
    #[error("{what} contains NaN or infinite entries; replace them with finite numbers")]
    NonFinite { what: String },

    /// A standard assumption (A1)–(A6) fails for the generalised plant.
    #[error("{} (assumption {assumption} fails: {detail}); to fix it, {}", assumption.plain(), assumption.fix())]
    Assumption { assumption: Assumption, detail: String },

    /// The previewed-signal weight Wr is not outer (square, stable, minimum phase, Dr
    /// invertible).
    #[error(
        "Wr is not outer: {detail}; Wr must be square, stable and minimum phase with an invertible D (the controller inverts it)"
    )]
    NotOuter { detail: String },

    /// A Riccati, Lyapunov or Stein equation could not be solved acceptably.
    #[error("{equation}: {failure}")]
    Riccati { equation: String, failure: RiccatiFailure },

    /// The requested H∞ level is below what any controller achieves.
    #[error("γ = {} is not achievable: {detail}; choose γ above {}", short(*gamma), achievable.map_or_else(|| "the optimum (use \"gamma\": null to compute it)".to_string(), |g| format!("{} (the optimum)", short_up(g))))]
    GammaTooLow { gamma: f64, achievable: Option<f64>, detail: String },

    /// The problem would need more memory or time than is sensible.
    #[error("{what} is too large: {detail}; {fix}")]
    TooLarge { what: String, detail: String, fix: String },

    /// A numerical routine (eigenvalues, SVD, …) failed to converge.
    #[error(
        "{what} could not be computed in floating point ({detail}); extreme or badly scaled entries are the usual cause: rescale the plant and weights so that their entries are nearer 1"
    )]
    Numerical { what: String, detail: String },
}

/// `x` rounded up to seven significant digits, so that a level printed as "choose γ
/// above" is itself achievable when `x` is.
fn short_up(x: f64) -> String {
    if !(x.is_finite() && x > 0.0) {
        return short(x);
    }
    let scale = 10f64.powi(6 - x.log10().floor() as i32);
    let up = (x * scale).ceil() / scale;
    short(if up.is_finite() && up >= x { up } else { x })
}

impl Error {
    /// A malformed or out-of-range input field.
    pub fn input(field: impl Into<String>, problem: impl Into<String>, fix: impl Into<String>) -> Self {
        Error::Input { field: field.into(), problem: problem.into(), fix: fix.into() }
    }

    /// A dimension mismatch.
    pub fn dimension(
        what: impl Into<String>,
        expected: impl fmt::Display,
        found: impl fmt::Display,
        fix: impl Into<String>,
    ) -> Self {
        Error::Dimension {
            what: what.into(),
            expected: expected.to_string(),
            found: found.to_string(),
            fix: fix.into(),
        }
    }

    /// A failed matrix equation.
    pub fn riccati(equation: impl Into<String>, failure: RiccatiFailure) -> Self {
        Error::Riccati { equation: equation.into(), failure }
    }

    /// A numerical routine that did not converge.
    pub fn numerical(what: impl Into<String>, detail: impl Into<String>) -> Self {
        Error::Numerical { what: what.into(), detail: detail.into() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_in_messages_are_short() {
        assert_eq!(short(0.25), "0.25");
        assert_eq!(short(30.0), "30");
        assert_eq!(short(-0.0), "-0");
        assert_eq!(short(1e-300), "1e-300");
        assert_eq!(short(1.7e308), "1.7e308");
        assert_eq!(short(5e-324), "5e-324");
        assert_eq!(short(1e7), "1e7");
        let e = Error::GammaTooLow { gamma: 1e-300, achievable: Some(1.0 / 3.0), detail: "x".into() }.to_string();
        assert!(e.starts_with("γ = 1e-300 is not achievable") && e.contains("above 0.3333334 (the optimum)"), "{e}");
    }
}
