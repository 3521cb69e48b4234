//! The support shared by the integration tests: each test binary declares `mod support;`
//! and uses the parts it needs, so an item unused by one binary is not dead code.
//!
//! - [`h2`]: random H2 preview problems and the brute-force H2 regulator on their
//!   augmented plant.
//! - [`hinf`]: random H∞ preview problems and their brute-force generalised plant.
//! - [`export`]: the designs exported, the export, the test-vector reader and the tools.
//! - [`cli`]: running the `preview` binary.
//! - [`plants`]: the thesis' example plants, by an exact Tustin discretisation of our own.
//! - [`reference`]: the reference data of `tests/data/`, the thesis' example designs and
//!   the independent evaluations (frequency responses, H2 norms, K̄ with its shift
//!   register).

#![allow(dead_code)]

pub mod cli;
pub mod export;
pub mod h2;
pub mod hinf;
pub mod plants;
pub mod reference;
