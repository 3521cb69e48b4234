//! The lower linear fractional transformation Fl(P, K) (thesis, Notation) as a state
//! space, and the loop transformation that restores D22 ≠ 0 in a controller designed for
//! D22 = 0.
//!
//! (A general `lft` for the LTI toolkit is being written on the `lti-build` branch; this
//! module holds the closed-loop formula once for the regulator until the two are unified.)

use super::{FullInformationGain, GeneralizedPlant};
use crate::error::{Error, Result};
use crate::linalg::{Lu, Matrix, block, eye, hstack, sub, zeros};
use crate::lti::StateSpace;

/// The closed loop Fl(P, K) = P11 + P12 K (I − P22 K)⁻¹ P21 for u = K y, with state
/// ordered [x; ξ] (plant, then controller).
///
/// With E = (I − D_K D22)⁻¹, eliminating the algebraic loop gives
/// u = E [D_K C2, C_K, D_K D21]·[x; ξ; w] and y = [C2, 0, D21]·[x; ξ; w] + D22 u, from which
/// `[x⁺; ξ⁺] = [A, 0, B1; 0, A_K, 0]·[x; ξ; w] + [B2; 0] u + [0; B_K] y` and
/// `z = [C1, 0, D11]·[x; ξ; w] + D12 u`.
///
/// Fails when K's inputs and outputs do not match y and u, when K is not discrete, or
/// when I − D_K D22 is singular (the loop is not well posed).
pub fn closed_loop(p: &GeneralizedPlant, k: &StateSpace) -> Result<StateSpace> {
    if k.inputs() != p.ny() || k.outputs() != p.nu() {
        return Err(Error::dimension(
            "controller",
            format!("{} inputs (y) and {} outputs (u)", p.ny(), p.nu()),
            format!("{} inputs and {} outputs", k.inputs(), k.outputs()),
            "the controller maps the plant's measurements y to its controls u",
        ));
    }
    if !k.domain.is_discrete() {
        return Err(Error::input("controller", "the controller is continuous-time", "discretise it first"));
    }
    let (n, nk, nw) = (p.order(), k.order(), p.nw());
    let e = Lu::new(&(eye(p.nu()) - &k.d * p.d22()), "I − D_K·D22 (well-posedness of the loop)")?;
    let c2 = p.c2();
    let d21 = p.d21();
    let u_map = e.solve(&hstack(&[&(&k.d * &c2), &k.c, &(&k.d * &d21)]));
    let y_map = hstack(&[&c2, &zeros(p.ny(), nk), &d21]) + p.d22() * &u_map;
    let state_map = block(&[&[&p.a(), &zeros(n, nk), &p.b1()], &[&zeros(nk, n), &k.a, &zeros(nk, nw)]])
        + crate::linalg::vstack(&[&p.b2(), &zeros(nk, p.nu())]) * &u_map
        + crate::linalg::vstack(&[&zeros(n, p.ny()), &k.b]) * &y_map;
    let z_map = hstack(&[&p.c1(), &zeros(p.nz(), nk), &p.d11()]) + p.d12() * &u_map;
    let nx = n + nk;
    StateSpace::named(
        "closed loop",
        sub(&state_map, 0, 0, nx, nx),
        sub(&state_map, 0, nx, nx, nw),
        sub(&z_map, 0, 0, p.nz(), nx),
        sub(&z_map, 0, nx, p.nz(), nw),
        p.domain(),
    )
}

/// The full-information closed loop Fl(P_FI, K) for the static law u = F_x x + F_w w
/// (thesis §4.2.1, §6.2.1): `x⁺ = (A + B2 F_x) x + (B1 + B2 F_w) w`,
/// `z = (C1 + D12 F_x) x + (D11 + D12 F_w) w`.
pub fn closed_loop_full_information(p: &GeneralizedPlant, gain: &FullInformationGain) -> Result<StateSpace> {
    closed_loop(&p.full_information(), &gain.as_controller(p.domain()))
}

/// The controller for the plant with its D22 restored, from `k0` designed for D22 = 0.
///
/// With ỹ = y − D22 u the D22 = 0 plant's measurement, u = K0 ỹ closes to
/// `A = A0 − B0 D22 Δ⁻¹ C0`, `B = B0 (I + D22 D0)⁻¹`, `C = Δ⁻¹ C0`, `D = Δ⁻¹ D0` with
/// Δ = I + D0 D22. Fails when Δ is singular.
pub(crate) fn absorb_d22(k0: StateSpace, d22: &Matrix) -> Result<StateSpace> {
    if crate::linalg::max_abs(d22) == 0.0 {
        return Ok(k0);
    }
    let what = "I + D_K·D22 (the controller with D22 restored is not well posed)";
    let delta = Lu::new(&(eye(k0.outputs()) + &k0.d * d22), what)?;
    let c = delta.solve(&k0.c);
    let d = delta.solve(&k0.d);
    let a = &k0.a - &k0.b * d22 * &c;
    let b = &k0.b - &k0.b * d22 * &d;
    StateSpace::named("controller", a, b, c, d, k0.domain)
}
