//! Plane geometry of the circular arena, centred on the light at the origin.

use crate::params::Arena;
use std::f64::consts::PI;

/// The area a point lies in, as the ground sensor reports it (Section IV-A).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Zone {
    /// The central nest, r < nest_radius.
    Nest,
    /// The cache (transfer) ring, nest_radius <= r < cache_outer_radius.
    Cache,
    /// The harvest ring, r >= cache_outer_radius.
    Harvest,
}

/// The zone of a point at distance `r` from the centre.
#[inline]
pub fn zone_of(arena: &Arena, r: f64) -> Zone {
    if r < arena.nest_radius {
        Zone::Nest
    } else if r < arena.cache_outer_radius {
        Zone::Cache
    } else {
        Zone::Harvest
    }
}

/// Distance of (x, y) from the origin. Arena coordinates are far from
/// overflow, so the plain formula serves (libm's `hypot` costs 5x more).
#[inline]
pub fn norm(x: f64, y: f64) -> f64 {
    (x * x + y * y).sqrt()
}

/// Wraps an angle into (-pi, pi].
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    // Headings move by less than a turn per step: two subtractions cover
    // them without libm's fmod (5% of a step's cost before).
    if a > -3.0 * PI && a <= 3.0 * PI {
        let mut a = a;
        if a > PI {
            a -= 2.0 * PI;
        } else if a <= -PI {
            a += 2.0 * PI;
        }
        if a > PI {
            a -= 2.0 * PI;
        } else if a <= -PI {
            a += 2.0 * PI;
        }
        return a;
    }
    let mut a = a % (2.0 * PI);
    if a <= -PI {
        a += 2.0 * PI;
    } else if a > PI {
        a -= 2.0 * PI;
    }
    a
}

/// Bearing of (x, y) seen from the origin, in (-pi, pi].
#[inline]
pub fn bearing(x: f64, y: f64) -> f64 {
    y.atan2(x)
}

/// A point drawn uniformly by area in the ring r_in <= r <= r_out, from two
/// uniform numbers in [0, 1).
#[inline]
pub fn uniform_in_ring(r_in: f64, r_out: f64, u_r: f64, u_phi: f64) -> (f64, f64) {
    let r = (r_in * r_in + u_r * (r_out * r_out - r_in * r_in)).sqrt();
    let phi = 2.0 * PI * u_phi;
    (r * phi.cos(), r * phi.sin())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zones_follow_the_paper_radii() {
        let a = Arena::default();
        assert_eq!(zone_of(&a, 0.0), Zone::Nest);
        assert_eq!(zone_of(&a, 0.999), Zone::Nest);
        assert_eq!(zone_of(&a, 1.0), Zone::Cache);
        assert_eq!(zone_of(&a, 2.999), Zone::Cache);
        assert_eq!(zone_of(&a, 3.0), Zone::Harvest);
        assert_eq!(zone_of(&a, 4.9), Zone::Harvest);
    }

    #[test]
    fn wrap_angle_lands_in_half_open_interval() {
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(0.5) - 0.5).abs() < 1e-15);
        assert!((wrap_angle(-0.5 - 4.0 * PI) + 0.5).abs() < 1e-12);
        for k in -400..400 {
            let a = k as f64 * 0.05;
            let w = wrap_angle(a);
            assert!(w > -PI && w <= PI, "{a} -> {w}");
            assert!(((a - w) / (2.0 * PI) - ((a - w) / (2.0 * PI)).round()).abs() < 1e-9);
        }
    }

    #[test]
    fn ring_sampling_stays_in_the_ring_and_is_uniform_by_area() {
        // Median radius of the uniform-by-area ring 3..5 is sqrt((9+25)/2).
        let (x, y) = uniform_in_ring(3.0, 5.0, 0.5, 0.25);
        assert!((x.hypot(y) - 17.0f64.sqrt()).abs() < 1e-12);
        assert!(x.abs() < 1e-12 && y > 0.0);
        let (x, y) = uniform_in_ring(3.0, 5.0, 0.0, 0.0);
        assert!((x - 3.0).abs() < 1e-12 && y.abs() < 1e-12);
    }
}
