//! The `bearing diagnose --plot` figure: envelope spectrum with the family lines marked,
//! and the kurtogram as a heat map.

use super::diagnose::Input;
use super::plot::{figure, HeatmapPanel, Marker, MarkerKind, SpectrumPanel};
use crate::diagnosis::families::LineKind;
use crate::diagnosis::{Diagnosis, Fault};
use anyhow::Result;
use std::path::Path;

/// Peaks named on the plot besides the family lines: the tallest local maxima.
const TALLEST_PEAKS: usize = 6;

/// Markers. Found (red, on the peak): every significant line of the diagnosed family at
/// the frequency it was found, and the tallest other peaks below `max_hz`, named after a
/// shaft harmonic (`2xfr`) or a line of another family when they sit on one, else by
/// their frequency. Expected (grey): the diagnosed family's harmonics and first
/// sidebands that were not found; for `none`, the fundamental and 2nd harmonic of every
/// family.
fn markers(d: &Diagnosis, max_hz: f64) -> Vec<Marker> {
    let mut out = Vec::new();
    for f in &d.families {
        let diagnosed = d.fault != Fault::None && Fault::from(f.family) == d.fault;
        if d.fault != Fault::None && !diagnosed {
            continue;
        }
        for l in &f.lines {
            let wanted = match l.kind {
                LineKind::Harmonic { h } => diagnosed || h <= 2,
                LineKind::Sideband { m, .. } => diagnosed && m.abs() == 1,
                LineKind::Support { .. } => false,
            };
            if diagnosed && l.significant {
                out.push(Marker::found(l.label.clone(), l.found_hz));
            } else if wanted {
                out.push(Marker::expected(l.label.clone(), l.expected_hz));
            }
        }
    }
    let s = &d.envelope_spectrum;
    let near = |a: f64, b: f64| (a - b).abs() <= 2.0 * s.step_hz;
    let mut peaks: Vec<usize> = s
        .bins_in(2.0 * s.step_hz, max_hz)
        .filter(|&i| {
            i > 0
                && i + 1 < s.values.len()
                && s.values[i] > s.values[i - 1]
                && s.values[i] >= s.values[i + 1]
        })
        .collect();
    peaks.sort_by(|&a, &b| s.values[b].total_cmp(&s.values[a]));
    let mut extra = 0;
    for i in peaks {
        if extra == TALLEST_PEAKS {
            break;
        }
        let hz = s.frequency(i);
        if out
            .iter()
            .any(|m| m.kind == MarkerKind::Found && near(m.hz, hz))
        {
            continue;
        }
        let k = (hz / d.shaft_hz).round();
        let other_line = d
            .families
            .iter()
            .flat_map(|f| &f.lines)
            .find(|l| l.significant && near(l.found_hz, hz));
        let label = if k >= 1.0 && (hz - k * d.shaft_hz).abs() <= 2.0 * s.step_hz + 0.01 * hz {
            format!("{k:.0}xfr")
        } else if let Some(l) = other_line {
            l.label.clone()
        } else {
            format!("{hz:.1} Hz")
        };
        out.push(Marker::found(label, hz));
        extra += 1;
    }
    out
}

/// Write the figure to `path`: the primary path's envelope spectrum with the family
/// lines, the same in dB, and (when the band came from it) the kurtogram with the
/// chosen band outlined.
pub fn plot(path: &Path, d: &Diagnosis, input: &Input) -> Result<()> {
    // the family lines (no extra peaks below 0 Hz) set the range
    let max_hz = markers(d, 0.0)
        .iter()
        .map(|m| m.hz)
        .fold(0.0, f64::max)
        .max(4.0 * d.shaft_hz)
        * 1.1
        + 10.0;
    let marks = markers(d, max_hz);
    let title = format!(
        "{} {}: envelope spectrum ({}, band {:.0}-{:.0} Hz): {}, confidence {:.2}",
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
            y_label: "squared envelope, peak [(m/s^2)^2]".into(),
            spectrum: &d.envelope_spectrum,
            markers: &marks,
            max_hz,
            decibels: false,
        },
        SpectrumPanel {
            title: "the same in dB (red: peaks found, named; grey dashed: expected, not found)"
                .into(),
            y_label: "peak, dB re 1 (m/s^2)^2".into(),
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
