//! Appendix A: the predicted number of storing robots, and forager's own
//! speed-aware extension.
//!
//! Task 0 is harvesting and task 1 storing throughout forager (the index
//! order of `transitions.csv`).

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
}
