//! γ_low of Lemma 7.5 against its closed form sup_θ σ̄((I − P_u(θ))G_d(e^{jθ})), evaluated
//! here by a dense frequency sweep with the plant's transfer function written out in the
//! test (complex SVD for the projection, no pencil), and against the brute-force γ_opt
//! it bounds.

mod support;

use faer::Mat;
use preview_core::hinf::{PreviewData, gamma_low};
use preview_core::linalg::{c64, hstack};
use preview_core::lti::StateSpace;
use preview_core::preview::PreviewProblem;
use preview_core::random::SplitMix64;
use preview_core::regulator::optimal_hinf_full_information;
use support::hinf::{Shape, brute_plant, random_problem};
use support::reference::response_matrix;

/// Points of the sweep on [0, π].
const SWEEP: usize = 4000;

/// Golden-section steps refining each local maximum of the sweep: the bracket shrinks by
/// 0.618⁶⁰ ≈ 3e-13 of a sweep step, far below where σ̄ stops changing in f64.
const REFINE: usize = 60;

/// Relative agreement of two evaluations of σ̄ at the same frequency by different code
/// (normal equations in the crate, an SVD here): both are backward stable, so they
/// differ by a few κ·ε with κ the condition of G_u, below 1e-13 on these problems; 1e-9
/// leaves room for κ up to 1e4.
const EVALUATION_RTOL: f64 = 1e-9;

/// The map θ ↦ σ̄((I − P_u)G_d(e^{jθ})) for `problem`, from its unweighted partitions:
/// G_d = [G_r·Wr, G_w] and G_u the control columns of the z-rows of G.
struct ResidualGain {
    gz: StateSpace,
    wr: StateSpace,
    lr: usize,
    lw: usize,
}

impl ResidualGain {
    fn new(problem: &PreviewProblem) -> Self {
        let p = problem.partitions();
        let b = hstack(&[&p.b1gr, &p.b1gw, &p.b2g]);
        let d = hstack(&[&p.d11gr, &p.d11gw, &p.d12]);
        let gz = StateSpace::new(p.ag.clone(), b, p.c1g.clone(), d, problem.g.domain).unwrap();
        ResidualGain { gz, wr: problem.wr.clone(), lr: problem.channels.r, lw: problem.channels.w }
    }

    fn at(&self, theta: f64) -> f64 {
        let z = c64::new(theta.cos(), theta.sin());
        let g = response_matrix(&self.gz, z);
        let wr = response_matrix(&self.wr, z);
        let (p, l) = (g.nrows(), self.lr + self.lw);
        let gr = g.as_ref().submatrix(0, 0, p, self.lr) * &wr;
        let gd = Mat::from_fn(p, l, |i, j| if j < self.lr { gr[(i, j)] } else { g[(i, j)] });
        let m = g.ncols() - l;
        let gu = g.as_ref().submatrix(0, l, p, m).to_owned();
        // The left singular vectors of G_u beyond its rank span the complement of its range.
        let svd = gu.svd().unwrap();
        let complement = svd.U().submatrix(0, m, p, p - m).to_owned();
        let residual = complement.adjoint() * &gd;
        residual.singular_values().unwrap().into_iter().fold(0.0, f64::max)
    }

    /// The largest value over the sweep, each local maximum refined by golden section.
    fn supremum(&self) -> (f64, f64) {
        let step = std::f64::consts::PI / SWEEP as f64;
        let values: Vec<f64> = (0..=SWEEP).map(|k| self.at(k as f64 * step)).collect();
        let mut best = (0.0, 0.0);
        for k in 0..=SWEEP {
            let left = if k == 0 { f64::NEG_INFINITY } else { values[k - 1] };
            let right = if k == SWEEP { f64::NEG_INFINITY } else { values[k + 1] };
            if values[k] >= left && values[k] >= right {
                let lo = (k as f64 - 1.0).max(0.0) * step;
                let hi = (k as f64 + 1.0).min(SWEEP as f64) * step;
                let found = self.golden(lo, hi);
                if found.0 > best.0 {
                    best = found;
                }
            }
        }
        best
    }

    fn golden(&self, mut lo: f64, mut hi: f64) -> (f64, f64) {
        let r = 0.5 * (5f64.sqrt() - 1.0);
        let mut best = (self.at(lo), lo).max_by_value((self.at(hi), hi));
        for _ in 0..REFINE {
            let (a, b) = (hi - r * (hi - lo), lo + r * (hi - lo));
            let (fa, fb) = (self.at(a), self.at(b));
            best = best.max_by_value((fa, a)).max_by_value((fb, b));
            if fa >= fb {
                hi = b;
            } else {
                lo = a;
            }
        }
        best
    }
}

trait ByValue {
    fn max_by_value(self, other: Self) -> Self;
}

impl ByValue for (f64, f64) {
    fn max_by_value(self, other: Self) -> Self {
        if other.0 > self.0 { other } else { self }
    }
}

/// γ_low is attained at the frequency it reports, no frequency of the refined sweep
/// exceeds it, it does not depend on N (Lemma 7.4), and it bounds the brute-force γ_opt.
#[test]
fn gamma_low_is_the_supremum_of_its_closed_form() {
    let mut rng = SplitMix64::new(75);
    for case in 0..10 {
        let shape = Shape { q: 0, ..Shape::random(&mut rng, false) };
        let problem = random_problem(&mut rng, shape, [0, 2, 5][case % 3]);
        let low = gamma_low(&PreviewData::new(&problem).unwrap()).unwrap();
        let map = ResidualGain::new(&problem);
        let at_theta = map.at(low.theta);
        assert!(
            (at_theta - low.gamma).abs() <= EVALUATION_RTOL * low.gamma,
            "case {case} {shape:?}: γ_low = {} but σ̄ at θ = {} is {at_theta}",
            low.gamma,
            low.theta
        );
        let (sup, theta) = map.supremum();
        assert!(
            sup <= low.gamma * (1.0 + EVALUATION_RTOL),
            "case {case} {shape:?}: σ̄ = {sup} at θ = {theta} exceeds γ_low = {}",
            low.gamma
        );
        let other_n = PreviewProblem { preview: problem.preview + 7, ..problem.clone() };
        let again = gamma_low(&PreviewData::new(&other_n).unwrap()).unwrap();
        assert!((again.gamma - low.gamma).abs() <= EVALUATION_RTOL * low.gamma, "case {case}: γ_low depends on N");
        let opt = optimal_hinf_full_information(&brute_plant(&problem)).unwrap();
        assert!(low.gamma <= opt.gamma, "case {case}: γ_low = {} above γ_opt = {}", low.gamma, opt.gamma);
    }
}
