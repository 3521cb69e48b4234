//! Fixed-lag smoothing (§1.4.6) through the dual preview problem and the efficient
//! full-information synthesis, against a Kalman fixed-lag smoother written here: the
//! filter of the model augmented with the lagged states x(k−1), …, x(k−N), its Riccati
//! equation iterated to its fixed point, and the filtered error covariance of x(k−N).

use crate::designs::{design, rel, synth, with};
use preview_core::linalg::{Matrix, block, eye, from_row_slice, inverse, transpose, zeros};
use serde_json::{Value, json};

const A: [f64; 4] = [0.95, 0.1, -0.1, 0.9];
const B: [f64; 4] = [1.0, 0.0, 0.3, 0.5];
const L: [f64; 2] = [1.0, 0.5];
const C: [f64; 2] = [0.5, 1.0];
const NOISE: f64 = 1.0;

/// x⁺ = Ax + Bw, s = Lx, y = Cx + 0.4v, smoothed N samples late.
fn smoothing(n: usize) -> Value {
    json!({
        "Ts": 1.0,
        "setup": {"kind": "smoothing", "estimated": 1, "noise": NOISE,
                  "G": {"A": [[A[0], A[1]], [A[2], A[3]]], "B": [[B[0], B[1]], [B[2], B[3]]],
                        "C": [[L[0], L[1]], [C[0], C[1]]], "D": [[0.0, 0.0], [0.0, 0.0]]}},
        "preview": n, "norm": "h2", "information": "full"
    })
}

/// E|s(k−N) − ŝ(k)|² of the steady-state Kalman fixed-lag smoother given y(0), …, y(k).
fn kalman_fixed_lag_variance(lag: usize) -> f64 {
    let (a, b) = (from_row_slice(2, 2, &A), from_row_slice(2, 2, &B));
    let dim = 2 * (lag + 1);
    // X = [x(k); x(k−1); …; x(k−N)]: X⁺ = 𝔸X + 𝔹w, y = ℍX + 0.4v.
    let mut big_a = zeros(dim, dim);
    big_a.as_mut().submatrix_mut(0, 0, 2, 2).copy_from(a.as_ref());
    for j in 0..lag {
        big_a.as_mut().submatrix_mut(2 * (j + 1), 2 * j, 2, 2).copy_from(eye(2).as_ref());
    }
    let big_b = block(&[&[&b], &[&zeros(dim - 2, 2)]]);
    let mut h = zeros(1, dim);
    h[(0, 0)] = C[0];
    h[(0, 1)] = C[1];
    let q = &big_b * transpose(&big_b);
    let r = NOISE * NOISE;
    let filtered = |p: &Matrix| {
        let s = inverse(&(&h * p * transpose(&h) + from_row_slice(1, 1, &[r])), "S").unwrap();
        p - p * transpose(&h) * s * &h * p
    };
    let mut p = zeros(dim, dim);
    for _ in 0..20_000 {
        let next = &big_a * filtered(&p) * transpose(&big_a) + &q;
        let change = (&next - &p).norm_max();
        p = next;
        if change < 1e-16 {
            break;
        }
    }
    let pf = filtered(&p);
    let mut ell = zeros(1, dim);
    ell[(0, dim - 2)] = L[0];
    ell[(0, dim - 1)] = L[1];
    (&ell * pf * transpose(&ell))[(0, 0)]
}

#[test]
fn dual_preview_norm_is_the_kalman_smoother_error_variance() {
    let mut last = f64::INFINITY;
    for n in 0..=8 {
        let norm = synth(&design(&smoothing(n))).closed_loop_norm;
        let variance = kalman_fixed_lag_variance(n);
        assert!(rel(norm * norm, variance) < 1e-9, "N = {n}: ‖·‖₂² = {} vs Kalman {variance}", norm * norm);
        assert!(variance <= last * (1.0 + 1e-12), "more lag cannot hurt");
        last = variance;
    }
    let (filtered, smoothed) = (kalman_fixed_lag_variance(0), kalman_fixed_lag_variance(8));
    assert!(smoothed < 0.9 * filtered, "smoothing should help here: {smoothed} vs {filtered}");
}

#[test]
fn efficient_equals_brute_force() {
    let efficient = synth(&design(&smoothing(5))).closed_loop_norm;
    let brute = synth(&design(&with(&smoothing(5), "method", json!("brute-force")))).closed_loop_norm;
    assert!(rel(efficient, brute) < 1e-9, "{efficient} vs {brute}");
}
