//! The tests' own fixtures against closed forms: the exact Tustin discretisation of the
//! chapter 8 plant (8.1) is the bilinear substitution, and agrees with the rounded plant
//! the thesis prints.

mod support;

use preview_core::linalg::c64;
use support::plants::{chapter8_continuous, tustin};
use support::reference::siso_response;

/// The discretisation is the bilinear substitution: H_d(z) = H_c((2/T)(z − 1)/(z + 1))
/// with H_c = 101/(s(s² + 2s + 101)) evaluated as a rational function.
#[test]
fn tustin_is_the_bilinear_substitution() {
    let ts = 0.001;
    let g = tustin(&chapter8_continuous(), ts);
    for z in [c64::new(0.3, 0.8), c64::new(2.0, 0.0), c64::new((0.01f64).cos(), (0.01f64).sin()), c64::new(-0.5, 0.1)] {
        let s = (z - 1.0) / (z + 1.0) * (2.0 / ts);
        let hc = c64::new(101.0, 0.0) / (s * (s * s + s * 2.0 + 101.0));
        let hd = siso_response(&g, z);
        assert!((hd - hc).norm() <= 1e-10 * hc.norm(), "at {z}: {hd} vs {hc}");
    }
}

/// The printed (rounded) form of (8.1), 1.26e-8 (Z+1)³/((Z−1)(Z² − 1.998Z + 0.998)),
/// agrees to its three printed digits.
#[test]
fn tustin_matches_the_printed_plant() {
    let g = tustin(&chapter8_continuous(), 0.001);
    let z = c64::new(2.0, 0.0);
    let printed = 1.26e-8 * 27.0 / (1.0 * (4.0 - 3.996 + 0.998));
    let ours = siso_response(&g, z);
    assert!((ours.re - printed).abs() < 5e-3 * printed && ours.im.abs() < 1e-20, "{ours} vs {printed}");
}
