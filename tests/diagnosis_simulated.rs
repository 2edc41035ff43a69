//! The diagnosis on signals from the project's own defect model (issue 3): a simulated
//! inner-race defect seen through the housing and sensor noise is diagnosed as inner
//! race; the healthy bearing as none. One chain: `model::simulate` -> `diagnosis::analyze`.
//! The defect is found through both models, each with its default integrator. The healthy
//! case uses the reduced model: its noise-free housing signal is tiny, so numerical noise
//! of a too loose integrator shows up here first (10x looser than the default did). The
//! full model's noise-free healthy signal carries the ball-pass (BPFO) varying compliance
//! excited through the ball modes, which the envelope reads as outer race, as it would on
//! a real noise-free sensor: no "none" to expect there.

use bearing_monitor::bearing::Catalog;
use bearing_monitor::diagnosis::{analyze, AnalysisConfig, Diagnosis, Fault, Unit};
use bearing_monitor::model::{simulate, DefectSpec, HousingParams, ModelConfig, ModelKind};

fn sensor_signal(
    model: ModelKind,
    bearing_id: &str,
    rpm: f64,
    load_n: f64,
    defect_um: f64,
) -> (Vec<f64>, f64) {
    let bearing = Catalog::builtin().get(bearing_id).unwrap();
    let mut config = ModelConfig::at(rpm, load_n);
    config.model = model;
    config.housing = Some(HousingParams::default());
    config.defect = (defect_um > 0.0).then(|| DefectSpec::with_amplitude(defect_um * 1e-6));
    config.output.sample_rate_hz = 12_000.0;
    config.output.duration_s = 2.0;
    let response = simulate(bearing, &config).unwrap();
    (
        response.signals.measured().to_vec(),
        response.sample_rate_hz,
    )
}

fn diagnose(bearing_id: &str, rpm: f64, signal: &[f64], fs: f64) -> Diagnosis {
    let bearing = Catalog::builtin().get(bearing_id).unwrap();
    let d = analyze(
        signal,
        fs,
        Unit::MetersPerSecondSquared,
        rpm / 60.0,
        bearing,
        &AnalysisConfig::default(),
        None,
    )
    .unwrap();
    let paths: Vec<String> = d
        .paths
        .iter()
        .map(|p| format!("{} {:?}", p.name, p.verdict.fault))
        .collect();
    eprintln!(
        "{bearing_id} {rpm} r/min: {:?} confidence {:.2} ({}) paths {paths:?}",
        d.fault, d.confidence, d.reason
    );
    d
}

/// SKF-6205: all three paths name inner race. DFM-85 (the article's bearing, 50 N): the
/// raw-signal path names inner race, but in the prewhitened and kurtogram-band paths the
/// inner-race family leads the next one by only ~2x (score ratio 0.45-0.55 against the
/// 0.5 limit), and which side of the limit it falls moves with a 1e-8 relative change of
/// the defect size or with the tolerance (measured: the defect's contact losses make the
/// response sensitive), so the whole verdict may be inner race or an honest none, never
/// another family.
#[test]
fn simulated_inner_race_defect_is_diagnosed_as_inner_race() {
    for model in [ModelKind::Reduced, ModelKind::Full] {
        let (x, fs) = sensor_signal(model, "SKF-6205", 1797.0, 200.0, 5.0);
        let d = diagnose("SKF-6205", 1797.0, &x, fs);
        assert_eq!(d.fault, Fault::InnerRace, "{model:?} model, SKF-6205");
        let (x, fs) = sensor_signal(model, "DFM-85", 900.0, 50.0, 5.0);
        let d = diagnose("DFM-85", 900.0, &x, fs);
        assert!(
            matches!(d.fault, Fault::InnerRace | Fault::None),
            "{model:?} model, DFM-85: {:?}",
            d.fault
        );
        assert_eq!(d.paths[0].name, "M1 raw");
        assert_eq!(
            d.paths[0].verdict.fault,
            Fault::InnerRace,
            "{model:?} model, DFM-85 raw path"
        );
    }
}

#[test]
fn simulated_healthy_bearing_is_none() {
    for (id, rpm, load) in [("SKF-6205", 1797.0, 200.0), ("DFM-85", 900.0, 50.0)] {
        let (x, fs) = sensor_signal(ModelKind::Reduced, id, rpm, load, 0.0);
        assert_eq!(
            diagnose(id, rpm, &x, fs).fault,
            Fault::None,
            "{id} at {rpm} r/min"
        );
    }
}

/// The bearing_sim node's signal (its defaults with the demo's 5 um defect: 50 N, 25.6
/// kHz, 2 m/s^2 noise), 4 s of it. With the node's cage slip jitter (1 % RMS) every path
/// names inner race, the pre-whitened ones included: the impacts jitter, as a real
/// bearing's do, so cepstral pre-whitening leaves them in. Without it the impacts are
/// perfectly periodic, a comb of discrete tones, which pre-whitening removes: then the
/// pre-whitened path sees nothing (measured: on 10 s neither does the kurtogram band,
/// and the diagnosis, rightly not trusting the raw path alone, is `none`).
/// `duration_s` of the bearing_sim node's signal with its defaults but for `settings`,
/// diagnosed.
fn diagnose_sim(
    settings: bearing_monitor::ros::sim_node::params::SimSettings,
    duration_s: f64,
) -> Diagnosis {
    use bearing_monitor::ros::sim_node::shaft::simulate_along;
    use bearing_monitor::ros::sim_node::{model_config, shaft_for};
    let s = settings;
    let bearing = Catalog::builtin().get(&s.bearing).unwrap();
    let batches = (duration_s * s.sample_rate) as usize / s.batch_size;
    let x: Vec<f64> = simulate_along(
        bearing,
        &model_config(&s),
        shaft_for(&s).unwrap(),
        (s.batch_size, batches),
        |_| s.rpm,
    )
    .unwrap()
    .into_iter()
    .flat_map(|(samples, _)| samples)
    .collect();
    diagnose(&s.bearing, s.rpm, &x, s.sample_rate)
}

#[test]
fn the_simulators_cage_slip_jitter_makes_the_impacts_survive_pre_whitening() {
    use bearing_monitor::ros::sim_node::params::SimSettings;
    let run = |jitter: f64| {
        let s = SimSettings {
            defect_um: 5.0,
            cage_slip_jitter: jitter,
            ..SimSettings::default()
        };
        diagnose_sim(s, 4.0)
    };
    let jittered = run(0.01);
    assert_eq!(jittered.fault, Fault::InnerRace);
    assert!(
        jittered
            .paths
            .iter()
            .all(|p| p.verdict.fault == Fault::InnerRace),
        "every path"
    );
    let periodic = run(0.0);
    assert_eq!(periodic.paths[0].verdict.fault, Fault::InnerRace);
    assert_eq!(periodic.paths[1].name, "M2 prewhitened");
    assert_eq!(periodic.paths[1].verdict.fault, Fault::None);
}

/// A defect on a ball (`defect_site: ball`, 10 um, the node's defaults otherwise: 50 N,
/// 1 % cage slip), 4 s: the patch strikes a race twice per spin turn (2 x BSF) and the
/// cage carries it through the load zone (FTF sidebands). Named ball, on every path, and
/// no path names a race fault.
#[test]
fn a_simulated_ball_defect_is_named_ball() {
    use bearing_monitor::model::DefectSite;
    use bearing_monitor::ros::sim_node::params::SimSettings;
    let d = diagnose_sim(
        SimSettings {
            defect_um: 10.0,
            defect_site: DefectSite::Ball,
            ..SimSettings::default()
        },
        4.0,
    );
    assert_eq!(d.fault, Fault::Ball);
    assert!(
        d.paths.iter().all(|p| p.verdict.fault == Fault::Ball),
        "every path"
    );
}
