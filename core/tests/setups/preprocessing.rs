//! Pre-processing (§1.4.5): the rig's rotary pre-processor of §10.3 is an instance of the
//! general setup. Against the plant of Fig. 10.11 written out here from Gc, the same
//! problem, norm, γ%,imp and controller; and as a `"preprocessing"` design JSON, the same
//! optimum as the rig's own design.

use crate::designs::{design, rel, synth};
use preview_core::design::Design;
use preview_core::h2;
use preview_core::linalg::{block, from_row_slice, max_abs, sub, to_rows, zeros};
use preview_core::lti::StateSpace;
use preview_core::preview::Information;
use preview_core::rig::preprocessor::{self, rotary_closed_loop};
use serde_json::json;

/// Fig. 10.11 from Gc (inputs [IMotorl, IMotorr, θd], outputs [θs, IMotorrot]) by hand:
/// inputs [r, r̃], outputs [r − θs; IMotorrot].
fn fig_10_11(gc: &StateSpace) -> StateSpace {
    let n = gc.order();
    let b = block(&[&[&zeros(n, 1), &sub(&gc.b, 0, 2, n, 1)]]);
    let c = block(&[&[&-&sub(&gc.c, 0, 0, 1, n)], &[&sub(&gc.c, 1, 0, 1, n)]]);
    let d = from_row_slice(2, 2, &[1.0, -gc.d[(0, 2)], 0.0, gc.d[(1, 2)]]);
    StateSpace::new(gc.a.clone(), b, c, d, gc.domain).unwrap()
}

#[test]
fn rig_pre_processor_is_an_instance_of_the_general_setup() {
    let gc = rotary_closed_loop().unwrap();
    let general = preprocessor::preprocessing(&gc).generalised("rig").unwrap();
    let hand = fig_10_11(&gc);
    for (found, want) in [(&general.plant.b, &hand.b), (&general.plant.c, &hand.c), (&general.plant.d, &hand.d)] {
        assert_eq!(found, want);
    }
    let rig = preprocessor::design().unwrap().synthesise().unwrap();
    let problem = general.problem(preprocessor::PREVIEW).unwrap();
    let ours = h2::synthesise(&problem, Information::Output).unwrap();
    assert!(rel(ours.norm, rig.h2_norm) < 1e-12, "{} vs {}", ours.norm, rig.h2_norm);
    assert!(rel(ours.gamma_imp_percent(), rig.gamma_imp_percent) < 1e-12);
    let (k1, k2) = (ours.output_feedback.unwrap().controller.state_space(), rig.controller.state_space());
    assert!(max_abs(&(&k1.c - &k2.c)) <= 1e-12 * max_abs(&k2.c) && max_abs(&(&k1.d - &k2.d)) <= 1e-12 * max_abs(&k2.d));
}

/// The same problem typed as a `"preprocessing"` setup (Gc's demand column as a state
/// space) gives the rig design's optimum.
#[test]
fn preprocessing_json_gives_the_rig_optimum() {
    let gc = rotary_closed_loop().unwrap();
    let n = gc.order();
    let g = json!({"A": to_rows(gc.a.as_ref()), "B": to_rows(sub(&gc.b, 0, 2, n, 1).as_ref()),
                   "C": to_rows(gc.c.as_ref()), "D": to_rows(sub(&gc.d, 0, 2, 2, 1).as_ref())});
    let setup = design(&json!({
        "Ts": 0.001,
        "setup": {"kind": "preprocessing", "G": g, "tracked": 1, "We": 1000, "Wc": 1, "Wr": 1},
        "preview": 25, "norm": "h2", "information": "output"
    }));
    let rig: Design = preprocessor::design().unwrap().design;
    let (ours, theirs) = (synth(&setup).closed_loop_norm, synth(&rig).closed_loop_norm);
    assert!(rel(ours, theirs) < 1e-12, "{ours} vs {theirs}");
}
