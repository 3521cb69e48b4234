//! The cart-table model of a walking robot (Kajita et al. 2003): the centre of mass c
//! moves at the constant height z_c, driven by its jerk; the zero-moment point (ZMP) is
//! where the ground reaction acts, p = c − (z_c/g)·c̈. Sampled with a zero-order hold on
//! the jerk, the model is exact:
//!
//! ```text
//! x = [c, ċ, c̈],  x⁺ = [1 T T²/2; 0 1 T; 0 0 1]·x + [T³/6; T²/2; T]·u,  p = [1 0 −z_c/g]·x
//! ```

use crate::error::{Error, Result};
use crate::linalg::{from_row_slice, zeros};
use crate::lti::{StateSpace, TimeDomain};

/// The sampled cart-table model (module documentation): input the jerk (m/s³), state
/// `[c, ċ, c̈]`, output the ZMP (m). `com_height` z_c (m), `gravity` g (m/s²), `ts` T (s).
pub fn cart_table(com_height: f64, gravity: f64, ts: f64) -> Result<StateSpace> {
    for (value, field, fix) in [
        (com_height, "com_height_m", "give the centre of mass height above the ground in metres, e.g. 0.814"),
        (gravity, "gravity_m_s2", "give the gravitational acceleration, e.g. 9.8"),
        (ts, "ts_s", "give the sample time in seconds, e.g. 0.005"),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(Error::input(field, format!("is {value}, not a positive number"), fix));
        }
    }
    let a = from_row_slice(3, 3, &[1.0, ts, ts * ts / 2.0, 0.0, 1.0, ts, 0.0, 0.0, 1.0]);
    let b = from_row_slice(3, 1, &[ts.powi(3) / 6.0, ts * ts / 2.0, ts]);
    let c = from_row_slice(1, 3, &[1.0, 0.0, -com_height / gravity]);
    StateSpace::named("cart-table", a, b, c, zeros(1, 1), TimeDomain::Discrete { ts })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::max_abs;
    use crate::lti::DiscretisationMethod;

    /// The closed form against the zero-order hold of the continuous chain of integrators
    /// c⃛ = u (the matrix exponential of the library's discretisation).
    #[test]
    fn closed_form_is_the_zero_order_hold_of_the_integrator_chain() {
        let (zc, g, ts) = (0.814, 9.8, 0.005);
        let a = from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
        let b = from_row_slice(3, 1, &[0.0, 0.0, 1.0]);
        let c = from_row_slice(1, 3, &[1.0, 0.0, -zc / g]);
        let continuous = StateSpace::new(a, b, c, zeros(1, 1), TimeDomain::Continuous).unwrap();
        let held = continuous.discretise(ts, DiscretisationMethod::ZeroOrderHold).unwrap();
        let model = cart_table(zc, g, ts).unwrap();
        assert!(max_abs(&(&held.a - &model.a)) < 1e-14, "A");
        assert!(max_abs(&(&held.b - &model.b)) < 1e-17, "B");
        assert!(max_abs(&(&held.c - &model.c)) < 1e-15, "C");
    }

    #[test]
    fn bad_parameters_name_their_field() {
        let err = cart_table(0.814, 9.8, -1.0).unwrap_err().to_string();
        assert!(err.starts_with("ts_s"), "{err}");
        let err = cart_table(f64::NAN, 9.8, 0.005).unwrap_err().to_string();
        assert!(err.starts_with("com_height_m"), "{err}");
    }
}
