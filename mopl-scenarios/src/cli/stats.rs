//! Summary statistics of benchmark figures: mean, sample standard deviation, median and
//! quartiles, min, max.

use serde::Serialize;

/// Five figures that summarise a set of values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Summary {
    /// Arithmetic mean.
    pub mean: f64,
    /// Sample standard deviation (n − 1 in the denominator); 0 for fewer than two values.
    pub std: f64,
    /// Middle value; the mean of the two middle values for an even count.
    pub median: f64,
    /// First quartile, interpolated linearly between the sorted values (the median is the
    /// same rule's second), for box plots.
    pub q1: f64,
    /// Third quartile, likewise.
    pub q3: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
}

impl Summary {
    /// Summarises `values`; all figures are 0 when there are none (no solved run), so the
    /// JSON stays plain numbers rather than nulls.
    pub fn of(values: &[f64]) -> Summary {
        let n = values.len();
        if n == 0 {
            return Summary {
                mean: 0.0,
                std: 0.0,
                median: 0.0,
                q1: 0.0,
                q3: 0.0,
                min: 0.0,
                max: 0.0,
            };
        }
        let mean = values.iter().sum::<f64>() / n as f64;
        let std = if n > 1 {
            let ss: f64 = values.iter().map(|v| (v - mean) * (v - mean)).sum();
            (ss / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        let median = if n % 2 == 1 {
            sorted[n / 2]
        } else {
            0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
        };
        // The value at fraction p of the way from the first sorted value to the last.
        let quantile = |p: f64| {
            let at = p * (n - 1) as f64;
            let (i, t) = (at.floor() as usize, at.fract());
            match sorted.get(i + 1) {
                Some(next) => sorted[i] + t * (next - sorted[i]),
                None => sorted[i],
            }
        };
        Summary {
            mean,
            std,
            median,
            q1: quantile(0.25),
            q3: quantile(0.75),
            min: sorted[0],
            max: sorted[n - 1],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_gives_zeros() {
        let s = Summary::of(&[]);
        assert_eq!(
            (s.mean, s.std, s.median, s.min, s.max),
            (0.0, 0.0, 0.0, 0.0, 0.0)
        );
    }

    #[test]
    fn single_value_has_zero_std() {
        let s = Summary::of(&[3.5]);
        assert_eq!(
            (s.mean, s.std, s.median, s.min, s.max),
            (3.5, 0.0, 3.5, 3.5, 3.5)
        );
    }

    #[test]
    fn odd_count() {
        let s = Summary::of(&[5.0, 1.0, 3.0]);
        assert_eq!(s.mean, 3.0);
        assert_eq!(s.median, 3.0);
        assert_eq!((s.min, s.max), (1.0, 5.0));
        // Sample variance: ((2² + 2² + 0) / 2) = 4.
        assert!((s.std - 2.0).abs() < 1e-12);
    }

    #[test]
    fn even_count_median_is_mean_of_middle_pair() {
        let s = Summary::of(&[4.0, 1.0, 2.0, 3.0]);
        assert_eq!(s.median, 2.5);
        assert_eq!(s.mean, 2.5);
        // Sample std of 1, 2, 3, 4 is sqrt(5/3).
        assert!((s.std - (5.0_f64 / 3.0).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn quartiles_interpolate_between_sorted_values() {
        // Positions 0.25 · 4 = 1 and 0.75 · 4 = 3 of 1, 2, 3, 4, 5: exactly 2 and 4.
        let s = Summary::of(&[5.0, 3.0, 1.0, 4.0, 2.0]);
        assert_eq!((s.q1, s.median, s.q3), (2.0, 3.0, 4.0));
        // Positions 0.75 and 2.25 of 10, 20, 30, 40.
        let s = Summary::of(&[40.0, 10.0, 30.0, 20.0]);
        assert_eq!((s.q1, s.median, s.q3), (17.5, 25.0, 32.5));
        let s = Summary::of(&[7.0]);
        assert_eq!((s.q1, s.q3), (7.0, 7.0));
    }

    #[test]
    fn known_sample_std() {
        // The classic example: population std 2, sample std sqrt(32/7).
        let v = [2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0];
        let s = Summary::of(&v);
        assert_eq!(s.mean, 5.0);
        assert!((s.std - (32.0_f64 / 7.0).sqrt()).abs() < 1e-12);
        assert_eq!(s.median, 4.5);
    }
}
