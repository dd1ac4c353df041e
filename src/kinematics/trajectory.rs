//! Trapezoidal motion profiles: joint-space moves with all joints arriving together, and 1-D profiles.

/// A trapezoidal (or triangular) profile over a distance: accelerate, cruise, decelerate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trapezoid {
    pub distance: f64,
    pub max_velocity: f64,
    pub max_acceleration: f64,
    /// Time spent accelerating (and decelerating).
    pub ramp_s: f64,
    /// Time at cruise velocity.
    pub cruise_s: f64,
}

impl Trapezoid {
    /// Profile over `distance` (>= 0) with limits `max_velocity` and `max_acceleration` (> 0).
    pub fn new(distance: f64, max_velocity: f64, max_acceleration: f64) -> Self {
        let distance = distance.abs();
        let full_ramp_s = max_velocity / max_acceleration;
        let full_ramp_distance = max_acceleration * full_ramp_s * full_ramp_s; // both ramps together
        let (ramp_s, cruise_s) = if distance >= full_ramp_distance {
            (full_ramp_s, (distance - full_ramp_distance) / max_velocity)
        } else {
            ((distance / max_acceleration).sqrt(), 0.0)
        };
        Self {
            distance,
            max_velocity,
            max_acceleration,
            ramp_s,
            cruise_s,
        }
    }

    pub fn duration_s(&self) -> f64 {
        2.0 * self.ramp_s + self.cruise_s
    }

    /// Fraction of the distance covered at time `t_s`, in [0, 1].
    pub fn fraction(&self, t_s: f64) -> f64 {
        if self.distance <= 0.0 {
            return 1.0;
        }
        let t = t_s.clamp(0.0, self.duration_s());
        let a = self.max_acceleration;
        let peak = a * self.ramp_s;
        let covered = if t < self.ramp_s {
            0.5 * a * t * t
        } else if t < self.ramp_s + self.cruise_s {
            0.5 * a * self.ramp_s * self.ramp_s + peak * (t - self.ramp_s)
        } else {
            let td = self.duration_s() - t;
            self.distance - 0.5 * a * td * td
        };
        (covered / self.distance).clamp(0.0, 1.0)
    }
}

/// A joint-space move from `start` to `goal`: each joint follows the slowest joint's profile, scaled,
/// so all arrive at once and the path is a straight line in joint space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointMove<const N: usize> {
    pub start: [f64; N],
    pub goal: [f64; N],
    profile: Trapezoid,
}

impl<const N: usize> JointMove<N> {
    pub fn new(start: [f64; N], goal: [f64; N], max_velocity: f64, max_acceleration: f64) -> Self {
        let largest = (0..N)
            .map(|i| (goal[i] - start[i]).abs())
            .fold(0.0, f64::max);
        Self {
            start,
            goal,
            profile: Trapezoid::new(largest, max_velocity, max_acceleration),
        }
    }

    pub fn duration_s(&self) -> f64 {
        self.profile.duration_s()
    }

    pub fn sample(&self, t_s: f64) -> [f64; N] {
        let s = self.profile.fraction(t_s);
        std::array::from_fn(|i| self.start[i] + s * (self.goal[i] - self.start[i]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trapezoid_durations_match_hand_calculation() {
        // 3 rad at 3 rad/s, 10 rad/s^2: ramps 0.3 s (0.45 rad each), cruise 2.1 rad / 3 = 0.7 s -> 1.3 s.
        let p = Trapezoid::new(3.0, 3.0, 10.0);
        assert!((p.duration_s() - 1.3).abs() < 1e-12, "{}", p.duration_s());
        assert!((p.fraction(0.3) - 0.45 / 3.0).abs() < 1e-12);
        assert!((p.fraction(0.65) - 0.5).abs() < 1e-12);
        // Short move, triangular: 0.4 rad -> ramps of sqrt(0.04) = 0.2 s, no cruise.
        let t = Trapezoid::new(0.4, 3.0, 10.0);
        assert!((t.duration_s() - 0.4).abs() < 1e-12);
        assert_eq!(t.fraction(10.0), 1.0);
        assert_eq!(Trapezoid::new(0.0, 3.0, 10.0).fraction(0.0), 1.0);
    }

    #[test]
    fn joint_move_arrives_together_and_never_exceeds_limits() {
        let m = JointMove::new([0.0, 1.0, -1.0], [3.0, 1.5, -1.0], 3.0, 10.0);
        let end = m.sample(m.duration_s());
        assert_eq!(end, [3.0, 1.5, -1.0]);
        let dt = 1.0 / 240.0;
        let mut previous = m.sample(0.0);
        let mut t = dt;
        while t <= m.duration_s() {
            let q = m.sample(t);
            for i in 0..3 {
                assert!(((q[i] - previous[i]) / dt).abs() <= 3.0 + 1e-9);
            }
            previous = q;
            t += dt;
        }
    }
}
