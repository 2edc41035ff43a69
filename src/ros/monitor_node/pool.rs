//! The monitor's analysis spread over the cores: `threads` dedicated worker threads, each
//! owning one [`MonitorCore`] (a shard) that holds the channels routed to it. A channel
//! (frame_id) is bound to one shard at first sight, the shard with the most room, so its
//! hops run in order on one thread; shaft speeds go to every shard. Each shard has a
//! bounded input queue (`queue_depth` messages): when it is full, [`AnalysisPool::dispatch`]
//! waits, the subscription stops being read, and DDS sheds the oldest samples of its
//! keep-last history (seen as gaps): no queue anywhere grows without bound.
//!
//! `max_channels` is split between the shards (worker k holds at most its share; a new
//! channel beyond all shares is refused by worker 0's core, naming worker 0's share).

use std::collections::HashMap;
use std::sync::{Arc, Mutex};
use std::time::Instant;

use tokio::sync::mpsc;

use crate::ros::messages::builtin_interfaces::Time;
use crate::ros::messages::diagnostic_msgs::DiagnosticArray;
use crate::ros::messages::sensor_msgs::Imu;
use crate::ros::messages::std_msgs::{Float64, Header};
use crate::ros::messages::{ShaftSpeed, VibrationBatch};

use super::analysis::HopOutput;
use super::clock::MonitorClock;
use super::core::MonitorCore;
use super::expectations::ExpectationCache;
use super::params::MonitorSettings;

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
}

/// Where hop outputs go (called on the worker thread that analysed the hop).
pub type HopSink = Arc<dyn Fn(HopOutput) + Send + Sync>;

struct Shard {
    core: Arc<Mutex<MonitorCore>>,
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
        let n = threads.clamp(1, start.max_channels.max(1));
        let mut shards = Vec::with_capacity(n);
        for k in 0..n {
            let share = start.max_channels / n + usize::from(k < start.max_channels % n);
            let core = Arc::new(Mutex::new(MonitorCore::new(
                shard_settings(start, share),
                cache.clone(),
            )?));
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
            Input::Speed(m) => {
                for s in &self.shards[1..] {
                    let _ = s.queue.send(Input::Speed(m.clone())).await;
                }
                0
            }
            Input::SpeedF64(m) => {
                for s in &self.shards[1..] {
                    let _ = s.queue.send(Input::SpeedF64(m.clone())).await;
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
    core: Arc<Mutex<MonitorCore>>,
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
                }
            };
            if let Some(out) = out {
                (self.sink)(out);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn batch(frame: &str, k: usize, n: usize, fs: f64) -> VibrationBatch {
        let samples = (0..n)
            .map(|i| {
                let t = (k * n + i) as f64 / fs;
                (0.01 * (2.0 * std::f64::consts::PI * 157.0 * t).sin()) as f32
            })
            .collect();
        let stamp_ns = (100.0 + (k * n) as f64 / fs) * 1e9;
        VibrationBatch {
            header: Header::new(Time::from_nanos(stamp_ns as i64), frame),
            sample_rate: fs,
            unit: "g".into(),
            samples,
        }
    }

    #[test]
    fn channels_spread_over_the_workers_keep_their_hop_order() {
        let settings = MonitorSettings {
            use_model: false,
            publish_spectrum: false,
            max_channels: 5,
            ..MonitorSettings::default()
        };
        let hops = Arc::new(Mutex::new(Vec::<(String, f64)>::new()));
        let sink: HopSink = {
            let hops = Arc::clone(&hops);
            Arc::new(move |out| {
                let h = &out.severity.header;
                hops.lock()
                    .unwrap()
                    .push((h.frame_id.clone(), h.stamp.to_seconds()));
            })
        };
        let clock = Arc::new(MonitorClock::new(false));
        let pool = AnalysisPool::start(
            &settings,
            Arc::new(Mutex::new(settings.clone())),
            &ExpectationCache::blocking(),
            2,
            4,
            Arc::clone(&clock),
            sink,
        )
        .unwrap();
        assert_eq!(pool.threads(), 2);
        let (fs, n) = (12_000.0, 1_000);
        for k in 0..24 {
            pool.dispatch_blocking(Input::Speed(ShaftSpeed {
                header: Header::default(),
                rpm: 1797.0,
            }));
            for c in 0..6 {
                let frame = format!("ch{c}");
                pool.dispatch_blocking(Input::Vibration(batch(&frame, k, n, fs), Instant::now()));
            }
        }
        // shares of max_channels 5 on 2 workers: 3 + 2; the sixth channel is refused
        let used: Vec<usize> = {
            let routes = pool.routes.lock().unwrap();
            (0..2)
                .map(|k| routes.values().filter(|&&v| v == k).count())
                .collect()
        };
        assert_eq!(used, [3, 2]);
        let start = Instant::now();
        while hops.lock().unwrap().len() < 15 && start.elapsed().as_secs() < 60 {
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
        let hops = hops.lock().unwrap().clone();
        assert_eq!(hops.len(), 15, "5 channels x 3 hops: {hops:?}");
        for c in 0..5 {
            let ends: Vec<f64> = hops
                .iter()
                .filter(|(f, _)| *f == format!("ch{c}"))
                .map(|(_, t)| *t - 100.0)
                .collect();
            assert_eq!(ends.len(), 3, "ch{c}: {ends:?}");
            assert!(
                ends.windows(2).all(|w| w[0] < w[1]),
                "ch{c} out of order: {ends:?}"
            );
        }
        let array = pool.diagnostics(
            "bearing_monitor",
            "/plant/m1",
            Time::default(),
            clock.now_s(),
        );
        let mut names: Vec<&str> = array.status.iter().map(|s| s.name.as_str()).collect();
        names.sort_unstable();
        let want: Vec<String> = (0..5)
            .map(|c| format!("bearing_monitor: /plant/m1/ch{c}"))
            .collect();
        assert_eq!(names, want);
        assert!(array
            .status
            .iter()
            .all(|s| s.value("bearing") == Some("SKF-6205")));
        let refused = array
            .status
            .iter()
            .any(|s| s.message.contains("too many channels"));
        assert!(refused, "the sixth channel is named as refused");
    }

    #[test]
    fn status_names() {
        assert_eq!(status_name("m", "/", "de"), "m: /de");
        assert_eq!(status_name("m", "/a/b", "de"), "m: /a/b/de");
        assert_eq!(status_name("m", "/a/b", ""), "m: /a/b");
        assert_eq!(status_name("m", "/", ""), "m: /");
    }
}
