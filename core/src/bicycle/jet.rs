//! Second-order Taylor jets: a quantity and its first two time derivatives, carried
//! exactly through the kinematics of [`super::multibody`].
//!
//! A jet x = (x, ẋ, ẍ) obeys the product rule (xy)¨ = ẍy + 2ẋẏ + xÿ and the chain rule
//! f(x)¨ = f''(x)ẋ² + f'(x)ẍ, so evaluating positions and orientations on jets of the
//! coordinates gives velocities and accelerations with no truncation error: the
//! equations of motion need no symbolic algebra and no finite differences.

use nalgebra::{Matrix3, Vector3};
use std::ops::{Add, Mul, Neg, Sub};

/// A value with its first and second time derivatives.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Jet {
    pub v: f64,
    pub d: f64,
    pub dd: f64,
}

impl Jet {
    pub const fn new(v: f64, d: f64, dd: f64) -> Self {
        Jet { v, d, dd }
    }

    /// A constant (zero derivatives).
    pub const fn constant(v: f64) -> Self {
        Jet { v, d: 0.0, dd: 0.0 }
    }

    /// f(self) from f, f' and f'' at the value (the chain rule).
    fn chain(self, f: f64, f1: f64, f2: f64) -> Self {
        Jet { v: f, d: f1 * self.d, dd: f2 * self.d * self.d + f1 * self.dd }
    }

    pub fn sin(self) -> Self {
        let (s, c) = self.v.sin_cos();
        self.chain(s, c, -s)
    }

    pub fn cos(self) -> Self {
        let (s, c) = self.v.sin_cos();
        self.chain(c, -s, -c)
    }

    /// √x for x > 0.
    pub fn sqrt(self) -> Self {
        let r = self.v.sqrt();
        self.chain(r, 0.5 / r, -0.25 / (r * self.v))
    }

    /// 1/x for x ≠ 0.
    pub fn recip(self) -> Self {
        let r = 1.0 / self.v;
        self.chain(r, -r * r, 2.0 * r * r * r)
    }
}

impl Add for Jet {
    type Output = Jet;
    fn add(self, o: Jet) -> Jet {
        Jet { v: self.v + o.v, d: self.d + o.d, dd: self.dd + o.dd }
    }
}

impl Sub for Jet {
    type Output = Jet;
    fn sub(self, o: Jet) -> Jet {
        Jet { v: self.v - o.v, d: self.d - o.d, dd: self.dd - o.dd }
    }
}

impl Neg for Jet {
    type Output = Jet;
    fn neg(self) -> Jet {
        Jet { v: -self.v, d: -self.d, dd: -self.dd }
    }
}

impl Mul for Jet {
    type Output = Jet;
    fn mul(self, o: Jet) -> Jet {
        Jet { v: self.v * o.v, d: self.d * o.v + self.v * o.d, dd: self.dd * o.v + 2.0 * self.d * o.d + self.v * o.dd }
    }
}

impl Mul<Jet> for f64 {
    type Output = Jet;
    fn mul(self, o: Jet) -> Jet {
        Jet { v: self * o.v, d: self * o.d, dd: self * o.dd }
    }
}

/// A 3-vector of jets.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct V3(pub [Jet; 3]);

/// A 3×3 matrix of jets, row major.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct M3(pub [[Jet; 3]; 3]);

impl V3 {
    /// A constant vector.
    pub fn constant(v: Vector3<f64>) -> Self {
        V3([Jet::constant(v.x), Jet::constant(v.y), Jet::constant(v.z)])
    }

    pub fn dot(&self, o: &V3) -> Jet {
        self.0[0] * o.0[0] + self.0[1] * o.0[1] + self.0[2] * o.0[2]
    }

    pub fn cross(&self, o: &V3) -> V3 {
        let (a, b) = (&self.0, &o.0);
        V3([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])
    }

    pub fn scale(&self, k: Jet) -> V3 {
        V3(self.0.map(|x| x * k))
    }

    /// The values, first derivatives and second derivatives as plain vectors.
    pub fn value(&self) -> Vector3<f64> {
        Vector3::new(self.0[0].v, self.0[1].v, self.0[2].v)
    }

    pub fn rate(&self) -> Vector3<f64> {
        Vector3::new(self.0[0].d, self.0[1].d, self.0[2].d)
    }

    pub fn second(&self) -> Vector3<f64> {
        Vector3::new(self.0[0].dd, self.0[1].dd, self.0[2].dd)
    }
}

impl Add for V3 {
    type Output = V3;
    fn add(self, o: V3) -> V3 {
        V3([self.0[0] + o.0[0], self.0[1] + o.0[1], self.0[2] + o.0[2]])
    }
}

impl Sub for V3 {
    type Output = V3;
    fn sub(self, o: V3) -> V3 {
        V3([self.0[0] - o.0[0], self.0[1] - o.0[1], self.0[2] - o.0[2]])
    }
}

impl M3 {
    /// The rotation by angle a about body axis 0 (x), 1 (y) or 2 (z), right handed.
    pub fn axis(axis: usize, a: Jet) -> M3 {
        let (s, c) = (a.sin(), a.cos());
        let (one, zero) = (Jet::constant(1.0), Jet::constant(0.0));
        M3(match axis {
            0 => [[one, zero, zero], [zero, c, -s], [zero, s, c]],
            1 => [[c, zero, s], [zero, one, zero], [-s, zero, c]],
            _ => [[c, -s, zero], [s, c, zero], [zero, zero, one]],
        })
    }

    /// A constant matrix.
    pub fn constant(m: &Matrix3<f64>) -> M3 {
        M3(std::array::from_fn(|i| std::array::from_fn(|j| Jet::constant(m[(i, j)]))))
    }

    pub fn mul(&self, o: &M3) -> M3 {
        M3(std::array::from_fn(|i| {
            std::array::from_fn(|j| self.0[i][0] * o.0[0][j] + self.0[i][1] * o.0[1][j] + self.0[i][2] * o.0[2][j])
        }))
    }

    /// The matrix times a constant vector.
    pub fn apply(&self, v: &Vector3<f64>) -> V3 {
        V3(std::array::from_fn(|i| v.x * self.0[i][0] + v.y * self.0[i][1] + v.z * self.0[i][2]))
    }

    /// Column j (the body's j-th axis in the parent frame).
    pub fn column(&self, j: usize) -> V3 {
        V3([self.0[0][j], self.0[1][j], self.0[2][j]])
    }

    fn part(&self, f: impl Fn(&Jet) -> f64) -> Matrix3<f64> {
        Matrix3::from_fn(|i, j| f(&self.0[i][j]))
    }

    /// R, Ṙ, R̈ as plain matrices.
    pub fn value(&self) -> Matrix3<f64> {
        self.part(|x| x.v)
    }

    /// The angular velocity ω (ω̃ = Ṙ Rᵀ) and acceleration α (α̃ = skew part of R̈ Rᵀ,
    /// since d(ṘRᵀ)/dt = R̈Rᵀ + ṘṘᵀ and ṘṘᵀ is symmetric) of a rotation, in the parent
    /// frame.
    pub fn angular(&self) -> (Vector3<f64>, Vector3<f64>) {
        let r = self.value();
        let w = self.part(|x| x.d) * r.transpose();
        let a = self.part(|x| x.dd) * r.transpose();
        let vee =
            |m: &Matrix3<f64>| 0.5 * Vector3::new(m[(2, 1)] - m[(1, 2)], m[(0, 2)] - m[(2, 0)], m[(1, 0)] - m[(0, 1)]);
        (vee(&w), vee(&a))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Jets of t ↦ f(t) at t0 against the closed-form derivatives.
    #[test]
    fn jets_carry_exact_derivatives() {
        let t = Jet::new(0.7, 1.0, 0.0);
        let x = (t * t).sin() * t.cos().recip() + (t + Jet::constant(2.0)).sqrt();
        // f = sin(t²)/cos t + √(t + 2), differentiated by hand.
        let (t0, s, c) = (0.7_f64, (0.49_f64).sin(), (0.49_f64).cos());
        let (st, ct) = t0.sin_cos();
        let f = s / ct + (t0 + 2.0).sqrt();
        let f1 = 2.0 * t0 * c / ct + s * st / (ct * ct) + 0.5 / (t0 + 2.0).sqrt();
        let g = 2.0 * t0 * c; // (sin t²)'
        let g1 = 2.0 * c - 4.0 * t0 * t0 * s; // (sin t²)''
        let h = 1.0 / ct; // sec t
        let h1 = st / (ct * ct);
        let h2 = 1.0 / ct + 2.0 * st * st / (ct * ct * ct);
        let f2 = g1 * h + 2.0 * g * h1 + s * h2 - 0.25 / (t0 + 2.0).powf(1.5);
        assert!((x.v - f).abs() < 1e-15 && (x.d - f1).abs() < 1e-14 && (x.dd - f2).abs() < 1e-13, "{x:?}");
    }

    /// A rotation about z at rate ω with angular acceleration α gives back ω and α.
    #[test]
    fn angular_velocity_of_a_rotation() {
        let r = M3::axis(0, Jet::new(0.3, 0.0, 0.0)).mul(&M3::axis(2, Jet::new(1.1, 0.4, -0.9)));
        let (w, a) = r.angular();
        let axis = M3::axis(0, Jet::constant(0.3)).value() * Vector3::z();
        assert!((w - 0.4 * axis).norm() < 1e-15 && (a + 0.9 * axis).norm() < 1e-15, "{w} {a}");
    }
}
