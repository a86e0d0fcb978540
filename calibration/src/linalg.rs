//! Small dense linear algebra on K: equilibrium, matrix logarithm, one-step
//! trajectories, and Appendix A's closed form.

use crate::error::CalibrationError;
use crate::problem::TimeModel;
use nalgebra::{DMatrix, DVector};

/// The equilibrium $\bar x$ of Eq. (2): $K \bar x = 0$, $\sum_i \bar x_i = 1$
/// (Eq. 12), from macro_model's one implementation
/// ([`macro_model::spectrum::equilibrium`], K's null space). A K that is not
/// a valid rate matrix or has more than one equilibrium (the fitted graph is
/// not strongly connected) is a numerical failure here.
pub fn equilibrium(k: &DMatrix<f64>) -> Result<DVector<f64>, CalibrationError> {
    let numerical = |e: macro_model::MacroError| CalibrationError::Numerical {
        operation: "equilibrium of K",
        detail: e.to_string(),
    };
    let rows: Vec<Vec<f64>> = k.row_iter().map(|r| r.iter().copied().collect()).collect();
    let k = macro_model::RateMatrix::from_k_rows(&rows).map_err(numerical)?;
    let eq = macro_model::spectrum::equilibrium(&k).map_err(numerical)?;
    Ok(DVector::from_vec(eq.x_bar))
}

/// Principal matrix logarithm by inverse scaling and squaring: take
/// Denman-Beavers square roots until $\lVert A - I\rVert_1 \le 1/4$, sum the
/// series of $\log(I + E)$, scale back by $2^k$.
pub fn logm(a: &DMatrix<f64>) -> Result<DMatrix<f64>, CalibrationError> {
    let m = a.nrows();
    let eye = DMatrix::<f64>::identity(m, m);
    let mut x = a.clone();
    let mut squarings = 0u32;
    while (&x - &eye).lp_norm(1) > 0.25 {
        x = sqrtm(&x)?;
        squarings += 1;
        if squarings > 60 {
            return Err(CalibrationError::Numerical {
                operation: "matrix logarithm",
                detail: "square roots do not approach the identity".into(),
            });
        }
    }
    let e = &x - &eye;
    let mut term = e.clone();
    let mut sum = e.clone();
    for n in 2..200 {
        term = &term * &e;
        let add = &term * (if n % 2 == 0 { -1.0 } else { 1.0 } / n as f64);
        sum += &add;
        if add.lp_norm(1) < 1e-18 {
            break;
        }
    }
    Ok(sum * 2f64.powi(squarings as i32))
}

fn sqrtm(a: &DMatrix<f64>) -> Result<DMatrix<f64>, CalibrationError> {
    let m = a.nrows();
    let mut y = a.clone();
    let mut z = DMatrix::<f64>::identity(m, m);
    for _ in 0..100 {
        let inv_err = || CalibrationError::Numerical {
            operation: "matrix square root",
            detail: "singular iterate (the one-step map has an eigenvalue at 0)".into(),
        };
        let y_inv = y.clone().try_inverse().ok_or_else(inv_err)?;
        let z_inv = z.clone().try_inverse().ok_or_else(inv_err)?;
        let y_next = (&y + z_inv) * 0.5;
        z = (&z + y_inv) * 0.5;
        let change = (&y_next - &y).lp_norm(1);
        y = y_next;
        if change < 1e-15 * y.lp_norm(1) {
            return Ok(y);
        }
    }
    Err(CalibrationError::Numerical {
        operation: "matrix square root",
        detail: "Denman-Beavers iteration did not converge".into(),
    })
}

/// The one-step map of the macro model: $I + K$ (Euler) or $e^K$ (Exact).
pub fn step_map(k: &DMatrix<f64>, time: TimeModel) -> DMatrix<f64> {
    let m = k.nrows();
    match time {
        TimeModel::Euler => DMatrix::identity(m, m) + k,
        TimeModel::Exact => k.clone().exp(),
    }
}

/// The macro trajectory $x(0), \dots, x(S)$ from `x0` under a constant K,
/// one micro step at a time.
pub fn trajectory(k: &DMatrix<f64>, time: TimeModel, x0: &DVector<f64>, steps: usize) -> Vec<DVector<f64>> {
    let map = step_map(k, time);
    let mut out = Vec::with_capacity(steps + 1);
    out.push(x0.clone());
    for s in 1..=steps {
        let next = &map * &out[s - 1];
        out.push(next);
    }
    out
}

/// Appendix A, Eq. (24): $n_s = \frac{r_s}{r_s + r_h} N$ with $r_s$ the
/// outer radius of the cache (storing) area and $r_h$ the outer radius of
/// the harvesting area. Returns the task fractions [harvesting, storing].
pub fn appendix_a_fractions(r_s: f64, r_h: f64) -> Result<[f64; 2], CalibrationError> {
    // One Eq 24 for the toolkit: macro_model's, at N = 1.
    let storing = macro_model::appendix_a::eq24_n_storing(r_s, r_h, 1.0).map_err(|_| {
        CalibrationError::InvalidOption {
            name: "radii".into(),
            value: format!("r_s = {r_s}, r_h = {r_h}"),
            allowed: "positive finite radii".into(),
        }
    })?;
    Ok([1.0 - storing, storing])
}

/// **forager's generalisation, not the paper's:** the chained Eq. (24),
/// $x_i = r_i / \sum_j r_j$ with $r_i$ task $i$'s work radius, for ring
/// radii `[r0, ..., rM]` (`macro_model::appendix_a::chain_fractions`).
/// Fractions in task order, outer to inner.
pub fn chain_appendix_a_fractions(ring_radii: &[f64]) -> Result<Vec<f64>, CalibrationError> {
    macro_model::appendix_a::chain_fractions(ring_radii).map_err(|e| CalibrationError::InvalidOption {
        name: "ring radii".into(),
        value: format!("{ring_radii:?}"),
        allowed: format!("positive finite radii ({e})"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_task_k(a: f64, b: f64) -> DMatrix<f64> {
        // k_01 = a (harvesting -> storing), k_10 = b; K[j][i] = k_ij.
        DMatrix::from_row_slice(2, 2, &[-a, b, a, -b])
    }

    #[test]
    fn equilibrium_of_two_tasks_is_the_rate_ratio() {
        let x = equilibrium(&two_task_k(0.02, 0.03)).unwrap();
        assert!((x[0] - 0.6).abs() < 1e-14 && (x[1] - 0.4).abs() < 1e-14);
    }

    #[test]
    fn a_disconnected_graph_has_no_unique_equilibrium() {
        assert!(equilibrium(&DMatrix::zeros(2, 2)).is_err());
    }

    #[test]
    fn logm_inverts_exp_for_small_and_large_rates() {
        for (a, b) in [(0.01, 0.02), (0.4, 0.9), (2.0, 1.5)] {
            let k = two_task_k(a, b);
            let back = logm(&k.clone().exp()).unwrap();
            assert!((&back - &k).amax() < 1e-10, "{a} {b}: {back}");
        }
        // A 3-task cycle: complex eigenvalues.
        let k = DMatrix::from_row_slice(3, 3, &[-0.3, 0.0, 0.2, 0.3, -0.1, 0.0, 0.0, 0.1, -0.2]);
        let back = logm(&k.clone().exp()).unwrap();
        assert!((&back - &k).amax() < 1e-10, "{back}");
    }

    #[test]
    fn two_task_exp_matches_the_closed_form() {
        // exp(Kt) = I + (1 - e^{-(a+b)t}) / (a+b) K for two tasks.
        let (a, b, t) = (0.3, 0.2, 2.5);
        let k = two_task_k(a, b);
        let closed = DMatrix::identity(2, 2) + &k * ((1.0 - (-(a + b) * t).exp()) / (a + b));
        let x0 = DVector::from_vec(vec![1.0, 0.0]);
        let traj = trajectory(&(k * t), TimeModel::Exact, &x0, 1);
        assert!((&traj[1] - closed * x0).amax() < 1e-12);
    }

    #[test]
    fn appendix_a_baseline_gives_18_75_of_50() {
        // Section V-A: n_s = 3 / (3 + 5) * 50 = 18.75.
        let [_, s] = appendix_a_fractions(3.0, 5.0).unwrap();
        assert!((s * 50.0 - 18.75).abs() < 1e-12);
        let [_, s] = appendix_a_fractions(3.0, 15.0).unwrap();
        assert!((s * 50.0 - 8.333_333_333_333_334).abs() < 1e-9);
        assert!(appendix_a_fractions(0.0, 5.0).is_err());
    }
}
