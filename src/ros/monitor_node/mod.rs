//! The `bearing_monitor` node: subscribes to `vibration` (VibrationBatch, or
//! sensor_msgs/Imu on `imu`) and `shaft_speed` (ShaftSpeed, or std_msgs/Float64 with a
//! unit), keeps a rolling window per channel, diagnoses each hop and publishes
//! `fault_severity`, `spectrum` and `/diagnostics`. All names are relative, so `__ns`
//! and remapping work. Parameters: see [`params`] and params/monitor.yaml; with
//! `use_sim_time:=true` the monitor's time (staleness, /diagnostics stamps) is the latest
//! `/clock` (rosgraph_msgs/Clock, e.g. from `bearing_play`). The logic is [`core`].

pub mod analysis;
pub mod core;
pub mod expectations;
pub mod hop_report;
pub mod params;

use std::cell::RefCell;
use std::rc::Rc;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use futures::StreamExt as _;
use ros2_client::{Node, ParameterValue, Subscription};

use crate::ros::args::RosArgs;
use crate::ros::diagnostics::DIAGNOSTICS_TOPIC;
use crate::ros::endpoints::{announce_ready, publisher, ready_line, subscription};
use crate::ros::messages::builtin_interfaces::Time;
use crate::ros::messages::diagnostic_msgs::DiagnosticArray;
use crate::ros::messages::rosgraph_msgs::Clock;
use crate::ros::messages::sensor_msgs::Imu;
use crate::ros::messages::std_msgs::Float64;
use crate::ros::messages::{DiagnosticSpectrum, FaultSeverity, ShaftSpeed, VibrationBatch};
use crate::ros::node::{apply_to_shared, NodeSetup};
use crate::ros::qos;
use crate::ros::reports;

use self::core::MonitorCore;
use expectations::ExpectationCache;
use params::{declared, validate, MonitorSettings};

/// The live node's state: the core, the parameter values the services set, and the
/// node's clock.
struct State {
    settings: Arc<Mutex<MonitorSettings>>,
    core: MonitorCore,
    started: Instant,
    /// `use_sim_time`: the latest /clock [ns] (`Some(None)` before the first one);
    /// `None`: wall clock.
    sim_clock_ns: Option<Option<i64>>,
}

impl State {
    /// The monitor's time [s]: /clock time with `use_sim_time`, else seconds since start.
    fn now_s(&self) -> f64 {
        match self.sim_clock_ns {
            Some(ns) => ns.unwrap_or(0) as f64 * 1e-9,
            None => self.started.elapsed().as_secs_f64(),
        }
    }

    /// The stamp of /diagnostics: /clock time with `use_sim_time` (0 before the first
    /// /clock, as in rclcpp), else the system time.
    fn stamp(&self, node: &Node) -> Time {
        match self.sim_clock_ns {
            Some(ns) => Time::from_nanos(ns.unwrap_or(0)),
            None => node.time_now().into(),
        }
    }

    /// Picks up parameter sets.
    fn refresh(&mut self) {
        if let Ok(s) = self.settings.lock() {
            self.core.apply_settings(&s);
        }
    }
}

/// Runs the monitor node until the process is stopped. `args` are the parsed ROS
/// arguments; `domain_id` from ROS_DOMAIN_ID. With `json`, every published
/// FaultSeverity is also printed to stdout as one JSON line
/// ([`reports::fault_severity_json`]), each DiagnosticSpectrum as a summary line
/// ([`reports::diagnostic_spectrum_summary_json`]).
pub fn run(ros: &RosArgs, domain_id: u16, json: bool) -> anyhow::Result<()> {
    let declared = declared();
    let setup = NodeSetup::resolve("bearing_monitor", ros, domain_id, &declared, &validate)?;
    setup.warn_ignored_overrides();
    let start: MonitorSettings = setup.start_settings();
    let core = MonitorCore::new(start.clone(), ExpectationCache::start())
        .map_err(|e| anyhow::anyhow!("parameter {e}"))?;
    let settings = Arc::new(Mutex::new(start.clone()));
    let (_context, mut node) = setup.create_node(Box::new(validate), apply_to_shared(&settings))?;
    // Inputs: keep last `input_queue_depth` (>= the channels sharing the topic, see
    // qos::best_effort); what arrives while the monitor is busy beyond that is shed by
    // DDS and seen as a gap.
    let input_qos = if start.reliable {
        qos::reliable(start.input_queue_depth)
    } else {
        qos::best_effort(start.input_queue_depth)
    };
    // every channel's hop can fall due at once: keep them all until sent
    let out_qos = qos::reliable(qos::DEFAULT_DEPTH.max(2 * start.max_channels));

    let severity_pub =
        publisher::<FaultSeverity>(&mut node, &setup, ros, "fault_severity", &out_qos)?;
    let spectrum_pub =
        publisher::<DiagnosticSpectrum>(&mut node, &setup, ros, "spectrum", &out_qos)?;
    let diagnostics_pub = publisher::<DiagnosticArray>(
        &mut node,
        &setup,
        ros,
        DIAGNOSTICS_TOPIC,
        &qos::diagnostics(),
    )?;

    // use_sim_time: our own rosgraph_msgs/Clock subscription (ros2-client's /clock reader
    // uses builtin_interfaces/Time, which a ROS /clock publisher never matches)
    let sim_time = setup.parameters.get("use_sim_time") == Some(&ParameterValue::Boolean(true));
    let clock_sub = if sim_time {
        Some(subscription::<Clock>(
            &mut node,
            &setup,
            ros,
            "/clock",
            &qos::clock(),
        )?)
    } else {
        None
    };
    let state = Rc::new(RefCell::new(State {
        settings,
        core,
        started: Instant::now(),
        sim_clock_ns: sim_time.then_some(None),
    }));
    let (mut imu_sub, mut vib_sub, mut f64_sub, mut speed_sub) = (None, None, None, None);
    if start.vibration_input == "imu" {
        imu_sub = Some(subscription::<Imu>(
            &mut node, &setup, ros, "imu", &input_qos,
        )?);
    } else {
        vib_sub = Some(subscription::<VibrationBatch>(
            &mut node,
            &setup,
            ros,
            "vibration",
            &input_qos,
        )?);
    }
    if start.speed_input == "float64" {
        f64_sub = Some(subscription::<Float64>(
            &mut node,
            &setup,
            ros,
            "shaft_speed",
            &input_qos,
        )?);
    } else {
        speed_sub = Some(subscription::<ShaftSpeed>(
            &mut node,
            &setup,
            ros,
            "shaft_speed",
            &input_qos,
        )?);
    }
    let executor = smol::LocalExecutor::new();
    executor.spawn(node.spinner()?.spin()).detach();

    let publish_hop = {
        let severity_pub = Rc::new(severity_pub);
        let spectrum_pub = Rc::new(spectrum_pub);
        move |out: Option<analysis::HopOutput>| {
            if let Some(out) = out {
                if json {
                    println!("{}", reports::fault_severity_json(&out.severity));
                    for s in &out.spectra {
                        println!("{}", reports::diagnostic_spectrum_summary_json(s));
                    }
                }
                if let Err(e) = severity_pub.publish(out.severity) {
                    eprintln!("warning: FaultSeverity not sent: {e:?}");
                }
                for s in out.spectra {
                    if let Err(e) = spectrum_pub.publish(s) {
                        eprintln!("warning: DiagnosticSpectrum not sent: {e:?}");
                    }
                }
            }
        }
    };

    // vibration input
    if let Some(sub) = &imu_sub {
        let (state, publish_hop) = (Rc::clone(&state), publish_hop.clone());
        on_each(&executor, sub, "Imu", move |m| {
            let arrived = Instant::now();
            let mut s = state.borrow_mut();
            s.refresh();
            let now = s.now_s();
            let out = s.core.on_imu(&m, now, Some(arrived));
            drop(s);
            publish_hop(out);
        });
    }
    if let Some(sub) = &vib_sub {
        let (state, publish_hop) = (Rc::clone(&state), publish_hop.clone());
        on_each(&executor, sub, "VibrationBatch", move |m| {
            let arrived = Instant::now();
            let mut s = state.borrow_mut();
            s.refresh();
            let now = s.now_s();
            let out = s.core.on_vibration(&m, now, Some(arrived));
            drop(s);
            publish_hop(out);
        });
    }
    if let Some(sub) = &clock_sub {
        let state = Rc::clone(&state);
        on_each(&executor, sub, "Clock", move |m| {
            state.borrow_mut().sim_clock_ns = Some(Some(m.clock.to_nanos()));
        });
    }
    // speed input
    if let Some(sub) = &f64_sub {
        let state = Rc::clone(&state);
        on_each(&executor, sub, "Float64 speed", move |m| {
            let mut s = state.borrow_mut();
            s.refresh();
            let now = s.now_s();
            s.core.on_speed_f64(&m, now);
        });
    }
    if let Some(sub) = &speed_sub {
        let state = Rc::clone(&state);
        on_each(&executor, sub, "ShaftSpeed", move |m| {
            let mut s = state.borrow_mut();
            let now = s.now_s();
            s.core.on_shaft_speed(&m, now);
        });
    }

    if json {
        // stdout holds only JSON lines
        eprintln!("{}", ready_line(&node, ""));
    } else {
        announce_ready(&node, "");
    }
    let node_name = setup.name.clone();
    let diagnostics_loop = async {
        loop {
            let array = {
                let mut s = state.borrow_mut();
                s.refresh();
                let now = s.now_s();
                let stamp = s.stamp(&node);
                s.core.diagnostics(&node_name, stamp, now)
            };
            if let Err(e) = diagnostics_pub.publish(array) {
                eprintln!("warning: DiagnosticArray not sent: {e:?}");
            }
            let rate = state.borrow().core.settings().diagnostics_rate_hz;
            smol::Timer::after(Duration::from_secs_f64(1.0 / rate.max(1e-3))).await;
        }
    };
    smol::block_on(executor.run(diagnostics_loop))
}

/// Runs `handle` on the executor for every message of `sub`; a message that does not
/// decode is reported on stderr (naming `what`) and skipped.
fn on_each<'a, M: serde::de::DeserializeOwned + 'static>(
    executor: &smol::LocalExecutor<'a>,
    sub: &'a Subscription<M>,
    what: &'static str,
    mut handle: impl FnMut(M) + 'a,
) {
    executor
        .spawn(sub.async_stream().for_each(move |r| {
            match r {
                Ok((m, _)) => handle(m),
                Err(e) => eprintln!("warning: bad {what}: {e:?}"),
            }
            futures::future::ready(())
        }))
        .detach();
}
