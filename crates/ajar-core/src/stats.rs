//! The order statistics ajar reports: the median and quantiles of a list of samples.
//!
//! One definition of each for the whole workspace, so that every "median" printed by a benchmark,
//! the study or the detector's evaluation means the same thing:
//!
//! - [`median`]: the middle sample of an odd count, the mean of the two middle samples of an even
//!   count.
//! - [`quantile`]: the `q`-quantile by nearest rank without interpolation, the sample at index
//!   `min(floor(q n), n - 1)` of the sorted list, which is the smallest sample `x` with more than
//!   a fraction `q` of the samples at or below it (`q = 1` gives the largest). For an even count
//!   `quantile(v, 0.5)` is the upper of the two middle samples, not [`median`]: report the
//!   median with [`median`], spreads (p90, p99) with [`quantile`].
//!
//! Both sort a copy with [`f64::total_cmp`], so NaNs never panic: a positive NaN sorts above
//! every number and a negative NaN below. Both return `None` for an empty list.
//!
//! Not for: weighted samples, running (streaming) estimates, or interval estimates (the study's
//! Wilson intervals live in `ajar-eval`).

/// A sorted copy of `values` (NaN-safe, by [`f64::total_cmp`]).
fn sorted(values: &[f64]) -> Vec<f64> {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted
}

/// The median: the middle value of an odd count, the mean of the two middle values of an even
/// count; `None` for an empty list.
pub fn median(values: &[f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let sorted = sorted(values);
    let n = sorted.len();
    Some(if n % 2 == 1 {
        sorted[n / 2]
    } else {
        (sorted[n / 2 - 1] + sorted[n / 2]) / 2.0
    })
}

/// The `q`-quantile by nearest rank, without interpolation: the sample at index
/// `min(floor(q n), n - 1)` of the sorted list (see the module documentation). `None` for an
/// empty list or a `q` outside `[0, 1]` (NaN included).
pub fn quantile(values: &[f64], q: f64) -> Option<f64> {
    if values.is_empty() || !(0.0..=1.0).contains(&q) {
        return None;
    }
    let sorted = sorted(values);
    let n = sorted.len();
    let index = ((q * n as f64).floor() as usize).min(n - 1);
    Some(sorted[index])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medians_of_odd_and_even_lists() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), Some(2.5));
        assert_eq!(median(&[7.0]), Some(7.0));
        assert_eq!(median(&[]), None);
    }

    #[test]
    fn medians_do_not_panic_on_nan() {
        // A positive NaN sorts last: the median of the numbers below it stays finite.
        assert_eq!(median(&[f64::NAN, 1.0, 2.0]), Some(2.0));
        assert!(median(&[f64::NAN, 1.0]).is_some_and(f64::is_nan));
    }

    #[test]
    fn quantiles_by_nearest_rank() {
        let v: Vec<f64> = (1..=10).rev().map(f64::from).collect();
        assert_eq!(quantile(&v, 0.0), Some(1.0));
        assert_eq!(quantile(&v, 0.5), Some(6.0));
        assert_eq!(quantile(&v, 0.9), Some(10.0));
        assert_eq!(quantile(&v, 0.89), Some(9.0));
        assert_eq!(quantile(&v, 1.0), Some(10.0));
        assert_eq!(quantile(&[4.0, 1.0, 3.0], 0.5), Some(3.0));
        assert_eq!(quantile(&[], 0.5), None);
        assert_eq!(quantile(&v, 1.5), None);
        assert_eq!(quantile(&v, f64::NAN), None);
    }

    #[test]
    fn quantile_index_matches_integer_arithmetic() {
        // `floor(0.9 n)` in floating point is the integer `9 n / 10` for every count in use.
        for n in 1..=5000usize {
            let v: Vec<f64> = (0..n).map(|i| i as f64).collect();
            assert_eq!(
                quantile(&v, 0.9),
                Some(((n * 9 / 10).min(n - 1)) as f64),
                "{n}"
            );
            assert_eq!(quantile(&v, 0.5), Some((n / 2) as f64), "{n}");
        }
    }
}
