use super::*;

#[test]
fn the_tally_names_the_problem_counts_and_ages_it() {
    let mut q = InputQuality::default();
    assert!(q.recent(10.0, 5.0).is_none());
    q.record(InputProblem::NonFinite { count: 4 }, 1.0);
    q.record(InputProblem::NonFinite { count: 5 }, 7.9);
    q.record(InputProblem::Gap { gap_s: 0.25 }, 8.0);
    let (level, text) = q.recent(10.0, 5.0).unwrap();
    assert_eq!(level, ProblemLevel::Error);
    assert!(
        text.starts_with("2 batches dropped: NaN or infinite samples (last 2.1 s ago: 5 NaN"),
        "{text}"
    );
    assert!(
        text.contains("1 batches flagged: gap in the stream"),
        "{text}"
    );
    // old problems leave the message but stay counted
    assert!(q.recent(30.0, 5.0).is_none());
    assert_eq!(q.get(ProblemKind::NonFinite).map(|r| r.count), Some(2));
    let kv = q.key_values();
    assert!(kv.contains(&("input_nan_or_infinite".into(), "2".into())));
    assert!(kv.contains(&("input_gap".into(), "1".into())));
}

#[test]
fn merging_keeps_the_newest_and_adds_counts() {
    let mut a = InputQuality::default();
    let mut b = InputQuality::default();
    a.record(InputProblem::SpeedZero, 1.0);
    b.record(InputProblem::SpeedZero, 3.0);
    b.record(InputProblem::SpeedMissing, 2.0);
    a.merge(&b);
    assert_eq!(a.get(ProblemKind::SpeedZero).unwrap().count, 2);
    assert_eq!(a.get(ProblemKind::SpeedZero).unwrap().last_s, 3.0);
    let (level, text) = a.recent(3.5, 10.0).unwrap();
    assert_eq!(level, ProblemLevel::Warn);
    assert!(
        text.contains("1 hops dropped: shaft speed missing"),
        "{text}"
    );
    assert!(
        text.contains("2 speed samples flagged: shaft stopped"),
        "{text}"
    );
}
