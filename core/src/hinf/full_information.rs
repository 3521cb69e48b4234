//! Efficient H∞ full-information preview synthesis (thesis §6.2.2, Algorithm 6.1): the
//! existence test of Lemma 6.9 on the reduced (ng+nr)-sized DARE of Theorem 6.8 and
//! Xgg (Lemma 6.12), and the controller (6.5) on `[x_g; x_p; x_r; η_r; w]`.
//!
//! The controller needs L̄ = L + B'XA of the augmented DARE (the role of B'X in
//! Lemma 6.11). We obtain it without forming X: each reduction (Lemma 6.4) keeps
//! R̄ = R + B'XB (6.28) and satisfies L̄(j)·T1(j) = L̄(j+1) and L̄(j)·T2(j) = −R̄·W(j)
//! (from M[T2; V; W] = 0 and V = X T2, Lemma 6.3), so
//! L̄ = L̄(N)β(N)' − R̄·Σ_j W(j)T2(j)'β(j)'. With β(j) of Lemma 6.10 this is one backward
//! sweep over the steps, O(N) plant-sized products ([`gain`]).

use super::balance::{StateScaling, balance};
use super::reduction::{DareData, Recursion, SingularStep, Sizes, WeightData, weight_data};
use crate::error::{Error, Result, RiccatiFailure};
use crate::linalg::balance::congruence_down;
use crate::linalg::convert::{from_nalgebra, to_dmatrix};
use crate::linalg::{Lu, Matrix, hstack, spectral_radius, sub, symmetric_eigenvalues, symmetrize, transpose};
use crate::preview::{PlantPartitions, PreviewProblem};
use crate::regulator::{FULL_INFORMATION_ASSUMPTIONS, FullInformationGain, GeneralisedPlant, check_assumptions};
use crate::riccati::{Dare, DareSolution, SolutionReport};

/// Why the efficient full-information test rejects a level γ.
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    /// The reduced DARE (6.59) has no stabilising solution.
    Riccati(RiccatiFailure),
    /// ∇ < 0 (6.4) fails for the reduced DARE.
    NotFeasible { max_eigenvalue: f64 },
    /// Condition 2 of Lemma 6.9 fails: Ag − B2g(D12'D12 + B2g'XggB2g)⁻¹(…) is not stable.
    NotStabilising { spectral_radius: f64 },
    /// The estimation DARE (6.76) has no stabilising solution.
    FilterRiccati(RiccatiFailure),
    /// Yg ≥ 0 fails.
    FilterNotNonnegative { min_eigenvalue: f64 },
    /// S̄g1 − S̄g2 S̄g3⁻¹ S̄g2' < 0 fails for (6.76).
    FilterNotFeasible { max_eigenvalue: f64 },
    /// ρ(Xgg·Yg) < γ² fails (Algorithm 6.2, step 5).
    Coupling { spectral_radius: f64, gamma_squared: f64 },
    /// A reduction step or the reduced DARE is singular at this γ (a point-set failure,
    /// §7.3): the verdict is unknown, try a nearby γ.
    Singular { detail: String },
}

impl Failure {
    /// Whether the failure is a point-set (numerical) one or a failure of the Riccati
    /// solvers, rather than a verdict on γ.
    pub fn is_singular(&self) -> bool {
        match self {
            Failure::Singular { .. } => true,
            Failure::Riccati(f) | Failure::FilterRiccati(f) => !f.decides_existence(),
            _ => false,
        }
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Riccati(e) => {
                write!(
                    f,
                    "no full-information controller reaches this level (the reduced DARE (6.59) has no stabilising solution: {e})"
                )
            }
            Failure::NotFeasible { max_eigenvalue } => {
                write!(
                    f,
                    "the worst-case disturbance is not bounded at this level (∇ < 0 of (6.4) fails: largest eigenvalue {max_eigenvalue:.6e})"
                )
            }
            Failure::NotStabilising { spectral_radius } => write!(
                f,
                "the control law at this level does not stabilise the plant (condition 2 of Lemma 6.9: spectral radius {spectral_radius:.6e})"
            ),
            Failure::FilterRiccati(e) => write!(
                f,
                "no estimator reaches this level from the measurements (the estimation DARE (6.76) has no stabilising solution: {e})"
            ),
            Failure::FilterNotNonnegative { min_eigenvalue } => {
                write!(
                    f,
                    "no estimator reaches this level from the measurements (Yg ≥ 0 fails for (6.76): smallest eigenvalue {min_eigenvalue:.6e})"
                )
            }
            Failure::FilterNotFeasible { max_eigenvalue } => {
                write!(
                    f,
                    "no estimator reaches this level from the measurements (the feasibility condition of (6.76) fails: largest eigenvalue {max_eigenvalue:.6e})"
                )
            }
            Failure::Coupling { spectral_radius, gamma_squared } => {
                write!(
                    f,
                    "the controller and the estimator each reach this level but not together (ρ(Xgg·Yg) = {spectral_radius:.6e} is not below γ² = {gamma_squared:.6e})"
                )
            }
            Failure::Singular { detail } => write!(f, "{detail}"),
        }
    }
}

impl From<SingularStep> for Failure {
    fn from(s: SingularStep) -> Self {
        Failure::Singular { detail: s.to_string() }
    }
}

/// The plant-sized data of a preview problem that the efficient H∞ routes use.
#[derive(Debug, Clone)]
pub struct PreviewData {
    /// The partitions of G in balanced state coordinates x_g = D·x̃_g ([`balance`]);
    /// every recursion and Riccati equation runs in these.
    pub parts: PlantPartitions,
    /// The diagonal of D.
    pub scaling: StateScaling,
    pub sizes: Sizes,
    pub wr: WeightData,
    pub n: usize,
}

impl PreviewData {
    /// The partitions of `problem`, after checking the full-information assumptions
    /// (A1)–(A3) on G (equivalent to them on the augmented plant, since the delay line
    /// and Wr are stable and not driven by u). η_r must be in the design's unit
    /// ([`PreviewProblem::require_unit_eta`]).
    pub fn new(problem: &PreviewProblem) -> Result<Self> {
        problem.require_unit_eta("the H∞ synthesis")?;
        let original = problem.partitions();
        check_assumptions(&plant_with_previewable_disturbance(&original, problem)?, &FULL_INFORMATION_ASSUMPTIONS)?;
        let (parts, scaling) = balance(&original);
        let ch = problem.channels;
        let sizes = Sizes { ng: problem.g.order(), lr: ch.r, lw: ch.w, m: ch.u };
        Ok(PreviewData { parts, scaling, sizes, wr: weight_data(&problem.wr)?, n: problem.preview })
    }

    /// The order ng + nr of the reduced DARE.
    pub fn reduced_order(&self) -> usize {
        self.sizes.ng + self.wr.a.nrows()
    }

    /// The order ng + N·lr + nr of the augmented plant.
    pub fn augmented_order(&self) -> usize {
        self.reduced_order() + self.n * self.sizes.lr
    }
}

/// G as a generalised plant with exogenous input `[r, w]`, for the assumption checks.
fn plant_with_previewable_disturbance(p: &PlantPartitions, problem: &PreviewProblem) -> Result<GeneralisedPlant> {
    GeneralisedPlant::from_blocks(
        p.ag.clone(),
        hstack(&[&p.b1gr, &p.b1gw]),
        p.b2g.clone(),
        p.c1g.clone(),
        p.c2g.clone(),
        hstack(&[&p.d11gr, &p.d11gw]),
        p.d12.clone(),
        hstack(&[&p.d21gr, &p.d21gw]),
        p.d22g.clone(),
        problem.g.domain,
    )
}

/// A level γ that passed the existence test of Lemma 6.9.
#[derive(Debug, Clone)]
pub struct Existence {
    pub gamma: f64,
    /// The preview length N the test was run for.
    pub preview: usize,
    /// The stabilising, feasible solution X(N) of the reduced DARE (6.59), its R̄ (equal
    /// to the augmented R + B'XB, (6.28)) and L̄(N).
    pub reduced: DareSolution,
    /// ∇ < 0 (6.4).
    pub nabla: Matrix,
    /// The ng×ng partition Xgg of the augmented X (6.73), in G's own coordinates.
    pub xgg: Matrix,
    /// ρ of the matrix of Lemma 6.9, condition 2 (below 1).
    pub spectral_radius: f64,
}

/// The existence test of Lemma 6.9 at the recursion's γ for preview N = `n`, extending
/// `rec` as needed (steps 2–6 of Algorithm 6.1).
pub fn existence(data: &PreviewData, rec: &mut Recursion, n: usize) -> Result<std::result::Result<Existence, Failure>> {
    if let Err(s) = rec.extend_to(n) {
        return Ok(Err(s.into()));
    }
    let (s, gamma) = (data.sizes, rec.gamma);
    let sol = match solve(&rec.final_dare(&data.wr)) {
        Ok(sol) => sol,
        Err(failure) => return Ok(Err(failure)),
    };
    let nabla = match sol.nabla(s.lr + s.lw) {
        Ok(nabla) => nabla,
        Err(e) => {
            return Ok(Err(Failure::Singular { detail: e.to_string() }));
        }
    };
    let max_eigenvalue = symmetric_eigenvalues(&nabla)?.last().copied().unwrap_or(f64::NEG_INFINITY);
    if max_eigenvalue >= 0.0 {
        return Ok(Err(Failure::NotFeasible { max_eigenvalue }));
    }
    let xgg = xgg(&sol.x, &rec.beta_g(), &rec.psi_gg(), s.ng);
    let p = &data.parts;
    let r3 = p.d12.transpose() * &p.d12 + p.b2g.transpose() * &xgg * &p.b2g;
    let l2 = p.d12.transpose() * &p.c1g + p.b2g.transpose() * &xgg * &p.ag;
    let r3_lu = match Lu::new(&r3, "D12'D12 + B2g'XggB2g in Lemma 6.9") {
        Ok(lu) => lu,
        Err(e) => {
            return Ok(Err(Failure::Singular { detail: e.to_string() }));
        }
    };
    let closed = &p.ag - &p.b2g * r3_lu.solve(&l2);
    let rho = spectral_radius(&closed)?;
    if rho >= 1.0 {
        return Ok(Err(Failure::NotStabilising { spectral_radius: rho }));
    }
    Ok(Ok(Existence {
        gamma,
        preview: n,
        reduced: sol,
        nabla,
        xgg: congruence_down(&xgg, &data.scaling),
        spectral_radius: rho,
    }))
}

/// Xgg = Ψgg(N) + β̂g(N)·X(N)ξξ·β̂g(N)' (6.73).
fn xgg(x_reduced: &Matrix, beta_g: &Matrix, psi_gg: &Matrix, ng: usize) -> Matrix {
    let xi = sub(x_reduced, 0, 0, ng, ng);
    let mut x = psi_gg + beta_g * &xi * beta_g.transpose();
    symmetrize(&mut x);
    x
}

/// The name of the reduced DARE in errors and reports.
const REDUCED_DARE: &str = "reduced H∞ full-information DARE (6.59)";

/// The reduced DARE's diagnostics and condition estimate for the existence `e` found
/// with the recursion `rec` (on its unscaled data; [`solve`] maps the solution back to
/// them).
pub fn reduced_report(data: &PreviewData, rec: &Recursion, e: &Existence) -> SolutionReport {
    rec.final_dare(&data.wr).dare().report(REDUCED_DARE, &e.reduced)
}

/// The stabilising solution of the reduced DARE; a singular R (a point-set failure) is
/// told apart from a DARE without stabilising solution.
///
/// The inputs are scaled first, v = S·ṽ with S = diag(|R_ii|^(−1/2)) (1 where R_ii = 0),
/// so that R̃ = SRS has unit diagonal: the reduced R mixes −γ² on η_r (γ ~ 1e3 in
/// ch. 8) with the accumulated control weight, and without the scaling the rounding in
/// R̄⁻¹L̄ alone makes the residual check reject accurate solutions near γ_opt (where X
/// grows without bound). X does not depend on the input coordinates; R̄ = S⁻¹R̃̄S⁻¹,
/// L̄ = S⁻¹L̃̄ and R̄⁻¹L̄ = S·(R̃̄⁻¹L̃̄) are mapped back.
fn solve(d: &DareData) -> std::result::Result<DareSolution, Failure> {
    let k = d.r.nrows();
    let scale: Vec<f64> =
        (0..k).map(|i| if d.r[(i, i)] != 0.0 { d.r[(i, i)].abs().sqrt().recip() } else { 1.0 }).collect();
    let s = Matrix::from_fn(k, k, |i, j| if i == j { scale[i] } else { 0.0 });
    let s_inv = Matrix::from_fn(k, k, |i, j| if i == j { scale[i].recip() } else { 0.0 });
    let (b, r, l) = (&d.b * &s, &s * &d.r * &s, &s * &d.l);
    match (Dare { a: &d.a, b: &b, q: &d.q, r: &r, l: &l }).solve(REDUCED_DARE) {
        Ok(sol) => Ok(sol.with_inputs_unscaled(&s, &s_inv)),
        Err(Error::Riccati { failure, .. }) => Err(Failure::Riccati(failure)),
        Err(other) => Err(Failure::Singular { detail: other.to_string() }),
    }
}

/// L̄ = L + B'XA of the augmented DARE (columns `[x_g; p_1 … p_N; x_r]`, rows
/// `[η_r, w, u]`) by the backward sweep described in the module documentation, at the
/// recursion's length N, which must be the N `e` was found for.
pub fn l_bar(data: &PreviewData, rec: &Recursion, e: &Existence) -> Result<Matrix> {
    let n = rec.len();
    if n != e.preview {
        return Err(Error::input(
            "recursion",
            format!("has {n} steps but the existence test was for N = {}", e.preview),
            "run the existence test again on this recursion before computing the controller",
        ));
    }
    let s = data.sizes;
    let (ng, lr) = (s.ng, s.lr);
    let lb = &e.reduced.l_bar;
    if n == 0 {
        return Ok(lb.clone());
    }
    let (k, nr) = (lb.nrows(), lb.ncols() - ng);
    // The sweep runs on transposes, so that every product is A·B or A'·B.
    let r_wu_t = to_dmatrix(&transpose(&sub(&e.reduced.r_bar, 0, lr, k, s.wu())));
    let mut acc = to_dmatrix(&transpose(&sub(lb, 0, 0, k, ng)));
    let mut next = acc.clone();
    let mut rw = nalgebra::DMatrix::zeros(lr, k);
    let mut out = nalgebra::DMatrix::zeros(ng + n * lr + nr, k);
    for i in (0..n).rev() {
        let st = rec.record(i);
        let (t11, t12) = (st.t1.rows(0, ng), st.t1.rows(ng, lr));
        let (t21, t22) = (st.t2.rows(0, ng), st.t2.rows(ng, lr));
        rw.gemm_tr(1.0, &st.w, &r_wu_t, 0.0);
        let mut col = out.rows_mut(ng + i * lr, lr);
        col.gemm(1.0, &t12, &acc, 0.0);
        col.gemm(-1.0, &t22, &rw, 1.0);
        next.gemm(1.0, &t11, &acc, 0.0);
        next.gemm(-1.0, &t21, &rw, 1.0);
        std::mem::swap(&mut acc, &mut next);
    }
    out.rows_mut(0, ng).copy_from(&acc);
    out.rows_mut(ng + n * lr, nr).copy_from(&to_dmatrix(&transpose(&sub(lb, 0, ng, k, nr))));
    Ok(transpose(&from_nalgebra(&out)))
}

/// The full-information controller (6.5), u = −R̄3⁻¹(L̄2 x + R̄2 [η_r; w]) with
/// x = [x_g; x_p; x_r] (step 7 of Algorithm 6.1).
pub fn gain(data: &PreviewData, rec: &Recursion, e: &Existence) -> Result<FullInformationGain> {
    let s = data.sizes;
    let l = s.lr + s.lw;
    let lb = l_bar(data, rec, e)?;
    let r3 = Lu::new(&sub(&e.reduced.r_bar, l, l, s.m, s.m), "R̄3 in (6.5)")?;
    let mut fx = -r3.solve(&sub(&lb, l, 0, s.m, lb.ncols()));
    // The x_g columns act on x̃_g = D⁻¹x_g.
    for (j, d) in data.scaling.iter().enumerate() {
        for i in 0..s.m {
            fx[(i, j)] /= d;
        }
    }
    let fw = -r3.solve(&sub(&e.reduced.r_bar, l, 0, s.m, l));
    Ok(FullInformationGain { fx, fw })
}
