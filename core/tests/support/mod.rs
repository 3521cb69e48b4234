//! The support shared by the integration tests: each test binary declares `mod support;`
//! and uses the parts it needs, so an item unused by one binary is not dead code.
//!
//! - [`h2`]: random H2 preview problems, the brute-force H2 regulator on their augmented
//!   plant, and the example plants.
//! - [`hinf`]: random H∞ preview problems and their brute-force generalised plant.
//! - [`export`]: the designs exported, the export, the test-vector reader and the tools.
//! - [`cli`]: running the `preview` binary.
//! - [`reference`]: the reference data of `tests/data/`, the thesis' example designs and
//!   the exact Tustin discretisation of the chapter 8 plant.

#![allow(dead_code)]

pub mod cli;
pub mod export;
pub mod h2;
pub mod hinf;
pub mod reference;
