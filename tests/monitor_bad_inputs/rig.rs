//! The bad-input tests' rig: a monitor fed good data at an explicit time, and
//! [`check`] (good data, the spoiled input, good data again).

use bearing_monitor::monitor::{ExpectationCache, MonitorSettings};
use bearing_monitor::ros::messages::builtin_interfaces::Time;
use bearing_monitor::ros::messages::diagnostic_msgs::DiagnosticStatus;
use bearing_monitor::ros::messages::std_msgs::Header;
use bearing_monitor::ros::messages::{ShaftSpeed, VibrationBatch};
use bearing_monitor::ros::monitor_node::message_monitor::MessageMonitor;

pub const FS: f64 = 12_000.0;
pub const N: usize = 1_200; // 0.1 s batches
pub const FRAME: &str = "de_accel";

/// A monitor fed a continuous 157 Hz + noise-like signal, with time = 100 s + data time.
pub struct Rig {
    pub core: MessageMonitor,
    /// Index of the next batch.
    pub k: usize,
    pub rpm: f64,
}

impl Rig {
    pub fn new() -> Rig {
        Rig::with(MonitorSettings {
            use_model: false,
            max_batch_samples: 4_096,
            max_channels: 4,
            ..MonitorSettings::default()
        })
    }

    pub fn with(settings: MonitorSettings) -> Rig {
        let core = MessageMonitor::new(settings, ExpectationCache::blocking()).expect("settings");
        Rig {
            core,
            k: 0,
            rpm: 1797.0,
        }
    }

    pub fn data_s(&self) -> f64 {
        (self.k * N) as f64 / FS
    }

    pub fn now_s(&self) -> f64 {
        100.0 + self.data_s()
    }

    pub fn batch(&self, frame: &str) -> VibrationBatch {
        let t0 = self.data_s();
        let samples = (0..N)
            .map(|i| {
                let t = t0 + i as f64 / FS;
                let tone = (std::f64::consts::TAU * 157.0 * t).sin();
                let wobble = (std::f64::consts::TAU * 2311.0 * t + 0.3).sin();
                (0.02 * tone + 0.005 * wobble) as f32
            })
            .collect();
        VibrationBatch {
            header: Header::new(Time::from_nanos((t0 * 1e9).round() as i64), frame),
            sample_rate: FS,
            unit: "g".into(),
            samples,
        }
    }

    pub fn speed(&mut self, rpm: f64) {
        let m = ShaftSpeed {
            header: Header::default(),
            rpm,
        };
        self.core.on_shaft_speed(&m, self.now_s());
    }

    /// Sends a (possibly spoiled) batch as the next one; true when a report came out.
    pub fn send(&mut self, m: &VibrationBatch) -> bool {
        let out = self.core.on_vibration(m, self.now_s(), None);
        self.k += 1;
        out.is_some()
    }

    /// `batches` good batches with a speed before each; the number of reports.
    pub fn good(&mut self, batches: usize) -> usize {
        (0..batches)
            .filter(|_| {
                self.speed(self.rpm);
                let b = self.batch(FRAME);
                self.send(&b)
            })
            .count()
    }

    pub fn status(&self) -> DiagnosticStatus {
        let array = self.core.diagnostics("m", Time::default(), self.now_s());
        array
            .status
            .into_iter()
            .find(|s| s.hardware_id == FRAME)
            .expect("a status for the channel")
    }
}

/// Good data, then `spoil`, then good data: the problem is named and counted, and
/// reports resume.
pub fn check(label: &str, key: &str, spoil: impl FnOnce(&mut Rig)) -> DiagnosticStatus {
    let mut rig = Rig::new();
    assert!(rig.good(20) >= 2, "no reports from good data");
    spoil(&mut rig);
    let status = rig.status();
    assert!(
        status.level == DiagnosticStatus::WARN || status.level == DiagnosticStatus::ERROR,
        "{label}: level {} ({})",
        status.level,
        status.message
    );
    assert!(
        status.message.contains(label),
        "the message does not name `{label}`: {}",
        status.message
    );
    assert!(
        status
            .value(&format!("input_{key}"))
            .is_some_and(|v| v.parse::<u64>().is_ok_and(|n| n >= 1)),
        "no input_{key} counter: {:?}",
        status.values
    );
    assert!(
        rig.good(25) >= 2,
        "{label}: good data after the problem gave no reports"
    );
    status
}
