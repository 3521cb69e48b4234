//! From a path to a time plan (§9.9.2, steps 1–6): the fastest schedule along a path of
//! (X, Y) points that respects a speed limit, a roll limit (through the pendulum
//! relation v_f² = c g tan φ, eq. 9.21, or a vehicle's own relation between turn radius,
//! speed and roll: [`plan_with`]), an acceleration limit and a deceleration limit.

use crate::error::{Error, Result};
use nalgebra::Vector2;

/// The planning constraints of §9.9.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// v_f,max (m/s).
    pub v_max: f64,
    /// a_max (m/s²).
    pub a_max: f64,
    /// d_max (m/s²).
    pub d_max: f64,
    /// φ_max (rad).
    pub roll_max: f64,
    /// g (m/s²).
    pub gravity: f64,
}

impl Limits {
    /// The limits of §9.9.4: v_max = 10 m/s, a_max = 1, d_max = 4 m/s², g = 9.81, with
    /// the given roll limit.
    pub fn thesis(roll_max_deg: f64) -> Self {
        Limits { v_max: 10.0, a_max: 1.0, d_max: 4.0, roll_max: roll_max_deg.to_radians(), gravity: 9.81 }
    }

    fn validate(&self) -> Result<()> {
        let ok = [self.v_max, self.a_max, self.d_max, self.gravity].iter().all(|v| v.is_finite() && *v > 0.0)
            && self.roll_max > 0.0
            && self.roll_max < std::f64::consts::FRAC_PI_2;
        if ok {
            Ok(())
        } else {
            Err(Error::input(
                "path limits",
                format!("{self:?} has a limit that is not positive (or φ_max outside (0, 90°))"),
                "give positive v_max, a_max, d_max, g and a roll limit between 0 and 90°",
            ))
        }
    }
}

/// A path built from straights and curves of given curvature, sampled every `ds`.
#[derive(Debug, Clone, PartialEq)]
pub struct PathBuilder {
    pub points: Vec<Vector2<f64>>,
    heading: f64,
    ds: f64,
}

impl PathBuilder {
    /// A path starting at the origin heading along +X, sampled every `ds` metres.
    pub fn new(ds: f64) -> Self {
        PathBuilder { points: vec![Vector2::zeros()], heading: 0.0, ds }
    }

    /// Appends a curve of `length` whose curvature at arc length s from its start is
    /// `curvature(s)` (1/m, positive turning towards +ψ), by midpoint integration of the
    /// heading.
    pub fn curve(mut self, length: f64, curvature: impl Fn(f64) -> f64) -> Self {
        let steps = (length / self.ds).round().max(1.0) as usize;
        let h = length / steps as f64;
        for i in 0..steps {
            let turn = curvature((i as f64 + 0.5) * h) * h;
            let mid = self.heading + 0.5 * turn;
            let last = self.points[self.points.len() - 1];
            self.points.push(last + h * Vector2::new(mid.cos(), mid.sin()));
            self.heading += turn;
        }
        self
    }

    /// Appends a straight.
    pub fn straight(self, length: f64) -> Self {
        self.curve(length, |_| 0.0)
    }

    /// Appends a circular arc of `radius` turning through `angle` (rad, signed).
    pub fn arc(self, radius: f64, angle: f64) -> Self {
        let k = angle.signum() / radius;
        self.curve(radius * angle.abs(), move |_| k)
    }
}

/// The time plan of steps 1–5 for each path point.
#[derive(Debug, Clone, PartialEq)]
pub struct TimePlan {
    pub points: Vec<Vector2<f64>>,
    /// Distance along the path s(i) (m).
    pub s: Vec<f64>,
    /// Radius of curvature c(i) (m; infinite on straights).
    pub radius: Vec<f64>,
    /// Step 2: v_ideal(i).
    pub ideal: Vec<f64>,
    /// Step 3: v_a(i), accelerations removed.
    pub accelerating: Vec<f64>,
    /// Step 4: v_p(i), decelerations removed too: the planned speed.
    pub speed: Vec<f64>,
    /// Step 5: t(i).
    pub t: Vec<f64>,
}

/// Steps 1–5 of §9.9.2 for a path of at least three distinct points, the roll limit
/// through the pendulum: the turn speed √(c g tan φ_max) on radius c (eq. 9.21).
pub fn plan(points: &[Vector2<f64>], limits: &Limits) -> Result<TimePlan> {
    let tan = limits.roll_max.tan();
    plan_with(points, limits, &|c| (c * limits.gravity * tan).sqrt())
}

/// Steps 1–5 of §9.9.2 with the roll limit through `turn_speed(c)`: the speed at which a
/// steady turn of radius c (m, infinite on straights) reaches φ_max.
pub fn plan_with(points: &[Vector2<f64>], limits: &Limits, turn_speed: &dyn Fn(f64) -> f64) -> Result<TimePlan> {
    limits.validate()?;
    if points.len() < 3 || points.windows(2).any(|w| (w[1] - w[0]).norm() <= 0.0 || !(w[1] - w[0]).norm().is_finite()) {
        return Err(Error::input(
            "path",
            format!("has {} points, or two consecutive points coincide", points.len()),
            "give at least three points with distinct neighbours",
        ));
    }
    let n = points.len();
    // Step 1: distance along the path and the radius of the circle through neighbours.
    let mut s = vec![0.0; n];
    for i in 1..n {
        s[i] = s[i - 1] + (points[i] - points[i - 1]).norm();
    }
    let mut radius = vec![f64::INFINITY; n];
    for i in 1..n - 1 {
        radius[i] = circumradius(points[i - 1], points[i], points[i + 1]);
    }
    radius[0] = radius[1];
    radius[n - 1] = radius[n - 2];
    // Step 2: v_ideal = min(v_max, the turn speed at φ_max).
    let ideal: Vec<f64> = radius.iter().map(|&c| limits.v_max.min(turn_speed(c))).collect();
    // Step 3: forward pass, v_a(i+1) = min(v_ideal(i+1), a_max/v_a(i)·Δs + v_a(i)).
    let mut accelerating = ideal.clone();
    for i in 0..n - 1 {
        accelerating[i + 1] = ideal[i + 1].min(limits.a_max / accelerating[i] * (s[i + 1] - s[i]) + accelerating[i]);
    }
    // Step 4: backward pass, v_p(i) = min(v_a(i), d_max/v_p(i+1)·Δs + v_p(i+1)).
    let mut speed = accelerating.clone();
    for i in (0..n - 1).rev() {
        speed[i] = accelerating[i].min(limits.d_max / speed[i + 1] * (s[i + 1] - s[i]) + speed[i + 1]);
    }
    // Step 5: t(i+1) = t(i) + Δs / v_p(i).
    let mut t = vec![0.0; n];
    for i in 0..n - 1 {
        t[i + 1] = t[i] + (s[i + 1] - s[i]) / speed[i];
    }
    Ok(TimePlan { points: points.to_vec(), s, radius, ideal, accelerating, speed, t })
}

/// The radius of the circle through three points (infinite when collinear).
fn circumradius(a: Vector2<f64>, b: Vector2<f64>, c: Vector2<f64>) -> f64 {
    let cross = (b - a).perp(&(c - a)).abs();
    if cross <= 1e-12 * (b - a).norm() * (c - a).norm() {
        f64::INFINITY
    } else {
        (b - a).norm() * (c - b).norm() * (c - a).norm() / (2.0 * cross)
    }
}

impl TimePlan {
    /// The time at which the plan reaches the end of the path.
    pub fn duration(&self) -> f64 {
        self.t[self.t.len() - 1]
    }

    /// Step 6: the plan re-interpolated at k·Ts, k = 0 … count − 1 (linear in t between
    /// path points). Beyond the end of the path the plan continues straight along the
    /// last segment at the final planned speed, so that a preview controller near the
    /// end still has N samples ahead.
    pub fn sample(&self, ts: f64, count: usize) -> Vec<Vector2<f64>> {
        let last = self.points.len() - 1;
        let direction = (self.points[last] - self.points[last - 1]).normalize();
        let mut i = 0;
        (0..count)
            .map(|k| {
                let t = k as f64 * ts;
                if t >= self.t[last] {
                    return self.points[last] + direction * (self.speed[last] * (t - self.t[last]));
                }
                while self.t[i + 1] < t {
                    i += 1;
                }
                let f = (t - self.t[i]) / (self.t[i + 1] - self.t[i]);
                self.points[i] + (self.points[i + 1] - self.points[i]) * f
            })
            .collect()
    }

    /// The planned speed at time t (linear between path points, the final speed after
    /// the end).
    pub fn speed_at(&self, t: f64) -> f64 {
        let i = self.t.partition_point(|&ti| ti <= t);
        if i == 0 {
            self.speed[0]
        } else if i >= self.t.len() {
            self.speed[self.t.len() - 1]
        } else {
            let f = (t - self.t[i - 1]) / (self.t[i] - self.t[i - 1]);
            self.speed[i - 1] + (self.speed[i] - self.speed[i - 1]) * f
        }
    }
}
