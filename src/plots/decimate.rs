//! Thinning long series for drawing without losing their peaks.

/// Min/max decimation: at most `max_points` points of `points` (taken as `(x, y)`), keeping in
/// each of `(max_points − 2)/2` buckets the points of lowest and highest y, plus the first and
/// last point, in their original order.
///
/// *Buckets.* When x is non-decreasing (a time trace) the buckets are equal intervals of x —
/// one per pixel column when `max_points` is twice the plot width — so the global minimum and
/// maximum of y are always kept and an isolated spike still shows. Otherwise the buckets are
/// equal runs of indices.
///
/// Series no longer than `max_points` come back unchanged; `max_points` below 4 is taken as 4.
/// Non-finite values are neither chosen nor rejected here (the plot functions reject them
/// first); NaN y never wins a min or max.
pub fn decimate_min_max(points: &[(f64, f64)], max_points: usize) -> Vec<(f64, f64)> {
    let max_points = max_points.max(4);
    let n = points.len();
    if n <= max_points {
        return points.to_vec();
    }
    let buckets = (max_points - 2) / 2;
    let sorted = points.windows(2).all(|w| w[0].0 <= w[1].0);
    let (x0, x1) = (points[0].0, points[n - 1].0);
    let by_x = sorted && x1 > x0 && (x1 - x0).is_finite();
    let bucket_of = |i: usize| -> usize {
        let b = if by_x {
            ((points[i].0 - x0) / (x1 - x0) * buckets as f64) as usize
        } else {
            i * buckets / n
        };
        b.min(buckets - 1)
    };
    let mut keep: Vec<usize> = Vec::with_capacity(max_points);
    keep.push(0);
    let mut i = 0;
    while i < n {
        let b = bucket_of(i);
        let (mut lo, mut hi) = (i, i);
        let mut j = i + 1;
        while j < n && bucket_of(j) == b {
            if points[j].1 < points[lo].1 || points[lo].1.is_nan() {
                lo = j;
            }
            if points[j].1 > points[hi].1 || points[hi].1.is_nan() {
                hi = j;
            }
            j += 1;
        }
        keep.push(lo.min(hi));
        keep.push(lo.max(hi));
        i = j;
    }
    keep.push(n - 1);
    keep.sort_unstable();
    keep.dedup();
    keep.into_iter().map(|k| points[k]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_series_are_unchanged() {
        let p = vec![(0.0, 1.0), (1.0, 2.0)];
        assert_eq!(decimate_min_max(&p, 10), p);
    }

    #[test]
    fn keeps_spikes_extremes_and_ends() {
        let n = 200_000;
        let mut p: Vec<(f64, f64)> = (0..n)
            .map(|i| (i as f64 * 1e-3, (i as f64 * 1e-2).sin()))
            .collect();
        p[123_457].1 = 50.0;
        p[4_321].1 = -70.0;
        let d = decimate_min_max(&p, 4000);
        assert!(d.len() <= 4000, "{}", d.len());
        assert!(d.iter().any(|q| q.1 > 49.0));
        assert!(d.iter().any(|q| q.1 < -69.0));
        assert_eq!(d.first(), p.first());
        assert_eq!(d.last(), p.last());
        assert!(d.windows(2).all(|w| w[0].0 <= w[1].0));
    }

    #[test]
    fn unsorted_x_uses_index_buckets() {
        let p: Vec<(f64, f64)> = (0..10_000)
            .map(|i| (((i * 7919) % 10_000) as f64, i as f64))
            .collect();
        let d = decimate_min_max(&p, 100);
        assert!(d.len() <= 100);
        assert!(d.iter().any(|q| q.1 > 9998.0));
        assert!(d.iter().any(|q| q.1 < 0.5));
    }
}
