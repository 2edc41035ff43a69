//! A channel's trend points from the monitor's analysed windows (core: pure, no I/O):
//! every `interval_s` of data time, the condition indicators of the hop's window
//! ([`crate::trend::indicators`]) go through the channel's [`TrendEngine`]; the point
//! and the engine's state after it are handed out ([`TrendUpdate`]) for the shell to
//! publish and to store.
//!
//! Time: the engine reads a point's age (`t_s`, from the channel's first point); the
//! feed keeps the channel's origin (the window end of age 0) so that a point's age is
//! `end_s - origin_s`. A feed resumed from a store ([`TrendResume`]) keeps the stored
//! origin and continues the stored life. A clock that went back (a bag replayed again,
//! a simulation restarted, a wall clock set back) would give an age before the stored
//! last point: the feed then moves the origin so that the point lands one interval after
//! it (the life goes on; the time the monitor was away is not counted) and counts it
//! (`clock_restarts`).

use crate::bearing::Bearing;
use crate::trend::{
    indicators, AlarmStage, EngineState, IndicatorBands, TrendEngine, TrendError, TrendPoint,
    TrendSettings,
};

/// What a channel resumes from: the stored engine state and the channel's origin.
#[derive(Debug, Clone, PartialEq)]
pub struct TrendResume {
    pub state: EngineState,
    /// The window end [s] of age 0 (`None`: unknown, the first new point gets the
    /// stored life's next age).
    pub origin_s: Option<f64>,
}

/// One trend point of a channel, as the shell publishes and stores it.
#[derive(Debug, Clone, PartialEq)]
pub struct TrendUpdate {
    /// The window's end [s] (the monitor's data time).
    pub end_s: f64,
    /// The channel's origin: `end_s - point.t_s` [s].
    pub origin_s: f64,
    /// The shaft speed of the window [r/min].
    pub rpm: f64,
    /// The failure threshold the RUL is to [m/s^2].
    pub failure_peak_m_s2: f64,
    pub point: TrendPoint,
    /// The engine's state after the point (what a store keeps to resume).
    pub state: EngineState,
}

/// The trend feed of one channel.
#[derive(Debug, Clone)]
pub struct TrendFeed {
    engine: TrendEngine,
    interval_s: f64,
    origin_s: Option<f64>,
    /// Window end at or after which the next point is due.
    next_due_s: Option<f64>,
    /// Points made since the start (not counting the resumed ones).
    pub points: u64,
    /// Times the clock went back behind the stored history (see the module docs).
    pub clock_restarts: u64,
    /// The newest point's stage, health index and RUL (for /diagnostics).
    pub last: Option<TrendPoint>,
    /// The newest failure to make a point, if the latest attempt failed.
    pub last_error: Option<String>,
    /// Whether the engine continued a stored state.
    pub resumed: bool,
}

impl TrendFeed {
    /// A feed making a point every `interval_s` with `settings`, continuing `resume`
    /// when given.
    pub fn new(
        settings: TrendSettings,
        interval_s: f64,
        resume: Option<TrendResume>,
    ) -> Result<TrendFeed, TrendError> {
        if !(interval_s.is_finite() && interval_s > 0.0) {
            return Err(TrendError::BadSettings(format!(
                "trend interval must be > 0 s, got {interval_s}"
            )));
        }
        let resumed = resume.is_some();
        let (engine, origin_s) = match resume {
            Some(r) => (TrendEngine::resume(settings, r.state)?, r.origin_s),
            None => (TrendEngine::new(settings)?, None),
        };
        Ok(TrendFeed {
            engine,
            interval_s,
            origin_s,
            next_due_s: None,
            points: 0,
            clock_restarts: 0,
            last: None,
            last_error: None,
            resumed,
        })
    }

    /// The interval between points [s].
    pub fn interval_s(&self) -> f64 {
        self.interval_s
    }

    /// Takes new settings and interval (a parameter set): the engine continues its state
    /// under them; the next point is due one new interval after the last. Refused
    /// settings change nothing.
    pub fn reconfigure(
        &mut self,
        settings: TrendSettings,
        interval_s: f64,
    ) -> Result<(), TrendError> {
        if !(interval_s.is_finite() && interval_s > 0.0) {
            return Err(TrendError::BadSettings(format!(
                "trend interval must be > 0 s, got {interval_s}"
            )));
        }
        if settings != *self.engine.settings() {
            self.engine = TrendEngine::resume(settings, self.engine.state().clone())?;
        }
        if let Some(due) = self.next_due_s.as_mut() {
            *due += interval_s - self.interval_s;
        }
        self.interval_s = interval_s;
        Ok(())
    }

    /// The engine's stage now (`ok` before any point).
    pub fn stage(&self) -> AlarmStage {
        self.engine.state().stage
    }

    /// The engine (its settings and state).
    pub fn engine(&self) -> &TrendEngine {
        &self.engine
    }

    /// Whether a window ending at `end_s` is due for a point (cheap: the hop asks this
    /// before computing anything).
    pub fn is_due(&self, end_s: f64) -> bool {
        self.next_due_s.is_none_or(|due| end_s >= due)
    }

    /// The window `samples` (m/s^2, at `fs_hz`) ending at `end_s`, analysed at
    /// `shaft_hz`: a point when one is due (`Ok(None)` otherwise). A failure (a window
    /// the indicators cannot be read from, e.g. all zero) is returned and kept in
    /// `last_error`; the next window is tried again.
    pub fn on_window(
        &mut self,
        end_s: f64,
        samples: &[f64],
        fs_hz: f64,
        shaft_hz: f64,
        bearing: &Bearing,
    ) -> Result<Option<TrendUpdate>, TrendError> {
        if !self.is_due(end_s) {
            return Ok(None);
        }
        let rpm = shaft_hz * 60.0;
        let ind = IndicatorBands::new(bearing, rpm, fs_hz, samples.len())
            .and_then(|bands| indicators(samples, &bands))
            .map_err(|e| self.failed(e.into()))?;
        let last_t = self.engine.state().last_t_s;
        let origin = match (self.origin_s, last_t) {
            (Some(o), Some(last)) if end_s - o <= last => {
                // the clock went back behind the stored life: continue it one interval on
                self.clock_restarts += 1;
                end_s - (last + self.interval_s)
            }
            (Some(o), _) => o,
            (None, Some(last)) => end_s - (last + self.interval_s),
            (None, None) => end_s,
        };
        let t_s = end_s - origin;
        let point = self.engine.push(t_s, &ind).map_err(|e| self.failed(e))?;
        self.last_error = None;
        self.origin_s = Some(origin);
        // the next point one interval on; after a gap longer than that, one interval
        // after this one
        let due = self.next_due_s.map_or(end_s, |d| d) + self.interval_s;
        self.next_due_s = Some(if due <= end_s {
            end_s + self.interval_s
        } else {
            due
        });
        self.points += 1;
        self.last = Some(point.clone());
        Ok(Some(TrendUpdate {
            end_s,
            origin_s: origin,
            rpm,
            failure_peak_m_s2: self.engine.settings().failure_peak_m_s2,
            point,
            state: self.engine.state().clone(),
        }))
    }

    /// Keeps `e` as the newest failure.
    fn failed(&mut self, e: TrendError) -> TrendError {
        self.last_error = Some(e.to_string());
        e
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bearing::Catalog;

    fn window(k: usize, fs: f64, n: usize, gain: f64) -> Vec<f64> {
        // broadband noise from a fixed LCG plus a shaft tone: every indicator > 0
        let mut x = 0x2545_f491_u64.wrapping_add(k as u64 * 7919);
        (0..n)
            .map(|i| {
                x = x
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                let u = (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                gain * (u + 0.3 * (2.0 * std::f64::consts::PI * 30.0 * i as f64 / fs).sin())
            })
            .collect()
    }

    fn feed(resume: Option<TrendResume>) -> TrendFeed {
        TrendFeed::new(TrendSettings::new(10.0, 196.133), 10.0, resume).unwrap()
    }

    #[test]
    fn points_fall_due_every_interval_of_data_time_and_resume_continues_the_life() {
        let bearing = Catalog::builtin().get("SKF-6205").unwrap().clone();
        let (fs, n) = (12_000.0, 12_000);
        let mut a = feed(None);
        let mut made = Vec::new();
        // hops every 0.5 s from t = 1000 s for 60 s: points at 1000, 1010, ..., 1050
        for h in 0..120 {
            let end = 1000.0 + 0.5 * h as f64;
            if let Some(u) = a
                .on_window(end, &window(h, fs, n, 1.0), fs, 30.0, &bearing)
                .unwrap()
            {
                made.push(u);
            }
        }
        let ends: Vec<f64> = made.iter().map(|u| u.end_s).collect();
        assert_eq!(ends, vec![1000.0, 1010.0, 1020.0, 1030.0, 1040.0, 1050.0]);
        assert!(made.iter().all(|u| u.origin_s == 1000.0));
        assert_eq!(made[5].point.t_s, 50.0);

        // resumed from the last state: the same point as an engine that never stopped
        let last = made.last().unwrap();
        let resume = TrendResume {
            state: last.state.clone(),
            origin_s: Some(last.origin_s),
        };
        let mut b = feed(Some(resume.clone()));
        let w = window(999, fs, n, 1.0);
        let ua = a
            .on_window(1060.0, &w, fs, 30.0, &bearing)
            .unwrap()
            .unwrap();
        let ub = b
            .on_window(1060.0, &w, fs, 30.0, &bearing)
            .unwrap()
            .unwrap();
        assert_eq!(ua.point, ub.point);
        assert_eq!(ub.state, ua.state);
        assert!(b.resumed && b.clock_restarts == 0);

        // a clock that went back (a replay from t = 0): the life continues one interval on
        let mut c = feed(Some(resume));
        let uc = c.on_window(3.0, &w, fs, 30.0, &bearing).unwrap().unwrap();
        assert_eq!(uc.point.t_s, 60.0);
        assert_eq!(c.clock_restarts, 1);
        assert!(!c.is_due(12.0) && c.is_due(13.0));
    }

    #[test]
    fn a_window_without_indicators_is_an_error_and_the_next_is_tried() {
        let bearing = Catalog::builtin().get("SKF-6205").unwrap().clone();
        let mut f = feed(None);
        assert!(f
            .on_window(0.0, &vec![0.0; 12_000], 12_000.0, 30.0, &bearing)
            .is_err());
        assert!(f.last_error.is_some() && f.is_due(0.5));
        let ok = f.on_window(
            0.5,
            &window(1, 12_000.0, 12_000, 1.0),
            12_000.0,
            30.0,
            &bearing,
        );
        assert!(ok.unwrap().is_some() && f.last_error.is_none());
        assert!(TrendFeed::new(TrendSettings::new(10.0, 196.133), 0.0, None).is_err());
    }
}
