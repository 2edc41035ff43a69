//! The offline monitor: [`MessageMonitor`] run on a bag's messages in log-time order, with
//! the bag's time as the monitor's clock. No DDS, no threads (model predictions are
//! computed in place): the same bag and settings give the same outputs on every run.

use crate::monitor::ExpectationCache;
use crate::monitor::MonitorSettings;
use crate::monitor::SpeedInput;
use crate::monitor::TrendUpdate;
use crate::ros::bag::{Bag, BagError, BagWriter, OfferedQos};
use crate::ros::diagnostics::DIAGNOSTICS_TOPIC;
use crate::ros::messages::builtin_interfaces::Time;
use crate::ros::messages::diagnostic_msgs::DiagnosticArray;
use crate::ros::messages::sensor_msgs::{Imu, JointState};
use crate::ros::messages::std_msgs::Float64;
use crate::ros::messages::{
    ConditionTrend, DiagnosticSpectrum, FaultSeverity, ShaftSpeed, TachometerPulses, VibrationBatch,
};
use crate::ros::monitor_node::message_monitor::MessageMonitor;
use crate::ros::monitor_node::speed_sources;

/// The bag topics the monitor reads.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InputTopics {
    /// VibrationBatch topic (`vibration_input: vibration_batch`).
    pub vibration: String,
    /// sensor_msgs/Imu topic (`vibration_input: imu`).
    pub imu: String,
    /// The speed topic of `speed_input`: ShaftSpeed or std_msgs/Float64, JointState,
    /// TachometerPulses (not read with `estimate`).
    pub shaft_speed: String,
}

impl Default for InputTopics {
    fn default() -> Self {
        InputTopics {
            vibration: "/vibration".into(),
            imu: "/imu".into(),
            shaft_speed: "/shaft_speed".into(),
        }
    }
}

impl InputTopics {
    /// The default topics, the speed's as the node names it for `speed_input`
    /// (`/shaft_speed`, `/joint_states`, `/tacho`).
    pub fn for_speed_input(speed_input: &str) -> InputTopics {
        let topic = speed_sources::topic(SpeedInput::of(speed_input)).unwrap_or("shaft_speed");
        InputTopics {
            shaft_speed: format!("/{topic}"),
            ..InputTopics::default()
        }
    }
}

/// One output of the monitor with the bag time it was produced at.
#[derive(Debug, Clone, PartialEq)]
pub enum ReplayOutput {
    /// A hop's fault report (`fault_severity`).
    Severity(FaultSeverity),
    /// A hop's spectrum (`spectrum`).
    Spectrum(DiagnosticSpectrum),
    /// The periodic `/diagnostics` array.
    Diagnostics(DiagnosticArray),
    /// A hop's speed estimated from the vibration (`speed_estimate`).
    SpeedEstimate(ShaftSpeed),
    /// A channel's trend point (`condition_trend`): the message and the engine's point.
    Trend(Box<ReplayTrend>),
}

/// A trend point of a replay.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayTrend {
    pub message: ConditionTrend,
    pub update: TrendUpdate,
}

/// Counts of a replay.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ReplayStats {
    /// Input messages fed to the monitor.
    pub inputs: u64,
    /// Input messages that did not decode (skipped with a warning).
    pub undecodable: u64,
    /// FaultSeverity reports.
    pub reports: u64,
    /// DiagnosticArray messages.
    pub diagnostics: u64,
}

/// Replays `bag` into a monitor with `settings`; `sink` gets each output with its bag
/// time [ns] (a hop's: its stamp, the window's end; /diagnostics: its stamp). /diagnostics is produced at `diagnostics_rate_hz` of bag time from
/// the first input on, named `node_name`.
pub fn replay(
    bag: &Bag,
    settings: &MonitorSettings,
    topics: &InputTopics,
    node_name: &str,
    mut sink: impl FnMut(u64, ReplayOutput) -> Result<(), BagError>,
) -> Result<ReplayStats, String> {
    let mut core = MessageMonitor::new(settings.clone(), ExpectationCache::blocking())?;
    let imu = settings.vibration_input == "imu";
    let speed_input = SpeedInput::of(&settings.speed_input);
    let vibration_topic = if imu { &topics.imu } else { &topics.vibration };
    let vib = bag.topic(vibration_topic);
    // with `estimate` the bag's speed topic, if any, is not read
    let speed = bag
        .topic(&topics.shaft_speed)
        .filter(|_| speed_input != SpeedInput::Estimate);
    if vib.is_none() {
        return Err(format!(
            "the bag has no topic {vibration_topic} (topics: {})",
            bag.topics
                .iter()
                .map(|t| t.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    let period_ns = (1e9 / settings.diagnostics_rate_hz.max(1e-3)) as u64;
    let mut next_diagnostics: Option<u64> = None;
    let mut stats = ReplayStats::default();
    let mut emit = |t: u64, out: ReplayOutput, stats: &mut ReplayStats| {
        match &out {
            ReplayOutput::Severity(_) => stats.reports += 1,
            ReplayOutput::Diagnostics(_) => stats.diagnostics += 1,
            ReplayOutput::Spectrum(_) | ReplayOutput::SpeedEstimate(_) | ReplayOutput::Trend(_) => {
            }
        }
        sink(t, out).map_err(|e| e.to_string())
    };
    for m in &bag.messages {
        let is_vib = Some(m.topic) == vib;
        if !is_vib && Some(m.topic) != speed {
            continue;
        }
        let t = m.log_time_ns;
        let next = next_diagnostics.get_or_insert(t + period_ns);
        while *next <= t {
            let array = core.diagnostics(
                node_name,
                Time::from_nanos(*next as i64),
                *next as f64 * 1e-9,
            );
            emit(*next, ReplayOutput::Diagnostics(array), &mut stats)?;
            *next += period_ns;
        }
        let now_s = t as f64 * 1e-9;
        stats.inputs += 1;
        let hop = match (is_vib, imu) {
            (true, false) => bag
                .decode::<VibrationBatch>(m)
                .map(|b| core.on_vibration(&b, now_s, None)),
            (true, true) => bag.decode::<Imu>(m).map(|b| core.on_imu(&b, now_s, None)),
            (false, _) => match speed_input {
                SpeedInput::Float64 => bag
                    .decode::<Float64>(m)
                    .map(|s| core.on_speed_f64(&s, now_s)),
                SpeedInput::JointState => bag
                    .decode::<JointState>(m)
                    .map(|s| core.on_joint_state(&s, now_s)),
                SpeedInput::Tacho => bag
                    .decode::<TachometerPulses>(m)
                    .map(|s| core.on_tacho(&s, now_s)),
                SpeedInput::ShaftSpeed | SpeedInput::Estimate => bag
                    .decode::<ShaftSpeed>(m)
                    .map(|s| core.on_shaft_speed(&s, now_s)),
            }
            .map(|()| None),
        };
        match hop {
            Ok(Some(out)) => {
                // a hop's outputs carry its window's end: that is their time
                let at = u64::try_from(out.severity.header.stamp.to_nanos()).unwrap_or(t);
                if let Some(e) = out.speed_estimate {
                    emit(at, ReplayOutput::SpeedEstimate(e), &mut stats)?;
                }
                if let Some(update) = out.trend {
                    let s = &out.severity;
                    let message =
                        ConditionTrend::from_update(&update, &s.header.frame_id, &s.bearing_id);
                    let trend = ReplayTrend { message, update };
                    emit(at, ReplayOutput::Trend(Box::new(trend)), &mut stats)?;
                }
                emit(at, ReplayOutput::Severity(out.severity), &mut stats)?;
                for s in out.spectra {
                    emit(at, ReplayOutput::Spectrum(s), &mut stats)?;
                }
            }
            Ok(None) => {}
            Err(e) => {
                stats.undecodable += 1;
                eprintln!("warning: message skipped: {e}");
            }
        }
    }
    Ok(stats)
}

/// Writes the monitor's outputs into a bag: `/fault_severity`, `/spectrum`,
/// `/speed_estimate`, `/condition_trend` and `/diagnostics` with the monitor's QoS, log
/// time = their stamp.
pub struct OutputRecorder {
    writer: BagWriter,
}

impl OutputRecorder {
    /// Starts the output bag in `dir` (must not exist or be empty).
    pub fn create(dir: &std::path::Path) -> Result<OutputRecorder, BagError> {
        let mut writer = BagWriter::create(dir)?;
        writer.add_topic::<FaultSeverity>("/fault_severity", OfferedQos::reliable())?;
        writer.add_topic::<DiagnosticSpectrum>("/spectrum", OfferedQos::reliable())?;
        writer.add_topic::<DiagnosticArray>(DIAGNOSTICS_TOPIC, OfferedQos::reliable())?;
        writer.add_topic::<ShaftSpeed>("/speed_estimate", OfferedQos::reliable())?;
        writer.add_topic::<ConditionTrend>("/condition_trend", OfferedQos::reliable())?;
        Ok(OutputRecorder { writer })
    }

    /// Records one output at `time_ns`.
    pub fn record(&mut self, time_ns: u64, out: &ReplayOutput) -> Result<(), BagError> {
        match out {
            ReplayOutput::Severity(m) => self.writer.write("/fault_severity", time_ns, m),
            ReplayOutput::Spectrum(m) => self.writer.write("/spectrum", time_ns, m),
            ReplayOutput::Diagnostics(m) => self.writer.write(DIAGNOSTICS_TOPIC, time_ns, m),
            ReplayOutput::SpeedEstimate(m) => self.writer.write("/speed_estimate", time_ns, m),
            ReplayOutput::Trend(t) => self.writer.write("/condition_trend", time_ns, &t.message),
        }
    }

    /// Finishes the bag.
    pub fn finish(self) -> Result<crate::ros::bag::BagInfo, BagError> {
        self.writer.finish()
    }
}
