//! The PNG of `bearing trend --plot`: one bearing's life as a reliability engineer reads
//! it, four panels on one time axis (minutes), the alarm stages shaded in each:
//! 1. RMS and peak acceleration [g], log scale, their baseline bands, the failure
//!    threshold;
//! 2. the other indicators as ratios to their baseline level, log scale;
//! 3. the health index with the alert level;
//! 4. the remaining useful life with its band, against the truth (the last snapshot
//!    taken as the end of life).

use super::plot::register_fonts;
use crate::io::femto::STANDARD_GRAVITY_M_S2;
use crate::trend::baseline::Baseline;
use crate::trend::indicators::INDICATOR_NAMES;
use crate::trend::life::LifePrior;
use crate::trend::{AlarmStage, TrendPoint, TrendSettings};
use anyhow::{Context, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

const ALERT_FILL: RGBColor = RGBColor(255, 225, 140);
const DANGER_FILL: RGBColor = RGBColor(250, 170, 160);
const BAND: RGBColor = RGBColor(200, 200, 200);
const COLOURS: [RGBColor; 7] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(255, 127, 14),
];

/// The series key of a chart, at `position` on a light box.
fn draw_key<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

/// The key's sample of a line series drawn with `style`.
fn line_key(style: impl Into<ShapeStyle>) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    let style = style.into();
    move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style)
}

/// What the plot shows of the settings.
pub struct PlotContext<'a> {
    pub title: &'a str,
    pub baseline: Option<&'a Baseline>,
    pub failure_peak_g: f64,
    /// The engine's settings: the alert level, the sustained-departure danger and its age
    /// gate are drawn on the health index.
    pub settings: &'a TrendSettings,
    /// The last point is the end of the life (a run to failure): the RUL's truth is
    /// drawn. Not for a bearing still running (a store, a bag).
    pub life_complete: bool,
}

pub fn plot(path: &Path, ctx: &PlotContext, points: &[TrendPoint]) -> Result<()> {
    register_fonts();
    let root = BitMapBackend::new(path, (1400, 1400)).into_drawing_area();
    root.fill(&WHITE)?;
    let (title, body) = root.split_vertically(40);
    title.draw(&Text::new(
        ctx.title.to_string(),
        (20, 10),
        ("sans-serif", 22).into_font(),
    ))?;
    let panels = body.split_evenly((4, 1));
    let end_min = points.last().map_or(1.0, |p| p.t_s / 60.0).max(1.0);
    levels_panel(&panels[0], ctx, points, end_min)?;
    ratios_panel(&panels[1], ctx, points, end_min)?;
    health_panel(&panels[2], ctx, points, end_min)?;
    rul_panel(&panels[3], points, end_min, ctx.life_complete)?;
    root.present()
        .with_context(|| format!("writing plot {}", path.display()))?;
    Ok(())
}

type Chart<'a, DB, Y> =
    ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>;

/// Shades the runs of `alert` and `danger` between `y0` and `y1`.
fn shade_stages<DB: DrawingBackend, Y: Ranged<ValueType = f64>>(
    chart: &mut Chart<DB, Y>,
    points: &[TrendPoint],
    (y0, y1): (f64, f64),
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let spacing = if points.len() > 1 {
        (points[1].t_s - points[0].t_s) / 60.0
    } else {
        1.0
    };
    let mut rects = Vec::new();
    for p in points.iter().filter(|p| p.alarm > AlarmStage::Ok) {
        let fill = if p.alarm == AlarmStage::Danger {
            DANGER_FILL
        } else {
            ALERT_FILL
        };
        let t = p.t_s / 60.0;
        rects.push(Rectangle::new([(t, y0), (t + spacing, y1)], fill.filled()));
    }
    chart.draw_series(rects)?;
    Ok(())
}

fn levels_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    ctx: &PlotContext,
    points: &[TrendPoint],
    end_min: f64,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let g = |v: f64| v / STANDARD_GRAVITY_M_S2;
    let top = points
        .iter()
        .map(|p| g(p.indicators.peak_m_s2))
        .fold(ctx.failure_peak_g, f64::max)
        * 1.5;
    let low = points
        .iter()
        .map(|p| g(p.indicators.rms_m_s2))
        .fold(f64::INFINITY, f64::min)
        .min(top / 10.0)
        * 0.7;
    let mut chart = ChartBuilder::on(area)
        .caption(
            "acceleration [g] (FEMTO: the worse axis): RMS and block peak (shock-trimmed, 5-point medians) with baseline bands (+-3 scatter), window peak, failure threshold",
            ("sans-serif", 16),
        )
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..end_min, (low..top).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("time [min]")
        .y_desc("g")
        .y_labels(6)
        .draw()?;
    shade_stages(&mut chart, points, (low, top))?;
    if let Some(b) = ctx.baseline {
        for i in [0, 1] {
            let (lo, hi) = b.band(i, 3.0);
            chart.draw_series(std::iter::once(Rectangle::new(
                [(0.0, g(lo)), (end_min, g(hi))],
                BAND.mix(0.5).filled(),
            )))?;
        }
    }
    // the window peak of each snapshot (the failure threshold is on it), as dots
    let dark = RGBColor(80, 80, 80);
    chart
        .draw_series(
            points
                .iter()
                .map(|p| Circle::new((p.t_s / 60.0, g(p.indicators.peak_m_s2)), 2, dark.filled())),
        )?
        .label("window peak (dots)")
        .legend(move |(x, y)| Circle::new((x + 10, y), 3, dark.filled()));
    for i in [0usize, 1] {
        let c = COLOURS[i];
        chart
            .draw_series(LineSeries::new(
                points.iter().map(|p| (p.t_s / 60.0, g(p.smoothed[i]))),
                c.stroke_width(2),
            ))?
            .label(INDICATOR_NAMES[i])
            .legend(line_key(c.stroke_width(2)));
    }
    chart
        .draw_series(LineSeries::new(
            [(0.0, ctx.failure_peak_g), (end_min, ctx.failure_peak_g)],
            BLACK.stroke_width(2),
        ))?
        .label(format!("failure: peak {} g", ctx.failure_peak_g))
        .legend(line_key(BLACK.stroke_width(2)));
    draw_key(&mut chart, SeriesLabelPosition::UpperLeft)?;
    Ok(())
}

fn ratios_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    ctx: &PlotContext,
    points: &[TrendPoint],
    end_min: f64,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let Some(b) = ctx.baseline else {
        return Ok(());
    };
    let shown = [2usize, 3, 4, 5, 6];
    let ratio = |p: &TrendPoint, i: usize| p.smoothed[i] / b.level(i);
    let top = points
        .iter()
        .flat_map(|p| shown.iter().map(move |&i| ratio(p, i)))
        .fold(2.0, f64::max)
        * 1.3;
    let low = points
        .iter()
        .flat_map(|p| shown.iter().map(move |&i| ratio(p, i)))
        .fold(0.5, f64::min)
        * 0.8;
    let mut chart = ChartBuilder::on(area)
        .caption(
            "other indicators / their baseline level (5-point medians)",
            ("sans-serif", 16),
        )
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..end_min, (low..top).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("time [min]")
        .y_desc("x baseline")
        .y_labels(6)
        .draw()?;
    shade_stages(&mut chart, points, (low, top))?;
    for &i in &shown {
        let c = COLOURS[i];
        chart
            .draw_series(LineSeries::new(
                points.iter().map(|p| (p.t_s / 60.0, ratio(p, i))),
                c.stroke_width(2),
            ))?
            .label(INDICATOR_NAMES[i])
            .legend(line_key(c.stroke_width(2)));
    }
    draw_key(&mut chart, SeriesLabelPosition::UpperLeft)?;
    Ok(())
}

fn health_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    ctx: &PlotContext,
    points: &[TrendPoint],
    end_min: f64,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let his: Vec<(f64, f64)> = points
        .iter()
        .filter_map(|p| p.health_index.map(|h| (p.t_s / 60.0, h)))
        .collect();
    let top = his
        .iter()
        .map(|h| h.1)
        .fold(2.0 * ctx.settings.alert_health_index, f64::max)
        * 1.1;
    let low = his.iter().map(|h| h.1).fold(-2.0, f64::min);
    let mut chart = ChartBuilder::on(area)
        .caption(
            "health index (second-largest robust z-score of the 7 indicators); shaded: alert (yellow), danger (red)",
            ("sans-serif", 16),
        )
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..end_min, low..top)?;
    chart
        .configure_mesh()
        .x_desc("time [min]")
        .y_desc("robust sigma")
        .draw()?;
    shade_stages(&mut chart, points, (low, top))?;
    chart.draw_series(LineSeries::new(his, COLOURS[0].stroke_width(2)))?;
    let s = ctx.settings;
    chart
        .draw_series(DashedLineSeries::new(
            [(0.0, s.alert_health_index), (end_min, s.alert_health_index)],
            8,
            6,
            BLACK.stroke_width(1),
        ))?
        .label(format!("alert level {}", s.alert_health_index))
        .legend(line_key(BLACK));
    // the sustained departure that is a danger once the bearing is as old as the first
    // `danger_min_life_quantile` of its population got
    let gate_min = LifePrior::new(s.prior_life_s, s.prior_life_spread)
        .map(|life| life.age_at(s.danger_min_life_quantile) / 60.0)
        .unwrap_or(f64::INFINITY);
    if gate_min < end_min {
        chart
            .draw_series(DashedLineSeries::new(
                [
                    (gate_min, s.sustained_health_index),
                    (end_min, s.sustained_health_index),
                ],
                8,
                6,
                RED.stroke_width(1),
            ))?
            .label(format!(
                "danger: median of {} points >= {} from age {gate_min:.0} min",
                s.sustained_points, s.sustained_health_index
            ))
            .legend(line_key(RED));
    }
    draw_key(&mut chart, SeriesLabelPosition::UpperLeft)?;
    Ok(())
}

fn rul_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    points: &[TrendPoint],
    end_min: f64,
    life_complete: bool,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let end_s = points.last().map_or(0.0, |p| p.t_s);
    // a life still running: room for the estimates (the truth is not known)
    let estimates = points
        .iter()
        .filter_map(|p| p.rul.rul_s)
        .fold(0.0, f64::max)
        / 60.0;
    let top = if life_complete {
        2.0 * end_min
    } else {
        (1.3 * estimates).max(2.0 * end_min)
    };
    let clip = |v: f64| (v / 60.0).min(top);
    let mut chart = ChartBuilder::on(area)
        .caption(
            if life_complete {
                "remaining useful life [min]: estimate (the best expected PHM 2012 accuracy; late costs 4 x early), 5-95 % band, truth"
            } else {
                "remaining useful life [min]: estimate (the best expected PHM 2012 accuracy; late costs 4 x early), 5-95 % band"
            },
            ("sans-serif", 16),
        )
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..end_min, 0.0..top)?;
    chart
        .configure_mesh()
        .x_desc("time [min]")
        .y_desc("min")
        .draw()?;
    shade_stages(&mut chart, points, (0.0, top))?;
    // the 5-95 % band: one filled strip per point (clipped at the top)
    let spacing = if points.len() > 1 {
        (points[1].t_s - points[0].t_s) / 60.0
    } else {
        1.0
    };
    let band = RGBColor(175, 205, 235);
    chart
        .draw_series(points.iter().filter_map(|p| {
            let (lo, hi) = (p.rul.low_s?, p.rul.high_s.unwrap_or(f64::INFINITY));
            let t = p.t_s / 60.0;
            Some(Rectangle::new(
                [(t, clip(lo)), (t + spacing, clip(hi))],
                band.filled(),
            ))
        }))?
        .label("5-95 % band (clipped at the top)")
        .legend(move |(x, y)| Rectangle::new([(x, y - 4), (x + 20, y + 4)], band.filled()));
    chart
        .draw_series(LineSeries::new(
            points
                .iter()
                .filter_map(|p| Some((p.t_s / 60.0, clip(p.rul.rul_s?)))),
            COLOURS[0].stroke_width(2),
        ))?
        .label("estimate")
        .legend(line_key(COLOURS[0].stroke_width(2)));
    if life_complete {
        chart
            .draw_series(LineSeries::new(
                [(0.0, clip(end_s)), (end_min, 0.0)],
                BLACK.stroke_width(2),
            ))?
            .label("truth (end of life at the last snapshot)")
            .legend(line_key(BLACK.stroke_width(2)));
    }
    draw_key(&mut chart, SeriesLabelPosition::UpperRight)
}
