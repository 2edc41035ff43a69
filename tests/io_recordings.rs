//! Every real recording in the data folder reads with the lengths, speeds and rates of
//! MANIFEST.tsv. Needs the recordings: run with
//! `BEARING_DATA_DIR=/work/shared/data cargo test --test integration io_recordings:: -- --include-ignored`.

mod common;

use bearing_monitor::io::{read_recording, Channel, Recording, SampleRateSource, Unit};

fn rms(samples: &[f64]) -> f64 {
    (samples.iter().map(|x| x * x).sum::<f64>() / samples.len() as f64).sqrt()
}

fn check_signal(rec: &Recording, ch: &Channel, n_samples: usize) {
    let what = format!("{} {}", rec.source.display(), ch.name);
    assert_eq!(
        ch.samples.len(),
        n_samples,
        "{what}: sample count vs MANIFEST"
    );
    assert_eq!(ch.unit, Some(Unit::G), "{what}");
    assert!(
        ch.samples.iter().all(|x| x.is_finite()),
        "{what}: non-finite samples"
    );
    let level = rms(&ch.samples);
    // Accelerometers on these rigs read 0.03..1 g RMS; a wrong decoding (bytes read as
    // the wrong type or order) gives 0, NaN or values around 1e100.
    assert!(
        (0.01..5.0).contains(&level),
        "{what}: RMS {level} g is implausible"
    );
    let peak = ch.samples.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(peak < 100.0, "{what}: peak {peak} g is implausible");
}

#[test]
#[ignore = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)"]
fn every_manifest_recording_reads_with_its_lengths_speed_and_rate() {
    let manifest = common::manifest();
    // The manifest lists every recording of the folder, and only those.
    let mut on_disk: Vec<String> = Vec::new();
    for sub in ["cwru", "cwru-fe", "mfpt"] {
        let dir = common::data_dir().join(sub);
        for entry in std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
            let name = entry.unwrap_or_else(|e| panic!("{e}")).file_name();
            let name = name.to_string_lossy();
            if name.ends_with(".mat") {
                on_disk.push(format!("{sub}/{name}"));
            }
        }
    }
    on_disk.sort();
    let mut listed: Vec<String> = manifest.iter().map(|e| e.path.clone()).collect();
    listed.sort();
    assert_eq!(
        listed, on_disk,
        "MANIFEST.tsv vs the .mat files in the data folder"
    );
    assert!(
        manifest.len() >= 62,
        "the dev set: 62 recordings, got {}",
        manifest.len()
    );
    for entry in &manifest {
        let path = common::recording_path(&entry.path);
        let rec = read_recording(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(rec.rpm, Some(entry.rpm_in_file), "{}: rpm", entry.path);
        assert_eq!(
            rec.sample_rate_hz,
            Some(entry.sample_rate_hz),
            "{}: sample rate",
            entry.path
        );
        let primary = if entry.path.starts_with("mfpt/") {
            "gs"
        } else {
            "DE"
        };
        let ch = rec.channel(Some(primary)).unwrap_or_else(|e| panic!("{e}"));
        check_signal(&rec, ch, entry.n_samples);
        // All accelerometer signals of one CWRU record (`X<nnn>_DE_time`, `_FE_time`,
        // `_BA_time`) are sampled together: same length. Some fan-end files carry other
        // numeric variables too (e.g. `i`), which are no signals.
        for other in rec.channels.iter().filter(|c| c.name.ends_with("_time")) {
            check_signal(&rec, other, entry.n_samples);
        }
    }
}

#[test]
#[ignore = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)"]
fn cwru_files_name_their_channels_and_infer_the_rate_from_the_name() {
    let rec = read_recording(common::recording_path("cwru/12k_Drive_End_IR007_0_105.mat"))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        rec.channel_names(),
        ["X105_DE_time", "X105_FE_time", "X105_BA_time"]
    );
    assert_eq!(rec.sample_rate_source, Some(SampleRateSource::FileName));
    assert_eq!(rec.scalar("X105RPM"), Some(1797.0));
    assert_eq!(
        rec.channel(Some("FE")).map(|c| c.name.as_str()),
        Ok("X105_FE_time")
    );
    assert!(
        rec.channel(None).is_err(),
        "three signals: no silent default"
    );

    let normal = read_recording(common::recording_path("cwru/normal_0_97.mat"))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(normal.channel_names(), ["X097_DE_time", "X097_FE_time"]);
    assert_eq!(normal.sample_rate_hz, Some(48_000.0));
    assert!(
        normal.channel(Some("BA")).is_err(),
        "the normal record has no BA signal"
    );
}

#[test]
#[ignore = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)"]
fn mfpt_struct_fields_give_signal_rate_speed_and_load() {
    let rec = read_recording(common::recording_path(
        "mfpt/MFPT_OuterRaceFault_vload_1.mat",
    ))
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(rec.channel_names(), ["bearing.gs"]);
    assert_eq!(rec.channel(None).map(|c| c.name.as_str()), Ok("bearing.gs"));
    assert_eq!(rec.sample_rate_hz, Some(48_828.0));
    assert_eq!(rec.sample_rate_source, Some(SampleRateSource::File));
    assert_eq!(rec.scalar("bearing.rate"), Some(25.0));
    assert_eq!(rec.rpm, Some(1500.0));
    assert_eq!(rec.scalar("bearing.load"), Some(25.0));
    assert_eq!(rec.scalar("BPFO"), Some(81.125));
}

#[test]
#[ignore = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)"]
fn truncated_real_files_are_errors_not_panics() {
    for name in [
        "cwru/12k_Drive_End_B007_0_118.mat",
        "mfpt/MFPT_OuterRaceFault_vload_1.mat",
    ] {
        let bytes = std::fs::read(common::recording_path(name)).unwrap_or_else(|e| panic!("{e}"));
        for keep in [0, 64, 127, 128, 200, bytes.len() / 3, bytes.len() - 1] {
            let result =
                bearing_monitor::io::read_mat_bytes(&bytes[..keep], std::path::Path::new(name));
            assert!(
                result.is_err(),
                "{name} cut to {keep} bytes read without error"
            );
        }
    }
}
