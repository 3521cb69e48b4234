//! The physical parameters of the power-steering test rig (thesis §10.1.3, Tables 10.2
//! and 10.3, and the MATLAB script `MkRigModel` of Appendix B.2).
//!
//! All values are SI. The rig model of [`super::model`] is written, as in App. B.2, in
//! rotational co-ordinates: the linear motors move along straight tracks, but each is
//! described by the angle θ = x/rl of the lever that carries it, so its mass, drag and
//! the linkage stiffness appear as rotational quantities (a translational stiffness k in
//! N/m becomes k·rl² in N·m/rad).
//!
//! Where Table 10.2 and the App. B.2 script disagree we follow Table 10.2 with the
//! Table 10.3 replacements and name the script's value in the field's
//! documentation:
//! - ψ: Table 10.2 prints 10.34, the script sets `psi = 10.68/1.044` = 10.230.
//! - kll, klr: Table 10.2 prints the rounded linear stiffnesses 86 000 and 102 000 N/m
//!   (its unit column, garbled in the text, says N·m/rad); the script uses 86 038 and
//!   102 446 N/m and multiplies both by rl² before use, which is what makes them
//!   stiffnesses of the rotational co-ordinates θl, θr. We do the same with the table's
//!   values.
//! - Il: Table 10.2 prints 0.923 kg·m²; the script computes 0.0303 + 2.15·rl² = 0.9247
//!   (a lever inertia plus a 2.15 kg motor carriage at radius rl). We use the table.
//! - Gpas, Dpas, Dlinl, Dlinr: Table 10.3 (least-squares fitted) replaces Table 10.2's
//!   29.24, 4.24, 90.7 and 140. The script's defaults are Dpas = 0.11 and
//!   Dlin = 32 (= Table 10.3) but Gpas = 29.24 (Table 10.2); Table 10.3's Gpas = 50 is
//!   used here.
//! - Dl = 0 and Dc = 0.1 are stated in §10.1.3 ("Dc … set to 0.1 to improve the
//!   numerical performance of the simulations").

use crate::error::{Error, Result};

/// The test-rig parameters (Table 10.2 with the Table 10.3 replacements).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigParameters {
    /// Ic, rotary motor inertia (kg·m², Table 10.2: 0.0301).
    pub ic: f64,
    /// kc, steering-column torsional stiffness (N·m/rad, Table 10.2: 180).
    pub kc: f64,
    /// Dc, steering-column damping (N·m·s/rad, §10.1.3: 0.1, "assumed small").
    pub dc: f64,
    /// ψ, the angular ratio θc = ψ·θp between column base and linkage co-ordinate
    /// (dimensionless, Table 10.2: 10.34; App. B.2 script: 10.68/1.044 = 10.230).
    pub psi: f64,
    /// Gpas, PAS force gain including the hydraulic assistance, Gpas·Tc = −(Tpl + Tpr)
    /// (dimensionless, Table 10.3: 50, replacing Table 10.2's 29.24). Without
    /// assistance a rigid light rack would transmit ψ·Tc (virtual work through
    /// θc = ψθp), so Gpas/ψ ≈ 4.8 is the assistance factor.
    pub gpas: f64,
    /// Dpas, PAS damping as observed from the steering column (N·m·s/rad, Table 10.3:
    /// 0.11, replacing 4.24).
    pub dpas: f64,
    /// Il, inertia of each linear motor and its lever in the co-ordinate θ = x/rl
    /// (kg·m², Table 10.2: 0.923; App. B.2: 0.0303 + 2.15·rl²).
    pub il: f64,
    /// Left linkage stiffness as a linear stiffness at the motor (N/m, Table 10.2:
    /// 86 000; App. B.2: 86 038). The model uses kll·rl² (N·m/rad).
    pub kll_linear: f64,
    /// Right linkage stiffness as a linear stiffness at the motor (N/m, Table 10.2:
    /// 102 000; App. B.2: 102 446). The model uses klr·rl² (N·m/rad).
    pub klr_linear: f64,
    /// Dl, damping of the transmission linkages (N·m·s/rad, §10.1.3: 0).
    pub dl: f64,
    /// Dlinl, left linear-motor drag (N·m·s/rad, Table 10.3: 32, replacing 90.7).
    pub dlinl: f64,
    /// Dlinr, right linear-motor drag (N·m·s/rad, Table 10.3: 32, replacing 140).
    pub dlinr: f64,
    /// rp, distance from the pivot centre to the track-rod pin (m, Table 10.2: 0.085):
    /// rp·Ft = Tp (App. B.2 eqs. 11, 12).
    pub rp: f64,
    /// rl, distance from the pivot centre to the linear motor (m, Table 10.2: 0.645):
    /// x = rl·θ (eqs. 13, 14).
    pub rl: f64,
    /// Linear-motor force constant (N/A): App. B.2 eqs. 9–10 read
    /// IMotor = (14/1600)·T/rl, i.e. 1600/14 = 114.29 N per ampere (the text of §10.1.2
    /// prints the same 0.00875 A/N).
    pub linear_force_per_amp: f64,
    /// Rotary-motor torque constant (N·m/A): App. B.2 eq. 16 reads
    /// IMotorrot = (18/160)·Ts, i.e. 160/18 = 8.889 N·m per ampere (§10.1.2: 0.1125 A/(N·m)).
    pub rotary_torque_per_amp: f64,
}

impl RigParameters {
    /// Table 10.2 with the Table 10.3 replacements, Dl = 0 and Dc = 0.1 (§10.1.3).
    pub fn thesis() -> Self {
        RigParameters {
            ic: 0.0301,
            kc: 180.0,
            dc: 0.1,
            psi: 10.34,
            gpas: 50.0,
            dpas: 0.11,
            il: 0.923,
            kll_linear: 86_000.0,
            klr_linear: 102_000.0,
            dl: 0.0,
            dlinl: 32.0,
            dlinr: 32.0,
            rp: 0.085,
            rl: 0.645,
            linear_force_per_amp: 1600.0 / 14.0,
            rotary_torque_per_amp: 160.0 / 18.0,
        }
    }

    /// kll·rl², the left linkage stiffness in the co-ordinate θl (N·m/rad), as App. B.2
    /// applies it (`kll=86038*0.645^2`).
    pub fn kll(&self) -> f64 {
        self.kll_linear * self.rl * self.rl
    }

    /// klr·rl², the right linkage stiffness in the co-ordinate θr (N·m/rad).
    pub fn klr(&self) -> f64 {
        self.klr_linear * self.rl * self.rl
    }

    /// Torque on a linear-motor co-ordinate per ampere of motor current (N·m/A), from
    /// eqs. 9–10: T = rl·(1600/14)·I.
    pub fn linear_torque_per_amp(&self) -> f64 {
        self.rl * self.linear_force_per_amp
    }

    /// The static track-rod force per linear-motor ampere with the rotary motor held
    /// (N/A): at rest eq. 7 gives Tpl = −Tl, so Ftl = Tpl/rp = −(rl/rp)·(1600/14)·I.
    /// This is the "constant gain" of the open-loop force control (§10.1.5, assumptions
    /// 1 and 2: constant force-current gain, rigid linkages).
    pub fn static_force_per_amp(&self) -> f64 {
        -self.linear_torque_per_amp() / self.rp
    }

    /// Checks that every parameter is finite, the inertias, stiffnesses, radii, ratio,
    /// gains and motor constants positive and the dampings non-negative, with Dc + Dpas
    /// positive (the massless rack co-ordinate θp needs damping to be a state, see
    /// [`super::model`]).
    pub fn validate(&self) -> Result<()> {
        let positive = [
            ("Ic", self.ic),
            ("kc", self.kc),
            ("psi", self.psi),
            ("Gpas", self.gpas),
            ("Il", self.il),
            ("kll", self.kll_linear),
            ("klr", self.klr_linear),
            ("rp", self.rp),
            ("rl", self.rl),
            ("linear motor force constant", self.linear_force_per_amp),
            ("rotary motor torque constant", self.rotary_torque_per_amp),
        ];
        let non_negative =
            [("Dc", self.dc), ("Dpas", self.dpas), ("Dl", self.dl), ("Dlinl", self.dlinl), ("Dlinr", self.dlinr)];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::input(
                    format!("rig parameter {name}"),
                    format!("{v} is not a positive number"),
                    "give a positive value in SI units (Table 10.2)",
                ));
            }
        }
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::input(
                    format!("rig parameter {name}"),
                    format!("{v} is not a non-negative number"),
                    "give a damping ≥ 0 in N·m·s/rad (Tables 10.2, 10.3)",
                ));
            }
        }
        if self.dc + self.dpas <= 0.0 {
            return Err(Error::input(
                "rig parameters Dc, Dpas",
                "Dc + Dpas = 0 leaves the light rack co-ordinate θp without dynamics (an algebraic loop)",
                "give Dc or Dpas a positive value (the thesis uses Dc = 0.1 for this reason)",
            ));
        }
        Ok(())
    }
}
