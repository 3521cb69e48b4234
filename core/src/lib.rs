//! Preview Lab core.

pub mod design;
pub mod error;
pub mod h2;
pub mod linalg;
pub mod lti;
pub mod preview;
pub mod regulator;
pub mod riccati;

pub use error::{Error, Result};
