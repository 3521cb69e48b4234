//! The augmented generalised plant P of the preview problem (docs/formulation.md, thesis Fig. 1.5,
//! eq. 3.1): G, the delay line Φ = z^-N·I and the outer weight Wr in one system, for the
//! brute-force generalised regulator.
//!
//! The delay line and Wr are first combined into the *delayed reference* system
//! η_r ↦ (r(k−N), r(k)) with state x_d, realisation `(Ad, Bd, [Cd1; Cd2], [Dd1; Dr])`.
//! For N ≥ 1, x_d = [x_p; x_r] and Dd1 = 0; for N = 0 there is no shift register,
//! x_d = x_r, and r(k−N) = r(k) = Cr·x_r + Dr·η_r reaches G directly (Dd1 = Dr). P is
//! then assembled once from that realisation:
//!
//! ```text
//! A  = [Ag, B1gr·Cd1; 0, Ad]          B1 = [B1gr·Dd1, B1gw; Bd, 0]     B2 = [B2g; 0]
//! C1 = [C1g, D11gr·Cd1]               D11 = [D11gr·Dd1, D11gw]         D12
//! C2 = [C2g, D21gr·Cd1; 0, Cd2]       D21 = [D21gr·Dd1, D21gw; Dr, 0]  D22 = [D22g; 0]
//! ```
//!
//! which is the augmented plant of docs/formulation.md for N ≥ 1 (Dd1 = 0) and its N = 0 limit.

use super::PreviewProblem;
use crate::error::{Error, Result};
use crate::linalg::{Matrix, block, zeros};
use crate::lti::{StateSpace, TimeDomain};
use crate::regulator::GeneralisedPlant;

/// Largest augmented order the brute-force route accepts. The dense regulator works on
/// n×n matrices (and 2n×2n pencils) with O(n³) work per iteration: at n = 1200 that is
/// ~50 MB per pencil and minutes per Riccati equation, beyond which brute force is
/// pointless next to the efficient method (thesis §1.3).
pub const MAX_BRUTE_FORCE_ORDER: usize = 1200;

/// Sizes of the augmented plant's signals and state partitions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AugmentedDims {
    /// Plant order ng.
    pub ng: usize,
    /// Shift-register order N·lr (0 for N = 0).
    pub np: usize,
    /// Wr order nr.
    pub nr: usize,
    /// η_r (= lr).
    pub eta_r: usize,
    /// w (lw).
    pub w: usize,
    /// u (m).
    pub u: usize,
    /// z (p).
    pub z: usize,
    /// y (q), the plant measurement; the controller's measurement is `[y; r(k)]`.
    pub y: usize,
}

impl AugmentedDims {
    /// The order ng + N·lr + nr.
    pub fn order(&self) -> usize {
        self.ng + self.np + self.nr
    }
    /// Exogenous inputs `[η_r; w]`.
    pub fn exogenous(&self) -> usize {
        self.eta_r + self.w
    }
    /// Measurements `[y; r(k)]`.
    pub fn measurements(&self) -> usize {
        self.y + self.eta_r
    }
}

/// The generalised plant P with state `[x_g; x_p; x_r]`, exogenous input `[η_r; w]`,
/// control u, regulated output z and measurement `[y; r(k)]` (docs/formulation.md):
///
/// ```text
/// x(k+1) = A x + B1 [η_r; w] + B2 u
/// z      = C1 x + D11 [η_r; w] + D12 u
/// [y; r] = C2 x + D21 [η_r; w] + D22 u
/// ```
#[derive(Debug, Clone)]
pub struct AugmentedPlant {
    pub a: Matrix,
    pub b1: Matrix,
    pub b2: Matrix,
    pub c1: Matrix,
    pub c2: Matrix,
    pub d11: Matrix,
    pub d12: Matrix,
    pub d21: Matrix,
    pub d22: Matrix,
    pub domain: TimeDomain,
    pub dims: AugmentedDims,
}

impl AugmentedPlant {
    /// P as the regulator's [`GeneralisedPlant`] with exogenous input `[η_r; w]`,
    /// control u, regulated output z and measurement `[y; r(k)]`, ready for the
    /// brute-force syntheses of [`crate::regulator`].
    pub fn generalised_plant(&self) -> Result<GeneralisedPlant> {
        GeneralisedPlant::from_blocks(
            self.a.clone(),
            self.b1.clone(),
            self.b2.clone(),
            self.c1.clone(),
            self.c2.clone(),
            self.d11.clone(),
            self.d12.clone(),
            self.d21.clone(),
            self.d22.clone(),
            self.domain,
        )
    }

    /// P as one state space with inputs `[η_r; w; u]` and outputs `[z; y; r(k)]`.
    pub fn state_space(&self) -> StateSpace {
        StateSpace {
            a: self.a.clone(),
            b: block(&[&[&self.b1, &self.b2]]),
            c: block(&[&[&self.c1], &[&self.c2]]),
            d: block(&[&[&self.d11, &self.d12], &[&self.d21, &self.d22]]),
            domain: self.domain,
        }
    }
}

/// The delayed reference η_r ↦ (r(k−N), r(k)) = z^-N·Wr and Wr, sharing the state x_d.
struct DelayedReference {
    ad: Matrix,
    bd: Matrix,
    /// r(k−N) = Cd1·x_d + Dd1·η_r.
    cd1: Matrix,
    dd1: Matrix,
    /// r(k) = Cd2·x_d + Dr·η_r.
    cd2: Matrix,
    dr: Matrix,
}

impl DelayedReference {
    /// The shift register x_p = [r(k−N); …; r(k−1)] fed by r(k) = Wr·η_r (docs/formulation.md).
    fn new(wr: &StateSpace, n: usize) -> Self {
        let lr = wr.outputs();
        let nr = wr.order();
        if n == 0 {
            return DelayedReference {
                ad: wr.a.clone(),
                bd: wr.b.clone(),
                cd1: wr.c.clone(),
                dd1: wr.d.clone(),
                cd2: wr.c.clone(),
                dr: wr.d.clone(),
            };
        }
        let np = n * lr;
        let (ap, bp, cp) = shift_register(n, lr);
        DelayedReference {
            ad: block(&[&[&ap, &(&bp * &wr.c)], &[&zeros(nr, np), &wr.a]]),
            bd: block(&[&[&(&bp * &wr.d)], &[&wr.b]]),
            cd1: block(&[&[&cp, &zeros(lr, nr)]]),
            dd1: zeros(lr, lr),
            cd2: block(&[&[&zeros(lr, np), &wr.c]]),
            dr: wr.d.clone(),
        }
    }

    fn order(&self) -> usize {
        self.ad.nrows()
    }
}

/// The N-step delay line of width `lr` as `(Ap, Bp, Cp)`: identity blocks on the first
/// block super-diagonal of Ap, r(k) entering the bottom block, r(k−N) leaving the top
/// (docs/formulation.md). Requires `n ≥ 1`.
pub(crate) fn shift_register(n: usize, lr: usize) -> (Matrix, Matrix, Matrix) {
    let np = n * lr;
    let ap = Matrix::from_fn(np, np, |i, j| if j == i + lr { 1.0 } else { 0.0 });
    let bp = Matrix::from_fn(np, lr, |i, j| if i == np - lr + j { 1.0 } else { 0.0 });
    let cp = Matrix::from_fn(lr, np, |i, j| if i == j { 1.0 } else { 0.0 });
    (ap, bp, cp)
}

impl PreviewProblem {
    /// The order ng + N·lr + nr of the augmented plant.
    pub fn augmented_order(&self) -> usize {
        self.g.order() + self.preview * self.channels.r + self.wr.order()
    }

    /// The augmented generalised plant P of docs/formulation.md (N = 0 included). Refuses orders
    /// above [`MAX_BRUTE_FORCE_ORDER`] with [`Error::TooLarge`], and η_r in a unit other
    /// than the design's ([`PreviewProblem::require_unit_eta`]).
    pub fn augmented(&self) -> Result<AugmentedPlant> {
        self.require_unit_eta("the brute-force synthesis")?;
        let order = self.augmented_order();
        if order > MAX_BRUTE_FORCE_ORDER {
            return Err(Error::TooLarge {
                what: format!("the brute-force augmented plant for preview N = {}", self.preview),
                detail: format!(
                    "its order ng + N·lr + nr = {order} exceeds the brute-force limit {MAX_BRUTE_FORCE_ORDER} (dense matrices, O(n³) per iteration)"
                ),
                fix: "use \"method\": \"efficient\", or reduce N".to_string(),
            });
        }
        let p = self.partitions();
        let d = DelayedReference::new(&self.wr, self.preview);
        let (ng, nd) = (self.g.order(), d.order());
        let ch = self.channels;
        let (lr, lw, m, q) = (ch.r, ch.w, ch.u, ch.y);
        let a = block(&[&[&p.ag, &(&p.b1gr * &d.cd1)], &[&zeros(nd, ng), &d.ad]]);
        let b1 = block(&[&[&(&p.b1gr * &d.dd1), &p.b1gw], &[&d.bd, &zeros(nd, lw)]]);
        let b2 = block(&[&[&p.b2g], &[&zeros(nd, m)]]);
        let c1 = block(&[&[&p.c1g, &(&p.d11gr * &d.cd1)]]);
        let d11 = block(&[&[&(&p.d11gr * &d.dd1), &p.d11gw]]);
        let c2 = block(&[&[&p.c2g, &(&p.d21gr * &d.cd1)], &[&zeros(lr, ng), &d.cd2]]);
        let d21 = block(&[&[&(&p.d21gr * &d.dd1), &p.d21gw], &[&d.dr, &zeros(lr, lw)]]);
        let d22 = block(&[&[&p.d22g], &[&zeros(lr, m)]]);
        let dims =
            AugmentedDims { ng, np: self.preview * lr, nr: self.wr.order(), eta_r: lr, w: lw, u: m, z: ch.z, y: q };
        debug_assert_eq!(dims.order(), a.nrows());
        Ok(AugmentedPlant { a, b1, b2, c1, c2, d11, d12: p.d12, d21, d22, domain: self.g.domain, dims })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::{c64, from_row_slice, max_abs};
    use crate::preview::{Channels, Weights};
    use faer::Mat;
    use faer::linalg::solvers::Solve;

    const TS: TimeDomain = TimeDomain::Discrete { ts: 0.01 };

    fn complex(m: &Matrix) -> Mat<c64> {
        Mat::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0))
    }

    /// C(zI − A)⁻¹B + D at the complex point `z`, by a dense complex solve.
    fn response(s: &StateSpace, z: c64) -> Mat<c64> {
        let n = s.order();
        let pencil = Mat::from_fn(n, n, |i, j| if i == j { z } else { c64::new(0.0, 0.0) }) - complex(&s.a);
        let x = pencil.partial_piv_lu().solve(complex(&s.b));
        complex(&s.c) * x + complex(&s.d)
    }

    fn rows(m: &Mat<c64>, r0: usize, nr: usize, c0: usize, nc: usize) -> Mat<c64> {
        m.as_ref().submatrix(r0, c0, nr, nc).to_owned()
    }

    fn max_diff(a: &Mat<c64>, b: &Mat<c64>) -> f64 {
        assert_eq!((a.nrows(), a.ncols()), (b.nrows(), b.ncols()));
        (0..a.nrows())
            .flat_map(|i| (0..a.ncols()).map(move |j| (i, j)))
            .map(|(i, j)| (a[(i, j)] - b[(i, j)]).norm())
            .fold(0.0, f64::max)
    }

    fn ss(n: usize, m: usize, p: usize, data: &[f64]) -> StateSpace {
        let (a, rest) = data.split_at(n * n);
        let (b, rest) = rest.split_at(n * m);
        let (c, d) = rest.split_at(p * n);
        StateSpace::new(
            from_row_slice(n, n, a),
            from_row_slice(n, m, b),
            from_row_slice(p, n, c),
            from_row_slice(p, m, d),
            TS,
        )
        .unwrap()
    }

    /// An unstable 2-state plant with lr = 2, lw = 1, m = 1, p = 2, q = 1, every
    /// partition non-zero.
    fn plant() -> (StateSpace, Channels) {
        #[rustfmt::skip]
        let g = ss(2, 4, 3, &[
            // A
            1.1, 0.3,
            -0.2, 0.7,
            // B: [r1, r2, w, u]
            0.5, -0.4, 1.0, 0.2,
            0.3, 1.0, 0.1, 0.6,
            // C: [z1; z2; y]
            -0.5, 0.4,
            1.0, -1.0,
            0.3, 0.2,
            // D
            0.1, 0.2, -0.3, 0.5,
            0.05, 0.1, 0.0, 1.0,
            0.7, 0.2, 0.1, 0.9,
        ]);
        (g, Channels { r: 2, w: 1, u: 1, z: 2, y: 1 })
    }

    /// A stable, minimum-phase 2×2 Wr of order 2.
    fn wr() -> StateSpace {
        #[rustfmt::skip]
        let w = ss(2, 2, 2, &[
            0.5, 0.1, 0.0, -0.3,
            1.0, 0.0, 0.2, 1.0,
            0.3, 0.0, 0.1, 0.2,
            1.0, 0.1, 0.0, 2.0,
        ]);
        w
    }

    fn points() -> Vec<c64> {
        [(0.3, 0.4), (1.0, 0.0), (0.0, 1.0), (-0.6, 0.8), (1.7, -0.9)]
            .iter()
            .map(|&(re, im)| c64::new(re, im))
            .collect()
    }

    /// Every block of P equals its hand composition of G, z^-N and Wr.
    fn check_composition(problem: &PreviewProblem) {
        let p = problem.augmented().unwrap();
        assert_eq!(p.dims.order(), problem.augmented_order());
        let ps = p.state_space();
        let ch = problem.channels;
        let (lr, lw, m, pz, q) = (ch.r, ch.w, ch.u, ch.z, ch.y);
        let n = problem.preview as i32;
        for z in points() {
            let tp = response(&ps, z);
            let tg = response(&problem.g, z);
            let twr = response(&problem.wr, z);
            let delay = c64::new(1.0, 0.0) / z.powi(n);
            let delayed_wr = &twr * faer::Scale(delay);
            // columns: P [η_r, w, u], G [r, w, u]; rows: P [z, y, r(k)], G [z, y].
            let expect_zy_eta = rows(&tg, 0, pz + q, 0, lr) * &delayed_wr;
            let scale = 1.0 + tg.norm_max() * twr.norm_max();
            let tol = 1e-12 * scale * (1.0 + delay.norm());
            assert!(max_diff(&rows(&tp, 0, pz + q, 0, lr), &expect_zy_eta) < tol, "η_r → [z; y] at {z}");
            assert!(
                max_diff(&rows(&tp, 0, pz + q, lr, lw + m), &rows(&tg, 0, pz + q, lr, lw + m)) < tol,
                "[w, u] → [z; y] at {z}"
            );
            assert!(max_diff(&rows(&tp, pz + q, lr, 0, lr), &twr) < tol, "η_r → r(k) at {z}");
            let zero = Mat::<c64>::zeros(lr, lw + m);
            assert!(max_diff(&rows(&tp, pz + q, lr, lr, lw + m), &zero) < tol, "[w, u] → r(k) at {z}");
        }
    }

    #[test]
    fn augmented_plant_composes_g_delay_and_wr() {
        let (g, ch) = plant();
        for n in [0, 1, 3, 7] {
            check_composition(&PreviewProblem::new(g.clone(), ch, wr(), n).unwrap());
            let static_wr = StateSpace::gain(from_row_slice(2, 2, &[1.5, 0.2, -0.1, 0.8]), TS);
            check_composition(&PreviewProblem::new(g.clone(), ch, static_wr, n).unwrap());
        }
    }

    #[test]
    fn weighted_problem_composes_wz_g_ww() {
        let (g, ch) = plant();
        let wz = ss(1, 2, 2, &[0.9, 1.0, 0.0, 0.5, 0.2, 1.0, 0.0, 0.0, 1.0]);
        let ww = ss(1, 1, 1, &[-0.2, 1.0, 0.4, 1.5]);
        let weights = Weights { wz: Some(wz.clone()), wr: Some(wr()), ww: Some(ww.clone()) };
        let problem = PreviewProblem::weighted(g.clone(), ch, &weights, 4).unwrap();
        check_composition(&problem);
        for z in points() {
            let (tw, tg) = (response(&problem.g, z), response(&g, z));
            let (twz, tww) = (response(&wz, z), response(&ww, z));
            let expect_zw = &twz * rows(&tg, 0, 2, 2, 1) * &tww;
            assert!(
                max_diff(&rows(&tw, 0, 2, 2, 1), &expect_zw) < 1e-12 * (1.0 + expect_zw.norm_max()),
                "w → z at {z}"
            );
            let expect_yu = rows(&tg, 2, 1, 3, 1);
            assert!(max_diff(&rows(&tw, 2, 1, 3, 1), &expect_yu) < 1e-12, "u → y at {z}");
        }
    }

    #[test]
    fn shift_register_is_a_pure_delay() {
        for (n, lr) in [(1, 1), (4, 2), (6, 3)] {
            let (ap, bp, cp) = shift_register(n, lr);
            let mut power = crate::linalg::eye(n * lr);
            for j in 0..n {
                let markov = &cp * &power * &bp;
                let expected = if j == n - 1 { crate::linalg::eye(lr) } else { zeros(lr, lr) };
                assert_eq!(markov, expected, "Cp·Ap^{j}·Bp for N = {n}");
                if j < n {
                    assert!(max_abs(&power) > 0.0, "Ap^{j} ≠ 0 for N = {n}");
                }
                power = &ap * &power;
            }
            assert_eq!(max_abs(&power), 0.0, "Ap^N = 0 for N = {n}");
        }
    }

    #[test]
    fn n_zero_reaches_g_directly() {
        let (g, ch) = plant();
        let w = wr();
        let p = PreviewProblem::new(g.clone(), ch, w.clone(), 0).unwrap().augmented().unwrap();
        assert_eq!(p.dims.order(), g.order() + w.order());
        let b1gr = sub_cols(&g.b, 0, 2);
        assert_eq!(crate::linalg::sub(&p.b1, 0, 0, 2, 2), &b1gr * &w.d);
        assert_eq!(crate::linalg::sub(&p.d21, 1, 0, 2, 2), w.d);
    }

    fn sub_cols(m: &Matrix, c0: usize, nc: usize) -> Matrix {
        crate::linalg::sub(m, 0, c0, m.nrows(), nc)
    }

    #[test]
    fn too_large_names_n_and_the_efficient_method() {
        let (g, ch) = plant();
        let n = MAX_BRUTE_FORCE_ORDER / 2 + 1;
        let err = PreviewProblem::new(g, ch, wr(), n).unwrap().augmented().unwrap_err();
        assert!(matches!(err, Error::TooLarge { .. }));
        let msg = err.to_string();
        assert!(msg.contains(&format!("N = {n}")) && msg.contains("efficient"), "{msg}");
    }

    #[test]
    fn new_rejects_bad_problems_by_field() {
        let (g, ch) = plant();
        let err =
            |g: StateSpace, ch: Channels, w: StateSpace| PreviewProblem::new(g, ch, w, 2).unwrap_err().to_string();
        assert!(err(g.clone(), Channels { w: 2, ..ch }, wr()).contains("plant.inputs"));
        assert!(err(g.clone(), Channels { y: 0, ..ch }, wr()).contains("plant.outputs"));
        assert!(err(g.clone(), Channels { r: 0, w: 3, ..ch }, wr()).contains("plant.inputs.r"));
        let mut continuous = g.clone();
        continuous.domain = TimeDomain::Continuous;
        assert!(err(continuous, ch, wr()).contains("continuous"));
        let unstable_wr = ss(1, 2, 2, &[1.5, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0]);
        assert!(matches!(PreviewProblem::new(g.clone(), ch, unstable_wr, 2), Err(Error::NotOuter { .. })));
        let wrong_ts = StateSpace { domain: TimeDomain::Discrete { ts: 0.02 }, ..wr() };
        assert!(err(g, ch, wrong_ts).contains("weights.Wr"));
    }
}
