//! The health index: how far a point's indicators stand from their healthy baseline,
//! in robust standard deviations. It is the mean of the [`AGREEING_INDICATORS`] largest
//! robust z-scores: a change counts when at least two indicators see it (a loose sensor
//! cable or a shock moves the kurtosis and the peak, a speed change the velocity; a
//! defect moves several at once), and it is not diluted by the indicators a given
//! defect leaves alone (the crest factor of a bearing whose RMS rises with its peak).

use super::indicators::INDICATOR_COUNT;

/// How many of the largest z-scores are averaged.
pub const AGREEING_INDICATORS: usize = 2;

/// The health index of one point's z-scores (0 = the baseline's median; 4 = four robust
/// standard deviations above it on the two indicators that moved most). NaN in, NaN out.
pub fn health_index(z: &[f64; INDICATOR_COUNT]) -> f64 {
    if z.iter().any(|v| v.is_nan()) {
        return f64::NAN;
    }
    let mut sorted = *z;
    sorted.sort_by(|a, b| b.total_cmp(a));
    sorted[..AGREEING_INDICATORS].iter().sum::<f64>() / AGREEING_INDICATORS as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn one_indicator_alone_counts_half() {
        let mut z = [0.0; INDICATOR_COUNT];
        z[3] = 10.0;
        assert_eq!(health_index(&z), 5.0);
        z[1] = 6.0;
        assert_eq!(health_index(&z), 8.0);
        z[0] = f64::NAN;
        assert!(health_index(&z).is_nan());
    }

    proptest! {
        #[test]
        fn between_the_second_largest_and_the_largest(z in proptest::array::uniform7(-20.0f64..20.0)) {
            let hi = health_index(&z);
            let mut s = z;
            s.sort_by(|a, b| b.total_cmp(a));
            prop_assert!(hi <= s[0] + 1e-12 && hi >= s[1] - 1e-12);
        }
    }
}
