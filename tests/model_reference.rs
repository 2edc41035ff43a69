//! The model against reference numbers: Hertz stiffness, static deflection, the
//! article's BPFI lines and trends, the healthy bearing, full vs reduced.

use bearing_monitor::bearing::{Bearing, Catalog};
use bearing_monitor::dsp::refine_peak;
use bearing_monitor::model::{
    defect_amplitude_curve, expected_lines, simulate, static_deflection_m, ContactStiffness,
    DefectSpec, ModelConfig, ModelKind, Response,
};

const RA: [f64; 3] = [4.1135e-6, 4.6764e-6, 5.2853e-6];

fn bearing(id: &str) -> Bearing {
    Catalog::builtin().get(id).unwrap().clone()
}

/// Hamrock & Brewe written out independently: the deflection under a load Q,
/// delta = Fbar [ (9 / (2 Ebar R)) (Q / (pi kappa E'))^2 ]^(1/3); then K = Q / delta^1.5.
fn stiffness_from_deflection(d: f64, pitch: f64, f: f64, outer: bool) -> f64 {
    let (e, nu) = (208e9_f64, 0.3_f64);
    let e_prime = e / (1.0 - nu * nu); // two equal bodies
    let rx = if outer {
        d / 2.0 * (pitch + d) / pitch
    } else {
        d / 2.0 * (pitch - d) / pitch
    };
    let ry = f * d / (2.0 * f - 1.0);
    let r = rx * ry / (rx + ry);
    let alpha = ry / rx;
    let kappa = 1.0339 * alpha.powf(0.636);
    let e_bar = 1.0003 + 0.5968 / alpha;
    let f_bar = 1.5277 + 0.6023 * alpha.ln();
    let q = 137.0; // any load: Hertz is a power law
    let delta = f_bar
        * (9.0 / (2.0 * e_bar * r) * (q / (std::f64::consts::PI * kappa * e_prime)).powi(2)).cbrt();
    q / delta.powf(1.5)
}

#[test]
fn skf_6205_hertz_stiffness_matches_an_independent_evaluation_and_model_md() {
    let mut b = bearing("SKF-6205");
    for (f, k_tot_expected) in [(0.52, 9.4e9), (0.53, 8.1e9), (0.515, 1.05e10)] {
        b.conformity_inner = f;
        b.conformity_outer = f;
        let k = ContactStiffness::of(&b);
        let k_in = stiffness_from_deflection(b.ball_diameter_m, b.pitch_diameter_m, f, false);
        let k_out = stiffness_from_deflection(b.ball_diameter_m, b.pitch_diameter_m, f, true);
        assert!((k.inner / k_in - 1.0).abs() < 1e-9, "{} vs {k_in}", k.inner);
        assert!(
            (k.outer / k_out - 1.0).abs() < 1e-9,
            "{} vs {k_out}",
            k.outer
        );
        // Series of two power-law springs: equal load, deflections add.
        let q: f64 = 50.0;
        let delta = (q / k.inner).powf(2.0 / 3.0) + (q / k.outer).powf(2.0 / 3.0);
        assert!((q / delta.powf(1.5) / k.series - 1.0).abs() < 1e-9);
        assert!(
            (k.series / k_tot_expected - 1.0).abs() < 0.03,
            "f = {f}: K_tot {:.3e} vs {k_tot_expected:.3e}",
            k.series
        );
        if f == 0.52 {
            assert!((k.inner / 2.6e10 - 1.0).abs() < 0.03, "{:.3e}", k.inner);
            assert!((k.outer / 2.7e10 - 1.0).abs() < 0.03, "{:.3e}", k.outer);
        }
    }
}

#[test]
fn iso_16281_static_deflection() {
    let b = bearing("ISO-16281-EXAMPLE");
    let zero = static_deflection_m(&b, 0.0, 1000.0).unwrap();
    assert!((zero / 17.0e-6 - 1.0).abs() < 0.03, "{:.3} um", zero * 1e6);
    // "0.01 mm radial clearance" is the total radial play Pd: 5 um gap per ball.
    let play = static_deflection_m(&b, 10e-6, 1000.0).unwrap();
    assert!((play / 23.2e-6 - 1.0).abs() < 0.03, "{:.3} um", play * 1e6);
}

fn article_run(rpm: f64, ra: Option<f64>, model: ModelKind, duration_s: f64) -> Response {
    let mut c = ModelConfig::at(rpm, 50.0);
    c.model = model;
    c.defect = ra.map(DefectSpec::with_amplitude);
    c.output.duration_s = duration_s;
    simulate(&bearing("DFM-85"), &c).unwrap()
}

/// Strongest line within +-5 % of `hz`, read between bins.
fn line_near(r: &Response, hz: f64) -> (f64, f64) {
    let p = refine_peak(r.signals.measured(), r.sample_rate_hz, 0.95 * hz, 1.05 * hz).unwrap();
    (p.hz, p.amplitude)
}

fn bpfi_amplitude(r: &Response) -> f64 {
    let f = r.frequencies;
    let lines = expected_lines(
        r.signals.measured(),
        r.sample_rate_hz,
        f.bpfi_hz,
        f.shaft_hz,
        1,
        0,
    )
    .unwrap();
    assert_eq!(lines[0].name, "1xBPFI");
    lines[0].amplitude
}

#[test]
fn dfm85_strongest_line_near_bpfi_is_within_half_a_percent_and_grows_with_speed() {
    let mut amplitudes = Vec::new();
    for rpm in [300.0, 600.0, 900.0, 1200.0] {
        // At least ~12 shaft turns so the +-f_r sidebands are resolved.
        let r = article_run(
            rpm,
            Some(RA[1]),
            ModelKind::Full,
            (12.0 * 60.0 / rpm).max(0.5),
        );
        let bpfi = r.frequencies.bpfi_hz;
        let (hz, amp) = line_near(&r, bpfi);
        assert!(
            ((hz - bpfi) / bpfi).abs() < 0.005,
            "{rpm} r/min: line at {hz:.3} Hz, kinematic BPFI {bpfi:.3} Hz"
        );
        amplitudes.push((rpm, amp, bpfi_amplitude(&r)));
    }
    eprintln!("(rpm, strongest near BPFI, 1xBPFI) = {amplitudes:?}");
    // The article: the BPFI amplitude grows from 300 to 900 r/min.
    assert!(amplitudes[0].2 < amplitudes[1].2 && amplitudes[1].2 < amplitudes[2].2);
}

#[test]
fn dfm85_bpfi_amplitude_grows_with_defect_size() {
    // The curve the diagnosis inverts: 1 x BPFI against Ra at 900 r/min, 50 N.
    let curve = defect_amplitude_curve(&bearing("DFM-85"), 900.0, 50.0, &RA).unwrap();
    eprintln!("1xBPFI at Ra1..Ra3: {curve:?}");
    assert_eq!(curve.len(), 3);
    assert!(curve.iter().zip(RA).all(|(p, ra)| p.0 == ra));
    assert!(
        curve[0].1 < curve[1].1 && curve[1].1 < curve[2].1,
        "{curve:?}"
    );
}

#[test]
fn healthy_bearing_shows_bpfo_and_no_bpfi_and_both_models_agree() {
    let full = article_run(900.0, None, ModelKind::Full, 1.0);
    let reduced = article_run(900.0, None, ModelKind::Reduced, 1.0);
    let f = full.frequencies;
    let mut bpfo_hz = Vec::new();
    for r in [&full, &reduced] {
        let (hz, bpfo) = line_near(r, f.bpfo_hz);
        let at_bpfi = bpfi_amplitude(r);
        assert!(
            ((hz - f.bpfo_hz) / f.bpfo_hz).abs() < 0.002,
            "BPFO line at {hz}"
        );
        // Stated ratio: the varying-compliance line is > 20x anything at BPFI.
        assert!(
            at_bpfi < bpfo / 20.0,
            "BPFI {at_bpfi:.3e} vs BPFO {bpfo:.3e}"
        );
        bpfo_hz.push(hz);
    }
    assert!(
        (bpfo_hz[0] - bpfo_hz[1]).abs() < 0.001 * f.bpfo_hz,
        "{bpfo_hz:?}"
    );
}

#[test]
fn full_and_reduced_models_agree_on_the_defect_lines_at_low_speed() {
    let full = article_run(300.0, Some(RA[1]), ModelKind::Full, 2.0);
    let reduced = article_run(300.0, Some(RA[1]), ModelKind::Reduced, 2.0);
    let f = full.frequencies;
    let read = |r: &Response| {
        expected_lines(
            r.signals.measured(),
            r.sample_rate_hz,
            f.bpfi_hz,
            f.shaft_hz,
            6,
            2,
        )
        .unwrap()
    };
    let (a_lines, b_lines) = (read(&full), read(&reduced));
    let strongest = a_lines.iter().map(|l| l.amplitude).fold(0.0, f64::max);
    let mut compared = 0;
    for (a, b) in a_lines.iter().zip(b_lines.iter()) {
        assert_eq!(a.name, b.name);
        // Lines that carry the signal (>= 5 % of the strongest); the weak ones are
        // leakage-level and depend on the impact details.
        if a.amplitude < 0.05 * strongest {
            continue;
        }
        compared += 1;
        assert!(
            (a.measured_hz - b.measured_hz).abs() < 0.002 * a.hz,
            "{a:?} vs {b:?}"
        );
        // At 300 r/min ball inertia hardly matters: amplitudes within 10 %.
        assert!(
            (a.amplitude / b.amplitude - 1.0).abs() < 0.1,
            "{a:?} vs {b:?}"
        );
    }
    eprintln!("{compared} strong lines agree");
    assert!(compared >= 2, "only {compared} strong lines");
}
