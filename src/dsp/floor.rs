//! Robust local noise floor of a spectrum: the running median over a window in Hz.
//! A median ignores the few lines in the window, so the floor follows the broadband
//! level (and its slow colouring) but not the peaks: peak / floor is a line's SNR.

use super::{DspError, Spectrum};

/// Running median of `spectrum` over a window of `window_hz` centred on each bin
/// (truncated at the ends of the axis). Same axis as the input.
pub fn noise_floor(spectrum: &Spectrum, window_hz: f64) -> Result<Spectrum, DspError> {
    let half = half_width_bins(spectrum, window_hz)?;
    let v = &spectrum.values;
    let mut scratch = Vec::with_capacity(2 * half + 1);
    let values = (0..v.len())
        .map(|i| {
            let lo = i.saturating_sub(half);
            let hi = (i + half + 1).min(v.len());
            scratch.clear();
            scratch.extend_from_slice(&v[lo..hi]);
            median(&mut scratch).unwrap_or(0.0)
        })
        .collect();
    Ok(Spectrum {
        start_hz: spectrum.start_hz,
        step_hz: spectrum.step_hz,
        values,
    })
}

/// Median of the bins within `window_hz / 2` of `hz`, leaving out those within
/// `exclude_hz` of `hz` (the line being judged). `None` when no bin is left.
pub fn local_noise_floor(
    spectrum: &Spectrum,
    hz: f64,
    window_hz: f64,
    exclude_hz: f64,
) -> Result<Option<f64>, DspError> {
    half_width_bins(spectrum, window_hz)?;
    let exclude = exclude_hz.max(0.0);
    let mut near: Vec<f64> = spectrum
        .bins_in(hz - window_hz / 2.0, hz + window_hz / 2.0)
        .filter(|&k| (spectrum.frequency(k) - hz).abs() > exclude)
        .map(|k| spectrum.values[k])
        .collect();
    Ok(median(&mut near))
}

fn half_width_bins(spectrum: &Spectrum, window_hz: f64) -> Result<usize, DspError> {
    if !(window_hz.is_finite() && window_hz > 0.0) {
        return Err(DspError::BadWidth(window_hz));
    }
    if !(spectrum.step_hz.is_finite() && spectrum.step_hz > 0.0) {
        return Err(DspError::BadWidth(spectrum.step_hz));
    }
    let bins = (window_hz / 2.0 / spectrum.step_hz).round();
    Ok(bins.min(spectrum.values.len() as f64) as usize)
}

/// Median (mean of the two middle values for an even count); reorders `values`.
fn median(values: &mut [f64]) -> Option<f64> {
    let n = values.len();
    if n == 0 {
        return None;
    }
    let (_, upper, _) = values.select_nth_unstable_by(n / 2, f64::total_cmp);
    let upper = *upper;
    if n % 2 == 1 {
        return Some(upper);
    }
    let lower = values[..n / 2].iter().copied().fold(f64::MIN, f64::max);
    Some(0.5 * (lower + upper))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spectrum(values: Vec<f64>) -> Spectrum {
        Spectrum {
            start_hz: 0.0,
            step_hz: 0.5,
            values,
        }
    }

    #[test]
    fn floor_ignores_lines_and_follows_the_slope() {
        // sloping floor 1 + 0.01 k with a line of 100 every 40 bins
        let v: Vec<f64> = (0..400)
            .map(|k| 1.0 + 0.01 * k as f64 + if k % 40 == 20 { 100.0 } else { 0.0 })
            .collect();
        let s = spectrum(v);
        let f = noise_floor(&s, 10.0).unwrap(); // 21 bins
        for k in [20, 100, 220, 380] {
            let truth = 1.0 + 0.01 * k as f64;
            assert!((f.values[k] - truth).abs() < 0.02, "{k}: {}", f.values[k]);
        }
        assert_eq!(f.values.len(), 400);
    }

    #[test]
    fn local_floor_excludes_the_line() {
        let mut v = vec![2.0; 100];
        v[50] = 40.0;
        v[51] = 30.0;
        v[49] = 30.0;
        let s = spectrum(v);
        let floor = local_noise_floor(&s, 25.0, 10.0, 0.6).unwrap().unwrap();
        assert_eq!(floor, 2.0);
        assert_eq!(local_noise_floor(&s, 500.0, 2.0, 0.0).unwrap(), None);
        assert!(noise_floor(&s, 0.0).is_err());
    }

    #[test]
    fn median_of_even_and_odd_counts() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&mut [4.0, 1.0, 3.0, 2.0]), Some(2.5));
        assert_eq!(median(&mut []), None);
    }
}
