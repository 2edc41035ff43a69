//! The PNG of `bearing evaluate --monitor --plot`: one row per record, the share of its
//! second-pass hops that name the truth (green), `none` (grey) and a wrong family (red),
//! with a mark where `bearing diagnose` names the truth, and the board's figures above.

use super::plot::register_fonts;
use crate::diagnosis::Fault;
use crate::evaluation::monitor_board::{MonitorBoard, HOLD_FRACTION};
use crate::evaluation::CaseKind;
use anyhow::{Context, Result};
use plotters::prelude::*;
use std::path::Path;

const GREEN: RGBColor = RGBColor(46, 139, 87);
const GREY: RGBColor = RGBColor(190, 190, 190);

pub fn plot(path: &Path, board: &MonitorBoard) -> Result<()> {
    register_fonts();
    let rows = board
        .results
        .iter()
        .filter(|r| r.case.kind != CaseKind::Investigate)
        .count() as u32;
    let root = BitMapBackend::new(path, (1500, 140 + 15 * rows.max(4))).into_drawing_area();
    root.fill(&WHITE)?;
    let records: Vec<_> = board
        .results
        .iter()
        .filter(|r| r.case.kind != CaseKind::Investigate)
        .collect();
    let a = &board.all;
    let title = format!(
        "monitor, second pass: diagnose right {} -> held by the monitor {} (>= {:.0} % of hops) | hops right {}/{} | wrong-family hops {} | healthy none on every hop {}/{}",
        a.diagnosis_right,
        a.held,
        HOLD_FRACTION * 100.0,
        a.hops_right,
        a.hops,
        a.wrong_family_hops,
        a.healthy_all_none,
        a.healthy_checks
    );
    let n = records.len().max(1);
    let names: Vec<String> = records
        .iter()
        .map(|r| {
            let file = r.case.path.rsplit('/').next().unwrap_or(&r.case.path);
            format!("{} {}", file.trim_end_matches(".mat"), r.case.channel)
        })
        .collect();
    // one row per record, top to bottom in the board's order
    let row_y = |k: usize| (n - 1 - k) as f64;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 17))
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(330)
        .build_cartesian_2d(0.0..1.12, -0.5..n as f64 - 0.5)?;
    chart
        .configure_mesh()
        .disable_y_mesh()
        .y_labels(n)
        .y_label_formatter(&|y: &f64| {
            let k = n as f64 - 1.0 - y.round();
            names.get(k as usize).cloned().unwrap_or_default()
        })
        .x_desc("share of the second pass's hops: truth (green), none (grey), wrong family (red); dot: diagnose names the truth")
        .label_style(("sans-serif", 11))
        .draw()?;
    for (k, r) in records.iter().enumerate() {
        let total = r.second_pass().count().max(1) as f64;
        let right = r.share(r.case.truth).0 as f64 / total;
        let none = if r.case.truth == Fault::None {
            0.0
        } else {
            r.share(Fault::None).0 as f64 / total
        };
        let wrong = (1.0 - right - none).max(0.0);
        let y = row_y(k);
        let mut x = 0.0;
        for (share, color) in [(right, GREEN), (none, GREY), (wrong, RED)] {
            if share > 0.0 {
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(x, y - 0.4), (x + share, y + 0.4)],
                    color.filled(),
                )))?;
            }
            x += share;
        }
        if r.diagnosis_right() {
            chart.draw_series(std::iter::once(Circle::new((1.05, y), 3, BLACK.filled())))?;
        }
    }
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(HOLD_FRACTION, -0.5), (HOLD_FRACTION, n as f64 - 0.5)],
        BLACK.stroke_width(1),
    )))?;
    root.present()
        .with_context(|| format!("writing plot {}", path.display()))?;
    Ok(())
}
