use super::*;
use crate::bearing::Catalog;
use crate::model::ModelKind;

#[test]
fn a_new_defect_takes_effect_at_the_same_instant() {
    // The right-hand side memoises its time-only terms (angles, defect depth) per
    // time: changing the defect must not reuse the old depth at that time.
    let b = Catalog::builtin().get("DFM-85").unwrap();
    let healthy = Simulation::new(b, &ModelConfig::at(900.0, 50.0)).unwrap();
    let mut c = ModelConfig::at(900.0, 50.0);
    c.defect = Some(DefectSpec::with_amplitude(5e-6));
    let mut sim = Simulation::new(b, &c).unwrap();
    let y = sim.state().to_vec();
    let (mut with, mut without) = (vec![0.0; y.len()], vec![0.0; y.len()]);
    let close = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= 1e-9 * x.abs().max(y.abs()).max(1e-12))
    };
    // A time at which a ball is on the defect: the two models differ there.
    let t = (0..2000)
        .map(|i| f64::from(i) * 1e-4)
        .find(|&t| {
            sim.dynamics().rhs(t, &y, &mut with);
            healthy.dynamics().rhs(t, &y, &mut without);
            !close(&with, &without)
        })
        .expect("a ball reaches the defect within 0.2 s");
    sim.dynamics().rhs(t, &y, &mut with);
    sim.set_defect(None).unwrap();
    sim.dynamics().rhs(t, &y, &mut with);
    healthy.dynamics().rhs(t, &y, &mut without);
    assert!(close(&with, &without), "{with:?} vs {without:?}");
}

fn short_run(model: ModelKind, contact_loads: bool) -> Signals {
    let b = Catalog::builtin().get("DFM-85").unwrap();
    let mut c = ModelConfig::at(900.0, 50.0);
    c.model = model;
    c.defect = Some(DefectSpec::with_amplitude(5e-6));
    c.output.duration_s = 0.05;
    c.output.contact_loads = contact_loads;
    simulate(b, &c).unwrap().signals
}

#[test]
fn contact_loads_are_recorded_on_request_only_and_change_no_acceleration() {
    for model in [ModelKind::Reduced, ModelKind::Full] {
        let plain = short_run(model, false);
        let loads = short_run(model, true);
        assert!(plain.inner_force_n.is_empty() && plain.max_ball_load_n.is_empty());
        assert_eq!(loads.inner_force_n.len(), loads.len());
        assert_eq!(loads.max_ball_load_n.len(), loads.len());
        assert_eq!(plain.accel_y_m_s2, loads.accel_y_m_s2, "{model:?}");
        assert_eq!(plain.accel_x_m_s2, loads.accel_x_m_s2, "{model:?}");
        // The loads' vector sum carries the 50 N: their scalar sum is at least that
        // on average, and the largest single load is part of it.
        let mean = loads.inner_force_n.iter().sum::<f64>() / loads.len() as f64;
        assert!(mean > 50.0 && mean < 500.0, "{model:?}: mean {mean}");
        let mut each = loads.inner_force_n.iter().zip(&loads.max_ball_load_n);
        assert!(
            each.all(|(total, max)| *max >= 0.0 && max <= total),
            "{model:?}"
        );
    }
}

#[test]
fn dopri5_output_accelerations_match_the_right_hand_side() {
    // The reduced model's accelerations come from DOPRI5's continuous extension:
    // they agree with f evaluated at the interpolated state.
    let b = Catalog::builtin().get("SKF-6205").unwrap();
    let mut c = ModelConfig::at(1797.0, 50.0);
    c.model = ModelKind::Reduced;
    c.defect = Some(DefectSpec::with_amplitude(4.6764e-6));
    let sim = Simulation::new(b, &c).unwrap();
    let sys = sim.dynamics();
    let step = IntegratorConfig::default_for(ModelKind::Reduced)
        .step_control()
        .unwrap();
    let atol = sys
        .tolerance_scales()
        .iter()
        .map(|s| s * step.atol_position_m)
        .collect();
    let mut dopri5 = Dopri5::new(step.rtol, atol, step.max_step_s);
    let (mut t, mut y) = (0.0, sim.state().to_vec());
    let times: Vec<f64> = (1..=2000).map(|i| f64::from(i) / 20_000.0).collect();
    let mut f = vec![0.0; y.len()];
    let (mut diff2, mut norm2) = (0.0, 0.0);
    dopri5
        .advance(sys, &mut t, &mut y, &times, |_, ts, ys, dy| {
            let dy = dy.expect("DOPRI5 reports y'");
            sys.rhs(ts, ys, &mut f);
            for k in 2..4 {
                diff2 += (dy[k] - f[k]).powi(2);
                norm2 += f[k] * f[k];
            }
        })
        .unwrap();
    let relative = (diff2 / norm2).sqrt();
    eprintln!("RMS difference / RMS acceleration: {relative:.2e}");
    // Measured 8e-4: both are 4th-order approximations of the true acceleration.
    assert!(relative < 2e-3, "{relative:e}");
}

#[test]
fn a_ball_defect_acts_at_its_inner_and_its_outer_contact_in_both_models() {
    use crate::model::DefectSite;
    use std::f64::consts::PI;
    let b = Catalog::builtin().get("SKF-6205").unwrap();
    for model in [ModelKind::Reduced, ModelKind::Full] {
        let mut c = ModelConfig::at(1797.0, 200.0);
        c.model = model;
        let healthy = Simulation::new(b, &c).unwrap();
        let spec = DefectSpec {
            site: DefectSite::Ball,
            ..DefectSpec::with_amplitude(5e-6)
        };
        c.defect = Some(spec);
        let sim = Simulation::new(b, &c).unwrap();
        let y = healthy.state().to_vec();
        let (mut with, mut without) = (vec![0.0; y.len()], vec![0.0; y.len()]);
        let kinematics = &sim.dynamics().drive().kinematics;
        let (mut at_inner, mut at_outer) = (false, false);
        for i in 0..100_000 {
            let t = f64::from(i) * 1e-5;
            sim.dynamics().rhs(t, &y, &mut with);
            healthy.dynamics().rhs(t, &y, &mut without);
            if with != without {
                // the patch's spin angle from the inner contact
                let spin = (kinematics.spin_rad(t) - spec.start_angle_rad).rem_euclid(2.0 * PI);
                let outer = (spin - PI).abs() < 0.5 * PI;
                at_outer |= outer;
                at_inner |= !outer;
            }
        }
        assert!(
            at_inner && at_outer,
            "{model:?}: inner {at_inner}, outer {at_outer}"
        );
    }
}
