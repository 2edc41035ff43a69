//! Evidence accumulated over hops, per channel: each hop's squared-envelope spectra
//! (per path) on an axis in orders of the shaft speed, in a running exponentially
//! weighted average with forgetting time `time_s`.
//!
//! - Order axis: each spectrum's power is interpolated onto a fixed order grid (the bin
//!   step of the first hop, in orders), so that a slow speed drift does not smear lines;
//!   the average is read back in Hz at the current speed.
//! - Scale: each hop's power is divided by its median, so every hop weighs the same
//!   whatever its band or load; the average is read back in the latest hop's scale.
//! - Restart: a speed jump (relative, between hops) beyond `speed_jump`, a drift beyond
//!   [`MAX_DRIFT`] from the speed at the restart, a load jump beyond `load_jump`, other
//!   paths, or time going back.
//! - Statistics: the effective number of averages n = (sum w)^2 / sum_ij w_i w_j rho_ij,
//!   rho_ij the power correlation of two Hann-windowed blocks that overlap (window
//!   `window_s`); the decision treats the average as Gamma(n, 1/n) ([`gamma`]).

pub mod dispersion;
pub mod gamma;
mod regrid;

use super::block::PathSpectrum;
use super::decision::PathSignal;
use crate::dsp::Spectrum;

/// Largest speed drift from the speed at the restart before the evidence restarts
/// (the order grid keeps (1 - MAX_DRIFT) of the first spectrum's span).
pub const MAX_DRIFT: f64 = 0.1;

/// Settings of the accumulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EvidenceConfig {
    /// Forgetting time of the exponential average [s] (0: no accumulation).
    pub time_s: f64,
    /// Relative speed change between hops that restarts the evidence.
    pub speed_jump: f64,
    /// Relative load change between hops that restarts the evidence.
    pub load_jump: f64,
}

impl Default for EvidenceConfig {
    fn default() -> Self {
        EvidenceConfig {
            time_s: 30.0,
            speed_jump: 0.03,
            load_jump: 0.2,
        }
    }
}

/// Why the evidence (re)started at a hop.
#[derive(Debug, Clone, PartialEq)]
pub enum Restart {
    /// First hop (or after a reset).
    Started,
    SpeedJump {
        from_hz: f64,
        to_hz: f64,
    },
    LoadJump {
        from_n: f64,
        to_n: f64,
    },
    /// The processing paths changed (names or count).
    PathsChanged,
    /// The hop is older than the previous one.
    TimeWentBack,
}

impl std::fmt::Display for Restart {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Restart::Started => write!(f, "started"),
            Restart::SpeedJump { from_hz, to_hz } => {
                write!(
                    f,
                    "speed changed {:.1} -> {:.1} r/min",
                    from_hz * 60.0,
                    to_hz * 60.0
                )
            }
            Restart::LoadJump { from_n, to_n } => {
                write!(f, "load changed {from_n:.0} -> {to_n:.0} N")
            }
            Restart::PathsChanged => write!(f, "processing paths changed"),
            Restart::TimeWentBack => write!(f, "time went back"),
        }
    }
}

#[derive(Debug, Clone)]
struct PathSum {
    name: String,
    signal: PathSignal,
    band_hz: [f64; 2],
    /// sum of w x (power / hop median) per order bin
    power: Vec<f64>,
    /// the latest hop's median power (the scale of the spectra read back)
    scale: f64,
}

#[derive(Debug, Clone)]
struct Sums {
    order_step: f64,
    anchor_hz: f64,
    last_hz: f64,
    last_load_n: f64,
    last_t_s: f64,
    paths: Vec<PathSum>,
    sum_w: f64,
    sum_w2: f64,
    /// sum over pairs i < j of w_i w_j rho_ij
    cross: f64,
    /// (time, current weight) of the hops whose windows overlap the newest
    recent: Vec<(f64, f64)>,
    hops: u64,
    started_s: f64,
}

/// The running evidence of one channel.
#[derive(Debug, Clone)]
pub struct Evidence {
    config: EvidenceConfig,
    sums: Option<Sums>,
}

/// Power correlation of two Hann-windowed blocks of length `window_s` shifted by `dt_s`:
/// (sum w(t) w(t + dt) / sum w^2)^2 (0 beyond the window).
pub fn overlap_correlation(dt_s: f64, window_s: f64) -> f64 {
    let shift = (dt_s / window_s).abs();
    if shift.is_nan() || shift >= 1.0 {
        return 0.0;
    }
    const N: usize = 512;
    let w = |x: f64| (std::f64::consts::PI * x).sin().powi(2);
    let (mut cross, mut own) = (0.0, 0.0);
    for i in 0..N {
        let x = (i as f64 + 0.5) / N as f64;
        own += w(x) * w(x);
        if x + shift < 1.0 {
            cross += w(x) * w(x + shift);
        }
    }
    (cross / own).powi(2)
}

fn median_power(values: &[f64]) -> f64 {
    let mut p: Vec<f64> = values.iter().skip(1).map(|a| a * a).collect();
    if p.is_empty() {
        return 0.0;
    }
    let mid = p.len() / 2;
    let (_, m, _) = p.select_nth_unstable_by(mid, f64::total_cmp);
    *m
}

/// Power of `s` at `hz`, linear in power between bins; `None` beyond the spectrum.
fn power_at(s: &Spectrum, hz: f64) -> Option<f64> {
    let x = (hz - s.start_hz) / s.step_hz;
    let i = x.floor();
    if i.is_nan() || i < 0.0 {
        return None;
    }
    let i = i as usize;
    let f = x - i as f64;
    let a = s.values.get(i)?;
    let b = s.values.get(i + 1).unwrap_or(a);
    Some(a * a * (1.0 - f) + b * b * f)
}

impl Evidence {
    pub fn new(config: EvidenceConfig) -> Evidence {
        Evidence { config, sums: None }
    }

    /// Forget everything.
    pub fn reset(&mut self) {
        self.sums = None;
    }

    /// Adds a hop ending at `t_s` with shaft speed `shaft_hz`, load `load_n`, analysis
    /// window `window_s` and its per-path spectra. Returns why the evidence restarted
    /// with this hop, if it did.
    pub fn update(
        &mut self,
        t_s: f64,
        shaft_hz: f64,
        load_n: f64,
        window_s: f64,
        paths: &[PathSpectrum],
    ) -> Option<Restart> {
        self.add_hop(t_s, shaft_hz, load_n, window_s, paths, true)
    }

    /// As [`Self::update`], for a hop analysed in orders (resampled to constant shaft
    /// angle, [`super::orders`]): its fault lines are the same orders at any speed, so a
    /// speed change does not restart the evidence (the drift is then counted from this
    /// hop's speed); a load jump, other paths or time going back still do.
    pub fn update_in_orders(
        &mut self,
        t_s: f64,
        shaft_hz: f64,
        load_n: f64,
        window_s: f64,
        paths: &[PathSpectrum],
    ) -> Option<Restart> {
        self.add_hop(t_s, shaft_hz, load_n, window_s, paths, false)
    }

    fn add_hop(
        &mut self,
        t_s: f64,
        shaft_hz: f64,
        load_n: f64,
        window_s: f64,
        paths: &[PathSpectrum],
        speed_restarts: bool,
    ) -> Option<Restart> {
        let restart = self.restart_reason(t_s, shaft_hz, load_n, paths, speed_restarts);
        if restart.is_some() {
            self.sums = self.start(t_s, shaft_hz, load_n, paths);
        }
        let tau = self.config.time_s;
        let Some(s) = self.sums.as_mut() else {
            return restart;
        };
        if !speed_restarts {
            s.refine_grid(paths, shaft_hz);
        }
        let decay = if tau > 0.0 {
            (-(t_s - s.last_t_s).max(0.0) / tau).exp()
        } else {
            0.0
        };
        if restart.is_none() {
            s.sum_w *= decay;
            s.sum_w2 *= decay * decay;
            s.cross *= decay * decay;
            for p in &mut s.paths {
                p.power.iter_mut().for_each(|v| *v *= decay);
            }
        }
        s.recent.retain(|(t, _)| t_s - t < window_s);
        for (t, w) in &mut s.recent {
            *w *= decay;
            s.cross += *w * overlap_correlation(t_s - *t, window_s);
        }
        s.recent.push((t_s, 1.0));
        s.sum_w += 1.0;
        s.sum_w2 += 1.0;
        for (sum, p) in s.paths.iter_mut().zip(paths) {
            let scale = median_power(&p.spectrum.values);
            sum.band_hz = p.band_hz;
            if scale > 0.0 && scale.is_finite() {
                sum.scale = scale;
            }
            let step_hz = s.order_step * shaft_hz;
            for (k, v) in sum.power.iter_mut().enumerate() {
                *v += power_at(&p.spectrum, k as f64 * step_hz).unwrap_or(sum.scale) / sum.scale;
            }
        }
        s.last_hz = shaft_hz;
        if !speed_restarts {
            s.anchor_hz = shaft_hz;
        }
        s.last_load_n = load_n;
        s.last_t_s = t_s;
        s.hops += 1;
        restart
    }

    fn restart_reason(
        &self,
        t_s: f64,
        shaft_hz: f64,
        load_n: f64,
        paths: &[PathSpectrum],
        speed_restarts: bool,
    ) -> Option<Restart> {
        let Some(s) = &self.sums else {
            return Some(Restart::Started);
        };
        let c = &self.config;
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-12);
        let jumped =
            rel(shaft_hz, s.last_hz) > c.speed_jump || rel(shaft_hz, s.anchor_hz) > MAX_DRIFT;
        if speed_restarts && jumped {
            return Some(Restart::SpeedJump {
                from_hz: s.last_hz,
                to_hz: shaft_hz,
            });
        }
        if rel(load_n, s.last_load_n) > c.load_jump && (load_n - s.last_load_n).abs() > 1e-9 {
            return Some(Restart::LoadJump {
                from_n: s.last_load_n,
                to_n: load_n,
            });
        }
        let same_paths = s.paths.len() == paths.len()
            && s.paths.iter().zip(paths).all(|(a, b)| a.name == b.name);
        if !same_paths {
            return Some(Restart::PathsChanged);
        }
        if t_s < s.last_t_s {
            return Some(Restart::TimeWentBack);
        }
        None
    }

    fn start(&self, t_s: f64, shaft_hz: f64, load_n: f64, paths: &[PathSpectrum]) -> Option<Sums> {
        let first = paths.first()?;
        let step_hz = first.spectrum.step_hz;
        if !(step_hz > 0.0 && shaft_hz > 0.0) {
            return None;
        }
        let span = paths
            .iter()
            .map(|p| p.spectrum.values.len())
            .min()
            .unwrap_or(0) as f64
            * (1.0 - MAX_DRIFT);
        let bins = span.floor() as usize;
        Some(Sums {
            order_step: step_hz / shaft_hz,
            anchor_hz: shaft_hz,
            last_hz: shaft_hz,
            last_load_n: load_n,
            last_t_s: t_s,
            paths: paths
                .iter()
                .map(|p| PathSum {
                    name: p.name.clone(),
                    signal: p.signal,
                    band_hz: p.band_hz,
                    power: vec![0.0; bins],
                    scale: 1.0,
                })
                .collect(),
            sum_w: 0.0,
            sum_w2: 0.0,
            cross: 0.0,
            recent: Vec::new(),
            hops: 0,
            started_s: t_s,
        })
    }

    /// Effective number of independent spectra in the average (0 before the first hop).
    pub fn averages(&self) -> f64 {
        self.sums.as_ref().map_or(0.0, |s| {
            let var = s.sum_w2 + 2.0 * s.cross;
            if var > 0.0 {
                (s.sum_w * s.sum_w / var).max(1.0)
            } else {
                0.0
            }
        })
    }

    /// Hops since the last restart.
    pub fn hops(&self) -> u64 {
        self.sums.as_ref().map_or(0, |s| s.hops)
    }

    /// Seconds from the restart to the latest hop.
    pub fn age_s(&self) -> f64 {
        self.sums.as_ref().map_or(0.0, |s| s.last_t_s - s.started_s)
    }

    /// The averaged spectra read back in Hz at `shaft_hz` (amplitudes in the latest hop's
    /// scale), one per path; empty before the first hop.
    pub fn spectra(&self, shaft_hz: f64) -> Vec<PathSpectrum> {
        let Some(s) = &self.sums else {
            return Vec::new();
        };
        let norm = if s.sum_w > 0.0 { 1.0 / s.sum_w } else { 0.0 };
        s.paths
            .iter()
            .map(|p| PathSpectrum {
                name: p.name.clone(),
                signal: p.signal,
                band_hz: p.band_hz,
                spectrum: Spectrum {
                    start_hz: 0.0,
                    step_hz: s.order_step * shaft_hz,
                    values: p
                        .power
                        .iter()
                        .map(|v| (v * norm * p.scale).max(0.0).sqrt())
                        .collect(),
                },
            })
            .collect()
    }
}

#[cfg(test)]
mod tests;
