//! Look-alike lines of the envelope spectrum (shaft and mains harmonics), masked
//! before the fault search so that they can neither raise the floor nor pass as a fault.

/// Mask of look-alike bins: every k x f_r (k >= 1) within `shaft_tolerance` (relative, at
/// least one bin) and every k x mains within max(2 bins, 0.3 Hz), up to `max_hz`.
pub fn lookalike_mask(
    n_bins: usize,
    step_hz: f64,
    max_hz: f64,
    shaft_hz: f64,
    shaft_tolerance: f64,
    mains_hz: &[f64],
) -> Vec<bool> {
    let mut mask = vec![false; n_bins];
    let mut mark = |centre: f64, half_hz: f64| {
        let lo = ((centre - half_hz) / step_hz).round().max(0.0) as usize;
        let hi = ((centre + half_hz) / step_hz).round().max(0.0) as usize;
        for m in mask.iter_mut().take(hi.saturating_add(1)).skip(lo) {
            *m = true;
        }
    };
    if shaft_hz > 0.0 {
        let mut k = 1.0;
        while k * shaft_hz <= max_hz {
            let f = k * shaft_hz;
            mark(f, (shaft_tolerance * f).max(step_hz));
            k += 1.0;
        }
    }
    for &mains in mains_hz.iter().filter(|m| **m > 0.0) {
        let mut k = 1.0;
        while k * mains <= max_hz {
            mark(k * mains, (2.0 * step_hz).max(0.3));
            k += 1.0;
        }
    }
    mask
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shaft_and_mains_harmonics_are_masked() {
        let m = lookalike_mask(2000, 0.1, 190.0, 29.95, 0.003, &[60.0]);
        assert!(m[(29.95 / 0.1_f64).round() as usize]);
        assert!(m[(5.0 * 29.95 / 0.1_f64).round() as usize]);
        assert!(m[1200]);
        assert!(!m[(162.18 / 0.1_f64).round() as usize]);
    }
}
