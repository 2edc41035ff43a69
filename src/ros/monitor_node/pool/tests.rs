use super::*;

fn batch(frame: &str, k: usize, n: usize, fs: f64) -> VibrationBatch {
    let samples = (0..n)
        .map(|i| {
            let t = (k * n + i) as f64 / fs;
            (0.01 * (2.0 * std::f64::consts::PI * 157.0 * t).sin()) as f32
        })
        .collect();
    let stamp_ns = (100.0 + (k * n) as f64 / fs) * 1e9;
    VibrationBatch {
        header: Header::new(Time::from_nanos(stamp_ns as i64), frame),
        sample_rate: fs,
        unit: "g".into(),
        samples,
    }
}

#[test]
fn channels_spread_over_the_workers_keep_their_hop_order() {
    let settings = MonitorSettings {
        use_model: false,
        publish_spectrum: false,
        max_channels: 5,
        ..MonitorSettings::default()
    };
    let hops = Arc::new(Mutex::new(Vec::<(String, f64)>::new()));
    let sink: HopSink = {
        let hops = Arc::clone(&hops);
        Arc::new(move |out| {
            let h = &out.severity.header;
            hops.lock()
                .unwrap()
                .push((h.frame_id.clone(), h.stamp.to_seconds()));
        })
    };
    let clock = Arc::new(MonitorClock::new(false));
    let pool = AnalysisPool::start(
        &settings,
        Arc::new(Mutex::new(settings.clone())),
        &ExpectationCache::blocking(),
        2,
        4,
        Arc::clone(&clock),
        sink,
    )
    .unwrap();
    assert_eq!(pool.threads(), 2);
    let (fs, n) = (12_000.0, 1_000);
    // 29 batches = 2.42 s: hops at 1.0, 1.5, 2.0 s, and for the channels staggered by
    // hop_stagger(1) and (2) of the 0.5 s hop (0.31 s, 0.12 s) three hops as well
    for k in 0..29 {
        pool.dispatch_blocking(Input::Speed(ShaftSpeed {
            header: Header::default(),
            rpm: 1797.0,
        }));
        for c in 0..6 {
            let frame = format!("ch{c}");
            pool.dispatch_blocking(Input::Vibration(batch(&frame, k, n, fs), Instant::now()));
        }
    }
    // shares of max_channels 5 on 2 workers: 3 + 2; the sixth channel is refused
    let used: Vec<usize> = {
        let routes = pool.routes.lock().unwrap();
        (0..2)
            .map(|k| routes.values().filter(|&&v| v == k).count())
            .collect()
    };
    assert_eq!(used, [3, 2]);
    let start = Instant::now();
    while hops.lock().unwrap().len() < 15 && start.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let hops = hops.lock().unwrap().clone();
    assert_eq!(hops.len(), 15, "5 channels x 3 hops: {hops:?}");
    for c in 0..5 {
        let ends: Vec<f64> = hops
            .iter()
            .filter(|(f, _)| *f == format!("ch{c}"))
            .map(|(_, t)| *t - 100.0)
            .collect();
        assert_eq!(ends.len(), 3, "ch{c}: {ends:?}");
        assert!(
            ends.windows(2).all(|w| w[0] < w[1]),
            "ch{c} out of order: {ends:?}"
        );
    }
    let array = pool.diagnostics(
        "bearing_monitor",
        "/plant/m1",
        Time::default(),
        clock.now_s(),
    );
    let mut names: Vec<&str> = array.status.iter().map(|s| s.name.as_str()).collect();
    names.sort_unstable();
    let want: Vec<String> = (0..5)
        .map(|c| format!("bearing_monitor: /plant/m1/ch{c}"))
        .collect();
    assert_eq!(names, want);
    assert!(array
        .status
        .iter()
        .all(|s| s.value("bearing") == Some("SKF-6205")));
    let refused = array
        .status
        .iter()
        .any(|s| s.message.contains("too many channels"));
    assert!(refused, "the sixth channel is named as refused");
}

#[test]
fn status_names() {
    assert_eq!(status_name("m", "/", "de"), "m: /de");
    assert_eq!(status_name("m", "/a/b", "de"), "m: /a/b/de");
    assert_eq!(status_name("m", "/a/b", ""), "m: /a/b");
    assert_eq!(status_name("m", "/", ""), "m: /");
}
