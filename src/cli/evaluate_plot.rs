//! The PNG of `bearing evaluate --plot`: the confusion matrix (counts in cells) and the
//! per-record score margin of the truth over the best other family, coloured by outcome.

use super::plot::register_fonts;
use crate::diagnosis::Fault;
use crate::evaluation::scoreboard::{TRUTH_ROWS, VERDICT_COLUMNS};
use crate::evaluation::{CaseKind, Scoreboard};
use anyhow::{Context, Result};
use plotters::prelude::*;
use std::path::Path;

const GREEN: RGBColor = RGBColor(46, 139, 87);
const GREY: RGBColor = RGBColor(150, 150, 150);
const ORANGE: RGBColor = RGBColor(230, 140, 20);

pub fn plot(path: &Path, board: &Scoreboard) -> Result<()> {
    register_fonts();
    let root = BitMapBackend::new(path, (1400, 900)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, bottom) = root.split_vertically(360);
    let (matrix_area, text_area) = top.split_horizontally(760);
    draw_matrix(&matrix_area, board)?;
    draw_figures(&text_area, board)?;
    draw_margins(&bottom, board)?;
    root.present()
        .with_context(|| format!("writing plot {}", path.display()))?;
    Ok(())
}

fn draw_matrix<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    board: &Scoreboard,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let cols: Vec<String> = VERDICT_COLUMNS
        .iter()
        .map(|c| Fault::name(*c).to_string())
        .chain(std::iter::once("failed".to_string()))
        .collect();
    let (n_cols, n_rows) = (cols.len(), TRUTH_ROWS.len());
    let mut chart = ChartBuilder::on(area)
        .caption(
            "confusion matrix: fault records (rows truth, columns verdict)",
            ("sans-serif", 18),
        )
        .margin(15)
        .x_label_area_size(35)
        .y_label_area_size(100)
        .build_cartesian_2d(-0.5..n_cols as f64 - 0.5, -0.5..n_rows as f64 - 0.5)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(n_cols)
        .y_labels(n_rows)
        .x_label_formatter(&|x: &f64| cols.get(x.round() as usize).cloned().unwrap_or_default())
        .y_label_formatter(&|y: &f64| {
            let r = n_rows as f64 - 1.0 - y.round();
            TRUTH_ROWS
                .get(r as usize)
                .map_or(String::new(), |t| Fault::name(*t).to_string())
        })
        .label_style(("sans-serif", 14))
        .draw()?;
    for (r, row) in board.confusion.iter().enumerate() {
        let total = row.iter().sum::<usize>().max(1) as f64;
        for (c, &n) in row.iter().enumerate() {
            let y = (n_rows - 1 - r) as f64;
            let x = c as f64;
            let diagonal = VERDICT_COLUMNS.get(c) == TRUTH_ROWS.get(r);
            let base = if diagonal {
                GREEN
            } else if c >= VERDICT_COLUMNS.len() - 1 {
                GREY
            } else {
                RED
            };
            let share = n as f64 / total;
            chart.draw_series(std::iter::once(Rectangle::new(
                [(x - 0.48, y - 0.48), (x + 0.48, y + 0.48)],
                base.mix(0.1 + 0.8 * share).filled(),
            )))?;
            chart.draw_series(std::iter::once(Text::new(
                n.to_string(),
                (x - 0.08, y + 0.12),
                ("sans-serif", 24).into_font().color(&BLACK),
            )))?;
        }
    }
    Ok(())
}

fn draw_figures<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    board: &Scoreboard,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let mut lines = vec!["scoreboard".to_string()];
    let mut add = |name: &str, f: &crate::evaluation::scoreboard::Figures| {
        lines.push(format!(
            "{name}: right {}/{}, wrong family {}, none {}",
            f.right, f.fault_records, f.wrong_family, f.none
        ));
        lines.push(format!("    {}", f.recall_text()));
        if f.healthy_checks > 0 {
            lines.push(format!(
                "    healthy checks none {}/{}",
                f.healthy_none, f.healthy_checks
            ));
        }
    };
    add("all", &board.all);
    for (part, f) in &board.parts {
        add(part.name(), f);
    }
    for (i, l) in lines.iter().enumerate() {
        let size = if i == 0 { 20 } else { 15 };
        area.draw(&Text::new(
            l.clone(),
            (10, 20 + 22 * i as i32),
            ("sans-serif", size).into_font().color(&BLACK),
        ))?;
    }
    Ok(())
}

fn draw_margins<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    board: &Scoreboard,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let shown: Vec<_> = board
        .results
        .iter()
        .filter(|r| r.case.kind != CaseKind::Investigate)
        .collect();
    let n = shown.len().max(1);
    let clip = |m: f64| m.clamp(-30.0, 30.0);
    let (lo, hi) = shown.iter().fold((-1.0f64, 1.0f64), |(lo, hi), r| {
        (lo.min(clip(r.margin)), hi.max(clip(r.margin)))
    });
    let mut chart = ChartBuilder::on(area)
        .caption(
            "score margin per case: truth family minus best other family (healthy: minus best \
             detected family), clipped to +-30; green right, red wrong family, orange none, \
             grey failed",
            ("sans-serif", 15),
        )
        .margin(15)
        .x_label_area_size(30)
        .y_label_area_size(70)
        .build_cartesian_2d(-0.5..n as f64 - 0.5, lo * 1.1..hi * 1.1)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_desc("case (manifest order; fault records and healthy checks)")
        .y_desc("margin [score units, nats]")
        .x_label_formatter(&|_| String::new())
        .label_style(("sans-serif", 13))
        .draw()?;
    chart.draw_series(shown.iter().enumerate().map(|(i, r)| {
        let color = if r.verdict.is_none() {
            GREY
        } else if r.right() {
            GREEN
        } else if r.wrong_family() {
            RED
        } else {
            ORANGE
        };
        let x = i as f64;
        Rectangle::new([(x - 0.4, 0.0), (x + 0.4, clip(r.margin))], color.filled())
    }))?;
    Ok(())
}
