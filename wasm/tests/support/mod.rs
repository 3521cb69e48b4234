//! What the wasm crate's tests share: the page's presets read and computed natively
//! ([`presets`]) and chart geometry read back from plotters' SVG output ([`svg`]).
#![allow(dead_code)] // each test file uses its own subset

pub mod presets;
pub mod svg;
