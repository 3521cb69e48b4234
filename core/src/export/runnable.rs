//! Every synthesis brought to the one runnable form of [`crate::h2::PreviewController`]:
//! an IIR part [A B; C D] on ζ = [y; r(k−N); r(k); v] and FIR taps F with
//! v = F·[r(k−N); …; r(k−1)], run by [`crate::h2::ControllerRuntime`].
//!
//! The efficient designs come from the one [`Synthesis`] of [`crate::design::pipeline`],
//! synthesised once; brute-force designs from the generalised regulator of `preview synth`.
//!
//! - H2 output feedback (efficient): K̄ of (4.42) as the synthesis builds it, with
//!   v = F2p·x_p (m taps rows), the cheapest step.
//! - H∞ output feedback (efficient): K̄ of (6.79); its shift-register columns feed the
//!   state as well as u, so v has the rank of those columns in rows
//!   ([`PreviewController::from_state_space`]), between m and n_K + m.
//! - Full information: u = D·[x_g; x_p; x_r; η_r; w] with x_p = [r(k−N); …; r(k−1)]
//!   kept in the ring buffer: no state, y = [x_g; x_r; η_r; w], v = D_p·x_p.
//! - Output feedback by brute force: the full-order controller on [y; r(k)] holds the
//!   delay line in its own state, so the ring buffer is empty. With noisy preview
//!   (`setup.preview_noise` > 0) it is the same form on [y; r(k) + σ·n(k)]: the code is fed
//!   the measured, noisy r(k).

use crate::design::{
    Controller, Design, Levels, Method, Norm, SignalBlock, Synthesis, full_information_blocks, synthesise,
};
use crate::error::{Error, Result};
use crate::h2::PreviewController;
use crate::linalg::{Matrix, ensure_finite, eye, from_rows, hstack, sub, vstack, zeros};
use crate::lti::TimeDomain;
use crate::preview::Information;

/// Which synthesis the controller came from (it decides what `y` holds).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// The full-information gain: y = [x_g; x_r; η_r; w].
    FullInformation,
    /// The low-order output-feedback K̄ of (4.42) / (6.79): y is the plant measurement.
    LowOrder,
    /// The brute-force full-order output-feedback controller: y is the plant measurement.
    FullOrder,
}

/// Where a controller came from, printed in every exported file.
#[derive(Debug, Clone, PartialEq)]
pub struct Provenance {
    /// The Preview Lab version that synthesised it.
    pub version: &'static str,
    /// FNV-1a (64 bit) of the design's canonical JSON, as 16 hex digits.
    pub design_hash: String,
    pub ts: f64,
    /// The design's preview length N.
    pub preview: usize,
    pub norm: Norm,
    pub information: Information,
    pub method: Method,
    /// The closed-loop H2 norm, or the H∞ level γ achieved.
    pub closed_loop_norm: f64,
    /// σ of noisy preview (0: the controller measures r(k) exactly).
    pub preview_noise: f64,
}

impl Provenance {
    fn new(design: &Design, closed_loop_norm: f64) -> Result<Self> {
        let json = serde_json::to_string(design).map_err(|e| Error::numerical("design JSON", e.to_string()))?;
        Ok(Provenance {
            version: env!("CARGO_PKG_VERSION"),
            design_hash: format!("{:016x}", fnv1a(json.as_bytes())),
            ts: design.ts,
            preview: design.preview,
            norm: design.norm,
            information: design.information,
            method: design.method,
            closed_loop_norm,
            preview_noise: design.preview_noise,
        })
    }

    /// γ for an H∞ design.
    pub fn gamma(&self) -> Option<f64> {
        (self.norm == Norm::Hinf).then_some(self.closed_loop_norm)
    }

    /// One line: "h2 output feedback (efficient), Ts = 0.001 s, N = 25, ‖T‖₂ = …".
    pub fn summary(&self) -> String {
        let info = match self.information {
            Information::Output => "output feedback",
            Information::Full => "full information",
        };
        let method = match self.method {
            Method::Efficient => "efficient",
            Method::BruteForce => "brute-force",
        };
        let norm = match self.gamma() {
            Some(g) => format!("H-infinity, gamma = {g:?}"),
            None => format!("H2, closed-loop H2 norm = {:?}", self.closed_loop_norm),
        };
        let noise = if self.preview_noise > 0.0 {
            format!("; preview noise sigma = {:?} (r_new is the measured r(k) + sigma n(k))", self.preview_noise)
        } else {
            String::new()
        };
        format!("{norm}; {info} ({method}); Ts = {:?} s; N = {}{noise}", self.ts, self.preview)
    }
}

/// FNV-1a, 64 bit: a short, stable fingerprint of the design text (not a security hash).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3))
}

/// A synthesised controller in the runnable form of the module documentation.
#[derive(Debug, Clone)]
pub struct Runnable {
    pub controller: PreviewController,
    pub kind: Kind,
    /// The blocks of the measurement `y` the step reads, in order.
    pub measurement: Vec<SignalBlock>,
    pub provenance: Provenance,
}

impl Runnable {
    /// Synthesises `design` (as `preview synth` does: the efficient methods through the
    /// one [`Synthesis`] pipeline, brute force through the generalised regulator) and
    /// brings the controller to the runnable form.
    pub fn new(design: &Design) -> Result<Self> {
        let runnable = match design.method {
            Method::Efficient => Self::efficient(design),
            Method::BruteForce => Self::brute_force(design),
        }?;
        ensure_finite(&runnable.k_matrix(), "the exported controller K")?;
        ensure_finite(&runnable.controller.fir, "the exported controller's FIR taps F")?;
        Ok(runnable)
    }

    /// K̄ of the pipeline as it is, or its full-information gain on the stated signals.
    fn efficient(design: &Design) -> Result<Self> {
        let problem = design.to_problem()?;
        let s = Synthesis::of_problem(design, &problem, Levels::AsAsked)?;
        let provenance = Provenance::new(design, s.closed_loop_norm)?;
        let (lr, domain) = (design.plant.inputs.r, design.domain());
        Ok(match &s.full_information_gain {
            Some(gain) => {
                let (controller, measurement) = full_information(gain, &full_information_blocks(&problem), lr, domain)?;
                Runnable { controller, kind: Kind::FullInformation, measurement, provenance }
            }
            None => Runnable {
                controller: s.controller,
                kind: Kind::LowOrder,
                measurement: plant_measurement(design),
                provenance,
            },
        })
    }

    /// The brute-force controller: a full-information gain, or the full-order
    /// controller on [y; r(k)] whose own state holds the delay line.
    fn brute_force(design: &Design) -> Result<Self> {
        let result = synthesise(design, &|| 0.0)?;
        let provenance = Provenance::new(design, result.closed_loop_norm)?;
        let (lr, domain) = (design.plant.inputs.r, design.domain());
        Ok(match &result.controller {
            Controller::FullInformation { d, inputs } => {
                let (controller, measurement) = full_information(&from_rows("controller.D", d)?, inputs, lr, domain)?;
                Runnable { controller, kind: Kind::FullInformation, measurement, provenance }
            }
            Controller::OutputFeedback { a, b, c, d, .. } => {
                let (a, b) = (from_rows("controller.A", a)?, from_rows("controller.B", b)?);
                let (c, d) = (from_rows("controller.C", c)?, from_rows("controller.D", d)?);
                let q = design.plant.outputs.y;
                let cols = |m: &Matrix, c0, nc| sub(m, 0, c0, m.nrows(), nc);
                let (by, bt) = (cols(&b, 0, q), cols(&b, q, b.ncols() - q));
                let (dy, dt) = (cols(&d, 0, q), cols(&d, q, d.ncols() - q));
                let controller = from_taps(&Taps { a, by, bt, c, dy, dt, n: 0, lr, domain });
                Runnable { controller, kind: Kind::FullOrder, measurement: plant_measurement(design), provenance }
            }
        })
    }

    /// The order n_K of the IIR part.
    pub fn order(&self) -> usize {
        self.controller.order()
    }

    /// The ring buffer's length in samples (0: no shift register).
    pub fn taps(&self) -> usize {
        self.controller.preview
    }

    /// The length of v, the FIR part's output.
    pub fn fir_rows(&self) -> usize {
        self.controller.fir.nrows()
    }

    /// The length of ζ = [y; r(k−N); r(k); v].
    pub fn zeta(&self) -> usize {
        self.controller.b.ncols()
    }

    /// Number of controls m.
    pub fn controls(&self) -> usize {
        self.controller.c.nrows()
    }

    /// K = [A B; C D], (n_K + m) × (n_K + nζ).
    pub fn k_matrix(&self) -> Matrix {
        let k = &self.controller;
        vstack(&[&hstack(&[&k.a, &k.b]), &hstack(&[&k.c, &k.d])])
    }

    /// Multiply-adds per step: the IIR part (n_K + m)(n_K + nζ) and the FIR part
    /// (rows of v)·N·lr.
    pub fn multiply_adds(&self) -> (usize, usize) {
        let k = &self.controller;
        let (n, m) = (self.order(), self.controls());
        ((n + m) * (n + self.zeta()), k.fir.nrows() * k.fir.ncols())
    }
}

/// The plant measurement as the one block `y`.
fn plant_measurement(design: &Design) -> Vec<SignalBlock> {
    vec![SignalBlock::new("y", design.plant.outputs.y)]
}

/// A controller given tap by tap: ξ⁺ = A ξ + B_y y + Σ_j B_j r(k−N+j),
/// u = C ξ + D_y y + Σ_j D_j r(k−N+j), j = 0 … N, with B_t = [B_0 … B_N], D_t likewise.
struct Taps {
    a: Matrix,
    by: Matrix,
    bt: Matrix,
    c: Matrix,
    dy: Matrix,
    dt: Matrix,
    n: usize,
    lr: usize,
    domain: TimeDomain,
}

/// The runnable form of a controller given by its taps: r(k) = tap N enters ζ directly,
/// taps 0 … N−1 (r(k−N) included) through v = [B_p; D_p]·x_p, whose rows for ξ are
/// dropped when there is no state.
fn from_taps(t: &Taps) -> PreviewController {
    let (nx, m, q, lr) = (t.a.nrows(), t.c.nrows(), t.by.ncols(), t.lr);
    let np = t.n * lr;
    let cols = |mat: &Matrix, c0, nc| sub(mat, 0, c0, mat.nrows(), nc);
    let fir = if np == 0 { zeros(0, 0) } else { vstack(&[&cols(&t.bt, 0, np), &cols(&t.dt, 0, np)]) };
    let nv = fir.nrows();
    // The rows of v that belong to ξ come first: [I 0] for ξ, [0 I] for u.
    let (vx, vu) = if nv == 0 { (zeros(nx, 0), zeros(m, 0)) } else { split_identity(nx, m) };
    let b = hstack(&[&t.by, &zeros(nx, lr), &cols(&t.bt, np, lr), &vx]);
    let d = hstack(&[&t.dy, &zeros(m, lr), &cols(&t.dt, np, lr), &vu]);
    PreviewController {
        a: t.a.clone(),
        b,
        c: t.c.clone(),
        d,
        fir,
        measurements: q,
        previewed: lr,
        preview: t.n,
        domain: t.domain,
    }
}

/// [I_nx 0] and [0 I_m], the selectors of v = [v_ξ; v_u].
fn split_identity(nx: usize, m: usize) -> (Matrix, Matrix) {
    let i = eye(nx + m);
    (sub(&i, 0, 0, nx, nx + m), sub(&i, nx, 0, m, nx + m))
}

/// The full-information gain u = D·[x_g; x_p; x_r; η_r; w] as a stateless controller
/// with y = [x_g; x_r; η_r; w] and x_p in the ring buffer.
fn full_information(
    gain: &Matrix,
    inputs: &[SignalBlock],
    lr: usize,
    domain: TimeDomain,
) -> Result<(PreviewController, Vec<SignalBlock>)> {
    let size = |name: &str| {
        inputs.iter().find(|b| b.signal == name).map(|b| b.size).ok_or_else(|| {
            Error::numerical("controller export", format!("the full-information gain has no input block {name}"))
        })
    };
    let (ng, np, nr, eta, w) = (size("x_g")?, size("x_p")?, size("x_r")?, size("eta_r")?, size("w")?);
    let m = gain.nrows();
    let cols = |c0, nc| sub(gain, 0, c0, m, nc);
    let dy = hstack(&[&cols(0, ng), &cols(ng + np, nr + eta + w)]);
    let dt = hstack(&[&cols(ng, np), &zeros(m, lr)]);
    let q = dy.ncols();
    let taps = np.checked_div(lr).unwrap_or(0);
    let t =
        Taps { a: zeros(0, 0), by: zeros(0, q), bt: zeros(0, np + lr), c: zeros(m, 0), dy, dt, n: taps, lr, domain };
    let y = ["x_g", "x_r", "eta_r", "w"].iter().filter_map(|&s| inputs.iter().find(|b| b.signal == s)).cloned();
    Ok((from_taps(&t), y.collect()))
}

impl Runnable {
    /// The header every exported file starts with (plain ASCII, no comment markers):
    /// provenance, the signals of a step, the step and its cost.
    pub fn description(&self, name: &str) -> String {
        let p = &self.provenance;
        let k = &self.controller;
        let (q, lr, m, n) = (k.measurements, k.previewed, self.controls(), p.preview);
        let blocks: Vec<String> = self.measurement.iter().map(|b| format!("{} ({})", b.signal, b.size)).collect();
        let what = match self.kind {
            Kind::FullInformation => {
                "full-information gain u = D [x_g; x_p; x_r; eta_r; w], x_p = [r(k-N); ...; r(k-1)] kept in the ring buffer"
            }
            Kind::LowOrder => {
                "low-order output-feedback controller (thesis Fig. 4.1: IIR part of order n_K, FIR part over the ring buffer)"
            }
            Kind::FullOrder => {
                "full-order output-feedback controller on [y; r(k)] (brute force: the preview delay line is part of its state, the ring buffer is empty)"
            }
        };
        let (iir, fir) = self.multiply_adds();
        format!(
            "{name}: discrete-time optimal preview controller, generated by Preview Lab {version}.\n\
             Design: {summary}\n\
             Design hash (FNV-1a 64 of the design JSON): {hash}\n\
             Controller: {what}.\n\
             \n\
             Each sample k:\n\
             \x20 y      ({q} values): [{blocks}]\n\
             \x20 r_new  ({lr} values): r(k), the newest previewed sample, {n} samples ahead of the plant\n\
             \x20 u      ({m} values): the control u(k), held until the next sample\n\
             The controller starts from rest: zero state and r(k-N) ... r(k-1) = 0.\n\
             \n\
             Step: v = F [r(k-N); ...; r(k-1)] over a ring buffer of {taps} samples, then\n\
             \x20     [xi(k+1); u(k)] = K [xi(k); y; r(k-N); r(k); v],  K = [A B; C D],\n\
             \x20     with xi the controller state (n_K = {nk}) and v of length {nv}.\n\
             Cost per step: {total} multiply-adds (IIR part (n_K+m)(n_K+len(zeta)) = {iir}, FIR part len(v) N lr = {fir}).",
            version = p.version,
            summary = p.summary(),
            hash = p.design_hash,
            blocks = blocks.join("; "),
            taps = self.taps(),
            nk = self.order(),
            nv = self.fir_rows(),
            total = iir + fir,
        )
    }
}
