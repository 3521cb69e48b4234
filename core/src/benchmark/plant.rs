//! The benchmark plant of thesis §1.3 (and Fig. 6.7, "the plant was identical to that
//! used in Section 1.3"): a randomly generated 4th-order G with a 3-dimensional
//! previewable input. The thesis does not print its matrices. Ours were drawn once, column
//! by column from a uniform generator on [−1, 1) (xorshift64*, seed 0x5EED_1234_ABCD_0001),
//! A scaled to spectral radius [`SPECTRAL_RADIUS`] and D12 = D[z, u], D21 = D[y, w] shifted
//! by 2 so that (A2) and (A3)'s rank conditions hold with margin, D22 = 0; they are stored
//! here to the last bit, so every machine and target solves the same problem.

use crate::error::Result;
use crate::linalg::{Matrix, eye};
use crate::lti::{StateSpace, TimeDomain};
use crate::preview::{Channels, PreviewProblem};

/// Spectral radius of A: the plant is (mildly) unstable.
pub const SPECTRAL_RADIUS: f64 = 1.05;

/// Signal dimensions: lr = 3 as in §1.3; lw = 2, m = 1, p = 2, q = 1.
pub const CHANNELS: Channels = Channels { r: 3, w: 2, u: 1, z: 2, y: 1 };

/// Sample time (the §1.3 example's 0.01 s: N = 1000 is a 10 s preview).
pub const SAMPLE_TIME: f64 = 0.01;

const A: [[f64; 4]; 4] = [
    [-0.1100602833121933, -0.33000399033583344, 0.39109552383279045, 0.8655954762311932],
    [-0.5110496025499178, 0.8387608097191732, 0.33697584216677406, 0.7182181338457257],
    [-0.09064911403571434, -0.7921625605604171, 0.3858351740473929, 0.8197169192179643],
    [-0.2765066765198357, -0.7568937456690651, 0.15483124679423457, 0.9132174440797374],
];

const B: [[f64; 6]; 4] = [
    [
        0.5404130839407095,
        0.2720647209204019,
        0.8145460776075737,
        0.3738097019232427,
        0.3703282383773505,
        -0.15772657517278166,
    ],
    [
        0.25117547111853855,
        -0.08858606463665386,
        -0.8535777536776756,
        0.38975475070464416,
        0.29642706499884053,
        -0.7330230107298841,
    ],
    [
        0.6308339335840949,
        0.7473955756222947,
        0.33573769074562887,
        -0.0466751061493651,
        0.4311378087106015,
        -0.4558693209341296,
    ],
    [
        -0.6166869038850722,
        0.8968006642214965,
        0.1364465326515807,
        0.575360867414459,
        -0.8794802524679035,
        -0.9095583648551309,
    ],
];

const C: [[f64; 4]; 3] = [
    [0.07498483448688154, 0.47200034527166124, -0.27965475805441176, 0.057152335839273816],
    [0.5470204514273744, -0.49848239818350626, 0.8955759317441006, 0.7210104109077535],
    [0.4533123031046944, -0.8744373378324863, -0.6414213267947606, -0.5490969665235712],
];

const D: [[f64; 6]; 3] = [
    [
        -0.572268993882957,
        0.7247767723926493,
        -0.6702328443997294,
        -0.3393300373658419,
        0.6460170344272478,
        2.167325167051398,
    ],
    [
        0.22577719011114072,
        0.5007825170660107,
        0.4581870596260491,
        0.49164653290365257,
        -0.08217733553626627,
        -0.07857452129297515,
    ],
    [0.3704572017897827, -0.3960486507735046, 0.929863780781053, 2.712188754285642, -0.14509676428971163, 0.0],
];

/// G with inputs `[r, w, u]` and outputs `[z, y]` (module documentation).
pub fn plant() -> Result<StateSpace> {
    StateSpace::new(matrix(&A), matrix(&B), matrix(&C), matrix(&D), TimeDomain::Discrete { ts: SAMPLE_TIME })
}

fn matrix<const R: usize, const C: usize>(rows: &[[f64; C]; R]) -> Matrix {
    Matrix::from_fn(R, C, |i, j| rows[i][j])
}

/// The §1.3 preview problem with preview length `n` and Wr = I.
pub fn problem(n: usize) -> Result<PreviewProblem> {
    let g = plant()?;
    let wr = StateSpace::gain(eye(CHANNELS.r), g.domain);
    PreviewProblem::new(g, CHANNELS, wr, n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plant_is_unstable_with_its_rank_margins_and_no_d22() {
        let g = plant().unwrap();
        assert!((crate::linalg::spectral_radius(&g.a).unwrap() - SPECTRAL_RADIUS).abs() < 1e-12);
        assert_eq!((g.order(), g.inputs(), g.outputs()), (4, 6, 3));
        let ch = CHANNELS;
        let u = ch.r + ch.w;
        assert!(g.d[(0, u)] > 1.0 && g.d[(ch.z, ch.r)] > 1.0, "D12 and D21 shifted by 2");
        assert_eq!(g.d[(ch.z, u)], 0.0);
    }
}
