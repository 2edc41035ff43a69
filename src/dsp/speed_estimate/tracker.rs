//! Speed estimates on consecutive windows that follow a run-up or a coast-down beyond
//! the nameplate range.

use super::{estimate_speed, SpeedEstimate, SpeedEstimateError, SpeedSearch};

/// Speed estimates on consecutive windows: the first searched around the nameplate
/// speed, each next one around the linear prediction from the last two, with the same
/// relative range (so a run-up is followed beyond the nameplate range). Each window reads
/// the better of its ridges ([`estimate_speed`]).
#[derive(Debug, Clone)]
pub struct SpeedTracker {
    search: SpeedSearch,
    last: Vec<(f64, f64)>,
}

impl SpeedTracker {
    pub fn new(search: SpeedSearch) -> SpeedTracker {
        SpeedTracker {
            search,
            last: Vec::new(),
        }
    }

    /// The estimate of the window centred at `t_s`; a window without a ridge leaves the
    /// track where it was.
    pub fn update(
        &mut self,
        signal: &[f64],
        fs: f64,
        t_s: f64,
    ) -> Result<SpeedEstimate, SpeedEstimateError> {
        let mut search = self.search.clone();
        search.nominal_hz = match self.last.as_slice() {
            [] => self.search.nominal_hz,
            [(_, f)] => *f,
            [.., (t0, f0), (t1, f1)] if t1 > t0 => {
                (f1 + (f1 - f0) / (t1 - t0) * (t_s - t1)).max(0.5 * f1)
            }
            [.., (_, f)] => *f,
        };
        let e = estimate_speed(signal, fs, &search)?;
        self.last.push((t_s, e.shaft_hz));
        if self.last.len() > 2 {
            self.last.remove(0);
        }
        Ok(e)
    }
}
