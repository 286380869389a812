//! Angle helpers: wrapping and unwrapping.

use std::f64::consts::{PI, TAU};

/// `a` wrapped into (−π, π].
#[inline]
pub fn wrap(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(TAU) - PI;
    if w == -PI {
        PI
    } else {
        w
    }
}

/// `a` shifted by a multiple of 2π to lie within π of `reference`.
#[inline]
pub fn unwrap_near(a: f64, reference: f64) -> f64 {
    let d = a - reference;
    if d.abs() <= PI {
        a
    } else {
        a - TAU * (d / TAU).round()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wraps_and_unwraps() {
        assert_eq!(wrap(3.0 * PI), PI);
        assert!((wrap(-3.5 * PI) - 0.5 * PI).abs() < 1e-12);
        assert!((unwrap_near(-3.1, 3.1) - (TAU - 3.1)).abs() < 1e-12);
        assert!((unwrap_near(0.2, 12.0) - (0.2 + 2.0 * TAU)).abs() < 1e-12);
    }
}
