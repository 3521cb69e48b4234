//! # Preview Lab core
//!
//! Discrete-time optimal preview control (H2 and H∞) after Hazell, *Discrete-Time Optimal
//! Preview Control* (2008): controllers that know a reference or disturbance N samples
//! ahead. The crate is pure Rust with no web dependencies; it builds for the host (tests,
//! benchmarks, the `preview` command line in `src/bin/`) and for `wasm32`.
//!
//! ## Layers, bottom up
//!
//! | module | holds |
//! |---|---|
//! | [`error`] | the one error type: every user-reachable failure names its cause and fix |
//! | [`linalg`] | dense helpers on `faer` matrices; the only `faer`↔`nalgebra` bridge |
//! | [`lti`] | state space and transfer functions: parsing, realisation, discretisation, interconnection, poles/zeros, frequency response, H2/H∞ norms, simulation |
//! | [`random`] | seeded SplitMix64 numbers for reproducible test data and test problems |
//! | [`riccati`] | DARE (H2 and indefinite H∞ forms), filtering DARE, Stein and Lyapunov equations, each solution checked |
//! | [`regulator`] | the brute-force generalised regulator on any plant: H2 and H∞, full information and output feedback, assumptions (A1)–(A6), optimal γ — the reference |
//! | [`preview`] | the preview problem of Fig. 1.5 / eq. (3.1): weights, Wr outer check, the augmented plant of order ng + N·lr + nr |
//! | [`h2`] | the efficient H2 preview synthesis of chapters 4–5: plant-sized equations, the low-order controller, γ%,imp |
//! | [`hinf`] | the efficient H∞ preview synthesis of chapters 6–7 |
//! | [`setups`] | the problem family of §1.4 as high-level setups (tracking, integral action, uncertain preview, robust tracking, mixed sensitivity, pre-processing, smoothing) built into the generalised plant |
//! | [`design`] | the design JSON of the `preview synth` command and its result |
//! | [`export`] | the controller as C, Python and Octave/MATLAB code with test vectors (`preview export`) |
//! | `benchmark` | synthesis-time benchmarks (efficient vs brute force against N), shared by the native bench and the wasm build (feature `bench`) |
//! | [`rig`] | the power-steering test rig of ch. 10 / App. B.2: model, PID loop, force-control and pre-processor preview designs, 1 kHz runs |
//! | [`scenario`] | the named worked examples of `preview scenario NAME` |
//! | [`vehicle`] | chapter 9's vehicle preview framework: trims, Σt, FI H2 preview design, gain schedule, tracker, path planning, closed-loop simulation |
//! | [`view`] | what the page shows, computed from a design's synthesis: step and frequency responses, poles and zeros, γ%,imp curve, the closed-loop simulator; incremental over edits |
//! | [`walking`] | ZMP preview control of a walking robot: the cart-table model, the servo design, a footstep walk |
//! | [`bicycle`] | the bicycle of §9.9 / App. C: Whipple matrices, relaxed tyres, the nonlinear multibody Whipple bicycle (rigid or relaxed-tyre contact), the scenarios of Figs. 9.9–9.11 |
//! | [`presets`] | the page's presets: the typed preset file and the presets computed from the rig and the bicycle |
//!
//! Each module keeps its files private behind curated re-exports, so an item has one
//! public path (`lti::TransferFunction`, not `lti::tf::TransferFunction`). The submodules
//! that stay public are namespaces whose items are not re-exported, e.g.
//! `bicycle::basu::table_1`; the one exception is [`Error`] and [`Result`], also at the
//! crate root.

#[cfg(feature = "bench")]
pub mod benchmark;
pub mod bicycle;
pub mod design;
pub mod error;
pub mod export;
#[cfg(test)]
mod fixtures;
pub mod h2;
pub mod hinf;
pub mod linalg;
pub mod lti;
pub mod presets;
pub mod preview;
pub mod random;
pub mod regulator;
pub mod riccati;
pub mod rig;
pub mod scenario;
pub mod setups;
pub mod vehicle;
pub mod view;
pub mod walking;

pub use error::{Error, Result};
