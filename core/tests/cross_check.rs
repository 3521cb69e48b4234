//! Randomised cross-check of the efficient syntheses against the brute force, over
//! committed seeds (a failing seed is a bug).
//!
//! Each design (`random_design`): ng 1–6; lr, lw, m 1–3; z p = m + 1 … m + 2 with D12 of full
//! column rank; y q = 1 … lw with w reaching both z and y (D21 of full row rank);
//! D11 ≠ 0; A of spectral radius 0.4 … 1.3 (stable and unstable); optional Wr (outer,
//! first order), Wz and Ww (static gains); N 0–40. For each:
//!
//! - H2, full information and output feedback: efficient and brute-force norms agree to
//!   1e-8 relative, and the brute-force controller closed around the augmented plant by
//!   the LFT written out here (`closed_loop`) has that H2 norm (Stein equation).
//! - H∞ optimum, full information and output feedback, by the efficient search: the brute
//!   force accepts (1 + 3·10⁻⁴)γ and its controller's closed loop (formed here) has an H∞
//!   norm below that level; the brute force refuses (1 − 3·10⁻⁴)γ. Small problems also
//!   run the brute force's own search, which must land within the tolerance. The
//!   efficient controller (K̄ behind its shift register, written out here) is closed the
//!   same way: its norm is within γ and, up to augmented order 40, equals the result's
//!   `hinf.checked_norm`.
//! - The same design in other state coordinates of G (in turn: a random diagonal scaling
//!   over 10⁻⁴ … 10⁴, x = s·x′ with s = 10⁻⁴ and 10⁴, a random orthogonal transform): the
//!   same H2 norm and H∞ optimum, and a `hinf.checked_norm` within γ.
//! - The first 100 designs with u and y in other units (`io_scaled`): the same efficient
//!   H2 norm and H∞ optima.
//!
//! `PREVIEW_CROSS_CHECK=long` runs 4000 designs instead of 500, `PREVIEW_CROSS_CHECK=K`
//! the first K, `PREVIEW_CROSS_CHECK_ONLY=K` design K alone, printed (docs/numerics.md).

use preview_core::design::{Controller, Design, SynthesisResult, synthesise};
use preview_core::linalg::{Matrix, eye, from_rows, hstack, inverse, spectral_radius, vstack, zeros};
use preview_core::lti::{StateSpace, TimeDomain};
use preview_core::preview::Information;
use preview_core::random::SplitMix64;
use preview_core::regulator::GAMMA_RELATIVE_TOLERANCE;
use preview_core::riccati::solve_stein;
use serde_json::{Value, json};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Relative distance from the efficient γ_opt at which the brute force is probed: three
/// times the search tolerance, so both searches' brackets fit inside.
const PROBE: f64 = 3.0 * GAMMA_RELATIVE_TOLERANCE;

fn rows(m: &Matrix) -> Value {
    json!((0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect::<Vec<_>>()).collect::<Vec<_>>())
}

fn matrix(v: &Value) -> Matrix {
    let r: Vec<Vec<f64>> = serde_json::from_value(v.clone()).unwrap();
    if r.is_empty() {
        return zeros(0, 0);
    }
    from_rows("test", &r).unwrap()
}

/// A random design as its JSON (see the module docs), `norm`/`information`/`method` to
/// be filled in.
fn random_design(rng: &mut SplitMix64) -> Value {
    let ng = rng.int(1, 6);
    let (lr, lw, m) = (rng.int(1, 3), rng.int(1, 3), rng.int(1, 3));
    // p > m: with a square D12, z can be cancelled outright under full information (optimum 0).
    let p = m + rng.int(1, 2);
    let q = rng.int(1, lw);
    // Short previews are common so that the brute force stays cheap; a sixth reach 40.
    let preview = if rng.int(0, 5) == 0 { rng.int(10, 40) } else { rng.int(0, 8) };
    let mut a = rng.matrix(ng, ng);
    let rho = spectral_radius(&a).unwrap().max(1e-3);
    a = faer::Scale(rng.uniform(0.4, 1.3) / rho) * &a;
    let b = rng.matrix(ng, lr + lw + m);
    let c = rng.matrix(p + q, ng);
    let mut d = rng.matrix(p + q, lr + lw + m);
    // D21 of full row rank (an identity block on w plus noise); D22 = 0 in half the designs.
    for i in 0..q {
        d[(p + i, lr + i)] += 2.0;
    }
    if rng.int(0, 1) == 0 {
        for i in 0..q {
            for j in 0..m {
                d[(p + i, lr + lw + j)] = 0.0;
            }
        }
    }
    // D12 full column rank: an identity block on u plus noise.
    for j in 0..m {
        d[(j, lr + lw + j)] += 2.0;
    }
    let mut weights = serde_json::Map::new();
    if rng.int(0, 2) == 0 {
        // Outer Wr = diag(k (Z − β)/(Z − α)): stable, minimum phase, D = k invertible.
        let alpha: Vec<f64> = (0..lr).map(|_| rng.uniform(-0.8, 0.8)).collect();
        let beta: Vec<f64> = (0..lr).map(|_| rng.uniform(-0.8, 0.8)).collect();
        let k: Vec<f64> = (0..lr).map(|_| rng.uniform(0.5, 2.0)).collect();
        let diag = |v: &[f64]| Matrix::from_fn(lr, lr, |i, j| if i == j { v[i] } else { 0.0 });
        let c_w: Vec<f64> = (0..lr).map(|i| k[i] * (alpha[i] - beta[i])).collect();
        weights.insert(
            "Wr".into(),
            json!({"A": rows(&diag(&alpha)), "B": rows(&eye(lr)), "C": rows(&diag(&c_w)), "D": rows(&diag(&k))}),
        );
    }
    if rng.int(0, 2) == 0 {
        let mut wz = rng.matrix(p, p);
        for i in 0..p {
            wz[(i, i)] += 3.0;
        }
        weights.insert("Wz".into(), rows(&wz));
    }
    if rng.int(0, 2) == 0 {
        let mut ww = rng.matrix(lw, lw);
        for i in 0..lw {
            ww[(i, i)] += 3.0;
        }
        weights.insert("Ww".into(), rows(&ww));
    }
    json!({
        "Ts": 0.01,
        "preview": preview,
        "weights": Value::Object(weights),
        "plant": {
            "A": rows(&a), "B": rows(&b), "C": rows(&c), "D": rows(&d),
            "inputs": {"r": lr, "w": lw, "u": m}, "outputs": {"z": p, "y": q}
        }
    })
}

/// The design in the state coordinates x = T x′ of G: (T⁻¹AT, T⁻¹B, CT, D).
fn transformed(v: &Value, t: &Matrix) -> Value {
    let mut v = v.clone();
    let plant = &v["plant"];
    let (a, b, c) = (matrix(&plant["A"]), matrix(&plant["B"]), matrix(&plant["C"]));
    let ti = inverse(t, "T").unwrap();
    v["plant"]["A"] = rows(&(&ti * &a * t));
    v["plant"]["B"] = rows(&(&ti * &b));
    v["plant"]["C"] = rows(&(&c * t));
    v
}

/// The design with u = S_u·u′ and y′ = S_y·y for diagonal S_u, S_y whose entries are
/// 10^±6 at random (a change of the units of the controls and measurements): B's u
/// columns and D's u columns times S_u, C's and D's y rows times S_y. Every closed loop,
/// and so every optimum, is unchanged.
fn io_scaled(v: &Value, rng: &mut SplitMix64) -> Value {
    let mut v = v.clone();
    let size = |key: &str, which: &str| v["plant"][key][which].as_u64().unwrap() as usize;
    let (u0, m) = (size("inputs", "r") + size("inputs", "w"), size("inputs", "u"));
    let (y0, q) = (size("outputs", "z"), size("outputs", "y"));
    let su: Vec<f64> = (0..m).map(|_| 10f64.powf(rng.uniform(-6.0, 6.0))).collect();
    let sy: Vec<f64> = (0..q).map(|_| 10f64.powf(rng.uniform(-6.0, 6.0))).collect();
    let (b, c, d) = (matrix(&v["plant"]["B"]), matrix(&v["plant"]["C"]), matrix(&v["plant"]["D"]));
    let column = |j: usize| if j >= u0 { su[j - u0] } else { 1.0 };
    let row = |i: usize| if i >= y0 { sy[i - y0] } else { 1.0 };
    v["plant"]["B"] = rows(&Matrix::from_fn(b.nrows(), b.ncols(), |i, j| b[(i, j)] * column(j)));
    v["plant"]["C"] = rows(&Matrix::from_fn(c.nrows(), c.ncols(), |i, j| c[(i, j)] * row(i)));
    v["plant"]["D"] = rows(&Matrix::from_fn(d.nrows(), d.ncols(), |i, j| d[(i, j)] * row(i) * column(j)));
    v
}

/// The k-th kind of coordinate change for a plant of order n.
fn coordinates(rng: &mut SplitMix64, n: usize, k: usize) -> (&'static str, Matrix) {
    match k % 4 {
        0 => (
            "diagonal 1e-4…1e4",
            Matrix::from_fn(n, n, |i, j| if i == j { 10f64.powf(rng.uniform(-4.0, 4.0)) } else { 0.0 }),
        ),
        1 => ("x = 1e-4·x′", faer::Scale(1e-4) * eye(n)),
        2 => ("x = 1e4·x′", faer::Scale(1e4) * eye(n)),
        _ => ("orthogonal", rng.matrix(n, n).qr().compute_Q()),
    }
}

fn with(v: &Value, norm: &str, information: &str, method: &str, gamma: Option<f64>) -> Design {
    let mut v = v.clone();
    v["norm"] = json!(norm);
    v["information"] = json!(information);
    v["method"] = json!(method);
    v["gamma"] = json!(gamma);
    Design::from_value(&v).unwrap()
}

fn synth(
    v: &Value,
    norm: &str,
    information: &str,
    method: &str,
    gamma: Option<f64>,
) -> preview_core::Result<(Design, SynthesisResult)> {
    let d = with(v, norm, information, method, gamma);
    synthesise(&d, &|| 0.0).map(|r| (d, r))
}

/// A controller's (A_K, B_K, C_K, D_K), empty blocks sized for a static one.
type Realisation = (Matrix, Matrix, Matrix, Matrix);

fn realisation(controller: &Controller) -> Realisation {
    match controller {
        Controller::FullInformation { d, .. } => {
            let d = matrix(&json!(d));
            (zeros(0, 0), zeros(0, d.ncols()), zeros(d.nrows(), 0), d)
        }
        Controller::OutputFeedback { a, b, c, d, .. } => {
            let (b, c, d) = (matrix(&json!(b)), matrix(&json!(c)), matrix(&json!(d)));
            let a = if a.is_empty() { zeros(0, 0) } else { matrix(&json!(a)) };
            let nk = a.nrows();
            (a, if nk == 0 { zeros(0, d.ncols()) } else { b }, if nk == 0 { zeros(d.nrows(), 0) } else { c }, d)
        }
    }
}

/// The efficient controller K̄ on `[y; r(k−N); …; r(k)]` with the N-step register of r
/// written out in front of it, as a controller on the augmented plant's `[y; r(k)]`:
/// register state ρ = [r(k−N); …; r(k−1)], ρ⁺ = shift(ρ) + [0; r(k)], and K̄'s input
/// `v = [y; ρ; r(k)] = C_v ρ + D_v [y; r(k)]`.
fn with_register(kbar: Realisation, design: &Design) -> Realisation {
    let problem = design.to_problem().unwrap();
    let (n, lr, q) = (problem.preview, problem.channels.r, problem.channels.y);
    let np = n * lr;
    let (ak, bk, ck, dk) = kbar;
    let shift = Matrix::from_fn(np, np, |i, j| if j == i + lr { 1.0 } else { 0.0 });
    let feed = Matrix::from_fn(np, q + lr, |i, j| if j >= q && i + lr == np + j - q { 1.0 } else { 0.0 });
    let c_v = Matrix::from_fn(q + np + lr, np, |i, j| if i == q + j { 1.0 } else { 0.0 });
    let d_v =
        Matrix::from_fn(
            q + np + lr,
            q + lr,
            |i, j| {
                if (i < q && j == i) || (i >= q + np && j == i - np) { 1.0 } else { 0.0 }
            },
        );
    let nk = ak.nrows();
    let a = vstack(&[&hstack(&[&ak, &(&bk * &c_v)]), &hstack(&[&zeros(np, nk), &shift])]);
    let b = vstack(&[&(&bk * &d_v), &feed]);
    let c = hstack(&[&ck, &(&dk * &c_v)]);
    (a, b, c, &dk * &d_v)
}

/// A controller on the augmented plant P of the design closed around it, by the LFT
/// written out: u = (I − D_K D22)⁻¹(C_K ξ + D_K(C2 x + D21 w)).
fn closed_loop(design: &Design, (ak, bk, ck, dk): Realisation) -> StateSpace {
    let p = design.to_problem().unwrap().augmented().unwrap().generalised_plant().unwrap();
    let p = match design.information {
        Information::Full => p.full_information(),
        Information::Output => p,
    };
    let nu = p.nu();
    let e = inverse(&(eye(nu) - &dk * p.d22()), "I − D_K D22").unwrap();
    // u = Ux x + Uk ξ + Uw w.
    let ux = &e * &dk * p.c2();
    let uk = &e * &ck;
    let uw = &e * &dk * p.d21();
    // y = C2 x + D21 w + D22 u.
    let yx = p.c2() + p.d22() * &ux;
    let yk = p.d22() * &uk;
    let yw = p.d21() + p.d22() * &uw;
    let a =
        vstack(&[&hstack(&[&(p.a() + p.b2() * &ux), &(p.b2() * &uk)]), &hstack(&[&(&bk * &yx), &(&ak + &bk * &yk)])]);
    let b = vstack(&[&(p.b1() + p.b2() * &uw), &(&bk * &yw)]);
    let c = hstack(&[&(p.c1() + p.d12() * &ux), &(p.d12() * &uk)]);
    let d = p.d11() + p.d12() * &uw;
    StateSpace::new(a, b, c, d, TimeDomain::Discrete { ts: 0.01 }).unwrap()
}

/// ‖G‖₂ from X = A'XA + C'C, ‖G‖₂² = Tr(B'XB + D'D).
fn h2_norm(g: &StateSpace) -> f64 {
    assert!(spectral_radius(&g.a).unwrap() < 1.0, "closed loop unstable");
    let x = solve_stein(&g.a, &(g.c.transpose() * &g.c), "test Gramian").unwrap().x;
    let m = g.b.transpose() * &x * &g.b + g.d.transpose() * &g.d;
    (0..m.nrows()).map(|i| m[(i, i)]).sum::<f64>().sqrt()
}

/// The worst disagreements seen, for the summary line.
#[derive(Default, Clone, Copy)]
struct Worst {
    h2: f64,
    h2_coordinates: f64,
    hinf_coordinates: f64,
    hinf_search: f64,
}

impl Worst {
    fn max(self, other: Worst) -> Worst {
        Worst {
            h2: self.h2.max(other.h2),
            h2_coordinates: self.h2_coordinates.max(other.h2_coordinates),
            hinf_coordinates: self.hinf_coordinates.max(other.hinf_coordinates),
            hinf_search: self.hinf_search.max(other.hinf_search),
        }
    }
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

/// The relative disagreement of two H2 norms, judged on the squares (what the Riccati
/// and Stein solutions deliver) with an absolute floor of 1e-14 on them: a norm that
/// is zero up to rounding (a square, invertible D12 with full information) has no
/// relative digits.
fn relative_h2(a: f64, b: f64) -> f64 {
    (a * a - b * b).abs() / (b * b).max(1e-6)
}

fn check_h2(v: &Value, information: &str, tag: &str, worst: &mut Worst) -> f64 {
    let (_, eff) = synth(v, "h2", information, "efficient", None)
        .unwrap_or_else(|e| panic!("{tag}: efficient H2 {information}: {e}"));
    let (d, brute) = synth(v, "h2", information, "brute-force", None)
        .unwrap_or_else(|e| panic!("{tag}: brute-force H2 {information}: {e}"));
    let err = relative_h2(eff.closed_loop_norm, brute.closed_loop_norm);
    assert!(
        err < 1e-8,
        "{tag}: H2 {information} efficient {} vs brute force {} ({err:e})",
        eff.closed_loop_norm,
        brute.closed_loop_norm
    );
    let independent = h2_norm(&closed_loop(&d, realisation(&brute.controller)));
    let err_cl = relative_h2(independent, brute.closed_loop_norm);
    assert!(
        err_cl < 1e-8,
        "{tag}: H2 {information} closed loop {independent} vs reported {} ({err_cl:e})",
        brute.closed_loop_norm
    );
    worst.h2 = worst.h2.max(err).max(err_cl);
    eff.closed_loop_norm
}

fn check_hinf(v: &Value, information: &str, tag: &str, small: bool, worst: &mut Worst) -> f64 {
    let (d_eff, eff) = synth(v, "hinf", information, "efficient", None)
        .unwrap_or_else(|e| panic!("{tag}: efficient H∞ {information}: {e}"));
    let gamma = eff.closed_loop_norm;
    check_efficient_controller(&d_eff, &eff, tag);
    let above = gamma * (1.0 + PROBE);
    let (d, brute) = synth(v, "hinf", information, "brute-force", Some(above)).unwrap_or_else(|e| {
        panic!("{tag}: brute force refuses {above} above the efficient H∞ {information} optimum {gamma}: {e}")
    });
    let norm = closed_loop(&d, realisation(&brute.controller)).hinf_norm(1e-7).unwrap().value;
    assert!(norm < above, "{tag}: H∞ {information}: closed loop {norm} not below γ = {above}");
    let below = gamma * (1.0 - PROBE);
    if let Ok((_, r)) = synth(v, "hinf", information, "brute-force", Some(below)) {
        panic!(
            "{tag}: brute force accepts {below} below the efficient H∞ {information} optimum {gamma} (γ = {})",
            r.closed_loop_norm
        );
    }
    if small {
        let (_, opt) = synth(v, "hinf", information, "brute-force", None)
            .unwrap_or_else(|e| panic!("{tag}: brute-force H∞ {information} search: {e}"));
        let err = relative(opt.closed_loop_norm, gamma);
        assert!(
            err < 2.0 * GAMMA_RELATIVE_TOLERANCE,
            "{tag}: H∞ {information}: brute-force γ {} vs efficient {gamma}",
            opt.closed_loop_norm
        );
        worst.hinf_search = worst.hinf_search.max(err);
    }
    gamma
}

/// The efficient H∞ controller closed around the augmented plant by [`closed_loop`] (K̄
/// behind its register for output feedback) has a norm within γ, and where `preview
/// synth` checks it itself (augmented order up to 40) its `hinf.checked_norm`, another
/// code path, agrees.
fn check_efficient_controller(design: &Design, result: &SynthesisResult, tag: &str) {
    let hinf = result.hinf.as_ref().unwrap();
    let law = realisation(&result.controller);
    let law = match design.information {
        Information::Full => law,
        Information::Output => with_register(law, design),
    };
    let norm = closed_loop(design, law).hinf_norm(1e-7).unwrap().value;
    let info = design.information;
    assert!(
        norm <= hinf.gamma * (1.0 + 1e-7),
        "{tag}: efficient H∞ {info:?}: closed loop {norm} above γ = {}",
        hinf.gamma
    );
    if let Some(checked) = hinf.checked_norm {
        assert!(
            relative(norm, checked) < 1e-6,
            "{tag}: efficient H∞ {info:?}: closed loop {norm}, checked_norm {checked}"
        );
    }
}

/// One random design and the state coordinates it is also solved in.
struct Case {
    k: usize,
    design: Value,
    coordinates: &'static str,
    transform: Matrix,
}

/// The first `designs` cases of the committed seed (generated in order, so case k is the
/// same whatever is run), or case `only` alone.
fn cases(designs: usize, only: Option<usize>) -> Vec<Case> {
    let mut rng = SplitMix64::new(20_261_217);
    let mut cases = Vec::new();
    for k in 0..designs {
        let design = random_design(&mut rng);
        let ng = design["plant"]["A"].as_array().unwrap().len();
        let (coordinates, transform) = coordinates(&mut rng, ng, k);
        if only.is_none_or(|o| o == k) {
            cases.push(Case { k, design, coordinates, transform });
        }
    }
    cases
}

/// Every check of one case, its disagreements folded into `worst`.
fn check(case: &Case, worst: &mut Worst) {
    let v = &case.design;
    let ng = v["plant"]["A"].as_array().unwrap().len();
    let preview = v["preview"].as_u64().unwrap();
    let tag = format!("design {} (ng {ng}, N {preview})", case.k);
    let small = preview <= 4 && ng <= 4;
    let h2 = check_h2(v, "output", &tag, worst);
    check_h2(v, "full", &tag, worst);
    let hinf_of = check_hinf(v, "output", &tag, small, worst);
    let hinf_fi = check_hinf(v, "full", &tag, small, worst);
    let w = transformed(v, &case.transform);
    let tag = format!("{tag} in coordinates {}", case.coordinates);
    let (_, h2_t) = synth(&w, "h2", "output", "efficient", None).unwrap_or_else(|e| panic!("{tag}: H2: {e}"));
    let err = relative_h2(h2_t.closed_loop_norm, h2);
    assert!(err < 1e-8, "{tag}: H2 {} vs {h2}", h2_t.closed_loop_norm);
    worst.h2_coordinates = worst.h2_coordinates.max(err);
    for (information, gamma) in [("output", hinf_of), ("full", hinf_fi)] {
        let (_, r) = synth(&w, "hinf", information, "efficient", None)
            .unwrap_or_else(|e| panic!("{tag}: H∞ {information}: {e}"));
        let checked = r.hinf.as_ref().unwrap().checked_norm;
        assert!(
            checked.is_none_or(|c| c <= r.closed_loop_norm * (1.0 + 1e-7)),
            "{tag}: H∞ {information}: the controller's closed loop {checked:?} is above γ = {}",
            r.closed_loop_norm
        );
        let err = relative(r.closed_loop_norm, gamma);
        assert!(err < 2.0 * GAMMA_RELATIVE_TOLERANCE, "{tag}: H∞ {information} γ {} vs {gamma}", r.closed_loop_norm);
        worst.hinf_coordinates = worst.hinf_coordinates.max(err);
    }
}

/// Checks the cases on every available core (cases taken in order from a shared counter;
/// a failing case panics its worker, which fails the test with the case's message).
fn run(cases: &[Case]) {
    let next = AtomicUsize::new(0);
    let workers = std::thread::available_parallelism().map_or(1, |n| n.get()).min(cases.len().max(1));
    let worst = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..workers)
            .map(|_| {
                scope.spawn(|| {
                    let mut worst = Worst::default();
                    while let Some(case) = cases.get(next.fetch_add(1, Ordering::Relaxed)) {
                        let start = Instant::now();
                        check(case, &mut worst);
                        let seconds = start.elapsed().as_secs_f64();
                        if seconds > 5.0 {
                            eprintln!("design {} took {seconds:.1} s", case.k);
                        }
                    }
                    worst
                })
            })
            .collect();
        let all: Vec<Worst> =
            handles.into_iter().map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e))).collect();
        all.into_iter().fold(Worst::default(), Worst::max)
    });
    eprintln!(
        "{} designs: worst relative disagreement H2 {:.2e}, H2 across coordinates {:.2e}, H∞ optimum across coordinates {:.2e}, brute-force H∞ search {:.2e}",
        cases.len(),
        worst.h2,
        worst.h2_coordinates,
        worst.hinf_coordinates,
        worst.hinf_search
    );
}

/// The default run, 500 designs, is part of the test command; see the module comment for
/// longer runs and for running one design alone (docs/numerics.md).
#[test]
fn efficient_and_brute_force_agree_on_random_designs() {
    let designs = match std::env::var("PREVIEW_CROSS_CHECK").as_deref() {
        Ok("long") => 4000,
        Ok(count) => count.parse().expect("PREVIEW_CROSS_CHECK is \"long\" or a number of designs"),
        Err(_) => 500,
    };
    let only = std::env::var("PREVIEW_CROSS_CHECK_ONLY")
        .ok()
        .map(|k| k.parse().expect("PREVIEW_CROSS_CHECK_ONLY is the number of one design"));
    let cases = cases(only.map_or(designs, |k: usize| designs.max(k + 1)), only);
    if only.is_some() {
        for case in &cases {
            eprintln!(
                "design {}: {}\nin coordinates {}: {}",
                case.k,
                case.design,
                case.coordinates,
                transformed(&case.design, &case.transform)
            );
        }
    }
    run(&cases);
}

/// The optima do not depend on the units of u and y (`io_scaled`, 24 decades apart), on
/// the first 100 designs of the committed seed: H2 to 1e-8 (efficient and brute force),
/// the efficient H∞ optima to twice the search tolerance. Without the syntheses' working
/// units (design/units.rs) most of these designs fail the rank tests of (A2) and (A5).
#[test]
fn optima_do_not_depend_on_the_units_of_u_and_y() {
    let mut rng = SplitMix64::new(20_261_218);
    for case in cases(100, None) {
        let v = &case.design;
        let w = io_scaled(v, &mut rng);
        let tag = format!("design {} with u and y in other units", case.k);
        let norm_by = |method: &str, d: &Value, norm: &str, information: &str| {
            synth(d, norm, information, method, None)
                .unwrap_or_else(|e| panic!("{tag}: {method} {norm} {information}: {e}"))
                .1
                .closed_loop_norm
        };
        let norm = |d: &Value, norm: &str, information: &str| norm_by("efficient", d, norm, information);
        let (h2, h2_scaled) = (norm(v, "h2", "output"), norm(&w, "h2", "output"));
        assert!(relative_h2(h2_scaled, h2) < 1e-8, "{tag}: H2 {h2_scaled} vs {h2}");
        let brute = norm_by("brute-force", &w, "h2", "output");
        assert!(relative_h2(brute, h2) < 1e-8, "{tag}: brute-force H2 {brute} vs {h2}");
        for information in ["output", "full"] {
            let (gamma, scaled) = (norm(v, "hinf", information), norm(&w, "hinf", information));
            assert!(
                relative(scaled, gamma) < 2.0 * GAMMA_RELATIVE_TOLERANCE,
                "{tag}: H∞ {information} γ {scaled} vs {gamma}"
            );
        }
    }
}
