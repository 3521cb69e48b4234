//! Efficient H∞ preview synthesis (thesis chapters 6–7): the recursive reduction of the
//! full-information DARE to a plant-sized one ([`reduction`], Lemmas 6.3–6.8), the
//! full-information existence test and controller ([`full_information`], Lemmas
//! 6.9–6.12, Algorithm 6.1).

pub mod full_information;
pub mod reduction;

pub use full_information::{Existence, Failure, PreviewData, existence, gain, l_bar};
pub use reduction::{KERNEL_CONDITION_LIMIT, Recursion, SingularStep, Sizes};
