//! One-family search over a common slip factor, and the detection thresholds.

use super::evidence::gamma::averaged_threshold;
use super::families::{family_lines, FaultFamily, LineKind, LineSpec};
use super::AnalysisConfig;
use crate::bearing::FaultOrders;
use crate::dsp::NormalizedSpectrum;
use serde::Serialize;

/// Detection thresholds on the power-to-floor ratio z (exponential tail exp(-z) for one
/// spectrum, the Gamma(n, 1/n) tail for an average of n spectra).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Thresholds {
    /// A single line this strong is a false alarm with probability `false_alarm` over
    /// every cell searched (all families x harmonics x slip positions x window bins).
    pub single: f64,
    /// Each of two lines of one family at a common slip must pass this: the pair is a
    /// false alarm with probability `false_alarm` over families x slips x line pairs.
    pub pair: f64,
    /// A line tested at one spot, given its family's fundamental found past `single`
    /// (the ball's 2nd harmonic at twice the fundamental found): a false alarm with
    /// probability [`CONDITIONAL_FALSE_ALARM`] over its window's bins. One block's
    /// spectrum only; infinite (never passed) on an average of spectra, see
    /// [`CONDITIONAL_FALSE_ALARM`].
    pub conditional: f64,
    /// Cells searched (bins) and slip steps, for the report.
    pub cells: f64,
    pub slip_steps: usize,
    /// Effective number of averaged spectra the thresholds are for (1: one block).
    pub averages: f64,
}

impl Thresholds {
    /// In dB above the mean floor power.
    pub fn pair_db(&self) -> f64 {
        10.0 * self.pair.log10()
    }
}

/// One evaluated line of a family fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LineResult {
    pub label: String,
    #[serde(flatten)]
    pub kind: LineKind,
    /// Kinematic frequency (slip 1) [Hz].
    pub expected_hz: f64,
    /// Frequency of the strongest bin in the window at the family's slip [Hz].
    pub found_hz: f64,
    /// Power-to-floor ratio z and the same in dB.
    pub ratio: f64,
    pub snr_db: f64,
    /// Envelope-spectrum amplitude of the bin and of the floor (m/s^2 for a squared
    /// envelope in (m/s^2)^2 ... in the unit of the spectrum).
    pub amplitude: f64,
    pub floor_amplitude: f64,
    /// z >= pair threshold.
    pub significant: bool,
    /// 1, or 0.5 when another family claims the same bins; 0 in a masked window.
    pub weight: f64,
    #[serde(skip)]
    pub bin: usize,
}

/// The best common-slip fit of one family.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FamilyFit {
    pub family: FaultFamily,
    /// Kinematic fundamental at the nominal speed [Hz].
    pub expected_hz: f64,
    /// Fundamental at the fitted slip [Hz].
    pub fitted_hz: f64,
    pub slip: f64,
    pub lines: Vec<LineResult>,
}

/// False-alarm probability of one line tested at one spot, once its family's
/// fundamental has passed the whole search's single-line threshold (see
/// [`Thresholds::conditional`]). The search's false-alarm rate is already bounded by
/// the fundamental; this test asks whether the line has its harmonic, which a lone tone
/// of another source (another family's sideband, a machine frequency) does not.
///
/// Not applied to an average of spectra (the monitor's accumulated evidence), where the
/// verdict must follow what one block's diagnosis says: measured on the dev set, the
/// averaged evidence then named ball on two fan-end ball records whose whole-record
/// diagnosis is `none` (283, 291), and on 291 it went ball, none, ball within one pass.
pub const CONDITIONAL_FALSE_ALARM: f64 = 0.01;

/// Window half-width (bins) of a line: harmonics use the configured width, sidebands
/// and supporting lines one bin more (their spacing slips a little differently).
fn halfwidth(spec: &LineSpec, config: &AnalysisConfig) -> usize {
    if spec.is_harmonic() {
        config.line_halfwidth_bins
    } else {
        config.line_halfwidth_bins + 1
    }
}

/// Slip grid step: half a bin at the highest harmonic of the fastest family.
pub fn slip_step(step_hz: f64, top_hz: f64) -> f64 {
    (0.5 * step_hz / top_hz.max(step_hz)).max(1e-6)
}

/// The slip factors searched for `family`: the common range, and for the ball and cage
/// families down to `rolling_element_extra_slip` lower.
pub fn slip_range(family: FaultFamily, config: &AnalysisConfig) -> (f64, f64) {
    let extra = match family {
        FaultFamily::Ball | FaultFamily::Cage => config.rolling_element_extra_slip.max(0.0),
        FaultFamily::InnerRace | FaultFamily::OuterRace => 0.0,
    };
    (config.slip_min - extra, config.slip_max)
}

/// The thresholds for a search of `families` at `shaft_hz` on a spectrum with `step_hz`
/// that averages `averages` independent spectra (1 for one block).
pub fn thresholds(
    orders: &FaultOrders,
    families: &[FaultFamily],
    shaft_hz: f64,
    step_hz: f64,
    averages: f64,
    config: &AnalysisConfig,
) -> Thresholds {
    let m = (2 * config.line_halfwidth_bins + 1) as f64;
    let mut cells = 0.0;
    let mut slip_steps = 0usize;
    let mut pair_cells = 0.0;
    for &family in families {
        let (lo, hi) = slip_range(family, config);
        let span = (hi - lo).max(0.0);
        let lines = family_lines(family, orders, config.harmonics);
        let top = lines.iter().map(|l| l.order).fold(0.0, f64::max) * shaft_hz;
        let steps = (span / slip_step(step_hz, top)).ceil() as usize + 1;
        slip_steps = slip_steps.max(steps);
        for l in lines.iter().filter(|l| l.is_harmonic()) {
            cells += span * l.order * shaft_hz / step_hz + m;
        }
        let n = lines.len() as f64;
        pair_cells += steps as f64 * n * (n - 1.0) / 2.0;
    }
    let alpha = config.false_alarm.clamp(1e-300, 0.5);
    // per-cell tail probabilities: alpha over all cells; a pair of window maxima
    let single_p = alpha / cells.max(1.0);
    let pair_p = (alpha / pair_cells.max(1.0)).sqrt() / m;
    let (single, pair, conditional) = if averages > 1.0 {
        (
            averaged_threshold(averages, single_p),
            averaged_threshold(averages, pair_p),
            f64::INFINITY,
        )
    } else {
        (
            (cells.max(1.0) / alpha).ln(),
            m.ln() + 0.5 * (pair_cells.max(1.0) / alpha).ln(),
            (m / CONDITIONAL_FALSE_ALARM).ln(),
        )
    };
    Thresholds {
        single,
        pair,
        conditional,
        cells,
        slip_steps,
        averages: averages.max(1.0),
    }
}

/// Evidence of one line: 1 + ln(z / threshold) when significant, else 0. Logarithmic,
/// so that one huge line cannot outweigh several consistent ones.
pub fn line_evidence(ratio: f64, threshold: f64) -> f64 {
    if ratio >= threshold && threshold > 0.0 {
        1.0 + (ratio / threshold).ln()
    } else {
        0.0
    }
}

/// Kind weight in a family score: harmonics count fully, sidebands and support half.
pub fn kind_weight(kind: &LineKind) -> f64 {
    match kind {
        LineKind::Harmonic { .. } => 1.0,
        _ => 0.5,
    }
}

/// Search one family over the slip grid and return its best fit.
pub fn fit_family(
    family: FaultFamily,
    orders: &FaultOrders,
    shaft_hz: f64,
    spectrum: &NormalizedSpectrum,
    amplitudes: &[f64],
    thresholds: &Thresholds,
    config: &AnalysisConfig,
) -> FamilyFit {
    let specs = family_lines(family, orders, config.harmonics);
    let top = specs.iter().map(|l| l.order).fold(0.0, f64::max) * shaft_hz;
    let step = slip_step(spectrum.step_hz, top);
    let (lo, hi) = slip_range(family, config);
    let steps = ((hi - lo).max(0.0) / step).ceil() as usize;
    // (thresholded score, soft score, -|slip-1|): lexicographic best.
    let mut best: Option<((f64, f64, f64), f64)> = None;
    for i in 0..=steps {
        let slip = lo + step * i as f64;
        let (mut hard, mut soft) = (0.0, 0.0);
        for spec in &specs {
            let half = halfwidth(spec, config);
            if let Some((_, z)) = spectrum.window_max(spec.order * shaft_hz * slip, half) {
                let w = kind_weight(&spec.kind);
                hard += w * line_evidence(z, thresholds.pair);
                soft += w * (z - ((2 * half + 1) as f64).ln()).max(0.0);
            }
        }
        let key = (hard, soft, -(slip - 1.0).abs());
        if best.as_ref().is_none_or(|(b, _)| key > *b) {
            best = Some((key, slip));
        }
    }
    let slip = best.map_or(1.0, |(_, s)| s);
    let lines = specs
        .iter()
        .map(|spec| {
            let half = halfwidth(spec, config);
            let expected_hz = spec.order * shaft_hz;
            let (bin, ratio) = spectrum
                .window_max(expected_hz * slip, half)
                .unwrap_or(((expected_hz * slip / spectrum.step_hz) as usize, 0.0));
            let weight = if ratio > 0.0 { 1.0 } else { 0.0 };
            LineResult {
                label: spec.label(family),
                kind: spec.kind,
                expected_hz,
                found_hz: bin as f64 * spectrum.step_hz,
                ratio,
                snr_db: 10.0 * ratio.max(1e-12).log10(),
                amplitude: amplitudes.get(bin).copied().unwrap_or(0.0),
                floor_amplitude: spectrum.floor_amplitude.get(bin).copied().unwrap_or(0.0),
                significant: ratio >= thresholds.pair,
                weight,
                bin,
            }
        })
        .collect();
    let (f0, _) = super::families::family_orders(family, orders);
    FamilyFit {
        family,
        expected_hz: f0 * shaft_hz,
        fitted_hz: f0 * shaft_hz * slip,
        slip,
        lines,
    }
}
