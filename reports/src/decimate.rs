//! Thinning long series for drawing without losing their envelope.
//!
//! A 2000-step run drawn into a 500 px wide panel has four points per pixel
//! column; writing them all makes large SVGs and shows nothing more. We keep
//! the first and last point and, in each of `(max_points - 2) / 2` equal
//! buckets of the interior, the points with the smallest and the largest
//! value, in their original order. Peaks and overshoots (the paper's
//! "tipping effect" in Fig. 3) therefore survive thinning.

/// Indices of the points to draw, strictly increasing, at most
/// `max(max_points, 4)` of them, always including `0` and `y.len() - 1`,
/// and including an index of the global minimum and of the global maximum.
pub fn decimate_indices(y: &[f64], max_points: usize) -> Vec<usize> {
    let n = y.len();
    let max_points = max_points.max(4);
    if n <= max_points {
        return (0..n).collect();
    }
    let interior = n - 2;
    let buckets = (max_points - 2) / 2;
    let mut keep = Vec::with_capacity(max_points);
    keep.push(0);
    for b in 0..buckets {
        let lo = 1 + b * interior / buckets;
        let hi = 1 + (b + 1) * interior / buckets;
        if lo >= hi {
            continue;
        }
        let (mut imin, mut imax) = (lo, lo);
        for i in lo..hi {
            if y[i] < y[imin] {
                imin = i;
            }
            if y[i] > y[imax] {
                imax = i;
            }
        }
        let (a, b) = if imin <= imax { (imin, imax) } else { (imax, imin) };
        keep.push(a);
        if b != a {
            keep.push(b);
        }
    }
    keep.push(n - 1);
    keep
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn short_series_are_kept_whole() {
        assert_eq!(decimate_indices(&[3.0, 1.0, 2.0], 10), vec![0, 1, 2]);
        assert!(decimate_indices(&[], 10).is_empty());
    }

    #[test]
    fn a_single_spike_survives() {
        let mut y = vec![0.0; 2001];
        y[1234] = 50.0;
        let keep = decimate_indices(&y, 100);
        assert!(keep.contains(&1234), "spike dropped: {keep:?}");
        assert!(keep.len() <= 100);
    }

    proptest! {
        #[test]
        fn keeps_ends_extremes_and_order(
            y in proptest::collection::vec(-1e3f64..1e3, 0..3000),
            max_points in 0usize..400,
        ) {
            let keep = decimate_indices(&y, max_points);
            prop_assert!(keep.len() <= max_points.max(4));
            prop_assert!(keep.windows(2).all(|w| w[0] < w[1]));
            if !y.is_empty() {
                prop_assert_eq!(keep[0], 0);
                prop_assert_eq!(*keep.last().unwrap(), y.len() - 1);
                let min = y.iter().cloned().fold(f64::INFINITY, f64::min);
                let max = y.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
                prop_assert!(keep.iter().any(|&i| y[i] == min));
                prop_assert!(keep.iter().any(|&i| y[i] == max));
            }
        }
    }
}
