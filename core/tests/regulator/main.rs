//! Tests of the brute-force generalised regulator (`preview_core::regulator`) against
//! independent values: closed forms derived in the test docs, the H2 norm of the closed
//! loop by a Stein equation, local optimality under perturbation, frequency sweeps of
//! the closed loop, and the thesis' §1.2 closed forms.

#[path = "../support/mod.rs"]
mod support;

mod common;
mod coordinates;
mod h2;
mod hinf;
mod plant;
mod table81;
mod unstable_of;
