//! PNG plots for the command line (plotters, bitmap backend, embedded DejaVu font:
//! no system fonts or libraries needed).

use crate::dsp::Spectrum;
use anyhow::{Context, Result};
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

/// A vertical marker on a spectrum plot, e.g. `1xBPFI` at 68.44 Hz.
#[derive(Debug, Clone)]
pub struct Marker {
    pub label: String,
    pub hz: f64,
}

/// One panel: a spectrum on a frequency axis up to `max_hz`, with its markers.
pub struct SpectrumPanel<'a> {
    pub title: String,
    pub y_label: String,
    pub spectrum: &'a Spectrum,
    pub markers: &'a [Marker],
    pub max_hz: f64,
    /// Plot 20 log10(value) instead of the value.
    pub decibels: bool,
}

pub(crate) fn register_fonts() {
    static FONTS: Once = Once::new();
    FONTS.call_once(|| {
        // The bytes are a valid TTF shipped by the dejavu crate; failure is not expected,
        // and without a font plotters only loses its text.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

/// Draw the panels stacked vertically into one PNG at `path`.
pub fn spectrum_panels(path: &Path, panels: &[SpectrumPanel]) -> Result<()> {
    register_fonts();
    let height = 360 * panels.len().max(1) as u32;
    let root = BitMapBackend::new(path, (1200, height)).into_drawing_area();
    root.fill(&WHITE)?;
    let areas = root.split_evenly((panels.len().max(1), 1));
    for (panel, area) in panels.iter().zip(areas.iter()) {
        draw_spectrum(area, panel)?;
    }
    root.present()
        .with_context(|| format!("writing plot {}", path.display()))?;
    Ok(())
}

fn draw_spectrum<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    p: &SpectrumPanel,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let s = p.spectrum;
    let max_hz = p.max_hz.min(s.max_hz()).max(s.step_hz);
    let transform = |v: f64| {
        if p.decibels {
            20.0 * v.max(1e-300).log10()
        } else {
            v
        }
    };
    let points: Vec<(f64, f64)> = s
        .bins_in(s.start_hz, max_hz)
        .map(|i| (s.frequency(i), transform(s.values[i])))
        .collect();
    let (mut lo, mut hi) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &(_, y)| {
            (lo.min(y), hi.max(y))
        });
    if !lo.is_finite() || !hi.is_finite() {
        (lo, hi) = (0.0, 1.0);
    }
    if p.decibels {
        lo = lo.max(hi - 100.0);
    } else {
        lo = lo.min(0.0);
    }
    let pad = (hi - lo).abs().max(1e-12) * 0.08;
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(80)
        .build_cartesian_2d(s.start_hz..max_hz, lo..hi + 3.0 * pad)?;
    chart
        .configure_mesh()
        .x_desc("frequency [Hz]")
        .y_desc(p.y_label.as_str())
        .label_style(("sans-serif", 14))
        .draw()?;
    chart.draw_series(LineSeries::new(points, &BLUE))?;
    for (i, m) in p.markers.iter().filter(|m| m.hz <= max_hz).enumerate() {
        let color = RED.mix(0.6);
        chart.draw_series(LineSeries::new(
            vec![(m.hz, lo), (m.hz, hi + pad)],
            color.stroke_width(1),
        ))?;
        let y = hi + pad * (1.0 + (i % 3) as f64 * 0.7);
        chart.draw_series(std::iter::once(Text::new(
            m.label.clone(),
            (m.hz, y),
            ("sans-serif", 12).into_font().color(&RED),
        )))?;
    }
    Ok(())
}
