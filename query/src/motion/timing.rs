//! Time parameterisation of joint moves: each straight joint-space segment is run rest to rest
//! with a trapezoidal (or, when short, triangular) velocity profile, every joint within its speed
//! and acceleration limits, all joints synchronised so that they start and stop together.
//!
//! A joint that travels `d` at top speed `v` and acceleration `a` needs `d / v + v / a` when
//! `d >= v² / a` (it reaches `v`), else `2 sqrt(d / a)`. The segment takes the longest of these
//! over the joints; the others are slowed to the same duration (a slower trapezoid of the same
//! shape stays within both limits). A path of several segments stops at each vertex, which is
//! conservative: a blended path would be faster.

/// The time a rest-to-rest move of distance `d` takes at speed `v` and acceleration `a`, s.
pub fn trapezoid_s(d: f64, v: f64, a: f64) -> f64 {
    let d = d.abs();
    if d == 0.0 {
        return 0.0;
    }
    if d >= v * v / a {
        d / v + v / a
    } else {
        2.0 * (d / a).sqrt()
    }
}

/// The duration of the synchronised rest-to-rest move from `a` to `b`, s.
pub fn segment_s(a: &[f64; 6], b: &[f64; 6], speed: &[f64; 6], accel: &[f64; 6]) -> f64 {
    (0..6)
        .map(|i| trapezoid_s(b[i] - a[i], speed[i], accel[i]))
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trapezoid_and_synchronised_segment_times() {
        // 1 rad at 1 rad/s and 2 rad/s²: 0.5 s up, 0.5 s down, 0.5 s cruising: 1.5 s.
        assert!((trapezoid_s(1.0, 1.0, 2.0) - 1.5).abs() < 1e-12);
        // 0.1 rad: never reaches 1 rad/s (needs 0.5 rad): triangle, 2 sqrt(0.05) s.
        assert!((trapezoid_s(-0.1, 1.0, 2.0) - 2.0 * 0.05f64.sqrt()).abs() < 1e-12);
        let speed = [1.0; 6];
        let accel = [2.0; 6];
        let t = segment_s(&[0.0; 6], &[1.0, 0.1, 0.0, 0.0, 0.0, -0.5], &speed, &accel);
        assert!((t - 1.5).abs() < 1e-12);
    }
}
