//! Small MATLAB v5 files shaped like the real recordings, shared by the .mat tests.

use super::mat_builder::*;

/// A smooth test signal of `n` samples (values in about -1.25..1.75).
pub fn signal(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| (i as f64 * 0.37).sin() * 1.5 + 0.25)
        .collect()
}

/// A CWRU-like file: two signals and a speed, one of them compressed.
pub fn cwru_like(order: Order) -> MatBuilder {
    MatBuilder::new(order)
        .variable("X105_DE_time", &Value::column(&signal(50)))
        .compressed_variable("X105_FE_time", &Value::column(&signal(40)))
        .variable("X105RPM", &Value::scalar(1797.0))
}

/// An MFPT-like file: a compressed struct `bearing` plus loose scalars.
pub fn mfpt_like() -> MatBuilder {
    let bearing = Value::Struct(vec![
        ("rate".into(), Value::scalar(25.0)),
        ("load".into(), Value::Text("25".into())),
        ("gs".into(), Value::column(&signal(64))),
        ("sr".into(), Value::scalar(48828.0)),
    ]);
    MatBuilder::new(Order::Little)
        .compressed_variable("bearing", &bearing)
        .variable("BPFO", &Value::scalar(81.125))
}
