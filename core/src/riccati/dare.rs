//! The DARE `X = D(A, B, Q, R, L; X)` of eq. (6.1) and its checked stabilising solution.

use super::pencil::{SubspaceFailure, schur_solution};
use super::scaling::StateScaling;
use super::sda::{DoublingFailure, doubling};
use super::solve_stein;
use crate::error::{Error, Result, RiccatiFailure};
use crate::linalg::{
    Lu, Matrix, ensure_finite, is_finite, norm_fro, spectral_radius, sub, symmetric_eigenvalues, symmetrize, transpose,
};

/// The data `(A, B, Q, R, L)` of the DARE `X = D(A, B, Q, R, L; X)`:
/// A n×n, B n×m, Q n×n symmetric, R m×m symmetric (R > 0 for H2, indefinite for H∞),
/// L m×n.
#[derive(Debug, Clone, Copy)]
pub struct Dare<'a> {
    pub a: &'a Matrix,
    pub b: &'a Matrix,
    pub q: &'a Matrix,
    pub r: &'a Matrix,
    pub l: &'a Matrix,
}

/// Which algorithm produced the starting point that Newton refinement polished.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DareMethod {
    /// Structure-preserving doubling on the balanced data (the normal path).
    Doubling,
    /// The Schur method: `X = U₂U₁⁻¹` from the ordered generalised Schur form of the
    /// balanced pencil (6.6) with its infinite eigenvalues deflated (the fallback when
    /// doubling breaks down, diverges, stalls or its result fails the checks).
    Schur,
}

/// How well a returned solution satisfies its equation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Diagnostics {
    /// ‖D(X) − X‖_F divided by ‖A'XA‖_F + ‖Q‖_F + ‖L̄'R̄⁻¹L̄‖_F + ‖X‖_F, in the caller's
    /// coordinates.
    pub relative_residual: f64,
    /// The same measure in the balanced coordinates `x = D x̃` (entry-wise meaningful
    /// when the data are badly scaled).
    pub balanced_residual: f64,
    /// Spectral radius of the closed-loop matrix; below 1 for a stabilising solution.
    pub spectral_radius: f64,
    /// Iterations of the main solver (doubling steps; 0 for the stable subspace).
    pub iterations: usize,
    /// Newton refinement steps taken after it.
    pub refinement_steps: usize,
    pub method: DareMethod,
    /// max dᵢ / min dᵢ of the diagonal state scaling (1 when none was applied).
    pub scaling_range: f64,
}

/// A checked stabilising solution of a DARE.
#[derive(Debug, Clone)]
pub struct DareSolution {
    /// The stabilising solution X (symmetric).
    pub x: Matrix,
    /// R̄ = R + B'XB.
    pub r_bar: Matrix,
    /// L̄ = L + B'XA.
    pub l_bar: Matrix,
    /// The gain R̄⁻¹L̄, so that the closed loop is A − B·gain.
    pub gain: Matrix,
    /// Ac(A, B, R, L; X) = A − B R̄⁻¹ L̄.
    pub closed_loop: Matrix,
    pub diagnostics: Diagnostics,
    /// The state scaling the solver balanced the equation with.
    pub(super) scaling: StateScaling,
}

/// Relative residual above which a solution is rejected.
const RESIDUAL_TOLERANCE: f64 = 1e-8;
/// Closed-loop spectral radius at or above which a solution is not stabilising.
const STABILITY_MARGIN: f64 = 1.0 - 1e-10;
const MAX_NEWTON_STEPS: usize = 6;
/// Relative residual in the caller's coordinates above which a solution refined in
/// balanced coordinates is refined again in the caller's ([`Balanced::polish`]).
const POLISH_ABOVE: f64 = 1e-13;
/// Largest order for which the Schur method is tried: one complex QZ of order 2n and its
/// reordering, O(n³) with a large constant (seconds at this order). Above it a failed
/// doubling is reported as it failed (the efficient syntheses apply to such plants).
const SCHUR_MAX_ORDER: usize = 320;
/// Relative shifts of `H` tried when plain doubling fails (see [`Balanced::doubling`]).
const REGULARISATION_SHIFTS: [f64; 2] = [1e-8, 1e-4];
/// Relative size below which ∇ and X eigenvalues count as zero in the sign tests.
const SIGN_TOLERANCE: f64 = 1e-10;

impl DareSolution {
    /// The solution of the equation whose inputs were scaled, v = S·ṽ (data `B·S`,
    /// `S·R·S`, `S·L`), as one of the equation in v: X and the closed loop do not change,
    /// `R̄ = S⁻¹R̃̄S⁻¹`, `L̄ = S⁻¹L̃̄`, gain `S·K̃`.
    pub fn with_inputs_unscaled(self, s: &Matrix, s_inv: &Matrix) -> DareSolution {
        let mut r_bar = s_inv * &self.r_bar * s_inv;
        symmetrize(&mut r_bar);
        DareSolution { r_bar, l_bar: s_inv * &self.l_bar, gain: s * &self.gain, ..self }
    }

    /// The H∞ feasibility quantity ∇ = R̄₁ − R̄₂'R̄₃⁻¹R̄₂ of eq. (6.4), where R̄ is
    /// partitioned after its first `l` rows and columns (the disturbance channels).
    pub fn nabla(&self, l: usize) -> Result<Matrix> {
        leading_schur_complement(&self.r_bar, l, "R̄₃ in the feasibility test (6.4)")
    }

    /// ∇ of eq. (6.4) if it is negative definite (X is *feasible*), else
    /// [`RiccatiFailure::NotFeasible`] with its largest eigenvalue. An eigenvalue within
    /// 1e-10·‖R̄‖ of zero counts as not negative.
    pub fn ensure_feasible(&self, l: usize, equation: &str) -> Result<Matrix> {
        ensure_negative_definite(self.nabla(l)?, &self.r_bar, equation)
    }

    /// `Ok` when X ≥ 0 (eq. 6.2), see [`ensure_nonnegative`].
    pub fn ensure_nonnegative(&self, equation: &str) -> Result<()> {
        ensure_nonnegative(&self.x, equation)
    }
}

/// `M₁₁ − M₂₁'M₂₂⁻¹M₂₁` for `M` split after its first `l` rows and columns (∇ of (6.4),
/// and the filtering counterpart S̄₁ − S̄₂S̄₃⁻¹S̄₂').
pub(super) fn leading_schur_complement(m: &Matrix, l: usize, what: &str) -> Result<Matrix> {
    let k = m.nrows();
    if l > k {
        return Err(Error::dimension(
            what,
            format!("at most {k} leading channels"),
            l,
            "pass the number of disturbance channels",
        ));
    }
    let m1 = sub(m, 0, 0, l, l);
    let m2 = sub(m, l, 0, k - l, l);
    let m3 = sub(m, l, l, k - l, k - l);
    let m3_inv_m2 = Lu::new(&m3, what)?.solve(&m2);
    let mut complement = m1 - m2.transpose() * m3_inv_m2;
    symmetrize(&mut complement);
    Ok(complement)
}

/// `nabla` if it is negative definite, else [`RiccatiFailure::NotFeasible`]; an eigenvalue
/// within 1e-10·max|`reference`| of zero counts as not negative.
pub(super) fn ensure_negative_definite(nabla: Matrix, reference: &Matrix, equation: &str) -> Result<Matrix> {
    let max_eigenvalue = symmetric_eigenvalues(&nabla)?.last().copied().unwrap_or(f64::NEG_INFINITY);
    if max_eigenvalue < -SIGN_TOLERANCE * crate::linalg::max_abs(reference) {
        Ok(nabla)
    } else {
        Err(Error::riccati(equation, RiccatiFailure::NotFeasible { max_eigenvalue }))
    }
}

/// `Ok` when the symmetric `x` is non-negative definite (eq. 6.2, or the ng×ng test of
/// Lemma 6.9 on a partition), else [`RiccatiFailure::NotNonnegative`] with the smallest
/// eigenvalue. The test runs on the congruent `D x D` with `D = diag(xᵢᵢ^(−1/2))`
/// (Sylvester's law of inertia keeps the signs), so badly scaled solutions are judged
/// entry-wise; an eigenvalue of `D x D` above −1e-10 counts as zero.
pub fn ensure_nonnegative(x: &Matrix, equation: &str) -> Result<()> {
    let n = x.nrows();
    let fail = |min_eigenvalue| Err(Error::riccati(equation, RiccatiFailure::NotNonnegative { min_eigenvalue }));
    let scale = crate::linalg::max_abs(x);
    if (0..n).any(|i| x[(i, i)] < -SIGN_TOLERANCE * scale) {
        return fail(symmetric_eigenvalues(x)?[0]);
    }
    let d: Vec<f64> = (0..n).map(|i| if x[(i, i)] > 0.0 { x[(i, i)].sqrt().recip() } else { 1.0 }).collect();
    let scaled = Matrix::from_fn(n, n, |i, j| x[(i, j)] * d[i] * d[j]);
    match symmetric_eigenvalues(&scaled)?.first() {
        Some(&min) if min < -SIGN_TOLERANCE => fail(symmetric_eigenvalues(x)?[0]),
        _ => Ok(()),
    }
}

/// `(R̄, L̄, gain, Ac, D(X) − X, relative residual)` of a candidate X.
#[derive(Clone)]
struct Evaluation {
    r_bar: Matrix,
    l_bar: Matrix,
    gain: Matrix,
    closed_loop: Matrix,
    residual: Matrix,
    relative_residual: f64,
}

impl<'a> Dare<'a> {
    /// Checks the shapes and finiteness of the data; `equation` names the equation in
    /// errors.
    fn validate(&self, equation: &str) -> Result<()> {
        let (n, m) = (self.a.nrows(), self.b.ncols());
        let shapes =
            [("A", self.a, n, n), ("B", self.b, n, m), ("Q", self.q, n, n), ("R", self.r, m, m), ("L", self.l, m, n)];
        for (name, mat, r, c) in shapes {
            if mat.nrows() != r || mat.ncols() != c {
                return Err(Error::dimension(
                    format!("{equation}: {name}"),
                    format!("{r}×{c}"),
                    format!("{}×{}", mat.nrows(), mat.ncols()),
                    "this is an internal inconsistency; please report it with the design",
                ));
            }
            ensure_finite(mat, &format!("{equation}: {name}"))?;
        }
        Ok(())
    }

    /// Evaluates the equation at `x`: R̄, L̄, the gain R̄⁻¹L̄, the closed loop and the
    /// residual D(X) − X. Fails when R̄ is singular.
    fn evaluate(&self, x: &Matrix) -> Result<Evaluation, RiccatiFailure> {
        let xb = x * self.b;
        let r_bar = self.r + self.b.transpose() * &xb;
        let l_bar = self.l + xb.transpose() * self.a;
        let gain = Lu::new(&r_bar, "R̄ = R + B'XB")
            .map_err(|e| RiccatiFailure::Breakdown { detail: e.to_string() })?
            .solve(&l_bar);
        let closed_loop = self.a - self.b * &gain;
        let axa = self.a.transpose() * x * self.a;
        let lrl = l_bar.transpose() * &gain;
        let residual = &axa + self.q - &lrl - x;
        let scale = norm_fro(&axa) + norm_fro(self.q) + norm_fro(&lrl) + norm_fro(x);
        let relative_residual = norm_fro(&residual) / scale.max(f64::MIN_POSITIVE);
        Ok(Evaluation { r_bar, l_bar, gain, closed_loop, residual, relative_residual })
    }

    /// Solves for the stabilising solution (Lemma 6.2: X with Ac(A, B, R, L; X) stable).
    ///
    /// 1. Balance: a diagonal state scaling (powers of two) of the doubling data (the
    ///    symplectic balancing of the `scaling` module).
    /// 2. Doubling (SDA) on the balanced `(A − BR⁻¹L, BR⁻¹B', Q − L'R⁻¹L)`.
    /// 3. If it breaks down, diverges, stalls or its result fails the checks (and the order is
    ///    at most `SCHUR_MAX_ORDER`): the Schur method on the balanced pencil (6.6) with
    ///    its infinite eigenvalues deflated (`pencil::schur_solution`). Unit-circle
    ///    eigenvalues give [`RiccatiFailure::UnitCircleEigenvalues`], a wrong count of
    ///    stable eigenvalues or a singular U₁ (not disconjugate)
    ///    [`RiccatiFailure::Breakdown`] with the numbers, a QZ iteration that does not
    ///    converge [`RiccatiFailure::SolverFailed`] (no verdict on the equation).
    /// 4. Newton refinement (each step a Stein equation in the closed loop, kept while the
    ///    residual falls), then the checks in the caller's coordinates: closed-loop
    ///    spectral radius below 1 − 1e-10 ([`RiccatiFailure::NotStabilising`]) and relative
    ///    residuals below 1e-8 ([`RiccatiFailure::Inaccurate`]).
    /// 5. If steps 2–4 fail on balanced data for any reason but unit-circle eigenvalues
    ///    (the one verdict on the equation itself), they are run again on the caller's
    ///    unscaled data: balancing can also hurt, e.g. a state that Q does not see may be
    ///    scaled by 2²⁶ and the balanced pencil's U₁ come out singular at a solvable γ. The
    ///    balanced run's failure is reported if both fail.
    ///
    /// Data whose products leave the double-precision range give
    /// [`RiccatiFailure::BadScaling`]. `equation` names the equation in errors, e.g.
    /// `"H2 control DARE"`.
    pub fn solve(&self, equation: &str) -> Result<DareSolution> {
        let fail = |failure| Error::riccati(equation, failure);
        let reduced = self.checked_doubling_data(equation)?;
        let identity = StateScaling::identity(self.a.nrows());
        let scaling = match &reduced {
            Some((a_hat, g, h)) => StateScaling::balance(a_hat, g, h),
            None => identity.clone(),
        };
        let doubling = reduced.is_some();
        if scaling.range() == 1.0 {
            return self.solve_scaled(doubling, identity).map_err(fail);
        }
        match self.solve_scaled(doubling, scaling) {
            Err(failure) if !matches!(failure, RiccatiFailure::UnitCircleEigenvalues { .. }) => {
                self.solve_scaled(doubling, identity).map_err(|_| fail(failure))
            }
            result => result.map_err(fail),
        }
    }

    /// Steps 2–4 of [`Dare::solve`] on the caller's data, unbalanced (tests show what
    /// balancing is worth).
    #[cfg(test)]
    pub(super) fn solve_unbalanced(&self, equation: &str) -> Result<DareSolution> {
        let doubling = self.checked_doubling_data(equation)?.is_some();
        self.solve_scaled(doubling, StateScaling::identity(self.a.nrows())).map_err(|f| Error::riccati(equation, f))
    }

    /// Step 1 of [`Dare::solve`]: the data checked, then its doubling data
    /// ([`Dare::doubling_data`]).
    #[allow(clippy::type_complexity)]
    fn checked_doubling_data(&self, equation: &str) -> Result<Option<(Matrix, Matrix, Matrix)>> {
        self.validate(equation)?;
        self.doubling_data().map_err(|f| Error::riccati(equation, f))
    }

    /// Steps 2–4 of [`Dare::solve`] in the coordinates `scaling` (doubling first when R is
    /// invertible, `doubling`), the failure that tells most when every method fails.
    fn solve_scaled(&self, doubling: bool, scaling: StateScaling) -> Result<DareSolution, RiccatiFailure> {
        let balanced = Balanced::new(*self, scaling);
        let mut failures = Vec::new();
        if doubling {
            for shift in std::iter::once(0.0).chain(REGULARISATION_SHIFTS) {
                // Shifted starts only repair a doubling that converged to a
                // non-stabilising solution (see `Balanced::doubling`).
                if shift > 0.0 && !matches!(failures.last(), Some(RiccatiFailure::NotStabilising { .. })) {
                    break;
                }
                match balanced.doubling(shift) {
                    Ok((x, steps)) => match balanced.refine_and_check(x, steps, DareMethod::Doubling) {
                        Ok(solution) => return Ok(solution),
                        Err(failure) => failures.push(failure),
                    },
                    Err(failure) => failures.push(failure),
                }
            }
        }
        if self.a.nrows() > SCHUR_MAX_ORDER {
            return Err(most_telling(failures));
        }
        match balanced.schur_and_check() {
            Ok(solution) => Ok(solution),
            // The pencil's spectrum decides (no stabilising solution exists), or QZ failed
            // after doubling did: nothing better is known.
            Err(failure @ (RiccatiFailure::UnitCircleEigenvalues { .. } | RiccatiFailure::SolverFailed { .. })) => {
                Err(failure)
            }
            Err(failure) => {
                failures.push(failure);
                Err(most_telling(failures))
            }
        }
    }

    /// The doubling data `(A − BR⁻¹L, BR⁻¹B', Q − L'R⁻¹L)`, `None` when R is singular
    /// (only the pencil then applies), [`RiccatiFailure::BadScaling`] when they overflow
    /// or `BR⁻¹B'` underflows to zero on a row where B is not zero (as opposed to
    /// cancelling, which an indefinite R can do).
    fn doubling_data(&self) -> Result<Option<(Matrix, Matrix, Matrix)>, RiccatiFailure> {
        let Ok(r_lu) = Lu::new(self.r, "R") else { return Ok(None) };
        let r_inv_l = r_lu.solve(self.l);
        let a_hat = self.a - self.b * &r_inv_l;
        let mut g = self.b * r_lu.solve(&transpose(self.b));
        let mut h = self.q - self.l.transpose() * &r_inv_l;
        symmetrize(&mut g);
        symmetrize(&mut h);
        if !(is_finite(&a_hat) && is_finite(&g) && is_finite(&h)) {
            return Err(RiccatiFailure::BadScaling {
                detail: "A − BR⁻¹L, BR⁻¹B' or Q − L'R⁻¹L overflows".into()
            });
        }
        // Row i of |B|·|R⁻¹|·|B|' is zero only by underflow when row i of B is not.
        let abs = |m: &Matrix| Matrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)].abs());
        let b_abs = abs(self.b);
        let magnitude = &b_abs * abs(&r_lu.inverse()) * b_abs.transpose();
        let lost =
            (0..g.nrows()).find(|&i| magnitude[(i, i)] == 0.0 && (0..self.b.ncols()).any(|j| self.b[(i, j)] != 0.0));
        if let Some(i) = lost {
            return Err(RiccatiFailure::BadScaling {
                detail: format!("row {} of BR⁻¹B' underflows to zero although B acts on state {}", i + 1, i + 1),
            });
        }
        Ok(Some((a_hat, g, h)))
    }
}

/// The best Newton iterate, the steps taken to it, and the equation evaluated there (or
/// why the starting point could not be evaluated).
struct Refined {
    x: Matrix,
    steps: usize,
    evaluation: Result<Evaluation, RiccatiFailure>,
}

/// Newton (Kleinman–Hewer) steps `Ac'ΔAc − Δ + (D(X) − X) = 0` on `dare` from `x`, kept
/// while the residual falls by half or more (the Stein equation of a step is solvable
/// only while Ac is stable; stability of the result is checked afterwards).
fn newton(dare: &Dare<'_>, x: Matrix) -> Refined {
    let evaluation = match dare.evaluate(&x) {
        Ok(ev) => ev,
        Err(failure) => return Refined { x, steps: 0, evaluation: Err(failure) },
    };
    let mut best = (x, evaluation, 0);
    for step in 1..=MAX_NEWTON_STEPS {
        let (x, ev, _) = &best;
        if ev.relative_residual < 1e-15 {
            break;
        }
        let Ok(delta) = solve_stein(&ev.closed_loop, &ev.residual, "Newton step") else { break };
        let mut next = x + delta.x;
        symmetrize(&mut next);
        let Ok(next_ev) = dare.evaluate(&next) else { break };
        if next_ev.relative_residual >= 0.5 * ev.relative_residual {
            break;
        }
        best = (next, next_ev, step);
    }
    let (x, evaluation, steps) = best;
    Refined { x, steps, evaluation: Ok(evaluation) }
}

/// Picks the failure that best explains why no solution came back: a breakdown (the
/// pencil is not disconjugate) over a non-stabilising result over non-convergence over
/// inaccuracy; among equals the later one (the pencil's verdict over the doubling's).
fn most_telling(failures: Vec<RiccatiFailure>) -> RiccatiFailure {
    let rank = |f: &RiccatiFailure| match f {
        RiccatiFailure::Breakdown { .. } => 0,
        RiccatiFailure::BadScaling { .. } => 1,
        RiccatiFailure::NotStabilising { .. } => 2,
        RiccatiFailure::NotConverged { .. } => 3,
        _ => 4,
    };
    failures
        .into_iter()
        .rev()
        .min_by_key(rank)
        .unwrap_or(RiccatiFailure::Breakdown { detail: "no solver applies".into() })
}

/// A refined solution in the caller's coordinates, with the equation evaluated there and
/// in balanced coordinates.
struct InBoth {
    balanced: Result<Evaluation, RiccatiFailure>,
    x: Matrix,
    original: Result<Evaluation, RiccatiFailure>,
    refinement_steps: usize,
}

impl InBoth {
    /// The larger of the two relative residuals (infinite if either evaluation failed).
    fn worst(&self) -> f64 {
        match (&self.balanced, &self.original) {
            (Ok(b), Ok(o)) => b.relative_residual.max(o.relative_residual),
            _ => f64::INFINITY,
        }
    }
}

/// The DARE in balanced coordinates, with the caller's data kept for the final checks.
struct Balanced<'a> {
    original: Dare<'a>,
    scaling: StateScaling,
    a: Matrix,
    b: Matrix,
    q: Matrix,
    l: Matrix,
}

impl<'a> Balanced<'a> {
    fn new(original: Dare<'a>, scaling: StateScaling) -> Self {
        let (a, b, q, l) = scaling.scale_data(original.a, original.b, original.q, original.l);
        Balanced { original, scaling, a, b, q, l }
    }

    fn dare(&self) -> Dare<'_> {
        Dare { a: &self.a, b: &self.b, q: &self.q, r: self.original.r, l: &self.l }
    }

    /// Doubling on the balanced data with `H` replaced by `H + δI`, where
    /// `δ = shift · max(‖H‖, 1/‖G‖)` (`shift = 0`: the equation itself).
    ///
    /// The shifted start matters when `(H, Â)` is not detectable, e.g. `H = Q − L'R⁻¹L = 0`
    /// with `Â` unstable (a square invertible D12 or D21): doubling then converges to the
    /// non-stabilising `X = 0`. The shifted equation's solution has a stabilising gain
    /// and lies close to the wanted one, and the Newton refinement of
    /// [`Balanced::refine_and_check`], which works on the unshifted equation, converges
    /// from it to the stabilising solution.
    fn doubling(&self, shift: f64) -> Result<(Matrix, usize), RiccatiFailure> {
        let Ok(Some((a_hat, g, mut h))) = self.dare().doubling_data() else {
            return Err(RiccatiFailure::BadScaling {
                detail: "the balanced doubling data are not representable".into(),
            });
        };
        if shift > 0.0 {
            let g_size = norm_fro(&g);
            let scale = norm_fro(&h).max(if g_size > 0.0 { 1.0 / g_size } else { 1.0 });
            for i in 0..h.nrows() {
                h[(i, i)] += shift * scale;
            }
        }
        doubling(&a_hat, &g, &h).map_err(|failure| match failure {
            DoublingFailure::Singular { step } => {
                RiccatiFailure::Breakdown { detail: format!("I + GₖHₖ became singular in doubling step {step}") }
            }
            DoublingFailure::Diverged { step } => RiccatiFailure::Breakdown {
                detail: format!("the doubling iterate grew without bound by step {step} (a solution at infinity)"),
            },
            DoublingFailure::Stalled { steps, change } => {
                RiccatiFailure::NotConverged { iterations: steps, residual: change }
            }
        })
    }

    fn schur(&self) -> Result<Matrix, RiccatiFailure> {
        schur_solution(&self.a, &self.b, &self.q, self.original.r, &self.l).map(|(x, _)| x).map_err(|failure| match failure {
            SubspaceFailure::UnitCircle { closest_modulus } => RiccatiFailure::UnitCircleEigenvalues { closest_modulus },
            SubspaceFailure::WrongDimension { stable, n, closest_modulus } => RiccatiFailure::Breakdown {
                detail: format!(
                    "the pencil (6.6) has {stable} eigenvalues inside the unit circle instead of {n} (the one nearest the circle has modulus {closest_modulus:.9}): it is singular or not dichotomic (Lemma 6.1)"
                ),
            },
            SubspaceFailure::NotDisconjugate { sigma_min } => RiccatiFailure::Breakdown {
                detail: format!(
                    "the pencil (6.6) is dichotomic but not disconjugate: U₁ of its stable deflating subspace has σ_min = {sigma_min:.3e} (Lemma 6.2)"
                ),
            },
            SubspaceFailure::Qz(detail) => RiccatiFailure::SolverFailed {
                detail: format!("the QZ algorithm failed on the deflated pencil (6.6): {detail}"),
            },
        })
    }

    /// The Schur method's solution, refined and checked.
    fn schur_and_check(&self) -> Result<DareSolution, RiccatiFailure> {
        self.schur().and_then(|x| self.refine_and_check(x, 0, DareMethod::Schur))
    }

    /// Newton refinement of the balanced `x̃` on the caller's own equation, when its
    /// residual there is above [`POLISH_ABOVE`]; kept only if the larger of the two
    /// residuals (balanced and the caller's) falls. The balanced residual is normwise
    /// in the scaled coordinates, so the small entries of X that a wide scaling stretches
    /// can keep relative errors that the caller's residual shows (3e-10 for an H2
    /// estimation DARE of order 13 with scaling range 2²⁴), and that formulas built on X
    /// carry on. Without scaling the two equations are the same and nothing is evaluated
    /// twice.
    fn polish(&self, balanced: Refined) -> InBoth {
        let x = self.scaling.unscale_solution(&balanced.x);
        let unscaled = self.scaling.range() == 1.0;
        let original = if unscaled { balanced.evaluation.clone() } else { self.original.evaluate(&x) };
        let start = InBoth { balanced: balanced.evaluation, x, original, refinement_steps: balanced.steps };
        if unscaled || !start.original.as_ref().is_ok_and(|ev| ev.relative_residual > POLISH_ABOVE) {
            return start;
        }
        let polished = newton(&self.original, start.x.clone());
        if polished.steps == 0 {
            return start;
        }
        let candidate = InBoth {
            balanced: self.dare().evaluate(&self.scaling.scale_solution(&polished.x)),
            x: polished.x,
            original: polished.evaluation,
            refinement_steps: start.refinement_steps + polished.steps,
        };
        if candidate.worst() < start.worst() { candidate } else { start }
    }

    /// Refines `x` and checks it in the caller's coordinates.
    fn refine_and_check(
        &self,
        x: Matrix,
        iterations: usize,
        method: DareMethod,
    ) -> Result<DareSolution, RiccatiFailure> {
        let refined = self.polish(newton(&self.dare(), x));
        let balanced = refined.balanced?;
        let balanced_residual = balanced.relative_residual;
        // The balanced closed loop D⁻¹AcD is similar to Ac and its eigenvalues are the
        // accurately computable ones.
        let rho =
            spectral_radius(&balanced.closed_loop).map_err(|e| RiccatiFailure::Breakdown { detail: e.to_string() })?;
        let x = refined.x;
        if !is_finite(&x) {
            return Err(RiccatiFailure::BadScaling {
                detail: "the solution is not representable in double precision".into(),
            });
        }
        let ev = refined.original?;
        if !(rho < STABILITY_MARGIN) {
            return Err(RiccatiFailure::NotStabilising { spectral_radius: rho });
        }
        let worst = ev.relative_residual.max(balanced_residual);
        if !(worst <= RESIDUAL_TOLERANCE) {
            return Err(RiccatiFailure::Inaccurate { relative_residual: worst });
        }
        let diagnostics = Diagnostics {
            relative_residual: ev.relative_residual,
            balanced_residual,
            spectral_radius: rho,
            iterations,
            refinement_steps: refined.refinement_steps,
            method,
            scaling_range: self.scaling.range(),
        };
        Ok(DareSolution {
            x,
            r_bar: ev.r_bar,
            l_bar: ev.l_bar,
            gain: ev.gain,
            closed_loop: ev.closed_loop,
            diagnostics,
            scaling: self.scaling.clone(),
        })
    }
}
