//! The MATLAB v5 reader on small files built byte by byte: every supported part of the
//! format, and how CWRU- and MFPT-shaped files become recordings.

mod common;

use std::path::Path;

use bearing_monitor::io::mat5::{self, ArrayClass, MatValue};
use bearing_monitor::io::{read_mat_bytes, ReadError, SampleRateSource, Unit};
use common::mat_builder::*;
use common::mat_fixtures::{cwru_like, mfpt_like, signal};

fn numeric(v: &MatValue) -> &mat5::NumericArray {
    v.as_numeric().expect("a numeric array")
}

#[test]
fn double_vectors_read_back_in_both_byte_orders() {
    for order in [Order::Little, Order::Big] {
        let file = mat5::parse(&cwru_like(order).build()).expect("valid file");
        let names: Vec<&str> = file.variables.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(
            names,
            ["X105_DE_time", "X105_FE_time", "X105RPM"],
            "{order:?}"
        );
        let de = numeric(file.variable("X105_DE_time").expect("DE"));
        assert_eq!(de.dims, [50, 1]);
        assert_eq!(de.class, ArrayClass::Double);
        assert_eq!(de.real, signal(50), "{order:?}");
        assert_eq!(
            numeric(file.variable("X105_FE_time").expect("FE")).real,
            signal(40)
        );
        assert_eq!(
            file.variable("X105RPM").and_then(MatValue::scalar),
            Some(1797.0)
        );
    }
}

#[test]
fn every_numeric_storage_type_decodes() {
    let values = [0.0, 1.0, 7.0, 100.0, 127.0];
    let signed = [-128.0, -1.0, 0.0, 5.0, 127.0];
    let cases = [
        (MX_INT8, MI_INT8, &signed),
        (MX_UINT8, MI_UINT8, &values),
        (MX_INT16, MI_INT16, &signed),
        (MX_UINT16, MI_UINT16, &values),
        (MX_INT32, MI_INT32, &signed),
        (MX_UINT32, MI_UINT32, &values),
        (MX_INT64, MI_INT64, &signed),
        (MX_UINT64, MI_UINT64, &values),
        (MX_SINGLE, MI_SINGLE, &signed),
        // MATLAB stores doubles holding small integers as miUINT8/miINT16 to save space.
        (MX_DOUBLE, MI_UINT8, &values),
        (MX_DOUBLE, MI_INT16, &signed),
    ];
    for order in [Order::Little, Order::Big] {
        for (class, storage, data) in cases {
            let value = Value::Numeric {
                class,
                storage,
                dims: vec![1, data.len() as i32],
                real: data.to_vec(),
                imag: None,
                logical: false,
            };
            let bytes = MatBuilder::new(order).variable("v", &value).build();
            let file = mat5::parse(&bytes)
                .unwrap_or_else(|e| panic!("class {class} storage {storage}: {e}"));
            let got = numeric(file.variable("v").expect("v"));
            assert_eq!(
                got.real,
                data.to_vec(),
                "class {class} storage {storage} {order:?}"
            );
            assert_eq!(got.class, ArrayClass::from_code(class));
        }
    }
}

#[test]
fn nested_structs_text_cells_complex_and_logical_are_read() {
    let inner = Value::Struct(vec![("x".into(), Value::column(&[1.0, 2.0, 3.0]))]);
    let outer = Value::Struct(vec![
        ("inner".into(), inner),
        ("label".into(), Value::Text("outer race, 6 o'clock".into())),
        ("empty".into(), Value::Cell(vec![])),
    ]);
    let cell = Value::Cell(vec![Value::Text("a".into()), Value::scalar(2.0)]);
    let complex = Value::Numeric {
        class: MX_DOUBLE,
        storage: MI_DOUBLE,
        dims: vec![1, 2],
        real: vec![1.0, 2.0],
        imag: Some(vec![-1.0, 0.5]),
        logical: false,
    };
    let logical = Value::Numeric {
        class: MX_UINT8,
        storage: MI_UINT8,
        dims: vec![1, 3],
        real: vec![1.0, 0.0, 1.0],
        imag: None,
        logical: true,
    };
    let bytes = MatBuilder::new(Order::Little)
        .variable("s", &outer)
        .variable("c", &cell)
        .compressed_variable("z", &complex)
        .variable("mask", &logical)
        .build();
    let file = mat5::parse(&bytes).expect("valid file");
    assert_eq!(
        numeric(file.lookup("s.inner.x").expect("s.inner.x")).real,
        [1.0, 2.0, 3.0]
    );
    assert_eq!(
        file.lookup("s.label").and_then(MatValue::as_text),
        Some("outer race, 6 o'clock")
    );
    assert!(file.lookup("s.missing").is_none());
    match file.variable("c") {
        Some(MatValue::Cell(c)) => {
            assert_eq!(c.cells.len(), 2);
            assert_eq!(c.cells[0].as_text(), Some("a"));
            assert_eq!(c.cells[1].scalar(), Some(2.0));
        }
        other => panic!("c should be a cell, got {other:?}"),
    }
    let z = numeric(file.variable("z").expect("z"));
    assert!(z.is_complex);
    assert_eq!(z.real, [1.0, 2.0]);
    let mask = numeric(file.variable("mask").expect("mask"));
    assert!(mask.is_logical);
    assert_eq!(mask.real, [1.0, 0.0, 1.0]);
}

#[test]
fn sparse_arrays_are_skipped_and_later_variables_still_read() {
    let sparse = Value::Raw {
        class: MX_SPARSE,
        dims: vec![3, 3],
        payload: element(MI_INT32, &[0; 4], Order::Little),
    };
    let bytes = MatBuilder::new(Order::Little)
        .variable("sp", &sparse)
        .variable("x", &Value::column(&[4.0, 5.0]))
        .build();
    let file = mat5::parse(&bytes).expect("valid file");
    assert!(matches!(
        file.variable("sp"),
        Some(MatValue::Unsupported {
            class: ArrayClass::Sparse,
            ..
        })
    ));
    assert_eq!(numeric(file.variable("x").expect("x")).real, [4.0, 5.0]);
}

#[test]
fn mfpt_like_struct_becomes_a_recording_with_rate_and_speed() {
    let rec = read_mat_bytes(&mfpt_like().build(), Path::new("mfpt.mat")).expect("valid file");
    let gs = rec.channel(None).expect("the only signal");
    assert_eq!(gs.name, "bearing.gs");
    assert_eq!(gs.unit, Some(Unit::G));
    assert_eq!(gs.samples, signal(64));
    assert_eq!(
        rec.channel(Some("gs")).expect("short name").name,
        "bearing.gs"
    );
    assert_eq!(rec.sample_rate_hz, Some(48828.0));
    assert_eq!(rec.sample_rate_source, Some(SampleRateSource::File));
    assert_eq!(rec.rpm, Some(1500.0));
    assert_eq!(rec.scalar("bearing.load"), Some(25.0));
    assert_eq!(rec.scalar("BPFO"), Some(81.125));
}

#[test]
fn cwru_like_file_gives_speed_short_names_and_a_rate_only_from_the_name() {
    let bytes = MatBuilder::new(Order::Little)
        .variable("X105_DE_time", &Value::column(&signal(30)))
        .variable("X105_FE_time", &Value::column(&signal(30)))
        .variable("X105_BA_time", &Value::column(&signal(30)))
        .variable("X105RPM", &Value::scalar(1797.0))
        .build();
    let rec = read_mat_bytes(&bytes, Path::new("data/12k_Drive_End_IR007_0_105.mat"))
        .expect("valid file");
    assert_eq!(rec.rpm, Some(1797.0));
    assert_eq!(rec.sample_rate_hz, Some(12_000.0));
    assert_eq!(rec.sample_rate_source, Some(SampleRateSource::FileName));
    for (short, full) in [
        ("DE", "X105_DE_time"),
        ("fe", "X105_FE_time"),
        ("BA", "X105_BA_time"),
    ] {
        let ch = rec.channel(Some(short)).expect("short name");
        assert_eq!(ch.name, full);
        assert_eq!(ch.unit, Some(Unit::G));
    }
    assert_eq!(
        rec.channel(Some("X105_FE_time")).expect("exact").name,
        "X105_FE_time"
    );
    let no_default = rec
        .channel(None)
        .expect_err("three signals: no default")
        .to_string();
    for name in ["X105_DE_time", "X105_FE_time", "X105_BA_time"] {
        assert!(no_default.contains(name), "{no_default}");
    }
    let unknown = rec
        .channel(Some("XY"))
        .expect_err("no such channel")
        .to_string();
    assert!(unknown.contains("X105_BA_time"), "{unknown}");

    let normal = read_mat_bytes(&bytes, Path::new("normal_0_97.mat")).expect("valid file");
    assert_eq!(normal.sample_rate_hz, Some(48_000.0));
    let plain = read_mat_bytes(&bytes, Path::new("105.mat")).expect("valid file");
    assert_eq!(plain.sample_rate_hz, None);
    assert_eq!(plain.sample_rate_source, None);
}

#[test]
fn matrices_split_into_channels_along_their_short_dimension() {
    let matrix = |rows: i32, cols: i32| Value::Numeric {
        class: MX_DOUBLE,
        storage: MI_DOUBLE,
        dims: vec![rows, cols],
        real: (0..rows * cols).map(f64::from).collect(),
        imag: None,
        logical: false,
    };
    let bytes = MatBuilder::new(Order::Little)
        .variable("tall", &matrix(5, 2))
        .variable("wide", &matrix(2, 4))
        .build();
    let rec = read_mat_bytes(&bytes, Path::new("m.mat")).expect("valid file");
    assert_eq!(
        rec.channel_names(),
        ["tall[0]", "tall[1]", "wide[0]", "wide[1]"]
    );
    // Column-major: tall column 1 holds 5..9; wide row 1 holds 1, 3, 5, 7.
    assert_eq!(rec.channels[1].samples, [5.0, 6.0, 7.0, 8.0, 9.0]);
    assert_eq!(rec.channels[3].samples, [1.0, 3.0, 5.0, 7.0]);
    assert_eq!(rec.channels[0].unit, None);
}

#[test]
fn a_short_name_matching_two_records_is_ambiguous() {
    // Some CWRU files hold the signals of two records (e.g. X098 and X099).
    let bytes = MatBuilder::new(Order::Little)
        .variable("X098_DE_time", &Value::column(&signal(8)))
        .variable("X099_DE_time", &Value::column(&signal(8)))
        .variable("X099RPM", &Value::scalar(1772.0))
        .variable("X098RPM", &Value::scalar(1797.0))
        .build();
    let rec = read_mat_bytes(&bytes, Path::new("x.mat")).expect("valid file");
    let err = rec.channel(Some("DE")).expect_err("two DE signals");
    let text = err.to_string();
    assert!(
        text.contains("ambiguous")
            && text.contains("X098_DE_time")
            && text.contains("X099_DE_time"),
        "{text}"
    );
    assert_eq!(
        rec.channel(Some("X099_DE_time")).map(|c| c.samples.len()),
        Ok(8)
    );
    // The speed is the one of the first signal's record, not the first speed in the file.
    assert_eq!(rec.rpm, Some(1797.0));
}

#[test]
fn file_without_a_signal_is_an_error_naming_its_variables() {
    let bytes = MatBuilder::new(Order::Little)
        .variable("speed", &Value::scalar(3.0))
        .build();
    let err = read_mat_bytes(&bytes, Path::new("x.mat")).expect_err("no signal");
    assert!(matches!(err, ReadError::NoSignal { .. }));
    assert!(err.to_string().contains("speed"), "{err}");
}
