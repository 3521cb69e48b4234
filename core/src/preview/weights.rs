//! The weights of the preview problem (DESIGN §1): absorbing Wz and Ww into the plant,
//! G ← diag(Wz, I)·G·diag(I, Ww, I), and checking that Wr is outer.
//!
//! The two interconnections needed here — a series product and a block-diagonal
//! append — are written once, for discrete state spaces, as the minimal products the
//! absorption needs.

use super::Channels;
use crate::error::{Error, Result};
use crate::linalg::{block, block_diag, eye, spectral_radius, zeros, Lu, Matrix};
use crate::lti::{StateSpace, TimeDomain};

/// The shaping weights of a preview problem. `None` means the identity.
#[derive(Debug, Clone, Default)]
pub struct Weights {
    /// Wz (p × p), on the regulated output z.
    pub wz: Option<StateSpace>,
    /// Wr (lr × lr), outer: r = Wr·η_r.
    pub wr: Option<StateSpace>,
    /// Ww (lw × lw), on the non-previewable input w.
    pub ww: Option<StateSpace>,
}

/// `second ∘ first`: the input goes through `first`, then `second`. State `[x₁; x₂]`:
///
/// ```text
/// A = [A₁, 0; B₂C₁, A₂],  B = [B₁; B₂D₁],  C = [D₂C₁, C₂],  D = D₂D₁.
/// ```
pub(crate) fn series(first: &StateSpace, second: &StateSpace) -> StateSpace {
    assert_eq!(first.outputs(), second.inputs(), "series: inner dimensions differ");
    let (n1, n2) = (first.order(), second.order());
    let a = block(&[&[&first.a, &zeros(n1, n2)], &[&(&second.b * &first.c), &second.a]]);
    let b = block(&[&[&first.b], &[&(&second.b * &first.d)]]);
    let c = block(&[&[&(&second.d * &first.c), &second.c]]);
    let d = &second.d * &first.d;
    StateSpace { a, b, c, d, domain: first.domain }
}

/// `diag(S₁, S₂, …)`: the systems side by side, inputs and outputs stacked.
pub(crate) fn append(systems: &[&StateSpace], domain: TimeDomain) -> StateSpace {
    let parts = |f: fn(&StateSpace) -> &Matrix| systems.iter().map(|s| f(s)).collect::<Vec<_>>();
    StateSpace {
        a: block_diag(&parts(|s| &s.a)),
        b: block_diag(&parts(|s| &s.b)),
        c: block_diag(&parts(|s| &s.c)),
        d: block_diag(&parts(|s| &s.d)),
        domain,
    }
}

/// Checks that a weight is `dim × dim` and, when it has states, discrete with the
/// plant's sample time. `field` names it in errors (e.g. `"weights.Wz"`).
pub(crate) fn check_weight(w: &StateSpace, dim: usize, domain: TimeDomain, field: &str, role: &str) -> Result<()> {
    if w.inputs() != dim || w.outputs() != dim {
        return Err(Error::dimension(
            field,
            format!("{dim}×{dim} ({role})"),
            format!("{}×{}", w.outputs(), w.inputs()),
            format!("give {field} {dim} inputs and {dim} outputs"),
        ));
    }
    if w.order() > 0 && w.domain != domain {
        return Err(Error::input(
            field,
            format!("its time domain {:?} differs from the plant's {:?}", w.domain, domain),
            "give the weight as a discrete system with the plant's sample time (discretise it first)",
        ));
    }
    Ok(())
}

/// Absorbs Wz and Ww into the plant: `G ← diag(Wz, I_q)·G·diag(I_lr, Ww, I_m)` (DESIGN §1).
/// The state of the result is `[x_Ww; x_G; x_Wz]`.
pub fn absorb(g: &StateSpace, channels: Channels, wz: Option<&StateSpace>, ww: Option<&StateSpace>) -> Result<StateSpace> {
    let Channels { r, w, u, z, y } = channels;
    let domain = g.domain;
    let identity = |n: usize| StateSpace::gain(eye(n), domain);
    let mut out = g.clone();
    if let Some(ww) = ww {
        check_weight(ww, w, domain, "weights.Ww", "lw × lw, lw = plant.inputs.w")?;
        out = series(&append(&[&identity(r), ww, &identity(u)], domain), &out);
    }
    if let Some(wz) = wz {
        check_weight(wz, z, domain, "weights.Wz", "p × p, p = plant.outputs.z")?;
        out = series(&out, &append(&[wz, &identity(y)], domain));
    }
    Ok(out)
}

/// Checks that Wr is outer: square `lr × lr`, stable, with Dr invertible and
/// Ar − Br·Dr⁻¹·Cr stable (minimum phase), so that the controller can reconstruct
/// η_r = Wr⁻¹·r (DESIGN §1).
pub fn check_outer(wr: &StateSpace, lr: usize, domain: TimeDomain) -> Result<()> {
    check_weight(wr, lr, domain, "weights.Wr", "lr × lr, lr = plant.inputs.r")?;
    let not_outer = |detail: String| Error::NotOuter { detail };
    let rho = spectral_radius(&wr.a)?;
    if rho >= 1.0 {
        return Err(not_outer(format!(
            "weights.Wr is not stable (a pole has modulus {rho:.6} ≥ 1); move its poles inside the unit circle"
        )));
    }
    let d_lu = Lu::new(&wr.d, "weights.Wr.D").map_err(|_| {
        not_outer("weights.Wr.D is singular; give Wr an invertible feed-through D".to_string())
    })?;
    let zeros_matrix = &wr.a - &wr.b * d_lu.solve(&wr.c);
    let rho_zero = spectral_radius(&zeros_matrix)?;
    if rho_zero >= 1.0 {
        return Err(not_outer(format!(
            "weights.Wr is not minimum phase (a zero, an eigenvalue of A − B·D⁻¹·C, has modulus {rho_zero:.6} ≥ 1); move its zeros inside the unit circle"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::{column, from_row_slice};

    fn ts() -> TimeDomain {
        TimeDomain::Discrete { ts: 0.1 }
    }

    fn first_order(pole: f64, b: f64, c: f64, d: f64) -> StateSpace {
        StateSpace::new(
            from_row_slice(1, 1, &[pole]),
            from_row_slice(1, 1, &[b]),
            from_row_slice(1, 1, &[c]),
            from_row_slice(1, 1, &[d]),
            ts(),
        )
        .unwrap()
    }

    /// Markov parameters h₀ = D, h_k = C A^{k−1} B of a SISO system.
    fn markov(s: &StateSpace, count: usize) -> Vec<f64> {
        let mut out = vec![s.d[(0, 0)]];
        let mut ak_b = s.b.clone();
        for _ in 1..count {
            out.push((&s.c * &ak_b)[(0, 0)]);
            ak_b = &s.a * &ak_b;
        }
        out
    }

    #[test]
    fn series_convolves_impulse_responses() {
        let f = first_order(0.5, 1.0, 1.0, 2.0);
        let g = first_order(-0.3, 2.0, 0.5, 1.0);
        let s = series(&f, &g);
        let (hf, hg, hs) = (markov(&f, 6), markov(&g, 6), markov(&s, 6));
        for k in 0..6 {
            let conv: f64 = (0..=k).map(|i| hf[i] * hg[k - i]).sum();
            assert!((hs[k] - conv).abs() < 1e-12, "k = {k}: {} vs {conv}", hs[k]);
        }
    }

    #[test]
    fn outer_checks_name_the_failure() {
        let stable_min_phase = first_order(0.5, 1.0, 0.2, 1.0);
        check_outer(&stable_min_phase, 1, ts()).unwrap();
        let unstable = first_order(1.2, 1.0, 1.0, 1.0);
        assert!(check_outer(&unstable, 1, ts()).unwrap_err().to_string().contains("not stable"));
        // zero at 0.5 − 1·2/1 = −1.5
        let nmp = first_order(0.5, 1.0, 2.0, 1.0);
        assert!(check_outer(&nmp, 1, ts()).unwrap_err().to_string().contains("minimum phase"));
        let singular = first_order(0.5, 1.0, 1.0, 0.0);
        assert!(check_outer(&singular, 1, ts()).unwrap_err().to_string().contains("singular"));
        let wrong = StateSpace::gain(eye(2), ts());
        assert!(check_outer(&wrong, 1, ts()).unwrap_err().to_string().contains("weights.Wr"));
    }

    #[test]
    fn absorb_puts_weights_on_the_right_channels() {
        // Static plant with r, w, u (1 each) to z (1), y (1): D = [[1,2,3],[4,5,6]].
        let g = StateSpace::gain(from_row_slice(2, 3, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]), ts());
        let ch = Channels { r: 1, w: 1, u: 1, z: 1, y: 1 };
        let wz = StateSpace::gain(column(&[10.0]), ts());
        let ww = StateSpace::gain(column(&[-1.0]), ts());
        let out = absorb(&g, ch, Some(&wz), Some(&ww)).unwrap();
        let expected = from_row_slice(2, 3, &[10.0, -20.0, 30.0, 4.0, -5.0, 6.0]);
        assert_eq!(out.d, expected);
        let bad = StateSpace::gain(eye(2), ts());
        let err = absorb(&g, ch, Some(&bad), None).unwrap_err().to_string();
        assert!(err.contains("weights.Wz"), "{err}");
    }
}
