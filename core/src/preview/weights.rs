//! The weights of the preview problem (docs/formulation.md): absorbing Wz and Ww into the plant,
//! G ← diag(Wz, I)·G·diag(I, Ww, I), and checking that Wr is outer.
//! The products are [`crate::lti::series`] and [`crate::lti::append`].

use super::Channels;
use crate::error::{Error, Result};
use crate::linalg::{Lu, eye, spectral_radius};
use crate::lti::{StateSpace, TimeDomain, append, series};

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

/// Absorbs Wz and Ww into the plant: `G ← diag(Wz, I_q)·G·diag(I_lr, Ww, I_m)` (docs/formulation.md).
/// The state of the result is `[x_Ww; x_G; x_Wz]`.
pub fn absorb(
    g: &StateSpace,
    channels: Channels,
    wz: Option<&StateSpace>,
    ww: Option<&StateSpace>,
) -> Result<StateSpace> {
    let Channels { r, w, u, z, y } = channels;
    let domain = g.domain;
    let identity = |n: usize| StateSpace::gain(eye(n), domain);
    // A static weight carries no dynamics, so it takes the plant's domain whatever it says.
    let in_domain = |w: &StateSpace| StateSpace { domain: if w.order() == 0 { domain } else { w.domain }, ..w.clone() };
    let mut out = g.clone();
    if let Some(ww) = ww {
        check_weight(ww, w, domain, "weights.Ww", "lw × lw, lw = plant.inputs.w")?;
        out = series(&append(&[&identity(r), &in_domain(ww), &identity(u)])?, &out)?;
    }
    if let Some(wz) = wz {
        check_weight(wz, z, domain, "weights.Wz", "p × p, p = plant.outputs.z")?;
        out = series(&out, &append(&[&in_domain(wz), &identity(y)])?)?;
    }
    Ok(out)
}

/// Checks that Wr is outer: square `lr × lr`, stable, with Dr invertible and
/// Ar − Br·Dr⁻¹·Cr stable (minimum phase), so that the controller can reconstruct
/// η_r = Wr⁻¹·r (docs/formulation.md).
pub fn check_outer(wr: &StateSpace, lr: usize, domain: TimeDomain) -> Result<()> {
    check_weight(wr, lr, domain, "weights.Wr", "lr × lr, lr = plant.inputs.r")?;
    let not_outer = |detail: String| Error::NotOuter { detail };
    let rho = spectral_radius(&wr.a)?;
    if rho >= 1.0 {
        return Err(not_outer(format!(
            "weights.Wr is not stable (a pole has modulus {rho:.6} ≥ 1); move its poles inside the unit circle"
        )));
    }
    let d_lu = Lu::new(&wr.d, "weights.Wr.D")
        .map_err(|_| not_outer("weights.Wr.D is singular; give Wr an invertible feed-through D".to_string()))?;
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
