//! `ros_probe`: a prototype ROS 2 node that exercises the plumbing of `bearing_monitor::ros`
//! (to be replaced by the real monitor and simulator nodes).
//!
//! It publishes a synthetic accelerometer tone as `vibration` (bearing_monitor_msgs/
//! VibrationBatch, sensor-data QoS), its raw spectrum as `diagnostic_spectrum` and, once
//! a speed is known, the kinematic `fault_severity` (both reliable), and a status on
//! `/diagnostics` (reliable); it subscribes to
//! `shaft_speed` (bearing_monitor_msgs/ShaftSpeed, sensor-data QoS) and reports the last
//! speed in the diagnostics, and serves its parameters (`channel`, `unit`,
//! `sample_rate_hz`, `batch_size`, `tone_hz`, `bearing`) over the parameter services; a bad value is
//! refused with a reason.
//!
//!     launch-scripts/netns-run.sh target/debug/ros_probe --period-ms 100 --ros-args -r __ns:=/line1
//!
//! Prints one line per event on stdout (`ready`, `speed rpm=...`, `param name=...`).

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use anyhow::Context as _;
use bearing_monitor::bearing::{fault_frequencies, Catalog};
use bearing_monitor::dsp::{amplitude_spectrum, Window};
use bearing_monitor::ros::args::parse_ros_args;
use bearing_monitor::ros::diagnostics::DIAGNOSTICS_TOPIC;
use bearing_monitor::ros::endpoints::{announce_ready, publisher, subscription};
use bearing_monitor::ros::messages::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus};
use bearing_monitor::ros::messages::std_msgs::Header;
use bearing_monitor::ros::messages::{
    DiagnosticSpectrum, FaultSeverity, ShaftSpeed, VibrationBatch,
};
use bearing_monitor::ros::node::{domain_id_from, NodeSetup};
use bearing_monitor::ros::qos;
use bearing_monitor::ros::reports::MarkedLine;
use bearing_monitor::ros::runtime::{runtime, sleep, spawn_spinner};
use clap::Parser;
use futures::StreamExt as _;
use ros2_client::ParameterValue;

#[derive(Parser, Debug)]
#[command(name = "ros_probe", about = "Prototype ROS 2 node of bearing_monitor")]
struct Cli {
    /// Time between batches [ms].
    #[arg(long, default_value_t = 100)]
    period_ms: u64,
    /// Stop after this many seconds (0: run until killed).
    #[arg(long, default_value_t = 0.0)]
    run_s: f64,
}

const UNITS: [&str; 2] = ["m/s^2", "g"];

fn declared() -> Vec<(&'static str, ParameterValue)> {
    vec![
        ("channel", ParameterValue::String("de_accel".into())),
        ("unit", ParameterValue::String("m/s^2".into())),
        ("sample_rate_hz", ParameterValue::Double(12_000.0)),
        ("batch_size", ParameterValue::Integer(1024)),
        ("tone_hz", ParameterValue::Double(162.0)),
        ("bearing", ParameterValue::String("SKF-6205".into())),
    ]
}

/// Refuses values the node cannot work with; the reason goes back to the caller.
fn validate(name: &str, value: &ParameterValue) -> Result<(), String> {
    match (name, value) {
        ("sample_rate_hz", ParameterValue::Double(r)) if !(r.is_finite() && *r > 0.0) => Err(
            format!("sample_rate_hz must be a positive number of Hz, got {r}"),
        ),
        ("batch_size", ParameterValue::Integer(n)) if !(16..=16_384).contains(n) => {
            Err(format!("batch_size must be 16..=16384 samples, got {n}"))
        }
        ("unit", ParameterValue::String(u)) if !UNITS.contains(&u.as_str()) => {
            Err(format!("unit must be one of {UNITS:?}, got {u:?}"))
        }
        ("tone_hz", ParameterValue::Double(f)) if !(f.is_finite() && *f >= 0.0) => {
            Err(format!("tone_hz must be >= 0 Hz, got {f}"))
        }
        ("bearing", ParameterValue::String(id)) => Catalog::builtin()
            .get(id)
            .map(|_| ())
            .map_err(|e| format!("bearing: {e}")),
        _ => Ok(()),
    }
}

/// The parameters as the publishing loop reads them.
#[derive(Debug, Clone)]
struct Settings {
    channel: String,
    unit: String,
    sample_rate_hz: f64,
    batch_size: usize,
    tone_hz: f64,
    bearing: String,
}

impl Settings {
    fn apply(&mut self, name: &str, value: &ParameterValue) {
        match (name, value) {
            ("channel", ParameterValue::String(s)) => self.channel.clone_from(s),
            ("unit", ParameterValue::String(s)) => self.unit.clone_from(s),
            ("sample_rate_hz", ParameterValue::Double(r)) => self.sample_rate_hz = *r,
            ("batch_size", ParameterValue::Integer(n)) => {
                self.batch_size = usize::try_from(*n).unwrap_or(1)
            }
            ("tone_hz", ParameterValue::Double(f)) => self.tone_hz = *f,
            ("bearing", ParameterValue::String(s)) => self.bearing.clone_from(s),
            _ => {}
        }
    }
}

fn main() -> std::process::ExitCode {
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn run() -> anyhow::Result<()> {
    let parsed = parse_ros_args(std::env::args().skip(1)).context("bad ROS arguments")?;
    let cli =
        Cli::parse_from(std::iter::once("ros_probe".to_string()).chain(parsed.program.clone()));
    let ros = parsed.ros;
    let domain_id = domain_id_from(std::env::var("ROS_DOMAIN_ID").ok().as_deref())?;
    let declared = declared();
    let setup = NodeSetup::resolve("ros_probe", &ros, domain_id, &declared, &validate)?;
    setup.warn_ignored_overrides();

    let settings = Arc::new(Mutex::new(Settings {
        channel: String::new(),
        unit: String::new(),
        sample_rate_hz: 1.0,
        batch_size: 1,
        tone_hz: 0.0,
        bearing: String::new(),
    }));
    let on_set = {
        let settings = Arc::clone(&settings);
        Box::new(move |name: &str, value: &ParameterValue| {
            if let Ok(mut s) = settings.lock() {
                s.apply(name, value);
            }
            println!("param name={name} value={value:?}");
            Ok(())
        })
    };
    let started = Instant::now();
    let (_context, mut node) = setup.create_node(Box::new(validate), on_set)?;

    let vibration =
        publisher::<VibrationBatch>(&mut node, &setup, &ros, "vibration", &qos::sensor_data())?;
    let diagnostics = publisher::<DiagnosticArray>(
        &mut node,
        &setup,
        &ros,
        DIAGNOSTICS_TOPIC,
        &qos::diagnostics(),
    )?;
    let speed =
        subscription::<ShaftSpeed>(&mut node, &setup, &ros, "shaft_speed", &qos::sensor_data())?;
    let severity = publisher::<FaultSeverity>(
        &mut node,
        &setup,
        &ros,
        "fault_severity",
        &qos::reliable(qos::DEFAULT_DEPTH),
    )?;
    let spectrum = publisher::<DiagnosticSpectrum>(
        &mut node,
        &setup,
        &ros,
        "diagnostic_spectrum",
        &qos::reliable(qos::DEFAULT_DEPTH),
    )?;

    let rt = runtime(1)?;
    spawn_spinner(&rt, &mut node)?;
    announce_ready(
        &node,
        &format!("after_ms={}", started.elapsed().as_millis()),
    );

    let last_rpm: Arc<Mutex<Option<f64>>> = Arc::new(Mutex::new(None));
    let receive = {
        let last_rpm = Arc::clone(&last_rpm);
        speed.async_stream().for_each(move |result| {
            match result {
                Ok((msg, _info)) => {
                    println!(
                        "speed rpm={} frame={} after_ms={}",
                        msg.rpm,
                        msg.header.frame_id,
                        started.elapsed().as_millis()
                    );
                    if let Ok(mut r) = last_rpm.lock() {
                        *r = Some(msg.rpm);
                    }
                }
                Err(e) => eprintln!("warning: bad ShaftSpeed sample: {e:?}"),
            }
            futures::future::ready(())
        })
    };

    let period = Duration::from_millis(cli.period_ms.max(1));
    let publish = async {
        let mut sequence: u64 = 0;
        let mut phase_s = 0.0_f64;
        loop {
            let s = settings
                .lock()
                .map(|s| s.clone())
                .map_err(|_| anyhow::anyhow!("settings lock poisoned"))?;
            let stamp = node.time_now();
            let dt = 1.0 / s.sample_rate_hz;
            let samples: Vec<f32> = (0..s.batch_size)
                .map(|k| {
                    (2.0 * std::f64::consts::PI * s.tone_hz * (phase_s + k as f64 * dt)).sin()
                        as f32
                })
                .collect();
            phase_s += s.batch_size as f64 * dt;
            let rpm = last_rpm.lock().ok().and_then(|r| *r);
            let header = Header::new(stamp, &s.channel);
            let (report, raw_spectrum) = match reports(&s, header.clone(), &samples, rpm) {
                Ok(pair) => pair,
                Err(e) => {
                    eprintln!("warning: no spectrum or report for this batch: {e:#}");
                    (None, None)
                }
            };
            let batch = VibrationBatch {
                header,
                sample_rate: s.sample_rate_hz,
                unit: s.unit.clone(),
                samples,
            };
            if let Err(e) = vibration.publish(batch) {
                eprintln!("warning: VibrationBatch not sent: {e:?}");
            }
            if let Some(message) = raw_spectrum {
                if let Err(e) = spectrum.publish(message) {
                    eprintln!("warning: DiagnosticSpectrum not sent: {e:?}");
                }
            }
            if let Some(report) = report {
                if let Err(e) = severity.publish(report) {
                    eprintln!("warning: FaultSeverity not sent: {e:?}");
                }
            }
            let status = DiagnosticStatus::new(
                DiagnosticStatus::OK,
                &format!("{}: {}", node.fully_qualified_name(), s.channel),
                "probe running",
                &s.channel,
            )
            .with_value("sequence", sequence)
            .with_value(
                "shaft_rpm",
                rpm.map_or_else(|| "none".to_string(), |r| r.to_string()),
            );
            if let Err(e) =
                diagnostics.publish(DiagnosticArray::new(Header::new(stamp, ""), vec![status]))
            {
                eprintln!("warning: DiagnosticArray not sent: {e:?}");
            }
            sequence += 1;
            if cli.run_s > 0.0 && started.elapsed().as_secs_f64() >= cli.run_s {
                return anyhow::Ok(());
            }
            sleep(period).await;
        }
    };

    // the receive stream never ends: the publish loop decides when the probe stops
    rt.block_on(async {
        use futures::future::{select, Either};
        match select(std::pin::pin!(publish), std::pin::pin!(receive)).await {
            Either::Left((result, _)) => result,
            Either::Right(((), publish)) => publish.await,
        }
    })
}

/// The kinematic report (once a shaft speed is known) and the raw spectrum of a batch,
/// with the shaft rate and the first BPFI harmonics marked. The probe diagnoses nothing:
/// fault `none`, expected and measured amplitudes read off the raw spectrum.
fn reports(
    s: &Settings,
    header: Header,
    samples: &[f32],
    rpm: Option<f64>,
) -> anyhow::Result<(Option<FaultSeverity>, Option<DiagnosticSpectrum>)> {
    let signal: Vec<f64> = samples.iter().map(|&x| f64::from(x)).collect();
    let raw = amplitude_spectrum(&signal, s.sample_rate_hz, Window::Hann)?;
    let mut lines = Vec::new();
    let report = match rpm {
        Some(rpm) => {
            let bearing = Catalog::builtin().get(&s.bearing)?;
            let f = fault_frequencies(bearing, rpm / 60.0);
            let mut report = FaultSeverity::kinematics(header.clone(), &s.bearing, rpm, &f);
            lines.push(MarkedLine {
                name: "FR".into(),
                hz: f.shaft_hz,
            });
            for k in 1..=3 {
                let name = if k == 1 {
                    "BPFI".to_string()
                } else {
                    format!("{k}xBPFI")
                };
                lines.push(MarkedLine {
                    name,
                    hz: f64::from(k) * f.bpfi_hz,
                });
            }
            for line in &lines[1..] {
                let measured = raw.values.get(raw.bin(line.hz)).copied().unwrap_or(0.0);
                report.push_line(line, 0.0, measured);
            }
            Some(report)
        }
        None => None,
    };
    let message = DiagnosticSpectrum::from_spectrum(header, DiagnosticSpectrum::RAW, &raw, &lines);
    Ok((report, Some(message)))
}
