//! No analysis fails on a valid input: over sample rates, shaft speeds and the catalog's
//! bearings, with a resonance anywhere up to Nyquist (where the kurtogram's top cell
//! once rounded past fs/2 and failed a third of a healthy bag's hops), `analyze` returns
//! a diagnosis whenever the rate passes its documented lower limit.

use bearing_monitor::bearing::{Catalog, FaultOrders};
use bearing_monitor::diagnosis::{analyze, AnalysisConfig, Unit};
use bearing_monitor::dsp::synthetic::{impulse_train_resonance, sum, white_noise};
use proptest::prelude::*;

/// The lowest rate `analyze` accepts for `orders` at `shaft_hz`: 8 x the 2nd harmonic of
/// the fastest family at the largest slip (its `SampleRateTooLow` rule).
fn lowest_fs(orders: &FaultOrders, shaft_hz: f64, config: &AnalysisConfig) -> f64 {
    let fastest = orders
        .bpfi
        .max(orders.bpfo)
        .max(2.0 * orders.bsf)
        .max(orders.ftf);
    16.0 * fastest * shaft_hz * config.slip_max
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]
    #[test]
    fn no_analysis_fails_on_a_valid_input(
        bearing_pick in 0usize..64,
        rpm in 120.0f64..6000.0,
        fs_pick in 0usize..6,
        fs_above in 1.0f64..4.0,
        window_s in 0.5f64..2.0,
        resonance_at in 0.05f64..0.5,
        impulse_rate_order in 0.5f64..9.0,
        impulse_amplitude in 0.0f64..20.0,
        seed in 0u64..1000,
    ) {
        let catalog = Catalog::builtin();
        let ids: Vec<&str> = catalog.ids().collect();
        let bearing = catalog.get(ids[bearing_pick % ids.len()]).unwrap();
        let config = AnalysisConfig::default();
        let shaft_hz = rpm / 60.0;
        let lowest = lowest_fs(&FaultOrders::of(bearing), shaft_hz, &config);
        // the usual acquisition rates, or any rate above the lowest accepted one
        let fs = [12_000.0, 25_600.0, 48_000.0, 51_200.0, 20_000.0, lowest * fs_above][fs_pick];
        prop_assume!(fs > lowest * 1.001);
        let n = ((window_s * fs) as usize).max(2048);
        let noise = white_noise(n, 1.0, seed);
        let resonance_hz = resonance_at * fs;
        let impulses = impulse_train_resonance(
            n,
            fs,
            impulse_rate_order * shaft_hz,
            resonance_hz,
            0.05,
            impulse_amplitude,
        );
        let signal = sum(&[&noise, &impulses]);
        let result = analyze(&signal, fs, Unit::MetersPerSecondSquared, shaft_hz, bearing, &config, None);
        prop_assert!(
            result.is_ok(),
            "{} at {rpm:.1} r/min, fs {fs} Hz, {n} samples, resonance {resonance_hz:.0} Hz: {:?}",
            bearing.id,
            result.err()
        );
        let d = result.unwrap();
        for path in &d.paths {
            let [low, high] = path.band_hz;
            prop_assert!(0.0 <= low && low < high && high <= fs / 2.0, "{}: {low}..{high}", path.name);
        }
    }
}
