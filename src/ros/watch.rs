//! `bearing_watch`: a live view of what a monitor publishes. Subscribes to
//! `fault_severity`, `condition_trend` and `/diagnostics`, prints one compact line per
//! update (a `trend_status` line for the trend keys of a status) and a summary
//! after `duration_s`.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::rc::Rc;
use std::time::{Duration, Instant};

use futures::StreamExt as _;

use crate::ros::args::RosArgs;
use crate::ros::diagnostics::DIAGNOSTICS_TOPIC;
use crate::ros::endpoints::subscription;
use crate::ros::messages::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus};
use crate::ros::messages::{ConditionTrend, FaultSeverity};
use crate::ros::node::NodeSetup;
use crate::ros::qos;
use crate::ros::runtime::{runtime, spawn_spinner};

/// Name of a DiagnosticStatus level.
pub fn level_name(level: u8) -> &'static str {
    match level {
        DiagnosticStatus::OK => "OK",
        DiagnosticStatus::WARN => "WARN",
        DiagnosticStatus::ERROR => "ERROR",
        DiagnosticStatus::STALE => "STALE",
        _ => "?",
    }
}

/// The analysis-failure part of a /diagnostics status (`failed_hops=N last_error="..."`),
/// empty when no hop failed.
pub fn failure_note(st: &DiagnosticStatus) -> String {
    match st.value("failed_hops") {
        Some(n) if n != "0" => format!(
            " failed_hops={n} last_error=\"{}\"",
            st.value("last_error").unwrap_or("-")
        ),
        _ => String::new(),
    }
}

#[derive(Default)]
struct Summary {
    reports: u64,
    faults: BTreeMap<String, u64>,
    levels: BTreeMap<&'static str, u64>,
    first_fault_s: BTreeMap<String, f64>,
    /// The fault of the latest reports and when it began (every report since says it).
    steady: Option<(String, f64, u64)>,
    last: Option<String>,
    failures: Option<String>,
}

/// The line of one ConditionTrend: `trend <frame> stage=... health_index=... rul_s=...
/// rul_low_s=... rul_high_s=... rms=... peak=... baseline_frozen=... stamp=...`.
pub fn trend_line(m: &ConditionTrend) -> String {
    let stage = ["ok", "alert", "danger"]
        .get(usize::from(m.alarm_stage))
        .unwrap_or(&"?");
    let rms = m.indicator_values.first().copied().unwrap_or(f64::NAN);
    format!(
        "trend {} stage={stage} health_index={:.2} rul_s={:.0} rul_low_s={:.0} rul_high_s={:.0} rms_m_s2={rms:.3} peak_m_s2={:.2} baseline_frozen={} rpm={:.1} stamp={:.3}",
        m.header.frame_id,
        m.health_index,
        m.rul_s,
        m.rul_low_s,
        m.rul_high_s,
        m.peak_m_s2,
        m.baseline_frozen,
        m.shaft_rpm,
        m.header.stamp.to_seconds()
    )
}

/// The trend keys of a monitor's channel status, as one `trend_status` line (`None`
/// without them).
pub fn trend_status_line(st: &DiagnosticStatus) -> Option<String> {
    st.value("trend_stage")?;
    let keys = [
        "trend_stage",
        "trend_health_index",
        "trend_rul_s",
        "trend_rul_low_s",
        "trend_rul_high_s",
        "trend_baseline",
        "trend_points",
        "trend_resumed",
        "trend_points_stored",
        "trend_points_not_stored",
        "trend_store_write_ms",
        "trend_store_write_max_ms",
    ];
    let mut line = format!("trend_status hw={}", st.hardware_id);
    for k in keys {
        if let Some(v) = st.value(k) {
            line.push_str(&format!(" {k}={}", v.replace(' ', "_")));
        }
    }
    Some(line)
}

/// Watches for `duration_s` seconds, then prints the summary.
pub fn run(ros: &RosArgs, domain_id: u16, duration_s: f64) -> anyhow::Result<()> {
    let setup = NodeSetup::resolve("bearing_watch", ros, domain_id, &[], &|_, _| Ok(()))?;
    let (_context, mut node) =
        setup.create_node(Box::new(|_, _| Ok(())), Box::new(|_, _| Ok(())))?;
    let sev = subscription::<FaultSeverity>(
        &mut node,
        &setup,
        ros,
        "fault_severity",
        &qos::reliable(qos::DEFAULT_DEPTH),
    )?;
    let diag = subscription::<DiagnosticArray>(
        &mut node,
        &setup,
        ros,
        DIAGNOSTICS_TOPIC,
        &qos::diagnostics(),
    )?;
    let trend = subscription::<ConditionTrend>(
        &mut node,
        &setup,
        ros,
        "condition_trend",
        &qos::reliable(qos::DEFAULT_DEPTH),
    )?;
    let rt = runtime(1)?;
    spawn_spinner(&rt, &mut node)?;
    let started = Instant::now();
    let summary = Rc::new(RefCell::new(Summary::default()));
    let severities = {
        let summary = Rc::clone(&summary);
        sev.async_stream().for_each(move |r| {
                if let Ok((m, _)) = r {
                    let t = started.elapsed().as_secs_f64();
                    println!(
                        "[{t:6.1}s] severity {} fault={} confidence={:.2} severity={:.2} level={} rpm={:.1} bpfi_hz={:.2} iso={} v_rms_mm_s={:.2} stamp={:.3}",
                        m.header.frame_id, m.fault, m.confidence, m.severity_index, level_name(m.level),
                        m.shaft_rpm, m.bpfi_hz, m.iso_zone, m.velocity_rms_mm_s, m.header.stamp.to_seconds()
                    );
                    let mut s = summary.borrow_mut();
                    s.reports += 1;
                    *s.faults.entry(m.fault.clone()).or_default() += 1;
                    s.first_fault_s.entry(m.fault.clone()).or_insert(t);
                    match &mut s.steady {
                        Some((f, _, n)) if *f == m.fault => *n += 1,
                        _ => s.steady = Some((m.fault.clone(), t, 1)),
                    }
                    s.last = Some(format!("fault={} level={} rpm={:.1}", m.fault, level_name(m.level), m.shaft_rpm));
                }
                futures::future::ready(())
            })
    };
    let diagnostics = {
        let summary = Rc::clone(&summary);
        diag.async_stream().for_each(move |r| {
                if let Ok((m, _)) = r {
                    let t = started.elapsed().as_secs_f64();
                    for st in m.status.iter().filter(|s| s.name.contains("bearing_monitor") || s.value("expected_bpfi_hz").is_some()) {
                        println!(
                            "[{t:6.1}s] diagnostics \"{}\" hw={} level={} fault={} shaft_rpm={} expected_bpfi_hz={} stamp={:.3}{} msg=\"{}\"",
                            st.name, st.hardware_id, level_name(st.level),
                            st.value("fault").unwrap_or("-"), st.value("shaft_rpm").unwrap_or("-"),
                            st.value("expected_bpfi_hz").unwrap_or("-"), m.header.stamp.to_seconds(),
                            failure_note(st), st.message
                        );
                        let note = failure_note(st);
                        if !note.is_empty() {
                            summary.borrow_mut().failures = Some(format!("{} ({}):{note}", st.name, st.hardware_id));
                        }
                        if let Some(p99) = st.value("hop_latency_p99_ms") {
                            let v = |k| st.value(k).unwrap_or("-");
                            println!("[{t:6.1}s] latency hw={} hop_latency_p50_ms={} hop_latency_p99_ms={p99} hop_latency_max_ms={} hops={}", st.hardware_id, v("hop_latency_p50_ms"), v("hop_latency_max_ms"), v("hops"));
                        }
                        if let Some(line) = trend_status_line(st) {
                            println!("[{t:6.1}s] {line}");
                        }
                        *summary.borrow_mut().levels.entry(level_name(st.level)).or_default() += 1;
                    }
                }
                futures::future::ready(())
            })
    };
    let trends = trend.async_stream().for_each(move |r| {
        if let Ok((m, _)) = r {
            let t = started.elapsed().as_secs_f64();
            println!("[{t:6.1}s] {}", trend_line(&m));
        }
        futures::future::ready(())
    });
    rt.block_on(async {
        let both = futures::future::join3(severities, diagnostics, trends);
        let _ = tokio::time::timeout(Duration::from_secs_f64(duration_s.max(0.1)), both).await;
    });
    let s = summary.borrow();
    println!(
        "summary: {} fault reports in {:.1} s",
        s.reports,
        started.elapsed().as_secs_f64()
    );
    for (f, n) in &s.faults {
        println!(
            "summary: fault {f}: {n} reports, first after {:.1} s",
            s.first_fault_s.get(f).copied().unwrap_or(0.0)
        );
    }
    if let Some((f, since, n)) = &s.steady {
        println!(
            "summary: fault {f} on every report since {since:.1} s ({n} of {})",
            s.reports
        );
    }
    for (l, n) in &s.levels {
        println!("summary: diagnostics {l}: {n}");
    }
    println!("summary: last {}", s.last.as_deref().unwrap_or("none"));
    if let Some(f) = &s.failures {
        println!("summary: failed analyses: {f}");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failed_hops_are_shown() {
        let ok = DiagnosticStatus::new(DiagnosticStatus::OK, "m: de", "ok", "de")
            .with_value("failed_hops", 0);
        assert_eq!(failure_note(&ok), "");
        let failing = DiagnosticStatus::new(DiagnosticStatus::WARN, "m: de", "x", "de")
            .with_value("failed_hops", 19)
            .with_value("last_error", "band empty");
        assert_eq!(
            failure_note(&failing),
            " failed_hops=19 last_error=\"band empty\""
        );
    }
}
