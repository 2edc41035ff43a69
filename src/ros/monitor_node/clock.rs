//! The live monitor's clock, shared by the subscription tasks and the analysis workers:
//! seconds since start on the wall clock, or the latest `/clock` with `use_sim_time`.

use std::sync::atomic::{AtomicI64, Ordering};
use std::time::Instant;

use crate::ros::messages::builtin_interfaces::Time;

/// No /clock received yet.
const NO_CLOCK: i64 = i64::MIN;

/// Wall clock or sim time.
pub struct MonitorClock {
    started: Instant,
    /// `Some`: use_sim_time, the latest /clock [ns] (NO_CLOCK before the first one).
    sim_ns: Option<AtomicI64>,
}

impl MonitorClock {
    /// A clock on the wall clock, or on `/clock` when `sim_time`.
    pub fn new(sim_time: bool) -> MonitorClock {
        MonitorClock {
            started: Instant::now(),
            sim_ns: sim_time.then(|| AtomicI64::new(NO_CLOCK)),
        }
    }

    /// A /clock message arrived.
    pub fn set_sim_ns(&self, ns: i64) {
        if let Some(sim) = &self.sim_ns {
            sim.store(ns, Ordering::Relaxed);
        }
    }

    fn sim(&self) -> Option<i64> {
        self.sim_ns
            .as_ref()
            .map(|s| match s.load(Ordering::Relaxed) {
                NO_CLOCK => 0,
                ns => ns,
            })
    }

    /// The monitor's time [s]: /clock time with `use_sim_time`, else seconds since start.
    pub fn now_s(&self) -> f64 {
        match self.sim() {
            Some(ns) => ns as f64 * 1e-9,
            None => self.started.elapsed().as_secs_f64(),
        }
    }

    /// The stamp of /diagnostics: /clock time with `use_sim_time` (0 before the first
    /// /clock, as in rclcpp), else the system time.
    pub fn stamp(&self) -> Time {
        match self.sim() {
            Some(ns) => Time::from_nanos(ns),
            None => Time::from_nanos(crate::ros::runtime::system_time_ns()),
        }
    }
}
