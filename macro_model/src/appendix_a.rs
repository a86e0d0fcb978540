//! Appendix A: the predicted number of storing robots, and forager's own
//! speed-aware extension; both chained to M tasks (forager's
//! generalisation, not the paper's).
//!
//! Task 0 is harvesting and task 1 storing throughout forager (the index
//! order of `transitions.csv`); in a chain of M tasks the indices run 0..M
//! outer to inner, harvesting first and storing last.

use crate::error::{MacroError, Result};
use crate::lyapunov::Target;
use serde::{Deserialize, Serialize};

fn positive(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(MacroError::InvalidParameter { name, value, allowed: "must be finite and > 0" })
    }
}

fn non_negative(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(MacroError::InvalidParameter { name, value, allowed: "must be finite and >= 0" })
    }
}

/// Eq 24: $n_s = \dfrac{r_s}{r_s + r_h}\,N$, the storing robots when there
/// are as many objects as robots. The paper takes $r_s$ = the cache area's
/// outer radius (3 m) and $r_h$ = the harvesting area's outer radius (5 m),
/// giving $n_s = 18.75$ for $N = 50$ (Section V-A).
pub fn eq24_n_storing(r_s: f64, r_h: f64, n: f64) -> Result<f64> {
    let (r_s, r_h) = (positive("r_s", r_s)?, positive("r_h", r_h)?);
    Ok(r_s / (r_s + r_h) * non_negative("N", n)?)
}

/// The general balance of Eq 21, $\dfrac{d_s}{r_s^2} n_s = \dfrac{d_h}{r_h^2} n_h$
/// with $n_h = N - n_s$, solved for $n_s$:
/// $$n_s = N\,\frac{d_h / r_h^2}{d_s / r_s^2 + d_h / r_h^2}.$$
/// $d_s$, $d_h$ are the objects in the storing (cache) and harvesting areas,
/// at least one of them > 0.
///
/// Eq 21 as printed weights each side by objects over area squared radius;
/// the sentence before it says robots go with objects and against area,
/// which would be $n_s \propto d_s / r_s^2$ instead. forager implements the
/// equation as printed, because only that form leads to Eq 22-24.
pub fn eq21_n_storing(d_s: f64, d_h: f64, r_s: f64, r_h: f64, n: f64) -> Result<f64> {
    let (d_s, d_h) = (non_negative("d_s", d_s)?, non_negative("d_h", d_h)?);
    let (r_s, r_h) = (positive("r_s", r_s)?, positive("r_h", r_h)?);
    let n = non_negative("N", n)?;
    let (w_s, w_h) = (d_s / (r_s * r_s), d_h / (r_h * r_h));
    if w_s + w_h == 0.0 {
        return Err(MacroError::InvalidParameter {
            name: "d_s + d_h",
            value: 0.0,
            allowed: "Eq 21 needs objects in at least one area",
        });
    }
    Ok(n * w_h / (w_s + w_h))
}

/// **forager's extension, not in the paper.** Eq 23 reads
/// $n_s / r_s = n_h / r_h$: robots in proportion to the radius of their
/// area, the radius standing for the length of one trip. A robot at speed
/// $v$ needs a time $\propto r / v$ per trip, so balancing the two tasks'
/// throughputs, $n_s v_s / r_s = n_h v_h / r_h$, gives
/// $$n_s = N\,\frac{r_s / v_s}{r_s / v_s + r_h / v_h},$$
/// which is Eq 24 when $v_s = v_h$. The paper's Fig. 8 changes $v_s$, which
/// Eq 24 ignores; reports put both predictions beside the micro runs.
pub fn travel_time_n_storing(r_s: f64, r_h: f64, v_s: f64, v_h: f64, n: f64) -> Result<f64> {
    let (r_s, r_h) = (positive("r_s", r_s)?, positive("r_h", r_h)?);
    let (v_s, v_h) = (positive("v_s", v_s)?, positive("v_h", v_h)?);
    let (t_s, t_h) = (r_s / v_s, r_h / v_h);
    Ok(t_s / (t_s + t_h) * non_negative("N", n)?)
}

/// The Lyapunov target $\bar x = (x_h, x_s) = (1 - n_s/N,\ n_s/N)$ for a
/// predicted $n_s$, in task order (harvesting, storing). Both fractions must
/// be > 0 (Eq 8).
pub fn target_from_n_storing(n_s: f64, n: f64) -> Result<Target> {
    let n = positive("N", n)?;
    let x_s = non_negative("n_s", n_s)? / n;
    Target::new(vec![1.0 - x_s, x_s])
}

/// Both predictions for one arena, as reports show them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Predictions {
    /// Eq 24's $n_s$.
    pub eq24_n_storing: f64,
    /// Eq 24's storing fraction $n_s / N$.
    pub eq24_storing_fraction: f64,
    /// The travel-time balance's $n_s$ (forager's extension).
    pub travel_time_n_storing: f64,
    /// Its storing fraction.
    pub travel_time_storing_fraction: f64,
}

/// Eq 24 and the travel-time balance for radii `r_s`, `r_h`, speeds
/// `v_s`, `v_h` and `n` robots.
pub fn predictions(r_s: f64, r_h: f64, v_s: f64, v_h: f64, n: f64) -> Result<Predictions> {
    let n = positive("N", n)?;
    let eq24 = eq24_n_storing(r_s, r_h, n)?;
    let tt = travel_time_n_storing(r_s, r_h, v_s, v_h, n)?;
    Ok(Predictions {
        eq24_n_storing: eq24,
        eq24_storing_fraction: eq24 / n,
        travel_time_n_storing: tt,
        travel_time_storing_fraction: tt / n,
    })
}

/// **forager's generalisation to a chain of M tasks, not the paper's.** The
/// radius $r_i$ of the region task $i$ works in, for ring radii
/// `[r0, ..., rM]` (nest, cache rings inside out, wall): the outer radius
/// of the ring task $i$ picks up in, i.e. $r_{M-i}$ for the task at index
/// $i$ (0 = harvesting, outer to inner). Two tasks: $(r_h, r_s) = (r_2, r_1)$,
/// the radii Eq 24 uses.
pub fn chain_work_radii(ring_radii: &[f64]) -> Vec<f64> {
    ring_radii.iter().skip(1).rev().copied().collect()
}

fn positive_all(name: &'static str, v: &[f64]) -> Result<()> {
    v.iter().try_for_each(|&x| positive(name, x).map(|_| ()))
}

fn same_len(what: &'static str, v: &[f64], m: usize) -> Result<()> {
    if v.len() == m {
        Ok(())
    } else {
        Err(MacroError::DimensionMismatch { what, expected: m, found: v.len() })
    }
}

/// **forager's generalisation of Eq 21-24 to a chain, not the paper's.**
/// Eq 23 chained: $n_i / r_i$ equal across the M tasks, so
/// $$n_i = N\,\frac{r_i}{\sum_j r_j},$$
/// with $r_i$ the outer radius of the region task $i$ works in
/// ([`chain_work_radii`]). It is the fixed point of the chained Eq 21
/// ([`chain_eq21_n`]) with as many objects as robots in each task's area,
/// $d_i = n_i$ (Eq 22's assumption per task). Two tasks: Eq 24. Counts in
/// task order (outer to inner).
pub fn chain_n(r: &[f64], n: f64) -> Result<Vec<f64>> {
    if r.is_empty() {
        return Err(MacroError::NoTasks);
    }
    positive_all("r_i", r)?;
    let n = non_negative("N", n)?;
    let sum: f64 = r.iter().sum();
    Ok(r.iter().map(|r_i| r_i / sum * n).collect())
}

/// The chained Eq 24 as fractions for ring radii `[r0, ..., rM]`:
/// [`chain_n`] of [`chain_work_radii`] at N = 1 (two tasks: Eq 24's
/// $(r_h, r_s) / (r_h + r_s)$).
pub fn chain_fractions(ring_radii: &[f64]) -> Result<Vec<f64>> {
    chain_n(&chain_work_radii(ring_radii), 1.0)
}

/// **forager's generalisation of Eq 21 to a chain, not the paper's.** Eq 21
/// balances each task's robots against its objects over its area:
/// $(d_i / r_i^2)\, n_i$ equal across the M tasks, with $\sum_i n_i = N$:
/// $$n_i = N\,\frac{\prod_{j \ne i} w_j}{\sum_k \prod_{j \ne k} w_j},\qquad w_j = d_j / r_j^2,$$
/// (the product form keeps a task with no objects, $w_i = 0$, well defined:
/// it gets every robot if it is the only one). Two tasks: [`eq21_n_storing`]
/// for the storing entry. With two or more empty areas every product is 0
/// and the balance is undefined: refused.
pub fn chain_eq21_n(d: &[f64], r: &[f64], n: f64) -> Result<Vec<f64>> {
    if r.is_empty() {
        return Err(MacroError::NoTasks);
    }
    same_len("d", d, r.len())?;
    positive_all("r_i", r)?;
    d.iter().try_for_each(|&x| non_negative("d_i", x).map(|_| ()))?;
    let n = non_negative("N", n)?;
    let w: Vec<f64> = d.iter().zip(r).map(|(d, r)| d / (r * r)).collect();
    let others =
        |i: usize| -> f64 { w.iter().enumerate().filter(|(j, _)| *j != i).map(|(_, w)| w).product() };
    let p: Vec<f64> = (0..w.len()).map(others).collect();
    let total: f64 = p.iter().sum();
    if total == 0.0 {
        return Err(MacroError::InvalidParameter {
            name: "d_i",
            value: 0.0,
            allowed: "the chained Eq 21 needs objects in all areas but at most one",
        });
    }
    Ok(p.iter().map(|p_i| n * p_i / total).collect())
}

/// **forager's extension, generalised to a chain; not in the paper.** The
/// travel-time balance of [`travel_time_n_storing`] for M tasks: equal
/// throughputs $n_i v_i / r_i$ across the chain, so
/// $$n_i = N\,\frac{r_i / v_i}{\sum_j r_j / v_j}.$$
/// Equals [`chain_n`] at equal speeds. `r` and `v` in task order.
pub fn chain_travel_time_n(r: &[f64], v: &[f64], n: f64) -> Result<Vec<f64>> {
    if r.is_empty() {
        return Err(MacroError::NoTasks);
    }
    same_len("v", v, r.len())?;
    positive_all("r_i", r)?;
    positive_all("v_i", v)?;
    let n = non_negative("N", n)?;
    let t: Vec<f64> = r.iter().zip(v).map(|(r, v)| r / v).collect();
    let sum: f64 = t.iter().sum();
    Ok(t.iter().map(|t_i| t_i / sum * n).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq24_reproduces_the_papers_numbers() {
        // Section V-A: 3/(3+5) x 50 = 18.75 ("18.8"); V-B: 3/(3+15) x 50 = 8.33.
        assert_eq!(eq24_n_storing(3.0, 5.0, 50.0).unwrap(), 18.75);
        assert!((eq24_n_storing(3.0, 15.0, 50.0).unwrap() - 25.0 / 3.0).abs() < 1e-12);
        assert!(eq24_n_storing(0.0, 5.0, 50.0).is_err());
    }

    #[test]
    fn eq24_is_the_fixed_point_of_eq21_with_as_many_objects_as_robots() {
        // Eq 22: d_s = n_s, d_h = N - n_s. Eq 21 then returns n_s itself.
        for (r_s, r_h, n) in [(3.0, 5.0, 50.0), (3.0, 15.0, 50.0), (1.0, 2.0, 100.0)] {
            let ns = eq24_n_storing(r_s, r_h, n).unwrap();
            let back = eq21_n_storing(ns, n - ns, r_s, r_h, n).unwrap();
            assert!((back - ns).abs() < 1e-12, "{back} vs {ns}");
        }
        // By hand: d_s = 20, d_h = 30, r_s = 3, r_h = 5, N = 50:
        // w_s = 20/9, w_h = 30/25 = 1.2, n_s = 50 * 1.2 / (20/9 + 1.2) = 17.532...
        let ns = eq21_n_storing(20.0, 30.0, 3.0, 5.0, 50.0).unwrap();
        assert!((ns - 50.0 * 1.2 / (20.0 / 9.0 + 1.2)).abs() < 1e-12);
        assert!(eq21_n_storing(0.0, 0.0, 3.0, 5.0, 50.0).is_err());
    }

    #[test]
    fn the_travel_time_balance_reduces_to_eq24_at_equal_speeds_and_follows_speed() {
        assert_eq!(travel_time_n_storing(3.0, 5.0, 0.1, 0.1, 50.0).unwrap(), 18.75);
        // Half-speed storers (Fig. 8, blue): 6/(6+5) x 50; four-times-faster: 0.75/5.75 x 50.
        let slow = travel_time_n_storing(3.0, 5.0, 0.05, 0.1, 50.0).unwrap();
        let fast = travel_time_n_storing(3.0, 5.0, 0.4, 0.1, 50.0).unwrap();
        assert!((slow - 300.0 / 11.0).abs() < 1e-12);
        assert!((fast - 50.0 * 0.75 / 5.75).abs() < 1e-12);
        let p = predictions(3.0, 5.0, 0.4, 0.1, 50.0).unwrap();
        assert_eq!(p.eq24_storing_fraction, 0.375);
        assert!((p.travel_time_storing_fraction - 0.75 / 5.75).abs() < 1e-15);
    }

    #[test]
    fn targets_from_n_storing_are_in_task_order() {
        let t = target_from_n_storing(18.75, 50.0).unwrap();
        assert_eq!(t.x_bar(), &[0.625, 0.375]);
        assert!(target_from_n_storing(0.0, 50.0).is_err());
        assert!(target_from_n_storing(50.0, 50.0).is_err());
    }

    #[test]
    fn the_chained_balance_by_hand() {
        // chain-3, ring radii [1, 3, 5, 7]: work radii (7, 5, 3), sum 15;
        // N = 100: (700/15, 500/15, 300/15) = (46.67, 33.33, 20).
        let r = chain_work_radii(&[1.0, 3.0, 5.0, 7.0]);
        assert_eq!(r, [7.0, 5.0, 3.0]);
        let n = chain_n(&r, 100.0).unwrap();
        for (got, want) in n.iter().zip([700.0 / 15.0, 500.0 / 15.0, 20.0]) {
            assert!((got - want).abs() < 1e-12, "{n:?}");
        }
        // chain-4, [1, 3, 5, 7, 9], N = 160: (9, 7, 5, 3) / 24 x 160 = (60, 46.67, 33.33, 20).
        let n = chain_n(&chain_work_radii(&[1.0, 3.0, 5.0, 7.0, 9.0]), 160.0).unwrap();
        for (got, want) in n.iter().zip([60.0, 140.0 / 3.0, 100.0 / 3.0, 20.0]) {
            assert!((got - want).abs() < 1e-12, "{n:?}");
        }
        // As fractions of ring radii: the paper's arena is Eq 24's (0.625, 0.375).
        assert_eq!(chain_fractions(&[1.0, 3.0, 5.0]).unwrap(), [0.625, 0.375]);
        let x = chain_fractions(&[1.0, 3.0, 5.0, 7.0, 9.0]).unwrap();
        assert!(x.iter().zip(&n).all(|(x, n)| (x * 160.0 - n).abs() < 1e-12), "{x:?}");
        // n_i / r_i is the same for every task (Eq 23 chained).
        let ratios: Vec<f64> = n.iter().zip([9.0, 7.0, 5.0, 3.0]).map(|(n, r)| n / r).collect();
        assert!(ratios.iter().all(|q| (q - 20.0 / 3.0).abs() < 1e-12), "{ratios:?}");
        assert!(chain_n(&[], 50.0).is_err());
        assert!(chain_n(&[3.0, 0.0], 50.0).is_err());
    }

    #[test]
    fn the_chain_reduces_to_eq24_and_eq21_for_two_tasks() {
        let r = chain_work_radii(&[1.0, 3.0, 5.0]);
        assert_eq!(r, [5.0, 3.0]);
        assert_eq!(chain_n(&r, 50.0).unwrap(), [31.25, 18.75]);
        let d = [30.0, 20.0];
        let two = chain_eq21_n(&d, &r, 50.0).unwrap();
        let eq21 = eq21_n_storing(20.0, 30.0, 3.0, 5.0, 50.0).unwrap();
        assert!((two[1] - eq21).abs() < 1e-12 && (two[0] + two[1] - 50.0).abs() < 1e-12, "{two:?}");
    }

    #[test]
    fn the_chained_eq24_is_the_fixed_point_of_the_chained_eq21() {
        for radii in [&[1.0, 3.0, 5.0, 7.0][..], &[1.0, 3.0, 5.0, 7.0, 9.0], &[0.5, 1.0, 4.0, 4.5]] {
            let r = chain_work_radii(radii);
            let n = chain_n(&r, 120.0).unwrap();
            let back = chain_eq21_n(&n, &r, 120.0).unwrap();
            for (b, n) in back.iter().zip(&n) {
                assert!((b - n).abs() < 1e-9, "{back:?} vs {n:?}");
            }
        }
        // By hand, 3 tasks: d = (10, 20, 30), r = (7, 5, 3), N = 60.
        // w = (10/49, 20/25, 30/9); products of the others: w1 w2, w0 w2, w0 w1.
        let w = [10.0 / 49.0, 0.8, 30.0 / 9.0];
        let p = [w[1] * w[2], w[0] * w[2], w[0] * w[1]];
        let total: f64 = p.iter().sum();
        let got = chain_eq21_n(&[10.0, 20.0, 30.0], &[7.0, 5.0, 3.0], 60.0).unwrap();
        for (g, p) in got.iter().zip(p) {
            assert!((g - 60.0 * p / total).abs() < 1e-12, "{got:?}");
        }
        // One empty area takes every robot; two make it undefined.
        let one = chain_eq21_n(&[0.0, 20.0, 30.0], &[7.0, 5.0, 3.0], 60.0).unwrap();
        assert!((one[0] - 60.0).abs() < 1e-12 && one[1] == 0.0 && one[2] == 0.0, "{one:?}");
        assert!(chain_eq21_n(&[0.0, 0.0, 30.0], &[7.0, 5.0, 3.0], 60.0).is_err());
        assert!(chain_eq21_n(&[1.0], &[7.0, 5.0], 60.0).is_err());
    }

    #[test]
    fn the_chained_travel_time_balance_follows_speed() {
        let r = [7.0, 5.0, 3.0];
        let same = chain_travel_time_n(&r, &[0.1, 0.1, 0.1], 100.0).unwrap();
        for (a, b) in same.iter().zip(chain_n(&r, 100.0).unwrap()) {
            assert!((a - b).abs() < 1e-12);
        }
        // Relays at half speed: times (70, 100, 30), sum 200: (35, 50, 15).
        let slow = chain_travel_time_n(&r, &[0.1, 0.05, 0.1], 100.0).unwrap();
        for (got, want) in slow.iter().zip([35.0, 50.0, 15.0]) {
            assert!((got - want).abs() < 1e-12, "{slow:?}");
        }
        // Two tasks: the storing entry is travel_time_n_storing.
        let two = chain_travel_time_n(&[5.0, 3.0], &[0.1, 0.4], 50.0).unwrap();
        assert!((two[1] - travel_time_n_storing(3.0, 5.0, 0.4, 0.1, 50.0).unwrap()).abs() < 1e-12);
        assert!(chain_travel_time_n(&r, &[0.1, 0.1], 100.0).is_err());
    }
}
