//! The number of averages an averaged spectrum shows, measured from its floor.
//!
//! The weights and the window overlap give how many independent spectra an average
//! would hold if every hop's noise were new ([`super::Evidence::averages`]). A signal
//! whose "noise" repeats (a looped buffer, a frozen sensor, a strictly periodic machine
//! with a fixed pattern of lines) averages nothing: every hop adds the same cells, the
//! average keeps the scatter of one spectrum, and thresholds for n averages would call
//! its random cells lines. So the floor is measured: the n whose Gamma(n, 1/n) has the
//! ratio of median to lower decile of the floor-normalised cells (a ratio: free of the
//! floor's scale; low quantiles: free of the real lines). The theory's n stands unless the measured n is
//! clearly below it (beyond three standard deviations of the estimate); then the measured.

use super::gamma::averaged_threshold;

/// Fewest usable cells for a measurement (below: the theory's n is kept).
const MIN_CELLS: usize = 200;
/// The two quantiles compared: the median and the lower decile, both below the few real
/// lines an average may hold (up to half the cells could be lines).
const P_LOW: f64 = 0.1;
const P_HIGH: f64 = 0.5;
/// Standard deviation of ln(measured n) times sqrt(cells): n ~ 1 / (q50 - q10)^2, and
/// the difference of the two quantiles of N cells scatters by 1.37 / sqrt(N) of itself
/// (quantile variances and covariance of a normal).
const LOG_SD_SQRT_CELLS: f64 = 2.73;
/// The table of [`quantile_ratio`]: n from 1 to 1e4, ln-spaced.
const TABLE_POINTS: usize = 64;
const TABLE_MAX_N: f64 = 1e4;

/// q50 / q10 of Gamma(n, 1/n), exact (ln 2 / ln(10/9) = 6.58 at n = 1; 1 + 1.28 / sqrt(n)
/// for large n), at the ln-spaced points of the table, computed once.
fn quantile_ratio_table() -> &'static [(f64, f64)] {
    static TABLE: std::sync::OnceLock<Vec<(f64, f64)>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        (0..TABLE_POINTS)
            .map(|i| {
                let ln_n = TABLE_MAX_N.ln() * i as f64 / (TABLE_POINTS - 1) as f64;
                let n = ln_n.exp();
                let ratio =
                    averaged_threshold(n, 1.0 - P_HIGH) / averaged_threshold(n, 1.0 - P_LOW);
                (ln_n, ratio)
            })
            .collect()
    })
}

/// The n in [1, `at_most`] whose quantile ratio is `ratio` (the table, linear in ln n).
fn averages_of_ratio(ratio: f64, at_most: f64) -> f64 {
    let table = quantile_ratio_table();
    let at_most = at_most.max(1.0);
    let Some(&(_, first)) = table.first() else {
        return at_most;
    };
    if !ratio.is_finite() || ratio >= first {
        return 1.0;
    }
    let n = table
        .windows(2)
        .find(|w| ratio >= w[1].1)
        .map_or(TABLE_MAX_N, |w| {
            let ((x0, r0), (x1, r1)) = (w[0], w[1]);
            let f = if r0 > r1 {
                (r0 - ratio) / (r0 - r1)
            } else {
                0.0
            };
            (x0 + f * (x1 - x0)).exp()
        });
    n.min(at_most)
}

/// The effective number of averages of a floor-normalised spectrum `z` (cells with z > 0
/// are used; masked and unnormalised cells are 0): `theory` unless the cells' scatter
/// shows clearly fewer (then the measured n, at least 1). With fewer than 200 usable
/// cells `theory` is returned unchanged.
pub fn measured_averages(z: &[f64], theory: f64) -> f64 {
    let theory = theory.max(1.0);
    if theory == 1.0 {
        return 1.0;
    }
    let mut cells: Vec<f64> = z.iter().copied().filter(|v| *v > 0.0).collect();
    if cells.len() < MIN_CELLS {
        return theory;
    }
    let n = cells.len();
    let quantile = |cells: &mut [f64], p: f64| {
        let k = ((p * n as f64) as usize).min(n - 1);
        *cells.select_nth_unstable_by(k, f64::total_cmp).1
    };
    let low = quantile(&mut cells, P_LOW);
    let high = quantile(&mut cells, P_HIGH);
    if low <= 0.0 {
        return 1.0;
    }
    let measured = averages_of_ratio(high / low, theory);
    let three_sd = (3.0 * LOG_SD_SQRT_CELLS / (n as f64).sqrt()).exp();
    if measured * three_sd >= theory {
        theory
    } else {
        measured
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ratio_table_inverts_the_gamma_quantiles() {
        let table = quantile_ratio_table();
        assert!((table[0].1 - std::f64::consts::LN_2 / (10.0f64 / 9.0).ln()).abs() < 1e-6);
        assert!(table.windows(2).all(|w| w[1].1 < w[0].1));
        for n in [1.0, 2.0, 5.0, 20.0, 100.0, 3000.0] {
            let ratio = averaged_threshold(n, 1.0 - P_HIGH) / averaged_threshold(n, 1.0 - P_LOW);
            let back = averages_of_ratio(ratio, 1e4);
            assert!((back / n - 1.0).abs() < 0.01, "{n}: {back}");
        }
    }

    /// Means of `n` exponential cells (deterministic LCG), `cells` of them.
    fn averaged_cells(n: usize, cells: usize, seed: u64) -> Vec<f64> {
        let mut state = seed;
        let mut uniform = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        (0..cells)
            .map(|_| (0..n).map(|_| -uniform().ln()).sum::<f64>() / n as f64)
            .collect()
    }

    #[test]
    fn an_average_shows_its_averages_and_a_repeated_spectrum_shows_one() {
        for n in [1usize, 4, 16, 40] {
            let z = averaged_cells(n, 2000, 7 + n as u64);
            let m = measured_averages(&z, 100.0);
            assert!((m / n as f64 - 1.0).abs() < 0.2, "{n}: {m}");
            // within the estimate's scatter of the theory: the theory
            assert_eq!(measured_averages(&z, 1.1 * n as f64), 1.1 * n as f64);
        }
        // the same spectrum added 40 times is still one spectrum
        let z = averaged_cells(1, 2000, 3);
        assert!(measured_averages(&z, 40.0) < 1.3);
        // never above the theory, a few strong lines do not matter, too few cells: theory
        let mut z = averaged_cells(40, 2000, 5);
        assert_eq!(measured_averages(&z, 10.0), 10.0);
        z.iter_mut().step_by(50).for_each(|v| *v = 30.0);
        assert_eq!(measured_averages(&z, 45.0), 45.0);
        assert_eq!(measured_averages(&z[..100], 60.0), 60.0);
        assert_eq!(measured_averages(&z, 1.0), 1.0);
    }
}
