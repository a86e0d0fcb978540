//! Plane geometry of the circular arena, centred on the light at the origin.

use std::f64::consts::PI;

/// The ring a point at distance `r` from the centre lies in, as the ground
/// sensor reports it (Section IV-A), for ring radii `radii` = [r0, ..., rM]:
/// 0 for the nest (r < r0), j for r_{j-1} <= r < r_j, M for the harvest
/// ring (r >= r_{M-1}, up to the wall). A point exactly on a boundary
/// belongs to the outer ring. In the paper's arena: 0 nest, 1 cache, 2
/// harvest; in a chain, cache_k (numbered from the outside in) is ring M - k.
///
/// The radii ascend, so the ring is the number of r0..r_{M-1} at or below
/// r: counted without a branch per ring, since loops over robots and items
/// meet the rings in no order (an early exit mispredicted).
#[inline]
pub fn ring_of(radii: &[f64], r: f64) -> usize {
    let m = radii.len() - 1;
    radii[..m].iter().map(|&b| usize::from(r >= b)).sum()
}

/// Distance of (x, y) from the origin. Arena coordinates are far from
/// overflow, so the plain formula serves (libm's `hypot` costs 5x more).
#[inline]
pub fn norm(x: f64, y: f64) -> f64 {
    (x * x + y * y).sqrt()
}

/// The least square `s` (>= 0) whose root exceeds `r`: a correctly
/// rounded square root never decreases, so for every finite s >= 0,
/// `s.sqrt() > r` exactly when `s >= root_exceeds(r)`. A distance is then
/// compared with `r` by its square, bit for bit as by its root, without
/// taking the root. (0 for a negative r, infinity for an infinite or NaN
/// one, which no finite root exceeds.)
pub fn root_exceeds(r: f64) -> f64 {
    if r < 0.0 {
        return 0.0;
    }
    if !r.is_finite() || r * r == f64::INFINITY {
        return f64::INFINITY;
    }
    let mut s = r * r;
    while s > 0.0 && s.next_down().sqrt() > r {
        s = s.next_down();
    }
    while s.sqrt() <= r {
        s = s.next_up();
    }
    s
}

/// The least square `s` (>= 0) whose root reaches `r`: for every finite
/// s >= 0, `s.sqrt() >= r` exactly when `s >= root_reaches(r)` (a root is
/// a double, so it reaches r exactly when it exceeds the double below r:
/// [`root_exceeds`]). Compared with these, a squared distance gives the
/// ring that [`ring_of`] gives its root.
pub fn root_reaches(r: f64) -> f64 {
    if r <= 0.0 {
        return 0.0;
    }
    root_exceeds(r.next_down())
}

/// [`ring_of`] of the root of `s`, from the squares `reach[k]` =
/// [`root_reaches`]`(radii[k])` of its radii but the last, without the root:
/// the number of them that `s` reaches.
#[inline]
pub fn ring_of_square(reach: &[f64], s: f64) -> usize {
    reach.iter().map(|&b| usize::from(s >= b)).sum()
}

/// The larger of `a` and `b`, neither of them NaN: one instruction
/// (maxsd), where `f64::max`'s handling of NaN takes four more. (Of two
/// zeros it may give either sign, as `f64::max` may.)
#[inline(always)]
pub fn larger(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

/// The smaller of `a` and `b`, neither of them NaN (see [`larger`]).
#[inline(always)]
pub fn smaller(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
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

/// A direction as a unit vector (cos, sin). The stepper turns headings by
/// rotating these instead of adding angles, so a step needs no atan2 and,
/// for the small turns of noise, wander and motion, no libm call.
pub type Dir = (f64, f64);

/// The direction of (x, y) seen from the origin; (1, 0) at the origin
/// (where `atan2(0, 0) = 0`).
#[inline]
pub fn dir_of(x: f64, y: f64) -> Dir {
    dir_from(x, y, norm(x, y))
}

/// [`dir_of`] for a point whose distance `r = norm(x, y)` is known.
#[inline]
pub fn dir_from(x: f64, y: f64, r: f64) -> Dir {
    if r > 0.0 {
        (x / r, y / r)
    } else {
        (1.0, 0.0)
    }
}

/// The direction at angle `a` (rad).
#[inline]
pub fn dir_at(a: f64) -> Dir {
    let (s, c) = sin_cos(a);
    (c, s)
}

/// The angle of a direction, in (-pi, pi].
#[inline]
pub fn angle_of(d: Dir) -> f64 {
    d.1.atan2(d.0)
}

/// `d` turned by `a` rad (counter-clockwise for a > 0).
#[inline]
pub fn rotate(d: Dir, a: f64) -> Dir {
    let (s, c) = sin_cos(a);
    rotate_by(d, s, c)
}

/// `d` turned by the angle whose sine and cosine are `s` and `c`.
#[inline]
pub fn rotate_by(d: Dir, s: f64, c: f64) -> Dir {
    (d.0 * c - d.1 * s, d.1 * c + d.0 * s)
}

// Taylor coefficients of sin and cos: on |a| <= pi/4 the first omitted terms
// (a^19/19!, a^20/20!) are below 1e-19, far under an ulp.
const SIN: [f64; 8] = [
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5040.0,
    1.0 / 362_880.0,
    -1.0 / 39_916_800.0,
    1.0 / 6_227_020_800.0,
    -1.0 / 1_307_674_368_000.0,
    1.0 / 355_687_428_096_000.0,
];
const COS: [f64; 9] = [
    -1.0 / 2.0,
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40_320.0,
    -1.0 / 3_628_800.0,
    1.0 / 479_001_600.0,
    -1.0 / 87_178_291_200.0,
    1.0 / 20_922_789_888_000.0,
    -1.0 / 6_402_373_705_728_000.0,
];

// Estrin's scheme (independent multiply-adds in a tree) rather than Horner's
// chain: the stepper's cost here is latency, not arithmetic. Plain
// multiplies and adds: `mul_add` would be a libm call without FMA in the
// target (forager builds for baseline x86-64).
#[inline(always)]
fn sin_cos_kernel(a: f64) -> (f64, f64) {
    let z = a * a;
    let z2 = z * z;
    let z4 = z2 * z2;
    let s = (SIN[0] + SIN[1] * z + (SIN[2] + SIN[3] * z) * z2)
        + (SIN[4] + SIN[5] * z + (SIN[6] + SIN[7] * z) * z2) * z4;
    let c = (COS[0] + COS[1] * z + (COS[2] + COS[3] * z) * z2)
        + (COS[4] + COS[5] * z + (COS[6] + COS[7] * z) * z2) * z4
        + COS[8] * (z4 * z4);
    (a + a * z * s, 1.0 + z * c)
}

#[cold]
#[inline(never)]
fn sin_cos_libm(a: f64) -> (f64, f64) {
    a.sin_cos()
}

/// (sin a, cos a), within 2 ulp of libm's: by polynomial for |a| <= pi/2
/// (directly up to pi/4, through the double angle above), by libm beyond.
/// The stepper's turns are almost all small, and libm's `sin_cos` with its
/// range reduction cost a sixth of a step (perf).
#[inline(always)]
pub fn sin_cos(a: f64) -> (f64, f64) {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
    let m = a.abs();
    if m <= FRAC_PI_4 {
        sin_cos_kernel(a)
    } else if m <= FRAC_PI_2 {
        let (s, c) = sin_cos_kernel(0.5 * a);
        (2.0 * s * c, (c - s) * (c + s))
    } else {
        sin_cos_libm(a)
    }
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

    /// A square compared with `root_exceeds(r)` tells what its root
    /// compared with r would: at the threshold and the squares around it,
    /// and for radii from 0 to far beyond an arena's.
    #[test]
    fn root_exceeds_is_where_the_root_passes_the_radius() {
        let mut radii = vec![0.0, 1e-300, 0.5, 1.0, 2.0, 4.9, 5.0, 15.0, 22.36, 707.1, 1e6, 1e150];
        assert_eq!(
            (root_exceeds(-1.0), root_exceeds(f64::NAN), root_exceeds(1e200)),
            (0.0, f64::INFINITY, f64::INFINITY)
        );
        let mut x = 0.123_456_789f64;
        for _ in 0..2000 {
            x = (x * 3.7 + 0.31).fract();
            radii.push(1000.0 * x);
        }
        for r in radii {
            let t = root_exceeds(r);
            assert!(t.sqrt() > r && t.next_down().sqrt() <= r, "{r}: {t}");
            let mut s = t;
            for _ in 0..4 {
                s = s.next_down();
            }
            for _ in 0..8 {
                assert_eq!(s >= t, s.sqrt() > r, "{r}: {s}");
                s = s.next_up();
            }
            for s in [0.0, 0.25 * r * r, 4.0 * r * r + 1.0] {
                assert_eq!(s >= t, s.sqrt() > r, "{r}: {s}");
            }
        }
    }

    /// A square compared with `root_reaches(r)` tells what its root
    /// compared with r would (`>=`), at the threshold and around it; and
    /// the ring of a square is the ring of its root, at and beside every
    /// radius, for the paper's rings and a chain's.
    #[test]
    fn a_square_reaches_where_its_root_does_and_is_in_the_same_ring() {
        assert_eq!((root_reaches(0.0), root_reaches(-2.0)), (0.0, 0.0));
        let mut radii = vec![1e-300, 0.5, 1.0, 2.0, 3.0, 4.9, 5.0, 22.36, 707.1, 1e6];
        let mut x = 0.123_456_789f64;
        for _ in 0..2000 {
            x = (x * 3.7 + 0.31).fract();
            radii.push(1000.0 * x);
        }
        for &r in &radii {
            let t = root_reaches(r);
            assert!(t.sqrt() >= r && t.next_down().sqrt() < r, "{r}: {t}");
            let mut s = t;
            for _ in 0..4 {
                s = s.next_down();
            }
            for _ in 0..8 {
                assert_eq!(s >= t, s.sqrt() >= r, "{r}: {s}");
                s = s.next_up();
            }
        }
        for rings in [&[1.0, 3.0, 5.0][..], &[1.0, 2.0, 3.5, 4.25, 5.0], &[14.142, 42.43, 70.71]] {
            let reach: Vec<f64> = rings[..rings.len() - 1].iter().map(|&r| root_reaches(r)).collect();
            let mut points = vec![(0.0, 0.0), (-0.0, 7.0)];
            for &r in rings {
                // On each radius (along an axis, exact, and off it) and the
                // doubles either side.
                for (px, py) in [(r, 0.0), (0.0, -r), (r * 0.6, r * 0.8), (r * 0.8, -r * 0.6)] {
                    for (dx, dy) in [(0, 0), (1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (-1, -1)] {
                        let step = |v: f64, d: i32| match d {
                            1 => v.next_up(),
                            -1 => v.next_down(),
                            _ => v,
                        };
                        points.push((step(px, dx), step(py, dy)));
                    }
                }
            }
            for k in 0..4000 {
                x = (x * 3.7 + 0.31).fract();
                let y = (x * 5.3 + 0.17).fract();
                let span = 1.2 * rings[rings.len() - 1];
                points.push((
                    span * (2.0 * x - 1.0),
                    span * (2.0 * y - 1.0) * if k % 2 == 0 { 1.0 } else { 0.5 },
                ));
            }
            for (px, py) in points {
                assert_eq!(
                    ring_of_square(&reach, px * px + py * py),
                    ring_of(rings, norm(px, py)),
                    "{rings:?}: ({px}, {py})"
                );
            }
        }
    }

    #[test]
    fn larger_and_smaller_are_max_and_min_of_numbers() {
        let vs = [-f64::INFINITY, -3.5, -1e-300, 0.0, 1e-300, 2.0, 2.0f64.next_up(), f64::MAX, f64::INFINITY];
        for a in vs {
            for b in vs {
                assert_eq!(larger(a, b), a.max(b), "{a} {b}");
                assert_eq!(smaller(a, b), a.min(b), "{a} {b}");
            }
        }
    }

    #[test]
    fn rings_follow_the_papers_radii_and_chains() {
        let a = [1.0, 3.0, 5.0];
        for (r, ring) in [(0.0, 0), (0.999, 0), (1.0, 1), (2.999, 1), (3.0, 2), (4.9, 2), (5.0, 2)] {
            assert_eq!(ring_of(&a, r), ring, "r = {r}");
        }
        // chain-3: nest, cache_2 (ring 1), cache_1 (ring 2), harvest (ring 3).
        let c = [1.0, 3.0, 5.0, 7.0];
        for (r, ring) in [(0.5, 0), (1.0, 1), (3.0, 2), (4.99, 2), (5.0, 3), (7.0, 3)] {
            assert_eq!(ring_of(&c, r), ring, "r = {r}");
        }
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

    #[test]
    fn sin_cos_agrees_with_libm() {
        // Dense over the polynomial range and its edges, sparse beyond.
        let mut worst = 0.0f64;
        for k in -200_000..=200_000 {
            let a = k as f64 * 1e-5 * std::f64::consts::FRAC_PI_2;
            let (s, c) = sin_cos(a);
            worst = worst.max((s - a.sin()).abs()).max((c - a.cos()).abs());
        }
        assert!(worst <= 3.0 * f64::EPSILON, "worst error {worst:e}");
        for a in [-7.0, -3.0, -1.6, 1.6, 2.5, 40.0, f64::NAN] {
            let (s, c) = sin_cos(a);
            assert!(s.total_cmp(&a.sin()).is_eq() && c.total_cmp(&a.cos()).is_eq(), "{a}");
        }
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
    }

    #[test]
    fn directions_rotate_like_angles() {
        let d = dir_at(0.3);
        let r = rotate(d, 0.4);
        assert!((angle_of(r) - 0.7).abs() < 1e-15);
        assert!((norm(r.0, r.1) - 1.0).abs() < 1e-15);
        let r = rotate(dir_at(3.0), 0.5);
        assert!((angle_of(r) - wrap_angle(3.5)).abs() < 1e-14);
        assert_eq!(dir_of(0.0, 0.0), (1.0, 0.0));
        let (x, y) = dir_of(-3.0, 4.0);
        assert!((x + 0.6).abs() < 1e-16 && (y - 0.8).abs() < 1e-16);
    }
}
