//! Small-sample statistics for reports: mean, standard error, Student-t 95 % intervals (also of
//! paired differences), Wilson 95 % intervals of success rates, and exact intervals and tests for
//! counts of rare events (objects lost).

use serde::Serialize;

/// The normal 97.5 % quantile.
pub const Z_975: f64 = 1.959_963_984_540_054;

/// Student's t 97.5 % quantiles for 1 to 30 degrees of freedom (standard tables).
const T_975: [f64; 30] = [
    12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
    2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
    2.052, 2.048, 2.045, 2.042,
];

/// A closed interval `[lo, hi]`, serialised as a two-element array.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Interval {
    pub lo: f64,
    pub hi: f64,
}

impl Serialize for Interval {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        [self.lo, self.hi].serialize(s)
    }
}

impl Interval {
    /// No interval (from fewer than two values): serialised as `[null, null]`.
    pub const UNKNOWN: Self = Self {
        lo: f64::NAN,
        hi: f64::NAN,
    };

    /// `[lo, hi]` as percentages, e.g. `[36%, 80%]`.
    pub fn percent(&self) -> String {
        format!("[{:.0}%, {:.0}%]", 100.0 * self.lo, 100.0 * self.hi)
    }

    /// `[lo, hi]` with two decimals, or `n/a`.
    pub fn two_decimals(&self) -> String {
        if self.lo.is_nan() || self.hi.is_nan() {
            "n/a".into()
        } else {
            format!("[{:.2}, {:.2}]", self.lo, self.hi)
        }
    }
}

/// Student's t 97.5 % quantile for `df` degrees of freedom (the table up to 30, then the Cornish-Fisher
/// expansion around the normal quantile, within 1e-3 of the exact value there).
pub fn t_975(df: usize) -> f64 {
    match df {
        0 => f64::INFINITY,
        1..=30 => T_975[df - 1],
        _ => {
            let (z, n) = (Z_975, df as f64);
            z + (z.powi(3) + z) / (4.0 * n)
                + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * n * n)
        }
    }
}

/// Mean, standard error and 95 % interval of a sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SampleSummary {
    pub n: usize,
    pub mean: f64,
    /// Sample standard deviation (n - 1).
    pub sd: f64,
    /// `sd / sqrt(n)`.
    pub se: f64,
    /// `mean ± t(0.975, n - 1) * se`; unknown (NaN, `null` in JSON) for fewer than two values.
    pub ci95: Interval,
}

/// Summarises `values` (empty: NaN mean).
pub fn summarise(values: &[f64]) -> SampleSummary {
    let n = values.len();
    if n == 0 {
        return SampleSummary {
            n,
            mean: f64::NAN,
            sd: f64::NAN,
            se: f64::NAN,
            ci95: Interval::UNKNOWN,
        };
    }
    let mean = values.iter().sum::<f64>() / n as f64;
    let sd = if n > 1 {
        (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
    } else {
        0.0
    };
    let se = sd / (n as f64).sqrt();
    let ci95 = if n > 1 {
        let half = t_975(n - 1) * se;
        Interval {
            lo: mean - half,
            hi: mean + half,
        }
    } else {
        Interval::UNKNOWN
    };
    SampleSummary {
        n,
        mean,
        sd,
        se,
        ci95,
    }
}

/// The summary of the paired differences `a[i] - b[i]` (the same bins seen by two policies).
pub fn paired_difference(a: &[f64], b: &[f64]) -> SampleSummary {
    assert_eq!(a.len(), b.len(), "paired samples have equal length");
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    summarise(&d)
}

/// In how many pairs `a[i]` is below, equal to and above `b[i]` (the same bins seen twice).
pub fn order_counts(a: &[f64], b: &[f64]) -> (usize, usize, usize) {
    let count = |f: fn(f64, f64) -> bool| a.iter().zip(b).filter(|(x, y)| f(**x, **y)).count();
    (
        count(|x, y| x < y),
        count(|x, y| x == y),
        count(|x, y| x > y),
    )
}

/// The Wilson score 95 % interval of `successes` out of `trials` (0 trials: `[0, 1]`).
pub fn wilson_interval(successes: usize, trials: usize) -> Interval {
    if trials == 0 {
        return Interval { lo: 0.0, hi: 1.0 };
    }
    let (n, z) = (trials as f64, Z_975);
    let p = successes as f64 / n;
    let denominator = 1.0 + z * z / n;
    let centre = (p + z * z / (2.0 * n)) / denominator;
    let half = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt() / denominator;
    Interval {
        lo: (centre - half).max(0.0),
        hi: (centre + half).min(1.0),
    }
}

/// P(X <= k) for X Poisson with mean `lambda` (summed in logs, so large means do not underflow).
pub fn poisson_cdf(k: usize, lambda: f64) -> f64 {
    if lambda <= 0.0 {
        return 1.0;
    }
    let (mut log_term, mut sum) = (-lambda, 0.0);
    for i in 0..=k {
        if i > 0 {
            log_term += lambda.ln() - (i as f64).ln();
        }
        sum += log_term.exp();
    }
    sum.min(1.0)
}

/// The exact (Garwood) 95 % interval of a Poisson mean from one observed `count`: the means under
/// which a count at least this large, or at most this large, has probability 2.5 %.
pub fn poisson_interval(count: usize) -> Interval {
    // Both bounds solve a monotone equation in the mean: bisection to well under 1e-9.
    let solve = |f: &dyn Fn(f64) -> bool| {
        let (mut lo, mut hi) = (0.0f64, 50.0 + 10.0 * count as f64);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(mid) { hi = mid } else { lo = mid }
        }
        0.5 * (lo + hi)
    };
    let lo = match count {
        0 => 0.0,
        k => solve(&|m| 1.0 - poisson_cdf(k - 1, m) >= 0.025),
    };
    Interval {
        lo,
        hi: solve(&|m| poisson_cdf(count, m) <= 0.025),
    }
}

/// The exact 95 % interval of a rate from `count` events over `exposure` units (e.g. objects lost
/// over bins): [`poisson_interval`] divided by the exposure (at least 1).
pub fn poisson_rate_interval(count: usize, exposure: usize) -> Interval {
    let i = poisson_interval(count);
    let n = exposure.max(1) as f64;
    Interval {
        lo: i.lo / n,
        hi: i.hi / n,
    }
}

/// Two-sided exact p-value that two counts of rare events over the same exposure (the same bins)
/// come from one rate: given their sum, each count is binomial with p = 1/2.
pub fn equal_rate_p_value(a: usize, b: usize) -> f64 {
    let n = a + b;
    // P(X <= min) for X ~ Binomial(n, 1/2), from log binomial coefficients.
    let ln_choose = |k: usize| -> f64 {
        (1..=k)
            .map(|i| ((n - k + i) as f64).ln() - (i as f64).ln())
            .sum()
    };
    let tail: f64 = (0..=a.min(b))
        .map(|k| (ln_choose(k) - n as f64 * std::f64::consts::LN_2).exp())
        .sum();
    (2.0 * tail).min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn summary_matches_a_hand_calculation() {
        // 2, 4, 4, 5, 7: mean 4.4, squared deviations 5.76 + 0.16 + 0.16 + 0.36 + 6.76 = 13.2,
        // sd = sqrt(13.2 / 4) = 1.81659, se = 1.81659 / sqrt(5) = 0.81240, t(0.975, 4) = 2.776,
        // half width 2.25523.
        let s = summarise(&[2.0, 4.0, 4.0, 5.0, 7.0]);
        assert_eq!(s.n, 5);
        assert!(close(s.mean, 4.4, 1e-12));
        assert!(close(s.sd, 1.816_590, 1e-6), "{s:?}");
        assert!(close(s.se, 0.812_404, 1e-6), "{s:?}");
        assert!(close(s.ci95.lo, 2.144_77, 1e-4), "{s:?}");
        assert!(close(s.ci95.hi, 6.655_23, 1e-4), "{s:?}");
        let one = summarise(&[3.0]);
        assert_eq!((one.mean, one.se), (3.0, 0.0));
        assert!(one.ci95.lo.is_nan() && one.ci95.hi.is_nan(), "{one:?}");
        assert_eq!(one.ci95.two_decimals(), "n/a");
        assert_eq!(
            serde_json::to_string(&one.ci95).unwrap(),
            "[null,null]",
            "an unknown interval is null in the report"
        );
        assert!(summarise(&[]).mean.is_nan());
    }

    #[test]
    fn paired_difference_matches_a_hand_calculation() {
        // Differences 1, 2, 0, 3: mean 1.5, sd sqrt(5 / 3) = 1.29099, se 0.645497, t(3) = 3.182,
        // half width 2.05397.
        let d = paired_difference(&[3.0, 5.0, 2.0, 6.0], &[2.0, 3.0, 2.0, 3.0]);
        assert!(close(d.mean, 1.5, 1e-12));
        assert!(close(d.se, 0.645_497, 1e-6), "{d:?}");
        assert!(close(d.ci95.lo, -0.553_97, 1e-4), "{d:?}");
        assert!(close(d.ci95.hi, 3.553_97, 1e-4), "{d:?}");
    }

    #[test]
    fn order_counts_by_hand() {
        assert_eq!(
            order_counts(&[1.0, 2.0, 3.0, 3.0], &[2.0, 2.0, 1.0, 0.0]),
            (1, 1, 2)
        );
    }

    #[test]
    fn wilson_matches_a_hand_calculation() {
        // 9 of 15: p = 0.6, z^2 = 3.84146; denominator 1.256097; centre (0.6 + 0.128049) / 1.256097
        // = 0.579612; half 1.959964 * sqrt(0.016 + 0.004268) / 1.256097 = 0.222178.
        let w = wilson_interval(9, 15);
        assert!(close(w.lo, 0.357_4, 1e-3), "{w:?}");
        assert!(close(w.hi, 0.801_8, 1e-3), "{w:?}");
        // The edges stay inside [0, 1] and 0 of n is not a point at 0.
        let zero = wilson_interval(0, 10);
        assert_eq!(zero.lo, 0.0);
        assert!(close(zero.hi, 0.277_5, 1e-3), "{zero:?}");
        assert_eq!(wilson_interval(0, 0), Interval { lo: 0.0, hi: 1.0 });
        let all = wilson_interval(10, 10);
        assert!(
            close(all.lo, 0.722_5, 1e-3) && close(all.hi, 1.0, 1e-12),
            "{all:?}"
        );
    }

    #[test]
    fn t_quantiles_join_the_normal() {
        assert_eq!(t_975(29), 2.045);
        // Exact t(0.975, 40) = 2.0211, t(0.975, 120) = 1.9799.
        assert!(close(t_975(40), 2.0211, 1e-3), "{}", t_975(40));
        assert!(close(t_975(120), 1.9799, 1e-3), "{}", t_975(120));
        assert!(t_975(0).is_infinite());
    }
    #[test]
    fn poisson_intervals_match_the_garwood_table() {
        // Garwood (1936): 0 -> [0, 3.689], 1 -> [0.0253, 5.572], 2 -> [0.242, 7.225],
        // 10 -> [4.795, 18.39]; the bounds of 0 and 1 by hand: -ln 0.025 and -ln 0.975.
        let i0 = poisson_interval(0);
        assert_eq!(i0.lo, 0.0);
        assert!(close(i0.hi, -(0.025f64.ln()), 1e-6), "{i0:?}");
        let i1 = poisson_interval(1);
        assert!(close(i1.lo, -(0.975f64.ln()), 1e-6), "{i1:?}");
        assert!(close(i1.hi, 5.572, 1e-3), "{i1:?}");
        let i2 = poisson_interval(2);
        assert!(
            close(i2.lo, 0.242, 1e-3) && close(i2.hi, 7.225, 1e-3),
            "{i2:?}"
        );
        let i10 = poisson_interval(10);
        assert!(
            close(i10.lo, 4.795, 1e-3) && close(i10.hi, 18.39, 1e-2),
            "{i10:?}"
        );
        // As a rate: 2 objects lost over 30 bins.
        let r = poisson_rate_interval(2, 30);
        assert!(
            close(r.lo, 0.242 / 30.0, 1e-4) && close(r.hi, 7.225 / 30.0, 1e-4),
            "{r:?}"
        );
        // e^-2 (1 + 2 + 2): P(X <= 2) at mean 2.
        assert!(close(poisson_cdf(2, 2.0), 5.0 * (-2.0f64).exp(), 1e-12));
        assert_eq!(poisson_cdf(3, 0.0), 1.0);
    }

    #[test]
    fn equal_rates_by_hand() {
        // 2 against 6: P(X <= 2) for Binomial(8, 1/2) = (1 + 8 + 28) / 256, doubled.
        assert!(close(equal_rate_p_value(2, 6), 74.0 / 256.0, 1e-12));
        assert!(close(equal_rate_p_value(6, 2), 74.0 / 256.0, 1e-12));
        // 0 against 5: 2 / 32.
        assert!(close(equal_rate_p_value(0, 5), 2.0 / 32.0, 1e-12));
        assert_eq!(equal_rate_p_value(4, 4), 1.0);
        assert_eq!(equal_rate_p_value(0, 0), 1.0);
    }
}
