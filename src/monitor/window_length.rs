//! How long a channel's analysis window is for its bearing.
//!
//! A window of T seconds has bins 1/T Hz apart. On some bearings a race family's lines
//! lie close to shaft harmonics: on the SKF 6203 (CWRU fan end) BPFO = 3.053 f_r and
//! BPFI = 4.947 f_r, both 0.053 f_r (1.6 Hz at 1800 r/min) from a shaft harmonic. At 1 s
//! windows they share the shaft lines' skirts and the accumulated evidence named inner
//! race on ball and outer-race records that the whole record (0.1 Hz bins) does not
//! (docs/diagnosis-evaluation.md, "Session 11"). So the shortest window is lengthened,
//! to a whole number of hops and at most the longest window, until BPFO and BPFI each
//! lie [`RESOLVED_BINS`] bins from the nearest shaft harmonic. Bearings whose race lines
//! are well clear of the shaft harmonics (SKF 6205: 0.415 f_r; MFPT: 0.245 f_r) keep the
//! shortest window.
//!
//! The speed is the reference speed the node is given (nominal_rpm), else
//! [`REFERENCE_RPM`]: the window is chosen once, not from hop to hop, because the
//! evidence accumulated over hops needs one bin step.

use crate::bearing::{Bearing, FaultOrders};

/// Bins a race family's fundamental must lie from the nearest shaft harmonic (measured
/// on the fan-end dev set: 2.4 bins (1.5 s) left 3 records apart from the whole-record
/// diagnosis, 3.2 bins (2 s) 2, 4 bins (2.5 s) 4, because longer windows average fewer
/// spectra in a record and see the other bearing's weak lines).
pub const RESOLVED_BINS: f64 = 3.0;

/// Speed at which the window is chosen when no nominal speed is given [r/min]: a
/// four-pole motor on 60 Hz mains.
pub const REFERENCE_RPM: f64 = 1800.0;

/// The window lengths a channel may use [s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowLimits {
    /// Shortest window (the window of a bearing whose lines are clear) [s].
    pub shortest_s: f64,
    /// Longest window [s] (at most this long however close the lines; below
    /// `shortest_s`: the shortest).
    pub longest_s: f64,
    /// Time between hops [s]: a lengthened window is a whole number of hops.
    pub hop_s: f64,
}

/// Distance of `order` to the nearest shaft harmonic (integer order >= 1), in orders.
fn distance_to_shaft_harmonic(order: f64) -> f64 {
    let nearest = order.round().max(1.0);
    (order - nearest).abs()
}

/// The analysis window for `bearing` at `rpm` (see the module documentation) [s].
pub fn analysis_window_s(bearing: &Bearing, rpm: f64, limits: WindowLimits) -> f64 {
    let shortest = limits.shortest_s;
    let longest = limits.longest_s.max(shortest);
    let orders = FaultOrders::of(bearing);
    let gap_hz =
        distance_to_shaft_harmonic(orders.bpfo).min(distance_to_shaft_harmonic(orders.bpfi)) * rpm
            / 60.0;
    if !(gap_hz > 0.0 && gap_hz.is_finite()) {
        return shortest;
    }
    let needed = RESOLVED_BINS / gap_hz;
    if needed <= shortest {
        return shortest;
    }
    let hops = if limits.hop_s > 0.0 {
        (needed / limits.hop_s).ceil() * limits.hop_s
    } else {
        needed
    };
    hops.clamp(shortest, longest)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bearing::Catalog;

    const LIMITS: WindowLimits = WindowLimits {
        shortest_s: 1.0,
        longest_s: 2.0,
        hop_s: 0.5,
    };

    fn window(id: &str, rpm: f64, limits: WindowLimits) -> f64 {
        analysis_window_s(Catalog::builtin().get(id).unwrap(), rpm, limits)
    }

    #[test]
    fn clear_lines_keep_the_shortest_window_and_close_ones_lengthen_it() {
        for id in ["SKF-6205", "MFPT", "DFM-85"] {
            assert_eq!(window(id, 1800.0, LIMITS), 1.0, "{id}");
        }
        // 6203: 0.053 f_r = 1.59 Hz at 1800 r/min: 3 bins need 1.89 s -> 4 hops
        assert_eq!(window("SKF-6203", 1800.0, LIMITS), 2.0);
        let longer = WindowLimits {
            longest_s: 10.0,
            ..LIMITS
        };
        assert_eq!(window("SKF-6203", 1800.0, longer), 2.0);
        // half the speed: half the gap in Hz, twice the window
        assert_eq!(window("SKF-6203", 900.0, longer), 4.0);
        // at most the longest, never below the shortest
        assert_eq!(window("SKF-6203", 300.0, LIMITS), 2.0);
        let inverted = WindowLimits {
            longest_s: 0.5,
            ..LIMITS
        };
        assert_eq!(window("SKF-6203", 1800.0, inverted), 1.0);
        // the 6205 at a crawl needs more than a second too: 0.415 f_r at 120 r/min
        assert!(window("SKF-6205", 120.0, longer) > 3.0);
        assert_eq!(window("SKF-6205", f64::NAN, LIMITS), 1.0);
    }

    #[test]
    fn the_distance_counts_from_the_first_harmonic_up() {
        assert!((distance_to_shaft_harmonic(3.053) - 0.053).abs() < 1e-12);
        assert!((distance_to_shaft_harmonic(4.947) - 0.053).abs() < 1e-12);
        assert!((distance_to_shaft_harmonic(0.4) - 0.6).abs() < 1e-12);
    }
}
