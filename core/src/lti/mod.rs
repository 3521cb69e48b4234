//! Linear time-invariant systems in state-space form, continuous or discrete.
//!
//! A [`StateSpace`] holds `(A, B, C, D)` and its [`TimeDomain`]; transfer functions are
//! `G(Z) = C(ZI − A)⁻¹B + D` (thesis, Notation). Construction from transfer functions and
//! zero-pole-gain forms, discretisation, interconnection, analysis, norms and simulation
//! live in the submodules and are methods on [`StateSpace`] where that reads naturally.

mod aberth;
mod analysis;
mod balanced;
mod connect;
mod discretise;
mod factored;
mod minimal;
mod norms;
mod parse;
mod poly;
mod realise;
mod simulate;
#[cfg(test)]
mod test_support;
mod tf;
mod zpk;

pub(crate) use aberth::roots as aberth_roots;
pub use analysis::{Bode, BodeChannel, STABILITY_MARGIN, log_frequency_grid};
pub use connect::{FeedbackSign, append, feedback, lft, parallel, series, stack_inputs, stack_outputs};
pub use discretise::DiscretisationMethod;
pub use factored::{GainLock, round_significant};
pub use norms::HinfNorm;
pub use simulate::TimeResponse;
#[cfg(test)]
pub(crate) use test_support::assert_same_roots;
pub use tf::TransferFunction;
pub use zpk::ZeroPoleGain;

use crate::error::{Error, Result};
use crate::linalg::{Matrix, ensure_finite, zeros};

/// Whether a system is continuous, or discrete with a sample time in seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TimeDomain {
    /// `ẋ = Ax + Bu`.
    Continuous,
    /// `x(k+1) = Ax(k) + Bu(k)`, sampled every `ts` seconds.
    Discrete { ts: f64 },
}

impl TimeDomain {
    /// The sample time of a discrete system; `None` for a continuous one.
    pub fn sample_time(self) -> Option<f64> {
        match self {
            TimeDomain::Continuous => None,
            TimeDomain::Discrete { ts } => Some(ts),
        }
    }

    /// Whether the domain is discrete.
    pub fn is_discrete(self) -> bool {
        matches!(self, TimeDomain::Discrete { .. })
    }
}

/// A state-space system `(A, B, C, D)` with `n` states, `m` inputs and `p` outputs.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    pub a: Matrix,
    pub b: Matrix,
    pub c: Matrix,
    pub d: Matrix,
    pub domain: TimeDomain,
}

impl StateSpace {
    /// Builds a system after checking that the dimensions agree, the entries are finite
    /// and a discrete sample time is positive. `what` names the system in errors.
    pub fn new(a: Matrix, b: Matrix, c: Matrix, d: Matrix, domain: TimeDomain) -> Result<Self> {
        Self::named("system", a, b, c, d, domain)
    }

    /// As [`StateSpace::new`], naming the system `what` in errors (e.g. `"plant"`).
    pub fn named(what: &str, a: Matrix, b: Matrix, c: Matrix, d: Matrix, domain: TimeDomain) -> Result<Self> {
        let n = a.nrows();
        let check = |ok: bool, field: &str, expected: String, found: String| {
            if ok {
                Ok(())
            } else {
                Err(Error::dimension(format!("{what}.{field}"), expected, found, "make A n×n, B n×m, C p×n and D p×m"))
            }
        };
        check(a.ncols() == n, "A", format!("square ({n}×{n})"), format!("{}×{}", a.nrows(), a.ncols()))?;
        check(b.nrows() == n, "B", format!("{n} rows (the order of A)"), format!("{} rows", b.nrows()))?;
        check(c.ncols() == n, "C", format!("{n} columns (the order of A)"), format!("{} columns", c.ncols()))?;
        check(
            d.nrows() == c.nrows() && d.ncols() == b.ncols(),
            "D",
            format!("{}×{} (rows of C × columns of B)", c.nrows(), b.ncols()),
            format!("{}×{}", d.nrows(), d.ncols()),
        )?;
        for (m, field) in [(&a, "A"), (&b, "B"), (&c, "C"), (&d, "D")] {
            ensure_finite(m, &format!("{what}.{field}"))?;
        }
        if let TimeDomain::Discrete { ts } = domain {
            if !(ts.is_finite() && ts > 0.0) {
                return Err(Error::input(
                    format!("{what}.Ts"),
                    format!("sample time {ts} is not a positive number"),
                    "give the sample time in seconds, e.g. 0.001",
                ));
            }
        }
        Ok(StateSpace { a, b, c, d, domain })
    }

    /// A static gain `y = D u` (no states).
    pub fn gain(d: Matrix, domain: TimeDomain) -> Self {
        let (p, m) = (d.nrows(), d.ncols());
        StateSpace { a: zeros(0, 0), b: zeros(0, m), c: zeros(p, 0), d, domain }
    }

    /// The number of states.
    pub fn order(&self) -> usize {
        self.a.nrows()
    }

    /// The number of inputs.
    pub fn inputs(&self) -> usize {
        self.b.ncols()
    }

    /// The number of outputs.
    pub fn outputs(&self) -> usize {
        self.c.nrows()
    }
}
