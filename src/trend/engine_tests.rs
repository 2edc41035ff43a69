//! The engine's tests (a synthetic life; resume through JSON).

use super::*;
use crate::trend::life::LifePrior;
use proptest::prelude::*;

/// A synthetic life: healthy indicators with a deterministic 3 % wobble, a shock
/// every 37th point, and from `onset_s` on an exponential growth of every level
/// (the peak reaching `fail` at `end_s`).
fn life(spacing: f64, onset_s: f64, end_s: f64, fail: f64) -> Vec<(f64, Indicators)> {
    let growth = (fail / 10.0).ln() / (end_s - onset_s);
    let n = (end_s / spacing) as usize + 1;
    (0..n)
        .map(|k| {
            let t = k as f64 * spacing;
            let wobble = 1.0 + 0.03 * ((k * 7919) % 13) as f64 / 13.0;
            let g = if t > onset_s {
                (growth * (t - onset_s)).exp()
            } else {
                1.0
            };
            let shock = if k % 37 == 36 { 5.0 } else { 1.0 };
            let ind = Indicators {
                rms_m_s2: 3.0 * wobble * g,
                peak_m_s2: 10.0 * wobble * g * shock,
                block_peak_m_s2: 8.0 * wobble * g,
                crest_factor: 3.3 * wobble * shock,
                kurtosis: 3.0 * wobble * shock * shock,
                velocity_rms_m_s: 1e-3 * wobble * g,
                high_frequency_rms_m_s2: 1.0 * wobble * g,
                demodulation_rms_m_s2: 0.5 * wobble * g,
                family_lines_m2_s4: None,
            };
            (t, ind)
        })
        .collect()
}

fn settings() -> TrendSettings {
    TrendSettings::new(10.0, 196.133)
}

#[test]
fn a_degrading_life_alerts_then_dangers_and_the_rul_closes_on_the_truth() {
    let (onset, end) = (6000.0, 8000.0);
    let mut e = TrendEngine::new(settings()).unwrap();
    let points: Vec<TrendPoint> = life(10.0, onset, end, 196.133)
        .iter()
        .map(|(t, ind)| e.push(*t, ind).unwrap())
        .collect();
    let first = |s| points.iter().find(|p| p.alarm >= s).map(|p| p.t_s);
    let alert = first(AlarmStage::Alert).expect("an alert");
    let danger = first(AlarmStage::Danger).expect("a danger");
    // no alarm from the healthy part, its shocks included
    assert!(
        alert > onset && danger >= alert && danger < end,
        "{alert} {danger}"
    );
    assert!(points[100].health_index.unwrap().abs() < 4.0);
    // late in the life the estimate is within a factor 2 of the truth and early
    let p = points.iter().find(|p| p.t_s >= 7500.0).unwrap();
    let rul = p.rul.rul_s.unwrap();
    assert!(
        rul > 0.4 * (end - p.t_s) && rul < 1.5 * (end - p.t_s),
        "{p:?}"
    );
    assert!(p.rul.low_s.unwrap() <= rul && rul <= p.rul.high_s.unwrap_or(f64::INFINITY));
    // healthy: the prior's estimate, finite and shrinking as the bearing ages
    let (a, b) = (
        points[60].rul.rul_s.unwrap(),
        points[300].rul.rul_s.unwrap(),
    );
    assert!(a.is_finite() && b.is_finite() && b < a, "{a} {b}");
}

#[test]
fn bad_points_are_errors_not_panics() {
    let mut e = TrendEngine::new(settings()).unwrap();
    let (t, ind) = life(10.0, 1000.0, 2000.0, 196.133)[0];
    e.push(t, &ind).unwrap();
    assert!(matches!(
        e.push(t, &ind),
        Err(TrendError::TimeNotIncreasing { .. })
    ));
    let mut bad = ind;
    bad.kurtosis = f64::NAN;
    assert!(e.push(t + 10.0, &bad).is_err());
    let mut s = settings();
    s.baseline_max_points = 1;
    assert!(TrendEngine::new(s).is_err());
}

/// A healthy life with a 3 % wobble in which, from `from_s` to `to_s`, the crest
/// factor, the kurtosis and the velocity stand 15 % above their healthy level (about
/// three robust standard deviations: impacts beginning, the level not yet moved).
fn impulsive_drift(from_s: f64, to_s: f64, end_s: f64) -> Vec<(f64, Indicators)> {
    life(10.0, 1e9, end_s, 196.133)
        .into_iter()
        .map(|(t, mut ind)| {
            if t >= from_s && t < to_s {
                ind.crest_factor *= 1.15;
                ind.kurtosis *= 1.15;
                ind.velocity_rms_m_s *= 1.15;
            }
            (t, ind)
        })
        .collect()
}

fn first_danger(s: TrendSettings, points: &[(f64, Indicators)]) -> Option<f64> {
    let mut e = TrendEngine::new(s).unwrap();
    points
        .iter()
        .map(|(t, i)| e.push(*t, i).unwrap())
        .find(|p| p.alarm == AlarmStage::Danger)
        .map(|p| p.t_s)
}

#[test]
fn a_sustained_departure_is_a_danger_once_the_bearing_is_old_enough() {
    let s = TrendSettings {
        prior_life_s: 8000.0,
        ..settings()
    };
    let due = LifePrior::new(8000.0, s.prior_life_spread)
        .unwrap()
        .age_at(s.danger_min_life_quantile);
    assert!(due > 5000.0 && due < 7000.0, "{due}");
    // old: a departure that never reaches the alert level is a danger within minutes
    let old = impulsive_drift(7000.0, 1e9, 8000.0);
    let d = first_danger(s, &old).expect("a danger from the sustained departure");
    assert!(
        d > 7000.0 && d < 7000.0 + 10.0 * (s.sustained_points as f64 + 5.0),
        "{d}"
    );
    // the rule off: nothing (the departure stays under the alert level)
    let off = TrendSettings {
        sustained_health_index: 1e9,
        ..s
    };
    assert_eq!(first_danger(off, &old), None);
    // young: the same departure, over before the population's failures are due, is none
    let young = impulsive_drift(2000.0, 4000.0, 8000.0);
    assert_eq!(first_danger(s, &young), None);
    // ... because of the age gate: without it the young departure is a danger
    let ungated = TrendSettings {
        danger_min_life_quantile: 1e-9,
        ..s
    };
    assert!(first_danger(ungated, &young).is_some_and(|d| d < 4000.0));
    // a few points of it are none either
    let brief = impulsive_drift(7000.0, 7000.0 + 10.0 * 10.0, 8000.0);
    assert_eq!(first_danger(s, &brief), None);
}

#[test]
fn a_state_stored_before_the_sustained_rule_resumes() {
    let points = impulsive_drift(7000.0, 1e9, 8000.0);
    let s = TrendSettings {
        prior_life_s: 8000.0,
        ..settings()
    };
    let mut e = TrendEngine::new(s).unwrap();
    for (t, i) in &points[..400] {
        e.push(*t, i).unwrap();
    }
    // as an older store holds it: no `recent_health`
    let mut json: serde_json::Value = serde_json::to_value(e.state()).unwrap();
    json.as_object_mut()
        .unwrap()
        .remove("recent_health")
        .unwrap();
    let state: EngineState = serde_json::from_value(json).unwrap();
    assert!(state.recent_health.is_empty());
    let mut resumed = TrendEngine::resume(s, state).unwrap();
    let d = points[400..]
        .iter()
        .map(|(t, i)| resumed.push(*t, i).unwrap())
        .find(|p| p.alarm == AlarmStage::Danger)
        .map(|p| p.t_s);
    assert!(d.is_some_and(|d| d > 7000.0), "{d:?}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]
    #[test]
    fn a_resumed_engine_continues_exactly(split in 1usize..700) {
        let points = life(10.0, 5000.0, 7000.0, 196.133);
        let mut whole = TrendEngine::new(settings()).unwrap();
        let expected: Vec<TrendPoint> = points.iter().map(|(t, i)| whole.push(*t, i).unwrap()).collect();
        let mut first = TrendEngine::new(settings()).unwrap();
        for (t, i) in &points[..split] {
            first.push(*t, i).unwrap();
        }
        // through JSON, as a store would keep it
        let stored = serde_json::to_string(first.state()).unwrap();
        let state: EngineState = serde_json::from_str(&stored).unwrap();
        let mut resumed = TrendEngine::resume(settings(), state).unwrap();
        for (k, (t, i)) in points.iter().enumerate().skip(split) {
            let p = resumed.push(*t, i).unwrap();
            prop_assert_eq!(p.alarm, expected[k].alarm, "point {}", k);
            prop_assert_eq!(p.health_index, expected[k].health_index);
            prop_assert_eq!(p.rul, expected[k].rul);
        }
    }
}
