//! The `bearing_monitor` node: subscribes to `vibration` (VibrationBatch, or
//! sensor_msgs/Imu on `imu`) and `shaft_speed` (ShaftSpeed, or std_msgs/Float64 with a
//! unit), keeps a rolling window per channel, diagnoses each hop and publishes
//! `fault_severity`, `spectrum` and `/diagnostics`. All names are relative, so `__ns`
//! and remapping work. Parameters: see [`params`] and params/monitor.yaml.

pub mod analysis;
pub mod expectations;
pub mod params;

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::rc::Rc;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use anyhow::Context as _;
use futures::StreamExt as _;
use ros2_client::{Node, ParameterValue};

use crate::bearing::Bearing;
use crate::monitor::{vibration_scale, Freshness};
use crate::ros::args::RosArgs;
use crate::ros::diagnostics::DIAGNOSTICS_TOPIC;
use crate::ros::messages::diagnostic_msgs::DiagnosticArray;
use crate::ros::messages::sensor_msgs::Imu;
use crate::ros::messages::std_msgs::{Float64, Header};
use crate::ros::messages::{
    DiagnosticSpectrum, FaultSeverity, RosMessage, ShaftSpeed, VibrationBatch,
};
use crate::ros::node::NodeSetup;
use crate::ros::qos;
use crate::ros::reports;

use analysis::Channel;
use expectations::ExpectationCache;
use params::{declared, resolve_bearing, validate, MonitorSettings};

struct State {
    settings: Arc<Mutex<MonitorSettings>>,
    applied: MonitorSettings,
    channels: BTreeMap<String, Channel>,
    rpm: Option<f64>,
    speed: Freshness,
    vibration: Freshness,
    started: Instant,
    cache: ExpectationCache,
    bearing: Bearing,
    imu: crate::monitor::ImuBatcher,
}

impl State {
    fn now_s(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    /// Picks up parameter sets: a new window/hop restarts the windows.
    fn refresh(&mut self) {
        let current = match self.settings.lock() {
            Ok(s) => s.clone(),
            Err(_) => return,
        };
        if current == self.applied {
            return;
        }
        if current.window_s != self.applied.window_s || current.hop_s != self.applied.hop_s {
            for c in self.channels.values_mut() {
                *c = Channel::new(&c.frame_id, &current);
            }
        }
        if current.bearing != self.applied.bearing
            || current.bearing_geometry != self.applied.bearing_geometry
        {
            match resolve_bearing(&current.bearing, &current.bearing_geometry) {
                Ok(b) => self.bearing = b,
                Err(e) => eprintln!("warning: bearing not changed: {e}"),
            }
        }
        self.applied = current;
    }

    fn on_batch(
        &mut self,
        frame: &str,
        stamp_s: f64,
        rate: f64,
        samples: &[f64],
    ) -> Option<analysis::HopOutput> {
        let arrived = Instant::now();
        self.refresh();
        let now = self.now_s();
        self.vibration.arrived(now);
        let settings = self.applied.clone();
        let channel = self
            .channels
            .entry(frame.to_string())
            .or_insert_with(|| Channel::new(frame, &settings));
        channel.push(
            arrived,
            stamp_s,
            rate,
            samples,
            self.rpm,
            &self.bearing,
            &settings,
            &self.cache,
        )
    }

    fn diagnostics(&mut self, node_name: &str, stamp: ros2_client::ROSTime) -> DiagnosticArray {
        self.refresh();
        let now = self.now_s();
        let timeout = self.applied.stale_timeout_s;
        let stale = match (
            self.vibration.is_stale(now, timeout),
            self.speed.is_stale(now, timeout),
        ) {
            (true, true) => Some("no vibration and no shaft speed"),
            (true, false) => Some("no vibration"),
            (false, true) => Some("no shaft speed"),
            (false, false) => None,
        };
        let name = format!("{node_name}: {}", self.bearing.id);
        let mut status: Vec<_> = self
            .channels
            .values()
            .map(|c| c.status(&name, stale))
            .collect();
        if status.is_empty() {
            status.push(Channel::new("", &self.applied).status(&name, stale));
        }
        DiagnosticArray::new(Header::new(stamp, ""), status)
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
    for name in &setup.ignored_overrides {
        eprintln!("warning: parameter override `{name}` ignored: not declared by bearing_monitor");
    }
    let mut start = MonitorSettings::default();
    for (name, value) in &setup.parameters {
        start.apply(name, value);
    }
    let bearing = resolve_bearing(&start.bearing, &start.bearing_geometry)
        .map_err(|e| anyhow::anyhow!("parameter {e}"))?;
    let settings = Arc::new(Mutex::new(start.clone()));
    let on_set = {
        let settings = Arc::clone(&settings);
        Box::new(move |name: &str, value: &ParameterValue| {
            if let Ok(mut s) = settings.lock() {
                s.apply(name, value);
            }
            Ok(())
        })
    };
    let (_context, mut node) = setup.create_node(Box::new(validate), on_set)?;
    let input_qos = if start.reliable {
        qos::reliable(qos::DEFAULT_DEPTH)
    } else {
        qos::sensor_data()
    };
    let out_qos = qos::reliable(qos::DEFAULT_DEPTH);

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

    let state = Rc::new(RefCell::new(State {
        settings,
        applied: start.clone(),
        channels: BTreeMap::new(),
        rpm: None,
        speed: Freshness::default(),
        vibration: Freshness::default(),
        started: Instant::now(),
        cache: ExpectationCache::start(),
        bearing,
        imu: Default::default(),
    }));
    let speed_name = setup.topic_name(ros, "shaft_speed")?;
    let (mut imu_sub, mut vib_sub, mut f64_sub, mut speed_sub) = (None, None, None, None);
    if start.vibration_input == "imu" {
        let topic =
            node.create_topic(&setup.topic_name(ros, "imu")?, Imu::type_name(), &input_qos)?;
        imu_sub = Some(node.create_subscription::<Imu>(&topic, None)?);
    } else {
        let topic = node.create_topic(
            &setup.topic_name(ros, "vibration")?,
            VibrationBatch::type_name(),
            &input_qos,
        )?;
        vib_sub = Some(node.create_subscription::<VibrationBatch>(&topic, None)?);
    }
    if start.speed_input == "float64" {
        let topic = node.create_topic(&speed_name, Float64::type_name(), &input_qos)?;
        f64_sub = Some(node.create_subscription::<Float64>(&topic, None)?);
    } else {
        let topic = node.create_topic(&speed_name, ShaftSpeed::type_name(), &input_qos)?;
        speed_sub = Some(node.create_subscription::<ShaftSpeed>(&topic, None)?);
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
        let state = Rc::clone(&state);
        let publish_hop = publish_hop.clone();
        executor
            .spawn(sub.async_stream().for_each(move |r| {
                if let Ok((m, _)) = r {
                    let mut s = state.borrow_mut();
                    let a = &m.linear_acceleration;
                    let value = s.applied.imu_axis.pick((a.x, a.y, a.z));
                    let n = s.applied.imu_batch_size;
                    if let Some(b) = s.imu.push(m.header.stamp.to_seconds(), value, n) {
                        let out = s.on_batch(&m.header.frame_id, b.stamp_s, b.rate_hz, &b.samples);
                        drop(s);
                        publish_hop(out);
                    }
                }
                futures::future::ready(())
            }))
            .detach();
    }
    if let Some(sub) = &vib_sub {
        let state = Rc::clone(&state);
        let publish_hop = publish_hop.clone();
        executor
            .spawn(sub.async_stream().for_each(move |r| {
                match r {
                    Ok((m, _)) => match vibration_scale(&m.unit) {
                        Ok(k) => {
                            let samples: Vec<f64> =
                                m.samples.iter().map(|&x| f64::from(x) * k).collect();
                            if samples.iter().all(|x| x.is_finite()) {
                                let out = state.borrow_mut().on_batch(
                                    &m.header.frame_id,
                                    m.header.stamp.to_seconds(),
                                    m.sample_rate,
                                    &samples,
                                );
                                publish_hop(out);
                            }
                        }
                        Err(e) => eprintln!("warning: batch dropped: {e}"),
                    },
                    Err(e) => eprintln!("warning: bad VibrationBatch: {e:?}"),
                }
                futures::future::ready(())
            }))
            .detach();
    }

    // speed input
    if let Some(sub) = &f64_sub {
        let state = Rc::clone(&state);
        executor
            .spawn(sub.async_stream().for_each(move |r| {
                if let Ok((m, _)) = r {
                    let mut s = state.borrow_mut();
                    s.refresh();
                    match s.applied.speed_unit.to_rpm(m.data) {
                        Ok(rpm) => {
                            s.rpm = Some(rpm);
                            let now = s.now_s();
                            s.speed.arrived(now);
                        }
                        Err(e) => eprintln!("warning: speed dropped: {e}"),
                    }
                }
                futures::future::ready(())
            }))
            .detach();
    }
    if let Some(sub) = &speed_sub {
        let state = Rc::clone(&state);
        executor
            .spawn(sub.async_stream().for_each(move |r| {
                if let Ok((m, _)) = r {
                    if m.rpm.is_finite() && m.rpm >= 0.0 {
                        let mut s = state.borrow_mut();
                        s.rpm = Some(m.rpm);
                        let now = s.now_s();
                        s.speed.arrived(now);
                    }
                }
                futures::future::ready(())
            }))
            .detach();
    }

    println!(
        "ready node={} domain={}",
        node.fully_qualified_name(),
        node.domain_id()
    );
    let node_name = setup.name.clone();
    let diagnostics_loop = async {
        loop {
            let array = state.borrow_mut().diagnostics(&node_name, node.time_now());
            if let Err(e) = diagnostics_pub.publish(array) {
                eprintln!("warning: DiagnosticArray not sent: {e:?}");
            }
            let rate = state.borrow().applied.diagnostics_rate_hz;
            smol::Timer::after(Duration::from_secs_f64(1.0 / rate.max(1e-3))).await;
        }
    };
    smol::block_on(executor.run(diagnostics_loop))
}

fn publisher<M: RosMessage + serde::Serialize>(
    node: &mut Node,
    setup: &NodeSetup,
    ros: &RosArgs,
    name: &str,
    qos: &ros2_client::QosProfile,
) -> anyhow::Result<ros2_client::Publisher<M>> {
    let topic = node
        .create_topic(&setup.topic_name(ros, name)?, M::type_name(), qos)
        .with_context(|| format!("topic {name}"))?;
    Ok(node.create_publisher::<M>(&topic, None)?)
}
