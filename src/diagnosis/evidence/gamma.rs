//! Tail of the mean of n exponential cells, for averaged spectra.
//!
//! One squared-envelope bin of Gaussian noise, divided by its mean floor, is exponential
//! with mean 1. The (weighted) average of such bins over hops is, by moment matching,
//! Gamma(n, 1/n) with n the effective number of averages: P(z > t) = Q(n, n t), Q the
//! upper regularised incomplete gamma function. For n = 1 this is e^-t exactly.

/// ln Gamma(x) for x > 0 (Lanczos, g = 7, 9 terms: ~1e-15 relative).
fn ln_gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // reflection
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let t = x + 7.5;
    let mut a = C[0];
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// Upper regularised incomplete gamma Q(a, x) = Gamma(a, x) / Gamma(a), a > 0, x >= 0
/// (series below a + 1, Lentz continued fraction above; Numerical Recipes 6.2).
pub fn upper_regularized_gamma(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 1.0;
    }
    let log_prefactor = -x + a * x.ln() - ln_gamma(a);
    if x < a + 1.0 {
        let (mut term, mut sum, mut ap) = (1.0 / a, 1.0 / a, a);
        for _ in 0..1000 {
            ap += 1.0;
            term *= x / ap;
            sum += term;
            if term.abs() < sum.abs() * 1e-16 {
                break;
            }
        }
        (1.0 - sum * log_prefactor.exp()).clamp(0.0, 1.0)
    } else {
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..1000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < tiny {
                d = tiny;
            }
            c = b + an / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let delta = d * c;
            h *= delta;
            if (delta - 1.0).abs() < 1e-16 {
                break;
            }
        }
        (log_prefactor.exp() * h).clamp(0.0, 1.0)
    }
}

/// P(z > t) for z the mean of `averages` exponential cells of mean 1 (Gamma(n, 1/n));
/// `averages` below 1 counts as 1.
pub fn averaged_tail(averages: f64, t: f64) -> f64 {
    let n = averages.max(1.0);
    if n == 1.0 {
        return (-t.max(0.0)).exp();
    }
    upper_regularized_gamma(n, n * t)
}

/// The threshold t with [`averaged_tail`]`(averages, t) = p`, p in (0, 1): for one
/// spectrum -ln p; thresholds fall towards 1 (the mean) as the averages grow.
pub fn averaged_threshold(averages: f64, p: f64) -> f64 {
    let p = p.clamp(1e-300, 1.0 - 1e-12);
    let n = averages.max(1.0);
    if n == 1.0 {
        return -p.ln();
    }
    // the tail of the mean-1 Gamma(n >= 1) lies below e^-t beyond its mode, so -ln p
    // (plus a margin for p near 1/2) brackets the root; bisection on a monotone tail
    let (mut lo, mut hi) = (0.0, -p.ln() + 2.0);
    while averaged_tail(n, hi) > p {
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if averaged_tail(n, mid) > p {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-12 * hi {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// The median of the mean of `averages` exponential cells of mean 1 (ln 2 for one).
pub fn averaged_median(averages: f64) -> f64 {
    if averages.max(1.0) == 1.0 {
        return std::f64::consts::LN_2;
    }
    averaged_threshold(averages, 0.5)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_average_is_the_exponential_tail() {
        assert_eq!(averaged_threshold(1.0, 1e-3), -(1e-3f64).ln());
        assert_eq!(averaged_median(1.0), std::f64::consts::LN_2);
        // the general code agrees with the exponential where both apply
        assert!((upper_regularized_gamma(1.0, 3.0) - (-3.0f64).exp()).abs() < 1e-14);
        assert!((upper_regularized_gamma(1.0, 0.2) - (-0.2f64).exp()).abs() < 1e-14);
    }

    #[test]
    fn integer_shape_matches_the_poisson_sum() {
        // Q(k, x) = e^-x sum_{i<k} x^i / i!
        for (k, x) in [(3u32, 1.5), (10, 7.0), (10, 25.0), (30, 45.0)] {
            let mut term = 1.0;
            let mut sum = 1.0;
            for i in 1..k {
                term *= x / f64::from(i);
                sum += term;
            }
            let exact = (-x).exp() * sum;
            let q = upper_regularized_gamma(f64::from(k), x);
            assert!(
                (q - exact).abs() <= 1e-12 * exact.max(1e-300),
                "{k} {x}: {q} {exact}"
            );
        }
    }

    #[test]
    fn thresholds_invert_the_tail_and_shrink_with_averages() {
        let mut last = f64::INFINITY;
        for n in [1.5, 4.0, 16.0, 60.0] {
            let t = averaged_threshold(n, 1e-6);
            assert!((averaged_tail(n, t) / 1e-6 - 1.0).abs() < 1e-6, "{n}");
            assert!(t < last && t > 1.0, "{n}: {t}");
            last = t;
            let m = averaged_median(n);
            // median of Gamma(n, 1/n) ~ 1 - 1/(3n)
            assert!((m - (1.0 - 1.0 / (3.0 * n))).abs() < 0.02, "{n}: {m}");
        }
    }

    #[test]
    fn a_simulated_average_of_exponentials_follows_the_gamma_tail() {
        // 200k means of 8 exponential cells (deterministic LCG): the empirical tail at
        // the 1e-3 threshold is 1e-3 within sampling error, the exponential's is far off.
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1);
            ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let n = 8;
        let t = averaged_threshold(n as f64, 1e-3);
        let trials = 200_000;
        let over = (0..trials)
            .filter(|_| (0..n).map(|_| -uniform().ln()).sum::<f64>() / n as f64 > t)
            .count();
        let rate = over as f64 / trials as f64;
        assert!((rate - 1e-3).abs() < 3.5e-4, "{rate} at t = {t}");
        assert!(t < 0.5 * -(1e-3f64).ln());
    }
}
