//! Analysis of a [`StateSpace`]: poles, stability, invariant (transmission) zeros,
//! frequency response with a Bode helper, and the DC gain.
//!
//! Frequencies are angular, in rad/s, in both domains: a continuous system is evaluated at
//! `s = jω`, a discrete one at `z = e^{jωTs}` (so the Nyquist frequency is `π/Ts`).

use super::{StateSpace, TimeDomain};
use crate::error::{Error, Result, short_complex};
use crate::linalg::{
    Lu, Matrix, c64, eigenvalues, eye, generalised_eigenvalues, hstack, norm_fro, sub, transpose, vstack, zeros,
};
use faer::{Mat, Scale};

/// Relative margin of [`StateSpace::is_stable`]: poles within `τ = STABILITY_MARGIN ·
/// max(1, ‖A‖_F)` (discrete) or `τ = STABILITY_MARGIN · ‖A‖_F` (continuous) of the stability
/// boundary count as unstable, because rounding moves computed eigenvalues by about
/// `ε‖A‖`, and an eigenvalue on the boundary must never be reported as stable.
pub const STABILITY_MARGIN: f64 = 1e3 * f64::EPSILON;

impl StateSpace {
    /// The poles: the eigenvalues of `A`.
    pub fn poles(&self) -> Result<Vec<c64>> {
        eigenvalues(&self.a)
    }

    /// Whether the system is asymptotically stable: every pole has `|λ| < 1 − τ`
    /// (discrete) or `Re λ < −τ` (continuous), with `τ` as in [`STABILITY_MARGIN`].
    /// A system without states is stable.
    pub fn is_stable(&self) -> Result<bool> {
        Ok(self.least_stable_pole()?.is_none_or(|(_, stable)| stable))
    }

    /// [`Error::Input`] unless [`StateSpace::is_stable`]; `consequence` completes the
    /// message "…, so {consequence}" (e.g. "its H2 norm is infinite").
    pub fn ensure_stable(&self, consequence: &str) -> Result<()> {
        match self.least_stable_pole()? {
            Some((pole, false)) => {
                let place = match self.domain {
                    TimeDomain::Discrete { .. } => format!("|λ| = {:.9} is not below 1", pole.norm()),
                    TimeDomain::Continuous => format!("Re λ = {:.3e} is not negative", pole.re),
                };
                Err(Error::input(
                    "system",
                    format!(
                        "the system is unstable: its pole λ = {} ({place}), so {consequence}",
                        short_complex(pole.re, pole.im)
                    ),
                    "stabilise the system first (close a feedback loop), or, if that mode is uncontrollable or unobservable, remove it with a minimal realisation",
                ))
            }
            _ => Ok(()),
        }
    }

    /// The pole closest to (or beyond) the stability boundary and whether it is inside
    /// the stability region by the margin of [`STABILITY_MARGIN`]; `None` without states.
    fn least_stable_pole(&self) -> Result<Option<(c64, bool)>> {
        let scale = norm_fro(&self.a);
        let (key, limit): (fn(&c64) -> f64, f64) = match self.domain {
            TimeDomain::Discrete { .. } => (|l| l.norm(), 1.0 - STABILITY_MARGIN * scale.max(1.0)),
            TimeDomain::Continuous => (|l| l.re, -STABILITY_MARGIN * scale),
        };
        let poles = self.poles()?;
        let worst = poles.into_iter().max_by(|x, y| key(x).total_cmp(&key(y)));
        Ok(worst.map(|l| (l, key(&l) < limit)))
    }

    /// The invariant zeros: the finite generalised eigenvalues of the Rosenbrock pencil
    /// `[A B; C D] − λ[I 0; 0 0]`, i.e. the λ where its rank drops below its normal rank.
    /// For a minimal realisation these are the transmission zeros; a non-minimal one may
    /// add decoupling zeros.
    ///
    /// Method: Emami-Naeini & Van Dooren (1982), "Computation of zeros of linear
    /// multivariable systems", Automatica 18(4). Orthogonal deflations remove the
    /// infinite zeros and the left, then (on the dual) the right Kronecker structure,
    /// leaving a system with `D` square and invertible; a column compression of `[C D]`
    /// then gives a regular pencil whose eigenvalues (QZ) are exactly the finite zeros.
    /// Works for square, non-square and rank-deficient systems and for static gains.
    /// `B` and `C` are first scaled to the norm of `A` (`(A, βB, γC, βγD)` has the same
    /// zeros), then rank decisions use the tolerance `10·(n + max(m, p))·ε·‖[A B; C D]‖_F`.
    pub fn zeros(&self) -> Result<Vec<c64>> {
        let na = norm_fro(&self.a);
        let scale_to_a = |m: &Matrix| if na > 0.0 && norm_fro(m) > 0.0 { na / norm_fro(m) } else { 1.0 };
        let (beta, gamma) = (scale_to_a(&self.b), scale_to_a(&self.c));
        let quad = Quad {
            a: self.a.clone(),
            b: Scale(beta) * &self.b,
            c: Scale(gamma) * &self.c,
            d: Scale(beta * gamma) * &self.d,
        };
        let system = hstack(&[&vstack(&[&quad.a, &quad.c]), &vstack(&[&quad.b, &quad.d])]);
        let size = self.order() + self.inputs().max(self.outputs());
        let tol = 10.0 * size as f64 * f64::EPSILON * norm_fro(&system);
        let full_row = quad.reduce(tol)?;
        let square = full_row.dual().reduce(tol)?;
        square.regular_pencil_zeros(tol)
    }

    /// The point at frequency `omega` (rad/s): `s = jω`, or `z = e^{jωTs}`.
    pub fn frequency_point(&self, omega: f64) -> c64 {
        frequency_point(self.domain, omega)
    }

    /// `G(x) = C(xI − A)⁻¹B + D` at one complex point `x`. Fails with [`Error::Input`]
    /// when `x` is a pole to working precision (`xI − A` numerically singular).
    pub fn evaluate(&self, x: c64) -> Result<Mat<c64>> {
        if !(x.re.is_finite() && x.im.is_finite()) {
            return Err(Error::input(
                "evaluation point",
                format!("{x} is not a finite complex number"),
                "give a finite point",
            ));
        }
        FrequencyEvaluator::new(self).at(x)
    }

    /// The frequency response `G(jω)` (continuous) or `G(e^{jωTs})` (discrete) at each
    /// `ω` in `omega` (rad/s), each a `p × m` complex matrix. `A` is reduced to Hessenberg
    /// form once; each frequency then costs one `O(n²)` complex solve of `(xI − H)X = Q'B`
    /// with a pivot check. Frequencies above Nyquist alias in discrete time.
    pub fn frequency_response(&self, omega: &[f64]) -> Result<Vec<Mat<c64>>> {
        check_frequencies(omega)?;
        let evaluator = FrequencyEvaluator::new(self);
        omega.iter().map(|&w| evaluator.at_frequency(w)).collect()
    }

    /// The largest singular value `σ̄(G)` at frequency `omega` (rad/s).
    pub fn max_singular_value(&self, omega: f64) -> Result<f64> {
        FrequencyEvaluator::new(self).max_singular_value(omega)
    }

    /// Magnitude and phase of every input–output channel at the frequencies `omega`
    /// (rad/s), for Bode plots. See [`Bode`] for units.
    pub fn bode(&self, omega: &[f64]) -> Result<Bode> {
        let response = self.frequency_response(omega)?;
        let mut channels = Vec::with_capacity(self.outputs() * self.inputs());
        for output in 0..self.outputs() {
            for input in 0..self.inputs() {
                let values: Vec<c64> = response.iter().map(|g| g[(output, input)]).collect();
                channels.push(BodeChannel {
                    output,
                    input,
                    magnitude: values.iter().map(|g| g.norm()).collect(),
                    phase_deg: unwrapped_phase_deg(&values),
                });
            }
        }
        Ok(Bode { omega: omega.to_vec(), channels })
    }

    /// A logarithmically spaced grid of `points` frequencies (rad/s) covering the poles
    /// and zeros: from a tenth of the smallest to ten times the largest non-zero
    /// characteristic frequency (`|λ|`, or `|ln λ|/Ts` in discrete time), ending exactly
    /// at the Nyquist frequency `π/Ts` for a discrete system (and starting no higher than
    /// a thousandth of it). Without characteristic
    /// frequencies it spans 0.01–100 rad/s, or four decades below Nyquist.
    pub fn frequency_grid(&self, points: usize) -> Result<Vec<f64>> {
        let mut characteristic: Vec<f64> =
            self.poles()?.into_iter().chain(self.zeros()?).map(|l| self.natural_frequency(l)).collect();
        characteristic.retain(|w| w.is_finite() && *w > 0.0);
        let lo = characteristic.iter().copied().fold(f64::INFINITY, f64::min) / 10.0;
        let hi = characteristic.iter().copied().fold(0.0, f64::max) * 10.0;
        let (lo, hi) = match self.domain {
            TimeDomain::Continuous if characteristic.is_empty() => (1e-2, 1e2),
            TimeDomain::Continuous => (lo, hi),
            TimeDomain::Discrete { ts } => {
                let nyquist = std::f64::consts::PI / ts;
                (if characteristic.is_empty() { nyquist * 1e-4 } else { lo.min(nyquist * 1e-3) }, nyquist)
            }
        };
        log_frequency_grid(lo, hi, points)
    }

    /// The natural frequency (rad/s) of a pole or zero: `|λ|`, or `|ln λ|/Ts`.
    fn natural_frequency(&self, l: c64) -> f64 {
        match self.domain {
            TimeDomain::Continuous => l.norm(),
            TimeDomain::Discrete { ts } => l.ln().norm() / ts,
        }
    }

    /// The steady-state gain `G(0) = D − CA⁻¹B` (continuous) or `G(1) = C(I − A)⁻¹B + D`
    /// (discrete). Fails when the system has a pole at `s = 0` / `z = 1` (an integrator:
    /// the DC gain is infinite).
    pub fn dc_gain(&self) -> Result<Matrix> {
        let shifted = match self.domain {
            TimeDomain::Continuous => -&self.a,
            TimeDomain::Discrete { .. } => eye(self.order()) - &self.a,
        };
        let lu = Lu::new(&shifted, "sI − A at DC").map_err(|_| {
            Error::input(
                "system",
                "the system has a pole at DC (s = 0 or z = 1, an integrator), so its DC gain is infinite",
                "remove the integrator, or evaluate the frequency response at a small non-zero frequency instead",
            )
        })?;
        Ok(&self.c * lu.solve(&self.b) + &self.d)
    }

    /// Whether `D = 0` (every channel rolls off at high frequency). A state-space system
    /// is always proper.
    pub fn is_strictly_proper(&self) -> bool {
        self.d.nrows() == 0 || self.d.ncols() == 0 || self.d.norm_max() == 0.0
    }

    /// The relative degree: the smallest `k` whose Markov parameter (`D` for `k = 0`,
    /// `CA^{k−1}B` for `k ≥ 1`) is non-zero, i.e. larger than `rtol` times
    /// `‖C‖_F‖A‖_F^{k−1}‖B‖_F` (for `k = 0`, any non-zero `D`). `None` when the first
    /// `n + 1` Markov parameters all vanish, which by Cayley–Hamilton means `G ≡ 0`.
    pub fn relative_degree(&self, rtol: f64) -> Option<usize> {
        if !self.is_strictly_proper() {
            return Some(0);
        }
        let (na, nc) = (norm_fro(&self.a), norm_fro(&self.c));
        let mut ak_b = self.b.clone();
        let mut bound = nc * norm_fro(&self.b);
        for k in 1..=self.order() {
            if norm_fro(&(&self.c * &ak_b)) > rtol * bound {
                return Some(k);
            }
            ak_b = &self.a * &ak_b;
            bound *= na;
        }
        None
    }
}

/// The magnitude and phase of each channel of a frequency response.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Bode {
    /// The frequencies, rad/s.
    pub omega: Vec<f64>,
    /// One entry per (output, input) pair, outputs outer.
    pub channels: Vec<BodeChannel>,
}

/// One channel of a [`Bode`] response.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BodeChannel {
    pub output: usize,
    pub input: usize,
    /// `|G_ij|`, absolute (not dB; see [`BodeChannel::magnitude_db`]).
    pub magnitude: Vec<f64>,
    /// `arg G_ij` in degrees, unwrapped along the frequency axis (no jumps of 360°),
    /// starting in (−180°, 180°].
    pub phase_deg: Vec<f64>,
}

impl BodeChannel {
    /// `20·log₁₀|G_ij|` in dB (−∞ where the response is exactly zero).
    pub fn magnitude_db(&self) -> Vec<f64> {
        self.magnitude.iter().map(|m| 20.0 * m.log10()).collect()
    }
}

/// `points` frequencies from `lo` to `hi` (rad/s, both included), equally spaced in
/// `log ω`.
pub fn log_frequency_grid(lo: f64, hi: f64, points: usize) -> Result<Vec<f64>> {
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
        return Err(Error::input(
            "frequency range",
            format!("[{lo}, {hi}] rad/s is not an increasing range of positive numbers"),
            "give 0 < lowest < highest frequency",
        ));
    }
    if points < 2 {
        return Err(Error::input(
            "frequency points",
            format!("{points} points cannot span a range"),
            "ask for at least 2 points",
        ));
    }
    let (l0, l1) = (lo.ln(), hi.ln());
    let step = (l1 - l0) / (points - 1) as f64;
    let mut grid: Vec<f64> = (0..points).map(|k| (l0 + step * k as f64).exp()).collect();
    (grid[0], grid[points - 1]) = (lo, hi);
    Ok(grid)
}

fn check_frequencies(omega: &[f64]) -> Result<()> {
    match omega.iter().position(|w| !w.is_finite()) {
        Some(k) => Err(Error::input(
            format!("frequency {}", k + 1),
            format!("{} is not a finite number", omega[k]),
            "give frequencies in rad/s as finite numbers",
        )),
        None => Ok(()),
    }
}

/// Phase in degrees, unwrapped so that consecutive values differ by at most 180°.
fn unwrapped_phase_deg(values: &[c64]) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::with_capacity(values.len());
    for v in values {
        let raw = v.arg().to_degrees();
        let phase = match out.last() {
            Some(prev) => raw + 360.0 * ((prev - raw) / 360.0).round(),
            None => raw,
        };
        out.push(phase);
    }
    out
}

/// A realisation in upper Hessenberg coordinates, `(H, Q'B, CQ, D)` with `A = QHQ'`
/// (orthogonal `Q`, faer's blocked Householder reduction), so that each evaluation of
/// `G(x)` costs `O(n²·m)` instead of the `O(n³)` of a dense LU (Laub 1981, "Efficient
/// multivariable frequency response computations", IEEE TAC 26(2)), with `m` the
/// smaller of the inputs and the outputs: a system with fewer outputs than inputs is
/// evaluated through its dual, `G(x)ᵀ = Bᵀ(xI − Aᵀ)⁻¹Cᵀ + Dᵀ`, which solves for as many
/// right-hand sides as it has outputs.
///
/// The realisation is balanced first ([`StateSpace::balanced`], exact powers of two).
/// The Hessenberg reduction and the shifted solves are backward stable relative to ‖A‖,
/// so with states in very different units (entries of A over 1e-8…1e8) the small
/// entries lose their digits and `G` comes out wrong in the third digit; balanced, the
/// response is that of the transfer function whatever the state coordinates.
pub(crate) struct FrequencyEvaluator {
    h: Matrix,
    b: Matrix,
    c: Matrix,
    d: Matrix,
    domain: TimeDomain,
    /// Whether `(H, Q'B, CQ, D)` realises the dual, whose response is `Gᵀ`.
    dual: bool,
}

impl FrequencyEvaluator {
    pub(crate) fn new(sys: &StateSpace) -> Self {
        Self::of_balanced(sys.balanced().0)
    }

    /// [`FrequencyEvaluator::new`] of a realisation that is balanced already.
    pub(crate) fn of_balanced(sys: StateSpace) -> Self {
        let dual = sys.outputs() < sys.inputs();
        let (a, b, c, d) = if dual {
            (transpose(&sys.a), transpose(&sys.c), transpose(&sys.b), transpose(&sys.d))
        } else {
            (sys.a, sys.b, sys.c, sys.d)
        };
        let q = hessenberg_basis(&a);
        let h = q.transpose() * &a * &q;
        let h = Mat::from_fn(h.nrows(), h.ncols(), |i, j| if i > j + 1 { 0.0 } else { h[(i, j)] });
        FrequencyEvaluator { h, b: q.transpose() * &b, c: &c * &q, d, domain: sys.domain, dual }
    }

    /// `G` at frequency `omega` (rad/s).
    pub(crate) fn at_frequency(&self, omega: f64) -> Result<Mat<c64>> {
        self.at(frequency_point(self.domain, omega))
    }

    /// `C(xI − A)⁻¹B + D` = `CQ(xI − H)⁻¹Q'B + D`.
    fn at(&self, x: c64) -> Result<Mat<c64>> {
        let solved = solve_shifted_hessenberg(&self.h, x, &self.b)?;
        let g = |i: usize, j: usize| {
            (0..self.h.nrows()).fold(c64::new(self.d[(i, j)], 0.0), |acc, k| acc + solved[(k, j)] * self.c[(i, k)])
        };
        Ok(match self.dual {
            false => Mat::from_fn(self.d.nrows(), self.d.ncols(), g),
            true => Mat::from_fn(self.d.ncols(), self.d.nrows(), |i, j| g(j, i)),
        })
    }

    /// `σ̄(G)` at frequency `omega` (rad/s).
    pub(crate) fn max_singular_value(&self, omega: f64) -> Result<f64> {
        let g = self.at_frequency(omega)?;
        if g.nrows() == 0 || g.ncols() == 0 {
            return Ok(0.0);
        }
        let s = g.singular_values().map_err(|e| Error::numerical("singular values of G", format!("{e:?}")))?;
        Ok(s.first().copied().unwrap_or(0.0))
    }
}

/// The point at frequency `omega` (rad/s): `s = jω`, or `z = e^{jωTs}`.
fn frequency_point(domain: TimeDomain, omega: f64) -> c64 {
    match domain {
        TimeDomain::Continuous => c64::new(0.0, omega),
        TimeDomain::Discrete { ts } => c64::new(0.0, omega * ts).exp(),
    }
}

/// An orthogonal `Q` with `Q'AQ` upper Hessenberg (identity for `n ≤ 2`).
fn hessenberg_basis(a: &Matrix) -> Matrix {
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::{evd::hessenberg, householder, qr::no_pivoting::factor::recommended_block_size};
    let n = a.nrows();
    let mut q = eye(n);
    if n <= 2 {
        return q;
    }
    let par = faer::Par::Seq;
    let bs = recommended_block_size::<f64>(n - 1, n - 1);
    let scratch = hessenberg::hessenberg_in_place_scratch::<f64>(n, bs, par, Default::default())
        .or(householder::apply_block_householder_sequence_on_the_right_in_place_scratch::<f64>(n - 1, bs, n - 1));
    let mut buffer = MemBuffer::new(scratch);
    let stack = MemStack::new(&mut buffer);
    let mut h = a.clone();
    let mut factor = zeros(bs, n - 1);
    hessenberg::hessenberg_in_place(h.as_mut(), factor.as_mut(), par, stack, Default::default());
    householder::apply_block_householder_sequence_on_the_right_in_place_with_conj(
        h.as_ref().submatrix(1, 0, n - 1, n - 1),
        factor.as_ref(),
        faer::Conj::No,
        q.as_mut().submatrix_mut(1, 1, n - 1, n - 1),
        par,
        stack,
    );
    q
}

/// `(xI − H)⁻¹B` for upper Hessenberg `H`: Gaussian elimination with pivoting between
/// adjacent rows (the only ones with entries below the diagonal), then back
/// substitution, `O(n²)` per column of `B`. Fails with [`Error::Input`] when `x` is a pole
/// to working precision (pivot ratio below `n·ε`, as in [`Lu::new`]).
fn solve_shifted_hessenberg(h: &Matrix, x: c64, b: &Matrix) -> Result<Mat<c64>> {
    let (n, m) = (h.nrows(), b.ncols());
    let mut w = Mat::from_fn(n, n, |i, j| if i == j { x - h[(i, j)] } else { c64::new(-h[(i, j)], 0.0) });
    let mut rhs = Mat::from_fn(n, m, |i, j| c64::new(b[(i, j)], 0.0));
    for k in 0..n.saturating_sub(1) {
        if w[(k + 1, k)].norm() > w[(k, k)].norm() {
            for j in k..n {
                (w[(k, j)], w[(k + 1, j)]) = (w[(k + 1, j)], w[(k, j)]);
            }
            for j in 0..m {
                (rhs[(k, j)], rhs[(k + 1, j)]) = (rhs[(k + 1, j)], rhs[(k, j)]);
            }
        }
        if w[(k, k)].norm() == 0.0 {
            continue;
        }
        let l = w[(k + 1, k)] / w[(k, k)];
        for j in k + 1..n {
            let v = w[(k, j)];
            w[(k + 1, j)] -= l * v;
        }
        for j in 0..m {
            let v = rhs[(k, j)];
            rhs[(k + 1, j)] -= l * v;
        }
    }
    let (min, max) =
        (0..n).map(|i| w[(i, i)].norm()).fold((f64::INFINITY, 0.0f64), |(lo, hi), p| (lo.min(p), hi.max(p)));
    if n > 0 && (min.is_nan() || min <= max * n as f64 * f64::EPSILON) {
        return Err(Error::input(
            "frequency",
            format!(
                "the transfer function is not defined at {}: it is a pole to working precision (pivot ratio {:.1e})",
                short_complex(x.re, x.im),
                min / max
            ),
            "evaluate at frequencies away from the poles on the imaginary axis / unit circle",
        ));
    }
    for j in 0..m {
        for i in (0..n).rev() {
            let tail = (i + 1..n).fold(rhs[(i, j)], |acc, k| acc - w[(i, k)] * rhs[(k, j)]);
            rhs[(i, j)] = tail / w[(i, i)];
        }
    }
    Ok(rhs)
}

/// A bare quadruple `(A, B, C, D)` used during the zero computation (no domain).
struct Quad {
    a: Matrix,
    b: Matrix,
    c: Matrix,
    d: Matrix,
}

/// A full SVD `m = U Σ V'`, with `U`, `V` square orthogonal and the numerical rank at
/// absolute tolerance `tol`. Empty dimensions give identities and rank 0.
fn svd_rank(m: &Matrix, tol: f64) -> Result<(Matrix, Matrix, usize)> {
    let (r, c) = (m.nrows(), m.ncols());
    if r == 0 || c == 0 {
        return Ok((eye(r), eye(c), 0));
    }
    let svd = m.svd().map_err(|e| Error::numerical("SVD (zeros)", format!("{e:?}")))?;
    let s = svd.S().column_vector();
    let rank = (0..r.min(c)).filter(|&i| s[i] > tol).count();
    Ok((svd.U().to_owned(), svd.V().to_owned(), rank))
}

impl Quad {
    fn dual(&self) -> Quad {
        Quad { a: transpose(&self.a), b: transpose(&self.c), c: transpose(&self.b), d: transpose(&self.d) }
    }

    /// Emami-Naeini & Van Dooren's reduction (1982, §3): returns a system with the same
    /// finite zeros and `D` of full row rank. Each step compresses the rows of `D`
    /// (`U'D = [D₁; 0]`, `U'C = [C₁; C₂]`), drops the zero rows of `C₂` (zero rows of the
    /// pencil), and moves the remaining rows of `C₂` onto the last `ρ` states by an
    /// orthogonal `W` (`C₂W = [0 R]`, `R` invertible). Those states and rows form a block
    /// `[A₂₂ − λI; R]` of full column rank for every λ, which deflates, leaving
    /// `(A₁₁, B₁, [A₂₁; C₁₁], [B₂; D₁])`.
    fn reduce(mut self, tol: f64) -> Result<Quad> {
        loop {
            let (n, m, p) = (self.a.nrows(), self.b.ncols(), self.d.nrows());
            let (u, _, tau) = svd_rank(&self.d, tol)?;
            if tau == p {
                return Ok(self);
            }
            let (uc, ud) = (u.transpose() * &self.c, u.transpose() * &self.d);
            let c2 = sub(&uc, tau, 0, p - tau, n);
            let (_, v2, rho) = svd_rank(&c2, tol)?;
            // W = [null space of C₂, row space of C₂]: C₂W = [0 R].
            let w = hstack(&[&sub(&v2, 0, rho, n, n - rho), &sub(&v2, 0, 0, n, rho)]);
            let (aw, bw, c1w) = (w.transpose() * &self.a * &w, w.transpose() * &self.b, sub(&uc, 0, 0, tau, n) * &w);
            let n1 = n - rho;
            self = Quad {
                a: sub(&aw, 0, 0, n1, n1),
                b: sub(&bw, 0, 0, n1, m),
                c: vstack(&[&sub(&aw, n1, 0, rho, n1), &sub(&c1w, 0, 0, tau, n1)]),
                d: vstack(&[&sub(&bw, n1, 0, rho, m), &sub(&ud, 0, 0, tau, m)]),
            };
        }
    }

    /// For `D` square invertible: with `[C D]W = [0 D̂]` (`W` orthogonal from the SVD),
    /// `[A − λI, B; C, D]W` is block triangular, so the zeros are the eigenvalues of the
    /// `n × n` pencil `[A B]W₁ − λ[I 0]W₁`, `W₁` the first `n` columns of `W`. That
    /// pencil is regular with `det` of degree `n`; eigenvalues beyond `‖·‖/(100ε)` are
    /// treated as infinite.
    fn regular_pencil_zeros(&self, tol: f64) -> Result<Vec<c64>> {
        let (n, r) = (self.a.nrows(), self.d.nrows());
        if self.d.ncols() != r {
            return Err(Error::numerical(
                "zeros",
                format!("the reduced system is {r}×{} instead of square", self.d.ncols()),
            ));
        }
        if n == 0 {
            return Ok(Vec::new());
        }
        let cd = hstack(&[&self.c, &self.d]);
        let (_, v, rank) = svd_rank(&cd, tol)?;
        if rank != r {
            return Err(Error::numerical("zeros", format!("the reduced D has rank {rank} instead of {r}")));
        }
        let w1 = sub(&v, 0, r, n + r, n);
        let alpha = hstack(&[&self.a, &self.b]) * &w1;
        let beta = hstack(&[&eye(n), &zeros(n, r)]) * &w1;
        let scale = norm_fro(&alpha).max(f64::MIN_POSITIVE);
        let eigen = generalised_eigenvalues(&alpha, &beta)?;
        Ok(eigen.iter().filter_map(|e| e.finite(100.0 * f64::EPSILON / scale)).collect())
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::linalg::{from_row_slice, inverse};

    /// Controllable canonical form of `num/den` (highest power first, `den` monic,
    /// `deg num ≤ deg den`), built here so these tests do not depend on `tf`.
    pub(crate) fn companion(num: &[f64], den: &[f64], domain: TimeDomain) -> StateSpace {
        let n = den.len() - 1;
        let mut b_full = vec![0.0; n + 1 - num.len()];
        b_full.extend_from_slice(num);
        let d0 = b_full[0];
        let a = Mat::from_fn(n, n, |i, j| {
            if i == 0 {
                -den[j + 1]
            } else if i == j + 1 {
                1.0
            } else {
                0.0
            }
        });
        let b = Mat::from_fn(n, 1, |i, _| if i == 0 { 1.0 } else { 0.0 });
        let c = Mat::from_fn(1, n, |_, j| b_full[j + 1] - d0 * den[j + 1]);
        StateSpace::new(a, b, c, from_row_slice(1, 1, &[d0]), domain).unwrap()
    }

    /// Coefficients of `∏(x − rᵢ)` for real roots, highest power first.
    pub(crate) fn poly(roots: &[f64]) -> Vec<f64> {
        roots.iter().fold(vec![1.0], |acc, r| {
            let mut next = acc.clone();
            next.push(0.0);
            for (k, c) in acc.iter().enumerate() {
                next[k + 1] -= r * c;
            }
            next
        })
    }

    fn ss(a: &[f64], b: &[f64], c: &[f64], d: &[f64], n: usize, m: usize, p: usize) -> StateSpace {
        StateSpace::new(
            from_row_slice(n, n, a),
            from_row_slice(n, m, b),
            from_row_slice(p, n, c),
            from_row_slice(p, m, d),
            TimeDomain::Continuous,
        )
        .unwrap()
    }

    fn sorted_re(mut z: Vec<c64>) -> Vec<c64> {
        z.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        z
    }

    fn assert_close_set(found: Vec<c64>, expected: &[c64], tol: f64) {
        let found = sorted_re(found);
        let expected = sorted_re(expected.to_vec());
        assert_eq!(found.len(), expected.len(), "found {found:?}, expected {expected:?}");
        for (f, e) in found.iter().zip(&expected) {
            assert!((f - e).norm() <= tol * (1.0 + e.norm()), "found {found:?}, expected {expected:?}");
        }
    }

    fn real(values: &[f64]) -> Vec<c64> {
        values.iter().map(|&v| c64::new(v, 0.0)).collect()
    }

    /// The Rosenbrock matrix at λ, complex.
    fn rosenbrock(sys: &StateSpace, l: c64) -> Mat<c64> {
        let s = hstack(&[&vstack(&[&sys.a, &sys.c]), &vstack(&[&sys.b, &sys.d])]);
        let n = sys.order();
        Mat::from_fn(s.nrows(), s.ncols(), |i, j| {
            c64::new(s[(i, j)], 0.0) - if i == j && i < n { l } else { c64::new(0.0, 0.0) }
        })
    }

    fn complex_sv(m: &Mat<c64>) -> Vec<f64> {
        m.singular_values().unwrap()
    }

    /// Independent check of every zero: the pencil's rank at the zero is below its
    /// normal rank (the rank at two arbitrary points).
    fn assert_rank_drops(sys: &StateSpace, zeros: &[c64]) {
        let rank_at = |l: c64| {
            let s = complex_sv(&rosenbrock(sys, l));
            s.iter().filter(|&&x| x > 1e-9 * s[0]).count()
        };
        let normal = rank_at(c64::new(0.3719, 1.1377)).max(rank_at(c64::new(-2.713, -0.4127)));
        for &z in zeros {
            assert!(rank_at(z) < normal, "rank does not drop at the zero {z}");
        }
    }

    #[test]
    fn stability_in_both_domains() {
        let disc = |diag: &[f64]| {
            let n = diag.len();
            StateSpace::new(
                Mat::from_fn(n, n, |i, j| if i == j { diag[i] } else { 0.0 }),
                zeros(n, 1),
                zeros(1, n),
                zeros(1, 1),
                TimeDomain::Discrete { ts: 0.1 },
            )
            .unwrap()
        };
        assert!(disc(&[0.5, -0.9]).is_stable().unwrap());
        assert!(!disc(&[0.5, 1.0]).is_stable().unwrap());
        assert!(!disc(&[-1.0 + 1e-15]).is_stable().unwrap(), "within the margin of the unit circle");
        let err = disc(&[0.5, 1.2]).ensure_stable("its norm is infinite").unwrap_err().to_string();
        assert!(err.contains("1.2") && err.contains("its norm is infinite"), "{err}");
        let cont = ss(&[-1.0, 5.0, -5.0, -1.0], &[0.0; 2], &[0.0; 2], &[0.0], 2, 1, 1);
        assert!(cont.is_stable().unwrap());
        // A double integrator (Jordan block at 0): rounding must not make it stable.
        let jordan = ss(&[0.0, 1.0, 0.0, 0.0], &[0.0; 2], &[0.0; 2], &[0.0], 2, 1, 1);
        assert!(!jordan.is_stable().unwrap());
        assert!(StateSpace::gain(eye(2), TimeDomain::Continuous).is_stable().unwrap());
    }

    #[test]
    fn poles_are_the_eigenvalues() {
        let sys = companion(&[1.0], &poly(&[-1.0, -4.0, -5.0]), TimeDomain::Continuous);
        assert_close_set(sys.poles().unwrap(), &real(&[-1.0, -4.0, -5.0]), 1e-12);
    }

    #[test]
    fn siso_zeros_are_the_numerator_roots() {
        // (s + 2)(s − 3) / ((s + 1)(s + 4)(s + 5)): strictly proper.
        let strict = companion(&poly(&[-2.0, 3.0]), &poly(&[-1.0, -4.0, -5.0]), TimeDomain::Continuous);
        let z = strict.zeros().unwrap();
        assert_close_set(z.clone(), &real(&[-2.0, 3.0]), 1e-10);
        assert_rank_drops(&strict, &z);
        // Biproper, D = 2: 2(s + 2)(s − 3)/((s + 1)(s + 4)).
        let num: Vec<f64> = poly(&[-2.0, 3.0]).iter().map(|c| 2.0 * c).collect();
        let biproper = companion(&num, &poly(&[-1.0, -4.0]), TimeDomain::Continuous);
        assert_close_set(biproper.zeros().unwrap(), &real(&[-2.0, 3.0]), 1e-10);
        // Complex zeros: (z² − z + 0.5)/(z³ − 0.2z), zeros 0.5 ± 0.5j.
        let disc = companion(&[1.0, -1.0, 0.5], &[1.0, 0.0, -0.2, 0.0], TimeDomain::Discrete { ts: 1.0 });
        assert_close_set(disc.zeros().unwrap(), &[c64::new(0.5, 0.5), c64::new(0.5, -0.5)], 1e-10);
    }

    #[test]
    fn zeros_survive_tiny_input_and_output_matrices() {
        // G scaled by 1e-30 through B and C (below the unscaled rank tolerance): the zeros
        // −2 and 3 stay.
        let sys = companion(&poly(&[-2.0, 3.0]), &poly(&[-1.0, -4.0, -5.0]), TimeDomain::Continuous);
        let tiny = StateSpace::new(
            sys.a.clone(),
            Scale(1e-15) * &sys.b,
            Scale(1e-15) * &sys.c,
            zeros(1, 1),
            TimeDomain::Continuous,
        )
        .unwrap();
        assert_close_set(tiny.zeros().unwrap(), &real(&[-2.0, 3.0]), 1e-10);
    }

    #[test]
    fn square_mimo_transmission_zero() {
        // G = [1/(s+1), 2/(s+3); 1/(s+1), 1/(s+1)], det G = (1 − s)/((s+1)²(s+3)); minimal
        // realisation of order 3, one transmission zero at s = 1 (no entry has it).
        let sys = ss(
            &[-1.0, 0.0, 0.0, 0.0, -3.0, 0.0, 0.0, 0.0, -1.0],
            &[1.0, 0.0, 0.0, 1.0, 0.0, 1.0],
            &[1.0, 2.0, 0.0, 1.0, 0.0, 1.0],
            &[0.0; 4],
            3,
            2,
            2,
        );
        let z = sys.zeros().unwrap();
        assert_close_set(z.clone(), &real(&[1.0]), 1e-10);
        assert_rank_drops(&sys, &z);
    }

    #[test]
    fn invertible_d_zeros_are_eigenvalues_of_the_inverse_system() {
        let sys = ss(
            &[-1.0, 2.0, 0.0, 0.5, 0.3, -2.0, 1.0, 0.0, 0.0, 1.0, -0.5, 2.0, 1.0, 0.0, -1.0, -3.0],
            &[1.0, 0.0, 0.0, 1.0, 1.0, 1.0, 0.0, -2.0],
            &[1.0, 0.0, 2.0, 0.0, 0.0, 1.0, 0.0, 3.0],
            &[2.0, 1.0, 0.5, 1.0],
            4,
            2,
            2,
        );
        let inverse_a = &sys.a - &sys.b * inverse(&sys.d, "D").unwrap() * &sys.c;
        let expected = eigenvalues(&inverse_a).unwrap();
        let z = sys.zeros().unwrap();
        assert_close_set(z.clone(), &expected, 1e-9);
        assert_rank_drops(&sys, &z);
    }

    #[test]
    fn non_square_zeros() {
        // Tall: [(s+2)/((s+1)(s+3)); (s+2)/((s+1)(s+4))], common zero −2; partial fractions
        // 0.5/(s+1) + 0.5/(s+3) and (1/3)/(s+1) + (2/3)/(s+4).
        let tall = ss(
            &[-1.0, 0.0, 0.0, 0.0, -3.0, 0.0, 0.0, 0.0, -4.0],
            &[1.0, 1.0, 1.0],
            &[0.5, 0.5, 0.0, 1.0 / 3.0, 0.0, 2.0 / 3.0],
            &[0.0, 0.0],
            3,
            1,
            2,
        );
        let z = tall.zeros().unwrap();
        assert_close_set(z.clone(), &real(&[-2.0]), 1e-10);
        assert_rank_drops(&tall, &z);
        // The wide transpose has the same zeros.
        let wide = StateSpace::new(
            transpose(&tall.a),
            transpose(&tall.c),
            transpose(&tall.b),
            transpose(&tall.d),
            TimeDomain::Continuous,
        )
        .unwrap();
        assert_close_set(wide.zeros().unwrap(), &real(&[-2.0]), 1e-10);
        // Rows without a common zero: [(s+2)/((s+1)(s+3)); 1/(s+1)] has none.
        let none = ss(&[-1.0, 0.0, 0.0, -3.0], &[1.0, 1.0], &[0.5, 0.5, 1.0, 0.0], &[0.0, 0.0], 2, 1, 2);
        assert!(none.zeros().unwrap().is_empty());
    }

    #[test]
    fn systems_without_finite_zeros() {
        let all_pole = companion(&[3.0], &poly(&[-1.0, -2.0]), TimeDomain::Continuous);
        assert!(all_pole.zeros().unwrap().is_empty());
        assert!(
            StateSpace::gain(from_row_slice(2, 3, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]), TimeDomain::Continuous)
                .zeros()
                .unwrap()
                .is_empty()
        );
        // Square but rank one, G = [1 1; 1 1]/(s+1): the plain Rosenbrock pencil is singular
        // (QZ would return arbitrary numbers); there are no zeros.
        let singular = ss(&[-1.0], &[1.0, 1.0], &[1.0, 1.0], &[0.0; 4], 1, 2, 2);
        assert!(singular.zeros().unwrap().is_empty());
    }

    #[test]
    fn rank_deficient_square_system_keeps_its_zero() {
        // G = g(s)·[1 1; 1 1], g = (s+2)/((s+1)(s+3)): normal rank 1, zero at −2.
        let g = companion(&poly(&[-2.0]), &poly(&[-1.0, -3.0]), TimeDomain::Continuous);
        let ones = from_row_slice(1, 2, &[1.0, 1.0]);
        let sys =
            StateSpace::new(g.a.clone(), &g.b * &ones, transpose(&ones) * &g.c, zeros(2, 2), TimeDomain::Continuous)
                .unwrap();
        let z = sys.zeros().unwrap();
        assert_close_set(z.clone(), &real(&[-2.0]), 1e-10);
        assert_rank_drops(&sys, &z);
    }

    #[test]
    fn zeros_of_generic_systems_by_shape() {
        // Generic systems: square with D invertible have n zeros (eig(A − BD⁻¹C)); square
        // strictly proper with CB invertible have n − m; tall or wide ones have none. Every
        // zero found must make the Rosenbrock matrix lose rank.
        let mut rng = crate::random::SplitMix64::new(7);
        for n in 1..=5 {
            for (m, p, with_d) in
                [(1, 1, true), (2, 2, true), (2, 2, false), (1, 1, false), (1, 2, false), (3, 2, true), (2, 3, false)]
            {
                let d = if with_d { rng.matrix(p, m) } else { zeros(p, m) };
                let sys = StateSpace::new(
                    rng.matrix(n, n),
                    rng.matrix(n, m),
                    rng.matrix(p, n),
                    d,
                    TimeDomain::Discrete { ts: 1.0 },
                )
                .unwrap();
                let z = sys.zeros().unwrap();
                let expected = match (m == p, with_d) {
                    (false, _) => 0,
                    (true, true) => n,
                    (true, false) => n.saturating_sub(m),
                };
                assert_eq!(z.len(), expected, "n = {n}, {p}×{m}, D: {with_d}: {z:?}");
                assert_rank_drops(&sys, &z);
                if m == p && with_d {
                    let inverse_a = &sys.a - &sys.b * inverse(&sys.d, "D").unwrap() * &sys.c;
                    assert_close_set(z, &eigenvalues(&inverse_a).unwrap(), 1e-8);
                }
            }
        }
    }

    #[test]
    fn frequency_response_matches_closed_forms() {
        let a = 0.6;
        let ts = 0.01;
        let disc = companion(&[1.0], &[1.0, -a], TimeDomain::Discrete { ts });
        let cont = companion(&[1.0], &[1.0, 2.0], TimeDomain::Continuous);
        let omega = [0.0, 1.0, 37.0, std::f64::consts::PI / ts];
        for (w, g) in omega.iter().zip(disc.frequency_response(&omega).unwrap()) {
            let z = c64::new(0.0, w * ts).exp();
            assert!((g[(0, 0)] - (z - a).inv()).norm() < 1e-14);
        }
        for (w, g) in omega.iter().zip(cont.frequency_response(&omega).unwrap()) {
            assert!((g[(0, 0)] - c64::new(2.0, *w).inv()).norm() < 1e-14);
        }
    }

    #[test]
    fn hessenberg_evaluation_matches_a_dense_complex_solve() {
        // Wide (evaluated through its dual) and tall (directly).
        for (p, m) in [(2, 3), (3, 2)] {
            let mut rng = crate::random::SplitMix64::new(11);
            let sys = StateSpace::new(
                rng.matrix(7, 7),
                rng.matrix(7, m),
                rng.matrix(p, 7),
                rng.matrix(p, m),
                TimeDomain::Discrete { ts: 0.2 },
            )
            .unwrap();
            assert_eq!(FrequencyEvaluator::new(&sys).dual, p < m);
            let q = hessenberg_basis(&sys.a);
            assert!(norm_fro(&(q.transpose() * &q - eye(7))) < 1e-14);
            let h = q.transpose() * &sys.a * &q;
            assert!((0..7).all(|j| (j + 2..7).all(|i| h[(i, j)].abs() < 1e-14)), "not Hessenberg");
            let omega = [0.0, 1.3, 9.0, 15.7];
            for (w, g) in omega.iter().zip(sys.frequency_response(&omega).unwrap()) {
                let x = sys.frequency_point(*w);
                let eye_x = |i: usize, j: usize| if i == j { x } else { c64::new(0.0, 0.0) };
                let shifted = Mat::from_fn(7, 7, |i, j| eye_x(i, j) - c64::new(sys.a[(i, j)], 0.0));
                let b = Mat::from_fn(7, m, |i, j| c64::new(sys.b[(i, j)], 0.0));
                let c = Mat::from_fn(p, 7, |i, j| c64::new(sys.c[(i, j)], 0.0));
                let d = Mat::from_fn(p, m, |i, j| c64::new(sys.d[(i, j)], 0.0));
                let dense = c * faer::linalg::solvers::Solve::solve(&shifted.partial_piv_lu(), &b) + d;
                assert_eq!((g.nrows(), g.ncols()), (p, m));
                let diff = Mat::from_fn(p, m, |i, j| (g[(i, j)] - dense[(i, j)]).norm());
                assert!(diff.norm_max() < 1e-12 * (1.0 + dense.norm_max()), "{p}×{m}, ω = {w}");
            }
        }
    }

    #[test]
    fn mimo_frequency_response_per_channel() {
        // [1/(s+1), 2/(s+3); 1/(s+1), 1/(s+1)] from the transmission-zero example.
        let sys = ss(
            &[-1.0, 0.0, 0.0, 0.0, -3.0, 0.0, 0.0, 0.0, -1.0],
            &[1.0, 0.0, 0.0, 1.0, 0.0, 1.0],
            &[1.0, 2.0, 0.0, 1.0, 0.0, 1.0],
            &[0.0; 4],
            3,
            2,
            2,
        );
        let g = sys.evaluate(c64::new(0.0, 2.5)).unwrap();
        let s = c64::new(0.0, 2.5);
        let one = c64::new(1.0, 0.0);
        let expected = [[one / (s + 1.0), 2.0 / (s + 3.0)], [one / (s + 1.0), one / (s + 1.0)]];
        for i in 0..2 {
            for j in 0..2 {
                assert!((g[(i, j)] - expected[i][j]).norm() < 1e-14);
            }
        }
    }

    #[test]
    fn frequency_response_at_a_pole_is_an_error() {
        let integrator = companion(&[1.0], &[1.0, 0.0], TimeDomain::Continuous);
        let err = integrator.frequency_response(&[1.0, 0.0]).unwrap_err().to_string();
        assert!(err.contains("pole"), "{err}");
        let err = integrator.frequency_response(&[f64::NAN]).unwrap_err().to_string();
        assert!(err.contains("frequency 1"), "{err}");
    }

    #[test]
    fn bode_phase_is_unwrapped() {
        // 1/(s+1)³: phase −3·atan(ω) runs continuously from 0 to below −180°.
        let sys = companion(&[1.0], &poly(&[-1.0, -1.0, -1.0]), TimeDomain::Continuous);
        let omega = log_frequency_grid(0.01, 100.0, 200).unwrap();
        let bode = sys.bode(&omega).unwrap();
        let ch = &bode.channels[0];
        for (k, w) in omega.iter().enumerate() {
            assert!((ch.phase_deg[k] + 3.0 * w.atan().to_degrees()).abs() < 1e-9, "ω = {w}: {}", ch.phase_deg[k]);
            assert!((ch.magnitude[k] - (1.0 + w * w).powf(-1.5)).abs() < 1e-12);
        }
        assert!((ch.magnitude_db()[0] - 20.0 * ch.magnitude[0].log10()).abs() < 1e-15);
    }

    #[test]
    fn grids_are_logarithmic_and_stop_at_nyquist() {
        let g = log_frequency_grid(0.1, 1000.0, 5).unwrap();
        for (x, e) in g.iter().zip([0.1, 1.0, 10.0, 100.0, 1000.0]) {
            assert!((x / e - 1.0).abs() < 1e-12);
        }
        assert!(log_frequency_grid(0.0, 1.0, 5).is_err() && log_frequency_grid(1.0, 2.0, 1).is_err());
        let ts = 0.001;
        let disc = companion(&[1.0], &[1.0, -0.99], TimeDomain::Discrete { ts });
        let grid = disc.frequency_grid(100).unwrap();
        assert_eq!(*grid.last().unwrap(), std::f64::consts::PI / ts);
        // The pole's natural frequency −ln(0.99)/Ts ≈ 10 rad/s lies well inside.
        assert!(grid[0] < 1.1 && grid[0] > 0.9);
        let cont = companion(&[1.0], &poly(&[-2.0, -50.0]), TimeDomain::Continuous);
        let grid = cont.frequency_grid(10).unwrap();
        assert!((grid[0] - 0.2).abs() < 1e-12 && (grid[9] - 500.0).abs() < 1e-9);
    }

    #[test]
    fn dc_gain_in_both_domains() {
        // 3(s + 2)/((s + 1)(s + 4)) → 1.5; discrete 0.5/(z − 0.75) → 2.
        let cont = companion(&[3.0, 6.0], &poly(&[-1.0, -4.0]), TimeDomain::Continuous);
        assert!((cont.dc_gain().unwrap()[(0, 0)] - 1.5).abs() < 1e-14);
        let disc = companion(&[0.5], &[1.0, -0.75], TimeDomain::Discrete { ts: 0.1 });
        assert!((disc.dc_gain().unwrap()[(0, 0)] - 2.0).abs() < 1e-14);
        let integrator = companion(&[1.0], &[1.0, -1.0], TimeDomain::Discrete { ts: 0.1 });
        assert!(integrator.dc_gain().unwrap_err().to_string().contains("integrator"));
    }

    #[test]
    fn relative_degree_counts_vanishing_markov_parameters() {
        let den = poly(&[-1.0, -2.0, -3.0]);
        assert_eq!(companion(&[1.0], &den, TimeDomain::Continuous).relative_degree(1e-12), Some(3));
        assert_eq!(companion(&[1.0, 1.0], &den, TimeDomain::Continuous).relative_degree(1e-12), Some(2));
        assert_eq!(companion(&[1.0, 0.0, 0.0, 1.0], &den, TimeDomain::Continuous).relative_degree(1e-12), Some(0));
        assert_eq!(companion(&[0.0], &den, TimeDomain::Continuous).relative_degree(1e-12), None);
        assert!(companion(&[1.0], &den, TimeDomain::Continuous).is_strictly_proper());
    }
}
