//! WAV and CSV readers on files made inside the test, malformed variants, the extension
//! dispatch of `read_recording`, and a bounded fuzz of both readers.

mod common;

use std::io::Cursor;
use std::path::{Path, PathBuf};

use bearing_monitor::io::csv::{read_csv_bytes, write_csv};
use bearing_monitor::io::wav::read_wav_bytes;
use bearing_monitor::io::{read_recording, Channel, ReadError, Recording, SampleRateSource, Unit};
use hound::{SampleFormat, WavSpec, WavWriter};

fn wav_bytes(spec: WavSpec, frames: &[Vec<f64>]) -> Vec<u8> {
    let mut out = Cursor::new(Vec::new());
    {
        let mut w = WavWriter::new(&mut out, spec).expect("in-memory WAV");
        for frame in frames {
            for &v in frame {
                match spec.sample_format {
                    SampleFormat::Float => w.write_sample(v as f32).expect("write"),
                    SampleFormat::Int => w.write_sample(v as i32).expect("write"),
                }
            }
        }
        w.finalize().expect("finalize");
    }
    out.into_inner()
}

fn spec(channels: u16, bits: u16, format: SampleFormat) -> WavSpec {
    WavSpec {
        channels,
        sample_rate: 25_600,
        bits_per_sample: bits,
        sample_format: format,
    }
}

fn tmp_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name)
}

#[test]
fn integer_wav_channels_are_scaled_to_full_scale_and_named_by_index() {
    for bits in [8u16, 16, 24, 32] {
        let full = f64::from(1u32 << (bits - 1));
        let frames: Vec<Vec<f64>> = (0..100)
            .map(|i| {
                vec![
                    (full / 2.0).floor(),
                    -(full / 4.0).floor() + f64::from(i % 3),
                ]
            })
            .collect();
        let bytes = wav_bytes(spec(2, bits, SampleFormat::Int), &frames);
        let rec = read_wav_bytes(&bytes, Path::new("x.wav")).expect("valid WAV");
        assert_eq!(rec.channel_names(), ["ch0", "ch1"], "{bits} bit");
        assert_eq!(rec.sample_rate_hz, Some(25_600.0));
        assert_eq!(rec.sample_rate_source, Some(SampleRateSource::File));
        let ch0 = &rec.channels[0];
        let ch1 = &rec.channels[1];
        assert_eq!(ch0.samples.len(), 100);
        assert_eq!(ch0.unit, None);
        assert!(
            (ch0.samples[0] - 0.5).abs() < 1e-9,
            "{bits} bit: {}",
            ch0.samples[0]
        );
        for (i, v) in ch1.samples.iter().enumerate() {
            let expected = (-(full / 4.0).floor() + (i % 3) as f64) / full;
            assert!((v - expected).abs() < 1e-12, "{bits} bit sample {i}");
        }
        assert!(rec.channel(None).is_err(), "two channels: no default");
        assert_eq!(rec.channel(Some("ch1")).map(|c| c.name.as_str()), Ok("ch1"));
    }
}

#[test]
fn float_wav_keeps_values_and_a_mono_file_has_a_default_channel() {
    let frames: Vec<Vec<f64>> = (0..64)
        .map(|i| vec![(i as f64 * 0.1).sin() * 3.0])
        .collect();
    let path = tmp_path("mono_float.wav");
    std::fs::write(&path, wav_bytes(spec(1, 32, SampleFormat::Float), &frames)).expect("write");
    let rec = read_recording(&path).expect("valid WAV");
    let ch = rec.channel(None).expect("the only channel");
    for (got, want) in ch.samples.iter().zip(&frames) {
        assert!((got - f64::from(want[0] as f32)).abs() < 1e-12);
    }
    assert_eq!(rec.source, path);
}

#[test]
fn truncated_and_corrupt_wav_files_are_errors_not_panics() {
    let frames: Vec<Vec<f64>> = (0..20).map(|i| vec![f64::from(i), -f64::from(i)]).collect();
    let valid = wav_bytes(spec(2, 16, SampleFormat::Int), &frames);
    for len in 0..valid.len() {
        // Short data chunks may still read (hound stops at the end); headers must not.
        let result = read_wav_bytes(&valid[..len], Path::new("cut.wav"));
        if len < 44 {
            assert!(
                result.is_err(),
                "{len}-byte prefix of the header read without error"
            );
        }
    }
    for at in 0..valid.len() {
        let mut bytes = valid.clone();
        bytes[at] ^= 0xFF;
        let _ = read_wav_bytes(&bytes, Path::new("flipped.wav"));
    }
    // A data chunk claiming 4 GB must not make the reader reserve 4 GB.
    let mut huge = valid.clone();
    huge[40..44].copy_from_slice(&0xFFFF_FFF0u32.to_le_bytes());
    let _ = read_wav_bytes(&huge, Path::new("huge.wav"));
    let err = read_wav_bytes(b"RIFF\x04\0\0\0WAVE", Path::new("empty.wav")).expect_err("no fmt");
    assert!(matches!(err, ReadError::Wav { .. }));
    assert!(err.to_string().contains("empty.wav"), "{err}");
}

#[test]
fn csv_with_a_time_column_gives_rate_units_and_channels() {
    let fs = 2_000.0;
    let mut text = String::from("time_s, accel [g], a_y (m/s^2), raw\n# a comment line\n");
    for i in 0..50 {
        let t = i as f64 / fs;
        text += &format!("{t}, {}, {}, {}\n", (t * 300.0).sin(), -2.0 * t, i);
    }
    let rec = read_csv_bytes(text.as_bytes(), Path::new("r.csv")).expect("valid CSV");
    assert_eq!(rec.channel_names(), ["accel", "a_y", "raw"]);
    let rate = rec.sample_rate_hz.expect("rate from the time column");
    assert!((rate - fs).abs() < 1e-6, "{rate}");
    assert_eq!(rec.channels[0].unit, Some(Unit::G));
    assert_eq!(rec.channels[1].unit, Some(Unit::MetersPerSecondSquared));
    assert_eq!(rec.channels[2].unit, None);
    assert_eq!(
        rec.channels[2].samples,
        (0..50).map(f64::from).collect::<Vec<_>>()
    );
    assert!((rec.channels[1].samples[10] + 2.0 * 10.0 / fs).abs() < 1e-12);
}

#[test]
fn csv_with_a_byte_order_mark_still_finds_its_time_column() {
    let rec = read_csv_bytes(
        b"\xEF\xBB\xBFtime,a\n0,1\n0.5,2\n1.0,3\n",
        Path::new("excel.csv"),
    )
    .expect("valid CSV");
    assert_eq!(rec.channel_names(), ["a"]);
    assert_eq!(rec.sample_rate_hz, Some(2.0));
}

#[test]
fn csv_without_time_has_no_rate_and_one_column_is_the_default() {
    let rec = read_csv_bytes(b"x\n1\n2.5\n-3e-2\n", Path::new("x.csv")).expect("valid CSV");
    assert_eq!(rec.sample_rate_hz, None);
    assert_eq!(
        rec.channel(None).expect("one column").samples,
        [1.0, 2.5, -0.03]
    );
}

#[test]
fn written_csv_reads_back_exactly() {
    let fs = 48_828.0;
    let signal = |k: f64| {
        (0..300)
            .map(|i| (i as f64 * k).sin() / 3.0)
            .collect::<Vec<_>>()
    };
    let rec = Recording {
        source: PathBuf::from("sim"),
        channels: vec![
            Channel {
                name: "accel".into(),
                samples: signal(0.1),
                unit: Some(Unit::G),
            },
            Channel {
                name: "a_si".into(),
                samples: signal(0.7),
                unit: Some(Unit::MetersPerSecondSquared),
            },
        ],
        sample_rate_hz: Some(fs),
        sample_rate_source: Some(SampleRateSource::File),
        rpm: None,
        scalars: Vec::new(),
        comments: Vec::new(),
    };
    let mut out = Vec::new();
    write_csv(&mut out, &rec).expect("write to memory");
    let back = read_csv_bytes(&out, Path::new("sim.csv")).expect("reads back");
    assert_eq!(back.channels, rec.channels);
    let rate = back.sample_rate_hz.expect("rate");
    assert!((rate - fs).abs() < 1e-6 * fs, "{rate}");

    let mut ragged = rec.clone();
    ragged.channels[1].samples.pop();
    assert!(write_csv(Vec::new(), &ragged).is_err());
}

fn csv_error(text: &str) -> (u64, String) {
    match read_csv_bytes(text.as_bytes(), Path::new("bad.csv")) {
        Err(ReadError::Csv { line, reason, .. }) => (line, reason),
        other => panic!("{text:?}: expected a CSV error, got {other:?}"),
    }
}

#[test]
fn csv_errors_name_the_line() {
    assert_eq!(csv_error("t,a\n0,1\n0.001,x\n").0, 3);
    // 4 decimals: a missing row (2 ms) stands out of a 1 ms step rounded to 0.1 ms (with
    // 3 decimals it would be a 1.33 ms grid rounded to 1 ms, which reads the same)
    let (line, reason) = csv_error("t,a\n0,1\n0.0010,2\n0.0030,3\n0.0040,4\n");
    assert_eq!(line, 4, "the missing row is before line 4: {reason}");
    assert!(reason.contains("time step"), "{reason}");
    let (line, _) = csv_error("t,a\n0,1\n0.001,2,9\n");
    assert_eq!(line, 3, "a row with an extra field");
    assert_eq!(
        csv_error("t,a\n0.002,1\n0.001,2\n").0,
        3,
        "time running backwards"
    );
    assert_eq!(csv_error("t,a\n0,1\n0,2\n").0, 3, "repeated time stamp");
    assert!(csv_error("t,a\n").1.contains("no data rows"));
    assert!(csv_error("time\n0\n1\n").1.contains("no signal column"));
    assert!(csv_error("").1.contains("no signal column"));
    assert!(csv_error("t,a\n0,1\n").1.contains("one row"));
}

#[test]
fn read_recording_dispatches_on_the_extension() {
    let csv = tmp_path("Upper.CSV");
    std::fs::write(&csv, "a,b\n1,2\n3,4\n").expect("write");
    let rec = read_recording(&csv).expect("upper-case extension");
    assert_eq!(rec.channel(Some("b")).expect("b").samples, [2.0, 4.0]);

    let err = read_recording(tmp_path("notes.txt")).expect_err("unknown extension");
    assert!(matches!(err, ReadError::UnsupportedFormat { .. }), "{err}");
    assert!(err.to_string().contains(".mat, .wav or .csv"), "{err}");
    let err = read_recording(tmp_path("does_not_exist.mat")).expect_err("missing file");
    assert!(matches!(err, ReadError::Io { .. }), "{err}");
    assert!(err.to_string().contains("does_not_exist.mat"), "{err}");
}

mod fuzz {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

        #[test]
        fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
            let _ = read_wav_bytes(&bytes, Path::new("fuzz.wav"));
            let _ = read_csv_bytes(&bytes, Path::new("fuzz.csv"));
            let mut riff = b"RIFF\0\0\0\0WAVEfmt ".to_vec();
            riff.extend(&bytes);
            let _ = read_wav_bytes(&riff, Path::new("fuzz.wav"));
        }

        #[test]
        fn mutated_wav_never_panics(
            edits in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..6),
            cut in any::<prop::sample::Index>(),
            bits in prop::sample::select(vec![8u16, 16, 24, 32]),
        ) {
            let frames: Vec<Vec<f64>> = (0..16).map(|i| vec![f64::from(i), 1.0, -1.0]).collect();
            let mut bytes = wav_bytes(spec(3, bits, SampleFormat::Int), &frames);
            for (at, value) in edits {
                let i = at.index(bytes.len());
                bytes[i] = value;
            }
            let keep = cut.index(bytes.len() + 1);
            let _ = read_wav_bytes(&bytes[..keep], Path::new("fuzz.wav"));
        }

        #[test]
        fn csv_like_text_never_panics(text in "[-0-9a-z.,e# \\[\\]\n]{0,200}") {
            let _ = read_csv_bytes(format!("t,a [g]\n{text}").as_bytes(), Path::new("fuzz.csv"));
            let _ = read_csv_bytes(text.as_bytes(), Path::new("fuzz.csv"));
        }
    }
}
