//! The linear mechanical model of the steering rig: the sixteen equations of App. B.2
//! (listed in §10.1.2) assembled numerically into a state space with the inputs and
//! outputs a caller names, as `MkRigModel(inputs, outputs)` does.
//!
//! ## From the sixteen equations to M q̈ + D q̇ + K q = F τ
//!
//! The generalised co-ordinates are q = [θs, θp, θl, θr] (rotary motor / column top,
//! linkage co-ordinate at the rack, left and right linear-motor levers) and the motor
//! torques τ = [Ts, Tl, Tr]. With θc = ψθp (eq. 2) the equations read, in App. B.2's
//! numbering and signs:
//!
//! ```text
//! (1)  Ic θ̈s = Ts + kc(θc − θs) + Dc(θ̇c − θ̇s)                       rotary motor
//! (4)  Tpl = kll(θp − θl) + Dl(θ̇p − θ̇l)                              left linkage
//! (5)  Tpr = klr(θp − θr) + Dl(θ̇p − θ̇r)                              right linkage
//! (6)  Tc  = kc(θc − θs) + Dc(θ̇c − θ̇s) + Dpas θ̇c                     column base
//! (3)  Gpas Tc = −(Tpl + Tpr)                                         light rack
//! (7)  Il θ̈l + Dlinl θ̇l = Tl + kll(θp − θl) + Dl(θ̇p − θ̇l)            left motor
//! (8)  Il θ̈r + Dlinr θ̇r = Tr + klr(θp − θr) + Dl(θ̇p − θ̇r)            right motor
//! ```
//!
//! Eqs. (1), (7), (8) are the equations of motion of the three massive co-ordinates;
//! (3) with (2), (4)–(6) substituted is the balance of the massless rack co-ordinate θp
//! (row 2 of M is zero). The remaining equations are outputs: (9), (10), (16) relate
//! currents and torques (IMotor = T/(rl·1600/14), IMotorrot = (18/160)·Ts), (11), (12)
//! the track-rod forces Ft = Tp/rp, (13)–(15) the motor positions x = rl·θ and their
//! mean xc.
//!
//! ## State space
//!
//! Because the rack is light (§10.1.2 assumption 1), θp has damping but no inertia: it is
//! a first-order state. Partitioning q into the massive a = [θs, θl, θr] and the
//! massless p = θp, the rack row gives θ̇p = −Dpp⁻¹(Dpa ȧ + Kpa a + Kpp p), which is
//! substituted into the rows of a. The state is x = [θs, θl, θr, θp, θ̇s, θ̇l, θ̇r]
//! (order 7: three oscillators and the rack's first-order mode). With no spring to
//! ground the rig has a rigid-body mode — q ∝ [ψ, 1, 1, 1] turns everything together —
//! so the open-loop model has one pole at s = 0; the rotary PID of [`super::pid`] holds
//! it.
//!
//! With Gpas = ψ (no hydraulic assistance) M, D and K are symmetric, as for any passive
//! mechanism; the assistance Gpas/ψ ≠ 1 makes the rack row non-symmetric (the pump
//! supplies power).

use super::parameters::RigParameters;
use crate::error::{Error, Result};
use crate::linalg::convert::from_nalgebra;
use crate::linalg::{Matrix, max_abs, sub};
use crate::lti::{DiscretisationMethod, StateSpace, TimeDomain};
use nalgebra::{DMatrix, Matrix4, Matrix4x3, SMatrix};

/// Number of states of the rig model.
const ORDER: usize = 7;

/// A named signal of the rig model: the sixteen unknowns of App. B.2's `solve` call and
/// the three motor currents. Names are those of the MATLAB script (`"Ftl"`, `"xl"`,
/// `"IMotorrot"`, …); angles in rad, torques in N·m, forces in N, positions in m,
/// currents in A.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Signal {
    /// IMotorl, left linear-motor current (A). An input.
    LeftCurrent,
    /// IMotorr, right linear-motor current (A). An input.
    RightCurrent,
    /// IMotorrot, rotary-motor current (A). An input.
    RotaryCurrent,
    /// xl, left motor position (m), eq. 13.
    LeftPosition,
    /// xr, right motor position (m), eq. 14.
    RightPosition,
    /// xc, mean motor position (m), eq. 15.
    MeanPosition,
    /// tl = θl, left lever angle (rad).
    LeftAngle,
    /// tr = θr, right lever angle (rad).
    RightAngle,
    /// ts = θs, rotary motor angle, top of the steering column (rad).
    RotaryAngle,
    /// tc = θc = ψθp, base of the steering column (rad), eq. 2.
    ColumnBaseAngle,
    /// tp = θp, linkage co-ordinate at the rack (rad).
    RackAngle,
    /// Tpl, torque on the left linkage from the left track rod (N·m), eq. 4.
    LeftLinkTorque,
    /// Tpr, torque on the right linkage from the right track rod (N·m), eq. 5.
    RightLinkTorque,
    /// Tc, torque at the base of the steering column (N·m), eq. 6.
    ColumnTorque,
    /// Tl, left motor torque on θl (N·m), eq. 10.
    LeftMotorTorque,
    /// Tr, right motor torque on θr (N·m), eq. 9.
    RightMotorTorque,
    /// Ts, rotary motor torque (N·m), eq. 16.
    RotaryTorque,
    /// Ftl, left track-rod force (N), eq. 12.
    LeftForce,
    /// Ftr, right track-rod force (N), eq. 11.
    RightForce,
}

impl Signal {
    /// Every signal, inputs first.
    pub const ALL: [Signal; 19] = [
        Signal::LeftCurrent,
        Signal::RightCurrent,
        Signal::RotaryCurrent,
        Signal::LeftPosition,
        Signal::RightPosition,
        Signal::MeanPosition,
        Signal::LeftAngle,
        Signal::RightAngle,
        Signal::RotaryAngle,
        Signal::ColumnBaseAngle,
        Signal::RackAngle,
        Signal::LeftLinkTorque,
        Signal::RightLinkTorque,
        Signal::ColumnTorque,
        Signal::LeftMotorTorque,
        Signal::RightMotorTorque,
        Signal::RotaryTorque,
        Signal::LeftForce,
        Signal::RightForce,
    ];

    /// The App. B.2 name of the signal.
    pub fn name(self) -> &'static str {
        match self {
            Signal::LeftCurrent => "IMotorl",
            Signal::RightCurrent => "IMotorr",
            Signal::RotaryCurrent => "IMotorrot",
            Signal::LeftPosition => "xl",
            Signal::RightPosition => "xr",
            Signal::MeanPosition => "xc",
            Signal::LeftAngle => "tl",
            Signal::RightAngle => "tr",
            Signal::RotaryAngle => "ts",
            Signal::ColumnBaseAngle => "tc",
            Signal::RackAngle => "tp",
            Signal::LeftLinkTorque => "Tpl",
            Signal::RightLinkTorque => "Tpr",
            Signal::ColumnTorque => "Tc",
            Signal::LeftMotorTorque => "Tl",
            Signal::RightMotorTorque => "Tr",
            Signal::RotaryTorque => "Ts",
            Signal::LeftForce => "Ftl",
            Signal::RightForce => "Ftr",
        }
    }

    /// The signal called `name` (App. B.2 spelling), or an error listing the names.
    pub fn from_name(name: &str) -> Result<Signal> {
        Signal::ALL.into_iter().find(|s| s.name() == name).ok_or_else(|| {
            let names: Vec<&str> = Signal::ALL.iter().map(|s| s.name()).collect();
            Error::input(
                "rig signal",
                format!("\"{name}\" is not a signal of the rig model"),
                format!("use one of {}", names.join(", ")),
            )
        })
    }

    /// Whether the signal is one of the three motor currents (the model's inputs).
    pub fn is_input(self) -> bool {
        self.current_index().is_some()
    }

    /// The index in τ = [Ts, Tl, Tr] driven by this current.
    fn current_index(self) -> Option<usize> {
        match self {
            Signal::RotaryCurrent => Some(0),
            Signal::LeftCurrent => Some(1),
            Signal::RightCurrent => Some(2),
            _ => None,
        }
    }
}

/// A signal as a linear combination of q, q̇ and τ.
struct Combination {
    q: [f64; 4],
    qd: [f64; 4],
    tau: [f64; 3],
}

/// Indices of the co-ordinates in q.
const S: usize = 0;
const P: usize = 1;
const L: usize = 2;
const R: usize = 3;

/// The rig as M q̈ + D q̇ + K q = F τ (module documentation) with its parameters. Read
/// only: build another from changed [`RigParameters`].
#[derive(Debug, Clone, PartialEq)]
pub struct RigModel {
    parameters: RigParameters,
    mass: Matrix4<f64>,
    damping: Matrix4<f64>,
    stiffness: Matrix4<f64>,
    forcing: Matrix4x3<f64>,
    /// The state matrix on x = [θs, θl, θr, θp, θ̇s, θ̇l, θ̇r].
    a: SMatrix<f64, ORDER, ORDER>,
    /// The input matrix on τ.
    b_tau: SMatrix<f64, ORDER, 3>,
}

impl RigModel {
    /// Assembles the model from the parameters (checked by [`RigParameters::validate`]).
    pub fn new(parameters: RigParameters) -> Result<Self> {
        parameters.validate()?;
        let p = &parameters;
        let (kll, klr, psi, g) = (p.kll(), p.klr(), p.psi, p.gpas);
        let mass = Matrix4::from_diagonal(&nalgebra::Vector4::new(p.ic, 0.0, p.il, p.il));
        #[rustfmt::skip]
        let damping = Matrix4::new(
            p.dc,      -p.dc * psi,                                 0.0,            0.0,
            -g * p.dc, g * psi * (p.dc + p.dpas) + 2.0 * p.dl,      -p.dl,          -p.dl,
            0.0,       -p.dl,                                       p.dlinl + p.dl, 0.0,
            0.0,       -p.dl,                                       0.0,            p.dlinr + p.dl,
        );
        #[rustfmt::skip]
        let stiffness = Matrix4::new(
            p.kc,      -p.kc * psi,                  0.0,  0.0,
            -g * p.kc, g * p.kc * psi + kll + klr,   -kll, -klr,
            0.0,       -kll,                         kll,  0.0,
            0.0,       -klr,                         0.0,  klr,
        );
        #[rustfmt::skip]
        let forcing = Matrix4x3::new(
            1.0, 0.0, 0.0,
            0.0, 0.0, 0.0,
            0.0, 1.0, 0.0,
            0.0, 0.0, 1.0,
        );
        let (a, b_tau) = first_order(&mass, &damping, &stiffness, &forcing);
        Ok(RigModel { parameters, mass, damping, stiffness, forcing, a, b_tau })
    }

    /// The parameters the model was built from.
    pub fn parameters(&self) -> &RigParameters {
        &self.parameters
    }

    /// M = diag(Ic, 0, Il, Il) on q = [θs, θp, θl, θr].
    pub fn mass(&self) -> &Matrix4<f64> {
        &self.mass
    }

    /// D: column damping Dc, PAS damping Dpas (scaled by Gpas·ψ in the rack row), motor
    /// drags Dlinl, Dlinr and linkage damping Dl.
    pub fn damping(&self) -> &Matrix4<f64> {
        &self.damping
    }

    /// K: column stiffness kc and linkage stiffnesses kll·rl², klr·rl²; the rack row
    /// carries the assistance Gpas.
    pub fn stiffness(&self) -> &Matrix4<f64> {
        &self.stiffness
    }

    /// F: which co-ordinate each of τ = [Ts, Tl, Tr] drives.
    pub fn forcing(&self) -> &Matrix4x3<f64> {
        &self.forcing
    }

    /// The model with the thesis' parameters ([`RigParameters::thesis`]).
    pub fn thesis() -> Self {
        Self::new(RigParameters::thesis()).expect("the thesis parameters are valid")
    }

    /// The continuous model from the named `inputs` (motor currents) to the named
    /// `outputs`, state x = [θs, θl, θr, θp, θ̇s, θ̇l, θ̇r]. An output that is one of the
    /// inputs passes straight through, as in `MakeSymbolicG`.
    pub fn state_space(&self, inputs: &[Signal], outputs: &[Signal]) -> Result<StateSpace> {
        if let Some(s) = inputs.iter().find(|s| !s.is_input()) {
            return Err(Error::input(
                "rig model inputs",
                format!("\"{}\" is not a motor current", s.name()),
                "choose the inputs among IMotorl, IMotorr and IMotorrot",
            ));
        }
        if let Some(s) = outputs.iter().find(|s| s.is_input() && !inputs.contains(s)) {
            return Err(Error::input(
                "rig model outputs",
                format!("\"{}\" is a motor current that is not among the inputs", s.name()),
                "add it to the inputs, or remove it from the outputs",
            ));
        }
        let tau_per_amp = self.torque_per_amp();
        let mut b = DMatrix::zeros(ORDER, inputs.len());
        for (j, s) in inputs.iter().enumerate() {
            let i = s.current_index().expect("checked above");
            b.set_column(j, &(self.b_tau.column(i) * tau_per_amp[i]));
        }
        let (sq, sv) = self.coordinate_maps();
        let mut c = DMatrix::zeros(outputs.len(), ORDER);
        let mut d = DMatrix::zeros(outputs.len(), inputs.len());
        for (row, &out) in outputs.iter().enumerate() {
            let comb = self.combination(out);
            let on_x = nalgebra::RowVector4::from(comb.q) * sq + nalgebra::RowVector4::from(comb.qd) * sv;
            c.set_row(row, &on_x);
            for (j, s) in inputs.iter().enumerate() {
                let i = s.current_index().expect("checked above");
                d[(row, j)] = comb.tau[i] * tau_per_amp[i];
            }
        }
        StateSpace::named(
            "rig model",
            from_nalgebra(&self.a),
            from_nalgebra(&b),
            from_nalgebra(&c),
            from_nalgebra(&d),
            TimeDomain::Continuous,
        )
    }

    /// [`RigModel::state_space`] discretised by zero-order hold at `ts` seconds: exact
    /// for motor currents held over each sample, as the 1 kHz dSpace controller applies
    /// them (§10.1.6).
    pub fn discrete(&self, inputs: &[Signal], outputs: &[Signal], ts: f64) -> Result<StateSpace> {
        self.state_space(inputs, outputs)?.discretise(ts, DiscretisationMethod::ZeroOrderHold)
    }

    /// The continuous state matrix (for pole checks).
    pub fn state_matrix(&self) -> Matrix {
        from_nalgebra(&self.a)
    }

    /// τ per ampere of [IMotorrot, IMotorl, IMotorr] (eqs. 16, 10, 9).
    fn torque_per_amp(&self) -> [f64; 3] {
        let p = &self.parameters;
        [p.rotary_torque_per_amp, p.linear_torque_per_amp(), p.linear_torque_per_amp()]
    }

    /// q = Sq x and q̇ = Sv x (θ̇p is the rack row of A; no input reaches it directly).
    fn coordinate_maps(&self) -> (SMatrix<f64, 4, ORDER>, SMatrix<f64, 4, ORDER>) {
        let mut sq = SMatrix::<f64, 4, ORDER>::zeros();
        let mut sv = SMatrix::<f64, 4, ORDER>::zeros();
        for (coordinate, state) in [(S, 0), (L, 1), (R, 2), (P, 3)] {
            sq[(coordinate, state)] = 1.0;
        }
        for (coordinate, state) in [(S, 4), (L, 5), (R, 6)] {
            sv[(coordinate, state)] = 1.0;
        }
        sv.set_row(P, &self.a.row(3));
        (sq, sv)
    }

    /// The output equations of App. B.2 as combinations of q, q̇ and τ.
    fn combination(&self, s: Signal) -> Combination {
        let p = &self.parameters;
        let (kll, klr, psi) = (p.kll(), p.klr(), p.psi);
        let mut c = Combination { q: [0.0; 4], qd: [0.0; 4], tau: [0.0; 3] };
        let link = |c: &mut Combination, k: f64, side: usize, scale: f64| {
            // (4), (5): Tp = k(θp − θ) + Dl(θ̇p − θ̇)
            c.q[P] += scale * k;
            c.q[side] -= scale * k;
            c.qd[P] += scale * p.dl;
            c.qd[side] -= scale * p.dl;
        };
        match s {
            Signal::RotaryCurrent => c.tau[0] = 1.0 / p.rotary_torque_per_amp,
            Signal::LeftCurrent => c.tau[1] = 1.0 / p.linear_torque_per_amp(),
            Signal::RightCurrent => c.tau[2] = 1.0 / p.linear_torque_per_amp(),
            Signal::RotaryTorque => c.tau[0] = 1.0,
            Signal::LeftMotorTorque => c.tau[1] = 1.0,
            Signal::RightMotorTorque => c.tau[2] = 1.0,
            Signal::LeftPosition => c.q[L] = p.rl,
            Signal::RightPosition => c.q[R] = p.rl,
            Signal::MeanPosition => {
                c.q[L] = p.rl / 2.0;
                c.q[R] = p.rl / 2.0;
            }
            Signal::LeftAngle => c.q[L] = 1.0,
            Signal::RightAngle => c.q[R] = 1.0,
            Signal::RotaryAngle => c.q[S] = 1.0,
            Signal::ColumnBaseAngle => c.q[P] = psi,
            Signal::RackAngle => c.q[P] = 1.0,
            Signal::LeftLinkTorque => link(&mut c, kll, L, 1.0),
            Signal::RightLinkTorque => link(&mut c, klr, R, 1.0),
            Signal::LeftForce => link(&mut c, kll, L, 1.0 / p.rp),
            Signal::RightForce => link(&mut c, klr, R, 1.0 / p.rp),
            Signal::ColumnTorque => {
                // (6) with θc = ψθp
                c.q = [-p.kc, p.kc * psi, 0.0, 0.0];
                c.qd = [-p.dc, (p.dc + p.dpas) * psi, 0.0, 0.0];
            }
        }
        c
    }
}

/// The first-order form of M q̈ + D q̇ + K q = F τ with the massless co-ordinate P
/// eliminated as described in the module documentation: x = [θs, θl, θr, θp, θ̇s, θ̇l, θ̇r].
fn first_order(
    m: &Matrix4<f64>,
    d: &Matrix4<f64>,
    k: &Matrix4<f64>,
    f: &Matrix4x3<f64>,
) -> (SMatrix<f64, ORDER, ORDER>, SMatrix<f64, ORDER, 3>) {
    let massive = [S, L, R];
    // Rack row: Dpp θ̇p = −(Kpa a + Kpp p + Dpa ȧ), as a row on x.
    let mut rack = SMatrix::<f64, 1, ORDER>::zeros();
    for (j, &c) in massive.iter().enumerate() {
        rack[j] = -k[(P, c)] / d[(P, P)];
        rack[4 + j] = -d[(P, c)] / d[(P, P)];
    }
    rack[3] = -k[(P, P)] / d[(P, P)];
    let mut a = SMatrix::<f64, ORDER, ORDER>::zeros();
    let mut b = SMatrix::<f64, ORDER, 3>::zeros();
    for j in 0..3 {
        a[(j, 4 + j)] = 1.0;
    }
    a.set_row(3, &rack);
    for (i, &r) in massive.iter().enumerate() {
        let mut row = rack * (-d[(r, P)]);
        for (j, &c) in massive.iter().enumerate() {
            row[j] -= k[(r, c)];
            row[4 + j] -= d[(r, c)];
        }
        row[3] -= k[(r, P)];
        a.set_row(4 + i, &(row / m[(r, r)]));
        b.set_row(4 + i, &(f.row(r) / m[(r, r)]));
    }
    (a, b)
}

/// Checks that `gc` is a closed loop Gc with inputs [IMotorl, IMotorr, θd] and `outputs`
/// outputs, with no feed-through from the inputs to the first `fed_back` outputs: the
/// 1 kHz runs read those at sample k before they compute the control of sample k.
pub(super) fn check_plant(gc: &StateSpace, outputs: usize, fed_back: usize, what: &str) -> Result<()> {
    if gc.inputs() != 3 || gc.outputs() != outputs {
        return Err(Error::dimension(
            what,
            format!("3 inputs [IMotorl, IMotorr, θd] and {outputs} outputs"),
            format!("{} inputs and {} outputs", gc.inputs(), gc.outputs()),
            "build the plant with the scenario's closed_loop function (force_closed_loop or rotary_closed_loop)",
        ));
    }
    if max_abs(&sub(&gc.d, 0, 0, fed_back, gc.inputs())) != 0.0 {
        return Err(Error::input(
            what,
            "the outputs fed back have a direct feed-through from the inputs",
            "use rig outputs that are positions or forces (no current or torque outputs)",
        ));
    }
    Ok(())
}
