//! Preview Lab core.

pub mod design;
pub mod error;
pub mod hinf;
pub mod linalg;
pub mod lti;
pub mod preview;
pub mod regulator;
pub mod riccati;

pub use error::{Error, Result};
