//! The health index: how far a point's indicators stand from their healthy baseline,
//! in robust standard deviations. It is the [`AGREEING_INDICATORS`]-th largest robust
//! z-score: a change counts only as far as at least two indicators see it (a loose
//! sensor cable or a shock moves one or two, a speed change the velocity; a defect
//! moves several at once), and it is not diluted by the indicators a given defect
//! leaves alone (the crest factor of a bearing whose RMS rises with its peak).

use super::indicators::INDICATOR_COUNT;

/// How many indicators must agree.
pub const AGREEING_INDICATORS: usize = 2;

/// The health index of one point's z-scores (0 = the baseline's median; 4 = at least two
/// indicators four robust standard deviations above it). NaN in, NaN out.
pub fn health_index(z: &[f64; INDICATOR_COUNT]) -> f64 {
    if z.iter().any(|v| v.is_nan()) {
        return f64::NAN;
    }
    let mut sorted = *z;
    sorted.sort_by(|a, b| b.total_cmp(a));
    sorted[AGREEING_INDICATORS - 1]
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn one_indicator_alone_does_not_count() {
        let mut z = [0.0; INDICATOR_COUNT];
        z[3] = 10.0;
        assert_eq!(health_index(&z), 0.0);
        z[1] = 6.0;
        assert_eq!(health_index(&z), 6.0);
        z[0] = f64::NAN;
        assert!(health_index(&z).is_nan());
    }

    proptest! {
        #[test]
        fn two_indicators_reach_it(z in proptest::array::uniform7(-20.0f64..20.0)) {
            let hi = health_index(&z);
            prop_assert!(z.iter().filter(|v| **v >= hi).count() >= 2);
            prop_assert!(z.iter().filter(|v| **v > hi).count() <= 1);
        }
    }
}
