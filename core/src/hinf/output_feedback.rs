//! Efficient H∞ output-feedback preview synthesis (thesis §6.3.2–§6.3.3, Algorithm 6.2):
//! the ng-sized estimation DARE (6.76) of Lemma 6.13, the coupling test
//! ρ(Xgg·Yg) < γ², and the low-order central controller K̄ (6.79) fed by
//! `[y; r(k−N); …; r(k)]`.
//!
//! With Y = diag(Yg, 0) (Lemma 6.13), Z = Y(I − γ⁻²XY)⁻¹ = diag(Zg, 0) and
//! Zg = Yg(I − γ⁻²XggYg)⁻¹, the central controller (6.75) only needs the rows of the
//! augmented data that carry x_g, u and the measurement, each of width n = ng + N·lr + nr,
//! and plant-sized products. Writing Ĉ1 = V12⁻¹Ct1 = R̄3⁻¹(L̄2 − R̄2∇⁻¹L∇) and
//! Ŝ2 = V12⁻¹St2, the factors V12 and V21 of (6.75) cancel (V21⁻¹V21⁻ᵀ = −γ²∇⁻¹):
//!
//! ```text
//! Ct2  = C2 − D21∇⁻¹L∇                      At_g = A_g − B1_g∇⁻¹L∇   (x_g rows)
//! Mt2g = −γ²B1_g∇⁻¹D21' + At_g Zg Ct2_g'    (6.83)
//! Ŝ2   = −γ²R̄3⁻¹R̄2∇⁻¹D21' + Ĉ1_g Zg Ct2_g'
//! St3  = −γ²D21∇⁻¹D21' + Ct2_g Zg Ct2_g'
//! AK_g = At_g + B2g Ŝ2 St3⁻¹ Ct2 − B2g Ĉ1 − Mt2g St3⁻¹ Ct2      (6.80)–(6.81)
//! BK_g = Mt2g St3⁻¹ − B2g Ŝ2 St3⁻¹                               (6.82)
//! CK   = −Ĉ1 + Ŝ2 St3⁻¹ Ct2,   DK = −Ŝ2 St3⁻¹
//! ```
//!
//! (`_g` on a right factor: its first ng columns.) By Lemma 6.14 the remaining rows of the
//! controller reproduce the delay line and Wr⁻¹ exactly, so the columns of AK_g and CK
//! that act on x_p are fed by the measured r(k−N) … r(k−1) instead (6.79).

use super::full_information::{Existence, Failure, PreviewData, existence, l_bar};
use super::reduction::{DareData, Recursion};
use crate::error::{Assumption, Error, Result};
use crate::linalg::balance::{congruence_down, congruence_up};
use crate::linalg::{Lu, Matrix, block, eye, hstack, spectral_radius, sub, symmetric_eigenvalues, vstack, zeros};
use crate::lti::StateSpace;
use crate::preview::PreviewProblem;
use crate::regulator::check_assumptions;
use crate::riccati::{DareSolution, SolutionReport};
use faer::Scale;

/// Relative tolerance of Yg ≥ 0: the smallest eigenvalue may be this × (max|Yg| +
/// max|B1gw B1gw'|) below 0 (a Yg that is zero up to rounding, as when w can be
/// reconstructed from y, passes).
const NONNEGATIVITY_TOLERANCE: f64 = 1e-9;

/// The name of the estimation DARE in errors and reports.
const ESTIMATION_DARE: &str = "H∞ estimation DARE (6.76)";

/// The solution of the estimation DARE (6.76) at a level γ.
#[derive(Debug, Clone)]
pub struct Estimation {
    /// The stabilising, feasible, non-negative Yg (ng×ng), in G's own coordinates.
    pub yg: Matrix,
    /// The equation (on G's balanced partitions) and its solution there, for
    /// [`Estimation::report`].
    equation: DareData,
    solution: DareSolution,
}

impl Estimation {
    /// The estimation DARE's diagnostics and condition estimate.
    pub fn report(&self) -> SolutionReport {
        self.equation.dare().report(ESTIMATION_DARE, &self.solution)
    }
}

/// A level γ that passed Algorithm 6.2.
#[derive(Debug, Clone)]
pub struct OutputFeedbackExistence {
    pub full_information: Existence,
    pub estimation: Estimation,
    /// ρ(Xgg·Yg) < γ².
    pub spectral_radius_xy: f64,
}

/// Checks (A4)–(A6) on G's non-previewable channel (equivalent to them on the augmented
/// plant: the delay line and Wr are stable, and r(k) is measured through the invertible Dr).
pub fn check_output_feedback_assumptions(problem: &PreviewProblem, data: &PreviewData) -> Result<()> {
    let p = &data.parts;
    let plant = p.disturbance_plant(problem.g.domain)?;
    check_assumptions(&plant, &[Assumption::A4, Assumption::A5, Assumption::A6])
}

/// The estimation DARE (6.76) of Lemma 6.13, `Yg = D(Ag', Cg', B1gw B1gw', Sg, Mg'; Yg)`,
/// with Cg = [C1g; C2g], Mg = B1gw[D11gw', D21gw'], Sg = DgDg' − diag(γ²I_p, 0),
/// Dg = [D11gw; D21gw]; stabilising, feasible and non-negative, or why not.
pub fn estimation(data: &PreviewData, gamma: f64) -> Result<std::result::Result<Estimation, Failure>> {
    let p = &data.parts;
    let (pz, q) = (p.c1g.nrows(), p.c2g.nrows());
    let at = p.ag.transpose().to_owned();
    let ct = vstack(&[&p.c1g, &p.c2g]).transpose().to_owned();
    let dg = vstack(&[&p.d11gw, &p.d21gw]);
    let qy = &p.b1gw * p.b1gw.transpose();
    let s = &dg * dg.transpose() - super::reduction::gamma_block(pz, q, gamma);
    let mt = &dg * p.b1gw.transpose();
    let equation = DareData { a: at, b: ct, q: qy, r: s, l: mt };
    let sol = match equation.dare().solve(ESTIMATION_DARE) {
        Ok(sol) => sol,
        Err(Error::Riccati { failure, .. }) => return Ok(Err(Failure::FilterRiccati(failure))),
        Err(other) => {
            return Ok(Err(Failure::Singular { detail: other.to_string() }));
        }
    };
    let ev = symmetric_eigenvalues(&sol.x)?;
    let min = ev.first().copied().unwrap_or(0.0);
    if min < -NONNEGATIVITY_TOLERANCE * (crate::linalg::max_abs(&sol.x) + crate::linalg::max_abs(&equation.q)) {
        return Ok(Err(Failure::FilterNotNonnegative { min_eigenvalue: min }));
    }
    let nabla = match sol.nabla(pz) {
        Ok(n) => n,
        Err(e) => {
            return Ok(Err(Failure::Singular { detail: e.to_string() }));
        }
    };
    let max = symmetric_eigenvalues(&nabla)?.last().copied().unwrap_or(f64::NEG_INFINITY);
    if max >= 0.0 {
        return Ok(Err(Failure::FilterNotFeasible { max_eigenvalue: max }));
    }
    // A covariance of x̃_g = D⁻¹x_g: Yg = D·Ỹg·D.
    Ok(Ok(Estimation { yg: congruence_up(&sol.x, &data.scaling), equation, solution: sol }))
}

/// Algorithm 6.2 at the recursion's γ: the full-information test (Lemma 6.9), Yg
/// (Lemma 6.13) and ρ(Xgg·Yg) < γ².
pub fn output_feedback_existence(
    data: &PreviewData,
    rec: &mut Recursion,
    n: usize,
) -> Result<std::result::Result<OutputFeedbackExistence, Failure>> {
    let gamma = rec.gamma;
    let estimation = match estimation(data, gamma)? {
        Ok(e) => e,
        Err(f) => return Ok(Err(f)),
    };
    let fi = match existence(data, rec, n)? {
        Ok(e) => e,
        Err(f) => return Ok(Err(f)),
    };
    let rho = spectral_radius(&(&fi.xgg * &estimation.yg))?;
    if rho >= gamma * gamma {
        return Ok(Err(Failure::Coupling { spectral_radius: rho, gamma_squared: gamma * gamma }));
    }
    Ok(Ok(OutputFeedbackExistence { full_information: fi, estimation, spectral_radius_xy: rho }))
}

/// The rows of the augmented plant that the controller formulae need, each of width
/// n = ng + N·lr + nr (state order `[x_g; r(k−N) … r(k−1); x_r]`).
struct OuterRows {
    /// [Ag, B1gr·Cd1] (ng × n).
    ag: Matrix,
    /// [B1gr·Dd1, B1gw] (ng × (lr+lw)).
    b1g: Matrix,
    /// C2 = [C2g, D21gr·Cd1; 0, Cd2] ((q+lr) × n).
    c2: Matrix,
    /// D21 = [D21gr·Dd1, D21gw; Dr, 0] ((q+lr) × (lr+lw)).
    d21: Matrix,
}

fn outer_rows(data: &PreviewData, n: usize) -> OuterRows {
    let p = &data.parts;
    let s = data.sizes;
    let (ng, lr, nr) = (s.ng, s.lr, data.wr.a.nrows());
    // Cd1 (lr × (N·lr + nr)) and Dd1: r(k−N) from the delayed-reference state.
    let (cd1, dd1) = if n == 0 {
        (data.wr.c.clone(), data.wr.d.clone())
    } else {
        (hstack(&[&eye(lr), &zeros(lr, (n - 1) * lr + nr)]), zeros(lr, lr))
    };
    let cd2 = hstack(&[&zeros(lr, n * lr), &data.wr.c]);
    OuterRows {
        ag: hstack(&[&p.ag, &(&p.b1gr * &cd1)]),
        b1g: hstack(&[&(&p.b1gr * &dd1), &p.b1gw]),
        c2: block(&[&[&p.c2g, &(&p.d21gr * &cd1)], &[&zeros(lr, ng), &cd2]]),
        d21: block(&[&[&(&p.d21gr * &dd1), &p.d21gw], &[&data.wr.d, &zeros(lr, s.lw)]]),
    }
}

/// The low-order central controller K̄ of (6.79): state [x̂_g; x̂_r] (x̂_g in the
/// balanced coordinates of [`PreviewData::parts`]), inputs
/// `[y; r(k−N); …; r(k)]`, output u, with G's D22 restored.
pub fn low_order_controller(
    problem: &PreviewProblem,
    data: &PreviewData,
    rec: &Recursion,
    e: &OutputFeedbackExistence,
) -> Result<StateSpace> {
    let s = data.sizes;
    let (ng, m, l) = (s.ng, s.m, s.lr + s.lw);
    let fi = &e.full_information;
    let gamma = fi.gamma;
    let g2 = gamma * gamma;
    let n = rec.len();
    let rows = outer_rows(data, n);
    let width = rows.ag.ncols();
    let lb = l_bar(data, rec, fi)?;
    let rb = &fi.reduced.r_bar;
    let (r2, r3) = (sub(rb, l, 0, m, l), sub(rb, l, l, m, m));
    let (l1, l2) = (sub(&lb, 0, 0, l, width), sub(&lb, l, 0, m, width));
    let r3_lu = Lu::new(&r3, "the control weighting of the controller (R̄3 in (6.75))")?;
    let r3_r2 = r3_lu.solve(&r2);
    let l_nabla = &l1 - r3_r2.transpose() * &l2;
    let nabla_lu = Lu::new(&fi.nabla, "the disturbance weighting of the controller (∇ in (6.75))")?;
    let nabla_l = nabla_lu.solve(&l_nabla);
    let nabla_d21t = nabla_lu.solve(&rows.d21.transpose().to_owned());
    // In the balanced coordinates of `data.parts`: X̃gg = D·Xgg·D, Ỹg = D⁻¹·Yg·D⁻¹.
    let xgg = congruence_up(&fi.xgg, &data.scaling);
    let yg = congruence_down(&e.estimation.yg, &data.scaling);
    let zg = &yg
        * Lu::new(&(eye(ng) - Scale(1.0 / g2) * &xgg * &yg), "the coupling of control and estimation (I − γ⁻²XggYg)")?
            .inverse();
    let at_g = &rows.ag - &rows.b1g * &nabla_l;
    let c1_hat = r3_lu.solve(&(&l2 - &r2 * &nabla_l));
    let ct2 = &rows.c2 - &rows.d21 * &nabla_l;
    let first = |m: &Matrix| sub(m, 0, 0, m.nrows(), ng);
    let ct2_g = first(&ct2);
    let mt2g = Scale(-g2) * (&rows.b1g * &nabla_d21t) + first(&at_g) * &zg * ct2_g.transpose();
    let s2_hat = Scale(-g2) * (&r3_r2 * &nabla_d21t) + first(&c1_hat) * &zg * ct2_g.transpose();
    let st3 = Scale(-g2) * (&rows.d21 * &nabla_d21t) + &ct2_g * &zg * ct2_g.transpose();
    let st3_lu = Lu::new(&st3, "the measurement weighting of the controller (St3 in (6.75))")?;
    let mt2_st3 = st3_lu.solve_right(&mt2g);
    let s2_st3 = st3_lu.solve_right(&s2_hat);
    let b2g = &data.parts.b2g;
    let ak_g = &at_g + b2g * &s2_st3 * &ct2 - b2g * &c1_hat - &mt2_st3 * &ct2;
    let bk_g = &mt2_st3 - b2g * &s2_st3;
    let ck = &s2_st3 * &ct2 - &c1_hat;
    let dk = -s2_st3;
    assemble(problem, data, n, &ak_g, &bk_g, &ck, &dk)
}

/// K̄ of (6.79) from the x_g rows of the full-order controller and its output row.
fn assemble(
    problem: &PreviewProblem,
    data: &PreviewData,
    n: usize,
    ak_g: &Matrix,
    bk_g: &Matrix,
    ck: &Matrix,
    dk: &Matrix,
) -> Result<StateSpace> {
    let s = data.sizes;
    let (ng, lr, m) = (s.ng, s.lr, s.m);
    let q = data.parts.c2g.nrows();
    let wr = &data.wr;
    let nr = wr.a.nrows();
    let np = n * lr;
    let dr_lu = Lu::new(&wr.d, "the feedthrough of Wr, which the controller inverts (Dr)")?;
    let br_dr = dr_lu.solve_right(&wr.b);
    let ar_inv = &wr.a - &br_dr * &wr.c;
    let cols = |mat: &Matrix, c0: usize, nc: usize| sub(mat, 0, c0, mat.nrows(), nc);
    let (akgg, akgp, akgr) = (cols(ak_g, 0, ng), cols(ak_g, ng, np), cols(ak_g, ng + np, nr));
    let (ckg, ckp, ckr) = (cols(ck, 0, ng), cols(ck, ng, np), cols(ck, ng + np, nr));
    let (bkgy, bkgr) = (cols(bk_g, 0, q), cols(bk_g, q, lr));
    let (dky, dkr) = (cols(dk, 0, q), cols(dk, q, lr));
    let a = block(&[&[&akgg, &akgr], &[&zeros(nr, ng), &ar_inv]]);
    let b = block(&[&[&bkgy, &akgp, &bkgr], &[&zeros(nr, q), &zeros(nr, np), &br_dr]]);
    let c = hstack(&[&ckg, &ckr]);
    let d = hstack(&[&dky, &ckp, &dkr]);
    let k = StateSpace::named("low-order H∞ preview controller (6.79)", a, b, c, d, problem.g.domain)?;
    let d22 = vstack(&[&data.parts.d22g, &zeros(np + lr, m)]);
    crate::regulator::absorb_d22(k, &d22)
}
