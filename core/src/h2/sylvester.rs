//! The Stein (discrete Sylvester) equation `X = A₁ X A₂ + C` with two different
//! coefficient matrices, as in (4.22) where A₁ = A'cg (ng × ng) and A₂ = Ar (nr × nr).

use crate::error::Result;
use crate::linalg::{Lu, Matrix, zeros};

/// Solves `X = A₁ X A₂ + C` (X is n × k) through its Kronecker form
/// `(I − A₂' ⊗ A₁) vec X = vec C`, an nk-sized linear system. Both A₁ and A₂ are stable
/// in every use here, so σμ ≠ 1 for σ ∈ λ(A₁), μ ∈ λ(A₂) and the solution is unique
/// (Lancaster and Rodman, cited after Lemma 4.1). `what` names the equation in errors.
pub(crate) fn solve_stein_sylvester(a1: &Matrix, a2: &Matrix, c: &Matrix, what: &str) -> Result<Matrix> {
    let (n, k) = (a1.nrows(), a2.nrows());
    if n == 0 || k == 0 {
        return Ok(zeros(n, k));
    }
    // Row (i + n·j) of the system is entry (i, j) of X − A₁ X A₂, whose coefficient on
    // X(p, q) is δ_ip δ_jq − A₁(i, p) A₂(q, j).
    let size = n * k;
    let mut m = zeros(size, size);
    for j in 0..k {
        for q in 0..k {
            let a2qj = a2[(q, j)];
            for i in 0..n {
                for p in 0..n {
                    m[(i + n * j, p + n * q)] = -a1[(i, p)] * a2qj;
                }
            }
        }
    }
    for d in 0..size {
        m[(d, d)] += 1.0;
    }
    let rhs = Matrix::from_fn(size, 1, |r, _| c[(r % n, r / n)]);
    let v = Lu::new(&m, what)?.solve(&rhs);
    Ok(Matrix::from_fn(n, k, |i, j| v[(i + n * j, 0)]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::{from_row_slice, norm_fro};

    #[test]
    fn solution_satisfies_the_equation() {
        let a1 = from_row_slice(3, 3, &[0.5, 0.2, -0.1, 0.0, -0.3, 0.4, 0.1, 0.1, 0.6]);
        let a2 = from_row_slice(2, 2, &[0.7, -0.2, 0.3, 0.1]);
        let c = from_row_slice(3, 2, &[1.0, 2.0, -1.0, 0.5, 0.0, 3.0]);
        let x = solve_stein_sylvester(&a1, &a2, &c, "test").unwrap();
        let res = &a1 * &x * &a2 + &c - &x;
        assert!(norm_fro(&res) < 1e-13 * norm_fro(&x), "residual {}", norm_fro(&res));
    }
}
