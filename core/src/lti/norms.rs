//! System norms of a stable [`StateSpace`]: the H2 norm from an observability Gramian,
//! and the H∞ norm by the two-step iteration of Boyd & Balakrishnan (1990) and Bruinsma &
//! Steinbuch (1990) on the boundary eigenvalues of a Hamiltonian / symplectic pencil.

use super::analysis::FrequencyEvaluator;
use super::{StateSpace, TimeDomain};
use crate::error::{Error, Result, RiccatiFailure};
use crate::linalg::{Lu, Matrix, block, eye, norm_fro, singular_values, transpose, zeros};
use crate::riccati::solve_stein;
use faer::Scale;

/// Largest relative residual accepted for a Gramian before the norm is refused.
const GRAMIAN_RTOL: f64 = 1e-10;

/// Pencil eigenvalues closer than this (relatively) to the imaginary axis / unit circle
/// count as boundary eigenvalues. Generous on purpose: a spurious boundary eigenvalue only
/// costs one more evaluation of `σ̄(G)`, a missed one could end the iteration early.
const BOUNDARY_RTOL: f64 = 1e-6;

/// Iterations of the two-step loop before giving up (it converges quadratically,
/// typically in 3–8).
const MAX_ITERATIONS: usize = 60;

/// The most lightly damped poles whose frequencies seed the H∞ lower bound.
const SEED_POLES: usize = 10;

/// A fraction of the largest pole frequency used as one more seed frequency: any number
/// unlikely to hit a zero of `G` exactly (here 1/φ).
const GENERIC: f64 = 0.618_033_988_75;

/// Builds the `(M, N)` pencil of a system at a level γ.
type PencilAt = fn(&StateSpace, f64) -> (Matrix, Matrix);

/// The H∞ norm of a system and a frequency where it is attained.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct HinfNorm {
    /// `‖G‖∞` to the requested relative tolerance: `|value − ‖G‖∞| ≤ (rtol/2)·‖G‖∞`, up
    /// to the accuracy of the computed pencil eigenvalues and of `σ̄(G(jω))`.
    pub value: f64,
    /// A frequency (rad/s) where `σ̄(G) = value/(1 + rtol/2)`; `f64::INFINITY` for a
    /// continuous system whose supremum is its high-frequency gain `σ̄(D)`.
    pub frequency: f64,
}

impl StateSpace {
    /// The H2 norm.
    ///
    /// Discrete (thesis eq. (2)): `‖G‖₂² = Tr(B'XB + D'D)` with `X = A'XA + C'C`, solved
    /// by [`solve_stein`]. Continuous: `‖G‖₂² = Tr(B'XB)` with `A'X + XA + C'C = 0`,
    /// mapped to a Stein equation by a Cayley transform (derived at the private
    /// `continuous_observability_gramian`); a continuous system with `D ≠ 0`
    /// has an infinite H2 norm and is refused. Unstable systems are refused (the norm is
    /// infinite), as is a Gramian whose residual exceeds `1e-10` relative.
    pub fn h2_norm(&self) -> Result<f64> {
        self.ensure_stable("its H2 norm is infinite")?;
        let (x, direct) = match self.domain {
            TimeDomain::Discrete { .. } => (self.discrete_observability_gramian()?, self.d.transpose() * &self.d),
            TimeDomain::Continuous if !self.is_strictly_proper() => {
                return Err(Error::input(
                    "system.D",
                    "a continuous system with D ≠ 0 has an infinite H2 norm (its impulse response contains D·δ(t))",
                    "make the system strictly proper (D = 0), e.g. add a roll-off",
                ));
            }
            TimeDomain::Continuous => (self.continuous_observability_gramian()?, zeros(self.inputs(), self.inputs())),
        };
        let squared = (self.b.transpose() * &x * &self.b + direct).diagonal().column_vector().sum();
        Ok(squared.max(0.0).sqrt())
    }

    /// `X = A'XA + C'C` for stable discrete `A`, checked.
    fn discrete_observability_gramian(&self) -> Result<Matrix> {
        let equation = "observability Gramian X = A'XA + C'C";
        let solution = solve_stein(&self.a, &(self.c.transpose() * &self.c), equation)?;
        gramian_checked(solution.x, solution.relative_residual, equation)
    }

    /// `X` with `A'X + XA + C'C = 0` for stable continuous `A`, by the Cayley transform:
    /// with `M = αI − A` (invertible for α > 0) and `A_d = (αI + A)M⁻¹`,
    /// `(αI + A)'X(αI + A) − M'XM = 2α(A'X + XA) = −2αC'C`, so
    /// `X = A_d'XA_d + 2α(CM⁻¹)'(CM⁻¹)`, a Stein equation with `ρ(A_d) < 1` since
    /// `|α + λ| < |α − λ|` for `Re λ < 0`. `α = √(min|λ|·max|λ|)` centres the spectrum of
    /// `A_d`. The residual of the continuous equation is checked.
    fn continuous_observability_gramian(&self) -> Result<Matrix> {
        let equation = "observability Gramian A'X + XA + C'C = 0";
        let n = self.order();
        let magnitudes: Vec<f64> = self.poles()?.iter().map(|l| l.norm()).collect();
        let (lo, hi) = magnitudes.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &r| (lo.min(r), hi.max(r)));
        let alpha = if n == 0 { 1.0 } else { (lo * hi).sqrt() };
        let m = Scale(alpha) * eye(n) - &self.a;
        let lu = Lu::new(&m, "αI − A (Cayley transform of the Lyapunov equation)")?;
        let ad = lu.solve_right(&(Scale(alpha) * eye(n) + &self.a));
        let cm = lu.solve_right(&self.c);
        let q = Scale(2.0 * alpha) * (cm.transpose() * &cm);
        let x = solve_stein(&ad, &q, equation)?.x;
        let ctc = self.c.transpose() * &self.c;
        let ax = self.a.transpose() * &x;
        let residual = &ax + ax.transpose() + &ctc;
        let scale = 2.0 * norm_fro(&ax) + norm_fro(&ctc);
        gramian_checked(x, norm_fro(&residual) / scale.max(f64::MIN_POSITIVE), equation)
    }

    /// The H∞ norm `sup_ω σ̄(G)` over `s = jω` or `z = e^{jωTs}`, to relative tolerance
    /// `rtol` (between 1e-12 and 0.1), with a frequency where it is attained.
    ///
    /// Two-step iteration (Boyd & Balakrishnan 1990; Bruinsma & Steinbuch 1990, "A fast
    /// algorithm to compute the H∞-norm of a transfer function matrix", Systems & Control
    /// Letters 14): from a lower bound `γ_lb` (σ̄ at the most lightly damped poles and the
    /// ends of the frequency range), set `γ = (1 + rtol)γ_lb` and find every frequency
    /// where some singular value of `G` equals `γ` — the boundary eigenvalues of the
    /// extended Hamiltonian (continuous) or symplectic (discrete) pencil. None:
    /// `γ_lb ≤ ‖G‖∞ < γ`, and `(1 + rtol/2)γ_lb` is returned, within `rtol/2` of the norm.
    /// Otherwise `σ̄` at the midpoints between them gives a larger `γ_lb`; the iteration
    /// converges quadratically. Not a frequency grid. Each round costs one QZ of size
    /// `2n + m + p`.
    /// Unstable systems are refused (the norm is infinite). A static gain gives `σ̄(D)`.
    /// Everything runs on the balanced realisation ([`StateSpace::balanced`]): the pencil's
    /// eigenvalues and the evaluations of `σ̄` are then accurate relative to the
    /// transfer function, not to the largest entry of a badly scaled `A`.
    pub fn hinf_norm(&self, rtol: f64) -> Result<HinfNorm> {
        if !(1e-12..=0.1).contains(&rtol) {
            return Err(Error::input(
                "rtol",
                format!("{rtol} is outside [1e-12, 0.1]"),
                "ask for a relative tolerance such as 1e-6",
            ));
        }
        self.ensure_stable("its H∞ norm is infinite")?;
        self.balanced().0.balanced_hinf_norm(rtol)
    }

    /// [`StateSpace::hinf_norm`] of a stable, balanced realisation.
    fn balanced_hinf_norm(&self, rtol: f64) -> Result<HinfNorm> {
        let d_norm = singular_values(&self.d)?.first().copied().unwrap_or(0.0);
        let (nb, nc) = (norm_fro(&self.b), norm_fro(&self.c));
        if self.order() == 0 || nb == 0.0 || nc == 0.0 {
            return Ok(HinfNorm { value: d_norm, frequency: 0.0 });
        }
        let (ends, pencil): (Vec<f64>, PencilAt) = match self.domain {
            TimeDomain::Continuous => (vec![0.0], hamiltonian_pencil),
            TimeDomain::Discrete { ts } => (vec![0.0, std::f64::consts::PI / ts], symplectic_pencil),
        };
        let evaluator = FrequencyEvaluator::of_balanced(self.clone());
        let sigma = |w| evaluator.max_singular_value(w);
        let mut start = self.seed_lower_bound(&ends, sigma)?;
        if self.domain == TimeDomain::Continuous && d_norm > start.0 {
            start = (d_norm, f64::INFINITY);
        }
        two_step(sigma, |gamma| self.boundary_frequencies(pencil, gamma), start, &ends, rtol)
    }

    /// The best `(σ̄(G(ω)), ω)` over the range ends, the frequencies of the most lightly
    /// damped poles (`|λ|` and `Im λ`, or `|arg λ|/Ts` and `|ln λ|/Ts`), and one generic
    /// frequency (so that only `G ≡ 0` gives a zero bound).
    fn seed_lower_bound(&self, ends: &[f64], sigma: impl Fn(f64) -> Result<f64>) -> Result<(f64, f64)> {
        let ts = self.domain.sample_time();
        let to_s = |l: faer::c64| ts.map_or(l, |t| l.ln() / t);
        let mut poles: Vec<(f64, faer::c64)> =
            self.poles()?.into_iter().map(to_s).map(|s| (-s.re / s.norm(), s)).collect();
        poles.retain(|(zeta, s)| zeta.is_finite() && s.norm().is_finite());
        poles.sort_by(|x, y| x.0.total_cmp(&y.0));
        let nyquist = ends.last().copied().filter(|_| ts.is_some()).unwrap_or(f64::INFINITY);
        let mut candidates: Vec<f64> = ends.to_vec();
        for (_, s) in poles.iter().take(SEED_POLES) {
            candidates.extend([s.norm(), s.im.abs()].into_iter().filter(|w| *w <= nyquist));
        }
        let magnitude = poles.iter().map(|(_, s)| s.norm()).fold(0.0, f64::max);
        candidates.push((GENERIC * magnitude.max(1.0)).min(GENERIC * nyquist));
        best_of(&candidates, sigma)
    }

    /// The frequencies in `[0, ω_max]` where some singular value of `G` equals `γ`: the
    /// boundary eigenvalues of `pencil(Ĝ)` with `Ĝ = (A, Bk, C/(γk), D/γ) = G/γ`, the
    /// scalar `k = √(‖C‖/(γ‖B‖))` balancing input and output matrices. Sorted ascending.
    fn boundary_frequencies(&self, pencil: PencilAt, gamma: f64) -> Result<Vec<f64>> {
        let k = (norm_fro(&self.c) / (gamma * norm_fro(&self.b))).sqrt();
        let scaled = StateSpace {
            a: self.a.clone(),
            b: Scale(k) * &self.b,
            c: Scale(1.0 / (gamma * k)) * &self.c,
            d: Scale(1.0 / gamma) * &self.d,
            domain: self.domain,
        };
        let (m, n) = pencil(&scaled, 1.0);
        let infinite_below = 1e3 * f64::EPSILON * norm_fro(&n) / norm_fro(&m);
        let floor = f64::EPSILON * norm_fro(&self.a);
        let mut frequencies: Vec<f64> = crate::linalg::generalised_eigenvalues(&m, &n)?
            .iter()
            .filter_map(|e| e.finite(infinite_below))
            .filter_map(|l| match self.domain {
                TimeDomain::Continuous => (l.re.abs() <= BOUNDARY_RTOL * l.norm().max(floor)).then_some(l.im.abs()),
                TimeDomain::Discrete { ts } => ((l.norm() - 1.0).abs() <= BOUNDARY_RTOL).then(|| l.arg().abs() / ts),
            })
            .collect();
        frequencies.sort_by(f64::total_cmp);
        frequencies.dedup();
        Ok(frequencies)
    }
}

fn gramian_checked(x: Matrix, relative_residual: f64, equation: &str) -> Result<Matrix> {
    if relative_residual <= GRAMIAN_RTOL {
        Ok(x)
    } else {
        Err(Error::riccati(equation, RiccatiFailure::Inaccurate { relative_residual }))
    }
}

/// The extended Hamiltonian pencil `M − sN` of `G` at level `γ`, in the variables
/// `(x, λ, u, v)` of `ẋ = Ax + Bu`, `γv = Cx + Du`, `λ̇ = −A'λ − C'v`, `γu = B'λ + D'v`:
///
/// ```text
/// M = [A 0 B 0; 0 −A' 0 −C'; C 0 D −γI; 0 B' −γI D'],  N = diag(I, I, 0, 0).
/// ```
///
/// `s = jω` is an eigenvalue iff `γ` is a singular value of `G(jω)` (for `A` without
/// imaginary eigenvalues). Eliminating `(u, v)` gives the Hamiltonian of Bruinsma &
/// Steinbuch (1990); the pencil avoids inverting `D'D − γ²I`.
fn hamiltonian_pencil(sys: &StateSpace, gamma: f64) -> (Matrix, Matrix) {
    let (n, m, p) = (sys.order(), sys.inputs(), sys.outputs());
    let m_mat = block(&[
        &[&sys.a, &zeros(n, n), &sys.b, &zeros(n, p)],
        &[&zeros(n, n), &(-transpose(&sys.a)), &zeros(n, m), &(-transpose(&sys.c))],
        &[&sys.c, &zeros(p, n), &sys.d, &(Scale(-gamma) * eye(p))],
        &[&zeros(m, n), &transpose(&sys.b), &(Scale(-gamma) * eye(m)), &transpose(&sys.d)],
    ]);
    let n_mat = crate::linalg::block_diag(&[&eye(2 * n), &zeros(m + p, m + p)]);
    (m_mat, n_mat)
}

/// The extended symplectic pencil `M − zN` of discrete `G` at level `γ`, in the variables
/// `(x, ξ, u, v)` of `zx = Ax + Bu`, `γv = Cx + Du`, `ξ = z(A'ξ + C'v)`, `γu = B'ξ + D'v`
/// (the last two realise `G(1/z)'v`, which is `G(z)*v` on `|z| = 1`):
///
/// ```text
/// M = [A 0 B 0; 0 I 0 0; C 0 D −γI; 0 B' −γI D'],  N = [I 0 0 0; 0 A' 0 C'; 0; 0].
/// ```
///
/// `z = e^{jθ}` is an eigenvalue iff `γ` is a singular value of `G(e^{jθ})`; the pencil
/// is the discrete counterpart of [`hamiltonian_pencil`] and needs no inverse of `A`.
fn symplectic_pencil(sys: &StateSpace, gamma: f64) -> (Matrix, Matrix) {
    let (n, m, p) = (sys.order(), sys.inputs(), sys.outputs());
    let m_mat = block(&[
        &[&sys.a, &zeros(n, n), &sys.b, &zeros(n, p)],
        &[&zeros(n, n), &eye(n), &zeros(n, m), &zeros(n, p)],
        &[&sys.c, &zeros(p, n), &sys.d, &(Scale(-gamma) * eye(p))],
        &[&zeros(m, n), &transpose(&sys.b), &(Scale(-gamma) * eye(m)), &transpose(&sys.d)],
    ]);
    let n_mat = block(&[
        &[&eye(n), &zeros(n, n), &zeros(n, m), &zeros(n, p)],
        &[&zeros(n, n), &transpose(&sys.a), &zeros(n, m), &transpose(&sys.c)],
        &[&zeros(p + m, n), &zeros(p + m, n), &zeros(p + m, m), &zeros(p + m, p)],
    ]);
    (m_mat, n_mat)
}

/// The largest `f(ω)` over `candidates`, with its `ω`.
fn best_of(candidates: &[f64], f: impl Fn(f64) -> Result<f64>) -> Result<(f64, f64)> {
    let mut best = (f64::NEG_INFINITY, 0.0);
    for &w in candidates {
        let value = f(w)?;
        if value > best.0 {
            best = (value, w);
        }
    }
    Ok(best)
}

/// The two-step iteration, independent of the domain: `sigma(ω)` is `σ̄(G)` at `ω`,
/// `crossings(γ)` the sorted frequencies where a singular value equals `γ`, `start` a
/// lower bound `(γ_lb, ω)`, and `ends` the ends of the frequency range (always tried,
/// as they are the midpoints of intervals that wrap around 0 or Nyquist).
///
/// Each round evaluates `σ̄` at the midpoints of consecutive crossings: between two
/// consecutive crossings no singular value passes `γ`, so if `σ̄ > γ` anywhere, it is at
/// one of those midpoints (Bruinsma & Steinbuch 1990, §3). When no midpoint exceeds `γ`
/// the crossings were tangential or spurious and `γ` is an upper bound to working
/// accuracy.
fn two_step(
    sigma: impl Fn(f64) -> Result<f64>,
    crossings: impl Fn(f64) -> Result<Vec<f64>>,
    start: (f64, f64),
    ends: &[f64],
    rtol: f64,
) -> Result<HinfNorm> {
    let (mut lower, mut at) = start;
    if lower <= 0.0 {
        return Ok(HinfNorm { value: 0.0, frequency: 0.0 });
    }
    for _ in 0..MAX_ITERATIONS {
        let gamma = (1.0 + rtol) * lower;
        let w = crossings(gamma)?;
        let midpoints: Vec<f64> =
            w.windows(2).map(|pair| 0.5 * (pair[0] + pair[1])).chain(ends.iter().copied()).collect();
        let (best, best_at) = if w.is_empty() { (gamma, at) } else { best_of(&midpoints, &sigma)? };
        if best <= gamma {
            return Ok(HinfNorm { value: (1.0 + 0.5 * rtol) * lower, frequency: at });
        }
        (lower, at) = (best, best_at);
    }
    Err(Error::numerical(
        "H∞ norm (two-step iteration)",
        format!(
            "no convergence in {MAX_ITERATIONS} iterations (lower bound {lower:.9e} at ω = {at:.6e} rad/s); try a larger rtol"
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::{from_row_slice, solve};
    use crate::lti::analysis::tests::{companion, poly};
    use std::f64::consts::PI;

    fn discrete(a: Matrix, b: Matrix, c: Matrix, d: Matrix, ts: f64) -> StateSpace {
        StateSpace::new(a, b, c, d, TimeDomain::Discrete { ts }).unwrap()
    }

    fn scalar(v: f64) -> Matrix {
        from_row_slice(1, 1, &[v])
    }

    /// A discrete resonance with poles r·e^{±jθ}: those of a sampled continuous
    /// resonance with natural frequency ω and damping ζ, r = e^{−ζωTs}, θ = ω√(1−ζ²)Ts.
    fn resonance(omega: f64, zeta: f64, ts: f64) -> StateSpace {
        let (r, theta) = ((-zeta * omega * ts).exp(), omega * (1.0 - zeta * zeta).sqrt() * ts);
        let a = from_row_slice(2, 2, &[r * theta.cos(), -r * theta.sin(), r * theta.sin(), r * theta.cos()]);
        discrete(a, from_row_slice(2, 1, &[0.0, 1.0]), from_row_slice(1, 2, &[1.0, 0.5]), scalar(0.0), ts)
    }

    /// The peak of σ̄ over [0, hi] by a dense sweep, refined three times around its best
    /// point: a lower bound of the H∞ norm accurate far beyond the tolerances tested.
    fn sweep_peak(sys: &StateSpace, hi: f64, points: usize) -> (f64, f64) {
        let (mut lo_w, mut hi_w) = (0.0, hi);
        let mut best = (0.0, 0.0);
        for _ in 0..4 {
            let step = (hi_w - lo_w) / (points - 1) as f64;
            for k in 0..points {
                let w = lo_w + step * k as f64;
                let s = sys.max_singular_value(w).unwrap();
                if s > best.0 {
                    best = (s, w);
                }
            }
            (lo_w, hi_w) = ((best.1 - 2.0 * step).max(0.0), (best.1 + 2.0 * step).min(hi));
        }
        best
    }

    #[test]
    fn h2_first_order_discrete_closed_form() {
        let (a, b, c, d) = (0.8, 2.0, 0.5, 0.3);
        let sys = discrete(scalar(a), scalar(b), scalar(c), scalar(d), 0.1);
        let expected = (b * b / (1.0 - a * a) * c * c + d * d).sqrt();
        assert!((sys.h2_norm().unwrap() - expected).abs() < 1e-13 * expected);
    }

    #[test]
    fn h2_second_order_mimo_matches_impulse_response_sum() {
        let a = from_row_slice(2, 2, &[0.6, 0.5, -0.4, 0.7]);
        let b = from_row_slice(2, 2, &[1.0, 0.0, 0.5, -1.0]);
        let c = from_row_slice(2, 2, &[1.0, 2.0, 0.0, 1.0]);
        let d = from_row_slice(2, 2, &[0.1, 0.0, 0.2, 0.3]);
        let sys = discrete(a.clone(), b.clone(), c.clone(), d.clone(), 1.0);
        // Σ‖CAᵏB‖²_F + ‖D‖²_F; ρ(A) ≈ 0.8, so 400 terms leave < 1e-30.
        let mut sum = norm_fro(&d).powi(2);
        let mut akb = b;
        for _ in 0..400 {
            sum += norm_fro(&(&c * &akb)).powi(2);
            akb = &a * &akb;
        }
        assert!((sys.h2_norm().unwrap() - sum.sqrt()).abs() < 1e-12 * sum.sqrt());
    }

    #[test]
    fn h2_continuous_closed_forms() {
        for a in [0.01, 1.0, 250.0] {
            let sys = companion(&[1.0], &[1.0, a], TimeDomain::Continuous);
            let expected = 1.0 / (2.0 * a).sqrt();
            assert!((sys.h2_norm().unwrap() - expected).abs() < 1e-12 * expected, "a = {a}");
        }
        // 1/(s² + 2ζωs + ω²): ‖G‖₂² = 1/(4ζω³).
        let (zeta, omega) = (0.05, 7.0);
        let sys = companion(&[1.0], &[1.0, 2.0 * zeta * omega, omega * omega], TimeDomain::Continuous);
        let expected = 1.0 / (4.0 * zeta * omega.powi(3)).sqrt();
        assert!((sys.h2_norm().unwrap() - expected).abs() < 1e-11 * expected);
    }

    #[test]
    fn h2_continuous_non_normal_mimo_matches_kronecker_lyapunov_solve() {
        // Independent of the Cayley/Stein route: vec(A'X + XA) = (I⊗A' + A'⊗I) vec X.
        let a = from_row_slice(3, 3, &[-1.0, 10.0, 0.0, 0.0, -2.0, 30.0, 0.01, 0.0, -20.0]);
        let b = from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
        let c = from_row_slice(2, 3, &[1.0, 0.0, -1.0, 0.0, 2.0, 1.0]);
        let sys = StateSpace::new(a.clone(), b.clone(), c.clone(), zeros(2, 2), TimeDomain::Continuous).unwrap();
        assert!(sys.is_stable().unwrap());
        let n = 3;
        let kron = Matrix::from_fn(n * n, n * n, |r, s| {
            let (i, j, k, l) = (r % n, r / n, s % n, s / n);
            (if j == l { a[(k, i)] } else { 0.0 }) + (if i == k { a[(l, j)] } else { 0.0 })
        });
        let ctc = c.transpose() * &c;
        let rhs = Matrix::from_fn(n * n, 1, |r, _| -ctc[(r % n, r / n)]);
        let vec_x = solve(&kron, &rhs, "Kronecker Lyapunov").unwrap();
        let x = Matrix::from_fn(n, n, |i, j| vec_x[(i + n * j, 0)]);
        let expected = (b.transpose() * &x * &b).diagonal().column_vector().sum().sqrt();
        assert!((sys.h2_norm().unwrap() - expected).abs() < 1e-10 * expected);
    }

    #[test]
    fn h2_refuses_infinite_norms() {
        let unstable = discrete(scalar(1.1), scalar(1.0), scalar(1.0), scalar(0.0), 0.1);
        let err = unstable.h2_norm().unwrap_err().to_string();
        assert!(err.contains("unstable") && err.contains("H2 norm is infinite"), "{err}");
        let biproper = companion(&[1.0, 3.0], &[1.0, 2.0], TimeDomain::Continuous);
        assert!(biproper.h2_norm().unwrap_err().to_string().contains("D ≠ 0"));
        let gain = StateSpace::gain(from_row_slice(1, 2, &[3.0, 4.0]), TimeDomain::Discrete { ts: 1.0 });
        assert!((gain.h2_norm().unwrap() - 5.0).abs() < 1e-15);
    }

    #[test]
    fn hinf_first_order_discrete_peaks() {
        let rtol = 1e-9;
        let ts = 0.01;
        for (a, peak, at) in [(0.5, 2.0, 0.0), (0.9, 10.0, 0.0), (-0.7, 1.0 / 0.3, PI / ts)] {
            let sys = discrete(scalar(a), scalar(1.0), scalar(1.0), scalar(0.0), ts);
            let h = sys.hinf_norm(rtol).unwrap();
            assert!((h.value - peak).abs() <= rtol * peak, "a = {a}: {h:?}");
            assert!((h.frequency - at).abs() < 1e-9 * (1.0 + at), "a = {a}: {h:?}");
        }
    }

    #[test]
    fn hinf_lightly_damped_resonance_against_dense_sweep() {
        // Including poles at |z| = 0.9999 (1 kHz sampling, as the thesis' examples).
        for (omega, zeta, ts, rtol) in [(20.0, 0.005, 0.01, 1e-4), (20.0, 0.005, 0.01, 1e-8), (10.0, 0.01, 0.001, 1e-8)]
        {
            let sys = resonance(omega, zeta, ts);
            let h = sys.hinf_norm(rtol).unwrap();
            let (swept, at) = sweep_peak(&sys, PI / ts, 4001);
            assert!(swept <= h.value * (1.0 + rtol), "sweep {swept} exceeds {h:?} by more than rtol");
            assert!((h.value - swept).abs() <= rtol * swept, "{h:?} vs sweep {swept}");
            assert!((h.frequency - at).abs() < 0.05, "{h:?} vs sweep at {at}");
        }
    }

    #[test]
    fn hinf_behind_a_delay_line_is_the_norm_without_it() {
        // z^−N·H(z) and H(z) have one norm; the delay line puts N nilpotent states (and
        // 2N eigenvalues at 0 and ∞) in the symplectic pencil, whose unit-circle
        // eigenvalues a QZ must still find. The peak sits at θ = 2.6, not at an end.
        let ts = 0.1;
        let filter = resonance(26.0, 0.02, ts);
        let expected = filter.hinf_norm(1e-10).unwrap();
        assert!((expected.frequency * ts - 2.6).abs() < 0.01, "{expected:?}");
        for n in [1, 4, 8, 16, 40] {
            let line = discrete(
                Matrix::from_fn(n, n, |i, j| if j == i + 1 { 1.0 } else { 0.0 }),
                Matrix::from_fn(n, 1, |i, _| if i == n - 1 { 1.0 } else { 0.0 }),
                Matrix::from_fn(1, n, |_, j| if j == 0 { 1.0 } else { 0.0 }),
                scalar(0.0),
                ts,
            );
            let delayed = crate::lti::series(&line, &filter).unwrap();
            let h = delayed.hinf_norm(1e-10).unwrap();
            assert!((h.value - expected.value).abs() <= 1e-9 * expected.value, "N = {n}: {h:?} vs {expected:?}");
        }
    }

    #[test]
    fn hinf_mimo_rotation_invariance_and_sweep() {
        // G = U·diag(1/(z − 0.5), 2/(z + 0.8))·V with orthogonal U, V: ‖G‖∞ = 2/0.2 = 10
        // at Nyquist, with the states coupled by a similarity T.
        let ts = 0.1;
        let (c1, s1, c2, s2) = (0.6, 0.8, 0.28, 0.96);
        let u = from_row_slice(2, 2, &[c1, -s1, s1, c1]);
        let v = from_row_slice(2, 2, &[c2, s2, -s2, c2]);
        let t = from_row_slice(2, 2, &[1.0, 2.0, 0.5, 3.0]);
        let t_inv = crate::linalg::inverse(&t, "T").unwrap();
        let a = &t_inv * from_row_slice(2, 2, &[0.5, 0.0, 0.0, -0.8]) * &t;
        let b = &t_inv * from_row_slice(2, 2, &[1.0, 0.0, 0.0, 2.0]) * &v;
        let c = &u * &t;
        let sys = discrete(a, b, c, zeros(2, 2), ts);
        let h = sys.hinf_norm(1e-10).unwrap();
        assert!((h.value - 10.0).abs() <= 1e-9, "{h:?}");
        assert!((h.frequency - PI / ts).abs() < 1e-9, "{h:?}");
        // A coupled MIMO system with an interior peak, against the sweep.
        let a = from_row_slice(3, 3, &[0.5, 0.6, 0.0, -0.6, 0.5, 0.2, 0.1, 0.0, -0.3]);
        let b = from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 0.5, -0.5]);
        let c = from_row_slice(2, 3, &[1.0, 0.0, 1.0, 0.0, 1.0, -1.0]);
        let d = from_row_slice(2, 2, &[0.1, 0.0, 0.0, -0.2]);
        let sys = discrete(a, b, c, d, 1.0);
        let rtol = 1e-7;
        let h = sys.hinf_norm(rtol).unwrap();
        let (swept, _) = sweep_peak(&sys, PI, 2001);
        assert!((h.value - swept).abs() <= rtol * swept, "{h:?} vs sweep {swept}");
    }

    #[test]
    fn hinf_continuous_second_order_analytic_peak() {
        for (zeta, omega) in [(0.1, 3.0), (0.01, 50.0), (0.5, 0.2)] {
            let sys = companion(&[1.0], &[1.0, 2.0 * zeta * omega, omega * omega], TimeDomain::Continuous);
            let rtol = 1e-9;
            let h = sys.hinf_norm(rtol).unwrap();
            let peak = 1.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt()) / (omega * omega);
            let at = omega * (1.0 - 2.0 * zeta * zeta).sqrt();
            assert!((h.value - peak).abs() <= rtol * peak, "ζ = {zeta}: {h:?} vs {peak}");
            // The peak is flat: its frequency is known to about √rtol.
            assert!((h.frequency - at).abs() <= 1e-3 * at, "ζ = {zeta}: {h:?} vs ω_r = {at}");
        }
    }

    #[test]
    fn hinf_continuous_supremum_at_infinity_and_static_gain() {
        // (s + 1)/(s + 2): |G| rises from 0.5 to 1 as ω → ∞.
        let sys = companion(&[1.0, 1.0], &poly(&[-2.0]), TimeDomain::Continuous);
        let h = sys.hinf_norm(1e-8).unwrap();
        assert!((h.value - 1.0).abs() <= 1e-8 && h.frequency == f64::INFINITY, "{h:?}");
        let gain = StateSpace::gain(from_row_slice(2, 2, &[3.0, 0.0, 0.0, -4.0]), TimeDomain::Continuous);
        assert_eq!(gain.hinf_norm(1e-6).unwrap().value, 4.0);
    }

    #[test]
    fn norms_are_invariant_under_badly_scaled_state_coordinates() {
        let a = from_row_slice(3, 3, &[0.5, 0.6, 0.0, -0.6, 0.5, 0.2, 0.1, 0.0, -0.3]);
        let b = from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 0.5, -0.5]);
        let c = from_row_slice(2, 3, &[1.0, 0.0, 1.0, 0.0, 1.0, -1.0]);
        let d = from_row_slice(2, 2, &[0.1, 0.0, 0.0, -0.2]);
        let plain = discrete(a.clone(), b.clone(), c.clone(), d.clone(), 1.0);
        let t = crate::linalg::block_diag(&[&scalar(1e-4), &scalar(1.0), &scalar(1e4)]);
        let t_inv = crate::linalg::block_diag(&[&scalar(1e4), &scalar(1.0), &scalar(1e-4)]);
        let scaled = discrete(&t_inv * &a * &t, &t_inv * &b, &c * &t, d, 1.0);
        let (h_plain, h_scaled) = (plain.hinf_norm(1e-8).unwrap(), scaled.hinf_norm(1e-8).unwrap());
        assert!((h_plain.value - h_scaled.value).abs() <= 1e-8 * h_plain.value, "{h_plain:?} vs {h_scaled:?}");
        let (n_plain, n_scaled) = (plain.h2_norm().unwrap(), scaled.h2_norm().unwrap());
        assert!((n_plain - n_scaled).abs() <= 1e-10 * n_plain, "{n_plain} vs {n_scaled}");
        // Tiny gains, as in the thesis' chapter 8 plant: the norm scales exactly.
        let tiny = discrete(a, Scale(1e-8) * &b, c, zeros(2, 2), 1.0);
        let reference = discrete(plain.a.clone(), plain.b.clone(), plain.c.clone(), zeros(2, 2), 1.0);
        let (h_tiny, h_ref) = (tiny.hinf_norm(1e-8).unwrap(), reference.hinf_norm(1e-8).unwrap());
        assert!((h_tiny.value / 1e-8 - h_ref.value).abs() <= 1e-8 * h_ref.value, "{h_tiny:?} vs {h_ref:?}");
    }

    /// The FIR filter `d₀ + c₁z⁻¹ + c₂z⁻²` as a shift register (A nilpotent).
    fn fir(d0: f64, c1: f64, c2: f64) -> StateSpace {
        let a = from_row_slice(2, 2, &[0.0, 0.0, 1.0, 0.0]);
        discrete(a, from_row_slice(2, 1, &[1.0, 0.0]), from_row_slice(1, 2, &[c1, c2]), scalar(d0), 0.5)
    }

    #[test]
    fn norms_of_fir_filters() {
        // Singular A: the symplectic pencil has infinite eigenvalues besides the finite ones.
        let average = fir(1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0);
        let h = average.hinf_norm(1e-9).unwrap();
        assert!((h.value - 1.0).abs() <= 1e-9 && h.frequency == 0.0, "{h:?}");
        let difference = fir(1.0, -2.0, 1.0); // (1 − z⁻¹)²: peak 4 at Nyquist
        let h = difference.hinf_norm(1e-9).unwrap();
        assert!((h.value - 4.0).abs() <= 4e-9 && (h.frequency - PI / 0.5).abs() < 1e-9, "{h:?}");
        assert!((difference.h2_norm().unwrap() - 6f64.sqrt()).abs() < 1e-14);
        // 1 − 0.25z⁻² = (z² − 0.25)/z²: zeros ±0.5.
        let mut zeros: Vec<f64> = fir(1.0, 0.0, -0.25).zeros().unwrap().iter().map(|z| z.re).collect();
        zeros.sort_by(f64::total_cmp);
        assert!((zeros[0] + 0.5).abs() < 1e-12 && (zeros[1] - 0.5).abs() < 1e-12, "{zeros:?}");
    }

    #[test]
    fn hinf_refuses_unstable_systems_and_bad_tolerances() {
        let unstable = companion(&[1.0], &poly(&[0.5, -1.0]), TimeDomain::Continuous);
        let err = unstable.hinf_norm(1e-6).unwrap_err().to_string();
        assert!(err.contains("H∞ norm is infinite"), "{err}");
        let marginal = discrete(scalar(-1.0), scalar(1.0), scalar(1.0), scalar(0.0), 1.0);
        assert!(marginal.hinf_norm(1e-6).is_err());
        let fine = discrete(scalar(0.5), scalar(1.0), scalar(1.0), scalar(0.0), 1.0);
        assert!(fine.hinf_norm(0.0).is_err() && fine.hinf_norm(f64::NAN).is_err());
    }
    /// The same random stable systems in states whose units spread over 1e-4…1e4 (not
    /// powers of two, so balancing cannot undo the change exactly): the frequency response
    /// and the H∞ norm are those of the transfer function. Without balancing, the
    /// Hessenberg evaluation loses the small entries of the scaled A and σ̄ comes out
    /// wrong from the fourth digit on (seen on preview closed loops at 1.5e-3).
    #[test]
    fn norm_and_response_do_not_depend_on_the_units_of_the_states() {
        let mut rng = crate::random::SplitMix64::new(20_261_219);
        for seed in 0..40 {
            let (n, m, p) = (rng.int(4, 16), rng.int(1, 3), rng.int(1, 3));
            let a = rng.matrix(n, n);
            let a = Scale(rng.uniform(0.3, 0.95) / crate::linalg::spectral_radius(&a).unwrap()) * &a;
            let sys = discrete(a, rng.matrix(n, m), rng.matrix(p, n), rng.matrix(p, m), 0.01);
            let units: Vec<f64> = (0..n).map(|_| 10f64.powf(rng.uniform(-4.0, 4.0))).collect();
            let t = Matrix::from_fn(n, n, |i, j| if i == j { units[i] } else { 0.0 });
            let t_inv = Matrix::from_fn(n, n, |i, j| if i == j { 1.0 / units[i] } else { 0.0 });
            let scaled = discrete(&t_inv * &sys.a * &t, &t_inv * &sys.b, &sys.c * &t, sys.d.clone(), 0.01);
            let omega: Vec<f64> = (0..50).map(|k| PI / 0.01 * (k as f64 + 0.5) / 50.0).collect();
            let (g, h) = (sys.frequency_response(&omega).unwrap(), scaled.frequency_response(&omega).unwrap());
            for (k, (g, h)) in g.iter().zip(&h).enumerate() {
                let size =
                    (0..p).flat_map(|i| (0..m).map(move |j| (i, j))).map(|(i, j)| g[(i, j)].norm()).fold(0.0, f64::max);
                let diff = (0..p)
                    .flat_map(|i| (0..m).map(move |j| (i, j)))
                    .map(|(i, j)| (g[(i, j)] - h[(i, j)]).norm())
                    .fold(0.0, f64::max);
                assert!(diff <= 1e-10 * size, "seed {seed}, n {n}, ω[{k}]: response off by {diff:e} of {size:e}");
            }
            let (norm, norm_scaled) = (sys.hinf_norm(1e-9).unwrap().value, scaled.hinf_norm(1e-9).unwrap().value);
            assert!(
                (norm - norm_scaled).abs() <= 1e-9 * norm,
                "seed {seed}, n {n}: ‖G‖∞ {norm} vs {norm_scaled} in other units"
            );
        }
    }
}
