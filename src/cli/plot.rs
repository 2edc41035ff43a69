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
    pub kind: MarkerKind,
}

/// What a marker shows: a peak found in the spectrum (a red dot on the peak, its name in
/// red) or a position where a line is expected (a grey dashed line, its name in grey).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarkerKind {
    Found,
    Expected,
}

impl Marker {
    /// A peak found at `hz`.
    pub fn found(label: impl Into<String>, hz: f64) -> Marker {
        Marker {
            label: label.into(),
            hz,
            kind: MarkerKind::Found,
        }
    }

    /// A position `hz` where a line is expected.
    pub fn expected(label: impl Into<String>, hz: f64) -> Marker {
        Marker {
            label: label.into(),
            hz,
            kind: MarkerKind::Expected,
        }
    }
}

/// Rows of label text above a spectrum.
pub const LABEL_ROWS: usize = 4;

/// Places labels, each a pixel span (left, right), into at most `rows` rows so that no two
/// labels of a row overlap (`gap_px` apart at least); earlier labels are placed first
/// (give the important ones first). `None`: no room, the label is left out.
pub fn layout_labels(spans: &[(i32, i32)], rows: usize, gap_px: i32) -> Vec<Option<usize>> {
    let mut placed: Vec<Vec<(i32, i32)>> = vec![Vec::new(); rows];
    spans
        .iter()
        .map(|&(l, r)| {
            let row = placed
                .iter()
                .position(|row| row.iter().all(|&(a, b)| r + gap_px <= a || l >= b + gap_px))?;
            placed[row].push((l, r));
            Some(row)
        })
        .collect()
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
    figure(path, panels, &[])
}

/// A heat map on a frequency axis: rows of cells that split [0, `max_hz`] evenly
/// (row r has `rows[r].len()` cells), e.g. a kurtogram (one row per level).
pub struct HeatmapPanel<'a> {
    pub title: String,
    /// Label of each row (top row first), e.g. `level 1.6 (bw 1875 Hz)`.
    pub row_labels: &'a [String],
    pub rows: &'a [Vec<f64>],
    pub max_hz: f64,
    /// A band to outline [Hz] and the row it belongs to, e.g. the chosen kurtogram cell.
    pub highlight: Option<(usize, f64, f64)>,
    /// Name of the colour scale, e.g. `spectral kurtosis`.
    pub value_label: String,
}

/// Spectrum panels, then heat-map panels, stacked vertically into one PNG at `path`.
pub fn figure(path: &Path, spectra: &[SpectrumPanel], heatmaps: &[HeatmapPanel]) -> Result<()> {
    register_fonts();
    let count = (spectra.len() + heatmaps.len()).max(1);
    let root = BitMapBackend::new(path, (1200, 380 * count as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    let areas = root.split_evenly((count, 1));
    for (panel, area) in spectra.iter().zip(areas.iter()) {
        draw_spectrum(area, panel)?;
    }
    for (panel, area) in heatmaps.iter().zip(areas.iter().skip(spectra.len())) {
        draw_heatmap(area, panel)?;
    }
    root.present()
        .with_context(|| format!("writing plot {}", path.display()))?;
    Ok(())
}

/// Viridis-like colour of x in [0, 1] (five stops, linear in between).
fn scale_color(x: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = x.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * f).round().clamp(0.0, 255.0) as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

fn draw_heatmap<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    p: &HeatmapPanel,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let n_rows = p.rows.len().max(1);
    let max_hz = if p.max_hz.is_finite() && p.max_hz > 0.0 {
        p.max_hz
    } else {
        1.0
    };
    let top = p
        .rows
        .iter()
        .flatten()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max)
        .max(1e-12);
    let (plot_area, scale_area) = area.split_horizontally(1100);
    let mut chart = ChartBuilder::on(&plot_area)
        .caption(&p.title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(150)
        // Row r (top first) spans [c - 0.5, c + 0.5], c = n_rows - 1 - r: integer ticks
        // fall on row centres.
        .build_cartesian_2d(0.0..max_hz, -0.5..n_rows as f64 - 0.5)?;
    let labels = p.row_labels;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("frequency [Hz]")
        .y_labels(n_rows + 1)
        .y_label_formatter(&|y: &f64| {
            let r = n_rows as f64 - 1.0 - y.round();
            if (y - y.round()).abs() < 1e-6 && r >= 0.0 {
                labels.get(r as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .label_style(("sans-serif", 13))
        .draw()?;
    let color = |v: f64| {
        let x = if v.is_finite() {
            (v / top).clamp(0.0, 1.0)
        } else {
            0.0
        };
        scale_color(x)
    };
    for (r, row) in p.rows.iter().enumerate() {
        let y0 = (n_rows - 1 - r) as f64 - 0.5;
        let width = max_hz / row.len().max(1) as f64;
        chart.draw_series(row.iter().enumerate().map(|(b, &v)| {
            let x0 = b as f64 * width;
            Rectangle::new([(x0, y0), (x0 + width, y0 + 1.0)], color(v).filled())
        }))?;
    }
    if let Some((r, lo, hi)) = p.highlight {
        let y0 = (n_rows.saturating_sub(1 + r)) as f64 - 0.5;
        chart.draw_series(std::iter::once(Rectangle::new(
            [(lo, y0), (hi, y0 + 1.0)],
            RED.stroke_width(3),
        )))?;
    }
    // Colour scale.
    let mut scale = ChartBuilder::on(&scale_area)
        .margin(10)
        .margin_top(40)
        .y_label_area_size(50)
        .x_label_area_size(40)
        .build_cartesian_2d(0.0..1.0, 0.0..top)?;
    scale
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(p.value_label.as_str())
        .label_style(("sans-serif", 12))
        .draw()?;
    let steps = 64;
    scale.draw_series((0..steps).map(|i| {
        let (a, b) = (
            top * i as f64 / steps as f64,
            top * (i + 1) as f64 / steps as f64,
        );
        Rectangle::new([(0.0, a), (1.0, b)], color(0.5 * (a + b)).filled())
    }))?;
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
    // room above the data for LABEL_ROWS rows of names
    let row_h = (hi - lo).abs().max(1e-12) * 0.07;
    let top = hi + row_h * (LABEL_ROWS as f64 + 0.5);
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", 20))
        .margin(10)
        .margin_right(30)
        .x_label_area_size(40)
        .y_label_area_size(90)
        .build_cartesian_2d(s.start_hz..max_hz, lo..top)?;
    chart
        .configure_mesh()
        .x_desc("frequency [Hz]")
        .y_desc(p.y_label.as_str())
        .label_style(("sans-serif", 14))
        .draw()?;
    let value_at = |hz: f64| {
        // the largest bin within one bin of hz (a found peak sits on it)
        let k = s.bin(hz);
        (k.saturating_sub(1)..=k + 1)
            .filter_map(|i| s.values.get(i))
            .copied()
            .fold(f64::NEG_INFINITY, f64::max)
    };
    chart.draw_series(LineSeries::new(points, &BLUE))?;
    let mut shown: Vec<&Marker> = p
        .markers
        .iter()
        .filter(|m| m.hz >= s.start_hz && m.hz <= max_hz)
        .collect();
    // found peaks first: they get the rows nearest the data and are never crowded out
    shown.sort_by_key(|m| m.kind != MarkerKind::Found);
    let font = ("sans-serif", 12).into_font();
    let (x_range, _) = chart.plotting_area().get_pixel_range();
    let spans: Vec<(i32, i32)> = shown
        .iter()
        .map(|m| {
            let x = chart.backend_coord(&(m.hz, lo)).0;
            let w = area
                .estimate_text_size(&m.label, &font.clone().into_text_style(area))
                .map_or(7 * m.label.len() as i32, |(w, _)| w as i32);
            // centred on the line, kept inside the plot
            let left = (x - w / 2).clamp(x_range.start, (x_range.end - w).max(x_range.start));
            (left, left + w)
        })
        .collect();
    let rows = layout_labels(&spans, LABEL_ROWS, 4);
    let grey = RGBColor(110, 110, 110);
    for ((m, row), (left, _)) in shown.iter().zip(&rows).zip(&spans) {
        let (color, label_color) = match m.kind {
            MarkerKind::Found => (RED.mix(0.8), RED.to_rgba()),
            MarkerKind::Expected => (grey.mix(0.7), grey.to_rgba()),
        };
        let label_y = row.map(|r| hi + row_h * (r as f64 + 1.0));
        match m.kind {
            MarkerKind::Found => {
                let v = transform(value_at(m.hz)).max(lo);
                chart.draw_series(std::iter::once(Circle::new((m.hz, v), 4, color.filled())))?;
                if let Some(y) = label_y {
                    chart.draw_series(LineSeries::new(
                        vec![(m.hz, v), (m.hz, y)],
                        color.stroke_width(1),
                    ))?;
                }
            }
            MarkerKind::Expected => {
                let end = label_y.unwrap_or(hi);
                chart.draw_series(DashedLineSeries::new(
                    vec![(m.hz, lo), (m.hz, end)],
                    4,
                    4,
                    color.stroke_width(1),
                ))?;
            }
        }
        if let Some(y) = label_y {
            let (_, y0) = chart.backend_coord(&(m.hz, y));
            let (bx, by) = area.get_base_pixel();
            area.draw(&Text::new(
                m.label.clone(),
                (left - bx, y0 - by - 14),
                font.clone().color(&label_color),
            ))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_never_overlap_in_a_row() {
        // 3xBPFI and 3xBPFI-1xfr 10 px apart, each 80 px wide, plus a far one
        let spans = [
            (100, 180),
            (110, 190),
            (400, 450),
            (105, 185),
            (120, 200),
            (130, 210),
        ];
        let rows = layout_labels(&spans, 4, 4);
        assert_eq!(rows[..4], [Some(0), Some(1), Some(0), Some(2)]);
        assert_eq!(rows[4], Some(3));
        assert_eq!(
            rows[5], None,
            "no fifth row: left out rather than drawn over"
        );
        for (i, a) in spans.iter().enumerate() {
            for (j, b) in spans.iter().enumerate().skip(i + 1) {
                if rows[i].is_some() && rows[i] == rows[j] {
                    assert!(a.1 + 4 <= b.0 || b.1 + 4 <= a.0, "{a:?} {b:?}");
                }
            }
        }
    }
}
