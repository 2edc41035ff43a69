//! The monitor's analysis spread over the cores: `threads` dedicated worker threads, each
//! owning one [`MessageMonitor`] (a shard) that holds the channels routed to it. A channel
//! (frame_id) is bound to one shard at first sight, the shard with the most room, so its
//! hops run in order on one thread; shaft speeds go to every shard. Each shard has a
//! bounded input queue (`queue_depth` messages): when it is full, [`AnalysisPool::dispatch`]
//! waits, the subscription stops being read, and DDS sheds the oldest samples of its
//! keep-last history (seen as gaps): no queue anywhere grows without bound.
//!
//! `max_channels` is split between the shards (worker k holds at most its share; a new
//! channel beyond all shares is refused by worker 0's core, naming worker 0's share).

use std::collections::{BTreeMap, HashMap};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use tokio::sync::mpsc;

use crate::ros::messages::builtin_interfaces::Time;
use crate::ros::messages::diagnostic_msgs::DiagnosticArray;
use crate::ros::messages::sensor_msgs::{Imu, JointState};
use crate::ros::messages::std_msgs::{Float64, Header};
use crate::ros::messages::{ShaftSpeed, TachometerPulses, VibrationBatch};

use super::clock::MonitorClock;
use super::message_monitor::{HopOutput, MessageMonitor};
use crate::monitor::{ExpectationCache, LongDiagnoser, MonitorSettings, TrendResume};

/// One input message with its wall-clock arrival (the start of the hop latency).
pub enum Input {
    /// A vibration batch.
    Vibration(VibrationBatch, Instant),
    /// One IMU sample (boxed: an Imu is three times a batch's header).
    Imu(Box<Imu>, Instant),
    /// A ShaftSpeed.
    Speed(ShaftSpeed),
    /// A Float64 speed in `speed_unit`.
    SpeedF64(Float64),
    /// A JointState (velocity of `speed_joint`).
    Joint(JointState),
    /// Tachometer pulses.
    Tacho(TachometerPulses),
}

impl Input {
    fn is_speed(&self) -> bool {
        !matches!(self, Input::Vibration(..) | Input::Imu(..))
    }

    /// A copy of a speed input, for the other shards.
    fn speed_copy(&self) -> Option<Input> {
        match self {
            Input::Speed(m) => Some(Input::Speed(m.clone())),
            Input::SpeedF64(m) => Some(Input::SpeedF64(m.clone())),
            Input::Joint(m) => Some(Input::Joint(m.clone())),
            Input::Tacho(m) => Some(Input::Tacho(m.clone())),
            Input::Vibration(..) | Input::Imu(..) => None,
        }
    }
}

/// Where hop outputs go (called on the worker thread that analysed the hop).
pub type HopSink = Arc<dyn Fn(HopOutput) + Send + Sync>;

/// The worker threads of a pool: how many, their queue depth, their clock, their sink.
pub struct Workers {
    pub threads: usize,
    pub queue_depth: usize,
    pub clock: Arc<MonitorClock>,
    pub sink: HopSink,
}

struct Shard {
    core: Arc<Mutex<MessageMonitor>>,
    queue: mpsc::Sender<Input>,
    /// Most channels this shard holds.
    share: usize,
}

/// The worker shards and the channel routing table.
pub struct AnalysisPool {
    shards: Vec<Shard>,
    /// frame_id -> shard index, at most `max_channels` entries.
    routes: Mutex<HashMap<String, usize>>,
}

/// The settings one shard's core runs with: the node's, with its share of `max_channels`.
fn shard_settings(s: &MonitorSettings, share: usize) -> MonitorSettings {
    MonitorSettings {
        max_channels: share,
        ..s.clone()
    }
}

impl AnalysisPool {
    /// Starts `threads` workers (at most `max_channels`, at least 1) with the start
    /// settings `start`; each applies the shared `settings` before every message, reads
    /// the time from `clock` and hands each hop's output to `sink`.
    pub fn start(
        start: &MonitorSettings,
        settings: Arc<Mutex<MonitorSettings>>,
        cache: &ExpectationCache,
        threads: usize,
        queue_depth: usize,
        clock: Arc<MonitorClock>,
        sink: HopSink,
    ) -> Result<AnalysisPool, String> {
        let resume = BTreeMap::new();
        let workers = Workers {
            threads,
            queue_depth,
            clock,
            sink,
        };
        AnalysisPool::start_resuming(start, settings, cache, workers, &resume)
    }

    /// [`start`](Self::start) with stored trends to resume (by frame_id; each shard's
    /// core resumes those of the channels it is given).
    pub fn start_resuming(
        start: &MonitorSettings,
        settings: Arc<Mutex<MonitorSettings>>,
        cache: &ExpectationCache,
        workers: Workers,
        resume: &BTreeMap<String, TrendResume>,
    ) -> Result<AnalysisPool, String> {
        let Workers {
            threads,
            queue_depth,
            clock,
            sink,
        } = workers;
        let n = threads.clamp(1, start.max_channels.max(1));
        let mut shards = Vec::with_capacity(n);
        // one long-block worker for every shard, of low priority (hops first): one 10 s
        // analysis at a time leaves the other core to the hops and holds one analysis's
        // memory, not one per shard (measured, bench-monitor.sh 32 ch, release: a worker
        // per shard gave hop p99 36 ms and a peak RSS of 787 MB)
        let long = LongDiagnoser::background();
        for k in 0..n {
            let share = start.max_channels / n + usize::from(k < start.max_channels % n);
            let core = Arc::new(Mutex::new(
                MessageMonitor::new(shard_settings(start, share), cache.clone())?
                    .with_long_diagnoser(long.clone())
                    .with_trend_resume(resume.clone()),
            ));
            let (queue, rx) = mpsc::channel(queue_depth.max(1));
            let worker = Worker {
                core: Arc::clone(&core),
                settings: Arc::clone(&settings),
                share,
                clock: Arc::clone(&clock),
                sink: Arc::clone(&sink),
            };
            std::thread::Builder::new()
                .name(format!("analysis-{k}"))
                .spawn(move || worker.run(rx))
                .map_err(|e| format!("cannot start analysis thread {k}: {e}"))?;
            shards.push(Shard { core, queue, share });
        }
        Ok(AnalysisPool {
            shards,
            routes: Mutex::new(HashMap::new()),
        })
    }

    /// Number of analysis threads.
    pub fn threads(&self) -> usize {
        self.shards.len()
    }

    /// The shard of channel `frame`: its own, or for a new one the shard with the most
    /// room (worker 0, which refuses it, when all are full).
    fn shard_of(&self, frame: &str) -> usize {
        let Ok(mut routes) = self.routes.lock() else {
            return 0;
        };
        if let Some(&k) = routes.get(frame) {
            return k;
        }
        let mut used = vec![0_usize; self.shards.len()];
        for &k in routes.values() {
            used[k] += 1;
        }
        let room = |k: usize| self.shards[k].share.saturating_sub(used[k]);
        match (0..self.shards.len())
            .filter(|&k| room(k) > 0)
            .max_by_key(|&k| (room(k), std::cmp::Reverse(k)))
        {
            Some(k) => {
                routes.insert(frame.to_string(), k);
                k
            }
            None => 0,
        }
    }

    /// Hands `input` to its shard (speeds to every shard), waiting while the shard's
    /// queue is full. Messages to a stopped worker are dropped.
    pub async fn dispatch(&self, input: Input) {
        let k = match &input {
            Input::Vibration(m, _) => self.shard_of(&m.header.frame_id),
            Input::Imu(m, _) => self.shard_of(&m.header.frame_id),
            speed => {
                debug_assert!(speed.is_speed());
                for s in &self.shards[1..] {
                    if let Some(copy) = speed.speed_copy() {
                        let _ = s.queue.send(copy).await;
                    }
                }
                0
            }
        };
        let _ = self.shards[k].queue.send(input).await;
    }

    /// [`dispatch`](Self::dispatch) from a thread outside any async runtime (benches).
    pub fn dispatch_blocking(&self, input: Input) {
        futures::executor::block_on(self.dispatch(input));
    }

    /// The /diagnostics array at `now_s`: every shard's channel statuses, stamped `stamp`
    /// (one placeholder status while no channel has arrived), each named by
    /// [`status_name`] under the node's `namespace`, with the bearing as key `bearing`.
    pub fn diagnostics(
        &self,
        node_name: &str,
        namespace: &str,
        stamp: Time,
        now_s: f64,
    ) -> DiagnosticArray {
        let used: Vec<bool> = {
            let routes = self
                .routes
                .lock()
                .map(|r| r.values().copied().collect::<Vec<_>>());
            let routes = routes.unwrap_or_default();
            (0..self.shards.len())
                .map(|k| routes.contains(&k))
                .collect()
        };
        let mut status = Vec::new();
        for (k, shard) in self.shards.iter().enumerate() {
            // worker 0 also speaks for the node when no channel has arrived
            let speaks_for_node = k == 0 && !used.contains(&true);
            if !used[k] && !speaks_for_node {
                continue;
            }
            if let Ok(core) = shard.core.lock() {
                let bearing = &core.bearing().id;
                status.extend(
                    core.diagnostics(node_name, stamp.clone(), now_s)
                        .status
                        .into_iter()
                        .map(|mut st| {
                            st.name = status_name(node_name, namespace, &st.hardware_id);
                            st.with_value("bearing", bearing)
                        }),
                );
            }
        }
        DiagnosticArray::new(Header::new(stamp, ""), status)
    }
}

/// The /diagnostics status name of channel `frame_id` of the node `node_name` in
/// `namespace`: `<node>: <namespace>/<frame_id>` (`bearing_monitor: /line1/pump3/de_accel`;
/// root namespace: `bearing_monitor: /de_accel`), unique in a graph of many monitors as
/// long as each machine has its own namespace. Before the first channel: `<node>: <namespace>`.
pub fn status_name(node_name: &str, namespace: &str, frame_id: &str) -> String {
    let ns = namespace.trim_end_matches('/');
    if frame_id.is_empty() {
        format!("{node_name}: {}", if ns.is_empty() { "/" } else { ns })
    } else {
        format!("{node_name}: {ns}/{frame_id}")
    }
}

/// One analysis thread: takes its shard's inputs in order until the pool is dropped.
struct Worker {
    core: Arc<Mutex<MessageMonitor>>,
    settings: Arc<Mutex<MonitorSettings>>,
    share: usize,
    clock: Arc<MonitorClock>,
    sink: HopSink,
}

impl Worker {
    fn run(self, mut rx: mpsc::Receiver<Input>) {
        while let Some(input) = rx.blocking_recv() {
            let out = {
                let Ok(mut core) = self.core.lock() else {
                    return;
                };
                if let Ok(s) = self.settings.lock() {
                    let s = shard_settings(&s, self.share);
                    core.apply_settings(&s);
                }
                let now = self.clock.now_s();
                match input {
                    Input::Vibration(m, arrived) => core.on_vibration(&m, now, Some(arrived)),
                    Input::Imu(m, arrived) => core.on_imu(&m, now, Some(arrived)),
                    Input::Speed(m) => {
                        core.on_shaft_speed(&m, now);
                        None
                    }
                    Input::SpeedF64(m) => {
                        core.on_speed_f64(&m, now);
                        None
                    }
                    Input::Joint(m) => {
                        core.on_joint_state(&m, now);
                        None
                    }
                    Input::Tacho(m) => {
                        core.on_tacho(&m, now);
                        None
                    }
                }
            };
            if let Some(out) = out {
                (self.sink)(out);
            }
        }
    }
}

#[cfg(test)]
mod tests;
