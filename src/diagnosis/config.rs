//! Settings of the diagnosis chain. Every default is derived from physics or from
//! noise statistics (see the module doc of [`crate::diagnosis`]), none from the recordings.

use serde::{Deserialize, Serialize};

/// Unit of acceleration samples: the one unit type of the project (files, messages,
/// command line and diagnosis all use it).
/// Standard gravity [m/s^2]: g to m/s^2, the one place it is written.
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Unit {
    /// Standard gravity, 9.80665 m/s^2 (CWRU and MFPT files are in g).
    G,
    /// SI acceleration.
    MetersPerSecondSquared,
}

impl Unit {
    /// Factor that turns a sample in this unit into m/s^2.
    pub fn to_m_s2(self) -> f64 {
        match self {
            Unit::G => STANDARD_GRAVITY_M_S2,
            Unit::MetersPerSecondSquared => 1.0,
        }
    }

    /// The unit named by `text`: `g`, or `m/s^2` with its usual spellings (`m/s2`,
    /// `m/s²`, `m s^-2`); `None` for anything else (surrounding blanks ignored).
    pub fn parse(text: &str) -> Option<Unit> {
        match text.trim() {
            "g" => Some(Unit::G),
            "m/s^2" | "m/s2" | "m/s²" | "m s^-2" => Some(Unit::MetersPerSecondSquared),
            _ => None,
        }
    }

    /// The symbol written in files and messages: `g` or `m/s^2`.
    pub fn symbol(self) -> &'static str {
        match self {
            Unit::G => "g",
            Unit::MetersPerSecondSquared => "m/s^2",
        }
    }
}

/// ISO 10816-3 machine group.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MachineGroup {
    /// Group 1: large machines, 300 kW - 50 MW.
    Large,
    /// Group 2: medium machines, 15 - 300 kW.
    Medium,
}

/// ISO 10816-3 foundation class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Support {
    Rigid,
    Flexible,
}

/// How the demodulation band is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "mode", rename_all = "snake_case")]
pub enum BandChoice {
    /// The fast kurtogram's most impulsive band.
    Kurtogram,
    /// A fixed band [low_hz, high_hz].
    Fixed { low_hz: f64, high_hz: f64 },
}

/// Default half-width of the speed refinement: the slip search's span (+-3 %). A given
/// speed off by more cannot be analysed anyway (every fault line would leave its slip
/// window); within it, a speed error shifts all lines and a family can then fit another
/// family's comb at the edge of its slip range (measured: fan-end IR021 0 HP at -0.5 %
/// rpm was named outer race, a lone 88.8 Hz comb taken as BPFO at slip 0.977).
pub const SPEED_REFINE_RANGE: f64 = 0.03;

/// Settings of [`crate::diagnosis::analyze`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnalysisConfig {
    /// Harmonics of each family's fundamental searched (1..=harmonics).
    pub harmonics: u32,
    /// Common slip factor range searched per family (all lines scale together).
    pub slip_min: f64,
    pub slip_max: f64,
    /// The ball and cage families are also searched this much below `slip_min`: the
    /// rolling elements and the cage lag the kinematic speeds more than the races do
    /// (slip makes BSF and FTF lower, never higher). 0: the common range.
    #[serde(default)]
    pub rolling_element_extra_slip: f64,
    /// False-alarm probability of a whole search (all families, slips and harmonics)
    /// on Gaussian noise, per processing path.
    pub false_alarm: f64,
    /// Half-width of the window searched around a predicted harmonic, in bins.
    pub line_halfwidth_bins: usize,
    /// Half-width of the local noise-floor window around a line [Hz] (at least 20 bins).
    pub floor_halfwidth_hz: f64,
    /// Mains frequencies whose harmonics are look-alikes and are masked [Hz].
    pub mains_hz: Vec<f64>,
    /// Relative tolerance for a line to be taken as a shaft harmonic k x f_r.
    pub shaft_tolerance: f64,
    /// The given shaft speed is refined from the block's own shaft harmonics within
    /// +- this fraction (0 = the given speed is used as it is). See
    /// [`crate::diagnosis::refined_shaft_hz`].
    pub speed_refine_range: f64,
    /// Ratio (second family score / best) above which the choice is ambiguous -> none.
    pub max_score_ratio: f64,
    /// Demodulation band choice (kurtogram unless the user fixes it).
    pub band: BandChoice,
    /// The part of the block, its newest samples, the fast kurtogram reads, in (0, 1]:
    /// 1 the whole block, every level (`bearing diagnose` plots it). Below 1 the
    /// kurtogram also stops at the deepest level that can hold the band (the band is
    /// the same, see `block::kurtogram_depth_for`). The monitor reads the
    /// samples new since its previous hop (hop / window, 0.5 by default): each sample
    /// informs one band choice, at under half the cost of a whole kurtogram per hop.
    #[serde(default = "whole_block")]
    pub kurtogram_newest_fraction: f64,
    /// Cepstral pre-whitening paths (M2, and M3 on the whitened signal).
    pub prewhiten: bool,
    /// ISO 10816-3 machine group and support for the zone.
    pub machine_group: MachineGroup,
    pub support: Support,
    /// Calibration gain: equivalent defect uses measured amplitude x gain against the
    /// model curve. `None`: the size is relative (`calibrated: false`).
    pub calibration_gain: Option<f64>,
    /// Calibrated equivalent defect size that counts as the error level [m].
    pub error_defect_m: f64,
}

fn whole_block() -> f64 {
    1.0
}

impl Default for AnalysisConfig {
    fn default() -> Self {
        AnalysisConfig {
            harmonics: 4,
            slip_min: 0.97,
            slip_max: 1.03,
            rolling_element_extra_slip: 0.0,
            false_alarm: 1e-3,
            line_halfwidth_bins: 1,
            floor_halfwidth_hz: 10.0,
            mains_hz: vec![50.0, 60.0],
            shaft_tolerance: 0.003,
            speed_refine_range: SPEED_REFINE_RANGE,
            max_score_ratio: 0.5,
            band: BandChoice::Kurtogram,
            kurtogram_newest_fraction: whole_block(),
            prewhiten: true,
            machine_group: MachineGroup::Medium,
            support: Support::Rigid,
            calibration_gain: None,
            error_defect_m: 0.5e-3,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Unit;

    #[test]
    fn units_parse_from_their_spellings_and_round_trip_through_the_symbol() {
        for unit in [Unit::G, Unit::MetersPerSecondSquared] {
            assert_eq!(Unit::parse(unit.symbol()), Some(unit));
        }
        assert_eq!(Unit::parse(" m/s2 "), Some(Unit::MetersPerSecondSquared));
        assert_eq!(Unit::parse("m/s²"), Some(Unit::MetersPerSecondSquared));
        for bad in ["", "G", "mm/s", "m/s", "gee"] {
            assert_eq!(Unit::parse(bad), None, "{bad:?}");
        }
        assert_eq!(Unit::G.to_m_s2(), 9.80665);
    }
}
