//! The keys of each `setup.kind` and their reading into a [`Setup`] (the common part,
//! `kind`, `G`, `domain` and `discretise`, is read by the parent module).
//!
//! ```text
//! tracking           We Wu Wr disturbance noise measured
//! disturbance        previewed_inputs We Wu Wr disturbance noise measured
//! tracking-integral  We We2 Wu Wr disturbance noise measured       noise: Wn, 2·dim zg rows
//! uncertain-preview  previewed_inputs We Wu Wr Wmu noise measured correction_measured
//!                    preview_noise                                 read by the design (it picks the synthesis)
//! robust-tracking    rho Wr
//! mixed-sensitivity  We (on S) Wu (on KS) WT (on T) Wr
//! preprocessing      tracked We Wc Wu Wr                           G is the closed loop Gc
//! smoothing          estimated noise                               G: w → [s; y]
//! servo              We Wx (on Δx) Wu (on Δu)                      full information
//! ```

use super::{Context, Object, at, check_outer, count, gain_matrix};
use crate::error::{Error, Result};
use crate::lti::StateSpace;
use crate::setups::{
    MixedSensitivity, Preprocessing, RobustTracking, Role, Servo, Setup, SetupKind, Smoothing, Tracking,
    TrackingIntegral, UncertainPreview,
};
use serde_json::Value;

const COMMON: [&str; 4] = ["kind", "G", "domain", "discretise"];

/// Every key any kind accepts (to read `kind` before the kind's own keys are known).
pub(super) const ALL_KEYS: [&str; 21] = [
    "kind",
    "G",
    "domain",
    "discretise",
    "We",
    "We2",
    "Wu",
    "Wr",
    "Wmu",
    "WT",
    "Wx",
    "Wc",
    "previewed_inputs",
    "disturbance",
    "noise",
    "measured",
    "correction_measured",
    "preview_noise",
    "rho",
    "tracked",
    "estimated",
];

/// The keys `kind` accepts.
pub(super) fn keys(kind: SetupKind) -> Vec<&'static str> {
    let own: &[&str] = match kind {
        SetupKind::Tracking => &["We", "Wu", "Wr", "disturbance", "noise", "measured"],
        SetupKind::Disturbance => &["previewed_inputs", "We", "Wu", "Wr", "disturbance", "noise", "measured"],
        SetupKind::TrackingIntegral => &["We", "We2", "Wu", "Wr", "disturbance", "noise", "measured"],
        SetupKind::UncertainPreview => {
            &["previewed_inputs", "We", "Wu", "Wr", "Wmu", "noise", "measured", "correction_measured", "preview_noise"]
        }
        SetupKind::RobustTracking => &["rho", "Wr"],
        SetupKind::MixedSensitivity => &["We", "Wu", "WT", "Wr"],
        SetupKind::Preprocessing => &["tracked", "We", "Wc", "Wu", "Wr"],
        SetupKind::Smoothing => &["estimated", "noise"],
        SetupKind::Servo => &["We", "Wx", "Wu"],
    };
    COMMON.iter().chain(own).copied().collect()
}

/// The setup object with its context and the plant G already read.
pub(super) struct Reader<'a> {
    pub o: Object<'a>,
    pub cx: Context,
    pub g: StateSpace,
}

impl Reader<'_> {
    /// The weight at `key` on `dim` channels (1 when absent).
    fn weight(&self, key: &str, dim: usize) -> Result<StateSpace> {
        self.cx.weight(self.o.optional(key), &self.o.path(key), dim)
    }

    /// The weight at `key`, `None` when absent.
    fn optional_weight(&self, key: &str, dim: usize) -> Result<Option<StateSpace>> {
        self.o.optional(key).map(|_| self.weight(key, dim)).transpose()
    }

    /// Wr on `dim` channels, checked to be outer.
    fn outer(&self, dim: usize) -> Result<StateSpace> {
        let wr = self.weight("Wr", dim)?;
        if wr.inputs() == dim && wr.outputs() == dim {
            check_outer(&wr, dim, self.cx.domain()).map_err(|e| match e {
                Error::NotOuter { detail } => Error::input(
                    "setup.Wr",
                    format!("is not outer: {}", detail.replace("weights.Wr", "Wr")),
                    "Wr must be stable and minimum phase with an invertible D (the controller inverts it)",
                ),
                other => at("setup.Wr", other),
            })?;
        }
        Ok(wr)
    }

    /// The gain matrix at `key` with `rows` rows (none when absent, `k·I` for a number k).
    fn gain(&self, key: &str, rows: usize) -> Result<crate::linalg::Matrix> {
        gain_matrix(self.o.optional(key), &self.o.path(key), rows)
    }

    /// The flag at `key`, `default` when absent.
    fn flag(&self, key: &str, default: bool, meaning: &str) -> Result<bool> {
        match self.o.optional(key) {
            None => Ok(default),
            Some(Value::Bool(b)) => Ok(*b),
            Some(_) => Err(Error::input(
                self.o.path(key),
                "expected true or false",
                format!("write true ({meaning}) or false"),
            )),
        }
    }

    /// The count at `key`, `default` when absent.
    fn count(&self, key: &str, default: usize) -> Result<usize> {
        self.o.optional(key).map_or(Ok(default), |v| count(v, &self.o.path(key), 10_000))
    }

    /// The number at `key`, `default` when absent.
    fn number(&self, key: &str, default: f64) -> Result<f64> {
        self.o.optional(key).map_or(Ok(default), |v| super::number(v, &self.o.path(key)))
    }
}

/// The keys tracking, disturbance rejection and uncertain preview read alike.
struct TrackingBlocks {
    we: StateSpace,
    wu: StateSpace,
    wr: StateSpace,
    noise: crate::linalg::Matrix,
    measured: bool,
}

impl Reader<'_> {
    /// We on the p outputs, Wu on the m − `ld` controls that are not previewed inputs,
    /// Wr (outer) on the `lr` previewed channels, the noise gain on y and `measured`
    /// (y = zg unless false).
    fn tracking_blocks(&self, ld: usize, lr: usize) -> Result<TrackingBlocks> {
        let (p, m) = (self.g.outputs(), self.g.inputs());
        Ok(TrackingBlocks {
            we: self.weight("We", p)?,
            wu: self.weight("Wu", m.saturating_sub(ld))?,
            wr: self.outer(lr)?,
            noise: self.gain("noise", p)?,
            measured: self.flag("measured", true, "y = zg")?,
        })
    }
}

/// Reads the kind-specific keys of `kind`.
pub(super) fn read(kind: SetupKind, r: &Reader) -> Result<Setup> {
    let g = r.g.clone();
    let (p, m) = (g.outputs(), g.inputs());
    Ok(match kind {
        SetupKind::Tracking | SetupKind::Disturbance => {
            let disturbance = kind == SetupKind::Disturbance;
            let ld = if disturbance { r.count("previewed_inputs", 1)? } else { 0 };
            let lr = if disturbance { ld } else { p };
            let b = r.tracking_blocks(ld, lr)?;
            Setup::Tracking(Tracking {
                role: if disturbance { Role::Disturbance } else { Role::Tracking },
                we: b.we,
                wu: b.wu,
                wr: b.wr,
                output_disturbance: r.gain("disturbance", p)?,
                measurement_noise: b.noise,
                measured: b.measured,
                previewed_inputs: ld,
                g,
            })
        }
        SetupKind::TrackingIntegral => Setup::TrackingIntegral(TrackingIntegral {
            we: r.weight("We", p)?,
            we2: r.weight("We2", p)?,
            wu: r.weight("Wu", m)?,
            wr: r.outer(p)?,
            output_disturbance: r.gain("disturbance", p)?,
            measurement_noise: r.gain("noise", 2 * p)?,
            measured: r.flag("measured", true, "y = [∫e; zg]")?,
            g,
        }),
        SetupKind::UncertainPreview => {
            let ld = r.count("previewed_inputs", 1)?;
            let b = r.tracking_blocks(ld, ld)?;
            Setup::UncertainPreview(UncertainPreview {
                previewed_inputs: ld,
                we: b.we,
                wu: b.wu,
                wr: b.wr,
                wmu: r.weight("Wmu", ld)?,
                measurement_noise: b.noise,
                measured: b.measured,
                correction_measured: r.flag("correction_measured", false, "the controller measures µ")?,
                g,
            })
        }
        SetupKind::RobustTracking => {
            Setup::RobustTracking(RobustTracking { rho: r.number("rho", 1.0)?, wr: r.outer(p)?, g })
        }
        SetupKind::MixedSensitivity => Setup::MixedSensitivity(MixedSensitivity {
            ws: r.weight("We", p)?,
            wks: r.weight("Wu", m)?,
            wt: r.optional_weight("WT", p)?,
            wr: r.outer(p)?,
            g,
        }),
        SetupKind::Preprocessing => {
            let lr = r.count("tracked", m)?;
            Setup::Preprocessing(Preprocessing {
                tracked: lr,
                we: r.weight("We", lr)?,
                wc: r.weight("Wc", p.saturating_sub(lr))?,
                wu: r.optional_weight("Wu", m)?,
                wr: r.outer(lr)?,
                gc: g,
            })
        }
        SetupKind::Smoothing => {
            let ls = r.count("estimated", 1)?;
            let q = p.saturating_sub(ls);
            let noise = match r.o.optional("noise") {
                None => crate::linalg::eye(q),
                Some(_) => r.gain("noise", q)?,
            };
            Setup::Smoothing(Smoothing { estimated: ls, noise, g })
        }
        SetupKind::Servo => Setup::Servo(Servo {
            we: r.weight("We", p)?,
            wx: r.optional_weight("Wx", g.order())?,
            wu: r.weight("Wu", m)?,
            g,
        }),
    })
}
