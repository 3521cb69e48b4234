//! The thesis' problem family (§1.4) as high-level setups: a user states the control
//! problem by its plant and weights, and each setup arranges them into the generalised
//! plant of Fig. 1.5 / eq. (3.1) (inputs `[r, w, u]`, outputs `[z; y]`) with its weights,
//! from which [`PreviewProblem::weighted`] builds the preview problem.
//!
//! | `setup.kind` | figure | type |
//! |---|---|---|
//! | `tracking` | Fig. 8.1/8.2, B.2: `z = [We(Φr − zg); Wu·u]` | [`Tracking`] |
//! | `disturbance` | Fig. 1.5 with G's first inputs previewed | [`Tracking`] |
//! | `tracking-integral` | Fig. 1.7 / 8.9: We1 on e, We2 on its integral | [`TrackingIntegral`] |
//! | `uncertain-preview` | Fig. 1.8: the disturbance Φr̃ − µ | [`UncertainPreview`] |
//! | `robust-tracking` | Fig. 1.9: G = M⁻¹N, coprime-factor perturbations | [`RobustTracking`] |
//! | `mixed-sensitivity` | §1.4.4: weights on S, KS and T with a previewed reference | [`MixedSensitivity`] |
//! | `preprocessing` | §1.4.5, Fig. 10.11: a pre-processor for an existing loop Gc | [`Preprocessing`] |
//! | `smoothing` | §1.4.6: a fixed-lag smoother as the dual of a preview problem | [`Smoothing`] |
//! | `servo` | Katayama's servo form: increments and the error state, `z = [We·e; Wx·Δx; Wu·Δu]` | [`Servo`] |
//!
//! Every setup is a special case of Fig. 1.5, so the efficient syntheses of chapters 4–7
//! apply to each directly. The one structure they do not cover is noise on the previewed
//! signal itself (the "natural" alternative to Fig. 1.8, thesis §1.4.2 and §11.2): its
//! delay line must be estimated, and [`noisy_preview_plant`] states it
//! for the brute-force regulator.

mod mixed_sensitivity;
mod preprocessing;
mod robust_tracking;
mod servo;
mod smoothing;
mod tracking;
mod tracking_integral;
mod uncertain_preview;
mod wiring;

pub use mixed_sensitivity::MixedSensitivity;
pub use preprocessing::Preprocessing;
pub use robust_tracking::{CoprimeFactors, RobustTracking, normalised_left_coprime};
pub use servo::{Servo, ServoGains};
pub use smoothing::Smoothing;
pub use tracking::{Role, Tracking};
pub use tracking_integral::TrackingIntegral;
pub use uncertain_preview::{UncertainPreview, noisy_preview_plant};

use crate::error::{Error, Result};
use crate::linalg::eye;
use crate::lti::{StateSpace, TimeDomain};
use crate::preview::{Channels, PreviewProblem, Weights};

/// The `setup.kind` of a design.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SetupKind {
    Tracking,
    Disturbance,
    TrackingIntegral,
    UncertainPreview,
    RobustTracking,
    MixedSensitivity,
    Preprocessing,
    Smoothing,
    Servo,
}

impl SetupKind {
    /// Every kind, in the order of the module documentation.
    pub const ALL: [SetupKind; 9] = [
        SetupKind::Tracking,
        SetupKind::Disturbance,
        SetupKind::TrackingIntegral,
        SetupKind::UncertainPreview,
        SetupKind::RobustTracking,
        SetupKind::MixedSensitivity,
        SetupKind::Preprocessing,
        SetupKind::Smoothing,
        SetupKind::Servo,
    ];

    /// The name in the design JSON.
    pub fn name(self) -> &'static str {
        match self {
            SetupKind::Tracking => "tracking",
            SetupKind::Disturbance => "disturbance",
            SetupKind::TrackingIntegral => "tracking-integral",
            SetupKind::UncertainPreview => "uncertain-preview",
            SetupKind::RobustTracking => "robust-tracking",
            SetupKind::MixedSensitivity => "mixed-sensitivity",
            SetupKind::Preprocessing => "preprocessing",
            SetupKind::Smoothing => "smoothing",
            SetupKind::Servo => "servo",
        }
    }

    /// The kind named `name` in the design JSON.
    pub fn from_name(name: &str) -> Option<SetupKind> {
        SetupKind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// Whether the first regulated output is the weighted tracking error `Φr − zg`, so
    /// that `zg = r(k−N) − e` is the tracked output.
    pub fn tracks_reference(self) -> bool {
        matches!(
            self,
            SetupKind::Tracking
                | SetupKind::TrackingIntegral
                | SetupKind::RobustTracking
                | SetupKind::MixedSensitivity
                | SetupKind::Preprocessing
        )
    }
}

/// A setup of any kind.
#[derive(Debug, Clone)]
pub enum Setup {
    Tracking(Tracking),
    TrackingIntegral(TrackingIntegral),
    UncertainPreview(UncertainPreview),
    RobustTracking(RobustTracking),
    MixedSensitivity(MixedSensitivity),
    Preprocessing(Preprocessing),
    Smoothing(Smoothing),
    Servo(Servo),
}

/// The generalised plant a setup describes, before weighting.
#[derive(Debug, Clone)]
pub struct GeneralisedSetup {
    /// Inputs `[r, w, u]`, outputs `[z; y]` (z before weighting).
    pub plant: StateSpace,
    pub channels: Channels,
    /// Wz (on z), Wr; Ww is not used (each setup shapes w inside the plant).
    pub weights: Weights,
}

impl Setup {
    /// The kind of the setup.
    pub fn kind(&self) -> SetupKind {
        match self {
            Setup::Tracking(t) => match t.role {
                Role::Tracking => SetupKind::Tracking,
                Role::Disturbance => SetupKind::Disturbance,
            },
            Setup::TrackingIntegral(_) => SetupKind::TrackingIntegral,
            Setup::UncertainPreview(_) => SetupKind::UncertainPreview,
            Setup::RobustTracking(_) => SetupKind::RobustTracking,
            Setup::MixedSensitivity(_) => SetupKind::MixedSensitivity,
            Setup::Preprocessing(_) => SetupKind::Preprocessing,
            Setup::Smoothing(_) => SetupKind::Smoothing,
            Setup::Servo(_) => SetupKind::Servo,
        }
    }

    /// The generalised plant; `field` (e.g. `"setup"`) names the setup in errors.
    pub fn generalised(&self, field: &str) -> Result<GeneralisedSetup> {
        match self {
            Setup::Tracking(s) => s.generalised(field),
            Setup::TrackingIntegral(s) => s.generalised(field),
            Setup::UncertainPreview(s) => s.generalised(field),
            Setup::RobustTracking(s) => s.generalised(field),
            Setup::MixedSensitivity(s) => s.generalised(field),
            Setup::Preprocessing(s) => s.generalised(field),
            Setup::Smoothing(s) => s.generalised(field),
            Setup::Servo(s) => s.generalised(field),
        }
    }

    /// The preview problem with preview length `preview`.
    pub fn problem(&self, field: &str, preview: usize) -> Result<PreviewProblem> {
        self.generalised(field)?.problem(preview)
    }
}

impl GeneralisedSetup {
    /// The preview problem with preview length `preview`.
    pub fn problem(self, preview: usize) -> Result<PreviewProblem> {
        PreviewProblem::weighted(self.plant, self.channels, &self.weights, preview)
    }
}

/// `k·I` (n × n) as a static system in `domain`.
pub fn scalar_gain(k: f64, n: usize, domain: TimeDomain) -> StateSpace {
    StateSpace::gain(faer::Scale(k) * eye(n), domain)
}

/// An error unless `g` is discrete; `path` names it (e.g. `setup.G`).
fn ensure_discrete(g: &StateSpace, path: &str) -> Result<()> {
    if g.domain.is_discrete() {
        Ok(())
    } else {
        Err(Error::input(path, "is continuous", "discretise it first (give a discretisation method)"))
    }
}

/// An error unless the weight `w` is `n × n`; `role` says what its channels are.
fn ensure_square(w: &StateSpace, path: &str, n: usize, role: &str) -> Result<()> {
    if w.inputs() == n && w.outputs() == n {
        return Ok(());
    }
    let name = path.rsplit('.').next().unwrap_or(path);
    Err(Error::dimension(
        path,
        format!("{n}×{n} ({role})"),
        format!("{}×{}", w.outputs(), w.inputs()),
        format!("give {name} {n} inputs and {n} outputs, or one transfer function for every channel"),
    ))
}

/// An error unless the gain matrix `m` has `rows` rows (one per output of G).
fn ensure_rows(m: &crate::linalg::Matrix, path: &str, rows: usize, what: &str) -> Result<()> {
    if m.nrows() == rows {
        return Ok(());
    }
    Err(Error::dimension(
        path,
        format!("{rows} rows ({what})"),
        format!("{} rows", m.nrows()),
        format!("give one row per {what}, or a number for the same gain on each"),
    ))
}
