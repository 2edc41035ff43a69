//! Numerical convergence of the defect model (DFM-85, 900 r/min, 50 N, Ra2): the
//! 1 x BPFI amplitude must not depend on the step (RK4) or on the tolerance of each
//! model's default adaptive method (params/model.yaml `integrator_defaults`), and the
//! article's 1e-3 s step must be shown to be wrong.

use bearing_monitor::bearing::Catalog;
use bearing_monitor::model::{
    expected_lines, simulate, DefectSpec, IntegrateError, IntegratorConfig, ModelConfig,
    ModelError, ModelKind, StepControl,
};

fn config(model: ModelKind, integrator: IntegratorConfig) -> ModelConfig {
    let mut c = ModelConfig::at(900.0, 50.0);
    c.model = model;
    c.defect = Some(DefectSpec::with_amplitude(4.6764e-6));
    c.integrator = Some(integrator);
    // 0.5 s: 7.5 shaft turns, sidebands 7.5 bins from the line.
    c.output.duration_s = 0.5;
    c
}

fn bpfi_amplitude(c: &ModelConfig) -> f64 {
    let r = simulate(Catalog::builtin().get("DFM-85").unwrap(), c).unwrap();
    let f = r.frequencies;
    expected_lines(
        r.signals.measured(),
        r.sample_rate_hz,
        f.bpfi_hz,
        f.shaft_hz,
        1,
        0,
    )
    .unwrap()[0]
        .amplitude
}

/// `method` with both tolerances divided by `factor`.
fn tighter(method: IntegratorConfig, factor: f64) -> IntegratorConfig {
    let tighten = |c: StepControl| StepControl {
        rtol: c.rtol / factor,
        atol_position_m: c.atol_position_m / factor,
        ..c
    };
    match method {
        IntegratorConfig::Dopri5(c) => IntegratorConfig::Dopri5(tighten(c)),
        IntegratorConfig::Rk43(c) => IntegratorConfig::Rk43(tighten(c)),
        IntegratorConfig::Rk4 { .. } => panic!("the model defaults are adaptive"),
    }
}

/// The default method of `model`, 10x tighter, and a fine fixed-step RK4 solution
/// agree on the 1 x BPFI amplitude within 1 %.
fn default_method_converges(model: ModelKind, rk4_step_s: f64) {
    let default = IntegratorConfig::default_for(model);
    let base = bpfi_amplitude(&config(model, default));
    let tight = bpfi_amplitude(&config(model, tighter(default, 10.0)));
    let rk4 = bpfi_amplitude(&config(model, IntegratorConfig::Rk4 { step_s: rk4_step_s }));
    eprintln!(
        "{model:?} model, {default:?}: {base:.6e}, 10x tighter {tight:.6e} ({:.3} %), \
         RK4 {rk4_step_s:e} s {rk4:.6e} ({:.3} %)",
        100.0 * rel(base, tight),
        100.0 * rel(base, rk4)
    );
    assert!(rel(base, tight) < 0.01);
    assert!(rel(base, rk4) < 0.01);
}

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

#[test]
fn full_model_rk4_halving_the_step_changes_1x_bpfi_by_less_than_1_percent() {
    let coarse = bpfi_amplitude(&config(
        ModelKind::Full,
        IntegratorConfig::Rk4 { step_s: 2e-6 },
    ));
    let fine = bpfi_amplitude(&config(
        ModelKind::Full,
        IntegratorConfig::Rk4 { step_s: 1e-6 },
    ));
    eprintln!(
        "RK4 2e-6: {coarse:.6e}, 1e-6: {fine:.6e}, change {:.3} %",
        100.0 * rel(coarse, fine)
    );
    assert!(rel(coarse, fine) < 0.01);
}

#[test]
fn full_model_default_method_converges() {
    default_method_converges(ModelKind::Full, 1e-6);
}

#[test]
fn reduced_model_default_method_converges() {
    default_method_converges(ModelKind::Reduced, 2e-6);
}

#[test]
fn full_model_dopri5_at_its_tolerances_agrees_with_rk4() {
    // The other adaptive method, at its documented tolerances, on the same case.
    let dopri5 =
        IntegratorConfig::default_step_control(|d| matches!(d, IntegratorConfig::Dopri5(_)))
            .map(IntegratorConfig::Dopri5)
            .expect("a dopri5 default");
    let base = bpfi_amplitude(&config(ModelKind::Full, dopri5));
    let rk4 = bpfi_amplitude(&config(
        ModelKind::Full,
        IntegratorConfig::Rk4 { step_s: 1e-6 },
    ));
    eprintln!("full model, DOPRI5 {base:.6e}, RK4 1e-6 s {rk4:.6e}");
    assert!(rel(base, rk4) < 0.01);
}

#[test]
fn the_articles_1ms_step_diverges() {
    // The article's RK4 step of 1e-3 s (output at 1 kHz so the step is not shortened).
    for model in [ModelKind::Full, ModelKind::Reduced] {
        let mut c = config(model, IntegratorConfig::Rk4 { step_s: 1e-3 });
        c.output.sample_rate_hz = 1000.0;
        let err = simulate(Catalog::builtin().get("DFM-85").unwrap(), &c).unwrap_err();
        match err {
            ModelError::Integration(IntegrateError::Diverged { t_s }) => {
                eprintln!("{model:?} model, h = 1e-3 s: diverged at t = {t_s:.4} s");
                assert!(t_s < 0.1, "{t_s}");
            }
            e => panic!("expected divergence, got {e}"),
        }
    }
}
