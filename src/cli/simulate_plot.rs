//! The PNG of `bearing simulate --plot`: the model's spectrum with the expected lines
//! (found and where the kinematics put them) and the housing resonance or BPFI harmonics.

use crate::cli::plot::{spectrum_panels, Marker, SpectrumPanel};
use crate::dsp::{amplitude_spectrum, Window};
use crate::model::Response;
use anyhow::Result;
use std::path::Path;

/// Writes the spectrum plot of `r` to `path`.
pub fn plot(
    path: &Path,
    title: &str,
    r: &Response,
    lines: &[crate::model::ExpectedLine],
    (bpfo_hz, bpfo_read_hz): (f64, f64),
    resonance_hz: Option<f64>,
) -> Result<()> {
    let signal = r.signals.measured();
    let spectrum = amplitude_spectrum(signal, r.sample_rate_hz, Window::Hann)?;
    // found (red, named, on the peak read near each line) and expected (grey, where the
    // kinematics put it): the two differ by the slip and the bin spacing
    let mut markers: Vec<Marker> = lines
        .iter()
        .map(|l| Marker::found(l.name.clone(), l.measured_hz))
        .chain(lines.iter().map(|l| Marker::expected("", l.hz)))
        .collect();
    markers.push(Marker::found("BPFO", bpfo_read_hz));
    markers.push(Marker::expected("", bpfo_hz));
    let f = r.frequencies;
    let harmonic_markers: Vec<Marker> = match resonance_hz {
        // A wide band with the housing: 20 harmonics would be one smear.
        Some(hz) => vec![Marker::expected("housing resonance", hz)],
        None => (1..=20)
            .map(|k| Marker::expected(format!("{k}"), f64::from(k) * f.bpfi_hz))
            .collect(),
    };
    let sensor = !r.signals.sensor_accel_m_s2.is_empty();
    // The housing's resonance (a few kHz) is the point of its signal: show all of it.
    let wide = if sensor {
        0.5 * r.sample_rate_hz
    } else {
        (25.0 * f.bpfi_hz).min(0.5 * r.sample_rate_hz).max(100.0)
    };
    let y_label = if sensor {
        "housing sensor a, peak [m/s^2]"
    } else {
        "inner race a_y, peak [m/s^2]"
    };
    spectrum_panels(
        path,
        &[
            SpectrumPanel {
                title: format!(
                    "{title}: spectrum up to {:.0} Hz (red: peaks read; grey dashed: kinematic lines)",
                    3.5 * f.bpfi_hz
                ),
                y_label: y_label.into(),
                spectrum: &spectrum,
                markers: &markers,
                max_hz: 3.5 * f.bpfi_hz,
                decibels: false,
            },
            SpectrumPanel {
                title: match resonance_hz {
                    Some(_) => format!("{title}: wide band"),
                    None => format!("{title}: wide band, grey dashed k = k x BPFI"),
                },
                y_label: "peak, dB re 1 m/s^2".into(),
                spectrum: &spectrum,
                markers: &harmonic_markers,
                max_hz: wide,
                decibels: true,
            },
        ],
    )
}
