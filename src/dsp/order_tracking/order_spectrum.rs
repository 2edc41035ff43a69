//! The envelope order spectrum: the squared envelope of a demodulation band computed in
//! time (the resonance it demodulates is fixed in Hz), then resampled to constant shaft
//! angle, then its amplitude spectrum: lines of a constant order (BPFI / f_r, ...) stay
//! in one bin however the speed varies.

use super::resample::{resample_to_angle, samples_per_rev_for};
use super::{OrderTrackingError, SpeedProfile};
use crate::dsp::{spectrum_of_envelope, squared_envelope, Spectrum};

/// An order spectrum and the speed it was computed at.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderSpectrum {
    /// Axis in orders (multiples of the shaft speed): `start_hz` and `step_hz` are read
    /// as orders; values as the envelope spectrum's (signal units^2).
    pub spectrum: Spectrum,
    /// Mean shaft speed over the block [Hz]: order k is at k x this on average.
    pub mean_shaft_hz: f64,
    /// Shaft turns in the block (the order resolution is 1 / turns).
    pub turns: f64,
}

impl OrderSpectrum {
    /// The same values on a Hz axis at the mean speed (order k at k x mean speed): the
    /// form a frequency-domain search reads.
    pub fn at_mean_speed(&self) -> Spectrum {
        Spectrum {
            start_hz: self.spectrum.start_hz * self.mean_shaft_hz,
            step_hz: self.spectrum.step_hz * self.mean_shaft_hz,
            values: self.spectrum.values.clone(),
        }
    }
}

/// Envelope order spectrum of `signal` (rate `fs`, first sample at `t0_s` of `profile`)
/// in the band `band_hz`, up to `max_order`.
pub fn envelope_order_spectrum(
    signal: &[f64],
    fs: f64,
    t0_s: f64,
    profile: &SpeedProfile,
    band_hz: (f64, f64),
    max_order: f64,
) -> Result<OrderSpectrum, OrderTrackingError> {
    let envelope = squared_envelope(signal, fs, band_hz)?;
    let t1_s = t0_s + (signal.len().saturating_sub(1)) as f64 / fs;
    let spr = samples_per_rev_for(profile, fs, t0_s, t1_s, 4.0 * max_order.max(1.0));
    let angle = resample_to_angle(&envelope, fs, t0_s, profile, spr)?;
    let spectrum = spectrum_of_envelope(&angle.samples, spr, max_order)?;
    Ok(OrderSpectrum {
        spectrum,
        mean_shaft_hz: angle.mean_shaft_hz,
        turns: angle.samples.len() as f64 / spr,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dsp::{envelope_spectrum, synthetic::white_noise};
    use std::f64::consts::TAU;

    /// Impacts at order `order` exciting a 3 kHz resonance, shaft ramping 10 -> 15 Hz.
    fn ramp_impacts(order: f64, fs: f64, n: usize) -> (Vec<f64>, SpeedProfile) {
        let duration = n as f64 / fs;
        let p = SpeedProfile::from_samples(&[0.0, duration], &[10.0, 15.0]).unwrap();
        let noise = white_noise(n, 0.05, 7);
        let x = (0..n)
            .map(|i| {
                let t = i as f64 / fs;
                // phase of the impact train: fractional part of order x angle
                let phase = (order * p.angle_rev_at(t)).fract();
                let since = phase / (order * p.shaft_hz_at(t));
                (-since * 400.0).exp() * (TAU * 3000.0 * t).sin() + noise[i]
            })
            .collect();
        (x, p)
    }

    #[test]
    fn an_impact_order_is_one_line_in_orders_and_smeared_in_hz() {
        let (fs, n, order) = (12_000.0, 24_000, 5.4);
        let (x, p) = ramp_impacts(order, fs, n);
        let band = (2000.0, 4000.0);
        let os = envelope_order_spectrum(&x, fs, 0.0, &p, band, 20.0).unwrap();
        assert!((os.mean_shaft_hz - 12.5).abs() < 1e-3);
        let s = &os.spectrum;
        let peak = s.values[s.bin(order)];
        let floor = {
            let mut v: Vec<f64> = s.values[s.bins_in(1.0, 20.0)].to_vec();
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        assert!(peak > 20.0 * floor, "order line {peak} vs floor {floor}");
        // the Hz spectrum spreads the same line over (15 - 10) x 5.4 = 27 Hz = 54 bins
        let hz = envelope_spectrum(&x, fs, band).unwrap();
        let smeared = hz.values[hz.bins_in(50.0, 85.0)]
            .iter()
            .copied()
            .fold(0.0, f64::max);
        assert!(
            smeared < 0.3 * peak,
            "Hz peak {smeared} vs order peak {peak}"
        );
        let on_axis = os.at_mean_speed();
        assert!((on_axis.frequency(s.bin(order)) - order * 12.5).abs() < on_axis.step_hz);
    }
}
