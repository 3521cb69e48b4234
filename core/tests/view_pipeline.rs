//! The page's view through the typed pipeline (`design::Synthesis` → `view::Session`)
//! against the path it replaced, kept here as the independent statement: K̄ as a plain
//! state space on `[y; r(k−N); …; r(k)]` built from the synthesis' own results (the
//! full-information gain run on a plant copy written out block by block), its step
//! responses simulated with the whole window gain [B; D] applied every sample, its
//! frequency response on the loop's own realisation with the window summed term by term
//! (z^−(N−j) as powers), its poles by eigenvalues. Every preset of the page, to 1e-12
//! relative (the frequency responses to 1e-10, see `check_view`); plus: the controller `preview synth` exports is the one the view draws.

use preview_core::design::{Design, Levels, Norm, Synthesis, synthesise};
use preview_core::error::{Error, Result};
use preview_core::h2;
use preview_core::hinf;
use preview_core::linalg::{Lu, Matrix, block, c64, eigenvalues, eye, hstack, sub, vstack, zeros};
use preview_core::lti::{StateSpace, lft, log_frequency_grid};
use preview_core::preview::Information;
use preview_core::preview::PreviewProblem;
use preview_core::view::closed_loop::{OutputSignal, plant};
use preview_core::view::{Session, View, default_steps};
use serde_json::Value;

fn presets() -> Vec<(String, Value)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../www/presets");
    let read =
        |name: &str| -> Value { serde_json::from_str(&std::fs::read_to_string(dir.join(name)).unwrap()).unwrap() };
    read("index.json")["presets"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap().to_string())
        .map(|n| {
            let p = read(&n);
            (n, p)
        })
        .collect()
}

/// The full-information gain F on [x_g; x_p; x_r; η_r; w] as K̄, written out:
/// η̂ = Dr⁻¹(r_N − Cr x̂_r), u = Fg x̂_g + Σ_j Fp,j r_j + Fr x̂_r + Fη η̂,
/// x̂_g⁺ = Ag x̂_g + B1gr r_0 + B2g u, x̂_r⁺ = Ar x̂_r + Br η̂.
fn full_information_controller(problem: &PreviewProblem, gain: &Matrix) -> StateSpace {
    let p = problem.partitions();
    let (ng, nr, lr, q, n) =
        (p.ag.nrows(), problem.wr.order(), problem.channels.r, problem.channels.y, problem.preview);
    let m = p.b2g.ncols();
    let wr = &problem.wr;
    let dr_inv = Lu::new(&wr.d, "Dr").unwrap().inverse();
    let cols = |c0: usize, w: usize| sub(gain, 0, c0, m, w);
    let (fg, fp, fr, feta) = (cols(0, ng), cols(ng, n * lr), cols(ng + n * lr, nr), cols(ng + n * lr + nr, lr));
    let select = |j: usize| hstack(&[&zeros(lr, q + j * lr), &eye(lr), &zeros(lr, (n - j) * lr)]);
    let (r_old, r_new) = (select(0), select(n));
    let eta_x = hstack(&[&zeros(lr, ng), &-(&dr_inv * &wr.c)]);
    let eta_v = &dr_inv * &r_new;
    let c = hstack(&[&fg, &fr]) + &feta * &eta_x;
    let d = hstack(&[&zeros(m, q), &fp, &zeros(m, lr)]) + &feta * &eta_v;
    let a_g = hstack(&[&p.ag, &zeros(ng, nr)]) + &p.b2g * &c;
    let b_g = &p.b1gr * &r_old + &p.b2g * &d;
    let a_r = hstack(&[&zeros(nr, ng), &wr.a]) + &wr.b * &eta_x;
    let b_r = &wr.b * &eta_v;
    StateSpace::new(block(&[&[&a_g], &[&a_r]]), block(&[&[&b_g], &[&b_r]]), c, d, problem.g.domain).unwrap()
}

/// K̄ at preview `n` as the replaced path built it, with its closed-loop norm.
fn old_controller(design: &Design, n: usize) -> Result<(StateSpace, f64)> {
    let problem = design.to_problem_with_preview(n)?;
    match design.norm {
        Norm::H2 => {
            let info = if design.information == Information::Full { Information::Full } else { Information::Output };
            let d = h2::synthesise(&problem, info)?;
            let k = match &d.output_feedback {
                Some(of) => of.controller.state_space(),
                None => full_information_controller(&problem, &d.full_information.gain()),
            };
            Ok((k, d.norm))
        }
        Norm::Hinf => match (design.information, design.gamma) {
            (Information::Full, Some(g)) => {
                let c = hinf::hinf_full_information(&problem, g)?;
                Ok((full_information_controller(&problem, &c.gain.matrix()), c.gamma))
            }
            (Information::Full, None) => {
                let c = hinf::optimal_hinf_full_information(&problem)?.design;
                Ok((full_information_controller(&problem, &c.gain.matrix()), c.gamma))
            }
            (Information::Output, Some(g)) => {
                let c = hinf::hinf_output_feedback(&problem, g)?;
                Ok((c.controller, c.gamma))
            }
            (Information::Output, None) => {
                let c = hinf::optimal_hinf_output_feedback(&problem)?.design;
                Ok((c.controller, c.gamma))
            }
        },
    }
}

/// The step length's K̄: at the design's level, or that N's optimum when it is too low.
fn old_step_controller(design: &Design, n: usize) -> (StateSpace, f64) {
    match old_controller(design, n) {
        Err(Error::GammaTooLow { .. }) if design.gamma.is_some() => {
            old_controller(&Design { gamma: None, ..design.clone() }, n).unwrap()
        }
        other => other.unwrap(),
    }
}

/// One step of the loop of G and K̄ (a plain state space on [y; window]), the window
/// [r(k−N); …; r(k)] given whole: u = (I − D_y D22)⁻¹(C ξ + D_y y₀ + D_w window).
struct OldLoop {
    g: StateSpace,
    k: StateSpace,
    x: Vec<f64>,
    xi: Vec<f64>,
    window: Vec<f64>,
    lr: usize,
    q: usize,
    nz: usize,
    wch: usize,
    loop_inverse: Matrix,
}

fn mul(m: &Matrix, x: &[f64]) -> Vec<f64> {
    (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)] * x[j]).sum()).collect()
}

impl OldLoop {
    fn new(design: &Design, k: StateSpace) -> Self {
        let g = plant(design).unwrap();
        let ch = design.channels();
        let m = ch.u;
        let dk_y = sub(&k.d, 0, 0, m, ch.y);
        let d22 = sub(&g.d, ch.z, ch.r + ch.w, ch.y, m);
        let loop_inverse = Lu::new(&(eye(m) - &dk_y * &d22), "loop").unwrap().inverse();
        let width = k.inputs() - ch.y;
        OldLoop {
            x: vec![0.0; g.order()],
            xi: vec![0.0; k.order()],
            window: vec![0.0; width],
            lr: ch.r,
            q: ch.y,
            nz: ch.z,
            wch: ch.w,
            loop_inverse,
            g,
            k,
        }
    }

    /// r_new = r(k); returns (r(k−N), z, u).
    fn step(&mut self, r_new: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let (lr, q, nz) = (self.lr, self.q, self.nz);
        let w = self.window.len();
        // Shift the window: drop r(k−N−1), append r(k).
        self.window.copy_within(lr.., 0);
        self.window[w - lr..].copy_from_slice(r_new);
        let r_d = self.window[..lr].to_vec();
        let (n, m) = (self.g.order(), self.k.outputs());
        let (g, k) = (&self.g, &self.k);
        let d_r = sub(&g.d, 0, 0, nz + q, lr);
        let d_u = sub(&g.d, 0, lr + self.wch, nz + q, m);
        let out0: Vec<f64> = mul(&g.c, &self.x).iter().zip(mul(&d_r, &r_d)).map(|(a, b)| a + b).collect();
        let mut v = out0[nz..].to_vec();
        v.extend_from_slice(&self.window);
        let pre_u: Vec<f64> = mul(&k.c, &self.xi).iter().zip(mul(&k.d, &v)).map(|(a, b)| a + b).collect();
        let u = mul(&self.loop_inverse, &pre_u);
        let out: Vec<f64> = out0.iter().zip(mul(&d_u, &u)).map(|(a, b)| a + b).collect();
        v[..q].copy_from_slice(&out[nz..]);
        let xi: Vec<f64> = mul(&k.a, &self.xi).iter().zip(mul(&k.b, &v)).map(|(a, b)| a + b).collect();
        let b_r = sub(&g.b, 0, 0, n, lr);
        let b_u = sub(&g.b, 0, lr + self.wch, n, m);
        let x: Vec<f64> =
            mul(&g.a, &self.x).iter().zip(mul(&b_r, &r_d)).zip(mul(&b_u, &u)).map(|((a, b), c)| a + b + c).collect();
        self.x = x;
        self.xi = xi;
        (r_d, out[..nz].to_vec(), u)
    }
}

/// The loop of G and the old K̄ as one state space, state `[x; ξ]`, from K̄'s window
/// `[r(k−N); …; r(k)]` (the plant receives r(k−N)) to `[z; u]`: the LTI toolkit's lower
/// LFT of K̄ around G extended by u and the window as outputs, made minimal.
fn old_loop(design: &Design, k: &StateSpace) -> StateSpace {
    let ch = design.channels();
    let g = plant(design).unwrap();
    let (n, nz, q, m, lr) = (g.order(), ch.z, ch.y, ch.u, ch.r);
    let window = k.inputs() - q;
    let gb = |r0: usize, nr: usize, c0: usize, nc: usize, of: &Matrix| sub(of, r0, c0, nr, nc);
    let (b_r, b_u) = (gb(0, n, 0, lr, &g.b), gb(0, n, lr + ch.w, m, &g.b));
    let (d_zr, d_zu) = (gb(0, nz, 0, lr, &g.d), gb(0, nz, lr + ch.w, m, &g.d));
    let (d_yr, d_yu) = (gb(nz, q, 0, lr, &g.d), gb(nz, q, lr + ch.w, m, &g.d));
    let rest = window - lr;
    let b = hstack(&[&b_r, &zeros(n, rest), &b_u]);
    let c = vstack(&[&gb(0, nz, 0, n, &g.c), &zeros(m, n), &gb(nz, q, 0, n, &g.c), &zeros(window, n)]);
    let d = vstack(&[
        &hstack(&[&d_zr, &zeros(nz, rest), &d_zu]),
        &hstack(&[&zeros(m, window), &eye(m)]),
        &hstack(&[&d_yr, &zeros(q, rest), &d_yu]),
        &hstack(&[&eye(window), &zeros(window, m)]),
    ]);
    let extended = StateSpace::new(g.a.clone(), b, c, d, g.domain).unwrap();
    lft(&extended, k, q + window, m).unwrap().minimal(1e-10).unwrap()
}

/// The old K̄'s frequency response from r₁ to e and u, on the loop's own realisation
/// ([`old_loop`]), with the window's column of r₁ summed term by term:
/// Σ_j [B; D]_j z^−(N−j).
fn old_bode(design: &Design, k: &StateSpace, omega: &[f64]) -> Vec<(f64, f64)> {
    let (q, lr, nz) = (design.channels().y, design.channels().r, design.channels().z);
    let n = (k.inputs() - q) / lr - 1;
    let cl = old_loop(design, k);
    let order = cl.order();
    let cm = |m: &Matrix| faer::Mat::<c64>::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0));
    let bd = vstack(&[&cl.b, &cl.d]);
    omega
        .iter()
        .map(|&w| {
            let z = cl.frequency_point(w);
            let mut col = vec![c64::new(0.0, 0.0); bd.nrows()];
            for j in 0..=n {
                let power = z.powi(-((n - j) as i32));
                for (row, c) in col.iter_mut().enumerate() {
                    *c += power * bd[(row, j * lr)];
                }
            }
            let pencil =
                faer::Mat::<c64>::from_fn(order, order, |i, j| if i == j { z } else { c64::new(0.0, 0.0) }) - cm(&cl.a);
            let rhs = faer::Mat::<c64>::from_fn(order, 1, |i, _| col[i]);
            use faer::linalg::solvers::Solve;
            let x = pencil.partial_piv_lu().solve(&rhs);
            let cx = cm(&cl.c) * &x;
            ((cx[(0, 0)] + col[order]).norm(), (cx[(nz, 0)] + col[order + nz]).norm())
        })
        .collect()
}

/// `found` equals `want` to `tol` relative to the largest |want|, each entry's bound
/// widened by its condition factor `kappa[i]` (1 when `None`).
fn close_conditioned(found: &[f64], want: &[f64], tol: f64, kappa: Option<&[f64]>, what: &str) {
    assert_eq!(found.len(), want.len(), "{what}: lengths");
    let scale = want.iter().fold(0.0f64, |a, b| a.max(b.abs())).max(1e-300);
    for (i, (f, w)) in found.iter().zip(want).enumerate() {
        let k = kappa.map_or(1.0, |k| k[i].max(1.0));
        assert!((f - w).abs() <= tol * scale * k, "{what}[{i}]: {f} vs {w} (scale {scale}, condition {k})");
    }
}

fn close(found: &[f64], want: &[f64], tol: f64, what: &str) {
    close_conditioned(found, want, tol, None, what);
}

/// Every `stride`-th entry so that at most 2000 remain, the last one kept (the page's).
fn thin(v: &[f64]) -> Vec<f64> {
    let stride = v.len().div_ceil(2000).max(1);
    let mut out: Vec<f64> = v.iter().step_by(stride).copied().collect();
    if stride > 1 && (v.len() - 1) % stride != 0 {
        out.extend(v.last());
    }
    out
}

fn check_view(name: &str, design: &Design, steps: &[usize], view: &View) {
    let (k, norm) = old_controller(design, design.preview).unwrap();
    assert!((view.closed_loop_norm - norm).abs() <= 1e-12 * norm, "{name}: norm {} vs {norm}", view.closed_loop_norm);
    // Poles: the IIR part's and N·lr at the origin, as sorted moduli.
    let mut old_poles: Vec<f64> = eigenvalues(&k.a).unwrap().iter().map(|p| p.norm()).collect();
    old_poles.extend(std::iter::repeat_n(0.0, design.preview * design.channels().r));
    let mut new_poles: Vec<f64> = view.poles.iter().map(|p| p.re.hypot(p.im)).collect();
    old_poles.sort_by(f64::total_cmp);
    new_poles.sort_by(f64::total_cmp);
    close(&new_poles, &old_poles, 1e-9, &format!("{name}: pole moduli"));
    // Bode magnitudes.
    let nyquist = std::f64::consts::PI / design.ts;
    let omega = log_frequency_grid(1e-4 * nyquist, nyquist, 240).unwrap();
    let old = old_bode(design, &k, &omega);
    // The two paths sum K̄'s window in different orders and reduce different realisations
    // of the loop by orthogonal staircases (rounding relative to the loop's data, up to
    // 1.5e-11 of the response on the robust-tracking preset); evaluating the loop
    // amplifies that by up to 1 / the distance of z to its poles.
    let poles = eigenvalues(&old_loop(design, &k).a).unwrap();
    let kappa: Vec<f64> = omega
        .iter()
        .map(|w| {
            let z = c64::new(0.0, w * design.ts).exp();
            1.0 / poles.iter().map(|p| (z - p).norm()).fold(f64::INFINITY, f64::min)
        })
        .collect();
    let (old_e, old_u): (Vec<f64>, Vec<f64>) = old.into_iter().unzip();
    close_conditioned(view.bode.error.as_slice(), &old_e, 1e-10, Some(&kappa), &format!("{name}: |T(r→e)|"));
    close_conditioned(view.bode.control.as_slice(), &old_u, 1e-10, Some(&kappa), &format!("{name}: |T(r→u)|"));
    // Step responses: the old settling rule, each run to the longest.
    let output = OutputSignal::of(design);
    let longest = steps.iter().copied().max().unwrap_or(0);
    let lead = longest + longest / 10 + 5;
    let controllers: Vec<(StateSpace, f64, usize)> = steps
        .iter()
        .map(|&n| {
            if n == design.preview {
                (k.clone(), norm, n)
            } else {
                let (k, g) = old_step_controller(design, n);
                (k, g, n)
            }
        })
        .collect();
    let run = |k: &StateSpace, n: usize, length: Option<usize>| {
        let mut cl = OldLoop::new(design, k.clone());
        let min_after = (2 * lead).max(50);
        let (mut y, mut u) = (Vec::new(), Vec::new());
        let (mut last_change, mut previous_z1) = (0, 0.0);
        for i in 0..length.unwrap_or(lead + 20_000) {
            let mut r_new = vec![0.0; design.channels().r];
            r_new[0] = if i + n >= lead { 1.0 } else { 0.0 };
            let (r_d, z, uu) = cl.step(&r_new);
            let out = match output {
                OutputSignal::Tracked => r_d[0] - z[0],
                OutputSignal::TrackedFromIncrements => r_d[0] + z[0] - previous_z1,
                OutputSignal::FirstRegulated => z[0],
            };
            previous_z1 = z[0];
            let moved = |prev: Option<&f64>, now: f64| prev.is_none_or(|p| (now - p).abs() > 1e-6 * (1.0 + now.abs()));
            if moved(y.last(), out) || moved(u.last(), uu[0]) {
                last_change = i;
            }
            y.push(out);
            u.push(uu[0]);
            if length.is_none() && i > lead + min_after && i - last_change > min_after / 2 {
                break;
            }
        }
        (y, u)
    };
    let length = controllers.iter().map(|(k, _, n)| run(k, *n, None).0.len()).max().unwrap();
    assert_eq!(view.steps.len(), controllers.len(), "{name}");
    for (s, (k, g, n)) in view.steps.iter().zip(&controllers) {
        assert_eq!(s.preview, *n, "{name}");
        assert!((s.closed_loop_norm - g).abs() <= 1e-12 * g, "{name}, N = {n}: norm");
        let (y, u) = run(k, *n, Some(length));
        // A mode at z = 1 (an integrator in G or We) sums every sample's rounding, so the
        // two summation orders (the window summed per sample, or as running sums of the taps)
        // may drift apart linearly in time: 1e-12 per 100 samples.
        let thinned = thin(&(0..y.len()).map(|i| i as f64).collect::<Vec<_>>());
        // Each product's rounding is relative to K̄'s entries (|entries| up to 1e5 for the
        // badly scaled rig plant), not to the outputs.
        let size = [&k.a, &k.b, &k.c, &k.d].iter().map(|m| preview_core::linalg::max_abs(m)).fold(1.0, f64::max);
        let drift: Vec<f64> = thinned.iter().map(|i| size * (1.0 + i / 100.0)).collect();
        close_conditioned(s.output.as_slice(), &thin(&y), 1e-12, Some(&drift), &format!("{name}, N = {n}: output"));
        close_conditioned(s.control.as_slice(), &thin(&u), 1e-12, Some(&drift), &format!("{name}, N = {n}: control"));
    }
    // γ%,imp from the H2 analysis of the same problem, computed afresh.
    let problem = design.to_problem().unwrap();
    let info = if design.norm == Norm::H2 && design.information == Information::Output {
        Information::Output
    } else {
        Information::Full
    };
    let analysis = h2::synthesise(&problem, info).unwrap().analysis;
    let curve = analysis.gamma_imp_curve(view.gamma_imp_curve.preview.as_slice().last().copied().unwrap() as usize);
    close(view.gamma_imp_curve.percent.as_slice(), &thin(&curve), 1e-12, &format!("{name}: γ%,imp curve"));
}

fn design_of(p: &Value) -> (Design, Vec<usize>) {
    let design = Design::from_value(&p["design"]).unwrap();
    let steps = p["steps"]
        .as_array()
        .map_or_else(|| default_steps(design.preview), |s| s.iter().map(|n| n.as_u64().unwrap() as usize).collect());
    (design, steps)
}

#[test]
fn every_preset_matches_the_replaced_path() {
    for (name, p) in presets() {
        let (design, steps) = design_of(&p);
        let view = Session::default().compute(&design, &steps, &|| 0.0).unwrap_or_else(|e| panic!("{name}: {e}"));
        check_view(&name, &design, &steps, &view);
    }
}

/// A session that has seen other N and γ gives the view a fresh one gives.
#[test]
fn a_session_reuses_only_what_an_edit_leaves() {
    for (name, p) in presets().into_iter().filter(|(n, _)| n.starts_with("siso") || n.starts_with("ch8_we1000")) {
        let (design, steps) = design_of(&p);
        let mut session = Session::default();
        for n in [design.preview + 7, 3, design.preview] {
            let d = Design { preview: n, ..design.clone() };
            let kept = session.compute(&d, &steps, &|| 0.0).unwrap();
            let fresh = Session::default().compute(&d, &steps, &|| 0.0).unwrap();
            assert_eq!(kept, fresh, "{name}, N = {n}");
        }
    }
}

/// The controller `preview synth` prints (and the page exports) is the K̄ the view runs.
#[test]
fn the_exported_controller_is_the_one_drawn() {
    for (name, p) in presets() {
        let (design, _) = design_of(&p);
        let exported = serde_json::to_value(synthesise(&design, &|| 0.0).unwrap().controller).unwrap();
        let drawn = Session::default().synthesis(&design, design.preview, Levels::WithOptimum).unwrap();
        let rows = |m: &Matrix| serde_json::to_value(preview_core::linalg::to_rows(m.as_ref())).unwrap();
        match &drawn.full_information_gain {
            Some(gain) => assert_eq!(exported["D"], rows(gain), "{name}: the gain K̄ runs"),
            None => {
                let k = drawn.controller.state_space();
                for (key, m) in [("A", &k.a), ("B", &k.b), ("C", &k.c), ("D", &k.d)] {
                    assert_eq!(exported[key], rows(m), "{name}: {key}");
                }
            }
        }
        let again = Synthesis::of(&design, Levels::AsAsked).unwrap();
        assert_eq!(again.closed_loop_norm, drawn.closed_loop_norm, "{name}");
    }
}

/// Robust preview tracking shows its robustness margin 1/γ (the perturbation size
/// ‖[ΔM ΔN]‖∞ the loop tolerates, at most 1 for normalised coprime factors), and at the
/// step chart's N the margin never falls as N grows (more preview can only lower the
/// optimal γ; to the γ search's tolerance); the other presets show none.
#[test]
fn robust_tracking_shows_its_margin_and_it_does_not_fall_with_preview() {
    let mut robust = 0;
    for (name, p) in presets() {
        let (design, steps) = design_of(&p);
        let view = Session::default().compute(&design, &steps, &|| 0.0).unwrap();
        let Some(margin) = view.robustness_margin else {
            assert_ne!(name, "robust-tracking.json", "no margin");
            continue;
        };
        robust += 1;
        assert_eq!(margin, 1.0 / view.gamma.unwrap(), "{name}");
        assert!(margin > 0.0 && margin <= 1.0, "{name}: margin {margin}");
        let margins: Vec<(usize, f64)> = view.steps.iter().map(|s| (s.preview, 1.0 / s.closed_loop_norm)).collect();
        assert!(margins.len() >= 3, "{name}: {margins:?}");
        for pair in margins.windows(2) {
            let ((n0, m0), (n1, m1)) = (pair[0], pair[1]);
            assert!(n1 > n0 && m1 >= m0 * (1.0 - 2e-4), "{name}: {margins:?}");
        }
    }
    assert_eq!(robust, 1, "one robust-tracking preset");
}

/// A Wr of 1e308 on the page: the same step responses and controller as at Wr = 1 (the
/// H2 controller does not depend on Wr's size; the steps are steps of r), and norms
/// that are finite and scale as the separated cost says, √(α²·J_η + J_w), here ≈ α·√J_η.
#[test]
fn an_extreme_wr_is_drawn_as_the_same_loop_with_its_own_norms() {
    let design = |wr: f64| {
        Design::from_value(&serde_json::json!({
            "Ts": 1.0, "preview": 3, "norm": "h2", "information": "output", "weights": {"Wr": [[wr]]},
            "plant": {"A": [[0.5]], "B": [[0.0, 0.3, 1.0]], "C": [[0.55], [0.0], [1.0]],
                      "D": [[1.0, 0.2, -1.0], [0.0, 0.0, 0.1], [0.0, 0.5, 0.0]],
                      "inputs": {"r": 1, "w": 1, "u": 1}, "outputs": {"z": 2, "y": 1}}
        }))
        .unwrap()
    };
    let view = |wr: f64| Session::default().compute(&design(wr), &default_steps(3), &|| 0.0).unwrap();
    let (one, two, huge) = (view(1.0), view(2.0), view(1e308));
    for (a, b) in one.steps.iter().zip(&huge.steps) {
        close(b.output.as_slice(), a.output.as_slice(), 1e-12, "step response");
    }
    let (j1, j2) = (one.closed_loop_norm.powi(2), two.closed_loop_norm.powi(2));
    let eta = (j2 - j1) / 3.0;
    let w = j1 - eta;
    let expected = (1e308 * eta.sqrt()).hypot(w.sqrt());
    assert!((huge.closed_loop_norm / expected - 1.0).abs() < 1e-12, "{} vs {expected}", huge.closed_loop_norm);
    assert!(
        huge.zero_preview_norm.is_some_and(f64::is_finite) && huge.infinite_preview_norm.is_some_and(f64::is_finite)
    );
    assert_eq!(huge.gamma_imp_percent, one.gamma_imp_percent);
}
