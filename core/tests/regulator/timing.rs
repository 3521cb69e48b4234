//! Informal brute-force timings at augmented orders ~25, 50, 100 (not a benchmark and
//! with no timed assertion; run with `cargo test -p preview-core --test regulator
//! timing -- --ignored --nocapture`).

use crate::common::{Dims, Rng, random_plant, siso_preview};
use preview_core::regulator::{
    GeneralizedPlant, h2_full_information, h2_output_feedback, hinf_full_information, hinf_output_feedback,
    optimal_hinf_output_feedback,
};
use std::time::Instant;

fn seconds<T>(f: impl FnOnce() -> T) -> f64 {
    let t = Instant::now();
    std::hint::black_box(f());
    t.elapsed().as_secs_f64()
}

fn report(what: &str, p: &GeneralizedPlant) {
    let gamma = optimal_hinf_output_feedback(p).unwrap().gamma;
    println!(
        "{what:>22} n={:>3}: H2 FI {:.3}s  H2 OF {:.3}s  H∞ FI@γ {:.3}s  H∞ OF@γ {:.3}s  H∞ OF optimal {:.3}s",
        p.order(),
        seconds(|| h2_full_information(p).unwrap()),
        seconds(|| h2_output_feedback(p).unwrap()),
        seconds(|| hinf_full_information(p, 1.1 * gamma).unwrap().unwrap()),
        seconds(|| hinf_output_feedback(p, 1.1 * gamma).unwrap().unwrap()),
        seconds(|| optimal_hinf_output_feedback(p).unwrap()),
    );
}

#[test]
#[ignore = "informal timings; run on demand"]
fn timing() {
    for n in [25, 50, 100] {
        let p = random_plant(&mut Rng::new(n as u64), Dims { n, nw: 4, nu: 2, nz: 4, ny: 2 }, 1.1, false);
        report("random dense", &p);
        report("§1.2 preview (cz 1.05)", &siso_preview(1.05, n - 1, 1e-5));
    }
}
