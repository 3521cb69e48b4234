//! Plants the crate's unit tests share (the integration tests' own are in
//! `core/tests/support/plants.rs`, checked there against closed forms).

use crate::lti::{DiscretisationMethod, StateSpace, TransferFunction};

/// The chapter 8 example plant (8.1): 101/(s(s² + 2s + 101)) by Tustin at Ts = 0.001 s,
/// through the crate's parser and discretisation (`core/tests/fixtures.rs` checks the
/// same plant against the bilinear substitution and the thesis' printed form).
pub(crate) fn chapter8_plant() -> StateSpace {
    TransferFunction::parse("101/(s*(s^2+2*s+101))", None)
        .and_then(|g| g.to_state_space())
        .and_then(|g| g.discretise(0.001, DiscretisationMethod::Tustin))
        .expect("the chapter 8 plant")
}
