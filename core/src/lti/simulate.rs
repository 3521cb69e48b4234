//! Time responses of discrete systems: `x(k+1) = Ax(k) + Bu(k)`, `y(k) = Cx(k) + Du(k)`.
//!
//! Continuous systems are not simulated here: discretise them first with
//! [`StateSpace::discretise`], choosing the hold that matches how the input is applied
//! (usually [`DiscretisationMethod::ZeroOrderHold`](super::DiscretisationMethod)).

use super::{StateSpace, TimeDomain};
use crate::error::{Error, Result};
use crate::linalg::{Matrix, ensure_finite, transpose, zeros};
use faer::Col;

/// A simulated response: row `k` of each matrix is the sample at time `k·ts`.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeResponse {
    /// The sample time in seconds.
    pub ts: f64,
    /// `y(k)'`, samples × outputs.
    pub outputs: Matrix,
    /// `x(k)'`, samples × states.
    pub states: Matrix,
}

impl StateSpace {
    /// The response to `inputs` (row `k` is `u(k)'`, samples × inputs) from the initial
    /// state `x0` (n × 1; zero when `None`).
    pub fn simulate(&self, inputs: &Matrix, x0: Option<&Matrix>) -> Result<TimeResponse> {
        let ts = self.sample_time_for_simulation()?;
        let (n, m) = (self.order(), self.inputs());
        if inputs.ncols() != m {
            return Err(Error::dimension(
                "simulation inputs",
                format!("{m} columns (one per input)"),
                format!("{} columns", inputs.ncols()),
                "give one row per sample and one column per input",
            ));
        }
        ensure_finite(inputs, "simulation inputs")?;
        let mut x = match x0 {
            None => Col::zeros(n),
            Some(x0) if x0.nrows() == n && x0.ncols() == 1 => {
                ensure_finite(x0, "initial state")?;
                x0.col(0).to_owned()
            }
            Some(x0) => {
                return Err(Error::dimension(
                    "initial state",
                    format!("{n}×1"),
                    format!("{}×{}", x0.nrows(), x0.ncols()),
                    "give one initial value per state",
                ));
            }
        };
        // Row k of `forced` is (B u(k))'.
        let forced = inputs * transpose(&self.b);
        let mut states = zeros(inputs.nrows(), n);
        for k in 0..inputs.nrows() {
            states.as_mut().row_mut(k).copy_from(x.transpose());
            x = &self.a * &x + forced.row(k).transpose();
        }
        let outputs = &states * transpose(&self.c) + inputs * transpose(&self.d);
        Ok(TimeResponse { ts, outputs, states })
    }

    /// The unit step responses from zero state, one [`TimeResponse`] per input
    /// (`u_j(k) = 1` for `k ≥ 0`, the other inputs zero), `steps` samples long.
    pub fn step(&self, steps: usize) -> Result<Vec<TimeResponse>> {
        self.per_input(steps, |_| 1.0)
    }

    /// The unit pulse responses from zero state, one [`TimeResponse`] per input
    /// (`u_j(0) = 1`, zero afterwards): `y(0) = D`, `y(k) = CA^{k−1}B`, the Markov
    /// parameters.
    pub fn impulse(&self, steps: usize) -> Result<Vec<TimeResponse>> {
        self.per_input(steps, |k| if k == 0 { 1.0 } else { 0.0 })
    }

    /// One simulation per input `j`, driven by `signal(k)` on input `j` alone.
    fn per_input(&self, steps: usize, signal: fn(usize) -> f64) -> Result<Vec<TimeResponse>> {
        let m = self.inputs();
        (0..m)
            .map(|j| self.simulate(&Matrix::from_fn(steps, m, |k, i| if i == j { signal(k) } else { 0.0 }), None))
            .collect()
    }

    fn sample_time_for_simulation(&self) -> Result<f64> {
        match self.domain {
            TimeDomain::Discrete { ts } => Ok(ts),
            TimeDomain::Continuous => Err(Error::input(
                "simulation",
                "the system is continuous",
                "discretise it first, e.g. system.discretise(ts, DiscretisationMethod::ZeroOrderHold)",
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::{column, from_row_slice, max_abs};
    use crate::lti::TransferFunction;
    use crate::lti::test_support::scalar;

    const TS: TimeDomain = TimeDomain::Discrete { ts: 0.01 };

    #[test]
    fn first_order_is_geometric() {
        // x(k+1) = a x(k) + u(k), y = 2x: free response 2·x0·aᵏ, step 2(1 − aᵏ)/(1 − a).
        let a = 0.8;
        let g = StateSpace::new(scalar(a), scalar(1.0), scalar(2.0), scalar(0.0), TS).unwrap();
        let free = g.simulate(&zeros(20, 1), Some(&scalar(3.0))).unwrap();
        let step = &g.step(20).unwrap()[0];
        for k in 0..20 {
            let ak = a.powi(k as i32);
            assert!((free.outputs[(k, 0)] - 6.0 * ak).abs() < 1e-14);
            assert!((free.states[(k, 0)] - 3.0 * ak).abs() < 1e-14);
            assert!((step.outputs[(k, 0)] - 2.0 * (1.0 - ak) / (1.0 - a)).abs() < 1e-13);
        }
        assert_eq!(step.ts, 0.01);
    }

    #[test]
    fn step_settles_at_dc_gain() {
        let tf = TransferFunction::parse("0.5 (z+0.3)/(z^2 - 1.2z + 0.5)", Some(0.01)).unwrap();
        let step = &tf.to_state_space().unwrap().step(400).unwrap()[0];
        let dc = tf.dc_gain().unwrap();
        assert!((dc - 0.65 / 0.3).abs() < 1e-14);
        assert!((step.outputs[(399, 0)] - dc).abs() < 1e-10);
    }

    #[test]
    fn impulse_gives_markov_parameters() {
        let a = from_row_slice(3, 3, &[0.5, 0.2, 0.0, -0.1, 0.3, 0.4, 0.0, 0.2, -0.6]);
        let b = from_row_slice(3, 2, &[1.0, 0.0, 0.5, -1.0, 0.0, 2.0]);
        let c = from_row_slice(2, 3, &[1.0, 0.0, 1.0, 0.0, 1.0, 0.0]);
        let d = from_row_slice(2, 2, &[0.1, 0.2, 0.3, 0.4]);
        let g = StateSpace::new(a.clone(), b.clone(), c.clone(), d.clone(), TS).unwrap();
        let responses = g.impulse(6).unwrap();
        let mut markov = vec![d];
        let mut a_pow_b = b;
        for _ in 1..6 {
            markov.push(&c * &a_pow_b);
            a_pow_b = &a * &a_pow_b;
        }
        for (j, r) in responses.iter().enumerate() {
            for (k, h) in markov.iter().enumerate() {
                let col = h.as_ref().col(j).to_owned();
                let row = r.outputs.as_ref().row(k).transpose().to_owned();
                assert!((&col - &row).norm_max() < 1e-15, "input {j}, sample {k}");
            }
        }
    }

    #[test]
    fn static_gain_passes_inputs_through() {
        let g = StateSpace::gain(from_row_slice(2, 1, &[3.0, -1.0]), TS);
        let step = &g.step(4).unwrap()[0];
        assert_eq!(step.states.ncols(), 0);
        assert!((0..4).all(|k| step.outputs[(k, 0)] == 3.0 && step.outputs[(k, 1)] == -1.0));
    }

    #[test]
    fn bad_inputs_are_reported() {
        let g = StateSpace::new(scalar(0.5), scalar(1.0), scalar(1.0), scalar(0.0), TS).unwrap();
        assert!(g.simulate(&zeros(5, 2), None).is_err());
        assert!(g.simulate(&zeros(5, 1), Some(&column(&[1.0, 2.0]))).is_err());
        let cont = StateSpace { domain: TimeDomain::Continuous, ..g.clone() };
        assert!(cont.step(3).unwrap_err().to_string().contains("discretise it first"));
        let mut u = zeros(3, 1);
        u[(1, 0)] = f64::NAN;
        assert!(g.simulate(&u, None).is_err());
        assert_eq!(max_abs(&g.simulate(&zeros(0, 1), None).unwrap().outputs), 0.0);
    }
}
