//! Bad input to the efficient H2 synthesis gives an error naming the cause, never a
//! panic.

mod support;

use preview_core::Error;
use preview_core::error::Assumption;
use preview_core::h2;
use preview_core::preview::Information;
use preview_core::random::SplitMix64;
use support::h2::*;
use support::plants::first_order;

#[test]
fn wr_that_is_not_minimum_phase_is_rejected() {
    let mut rng = SplitMix64::new(1);
    let mut shape = Shape::random(&mut rng, false);
    shape.ch.r = 1;
    let mut pr = random_problem(&mut rng, shape, 4);
    // Wr = (z − 2)/(z − 0.5): a zero outside the unit circle.
    pr.wr = first_order(0.5, 1.0, -1.5, 1.0, 0.01);
    let err = h2::synthesise(&pr, Information::Full).unwrap_err();
    assert!(matches!(err, Error::NotOuter { .. }), "{err}");
}

#[test]
fn missing_measurement_noise_names_a5() {
    let mut rng = SplitMix64::new(2);
    let shape = Shape::random(&mut rng, true);
    let mut pr = random_problem(&mut rng, shape, 3);
    let (z, y, r, w) = (shape.ch.z, shape.ch.y, shape.ch.r, shape.ch.w);
    for i in z..z + y {
        for j in r..r + w {
            pr.g.d[(i, j)] = 0.0;
        }
    }
    let err = h2::synthesise(&pr, Information::Output).unwrap_err();
    assert!(matches!(err, Error::Assumption { assumption: Assumption::A5, .. }), "{err}");
}

#[test]
fn unweighted_control_names_a2() {
    let mut rng = SplitMix64::new(3);
    let shape = Shape::random(&mut rng, false);
    let mut pr = random_problem(&mut rng, shape, 2);
    let (z, r, w, u) = (shape.ch.z, shape.ch.r, shape.ch.w, shape.ch.u);
    for i in 0..z {
        for j in r + w..r + w + u {
            pr.g.d[(i, j)] = 0.0;
        }
    }
    let err = h2::synthesise(&pr, Information::Full).unwrap_err();
    assert!(matches!(err, Error::Assumption { assumption: Assumption::A2, .. }), "{err}");
}

#[test]
fn wrong_channel_counts_are_a_dimension_error() {
    let mut rng = SplitMix64::new(4);
    let shape = Shape::random(&mut rng, false);
    let mut pr = random_problem(&mut rng, shape, 2);
    pr.channels.u += 1;
    let err = h2::synthesise(&pr, Information::Full).unwrap_err();
    assert!(matches!(err, Error::Dimension { .. }), "{err}");
}

#[test]
fn controller_step_checks_its_buffers() {
    let mut rng = SplitMix64::new(5);
    let shape = Shape::random(&mut rng, true);
    let pr = random_problem(&mut rng, shape, 3);
    let design = h2::synthesise(&pr, Information::Output).unwrap();
    let mut rt = design.output_feedback.unwrap().controller.runtime();
    let mut u = vec![0.0; shape.ch.u];
    let err = rt.step(&vec![0.0; shape.ch.y + 1], &vec![0.0; shape.ch.r], &mut u).unwrap_err();
    assert!(err.to_string().contains("controller step: y"), "{err}");
}
