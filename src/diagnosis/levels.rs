//! Overall vibration levels and the ISO 10816-3 zone.
//!
//! Zone boundaries (velocity RMS 10-1000 Hz, mm/s), from ISO 10816-3 Table A.1/A.2:
//!
//! | group | support | A/B | B/C | C/D |
//! |---|---|---|---|---|
//! | 2 (medium) | rigid | 1.4 | 2.8 | 4.5 |
//! | 2 (medium) | flexible | 2.3 | 4.5 | 7.1 |
//! | 1 (large) | rigid | 2.3 | 4.5 | 7.1 |
//! | 1 (large) | flexible | 3.5 | 7.1 | 11.0 |

use super::config::{MachineGroup, Support};
use serde::Serialize;

/// ISO 10816-3 evaluation zone.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub enum IsoZone {
    /// Newly commissioned machines.
    A,
    /// Unrestricted long-term operation.
    B,
    /// Restricted operation only.
    C,
    /// Damage likely.
    D,
}

/// The A/B, B/C and C/D boundaries [mm/s] for a machine group and support.
pub fn iso_boundaries_mm_s(group: MachineGroup, support: Support) -> [f64; 3] {
    match (group, support) {
        (MachineGroup::Medium, Support::Rigid) => [1.4, 2.8, 4.5],
        (MachineGroup::Medium, Support::Flexible) => [2.3, 4.5, 7.1],
        (MachineGroup::Large, Support::Rigid) => [2.3, 4.5, 7.1],
        (MachineGroup::Large, Support::Flexible) => [3.5, 7.1, 11.0],
    }
}

/// The zone of a velocity RMS [mm/s] (a boundary value belongs to the upper zone).
pub fn iso_zone(velocity_rms_mm_s: f64, group: MachineGroup, support: Support) -> IsoZone {
    let [ab, bc, cd] = iso_boundaries_mm_s(group, support);
    if velocity_rms_mm_s >= cd {
        IsoZone::D
    } else if velocity_rms_mm_s >= bc {
        IsoZone::C
    } else if velocity_rms_mm_s >= ab {
        IsoZone::B
    } else {
        IsoZone::A
    }
}

/// Position 0-1 of a velocity on the ISO scale: zone A maps to [0, 0.25), B to
/// [0.25, 0.5), C to [0.5, 0.75), D to [0.75, 1] (1 at twice the C/D boundary),
/// linear inside each zone.
pub fn iso_index(velocity_rms_mm_s: f64, group: MachineGroup, support: Support) -> f64 {
    let [ab, bc, cd] = iso_boundaries_mm_s(group, support);
    let v = velocity_rms_mm_s.max(0.0);
    let pieces = [(0.0, ab), (ab, bc), (bc, cd), (cd, 2.0 * cd)];
    for (i, (lo, hi)) in pieces.iter().enumerate() {
        if v < *hi {
            return 0.25 * (i as f64 + (v - lo) / (hi - lo));
        }
    }
    1.0
}

/// Overall levels of the (acceleration) signal.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OverallLevels {
    /// Acceleration RMS [m/s^2] (mean removed).
    pub acceleration_rms_m_s2: f64,
    /// Velocity RMS 10-1000 Hz [mm/s].
    pub velocity_rms_mm_s: f64,
    /// Peak / RMS of the acceleration.
    pub crest_factor: f64,
    /// Fourth standardised moment (3 for Gaussian).
    pub kurtosis: f64,
    pub iso_zone: IsoZone,
    /// ISO boundaries used [mm/s].
    pub iso_boundaries_mm_s: [f64; 3],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zones_follow_the_standard_boundaries() {
        let (m, r) = (MachineGroup::Medium, Support::Rigid);
        assert_eq!(iso_zone(1.0, m, r), IsoZone::A);
        assert_eq!(iso_zone(1.4, m, r), IsoZone::B);
        assert_eq!(iso_zone(3.0, m, r), IsoZone::C);
        assert_eq!(iso_zone(4.6, m, r), IsoZone::D);
        assert_eq!(
            iso_zone(4.6, MachineGroup::Large, Support::Flexible),
            IsoZone::B
        );
        assert_eq!(
            iso_zone(11.0, MachineGroup::Large, Support::Flexible),
            IsoZone::D
        );
    }

    #[test]
    fn iso_index_is_monotone_and_matches_zones() {
        let (g, s) = (MachineGroup::Medium, Support::Flexible);
        let mut last = -1.0;
        for i in 0..200 {
            let v = 0.1 * i as f64;
            let x = iso_index(v, g, s);
            assert!(x >= last && (0.0..=1.0).contains(&x));
            last = x;
            let zone = iso_zone(v, g, s);
            let expected = match zone {
                IsoZone::A => 0.0..0.25,
                IsoZone::B => 0.25..0.5,
                IsoZone::C => 0.5..0.75,
                IsoZone::D => 0.75..1.01,
            };
            assert!(expected.contains(&x), "{v} {zone:?} {x}");
        }
    }
}
