//! The `bearing_monitor` node: subscribes to `vibration` (VibrationBatch, or
//! sensor_msgs/Imu on `imu`) and the speed of `speed_input` ([`speed_sources`]:
//! `shaft_speed` as ShaftSpeed or std_msgs/Float64, `joint_states`, `tacho`, or none
//! with `estimate`), keeps a rolling window per channel, diagnoses each hop and publishes
//! `fault_severity`, `spectrum`, `speed_estimate` (with `nominal_rpm`) and `/diagnostics`. All names are relative, so `__ns`
//! and remapping work. Parameters: see [`params`] and params/monitor.yaml; with
//! `use_sim_time:=true` the monitor's time (staleness, /diagnostics stamps) is the latest
//! `/clock` (rosgraph_msgs/Clock, e.g. from `bearing_play`). The logic is the library's
//! [`crate::monitor::MonitorCore`], on messages through [`message_monitor`].
//!
//! Runtime: tokio (multi-thread) runs the spinner, one task per subscription (decode,
//! hand to the [`pool`]) and the /diagnostics loop; the hops are analysed on
//! `analysis_threads` worker threads ([`pool::AnalysisPool`], bounded queues). The node
//! is built in two steps, [`configure`] (publishers, workers) and [`activate`]
//! (subscriptions, /diagnostics loop), which the managed variant (`lifecycle: true`,
//! [`managed`]) drives from the lifecycle_msgs services.

pub mod clock;
pub mod hop_messages;
pub mod managed;
pub mod message_monitor;
pub mod params;
pub mod pool;
pub mod speed_sources;
pub mod trend_writer;

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use futures::StreamExt as _;
use ros2_client::{Node, ParameterValue, Publisher, Subscription};

use crate::ros::args::RosArgs;
use crate::ros::diagnostics::DIAGNOSTICS_TOPIC;
use crate::ros::endpoints::{announce_ready, publisher, ready_line, subscription};
use crate::ros::messages::diagnostic_msgs::DiagnosticArray;
use crate::ros::messages::rosgraph_msgs::Clock;
use crate::ros::messages::sensor_msgs::{Imu, JointState};
use crate::ros::messages::std_msgs::Float64;
use crate::ros::messages::{
    ConditionTrend, DiagnosticSpectrum, FaultSeverity, ShaftSpeed, TachometerPulses, VibrationBatch,
};
use crate::ros::node::{apply_to_shared, NodeSetup};
use crate::ros::qos;
use crate::ros::reports;
use crate::ros::runtime::{cores, runtime, sleep, spawn_spinner};

use crate::monitor::{ExpectationCache, MonitorCore, MonitorSettings, SpeedInput};

use self::clock::MonitorClock;
use message_monitor::HopOutput;
use params::{declared, validate};
use pool::{AnalysisPool, Input, Workers};
use trend_writer::TrendPersistence;

/// Messages a worker's queue holds per shard before the subscription waits (DDS then
/// sheds from its keep-last history): one round of batches of the shard's channels.
const SHARD_QUEUE_DEPTH: usize = 32;

/// The analysis threads `analysis_threads` asks for (0: one per core).
pub fn analysis_threads(s: &MonitorSettings) -> usize {
    match s.analysis_threads {
        0 => cores(),
        n => n,
    }
}

/// The publishers of hop outputs, shared by the analysis workers.
struct HopPublishers {
    severity: Publisher<FaultSeverity>,
    spectrum: Publisher<DiagnosticSpectrum>,
    speed_estimate: Publisher<ShaftSpeed>,
    trend: Publisher<ConditionTrend>,
    /// Where the trend points are stored (`trend_db`).
    store: Arc<TrendPersistence>,
    /// The node's namespace (the store's channel keys).
    namespace: String,
    json: bool,
    /// Off while the node is not active (hops still queued then are not published).
    active: AtomicBool,
}

impl HopPublishers {
    fn publish(&self, out: HopOutput) {
        if !self.active.load(Ordering::Relaxed) {
            return;
        }
        if self.json {
            println!("{}", reports::fault_severity_json(&out.severity));
            for s in &out.spectra {
                println!("{}", reports::diagnostic_spectrum_summary_json(s));
            }
        }
        if let Some(m) = out.speed_estimate {
            if let Err(e) = self.speed_estimate.publish(m) {
                eprintln!("warning: speed estimate not sent: {e:?}");
            }
        }
        // the trend message names the hop's channel and bearing
        let trend = out.trend.map(|u| {
            let frame = out.severity.header.frame_id.clone();
            let m = ConditionTrend::from_update(&u, &frame, &out.severity.bearing_id);
            (frame, u, m)
        });
        if let Err(e) = self.severity.publish(out.severity) {
            eprintln!("warning: FaultSeverity not sent: {e:?}");
        }
        for s in out.spectra {
            if let Err(e) = self.spectrum.publish(s) {
                eprintln!("warning: DiagnosticSpectrum not sent: {e:?}");
            }
        }
        if let Some((frame, u, m)) = trend {
            if self.json {
                println!("{}", reports::condition_trend_json(&m));
            }
            // off the hop path: handed to the store's writer thread, never waited for
            self.store.submit(&self.namespace, &frame, u);
            if let Err(e) = self.trend.publish(m) {
                eprintln!("warning: ConditionTrend not sent: {e:?}");
            }
        }
    }
}

/// What the node was started with: its resolved name, arguments, parameters and clock.
pub struct Wiring {
    /// Name, namespace, start parameters.
    pub setup: NodeSetup,
    /// The ROS arguments (remaps).
    pub ros: RosArgs,
    /// The parameter values the services set.
    pub settings: Arc<Mutex<MonitorSettings>>,
    /// use_sim_time.
    pub sim_time: bool,
    /// The monitor's clock.
    pub clock: Arc<MonitorClock>,
    /// `--json`.
    pub json: bool,
    /// The runtime's handle (tasks are spawned on it).
    pub rt: tokio::runtime::Handle,
}

/// A configured monitor: its publishers and its analysis workers (no subscriptions).
pub struct Configured {
    pool: Arc<AnalysisPool>,
    hops: Arc<HopPublishers>,
    diagnostics: Arc<Publisher<DiagnosticArray>>,
    /// The trend store (its state goes into every channel's /diagnostics status).
    store: Arc<TrendPersistence>,
    /// The settings it was configured with.
    start: MonitorSettings,
}

/// An active monitor: the subscription tasks and the /diagnostics loop. Dropping it
/// stops them and deletes the subscriptions.
pub struct Active {
    tasks: Vec<tokio::task::JoinHandle<()>>,
    hops: Arc<HopPublishers>,
}

impl Drop for Active {
    fn drop(&mut self) {
        self.hops.active.store(false, Ordering::Relaxed);
        for t in &self.tasks {
            t.abort();
        }
    }
}

/// Creates the publishers and starts the analysis workers with the current parameters.
pub fn configure(node: &mut Node, w: &Wiring) -> anyhow::Result<Configured> {
    let start = w
        .settings
        .lock()
        .map(|s| s.clone())
        .map_err(|_| anyhow::anyhow!("settings lock poisoned"))?;
    // every channel's hop can fall due at once: keep them all until sent
    let out_qos = qos::reliable(qos::DEFAULT_DEPTH.max(2 * start.max_channels));
    let (setup, ros) = (&w.setup, &w.ros);
    // the stored trends are read here, before any hop (blocking file I/O at configure)
    let (store, resume) = TrendPersistence::open(&start.trend_db, &setup.namespace);
    let store = Arc::new(store);
    let hops = Arc::new(HopPublishers {
        severity: publisher(node, setup, ros, "fault_severity", &out_qos)?,
        spectrum: publisher(node, setup, ros, "spectrum", &out_qos)?,
        speed_estimate: publisher(node, setup, ros, "speed_estimate", &out_qos)?,
        trend: publisher(node, setup, ros, "condition_trend", &out_qos)?,
        store: Arc::clone(&store),
        namespace: setup.namespace.clone(),
        json: w.json,
        active: AtomicBool::new(false),
    });
    let sink = Arc::clone(&hops);
    let diagnostics = publisher(node, setup, ros, DIAGNOSTICS_TOPIC, &qos::diagnostics())?;
    let workers = Workers {
        threads: analysis_threads(&start),
        queue_depth: SHARD_QUEUE_DEPTH,
        clock: Arc::clone(&w.clock),
        sink: Arc::new(move |out| sink.publish(out)),
    };
    let pool = AnalysisPool::start_resuming(
        &start,
        Arc::clone(&w.settings),
        &ExpectationCache::start(),
        workers,
        &resume,
    )
    .map_err(|e| anyhow::anyhow!("parameter {e}"))?;
    Ok(Configured {
        pool: Arc::new(pool),
        hops,
        diagnostics: Arc::new(diagnostics),
        store,
        start,
    })
}

/// Subscribes to the inputs (and /clock with use_sim_time) and starts the /diagnostics
/// loop.
pub fn activate(node: &mut Node, w: &Wiring, c: &Configured) -> anyhow::Result<Active> {
    let (setup, ros, start) = (&w.setup, &w.ros, &c.start);
    // Inputs: keep last `input_queue_depth` (>= the channels sharing the topic, see
    // qos::best_effort); what arrives while the monitor is busy beyond that is shed by
    // DDS and seen as a gap.
    let input_qos = if start.reliable {
        qos::reliable(start.input_queue_depth)
    } else {
        qos::best_effort(start.input_queue_depth)
    };
    let mut tasks = Vec::new();
    let pool = &c.pool;
    if start.vibration_input == "imu" {
        let sub = subscription::<Imu>(node, setup, ros, "imu", &input_qos)?;
        tasks.push(spawn_each(&w.rt, sub, "Imu", pool, |m| {
            Input::Imu(Box::new(m), Instant::now())
        }));
    } else {
        let sub = subscription::<VibrationBatch>(node, setup, ros, "vibration", &input_qos)?;
        tasks.push(spawn_each(&w.rt, sub, "VibrationBatch", pool, |m| {
            Input::Vibration(m, Instant::now())
        }));
    }
    let speed_input = SpeedInput::of(&start.speed_input);
    if let Some(topic) = speed_sources::topic(speed_input) {
        let q = &input_qos;
        let (rt, p) = (&w.rt, pool);
        tasks.push(match speed_input {
            SpeedInput::Float64 => {
                let sub = subscription::<Float64>(node, setup, ros, topic, q)?;
                spawn_each(rt, sub, "Float64 speed", p, Input::SpeedF64)
            }
            SpeedInput::JointState => {
                let sub = subscription::<JointState>(node, setup, ros, topic, q)?;
                spawn_each(rt, sub, "JointState", p, Input::Joint)
            }
            SpeedInput::Tacho => {
                let sub = subscription::<TachometerPulses>(node, setup, ros, topic, q)?;
                spawn_each(rt, sub, "TachometerPulses", p, Input::Tacho)
            }
            SpeedInput::ShaftSpeed | SpeedInput::Estimate => {
                let sub = subscription::<ShaftSpeed>(node, setup, ros, topic, q)?;
                spawn_each(rt, sub, "ShaftSpeed", p, Input::Speed)
            }
        });
    }
    // use_sim_time: our own rosgraph_msgs/Clock subscription (ros2-client's /clock reader
    // uses builtin_interfaces/Time, which a ROS /clock publisher never matches)
    if w.sim_time {
        let sub = subscription::<Clock>(node, setup, ros, "/clock", &qos::clock())?;
        let clock = Arc::clone(&w.clock);
        tasks.push(w.rt.spawn(async move {
            let mut stream = std::pin::pin!(sub.async_stream());
            while let Some(r) = stream.next().await {
                if let Ok((m, _)) = r {
                    clock.set_sim_ns(m.clock.to_nanos());
                }
            }
        }));
    }
    let (pool, publisher) = (Arc::clone(&c.pool), Arc::clone(&c.diagnostics));
    let (clock, settings) = (Arc::clone(&w.clock), Arc::clone(&w.settings));
    let (name, namespace) = (setup.name.clone(), setup.namespace.clone());
    let store = Arc::clone(&c.store);
    tasks.push(w.rt.spawn(async move {
        loop {
            let mut array = pool.diagnostics(&name, &namespace, clock.stamp(), clock.now_s());
            array.status = array
                .status
                .into_iter()
                .map(|s| store.annotate(s))
                .collect();
            if let Err(e) = publisher.publish(array) {
                eprintln!("warning: DiagnosticArray not sent: {e:?}");
            }
            let rate = settings.lock().map_or(1.0, |s| s.diagnostics_rate_hz);
            sleep(Duration::from_secs_f64(1.0 / rate.max(1e-3))).await;
        }
    }));
    c.hops.active.store(true, Ordering::Relaxed);
    Ok(Active {
        tasks,
        hops: Arc::clone(&c.hops),
    })
}

/// Runs the monitor node until the process is stopped. `args` are the parsed ROS
/// arguments; `domain_id` from ROS_DOMAIN_ID. With `json`, every published
/// FaultSeverity is also printed to stdout as one JSON line
/// ([`reports::fault_severity_json`]), each DiagnosticSpectrum as a summary line
/// ([`reports::diagnostic_spectrum_summary_json`]). With the parameter `lifecycle: true`
/// the node starts unconfigured and follows the lifecycle services ([`managed`]).
pub fn run(ros: &RosArgs, domain_id: u16, json: bool) -> anyhow::Result<()> {
    let declared = declared();
    let setup = NodeSetup::resolve("bearing_monitor", ros, domain_id, &declared, &validate)?;
    setup.warn_ignored_overrides();
    let start: MonitorSettings = setup.start_settings();
    // refuse a bad start-up bearing before any participant exists
    MonitorCore::new(start.clone(), ExpectationCache::blocking())
        .map_err(|e| anyhow::anyhow!("parameter {e}"))?;
    let settings = Arc::new(Mutex::new(start.clone()));
    let (_context, mut node) = setup.create_node(Box::new(validate), apply_to_shared(&settings))?;
    let rt = runtime(cores().min(2))?;
    spawn_spinner(&rt, &mut node)?;
    let sim_time = setup.parameters.get("use_sim_time") == Some(&ParameterValue::Boolean(true));
    let wiring = Wiring {
        setup,
        ros: ros.clone(),
        settings,
        sim_time,
        clock: Arc::new(MonitorClock::new(sim_time)),
        json,
        rt: rt.handle().clone(),
    };
    if start.lifecycle {
        return rt.block_on(managed::serve(&mut node, &wiring));
    }
    let configured = configure(&mut node, &wiring)?;
    let _active = activate(&mut node, &wiring, &configured)?;
    let extra = format!("analysis_threads={}", configured.pool.threads());
    if json {
        // stdout holds only JSON lines
        eprintln!("{}", ready_line(&node, &extra));
    } else {
        announce_ready(&node, &extra);
    }
    rt.block_on(std::future::pending::<()>());
    Ok(())
}

/// Spawns a task that hands every message of `sub`, as `input(m)`, to the pool (waiting
/// while the worker's queue is full); a message that does not decode is reported on
/// stderr (naming `what`) and skipped. The subscription lives as long as the task.
fn spawn_each<M>(
    rt: &tokio::runtime::Handle,
    sub: Subscription<M>,
    what: &'static str,
    pool: &Arc<AnalysisPool>,
    input: impl Fn(M) -> Input + Send + 'static,
) -> tokio::task::JoinHandle<()>
where
    M: serde::de::DeserializeOwned + Send + Sync + 'static,
{
    let pool = Arc::clone(pool);
    rt.spawn(async move {
        let mut stream = std::pin::pin!(sub.async_stream());
        while let Some(r) = stream.next().await {
            match r {
                Ok((m, _)) => pool.dispatch(input(m)).await,
                Err(e) => eprintln!("warning: bad {what}: {e:?}"),
            }
        }
    })
}
