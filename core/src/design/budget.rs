//! What a design will cost before it is synthesised: the peak memory and the time of
//! its synthesis as formulae in the sizes (ng, N, lr, lw, m, q) and the method, and a
//! refusal, naming the largest preview length that fits, of a design that would not.
//!
//! - `"method": "brute-force"` solves Riccati equations of the augmented plant, order
//!   n = ng + N·lr + nr (docs/formulation.md): memory O(n²), time O(n³) per equation (doubling
//!   steps and the pencil checks), and an H∞ optimum takes a few dozen levels γ.
//! - `"method": "efficient"` keeps per preview step only plant-sized blocks (the
//!   recursion of Lemma 6.7, the H2 preview gains of chapter 4) and the controller's
//!   input matrices of width (N + 1)·lr: memory and time O(N), times ng³ per step.
//!
//! The constants count what each method stores and computes, rounded up
//! (docs/robustness.md has the table and where each comes from); a design is refused
//! only when the estimate exceeds the budget, so an estimate that is a little high errs
//! on the side of a clear message.

use super::{Design, Method, Norm, Weight};
use crate::error::{Error, Result, short};

/// A limit on what one synthesis may use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Peak memory in bytes.
    pub bytes: f64,
    /// Time in seconds on the release build of a current desktop core.
    pub seconds: f64,
}

impl Budget {
    /// What `preview synth` and the page allow: 2 GiB (a WebAssembly page has at most
    /// 4 GiB) and five minutes.
    pub const DEFAULT: Budget = Budget { bytes: 2.0 * 1024.0 * 1024.0 * 1024.0, seconds: 300.0 };
}

/// The estimated cost of a synthesis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cost {
    pub bytes: f64,
    pub seconds: f64,
    /// The design's sizes, for the message when it does not fit.
    sizes: Sizes,
}

/// The sizes the cost depends on.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Sizes {
    /// Order of G with Wz and Ww absorbed.
    ng: f64,
    /// Order of Wr.
    nr: f64,
    lr: f64,
    lw: f64,
    m: f64,
    /// Measurements and errors.
    q: f64,
    preview: f64,
    method: Method,
    norm: Norm,
    optimal: bool,
    /// Noisy preview (σ > 0), which has no efficient method to point to.
    noisy: bool,
}

/// Bytes of one f64.
const F64: f64 = 8.0;
/// Floating-point operations a second the estimates assume (dense kernels on one core,
/// rounded down so that the time is an upper estimate).
const FLOPS: f64 = 1e9;
/// Levels γ an optimal H∞ search tries (typical 10–40, §7.3 retries included).
const OPTIMAL_TRIALS: f64 = 40.0;
/// Brute force: n×n matrices alive at the peak of a Riccati solve (the doubling
/// iterates, the pencil of order 2n + inputs, the checks) and the reports kept of the
/// equations already solved (each its data and solution, about eight n×n matrices).
const BRUTE_MATRICES: f64 = 56.0;
/// Brute force: floating-point operations per n³ of one Riccati solve with its checks.
const BRUTE_FLOPS: f64 = 200.0;
/// Efficient: f64 values stored per preview step per entry of a plant-sized block.
const EFFICIENT_VALUES: f64 = 12.0;
/// Efficient: floating-point operations per preview step per (ng + lr)³.
const EFFICIENT_FLOPS: f64 = 15.0;
/// Memory any run needs regardless of size (the program, the parsed design).
const BASE_BYTES: f64 = 16e6;

impl Cost {
    /// `Ok` when the cost is within `budget`, else [`Error::TooLarge`] saying by how much
    /// and the largest preview length that would fit.
    pub fn within(&self, budget: &Budget) -> Result<()> {
        if self.bytes <= budget.bytes && self.seconds <= budget.seconds {
            return Ok(());
        }
        let memory = self.bytes > budget.bytes;
        let detail = if memory {
            format!(
                "it would need about {} of memory, more than the {} allowed",
                bytes(self.bytes),
                bytes(budget.bytes)
            )
        } else {
            format!(
                "it would take about {} s, more than the {} s allowed",
                short(round2(self.seconds)),
                short(budget.seconds)
            )
        };
        let fits = self.largest_preview_within(budget);
        let method_hint = match (self.sizes.method, self.sizes.noisy) {
            (Method::BruteForce, false) => "; \"method\": \"efficient\" needs far less",
            (Method::BruteForce, true) => {
                " (noisy preview, setup.preview_noise > 0, is solved by brute force only; preview_noise 0 allows the efficient synthesis)"
            }
            (Method::Efficient, _) => "",
        };
        let fix = match fits {
            Some(n) => format!("use a preview of at most {n} samples for this plant{method_hint}"),
            None => format!(
                "the plant and weights alone are too large: reduce their order or number of channels{method_hint}"
            ),
        };
        Err(Error::TooLarge {
            what: format!("the synthesis with preview N = {}", short(self.sizes.preview)),
            detail,
            fix,
        })
    }

    /// The largest N ≤ the design's with the same sizes whose cost fits (costs grow
    /// with N), or `None` when not even N = 0 does.
    fn largest_preview_within(&self, budget: &Budget) -> Option<u64> {
        let fits = |n: f64| {
            let c = Sizes { preview: n, ..self.sizes }.cost();
            c.bytes <= budget.bytes && c.seconds <= budget.seconds
        };
        if !fits(0.0) {
            return None;
        }
        let (mut lo, mut hi) = (0u64, self.sizes.preview.min(1e15) as u64);
        while hi - lo > 1 {
            let mid = lo + (hi - lo) / 2;
            if fits(mid as f64) { lo = mid } else { hi = mid }
        }
        Some(lo)
    }
}

impl Sizes {
    fn cost(&self) -> Cost {
        let Sizes { ng, nr, lr, lw, m, q, preview, .. } = *self;
        let trials = match (self.norm, self.optimal) {
            (Norm::H2, _) => 2.0,
            (Norm::Hinf, false) => 2.0,
            (Norm::Hinf, true) => OPTIMAL_TRIALS,
        };
        let inputs = lr + lw + m;
        let (bytes, flops) = match self.method {
            Method::BruteForce => {
                let n = ng + preview * lr + nr;
                let size = n + inputs + q;
                (BRUTE_MATRICES * F64 * size * size, trials * BRUTE_FLOPS * size * size * size)
            }
            Method::Efficient => {
                let head = ng + lr;
                let step = head * head + (inputs + q + ng + nr) * lr;
                let plant = ng + nr + inputs + q;
                (
                    EFFICIENT_VALUES * F64 * ((preview + 1.0) * step + plant * plant),
                    trials * EFFICIENT_FLOPS * ((preview + 1.0) * head.powi(3) + 40.0 * plant.powi(3)),
                )
            }
        };
        Cost { bytes: BASE_BYTES + bytes, seconds: flops / FLOPS, sizes: *self }
    }
}

/// The estimated cost of synthesising `design`, from its sizes alone (nothing is
/// allocated or factored; the sizes need not be consistent yet).
pub fn estimate(design: &Design) -> Cost {
    estimate_with_preview(design, design.preview)
}

/// As [`estimate`] with another preview length.
pub(super) fn estimate_with_preview(design: &Design, preview: usize) -> Cost {
    let i = design.plant.inputs;
    let o = design.plant.outputs;
    let order = |w: &Option<Weight>| match w {
        Some(Weight::StateSpace { a, .. }) => a.len() as f64,
        _ => 0.0,
    };
    let w = &design.weights;
    let sizes = Sizes {
        ng: design.plant.a.len() as f64 + order(&w.wz) + order(&w.ww),
        nr: order(&w.wr),
        lr: i.r as f64,
        lw: i.w as f64,
        m: i.u as f64,
        q: (o.z + o.y) as f64,
        preview: preview as f64,
        method: design.method,
        norm: design.norm,
        optimal: design.gamma.is_none(),
        noisy: design.noisy_preview(),
    };
    sizes.cost()
}

/// Bytes in short binary units.
fn bytes(b: f64) -> String {
    const UNITS: [&str; 5] = ["bytes", "KiB", "MiB", "GiB", "TiB"];
    let mut value = b;
    let mut unit = 0;
    while value >= 1024.0 && unit + 1 < UNITS.len() {
        value /= 1024.0;
        unit += 1;
    }
    format!("{} {}", short(round2(value)), UNITS[unit])
}

/// `x` to about two significant digits (a message's estimate is no more precise).
fn round2(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return x;
    }
    let scale = 10f64.powi(1 - x.log10().floor() as i32);
    (x * scale).round() / scale
}

#[cfg(test)]
mod tests {
    use super::*;

    fn design(text: &str) -> Design {
        Design::from_json(text).unwrap()
    }

    const SISO: &str = r#"{"Ts": 1, "plant": {"A": [[0.5]], "B": [[0, 1]], "C": [[0.55], [0]],
        "D": [[1, -1], [0, 1e-5]], "inputs": {"r": 1, "w": 0, "u": 1}, "outputs": {"z": 2, "y": 0}},
        "preview": PREVIEW, "norm": "h2", "information": "full", "method": "METHOD"}"#;

    fn siso(preview: u64, method: &str) -> Design {
        design(&SISO.replace("PREVIEW", &preview.to_string()).replace("METHOD", method))
    }

    #[test]
    fn costs_grow_with_n_cubically_for_brute_force_and_linearly_for_efficient() {
        let c = |n, m| estimate(&siso(n, m));
        let (b1, b2) = (c(1000, "brute-force"), c(2000, "brute-force"));
        assert!((b2.seconds / b1.seconds - 8.0).abs() < 0.2, "{b1:?} {b2:?}");
        let (e1, e2) = (c(100_000, "efficient"), c(200_000, "efficient"));
        assert!((e2.seconds / e1.seconds - 2.0).abs() < 0.05, "{e1:?} {e2:?}");
        assert!(((e2.bytes - BASE_BYTES) / (e1.bytes - BASE_BYTES) - 2.0).abs() < 0.05);
    }

    /// The largest preview `refusal` names, after checking that it fits `budget` and
    /// one sample more does not.
    fn named_preview_fits(refusal: &str, method: &str, budget: &Budget) -> u64 {
        let named: u64 = refusal.split("at most ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
        assert!(estimate(&siso(named, method)).within(budget).is_ok(), "{refusal}");
        assert!(estimate(&siso(named + 1, method)).within(budget).is_err(), "{refusal}");
        named
    }

    #[test]
    fn a_design_that_does_not_fit_in_memory_is_refused_with_the_preview_that_fits() {
        let big = estimate(&siso(20_000, "brute-force"));
        let e = big.within(&Budget::DEFAULT).unwrap_err();
        let text = e.to_string();
        assert!(matches!(e, Error::TooLarge { .. }), "{text}");
        assert!(text.contains("would need about") && text.contains("of memory"), "{text}");
        assert!(text.contains("preview of at most") && text.contains("efficient"), "{text}");
        named_preview_fits(&text, "brute-force", &Budget::DEFAULT);
        assert!(estimate(&siso(1000, "efficient")).within(&Budget::DEFAULT).is_ok());
    }

    #[test]
    fn a_design_that_would_take_too_long_is_refused_with_the_preview_that_fits() {
        // Brute force at N = 1500: about 1 GiB (within the budget) but O(n³) time.
        let slow = estimate(&siso(1500, "brute-force"));
        assert!(slow.bytes < Budget::DEFAULT.bytes && slow.seconds > Budget::DEFAULT.seconds, "{slow:?}");
        let e = slow.within(&Budget::DEFAULT).unwrap_err();
        let text = e.to_string();
        assert!(matches!(e, Error::TooLarge { .. }), "{text}");
        assert!(text.contains("would take about") && text.contains("more than the 300 s allowed"), "{text}");
        assert!(text.contains("preview N = 1500"), "{text}");
        let named = named_preview_fits(&text, "brute-force", &Budget::DEFAULT);
        assert!((1..1500).contains(&named), "{text}");
    }
}
