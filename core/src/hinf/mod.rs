//! Efficient H∞ preview synthesis (thesis chapters 6–7).
//!
//! | file | holds | thesis |
//! |---|---|---|
//! | `reduction.rs` | the recursive reduction of the full-information DARE to a plant-sized one ([`Recursion`]) | Lemmas 6.3–6.8 |
//! | `full_information.rs` | the full-information existence test and controller ([`existence`], [`gain`]) | Lemmas 6.9–6.12, Algorithm 6.1 |
//! | `bounds.rs` | the lower bound γ_low ([`gamma_low`]) | Lemma 7.5 |
//! | `gamma.rs` | designs at one γ and the optimal-γ search, point-set failures stepped around ([`hinf_output_feedback`], [`optimal_hinf_output_feedback`]) | §7.3 |
//! | `output_feedback.rs` | output feedback and the low-order controller ([`output_feedback_existence`], [`low_order_controller`]) | Algorithm 6.2, (6.79) |
//! | `balance.rs` | the state scaling of G the reduction runs on | |

mod balance;
mod bounds;
mod full_information;
mod gamma;
mod output_feedback;
mod reduction;

pub use bounds::{GammaLow, gamma_low};
pub use full_information::{Existence, Failure, PreviewData, existence, gain, l_bar};
pub use gamma::{
    FullInformationDesign, GAMMA_RELATIVE_TOLERANCE, OptimalFullInformation, OptimalOutputFeedback,
    OutputFeedbackDesign, PointSetFailure, hinf_full_information, hinf_output_feedback, optimal_hinf_full_information,
    optimal_hinf_output_feedback,
};
pub use output_feedback::{
    Estimation, OutputFeedbackExistence, check_output_feedback_assumptions, estimation, low_order_controller,
    output_feedback_existence,
};
pub use reduction::{KERNEL_CONDITION_LIMIT, Recursion, SingularStep, Sizes};
