//! The recursive construction of the full-information DARE solution (thesis §5.1,
//! Lemma 5.1, eq. 5.4) and the receding-horizon sequence Λ of (5.7) (§5.2), for Wr = I
//! and no w, as in chapter 5.
//!
//! Both work on the augmented matrices of (5.2) and cost O(N³) per step: they are an
//! independent oracle for the efficient solution (X[N] = Λ(N), eq. 5.10), not a
//! synthesis route.

use crate::error::Result;
use crate::linalg::{Lu, Matrix, block, block_diag, eye, symmetrize, transpose, zeros};
use crate::preview::PlantPartitions;

/// The full-information plant (5.2) for preview length `n`, Wr = I and no w: the state
/// [x_g; r(k−N); …; r(k−1)], returned as (A, B2, C1).
pub fn augmented_plant(p: &PlantPartitions, n: usize) -> (Matrix, Matrix, Matrix) {
    let (ng, lr) = (p.ag.nrows(), p.b1gr.ncols());
    let np = n * lr;
    if n == 0 {
        return (p.ag.clone(), p.b2g.clone(), p.c1g.clone());
    }
    // Cp = [I, 0, …, 0]; Ap has identity blocks on the first block super-diagonal.
    let cp = Matrix::from_fn(lr, np, |i, j| if i == j { 1.0 } else { 0.0 });
    let ap = Matrix::from_fn(np, np, |i, j| if j == i + lr { 1.0 } else { 0.0 });
    let a = block(&[&[&p.ag, &(&p.b1gr * &cp)], &[&zeros(np, ng), &ap]]);
    let b2 = block(&[&[&p.b2g], &[&zeros(np, p.b2g.ncols())]]);
    let c1 = block(&[&[&p.c1g, &(&p.d11gr * &cp)]]);
    (a, b2, c1)
}

/// One step of the Riccati difference operator of (5.4)/(5.7):
/// A'ΛA + C1'C1 − (A'ΛB2 + C1'D12)(D12'D12 + B2'ΛB2)⁻¹(B2'ΛA + D12'C1).
pub fn riccati_step(a: &Matrix, b2: &Matrix, c1: &Matrix, d12: &Matrix, lambda: &Matrix) -> Result<Matrix> {
    let lb = lambda * b2;
    let r = transpose(d12) * d12 + transpose(b2) * &lb;
    let l = transpose(&lb) * a + transpose(d12) * c1;
    let gain = Lu::new(&r, "D12'D12 + B2'ΛB2 in the Riccati recursion (5.7)")?.solve(&l);
    let mut next = transpose(a) * lambda * a + transpose(c1) * c1 - transpose(&l) * gain;
    symmetrize(&mut next);
    Ok(next)
}

/// Eq. (5.4): the stabilising solution X[N+1] from X[N] (Lemma 5.1), with X[0] = Xgg.
pub fn next_solution(p: &PlantPartitions, n: usize, x: &Matrix) -> Result<Matrix> {
    let (a, b2, c1) = augmented_plant(p, n + 1);
    let lr = p.b1gr.ncols();
    riccati_step(&a, &b2, &c1, &p.d12, &block_diag(&[x, &zeros(lr, lr)]))
}

/// Λ(N) of (5.7): N steps of the Riccati difference equation of the N-preview plant,
/// from the terminal cost Δ = diag(Xgg, 0) of (5.9). By (5.10) this equals X[N].
pub fn receding_horizon(p: &PlantPartitions, xgg: &Matrix, n: usize) -> Result<Matrix> {
    let (a, b2, c1) = augmented_plant(p, n);
    let lr = p.b1gr.ncols();
    let mut lambda = block_diag(&[xgg, &zeros(n * lr, n * lr)]);
    for _ in 0..n {
        lambda = riccati_step(&a, &b2, &c1, &p.d12, &lambda)?;
    }
    Ok(lambda)
}

/// The receding-horizon control (5.8) for the state [x_g; x_p] and the newest sample
/// r(k): the gains (F2, F0r) computed from Λ(N), which equal the H2-optimal preview
/// gains [F2g, F2p] and F0r of Corollary 4.3 for Wr = I.
pub fn receding_horizon_gains(p: &PlantPartitions, lambda: &Matrix, n: usize) -> Result<(Matrix, Matrix)> {
    let (a, b2, c1) = augmented_plant(p, n);
    let lr = p.b1gr.ncols();
    // B1 (the r column) of (5.2): r(k) enters the bottom block (or G when N = 0).
    let (b1, d11) = if n == 0 {
        (p.b1gr.clone(), p.d11gr.clone())
    } else {
        let ng = p.ag.nrows();
        (block(&[&[&zeros(ng + (n - 1) * lr, lr)], &[&eye(lr)]]), zeros(p.d12.nrows(), lr))
    };
    let lb = lambda * &b2;
    let r = transpose(&p.d12) * &p.d12 + transpose(&b2) * &lb;
    let lu = Lu::new(&r, "D12'D12 + B2'Λ(N)B2 in (5.8)")?;
    let f2 = -lu.solve(&(transpose(&lb) * &a + transpose(&p.d12) * &c1));
    let f0 = -lu.solve(&(transpose(&lb) * &b1 + transpose(&p.d12) * &d11));
    Ok((f2, f0))
}
