//! `bearing replay`: the monitor run offline on a bag (deterministic, no DDS), one line
//! per FaultSeverity, optionally the outputs recorded into a bag.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;

use crate::monitor::MonitorSettings;
use crate::ros::args::{parse_ros_args, RosArgs};
use crate::ros::bag::Bag;
use crate::ros::messages::FaultSeverity;
use crate::ros::monitor_node::params::{declared, validate};
use crate::ros::node::NodeSetup;
use crate::ros::replay::{replay, InputTopics, OutputRecorder, ReplayOutput};
use crate::ros::reports::fault_severity_json;

#[derive(Args, Debug)]
pub struct ReplayArgs {
    /// Bag folder (or one .mcap file) with /vibration and /shaft_speed.
    pub bag: PathBuf,
    /// Monitor parameter file (as for bearing_monitor, e.g. params/monitor.yaml).
    #[arg(long)]
    pub params_file: Option<PathBuf>,
    /// A monitor parameter NAME:=VALUE (repeatable; overrides the file).
    #[arg(short = 'p', long = "param", value_name = "NAME:=VALUE")]
    pub params: Vec<String>,
    /// Print one JSON line per FaultSeverity (the message's fields).
    #[arg(long)]
    pub json: bool,
    /// Write /fault_severity, /spectrum and /diagnostics to this new bag folder.
    #[arg(long)]
    pub record: Option<PathBuf>,
    /// Vibration topic in the bag (VibrationBatch, or Imu with vibration_input:=imu).
    #[arg(long, default_value = "/vibration")]
    pub vibration_topic: String,
    /// Speed topic in the bag (default after speed_input: /shaft_speed for ShaftSpeed or
    /// Float64, /joint_states for JointState, /tacho for TachometerPulses).
    #[arg(long)]
    pub speed_topic: Option<String>,
}

/// The monitor settings of `bearing_monitor` from a parameter file and `NAME:=VALUE`
/// overrides, validated as the node validates them.
pub fn settings_of(params_file: Option<&PathBuf>, params: &[String]) -> Result<MonitorSettings> {
    // the same parsing as `bearing_monitor --ros-args --params-file F -p NAME:=VALUE`
    let mut line = vec!["--ros-args".to_string()];
    if let Some(f) = params_file {
        line.push("--params-file".into());
        line.push(f.display().to_string());
    }
    for p in params {
        line.push("-p".into());
        line.push(p.clone());
    }
    let ros: RosArgs = parse_ros_args(line).context("bad parameters")?.ros;
    let setup = NodeSetup::resolve("bearing_monitor", &ros, 0, &declared(), &validate)?;
    setup.warn_ignored_overrides();
    Ok(setup.start_settings())
}

/// What the replay's reports said, per verdict (`FaultSeverity.fault`, the latched alarm).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct VerdictSummary {
    /// (verdict, hops, first hop index from 1, its stamp [s]) in order of appearance.
    pub verdicts: Vec<(String, u64, u64, f64)>,
    /// Reports seen.
    pub hops: u64,
    /// The last report's verdict.
    pub last: Option<String>,
}

impl VerdictSummary {
    /// Counts one report.
    pub fn add(&mut self, m: &FaultSeverity) {
        self.hops += 1;
        match self.verdicts.iter_mut().find(|v| v.0 == m.fault) {
            Some(v) => v.1 += 1,
            None => {
                self.verdicts
                    .push((m.fault.clone(), 1, self.hops, m.header.stamp.to_seconds()))
            }
        }
        self.last = Some(m.fault.clone());
    }

    /// One line: `summary: 40 hops; inner_race 35 hops (first: hop 6, t=...s); none 5 hops
    /// (first: hop 1, ...); final: inner_race`.
    pub fn line(&self) -> String {
        let parts: Vec<String> = self
            .verdicts
            .iter()
            .map(|(v, n, first, t)| format!("{v} {n} hops (first: hop {first}, t={t:.3}s)"))
            .collect();
        format!(
            "summary: {} hops; {}; final: {}",
            self.hops,
            if parts.is_empty() {
                "no reports".to_string()
            } else {
                parts.join("; ")
            },
            self.last.as_deref().unwrap_or("none (no report)")
        )
    }
}

/// Runs `bearing replay`.
pub fn run(args: &ReplayArgs) -> Result<()> {
    let settings = settings_of(args.params_file.as_ref(), &args.params)?;
    let bag = Bag::open(&args.bag)?;
    let defaults = InputTopics::for_speed_input(&settings.speed_input);
    let topics = InputTopics {
        vibration: args.vibration_topic.clone(),
        imu: args.vibration_topic.clone(),
        shaft_speed: args.speed_topic.clone().unwrap_or(defaults.shaft_speed),
    };
    let mut recorder = match &args.record {
        Some(dir) => Some(OutputRecorder::create(dir)?),
        None => None,
    };
    let mut summary = VerdictSummary::default();
    let stats = replay(&bag, &settings, &topics, "bearing_monitor", |t, out| {
        if let ReplayOutput::Severity(m) = &out {
            summary.add(m);
            if args.json {
                println!("{}", fault_severity_json(m));
            } else {
                println!(
                    "t={:.3}s frame={} fault={} confidence={:.3} severity={:.3} level={} rpm={:.1} iso_zone={}",
                    m.header.stamp.to_seconds(),
                    m.header.frame_id,
                    m.fault,
                    m.confidence,
                    m.severity_index,
                    ["OK", "WARN", "ERROR"].get(usize::from(m.level)).unwrap_or(&"?"),
                    m.shaft_rpm,
                    m.iso_zone
                );
            }
        }
        match recorder.as_mut() {
            Some(r) => r.record(t, &out),
            None => Ok(()),
        }
    })
    .map_err(|e| anyhow::anyhow!("replay of {}: {e}", args.bag.display()))?;
    if let Some(r) = recorder {
        let info = r.finish()?;
        eprintln!(
            "recorded {} messages into {}",
            info.message_count,
            args.record
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_default()
        );
    }
    eprintln!(
        "replayed {} inputs ({} undecodable): {} reports, {} diagnostics",
        stats.inputs, stats.undecodable, stats.reports, stats.diagnostics
    );
    eprintln!("{}", summary.line());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ros::messages::builtin_interfaces::Time;
    use crate::ros::messages::std_msgs::Header;

    #[test]
    fn the_summary_counts_verdicts_and_names_their_first_hop() {
        let mut s = VerdictSummary::default();
        for (k, fault) in ["none", "none", "inner_race", "inner_race", "inner_race"]
            .iter()
            .enumerate()
        {
            let m = FaultSeverity {
                header: Header::new(Time::from_nanos(k as i64 * 500_000_000), "DE"),
                fault: fault.to_string(),
                ..FaultSeverity::default()
            };
            s.add(&m);
        }
        assert_eq!(
            s.line(),
            "summary: 5 hops; none 2 hops (first: hop 1, t=0.000s); inner_race 3 hops (first: hop 3, t=1.000s); final: inner_race"
        );
    }
}
