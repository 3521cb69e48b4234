//! H∞ generalised regulators at a given level γ: full information (thesis §6.2.1,
//! eqs. 6.1–6.5) and the output-feedback central controller (thesis §6.3.1, eqs.
//! 6.74–6.75), after Green & Limebeer (1995), discrete time.
//!
//! Each synthesis returns `Ok(Err(Infeasibility))` when γ is not achievable, naming the
//! existence condition that failed, so that the γ search can use the verdict; `Err(_)`
//! is kept for bad input (γ not positive, an assumption failing, dimensions).

use std::fmt;

use super::assumptions::{FULL_INFORMATION_ASSUMPTIONS, OUTPUT_FEEDBACK_ASSUMPTIONS, check_balanced_assumptions};
use super::connect::absorb_d22;
use super::{FullInformationGain, GeneralisedPlant, estimator_in_original};
use crate::error::{Error, Result, RiccatiFailure};
use crate::linalg::balance::{congruence_down, congruence_up, unscale_columns};
use crate::linalg::{
    Lu, Matrix, block, block_diag, eye, hstack, inverse, max_abs, spectral_radius, sub, symmetric_eigenvalues,
    transpose, vstack, zeros,
};
use crate::lti::StateSpace;
use crate::riccati::{Dare, DareSolution, SolutionReport};
use faer::Scale;

/// The name of the control DARE (6.1) in errors and reports.
const HINF_CONTROL_DARE: &str = "H∞ control DARE (6.1)";
/// The name of the filtering DARE (6.74) in errors and reports.
const HINF_FILTERING_DARE: &str = "H∞ filtering DARE (6.74)";

/// Relative tolerance of the non-negativity tests X ≥ 0 (6.2) and Y ≥ 0: the smallest
/// eigenvalue may be as low as −this × the largest entry (rounding of a singular X).
pub const NONNEGATIVITY_TOLERANCE: f64 = 1e-9;

/// Which existence condition of the H∞ regulator fails at a given γ.
#[derive(Debug, Clone, PartialEq)]
pub enum Infeasibility {
    /// The control DARE (6.1) has no stabilising solution (6.3).
    ControlRiccati(RiccatiFailure),
    /// X ≥ 0 (6.2) fails.
    ControlNotNonnegative { min_eigenvalue: f64 },
    /// ∇ < 0 (6.4) fails.
    ControlNotFeasible { max_eigenvalue: f64 },
    /// The filtering DARE (6.74) has no stabilising solution.
    FilterRiccati(RiccatiFailure),
    /// Y ≥ 0 fails.
    FilterNotNonnegative { min_eigenvalue: f64 },
    /// S̄1 − S̄2 S̄3⁻¹ S̄2' < 0 fails.
    FilterNotFeasible { max_eigenvalue: f64 },
    /// The coupling condition ρ(XY) < γ² fails.
    Coupling { spectral_radius: f64, gamma_squared: f64 },
}

impl fmt::Display for Infeasibility {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Infeasibility::ControlRiccati(e) => write!(f, "the control DARE (6.1) has no stabilising solution: {e}"),
            Infeasibility::ControlNotNonnegative { min_eigenvalue } => {
                write!(f, "X ≥ 0 (6.2) fails (smallest eigenvalue {min_eigenvalue:.6e})")
            }
            Infeasibility::ControlNotFeasible { max_eigenvalue } => {
                write!(f, "∇ < 0 (6.4) fails (largest eigenvalue {max_eigenvalue:.6e})")
            }
            Infeasibility::FilterRiccati(e) => write!(f, "the filtering DARE (6.74) has no stabilising solution: {e}"),
            Infeasibility::FilterNotNonnegative { min_eigenvalue } => {
                write!(f, "Y ≥ 0 fails for (6.74) (smallest eigenvalue {min_eigenvalue:.6e})")
            }
            Infeasibility::FilterNotFeasible { max_eigenvalue } => {
                write!(f, "S̄1 − S̄2 S̄3⁻¹ S̄2' < 0 fails for (6.74) (largest eigenvalue {max_eigenvalue:.6e})")
            }
            Infeasibility::Coupling { spectral_radius, gamma_squared } => {
                write!(f, "ρ(XY) = {spectral_radius:.6e} is not below γ² = {gamma_squared:.6e}")
            }
        }
    }
}

impl Infeasibility {
    /// Whether this is a verdict on γ rather than a failure of the Riccati solvers
    /// ([`RiccatiFailure::decides_existence`]), after which γ must be moved and tried
    /// again.
    pub fn is_verdict(&self) -> bool {
        match self {
            Infeasibility::ControlRiccati(f) | Infeasibility::FilterRiccati(f) => f.decides_existence(),
            _ => true,
        }
    }

    /// The verdict as the crate's [`Error::GammaTooLow`] for level `gamma`.
    pub fn into_error(self, gamma: f64) -> Error {
        Error::GammaTooLow { gamma, achievable: None, detail: self.to_string() }
    }
}

/// An H∞ full-information controller at level γ (thesis §6.2.1).
#[derive(Debug, Clone)]
pub struct HinfFullInformation {
    pub gamma: f64,
    /// u = −R̄3⁻¹(L̄2 x + R̄2 w), eq. (6.5).
    pub gain: FullInformationGain,
    /// The stabilising, feasible, non-negative solution X of (6.1).
    pub x: Matrix,
    /// R̄ = R + B'XB, partitioned [R̄1, R̄2'; R̄2, R̄3] after the nw disturbance channels.
    pub r_bar: Matrix,
    /// L̄ = L + B'XA = [L̄1; L̄2].
    pub l_bar: Matrix,
    /// ∇ = R̄1 − R̄2'R̄3⁻¹R̄2 < 0, eq. (6.4).
    pub nabla: Matrix,
    /// The control DARE's diagnostics and condition estimate (on the balanced plant).
    pub riccati: SolutionReport,
}

/// The H∞ full-information controller at level `gamma` for the FI variant of `p`
/// (thesis §6.2.1; only A, B1, B2, C1, D11, D12 are used). Checks (A1)–(A3).
///
/// With B = [B1, B2], Q = C1'C1, L = [D11, D12]'C1 and
/// R = [D11, D12]'[D11, D12] − diag(γ²I, 0), a controller with ‖Fl(P_FI, K)‖∞ < γ exists
/// iff X = D(A, B, Q, R, L; X) (6.1) has a solution with X ≥ 0 (6.2), A − BR̄⁻¹L̄ stable
/// (6.3) and ∇ < 0 (6.4); then K = −R̄3⁻¹[L̄2, R̄2] (6.5).
pub fn hinf_full_information(p: &GeneralisedPlant, gamma: f64) -> Result<Result<HinfFullInformation, Infeasibility>> {
    validate_gamma(gamma)?;
    let (balanced, d) = p.balanced();
    check_balanced_assumptions(&balanced, &FULL_INFORMATION_ASSUMPTIONS)?;
    Ok(full_information_at(&balanced, gamma)?.map(|design| design.in_original(&d)))
}

impl HinfFullInformation {
    /// The design for the balanced coordinates of [`GeneralisedPlant::balanced`]
    /// (scaling `d`) as one for P's own: F_x·D⁻¹, D⁻¹XD⁻¹ and L̄·D⁻¹ (R̄ and ∇ do not
    /// change).
    pub(super) fn in_original(self, d: &[f64]) -> Self {
        HinfFullInformation {
            gain: self.gain.in_original(d),
            x: congruence_down(&self.x, d),
            l_bar: unscale_columns(&self.l_bar, d),
            ..self
        }
    }
}

/// [`hinf_full_information`] once γ and the assumptions are known to be valid.
pub(super) fn full_information_at(
    p: &GeneralisedPlant,
    gamma: f64,
) -> Result<Result<HinfFullInformation, Infeasibility>> {
    let (nw, nu, n) = (p.nw(), p.nu(), p.order());
    let (a, c1) = (p.a(), p.c1());
    let b = hstack(&[&p.b1(), &p.b2()]);
    let d1 = hstack(&[&p.d11(), &p.d12()]);
    let q = c1.transpose() * &c1;
    let l = d1.transpose() * &c1;
    let r = d1.transpose() * &d1 - gamma_block(nw, nu, gamma);
    let dare = Dare { a: &a, b: &b, q: &q, r: &r, l: &l };
    let sol = match dare.solve(HINF_CONTROL_DARE) {
        Ok(sol) => sol,
        Err(e) => return Ok(Err(Infeasibility::ControlRiccati(riccati_failure(e)))),
    };
    if let Some(min_eigenvalue) = negative_eigenvalue(&sol.x, &q)? {
        return Ok(Err(Infeasibility::ControlNotNonnegative { min_eigenvalue }));
    }
    let nabla = match sol.nabla(nw) {
        Ok(nabla) => nabla,
        Err(e) => return Ok(Err(Infeasibility::ControlRiccati(riccati_failure(e)))),
    };
    let max_eigenvalue = symmetric_eigenvalues(&nabla)?.last().copied().unwrap_or(f64::NEG_INFINITY);
    if max_eigenvalue >= 0.0 {
        return Ok(Err(Infeasibility::ControlNotFeasible { max_eigenvalue }));
    }
    let r3 = Lu::new(&sub(&sol.r_bar, nw, nw, nu, nu), "R̄3 in (6.5)")?;
    let fx = -r3.solve(&sub(&sol.l_bar, nw, 0, nu, n));
    let fw = -r3.solve(&sub(&sol.r_bar, nw, 0, nu, nw));
    let riccati = dare.report(HINF_CONTROL_DARE, &sol);
    let DareSolution { x, r_bar, l_bar, .. } = sol;
    Ok(Ok(HinfFullInformation { gamma, gain: FullInformationGain { fx, fw }, x, r_bar, l_bar, nabla, riccati }))
}

/// An H∞ output-feedback central controller at level γ (thesis §6.3.1).
#[derive(Debug, Clone)]
pub struct HinfOutputFeedback {
    pub gamma: f64,
    /// The central controller (6.75), u = K y, with D22 restored when non-zero.
    pub controller: StateSpace,
    /// The full-information part (X, R̄, L̄, ∇).
    pub full_information: HinfFullInformation,
    /// The stabilising, feasible, non-negative solution Y of (6.74).
    pub y: Matrix,
    /// ρ(XY), below γ².
    pub spectral_radius_xy: f64,
    /// The filtering DARE's diagnostics and condition estimate (on the balanced plant).
    pub filter_riccati: SolutionReport,
}

/// The H∞ output-feedback central controller at level `gamma` (thesis §6.3.1, Green &
/// Limebeer 1995). Checks (A1)–(A6).
///
/// A controller with ‖Fl(P, K)‖∞ < γ exists iff X of (6.1) is stabilising, feasible and
/// non-negative, Y of (6.74) is too, and ρ(XY) < γ². Y solves
/// `Y = AYA' − M̄S̄⁻¹M̄' + B1B1'` with C = [C1; C2], M = B1[D11', D21'],
/// S = [D11; D21][D11; D21]' − diag(γ²I, 0), M̄ = M + AYC', S̄ = S + CYC': the dual DARE
/// `D(A', C', B1B1', S, M'; Y)`. The controller is (6.75) as printed, built from
/// Z = Y(I − γ⁻²XY)⁻¹, L∇ = L̄1 − R̄2'R̄3⁻¹L̄2, V12'V12 = R̄3, V21'V21 = −γ⁻²∇ and the
/// transformed plant
///
/// ```text
/// At  = A − B1∇⁻¹L∇             B̃t = [B1V21⁻¹, 0]
/// Ct1 = V12R̄3⁻¹(L̄2 − R̄2∇⁻¹L∇)   D̃t = [V12R̄3⁻¹R̄2V21⁻¹, I; D21V21⁻¹, 0]
/// Ct2 = C2 − D21∇⁻¹L∇           Ĵ  = diag(I, −γ²I)
/// Mt = B̃tĴD̃t' + AtZCt' = [Mt1, Mt2],   St = D̃tĴD̃t' + CtZCt' = [St1, St2; St2', St3]
/// AK = At + B2V12⁻¹St2St3⁻¹Ct2 − B2V12⁻¹Ct1 − Mt2St3⁻¹Ct2
/// BK = Mt2St3⁻¹ − B2V12⁻¹St2St3⁻¹
/// CK = −V12⁻¹Ct1 + V12⁻¹St2St3⁻¹Ct2
/// DK = −V12⁻¹St2St3⁻¹
/// ```
///
/// This is an estimator x̂⁺ = At x̂ + B2 u + Mt2St3⁻¹(y − Ct2 x̂) with
/// u = −V12⁻¹[Ct1 x̂ + St2St3⁻¹(y − Ct2 x̂)], the central estimate of the transformed
/// cost signal (Green & Limebeer's discrete central controller).
pub fn hinf_output_feedback(p: &GeneralisedPlant, gamma: f64) -> Result<Result<HinfOutputFeedback, Infeasibility>> {
    validate_gamma(gamma)?;
    let (balanced, d) = p.balanced();
    check_balanced_assumptions(&balanced, &OUTPUT_FEEDBACK_ASSUMPTIONS)?;
    Ok(output_feedback_at(&balanced, gamma)?.map(|design| design.in_original(&d)))
}

impl HinfOutputFeedback {
    /// The design for the balanced coordinates of [`GeneralisedPlant::balanced`]
    /// (scaling `d`) as one for P's own: the controller's estimate of x̃ becomes one of
    /// x, and Y = DỸD (ρ(XY) does not change).
    pub(super) fn in_original(self, d: &[f64]) -> Self {
        HinfOutputFeedback {
            controller: estimator_in_original(self.controller, d),
            full_information: self.full_information.in_original(d),
            y: congruence_up(&self.y, d),
            ..self
        }
    }
}

/// [`hinf_output_feedback`] once γ and the assumptions are known to be valid.
pub(super) fn output_feedback_at(
    p: &GeneralisedPlant,
    gamma: f64,
) -> Result<Result<HinfOutputFeedback, Infeasibility>> {
    let fi = match full_information_at(p, gamma)? {
        Ok(fi) => fi,
        Err(why) => return Ok(Err(why)),
    };
    let (y, filter_riccati) = match filter_riccati(p, gamma)? {
        Ok(sol) => sol,
        Err(why) => return Ok(Err(why)),
    };
    let rho = spectral_radius(&(&fi.x * &y))?;
    let gamma_squared = gamma * gamma;
    if rho >= gamma_squared {
        return Ok(Err(Infeasibility::Coupling { spectral_radius: rho, gamma_squared }));
    }
    let k0 = central_controller(p, &fi, &y)?;
    let controller = absorb_d22(k0, &p.d22())?;
    Ok(Ok(HinfOutputFeedback { gamma, controller, full_information: fi, y, spectral_radius_xy: rho, filter_riccati }))
}

/// The stabilising, feasible, non-negative Y of (6.74), or why there is none.
fn filter_riccati(p: &GeneralisedPlant, gamma: f64) -> Result<Result<(Matrix, SolutionReport), Infeasibility>> {
    let (at, b1) = (transpose(&p.a()), p.b1());
    let ct = transpose(&vstack(&[&p.c1(), &p.c2()]));
    let d = vstack(&[&p.d11(), &p.d21()]);
    let q = &b1 * b1.transpose();
    let s = &d * d.transpose() - gamma_block(p.nz(), p.ny(), gamma);
    let m_t = &d * b1.transpose();
    let dare = Dare { a: &at, b: &ct, q: &q, r: &s, l: &m_t };
    let sol = match dare.solve(HINF_FILTERING_DARE) {
        Ok(sol) => sol,
        Err(e) => return Ok(Err(Infeasibility::FilterRiccati(riccati_failure(e)))),
    };
    if let Some(min_eigenvalue) = negative_eigenvalue(&sol.x, &q)? {
        return Ok(Err(Infeasibility::FilterNotNonnegative { min_eigenvalue }));
    }
    let nabla = match sol.nabla(p.nz()) {
        Ok(nabla) => nabla,
        Err(e) => return Ok(Err(Infeasibility::FilterRiccati(riccati_failure(e)))),
    };
    let max_eigenvalue = symmetric_eigenvalues(&nabla)?.last().copied().unwrap_or(f64::NEG_INFINITY);
    if max_eigenvalue >= 0.0 {
        return Ok(Err(Infeasibility::FilterNotFeasible { max_eigenvalue }));
    }
    let report = dare.report(HINF_FILTERING_DARE, &sol);
    Ok(Ok((sol.x, report)))
}

/// The central controller (6.75) for D22 = 0 (see [`hinf_output_feedback`]).
fn central_controller(p: &GeneralisedPlant, fi: &HinfFullInformation, y: &Matrix) -> Result<StateSpace> {
    let (n, l, m, q, gamma) = (p.order(), p.nw(), p.nu(), p.ny(), fi.gamma);
    let (a, b1, b2, c2, d21) = (p.a(), p.b1(), p.b2(), p.c2(), p.d21());
    let (r2, r3) = (sub(&fi.r_bar, l, 0, m, l), sub(&fi.r_bar, l, l, m, m));
    let (l1, l2) = (sub(&fi.l_bar, 0, 0, l, n), sub(&fi.l_bar, l, 0, m, n));
    let r3_lu = Lu::new(&r3, "R̄3 in (6.75)")?;
    let l_nabla = &l1 - r2.transpose() * r3_lu.solve(&l2);
    let nabla_inv_l = Lu::new(&fi.nabla, "∇ in (6.75)")?.solve(&l_nabla);
    let v12 = upper_cholesky(&r3, "V12'V12 = R̄3")?;
    let v21_inv = inverse(&upper_cholesky(&(Scale(-1.0 / (gamma * gamma)) * &fi.nabla), "V21'V21 = −γ⁻²∇")?, "V21")?;
    let at = &a - &b1 * &nabla_inv_l;
    let bt = hstack(&[&(&b1 * &v21_inv), &zeros(n, m)]);
    let ct1 = &v12 * r3_lu.solve(&(&l2 - &r2 * &nabla_inv_l));
    let ct2 = &c2 - &d21 * &nabla_inv_l;
    let ct = vstack(&[&ct1, &ct2]);
    let dt = block(&[&[&(&v12 * r3_lu.solve(&r2) * &v21_inv), &eye(m)], &[&(&d21 * &v21_inv), &zeros(q, m)]]);
    let j = block_diag(&[&eye(l), &(Scale(-gamma * gamma) * eye(m))]);
    let z = y * inverse(&(eye(n) - Scale(1.0 / (gamma * gamma)) * &fi.x * y), "I − γ⁻²XY")?;
    let mt = &bt * &j * dt.transpose() + &at * &z * ct.transpose();
    let st = &dt * &j * dt.transpose() + &ct * &z * ct.transpose();
    let (mt2, st2, st3) = (sub(&mt, 0, m, n, q), sub(&st, 0, m, m, q), sub(&st, m, m, q, q));
    let st3_lu = Lu::new(&st3, "St3 in (6.75)")?;
    let v12_lu = Lu::new(&v12, "V12 in (6.75)")?;
    let v12_st2_st3 = v12_lu.solve(&st3_lu.solve_right(&st2));
    let v12_ct1 = v12_lu.solve(&ct1);
    let mt2_st3 = st3_lu.solve_right(&mt2);
    let ak = &at + &b2 * &v12_st2_st3 * &ct2 - &b2 * &v12_ct1 - &mt2_st3 * &ct2;
    let bk = &mt2_st3 - &b2 * &v12_st2_st3;
    let ck = &v12_st2_st3 * &ct2 - &v12_ct1;
    let dk = -v12_st2_st3;
    StateSpace::named("H∞ central controller", ak, bk, ck, dk, p.domain())
}

/// diag(γ²I_k, 0_m), the γ part of R in (6.1) and of S in (6.74).
fn gamma_block(k: usize, m: usize, gamma: f64) -> Matrix {
    block_diag(&[&(Scale(gamma * gamma) * eye(k)), &zeros(m, m)])
}

/// The smallest eigenvalue of `x` when it is below −[`NONNEGATIVITY_TOLERANCE`] times
/// the larger of max|x| and max|q| (the equation's constant term): a solution that is
/// zero up to rounding (a square, invertible D12 makes X ≈ 0) carries rounding errors
/// of the size of the equation's terms, not of its own entries.
fn negative_eigenvalue(x: &Matrix, q: &Matrix) -> Result<Option<f64>> {
    let min = symmetric_eigenvalues(x)?.first().copied().unwrap_or(0.0);
    Ok((min < -NONNEGATIVITY_TOLERANCE * max_abs(x).max(max_abs(q))).then_some(min))
}

/// V with V'V = `m` (upper-triangular Cholesky factor of a positive-definite `m`).
fn upper_cholesky(m: &Matrix, what: &str) -> Result<Matrix> {
    let llt = m
        .llt(faer::Side::Lower)
        .map_err(|e| Error::numerical(what, format!("the matrix is not positive definite ({e:?})")))?;
    Ok(llt.L().transpose().to_owned())
}

/// The failure of a DARE solve as a [`RiccatiFailure`] (a singular R or R̄, reported by
/// the solver as a numerical error, is a solver failure at this γ).
fn riccati_failure(e: Error) -> RiccatiFailure {
    match e {
        Error::Riccati { failure, .. } => failure,
        other => RiccatiFailure::SolverFailed { detail: other.to_string() },
    }
}

/// γ must be a positive finite number.
pub(crate) fn validate_gamma(gamma: f64) -> Result<()> {
    if gamma.is_finite() && gamma > 0.0 {
        Ok(())
    } else {
        Err(Error::input(
            "gamma",
            format!("γ = {gamma} is not a positive number"),
            "give a level γ > 0, or null for the optimum",
        ))
    }
}
