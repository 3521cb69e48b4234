//! The poles of K̄ (its IIR part's and the N·lr of its shift register, at the origin) and
//! the zeros of its preview path r(k) → u (y = 0), from the path's structure.

use super::Complex;
use crate::error::Result;
use crate::h2::PreviewController;
use crate::linalg::{block, c64, eigenvalues, sub, zeros};
use crate::lti::{StateSpace, aberth_roots};
use crate::preview::shift_register;

/// The preview path's zeros are found up to this order nk + N·lr. Finding them costs
/// O(d²) a sweep of the root finder at order d (about 3 ms at 150 on the development
/// machine, 50–270 ms at 1000), so beyond it they would take more than a frame.
pub const MAX_ZERO_ORDER: usize = 150;

/// The poles of K̄ with its window's poles at the origin, and (when the path is square
/// and of order at most [`MAX_ZERO_ORDER`]) the zeros of the preview path r(k) → u with
/// the window as states [ξ; r(k−N); …; r(k−1)]; with whether they were computed.
///
/// The zeros come from the path's structure ([`zero_polynomial`] and its roots), or,
/// should the root finder not converge, from the QZ of the realisation.
pub fn pole_zero(k: &PreviewController) -> Result<(Vec<Complex>, Vec<Complex>, bool)> {
    let (nk, lr, n, m) = (k.order(), k.previewed, k.preview, k.c.nrows());
    let mut poles = iir_poles(k)?;
    poles.extend(std::iter::repeat_n(Complex { re: 0.0, im: 0.0 }, n * lr));
    if lr != m || nk + n * lr > MAX_ZERO_ORDER {
        return Ok((poles, Vec::new(), false));
    }
    let kb = k.state_space();
    let zeros = match structured_zeros(&kb, k.measurements, nk, lr, n)? {
        Some(zeros) => zeros,
        None => realisation(&kb, k.measurements, nk, lr, n)?.zeros()?,
    };
    Ok((poles, zeros.into_iter().map(Complex::from).collect(), true))
}

/// The poles of K̄'s IIR part alone: all of a controller that reads no window (noisy
/// preview's full-order controller, whose own state estimates the delay line).
pub fn iir_poles(k: &PreviewController) -> Result<Vec<Complex>> {
    Ok(eigenvalues(&k.a)?.into_iter().map(Complex::from).collect())
}

/// The zeros of the path as the roots of its zero polynomial, those at infinity (the
/// polynomial's degree below nk + N·lr) left out; `None` if the root finder did not
/// converge.
fn structured_zeros(kb: &StateSpace, q: usize, nk: usize, lr: usize, n: usize) -> Result<Option<Vec<c64>>> {
    let radius = balancing_radius(kb, q, lr, n);
    let mut c = zero_polynomial(kb, q, nk, lr, n, radius);
    let largest = c.iter().fold(0.0_f64, |a, x| a.max(x.norm()));
    let negligible = 16.0 * c.len() as f64 * f64::EPSILON * largest;
    while c.last().is_some_and(|x| x.norm() <= negligible) {
        c.pop();
    }
    if c.len() <= 1 {
        return Ok(Some(Vec::new()));
    }
    Ok(aberth_roots(&c).map(|roots| roots.into_iter().map(|y| y * radius).collect()))
}

/// The radius ρ at which the taps' sizes balance, ‖tap_j‖·ρ^j alike from the oldest
/// sample r(k − N) (j = 0) to r(k) (j = N): ρ = (‖tap_0‖/‖tap_N‖)^(1/N), within
/// [10⁻³, 10³] (1 without preview or with a zero end tap). Preview gains usually decay
/// geometrically with the distance ahead, and so do the zero polynomial's coefficients;
/// on the circle of radius ρ they do not, and none is lost below the rounding of the
/// others.
fn balancing_radius(kb: &StateSpace, q: usize, lr: usize, n: usize) -> f64 {
    let tap = |j: usize| {
        let (b, d) = (sub(&kb.b, 0, q + j * lr, kb.b.nrows(), lr), sub(&kb.d, 0, q + j * lr, kb.d.nrows(), lr));
        crate::linalg::norm_fro(&b).hypot(crate::linalg::norm_fro(&d))
    };
    let radius = if n == 0 { 1.0 } else { (tap(0) / tap(n)).powf(1.0 / n as f64) };
    if radius.is_finite() && radius > 0.0 { radius.clamp(1e-3, 1e3) } else { 1.0 }
}

/// The coefficients (ascending) of the zero polynomial of the path in y = z/ρ, of
/// degree at most d = nk + N·lr. With the window states of a zero direction written
/// w_j = t·z^j (j = 0 for r(k−N)), and r(k) = t·z^N, the Rosenbrock system of the
/// realisation of order nk + N·lr reduces to one of order nk + lr,
///
///   n(z) = det [A_K − zI, Σ_j B_j z^j; C_K, Σ_j D_j z^j],   j = 0 … N,
///
/// B_j, D_j the columns of K̄ on r(k − N + j). It is evaluated at ρ times the d + 1
/// roots of unity, an O(nk·N·lr) Horner sum and an (nk + lr)-square determinant each,
/// and its coefficients recovered by the inverse discrete Fourier transform
/// (interpolation at the roots of unity is perfectly conditioned).
fn zero_polynomial(kb: &StateSpace, q: usize, nk: usize, lr: usize, n: usize, radius: f64) -> Vec<c64> {
    let points = nk + n * lr + 1;
    let unit: Vec<c64> = (0..points).map(|k| c64::cis(std::f64::consts::TAU * k as f64 / points as f64)).collect();
    let values: Vec<c64> = unit.iter().map(|&w| rosenbrock_determinant(kb, q, nk, lr, n, w * radius)).collect();
    (0..points)
        .map(|j| {
            let sum: c64 = values.iter().enumerate().map(|(k, v)| v * unit[j * k % points].conj()).sum();
            c64::new(sum.re / points as f64, 0.0)
        })
        .collect()
}

/// n(z) of [`zero_polynomial`] at one point.
fn rosenbrock_determinant(kb: &StateSpace, q: usize, nk: usize, lr: usize, n: usize, z: c64) -> c64 {
    let size = nk + lr;
    let tap_sum = |mat: &crate::linalg::Matrix, i: usize, col: usize| {
        (0..=n).rev().fold(c64::new(0.0, 0.0), |acc, j| acc * z + mat[(i, q + j * lr + col)])
    };
    let system = faer::Mat::<c64>::from_fn(size, size, |i, j| match (i < nk, j < nk) {
        (true, true) => c64::new(kb.a[(i, j)], 0.0) - if i == j { z } else { c64::new(0.0, 0.0) },
        (true, false) => tap_sum(&kb.b, i, j - nk),
        (false, true) => c64::new(kb.c[(i - nk, j)], 0.0),
        (false, false) => tap_sum(&kb.d, i - nk, j - nk),
    });
    system.determinant()
}

/// The path as a state space of order nk + N·lr, the window as states.
fn realisation(kb: &StateSpace, q: usize, nk: usize, lr: usize, n: usize) -> Result<StateSpace> {
    let m = kb.c.nrows();
    let np = n * lr;
    let window = |mat: &crate::linalg::Matrix, rows: usize| (sub(mat, 0, q, rows, np), sub(mat, 0, q + np, rows, lr));
    let (b_p, b_r) = window(&kb.b, nk);
    let (d_p, d_r) = window(&kb.d, m);
    // The shift register: block i ← block i + 1, the last ← r(k).
    let (shift, entry, _) = shift_register(n, lr);
    StateSpace::new(
        block(&[&[&kb.a, &b_p], &[&zeros(np, nk), &shift]]),
        block(&[&[&b_r], &[&entry]]),
        block(&[&[&kb.c, &d_p]]),
        d_r,
        kb.domain,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::{Design, Levels, Synthesis};
    use crate::lti::assert_same_roots;

    /// The preview controller K̄ of a preset's design at preview `n`.
    fn controller(preset: &str, n: usize) -> PreviewController {
        let text = std::fs::read_to_string(format!("{}/../www/presets/{preset}.json", env!("CARGO_MANIFEST_DIR")))
            .expect("the preset");
        let mut design: serde_json::Value = serde_json::from_str::<serde_json::Value>(&text).unwrap()["design"].clone();
        design["preview"] = n.into();
        let design = Design::from_value(&design).unwrap();
        Synthesis::of(&design, Levels::AsAsked).unwrap().controller
    }

    /// The largest σ_min/σ_max over `zeros` of the realisation's Rosenbrock matrix
    /// [A − zI, B; C, D] (of order nk + N·lr + lr, not the zero polynomial's): how far
    /// each is from being an exact zero.
    fn residual(path: &StateSpace, zeros: &[c64]) -> f64 {
        let (n, m) = (path.order(), path.inputs());
        let entry = |z: c64, i: usize, j: usize| -> c64 {
            let v = match (i < n, j < n) {
                (true, true) => path.a[(i, j)],
                (true, false) => path.b[(i, j - n)],
                (false, true) => path.c[(i - n, j)],
                (false, false) => path.d[(i - n, j - n)],
            };
            c64::new(v, 0.0) - if i == j && i < n { z } else { c64::new(0.0, 0.0) }
        };
        zeros
            .iter()
            .map(|&z| {
                let sv = faer::Mat::<c64>::from_fn(n + m, n + m, |i, j| entry(z, i, j)).singular_values().unwrap();
                sv[sv.len() - 1] / sv[0]
            })
            .fold(0.0, f64::max)
    }

    /// The zeros from the path's structure are those the QZ of its realisation finds,
    /// on the square presets (one and two previewed signals, H2 and H∞) at several N, and
    /// K_r is at least as small at them. Zeros of long FIR paths are ill-conditioned: at
    /// ch. 8's N = 100 the two disagree by 1.5e-6, where the structured zero has |K_r| =
    /// 8e-6 and the QZ's 1e-3.
    #[test]
    fn structured_zeros_are_the_realisations() {
        for preset in ["siso_h2", "siso_hinf", "ch8_we1000", "ch8_we_integral", "toolbox_demo", "tracking-integral"] {
            for n in [0, 1, 7, 40, 100] {
                let k = controller(preset, n);
                if k.previewed != k.c.nrows() {
                    continue;
                }
                let kb = k.state_space();
                let (q, nk, lr) = (k.measurements, k.order(), k.previewed);
                let got = structured_zeros(&kb, q, nk, lr, n).unwrap().expect("converged");
                let path = realisation(&kb, q, nk, lr, n).unwrap();
                let want = path.zeros().unwrap();
                assert_same_roots(&got, &want, 1e-5, &format!("{preset}, N = {n}"));
                if lr == 1 {
                    let (ours, qz) = (residual(&path, &got), residual(&path, &want));
                    assert!(
                        ours <= 2.0 * qz + 1e-12,
                        "{preset}, N = {n}: σ_min/σ_max {ours:e} at ours, {qz:e} at the QZ's"
                    );
                }
            }
        }
    }
}
