//! The plant map's round trip on every form of G: roots read from the setup, moved,
//! written back as text and read again, against closed forms.

use super::*;

fn c(re: f64, im: f64) -> c64 {
    c64::new(re, im)
}

fn setup(g: Value, domain: &str) -> Value {
    json!({"kind": "tracking", "G": g, "domain": domain, "We": 1})
}

/// Whether `found` holds exactly the roots `expected` (in any order) to `tol`, relative
/// to max(1, |root|).
fn same_roots(found: &[c64], expected: &[c64], tol: f64) -> bool {
    let mut left = found.to_vec();
    found.len() == expected.len()
        && expected.iter().all(|&r| {
            let nearest = left.iter().map(|q| (q - r).norm()).enumerate().min_by(|a, b| a.1.total_cmp(&b.1));
            match nearest {
                Some((i, d)) if d <= tol * r.norm().max(1.0) => {
                    left.swap_remove(i);
                    true
                }
                _ => false,
            }
        })
}

fn roots_of(setup: &Value, ts: f64, channel: Option<Channel>) -> ChannelRoots {
    channel_roots(setup, ts, channel).unwrap_or_else(|e| panic!("{setup}: {e}"))
}

#[test]
fn a_transfer_function_reads_and_moves() {
    // The thesis' chapter 8 plant: an integrator and the pair −1 ± 10j, DC (velocity) gain 1.
    let s = setup(json!({"tf": "101/(s*(s^2 + 2*s + 101))"}), "continuous");
    let g = roots_of(&s, 0.001, None);
    assert_eq!((g.form, g.outputs, g.inputs, g.channel), (PlantForm::Tf, 1, 1, Channel::default()));
    assert!(same_roots(&g.zpk.poles, &[c(0.0, 0.0), c(-1.0, 10.0), c(-1.0, -10.0)], 1e-12));
    assert!(g.zpk.zeros.is_empty() && (g.zpk.gain - 101.0).abs() < 1e-12);
    // Move the pair to −1.5 ± 10j holding the DC gain: k = |p|² = 102.25.
    let poles = vec![c(0.0, 0.0), c(-1.5, 10.0), c(-1.5, -10.0)];
    let moved = with_roots(&s, 0.001, Channel::default(), (vec![], poles.clone()), GainLock::Dc, 1.0).unwrap();
    assert_eq!(moved, json!({"tf": "102.25/(s (s^2 + 3 s + 102.25))"}));
    let again = roots_of(&setup(moved, "continuous"), 0.001, None);
    assert!(same_roots(&again.zpk.poles, &poles, 1e-12));
    assert!((again.zpk.gain_at(GainLock::Dc) - 1.0).abs() < 1e-12);
    // High-frequency lock: the leading coefficient stays 101.
    let moved = with_roots(&s, 0.001, Channel::default(), (vec![], poles), GainLock::HighFrequency, 101.0).unwrap();
    assert_eq!(moved, json!({"tf": "101/(s (s^2 + 3 s + 102.25))"}));
}

#[test]
fn continuous_roots_are_also_shown_discretised() {
    // Tustin at Ts = 0.1: the pole −1 maps to (1 − 0.05)/(1 + 0.05), and the relative
    // degree 1 puts a zero at z = −1; ZOH maps the pole to e^−0.1 and adds no zero.
    let mut s = setup(json!({"tf": "1/(s + 1)"}), "continuous");
    let (poles, zeros) = roots_of(&s, 0.1, None).discrete.unwrap();
    assert!(same_roots(&poles, &[c(0.95 / 1.05, 0.0)], 1e-12) && same_roots(&zeros, &[c(-1.0, 0.0)], 1e-12));
    s["discretise"] = json!("zoh");
    let (poles, zeros) = roots_of(&s, 0.1, None).discrete.unwrap();
    assert!(same_roots(&poles, &[c((-0.1f64).exp(), 0.0)], 1e-12) && zeros.is_empty(), "{zeros:?}");
    // A discrete G is its own discretisation; an improper one has none.
    let d = roots_of(&setup(json!({"tf": "(z - 0.5)/(z - 0.9)"}), "discrete"), 1.0, None);
    assert_eq!(d.discrete, Some((d.zpk.poles.clone(), d.zpk.zeros.clone())));
    assert_eq!(roots_of(&setup(json!({"tf": "s^2/(s + 1)"}), "continuous"), 0.1, None).discrete, None);
}

#[test]
fn zero_pole_gain_round_trips_exactly() {
    let s = setup(json!({"zpk": {"zeros": [0.5], "poles": [[0.9, 0.1], [0.9, -0.1]], "gain": 2}}), "discrete");
    let g = roots_of(&s, 0.01, None);
    assert_eq!(g.form, PlantForm::Zpk);
    let dc = g.zpk.gain_at(GainLock::Dc);
    // G(1) = 2·0.5/((0.1)² + (0.1)²) = 50.
    assert!((dc - 50.0).abs() < 1e-12, "{dc}");
    let zeros = vec![c(0.25, 0.0)];
    let poles = vec![c(0.95, 0.2), c(0.95, -0.2)];
    let moved = with_roots(&s, 0.01, Channel::default(), (zeros.clone(), poles.clone()), GainLock::Dc, dc).unwrap();
    // G(1) = k·0.75/(0.05² + 0.2²) = 50 ⇒ k = 50·0.0425/0.75.
    let k = round_significant(50.0 * 0.0425 / 0.75);
    assert_eq!(moved, json!({"zpk": {"zeros": [0.25], "poles": [[0.95, 0.2], [0.95, -0.2]], "gain": k}}));
    let again = roots_of(&setup(moved, "discrete"), 0.01, None);
    assert_eq!((&again.zpk.zeros, &again.zpk.poles), (&zeros, &poles));
    assert!((again.zpk.gain_at(GainLock::Dc) - 50.0).abs() < 1e-12);
}

#[test]
fn transfer_matrix_channels_are_picked_and_edited_alone() {
    let rows = json!([["1/(s+1)", "2/(s+3)"], ["(s-1)/(s^2+2*s+5)", "0.5"]]);
    let s = setup(json!({"tf": rows}), "continuous");
    let pick = Channel { output: 1, input: 0 };
    let g = roots_of(&s, 0.01, Some(pick));
    assert_eq!((g.form, g.outputs, g.inputs), (PlantForm::TfMatrix, 2, 2));
    assert!(same_roots(&g.zpk.zeros, &[c(1.0, 0.0)], 1e-12));
    assert!(same_roots(&g.zpk.poles, &[c(-1.0, 2.0), c(-1.0, -2.0)], 1e-12));
    assert!((g.zpk.gain_at(GainLock::Dc) + 0.2).abs() < 1e-12);
    let poles = vec![c(-2.0, 2.0), c(-2.0, -2.0)];
    let moved = with_roots(&s, 0.01, pick, (g.zpk.zeros.clone(), poles.clone()), GainLock::Dc, -0.2).unwrap();
    let cells = &moved["tf"];
    assert_eq!((&cells[0][0], &cells[0][1], &cells[1][1]), (&rows[0][0], &rows[0][1], &rows[1][1]));
    // −0.2 = k·(−1)/8 ⇒ k = 1.6.
    assert_eq!(cells[1][0], json!("1.6 (s - 1)/(s^2 + 4 s + 8)"));
    let again = roots_of(&setup(moved, "continuous"), 0.01, Some(pick));
    assert!(same_roots(&again.zpk.poles, &poles, 1e-12));
    // The constant entry has no roots and keeps G's domain.
    let constant = roots_of(&s, 0.01, Some(Channel { output: 1, input: 1 }));
    assert!(constant.zpk.poles.is_empty() && constant.zpk.gain == 0.5 && !constant.zpk.domain.is_discrete());
    let e = channel_roots(&s, 0.01, Some(Channel { output: 2, input: 0 })).unwrap_err().to_string();
    assert!(e.starts_with("channel: G has 2 outputs, so it has no output 3"), "{e}");
}

#[test]
fn state_space_channels_are_shown_not_edited() {
    // A = diag(−1, −3), B = [1; 1], C = [1 0; 0.5 0.5]: G = [1/(s+1); (s+2)/((s+1)(s+3))].
    let ss = json!({"A": [[-1, 0], [0, -3]], "B": [[1], [1]], "C": [[1, 0], [0.5, 0.5]], "D": [[0], [0]]});
    let s = setup(ss, "continuous");
    let lower = roots_of(&s, 0.01, Some(Channel { output: 1, input: 0 }));
    assert_eq!((lower.form, lower.outputs, lower.inputs), (PlantForm::StateSpace, 2, 1));
    assert!(same_roots(&lower.zpk.poles, &[c(-1.0, 0.0), c(-3.0, 0.0)], 1e-12));
    assert!(same_roots(&lower.zpk.zeros, &[c(-2.0, 0.0)], 1e-12));
    assert!((lower.zpk.gain - 1.0).abs() < 1e-12);
    // The first output does not see the mode −3: the channel's minimal realisation drops it.
    let upper = roots_of(&s, 0.01, Some(Channel { output: 0, input: 0 }));
    assert!(same_roots(&upper.zpk.poles, &[c(-1.0, 0.0)], 1e-12) && upper.zpk.zeros.is_empty());
    assert!(!PlantForm::StateSpace.editable());
    let e = with_roots(&s, 0.01, Channel::default(), (vec![], vec![c(-2.0, 0.0)]), GainLock::Dc, 1.0).unwrap_err();
    assert!(e.to_string().starts_with("setup.G: is in state-space form"), "{e}");
}

#[test]
fn the_default_channel_starts_at_the_first_control() {
    let rows = json!([["1/(z-0.5)", "1/(z-0.8)"]]);
    let s = json!({"kind": "disturbance", "G": {"tf": rows}, "We": 2});
    let g = roots_of(&s, 0.1, None);
    assert_eq!((g.first_control, g.channel), (1, Channel { output: 0, input: 1 }));
    assert!(same_roots(&g.zpk.poles, &[c(0.8, 0.0)], 1e-12));
}

#[test]
fn bad_input_names_the_field() {
    let error = |s: Value, ts: f64| channel_roots(&s, ts, None).unwrap_err().to_string();
    assert!(error(setup(json!({"tf": "1/(z-0.5)"}), "continuous"), 0.1).starts_with("setup.G.tf: is written in z"));
    assert!(error(setup(json!({"tf": "1/(s+1)"}), "continuous"), f64::NAN).starts_with("Ts:"));
    assert!(error(setup(json!({"zpk": {"poles": [[1, 2]], "gain": 1}}), "discrete"), 0.1).contains("conjugate"));
    let s = setup(json!({"tf": "1/(z-0.5)"}), "discrete");
    let e = with_roots(&s, 0.1, Channel::default(), (vec![], vec![c(0.5, 0.5)]), GainLock::Dc, 1.0).unwrap_err();
    assert!(e.to_string().starts_with("setup.G.tf: ") && e.to_string().contains("conjugate"), "{e}");
}
