//! Discrete algebraic Riccati equations, Stein (discrete Lyapunov) and continuous
//! Lyapunov equations.
//!
//! The DARE is written as in the thesis (Preliminaries, eq. 6.1):
//!
//! ```text
//! X = D(A, B, Q, R, L; X) = A'XA + Q − L̄'R̄⁻¹L̄,   R̄ = R + B'XB,   L̄ = L + B'XA,
//! ```
//!
//! with `L` of size m×n (the transpose of MATLAB's `S`). The same solver covers the H2
//! form (R > 0) and the H∞ form (R indefinite, with ∇ of eq. 6.4), and the filtering DARE
//! (6.74) by duality ([`FilteringDare`]). Every solution comes back with its
//! [`Diagnostics`]: callers never receive an unchecked solution.
//!
//! - `dare`: the solver (balancing, doubling, pencil diagnosis and fallback, Newton
//!   refinement, checks) and the sign tests (6.2), (6.4).
//! - `sda`: the structure-preserving doubling iteration.
//! - `scaling`: the symplectic diagonal balancing.
//! - `pencil`: the extended symplectic pencil (6.6), its eigenvalues and stable
//!   deflating subspace.
//! - `stein`, `lyapunov`: `X = A'XA + Q` and `AX + XA' + Q = 0`.

mod condition;
mod dare;
mod filtering;
mod lyapunov;
mod pencil;
mod scaling;
mod sda;
mod stein;
#[cfg(test)]
mod tests;

pub use condition::SolutionReport;
pub use dare::{Dare, DareMethod, DareSolution, Diagnostics, ensure_nonnegative};
pub use filtering::{FilteringDare, FilteringSolution};
pub use lyapunov::solve_lyapunov;
pub use stein::{SteinMethod, SteinSolution, solve_stein};
