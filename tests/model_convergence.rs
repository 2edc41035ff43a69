//! Numerical convergence of the defect model (DFM-85, 900 r/min, 50 N, Ra2): the
//! 1 x BPFI amplitude must not depend on the step (RK4) or tolerance (DOPRI5), and the
//! article's 1e-3 s step must be shown to be wrong.

use bearing_monitor::bearing::Catalog;
use bearing_monitor::model::{
    expected_lines, simulate, DefectSpec, IntegrateError, IntegratorConfig, ModelConfig,
    ModelError, ModelKind,
};

fn config(model: ModelKind, integrator: IntegratorConfig) -> ModelConfig {
    let mut c = ModelConfig::at(900.0, 50.0);
    c.model = model;
    c.defect = Some(DefectSpec::with_amplitude(4.6764e-6));
    c.integrator = integrator;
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

fn dopri(rtol: f64, atol_position_m: f64) -> IntegratorConfig {
    IntegratorConfig::Dopri5 {
        rtol,
        atol_position_m,
        max_step_s: 2e-4,
    }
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
fn full_model_dopri5_tenfold_tolerance_changes_1x_bpfi_by_less_than_1_percent() {
    let default = match ModelConfig::default().integrator {
        IntegratorConfig::Dopri5 {
            rtol,
            atol_position_m,
            ..
        } => (rtol, atol_position_m),
        IntegratorConfig::Rk4 { .. } => panic!("the default integrator is DOPRI5"),
    };
    let base = bpfi_amplitude(&config(ModelKind::Full, dopri(default.0, default.1)));
    let tight = bpfi_amplitude(&config(
        ModelKind::Full,
        dopri(default.0 / 10.0, default.1 / 10.0),
    ));
    // And it agrees with a fine fixed-step solution.
    let rk4 = bpfi_amplitude(&config(
        ModelKind::Full,
        IntegratorConfig::Rk4 { step_s: 1e-6 },
    ));
    eprintln!(
        "DOPRI5 default {base:.6e}, 10x tighter {tight:.6e} ({:.3} %), RK4 1e-6 {rk4:.6e} ({:.3} %)",
        100.0 * rel(base, tight),
        100.0 * rel(base, rk4)
    );
    assert!(rel(base, tight) < 0.01);
    assert!(rel(base, rk4) < 0.01);
}

#[test]
fn reduced_model_converges_with_both_integrators() {
    let base = bpfi_amplitude(&config(ModelKind::Reduced, dopri(1e-6, 1e-11)));
    let tight = bpfi_amplitude(&config(ModelKind::Reduced, dopri(1e-7, 1e-12)));
    let rk4 = bpfi_amplitude(&config(
        ModelKind::Reduced,
        IntegratorConfig::Rk4 { step_s: 2e-6 },
    ));
    eprintln!("reduced: DOPRI5 {base:.6e}, tighter {tight:.6e}, RK4 2e-6 {rk4:.6e}");
    assert!(rel(base, tight) < 0.01 && rel(base, rk4) < 0.01);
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
