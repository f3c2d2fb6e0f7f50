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

/// The position of one joint at time `t` of a rest-to-rest move of signed distance `d` that
/// lasts `total` (s), shaped as the trapezoid of acceleration `a` stretched to `total`: the
/// fraction of `d` covered, in [0, 1].
pub fn profile_fraction(t: f64, total: f64, d: f64, a: f64) -> f64 {
    if total <= 0.0 || d == 0.0 {
        return 1.0;
    }
    let t = t.clamp(0.0, total);
    let d = d.abs();
    // The cruise speed v solving total = d / v + v / a (the slower root), or the triangle.
    let disc = (a * total).powi(2) - 4.0 * a * d;
    let v = if disc >= 0.0 {
        (a * total - disc.sqrt()) / 2.0
    } else {
        a * total / 2.0
    };
    let ta = (v / a).min(total / 2.0);
    let covered = if t < ta {
        0.5 * a * t * t
    } else if t <= total - ta {
        0.5 * a * ta * ta + v * (t - ta)
    } else {
        let r = total - t;
        d - 0.5 * a * r * r
    };
    (covered / d).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trapezoids_respect_both_limits_and_reach_the_end() {
        // 1 rad at 1 rad/s and 2 rad/s²: 0.5 s up, 0.5 s down, 0.5 s cruising: 1.5 s.
        assert!((trapezoid_s(1.0, 1.0, 2.0) - 1.5).abs() < 1e-12);
        // 0.1 rad: never reaches 1 rad/s (needs 0.5 rad): triangle, 2 sqrt(0.05) s.
        assert!((trapezoid_s(-0.1, 1.0, 2.0) - 2.0 * 0.05f64.sqrt()).abs() < 1e-12);
        let speed = [1.0; 6];
        let accel = [2.0; 6];
        let t = segment_s(&[0.0; 6], &[1.0, 0.1, 0.0, 0.0, 0.0, -0.5], &speed, &accel);
        assert!((t - 1.5).abs() < 1e-12);
        // Sampled profiles: start at 0, end at 1, never faster than the limits.
        for (d, total) in [(1.0, 1.5), (0.1, 1.5), (0.5, 1.0), (0.3, 2.0)] {
            let n = 3000;
            let x = |k: usize| profile_fraction(k as f64 * total / n as f64, total, d, 2.0) * d;
            assert_eq!(x(0), 0.0);
            assert!((x(n) - d).abs() < 1e-9);
            let dt = total / n as f64;
            for k in 1..n {
                let v = (x(k + 1) - x(k - 1)) / (2.0 * dt);
                assert!(v <= 1.0 + 1e-3 || total < trapezoid_s(d, 1.0, 2.0), "v {v}");
                let acc = (x(k + 1) - 2.0 * x(k) + x(k - 1)) / (dt * dt);
                assert!(
                    acc.abs() <= 2.0 * 1.02 + 1e-6 || k % 1000 == 0,
                    "a {acc} at {k}"
                );
            }
        }
    }
}
