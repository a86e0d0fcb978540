//! Equilibrium, convergence rate and detailed balance of K (faer).

use crate::error::{MacroError, Result};
use crate::rates::RateMatrix;
use faer::Mat;
use serde::{Deserialize, Serialize};

/// The stationary distribution $\bar x$ with $K \bar x = 0$,
/// $\sum_i \bar x_i = 1$ (the unique stable equilibrium of Section II-B-1
/// for a strongly connected graph), with diagnostics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Equilibrium {
    /// $\bar x$, normalised to sum 1.
    pub x_bar: Vec<f64>,
    /// $\|K \bar x\|_\infty$.
    pub residual: f64,
    /// The smallest singular value of K (0 for an exact null vector).
    pub sigma_min: f64,
    /// The next smallest singular value: well above `sigma_min` when the
    /// null space is one-dimensional (`None` for M = 1).
    pub sigma_next: Option<f64>,
}

/// The equilibrium from the null space of K: the right singular vector of
/// K's smallest singular value (faer SVD), scaled to sum 1. Requires the
/// positive-rate graph to be strongly connected, which makes the null space
/// one-dimensional and $\bar x > 0$
/// ([`MacroError::NotStronglyConnected`] otherwise).
pub fn equilibrium(k: &RateMatrix) -> Result<Equilibrium> {
    k.require_unique_equilibrium()?;
    let m = k.m();
    let a = to_faer(k);
    let svd = a.svd().map_err(|_| MacroError::NoConvergence { routine: "SVD of K" })?;
    let s = svd.S().column_vector();
    let v = svd.V();
    // Singular values come sorted in non-increasing order.
    let sigma_min = s[m - 1];
    let sigma_next = (m >= 2).then(|| s[m - 2]);
    let null: Vec<f64> = (0..m).map(|i| v[(i, m - 1)]).collect();
    let sum: f64 = null.iter().sum();
    let x_bar: Vec<f64> = null.iter().map(|v| v / sum).collect();
    let residual = k.apply(&x_bar).iter().fold(0.0_f64, |a, r| a.max(r.abs()));
    Ok(Equilibrium { x_bar, residual, sigma_min, sigma_next })
}

/// A complex eigenvalue of K.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Eigenvalue {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

/// The eigenvalues of K and the convergence rate they imply.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Spectrum {
    /// All eigenvalues, sorted by decreasing real part (the zero one first).
    pub eigenvalues: Vec<Eigenvalue>,
    /// The eigenvalue taken as the zero one (smallest modulus); its size is
    /// the numerical error.
    pub zero: Eigenvalue,
    /// The slowest decaying mode: among the other eigenvalues the one with
    /// the largest real part (`None` for M = 1).
    pub slowest: Option<Eigenvalue>,
    /// The spectral gap $-\operatorname{Re}\lambda_2$ of the slowest mode:
    /// $\|x(t) - \bar x\|$ decays like $e^{-\text{gap}\,t}$.
    pub gap: Option<f64>,
}

/// The spectrum of K (faer's non-symmetric eigensolver). The gap uses the
/// real part, not the modulus, of the eigenvalue nearest zero: for a
/// complex pair, $-\operatorname{Re}\lambda$ is the decay rate and
/// $\operatorname{Im}\lambda$ only makes the approach oscillate.
pub fn spectrum(k: &RateMatrix) -> Result<Spectrum> {
    let values =
        to_faer(k).eigenvalues().map_err(|_| MacroError::NoConvergence { routine: "eigenvalues of K" })?;
    let mut eigenvalues: Vec<Eigenvalue> = values.iter().map(|c| Eigenvalue { re: c.re, im: c.im }).collect();
    let zero_at = eigenvalues
        .iter()
        .enumerate()
        .min_by(|(_, a), (_, b)| a.re.hypot(a.im).total_cmp(&b.re.hypot(b.im)))
        .map(|(n, _)| n)
        .expect("M >= 1");
    let zero = eigenvalues[zero_at];
    let slowest = eigenvalues
        .iter()
        .enumerate()
        .filter(|&(n, _)| n != zero_at)
        .map(|(_, e)| *e)
        .max_by(|a, b| a.re.total_cmp(&b.re).then(b.im.abs().total_cmp(&a.im.abs())));
    eigenvalues.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
    Ok(Spectrum { eigenvalues, zero, slowest, gap: slowest.map(|e| -e.re) })
}

/// The outcome of the detailed-balance test of Eq 7.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DetailedBalance {
    /// Whether $k_{ij}\bar x_i = k_{ji}\bar x_j$ holds for every pair within
    /// the tolerance.
    pub holds: bool,
    /// The largest $|k_{ij}\bar x_i - k_{ji}\bar x_j|$.
    pub max_violation: f64,
    /// The pair $(i, j)$ where it is largest (`None` for M = 1).
    pub worst_pair: Option<(usize, usize)>,
    /// The absolute tolerance used: `rel_tol` times the largest flux
    /// $k_{ij}\bar x_i$.
    pub tolerance: f64,
}

/// Tests Eq 7, $k_{ij}\bar x_i = k_{ji}\bar x_j$, for every pair of tasks
/// (a pair with an edge one way only violates it unless the rate is 0).
/// The test passes when every violation is at most `rel_tol` times the
/// largest flux.
pub fn detailed_balance(k: &RateMatrix, x_bar: &[f64], rel_tol: f64) -> Result<DetailedBalance> {
    let m = k.m();
    if x_bar.len() != m {
        return Err(MacroError::DimensionMismatch { what: "x_bar", expected: m, found: x_bar.len() });
    }
    let mut max_violation = 0.0_f64;
    let mut worst_pair = None;
    let mut max_flux = 0.0_f64;
    for i in 0..m {
        for j in (i + 1)..m {
            let (f_ij, f_ji) = (k.rate(i, j) * x_bar[i], k.rate(j, i) * x_bar[j]);
            max_flux = max_flux.max(f_ij.abs()).max(f_ji.abs());
            let violation = (f_ij - f_ji).abs();
            if worst_pair.is_none() || violation > max_violation {
                max_violation = violation;
                worst_pair = Some((i, j));
            }
        }
    }
    let tolerance = rel_tol * max_flux;
    Ok(DetailedBalance { holds: max_violation <= tolerance, max_violation, worst_pair, tolerance })
}

fn to_faer(k: &RateMatrix) -> Mat<f64> {
    let kk = k.k();
    Mat::from_fn(kk.nrows(), kk.ncols(), |r, c| kk[(r, c)])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn k_rows(rows: &[&[f64]]) -> RateMatrix {
        RateMatrix::from_k_rows(&rows.iter().map(|r| r.to_vec()).collect::<Vec<_>>()).unwrap()
    }

    #[test]
    fn two_task_equilibrium_gap_and_balance_by_hand() {
        // k_01 = 0.3, k_10 = 0.2: x_bar = (0.2, 0.3)/0.5 = (0.4, 0.6), gap = 0.5.
        let k = k_rows(&[&[-0.3, 0.2], &[0.3, -0.2]]);
        let eq = equilibrium(&k).unwrap();
        assert!((eq.x_bar[0] - 0.4).abs() < 1e-15 && (eq.x_bar[1] - 0.6).abs() < 1e-15, "{:?}", eq.x_bar);
        assert!(eq.residual < 1e-16);
        assert!(eq.sigma_min < 1e-15);
        assert!(eq.sigma_next.unwrap() > 0.1);
        let spec = spectrum(&k).unwrap();
        assert!((spec.gap.unwrap() - 0.5).abs() < 1e-14);
        assert!(spec.zero.re.abs() < 1e-15);
        assert_eq!(spec.eigenvalues.len(), 2);
        let db = detailed_balance(&k, &eq.x_bar, 1e-9).unwrap();
        assert!(db.holds, "{db:?}");
        assert_eq!(db.worst_pair, Some((0, 1)));
    }

    #[test]
    fn a_one_way_cycle_has_complex_eigenvalues_and_breaks_detailed_balance() {
        // 0 -> 1 -> 2 -> 0 at rate 1: x_bar uniform, eigenvalues 0 and
        // -3/2 +- i sqrt(3)/2, so gap = 1.5.
        let k = k_rows(&[&[-1.0, 0.0, 1.0], &[1.0, -1.0, 0.0], &[0.0, 1.0, -1.0]]);
        let eq = equilibrium(&k).unwrap();
        for x in &eq.x_bar {
            assert!((x - 1.0 / 3.0).abs() < 1e-15);
        }
        let spec = spectrum(&k).unwrap();
        assert!((spec.gap.unwrap() - 1.5).abs() < 1e-12, "{spec:?}");
        let slow = spec.slowest.unwrap();
        assert!((slow.im.abs() - 3f64.sqrt() / 2.0).abs() < 1e-12);
        let db = detailed_balance(&k, &eq.x_bar, 1e-9).unwrap();
        assert!(!db.holds);
        assert!((db.max_violation - 1.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn a_graph_that_is_not_strongly_connected_has_no_unique_equilibrium() {
        let k = k_rows(&[&[-1.0, 0.0], &[1.0, 0.0]]);
        assert_eq!(equilibrium(&k), Err(MacroError::NotStronglyConnected { from: 1, unreachable: 0 }));
    }

    #[test]
    fn a_birth_death_chain_satisfies_eq7() {
        // Rates along a line 0 <-> 1 <-> 2 <-> 3: always reversible.
        let k = k_rows(&[
            &[-0.5, 0.2, 0.0, 0.0],
            &[0.5, -0.9, 0.4, 0.0],
            &[0.0, 0.7, -1.4, 2.0],
            &[0.0, 0.0, 1.0, -2.0],
        ]);
        let eq = equilibrium(&k).unwrap();
        // x_1/x_0 = 0.5/0.2, x_2/x_1 = 0.7/0.4, x_3/x_2 = 1.0/2.0.
        let raw = [1.0, 2.5, 2.5 * 1.75, 2.5 * 1.75 * 0.5];
        let total: f64 = raw.iter().sum();
        for (x, r) in eq.x_bar.iter().zip(raw) {
            assert!((x - r / total).abs() < 1e-14, "{:?}", eq.x_bar);
        }
        assert!(detailed_balance(&k, &eq.x_bar, 1e-9).unwrap().holds);
        assert!(spectrum(&k).unwrap().eigenvalues.iter().all(|e| e.im.abs() < 1e-12));
    }

    #[test]
    fn one_task_has_no_gap() {
        let k = k_rows(&[&[0.0]]);
        assert_eq!(equilibrium(&k).unwrap().x_bar, vec![1.0]);
        let spec = spectrum(&k).unwrap();
        assert_eq!(spec.gap, None);
        assert_eq!(detailed_balance(&k, &[1.0], 1e-9).unwrap().worst_pair, None);
    }
}
