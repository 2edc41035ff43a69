//! The `bearing diagnose --plot` figure: envelope spectrum with the family lines marked,
//! and the kurtogram as a heat map.

use super::diagnose::Input;
use super::plot::{spectrum_panels, Marker, SpectrumPanel};
use crate::diagnosis::families::LineKind;
use crate::diagnosis::{AnalysisConfig, Diagnosis, Fault};
use anyhow::Result;
use std::path::Path;

/// Markers: every harmonic of the diagnosed family (and its first sidebands) at the
/// fitted slip; for `none`, the kinematic fundamental and 2nd harmonic of every family.
fn markers(d: &Diagnosis) -> Vec<Marker> {
    let mut out = Vec::new();
    for f in &d.families {
        let diagnosed = d.fault != Fault::None && Fault::from(f.family) == d.fault;
        for l in &f.lines {
            let show = match l.kind {
                LineKind::Harmonic { h } => diagnosed || h <= 2,
                LineKind::Sideband { m, .. } => diagnosed && m.abs() == 1,
                LineKind::Support { .. } => false,
            };
            if show {
                let hz = if diagnosed { l.found_hz } else { l.expected_hz };
                out.push(Marker {
                    label: l.label.clone(),
                    hz,
                });
            }
        }
    }
    out
}

/// Write the figure to `path`.
pub fn plot(path: &Path, d: &Diagnosis, input: &Input, config: &AnalysisConfig) -> Result<()> {
    let _ = config;
    let marks = markers(d);
    let max_hz = marks.iter().map(|m| m.hz).fold(0.0, f64::max) * 1.1 + 10.0;
    let title = format!(
        "{} {}: envelope spectrum ({}, band {:.0}-{:.0} Hz) - fault {:?}, confidence {:.2}",
        d.bearing, input.channel, d.primary_path, d.band_hz[0], d.band_hz[1], d.fault, d.confidence
    );
    spectrum_panels(
        path,
        &[SpectrumPanel {
            title,
            y_label: "squared envelope [(m/s^2)^2]".into(),
            spectrum: &d.envelope_spectrum,
            markers: &marks,
            max_hz,
            decibels: false,
        }],
    )
}
