//! Bad parameters give clear typed errors, never a panic.

use bearing_monitor::bearing::{Bearing, Catalog};
use bearing_monitor::model::{
    simulate, DefectExtent, DefectProfile, DefectSpec, HousingParams, IntegratorConfig,
    ModelConfig, ModelError, ModelKind, Simulation,
};
use proptest::prelude::*;

fn dfm85() -> Bearing {
    Catalog::builtin().get("DFM-85").unwrap().clone()
}

fn short(mut c: ModelConfig) -> ModelConfig {
    c.output.duration_s = 0.002;
    c.output.transient_s = 0.0;
    c
}

type Mutation = Box<dyn Fn(&mut ModelConfig)>;

#[test]
fn each_bad_value_is_named_in_the_error() {
    let b = dfm85();
    let cases: Vec<(&str, Mutation)> = vec![
        (
            "operating_point.rpm",
            Box::new(|c| c.operating_point.rpm = -1.0),
        ),
        (
            "operating_point.rpm",
            Box::new(|c| c.operating_point.rpm = f64::NAN),
        ),
        (
            "radial_load_n",
            Box::new(|c| c.operating_point.radial_load_n = 0.0),
        ),
        (
            "rotor.mass_kg",
            Box::new(|c| c.rotor.mass_kg = f64::INFINITY),
        ),
        (
            "rotor.damping_n_s_m",
            Box::new(|c| c.rotor.damping_n_s_m = -3.0),
        ),
        (
            "ball_damping_n_s_m",
            Box::new(|c| c.ball_damping_n_s_m = f64::NAN),
        ),
        (
            "diametral_clearance_m",
            Box::new(|c| c.diametral_clearance_m = Some(-1e-6)),
        ),
        (
            "integrator.step_s",
            Box::new(|c| c.integrator = Some(IntegratorConfig::Rk4 { step_s: 0.0 })),
        ),
        (
            "output.sample_rate_hz",
            Box::new(|c| c.output.sample_rate_hz = -5.0),
        ),
        (
            "output.duration_s",
            Box::new(|c| c.output.duration_s = f64::NAN),
        ),
        (
            "housing.resonator_damping_ratio",
            Box::new(|c| {
                c.housing = Some(HousingParams {
                    resonator_damping_ratio: 2.0,
                    ..HousingParams::default()
                })
            }),
        ),
        (
            "defect.waves",
            Box::new(|c| {
                c.defect = Some(DefectSpec {
                    waves: 0,
                    ..DefectSpec::with_amplitude(4e-6)
                })
            }),
        ),
        (
            "defect.amplitude_m",
            Box::new(|c| c.defect = Some(DefectSpec::with_amplitude(f64::NAN))),
        ),
    ];
    for (name, mutate) in cases {
        let mut c = ModelConfig::default();
        mutate(&mut c);
        let err = Simulation::new(&b, &c).err().expect(name);
        assert!(err.to_string().contains(name), "{name}: {err}");
    }
}

#[test]
fn a_defect_longer_than_the_ball_spacing_is_rejected() {
    let b = dfm85();
    // 3 waves of 3 mm on a 9.1 mm raceway radius: 0.99 rad > 2 pi / 7 = 0.898 rad.
    let mut c = ModelConfig {
        defect: Some(DefectSpec {
            extent: DefectExtent::WavelengthM(3e-3),
            ..DefectSpec::with_amplitude(4e-6)
        }),
        ..ModelConfig::default()
    };
    let err = simulate(&b, &c).unwrap_err();
    assert!(matches!(err, ModelError::DefectTooLong { .. }), "{err}");
    // It can also arrive while streaming: rejected, the old defect stays.
    c.defect = None;
    let mut sim = Simulation::new(&b, &short(c)).unwrap();
    let too_long = DefectSpec {
        extent: DefectExtent::SpanFraction(1.2),
        ..DefectSpec::with_amplitude(4e-6)
    };
    assert!(sim.set_defect(Some(&too_long)).is_err());
    assert!(sim.set_speed_rpm(f64::NAN).is_err());
    assert!(sim.set_radial_load_n(-1.0).is_err());
    assert_eq!(sim.advance(10).unwrap().len(), 10);
}

#[test]
fn an_unphysical_bearing_is_an_error() {
    let mut b = dfm85();
    b.balls = 0;
    assert!(matches!(
        Simulation::new(&b, &ModelConfig::default()),
        Err(ModelError::Bearing(_))
    ));
}

#[test]
fn streaming_with_speed_ramp_and_growing_defect_stays_finite() {
    let b = dfm85();
    let mut c = short(ModelConfig::default());
    c.housing = Some(HousingParams::default());
    c.sensor_noise.rms_m_s2 = 0.01;
    let mut sim = Simulation::new(&b, &c).unwrap();
    for k in 0..20 {
        sim.set_speed_rpm(300.0 + 50.0 * f64::from(k)).unwrap();
        sim.set_defect(Some(&DefectSpec::with_amplitude(
            1e-6 + 2e-7 * f64::from(k),
        )))
        .unwrap();
        let block = sim.advance(200).unwrap();
        assert_eq!(block.sensor_accel_m_s2.len(), 200);
        assert!(block.measured().iter().all(|v| v.is_finite()));
    }
    assert!(
        (sim.time_s() - 3999.0 / 20000.0).abs() < 1e-12,
        "{}",
        sim.time_s()
    );
}

fn extent() -> impl Strategy<Value = DefectExtent> {
    prop_oneof![
        (-0.5f64..2.0).prop_map(DefectExtent::SpanFraction),
        (-1e-3f64..5e-3).prop_map(DefectExtent::WavelengthM),
    ]
}

fn special() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(-1.0),
        Just(0.0),
        Just(1e300)
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn random_configurations_never_panic(
        rpm in 0.0f64..6000.0,
        load in 1.0f64..5000.0,
        mass in 0.05f64..50.0,
        clearance in 0.0f64..50e-6,
        ra in 0.0f64..20e-6,
        waves in 0u32..12,
        extent in extent(),
        depression in any::<bool>(),
        reduced in any::<bool>(),
        housing in any::<bool>(),
        poison in proptest::option::of((0usize..6, special())),
    ) {
        let mut c = short(ModelConfig::at(rpm, load));
        c.rotor.mass_kg = mass;
        c.diametral_clearance_m = Some(clearance);
        c.model = if reduced { ModelKind::Reduced } else { ModelKind::Full };
        c.defect = Some(DefectSpec {
            profile: if depression { DefectProfile::Depression } else { DefectProfile::Sine },
            amplitude_m: ra,
            waves,
            extent,
            start_angle_rad: 0.3,
            ..DefectSpec::with_amplitude(ra)
        });
        if housing {
            c.housing = Some(HousingParams::default());
        }
        if let Some((field, v)) = poison {
            match field {
                0 => c.operating_point.rpm = v,
                1 => c.operating_point.radial_load_n = v,
                2 => c.rotor.mass_kg = v,
                3 => c.ball_damping_n_s_m = v,
                4 => c.output.sample_rate_hz = v,
                _ => c.diametral_clearance_m = Some(v),
            }
        }
        // Ok or a typed error; the test fails only by panicking.
        if let Ok(r) = simulate(&dfm85(), &c) {
            prop_assert!(r.signals.measured().iter().all(|v| v.is_finite()));
        }
    }
}
