//! Synthesis time of the efficient H2 output-feedback preview controller against N, next
//! to the brute-force generalised regulator on the augmented plant (thesis §1.3: a random
//! 4th-order G with lr = 3), the fitted growth exponents, and the runnable controller's
//! step time. Run with `cargo bench -p preview-core --bench h2_synthesis`.

use preview_core::h2::{self, Information};
use preview_core::linalg::{Matrix, spectral_radius};
use preview_core::lti::{StateSpace, TimeDomain};
use preview_core::preview::{Channels, PreviewProblem};
use preview_core::regulator::{GeneralizedPlant, h2_output_feedback};
use std::time::Instant;

/// Deterministic pseudo-random numbers in [-1, 1) (xorshift64*).
struct Rng(u64);

impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
    fn matrix(&mut self, r: usize, c: usize) -> Matrix {
        Matrix::from_fn(r, c, |_, _| self.uniform())
    }
}

/// The §1.3 example: random 4th-order G (spectral radius 1.05, unstable), lr = 3,
/// lw = 2, m = 1, p = 2, q = 1, Wr = I.
fn problem(n: usize) -> PreviewProblem {
    let mut rng = Rng(0x5EED_1234_ABCD_0001);
    let ch = Channels { r: 3, w: 2, u: 1, z: 2, y: 1 };
    let a0 = rng.matrix(4, 4);
    let a = faer::Scale(1.05 / spectral_radius(&a0).unwrap()) * &a0;
    let b = rng.matrix(4, 6);
    let c = rng.matrix(3, 4);
    let mut d = rng.matrix(3, 6);
    d[(0, 5)] += 2.0;
    d[(2, 3)] += 2.0;
    d[(2, 5)] = 0.0;
    let domain = TimeDomain::Discrete { ts: 0.01 };
    let g = StateSpace::new(a, b, c, d, domain).unwrap();
    PreviewProblem::new(g, ch, StateSpace::gain(preview_core::linalg::eye(3), domain), n).unwrap()
}

/// The best of `reps` wall-clock times of `f`, in seconds.
fn time<T>(reps: usize, mut f: impl FnMut() -> T) -> f64 {
    (0..reps)
        .map(|_| {
            let t = Instant::now();
            std::hint::black_box(f());
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn brute_force(pr: &PreviewProblem) -> f64 {
    let p = pr.augmented().unwrap();
    let gp = GeneralizedPlant::from_blocks(p.a, p.b1, p.b2, p.c1, p.c2, p.d11, p.d12, p.d21, p.d22, p.domain).unwrap();
    h2_output_feedback(&gp).unwrap().norm
}

/// Least-squares slope of log t against log N.
fn exponent(points: &[(usize, f64)]) -> f64 {
    let xs: Vec<f64> = points.iter().map(|p| (p.0 as f64).ln()).collect();
    let ys: Vec<f64> = points.iter().map(|p| p.1.ln()).collect();
    let (mx, my) = (xs.iter().sum::<f64>() / xs.len() as f64, ys.iter().sum::<f64>() / ys.len() as f64);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

fn main() {
    let brute_limit: usize = std::env::var("BRUTE_MAX_N").ok().and_then(|s| s.parse().ok()).unwrap_or(200);
    println!("H2 output-feedback preview synthesis, random 4th-order G, lr = 3 (thesis §1.3)");
    println!("{:>6} {:>8} {:>14} {:>14} {:>10} {:>12}", "N", "order", "efficient [s]", "brute [s]", "speed-up", "norm diff");
    let (mut eff_pts, mut brute_pts) = (Vec::new(), Vec::new());
    for n in [10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000] {
        let pr = problem(n);
        let reps = if n <= 1000 { 20 } else { 3 };
        let t_eff = time(reps, || h2::synthesize(&pr, Information::Output).unwrap());
        eff_pts.push((n, t_eff));
        let order = pr.augmented_order();
        if n <= brute_limit {
            let eff_norm = h2::synthesize(&pr, Information::Output).unwrap().norm;
            let t0 = Instant::now();
            let norm = brute_force(&pr);
            let t_brute = t0.elapsed().as_secs_f64();
            brute_pts.push((n, t_brute));
            let diff = (eff_norm - norm).abs() / norm;
            if std::env::var("SHOW_NORMS").is_ok() {
                println!("  efficient {eff_norm:.15e} brute {norm:.15e}");
            }
            println!("{n:>6} {order:>8} {t_eff:>14.3e} {t_brute:>14.3e} {:>10.0} {diff:>12.1e}", t_brute / t_eff);
        } else {
            println!("{n:>6} {order:>8} {t_eff:>14.3e} {:>14} {:>10} {:>12}", "-", "-", "-");
        }
    }
    let large: Vec<_> = eff_pts.iter().copied().filter(|p| p.0 >= 100).collect();
    println!("fitted growth exponent (t ∝ N^k): efficient k = {:.2} (N ≥ 100)", exponent(&large));
    if brute_pts.len() >= 2 {
        println!("                                 brute force k = {:.2}", exponent(&brute_pts));
    }
    for n in [100, 1000, 10000] {
        let design = h2::synthesize(&problem(n), Information::Output).unwrap();
        let mut rt = design.output_feedback.unwrap().controller.runtime();
        let (mut u, steps) = ([0.0], 200_000 / (1 + n / 1000));
        let mut rng = Rng(7);
        let inputs: Vec<[f64; 4]> = (0..1024).map(|_| [rng.uniform(), rng.uniform(), rng.uniform(), rng.uniform()]).collect();
        let t = time(3, || {
            for k in 0..steps {
                let v = &inputs[k % inputs.len()];
                rt.step(&v[..1], &v[1..], &mut u).unwrap();
            }
            u[0]
        });
        println!("controller step at N = {n:>5}: {:.3} µs", t / steps as f64 * 1e6);
    }
}
