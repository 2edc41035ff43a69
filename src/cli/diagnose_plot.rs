//! The `bearing diagnose --plot` figure: envelope spectrum with the family lines marked,
//! and the kurtogram as a heat map.

use super::diagnose::Input;
use super::plot::{figure, HeatmapPanel, Marker, SpectrumPanel};
use crate::diagnosis::families::LineKind;
use crate::diagnosis::{Diagnosis, Fault};
use anyhow::Result;
use std::path::Path;

/// Markers: every harmonic of the diagnosed family (and its first sidebands) where it
/// was found; for `none`, the kinematic fundamental and 2nd harmonic of every family.
fn markers(d: &Diagnosis) -> Vec<Marker> {
    let mut out = Vec::new();
    for f in &d.families {
        let diagnosed = d.fault != Fault::None && Fault::from(f.family) == d.fault;
        if d.fault != Fault::None && !diagnosed {
            continue;
        }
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

/// Write the figure to `path`: the primary path's envelope spectrum with the family
/// lines, the same in dB, and (when the band came from it) the kurtogram with the
/// chosen band outlined.
pub fn plot(path: &Path, d: &Diagnosis, input: &Input) -> Result<()> {
    let marks = markers(d);
    let max_hz = marks.iter().map(|m| m.hz).fold(0.0, f64::max) * 1.1 + 10.0;
    let title = format!(
        "{} {}: envelope spectrum ({}, band {:.0}-{:.0} Hz) - {}, confidence {:.2}",
        d.bearing,
        input.channel,
        d.primary_path,
        d.band_hz[0],
        d.band_hz[1],
        fault_name(d.fault),
        d.confidence
    );
    let spectra = [
        SpectrumPanel {
            title,
            y_label: "squared envelope [(m/s^2)^2]".into(),
            spectrum: &d.envelope_spectrum,
            markers: &marks,
            max_hz,
            decibels: false,
        },
        SpectrumPanel {
            title: "the same in dB".into(),
            y_label: "dB re 1 (m/s^2)^2".into(),
            spectrum: &d.envelope_spectrum,
            markers: &marks,
            max_hz,
            decibels: true,
        },
    ];
    let Some(k) = &d.kurtogram else {
        return figure(path, &spectra, &[]);
    };
    let labels: Vec<String> = k
        .levels
        .iter()
        .map(|l| format!("level {l:.1} ({:.0} Hz)", k.fs / 2f64.powf(l + 1.0)))
        .collect();
    let rows: Vec<Vec<f64>> = k
        .kurtosis
        .iter()
        .map(|r| r.iter().map(|v| v.max(0.0)).collect())
        .collect();
    let m3_band = d
        .paths
        .iter()
        .find(|p| p.name.starts_with("M3"))
        .map_or(d.band_hz, |p| p.band_hz);
    let row_of_band = k
        .levels
        .iter()
        .enumerate()
        .map(|(r, l)| {
            (
                r,
                (k.fs / 2f64.powf(l + 1.0) - (m3_band[1] - m3_band[0])).abs(),
            )
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(r, _)| r);
    let heat = HeatmapPanel {
        title: format!(
            "fast kurtogram (pre-whitened signal): chosen band {:.0}-{:.0} Hz",
            m3_band[0], m3_band[1]
        ),
        row_labels: &labels,
        rows: &rows,
        max_hz: k.fs / 2.0,
        highlight: row_of_band.map(|r| (r, m3_band[0], m3_band[1])),
        value_label: "spectral kurtosis".into(),
    };
    figure(path, &spectra, &[heat])
}

fn fault_name(f: Fault) -> &'static str {
    match f {
        Fault::InnerRace => "inner race",
        Fault::OuterRace => "outer race",
        Fault::Ball => "ball",
        Fault::Cage => "cage",
        Fault::None => "no fault",
    }
}
