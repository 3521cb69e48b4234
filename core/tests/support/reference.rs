//! The reference data in `tests/data/`, the thesis' example designs built through the
//! JSON design schema, and the independent evaluations the tests compare against:
//! frequency responses by a direct complex solve, the H2 norm from a Gramian, the
//! closed-loop norm of a full-information gain, and the efficient controller K̄ with its
//! shift register as states.

use preview_core::design::{Controller, Design};
use preview_core::linalg::{Matrix, c64, from_row_slice, spectral_radius, sub, zeros};
use preview_core::lti::StateSpace;
use serde_json::{Value, json};

use super::plants::chapter8_plant;

/// A reference-data file from the repository's `tests/data/`, parsed.
pub fn data(name: &str) -> Value {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data").join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("reading {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("parsing {}: {e}", path.display()))
}

/// A wall clock in seconds for [`preview_core::design::synthesise`].
pub fn clock() -> impl Fn() -> f64 {
    let origin = std::time::Instant::now();
    move || origin.elapsed().as_secs_f64()
}

/// The rows of a matrix as JSON.
fn rows(m: &Matrix) -> Value {
    json!(preview_core::linalg::to_rows(m.as_ref()))
}

/// The thesis §1.2 design: G(Z) = (Z − cz)/(Z − cp) with state x⁺ = cp·x + u,
/// G·u = (cp − cz)·x + u; e = Φr − G·u; z = [e; ε·u]; Wr = 1; inputs `[r, u]`, no y.
/// `norm` is "h2" or "hinf", `information` "full" or "output" (output with no y is
/// the feedforward problem of Fig. 1.1).
pub fn siso_design(cz: f64, cp: f64, eps: f64, preview: usize, norm: &str, information: &str) -> Design {
    let v = json!({
        "Ts": 1.0,
        "plant": {
            "A": [[cp]], "B": [[0.0, 1.0]], "C": [[cz - cp], [0.0]], "D": [[1.0, -1.0], [0.0, eps]],
            "inputs": {"r": 1, "w": 0, "u": 1}, "outputs": {"z": 2, "y": 0}
        },
        "preview": preview, "norm": norm, "information": information, "method": "brute-force"
    });
    Design::from_value(&v).expect("the §1.2 design is valid")
}

/// ‖T[η_r; w]→z‖∞ of `design`'s augmented plant under a full-information controller
/// u = D·[x; η_r; w] as `preview synth` prints it (the LTI toolkit's norm, to 1e-9).
pub fn full_information_closed_loop_norm(design: &Design, k: &Controller) -> f64 {
    let Controller::FullInformation { d, .. } = k else { panic!("expected a full-information gain") };
    let p = design.to_problem().unwrap().augmented().unwrap();
    let gain = Matrix::from_fn(d.len(), d[0].len(), |i, j| d[i][j]);
    let n = p.a.nrows();
    let fx = gain.as_ref().subcols(0, n).to_owned();
    let fw = gain.as_ref().subcols(n, gain.ncols() - n).to_owned();
    let closed =
        StateSpace::new(&p.a + &p.b2 * &fx, &p.b1 + &p.b2 * &fw, &p.c1 + &p.d12 * &fx, &p.d11 + &p.d12 * &fw, p.domain)
            .unwrap();
    closed.hinf_norm(1e-9).unwrap().value
}

/// C(xI − A)⁻¹B + D at the complex point x.
pub fn response_matrix(s: &StateSpace, x: c64) -> faer::Mat<c64> {
    use faer::linalg::solvers::Solve;
    let n = s.order();
    let cx = |m: &Matrix| faer::Mat::<c64>::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0));
    let pencil = faer::Mat::<c64>::from_fn(n, n, |i, j| if i == j { x } else { c64::new(0.0, 0.0) }) - cx(&s.a);
    let sol = pencil.partial_piv_lu().solve(cx(&s.b));
    cx(&s.c) * sol + cx(&s.d)
}

/// The (1, 1) entry of [`response_matrix`]: the response of a SISO system.
pub fn siso_response(s: &StateSpace, x: c64) -> c64 {
    response_matrix(s, x)[(0, 0)]
}

/// The tracking-error weight of the Table 8.1 cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorWeight {
    /// We = 1000 (the "Unweighted" columns).
    Static1000,
    /// We = 100/(1 − Z) (the "We = 1/(Z−1)" columns, per docs/formulation.md).
    Integrator100,
}

impl ErrorWeight {
    /// The label used in `data/table_8_1.json`.
    pub fn from_label(label: &str) -> Self {
        match label {
            "1000" => ErrorWeight::Static1000,
            "100/(1-Z)" => ErrorWeight::Integrator100,
            other => panic!("unknown We label {other}"),
        }
    }

    /// Wz = diag(We, 1) as a design weight (JSON).
    fn wz(self) -> Value {
        match self {
            ErrorWeight::Static1000 => json!([[1000.0, 0.0], [0.0, 1.0]]),
            // 100/(1 − Z) = −100/(Z − 1): x⁺ = x + e, We·e = −100·x.
            ErrorWeight::Integrator100 => {
                json!({"A": [[1.0]], "B": [[1.0, 0.0]], "C": [[-100.0], [0.0]], "D": [[0.0, 0.0], [0.0, 1.0]]})
            }
        }
    }
}

/// The Table 8.1 design (Fig. 8.2, docs/formulation.md): Ĝ of (8.1) by exact Tustin at 1 ms,
/// plant inputs `[r, u]`, outputs z = [e; u] with e = Φr − Ĝu, Wz = diag(We, 1),
/// Wr = 1, full information, H2, brute force.
pub fn table81_design(we: ErrorWeight, preview: usize) -> Design {
    table81_design_with(&chapter8_plant(), we, preview)
}

/// [`table81_design`] with G given in any state coordinates (same transfer function).
pub fn table81_design_with(g: &StateSpace, we: ErrorWeight, preview: usize) -> Design {
    // [e; u] = [−Cg; 0]·x + [1, −Dg; 0, 1]·[r_d; u]
    let c = from_row_slice(2, 3, &[-g.c[(0, 0)], -g.c[(0, 1)], -g.c[(0, 2)], 0.0, 0.0, 0.0]);
    let d = from_row_slice(2, 2, &[1.0, -g.d[(0, 0)], 0.0, 1.0]);
    let b = preview_core::linalg::hstack(&[&Matrix::zeros(3, 1), &g.b]);
    let v = json!({
        "Ts": g.domain.sample_time().expect("a discrete plant"),
        "plant": {"A": rows(&g.a), "B": rows(&b), "C": rows(&c), "D": rows(&d),
                  "inputs": {"r": 1, "w": 0, "u": 1}, "outputs": {"z": 2, "y": 0}},
        "weights": {"Wz": we.wz()},
        "preview": preview, "norm": "h2", "information": "full", "method": "brute-force"
    });
    Design::from_value(&v).expect("the Table 8.1 design is valid")
}

/// K̄ of (4.42) (inputs [y; r(k−N); …; r(k)]) as a controller on [y; r(k)]: its shift
/// register r(k−N) … r(k−1) becomes N·lr extra states.
pub fn with_shift_register(kbar: &StateSpace, q: usize, lr: usize, n: usize) -> StateSpace {
    let (nk, np) = (kbar.order(), n * lr);
    let col = |mat: &Matrix, c0: usize, w: usize| sub(mat, 0, c0, mat.nrows(), w);
    let (by, bp, bnew) = (col(&kbar.b, 0, q), col(&kbar.b, q, np), col(&kbar.b, q + np, lr));
    let (dy, dp, dnew) = (col(&kbar.d, 0, q), col(&kbar.d, q, np), col(&kbar.d, q + np, lr));
    let ap = Matrix::from_fn(np, np, |i, j| if j == i + lr { 1.0 } else { 0.0 });
    let bpr = Matrix::from_fn(np, lr, |i, j| if i + lr == np + j { 1.0 } else { 0.0 });
    use preview_core::linalg::{block, hstack};
    let a = block(&[&[&kbar.a, &bp], &[&zeros(np, nk), &ap]]);
    let b = block(&[&[&by, &bnew], &[&zeros(np, q), &bpr]]);
    let c = hstack(&[&kbar.c, &dp]);
    let d = hstack(&[&dy, &dnew]);
    StateSpace::new(a, b, c, d, kbar.domain).unwrap()
}

/// ‖G‖₂ of a stable discrete system from the observability Gramian: Wo = A'WoA + C'C,
/// ‖G‖₂² = Tr{B'WoB + D'D} (thesis, Preliminaries eq. (2)). Panics unless A is stable.
pub fn h2_norm(sys: &StateSpace) -> f64 {
    use preview_core::linalg::transpose;
    assert!(spectral_radius(&sys.a).unwrap() < 1.0, "closed loop unstable");
    let wo = preview_core::riccati::solve_stein(&sys.a, &(transpose(&sys.c) * &sys.c), "Wo").unwrap().x;
    let t = transpose(&sys.d) * &sys.d + transpose(&sys.b) * wo * &sys.b;
    (0..t.nrows()).map(|i| t[(i, i)]).sum::<f64>().sqrt()
}
