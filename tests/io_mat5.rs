//! The MATLAB v5 reader on small files built byte by byte: every supported part of the
//! format, and malformed input (truncations, flipped bytes, absurd lengths) that must give
//! a typed error and never a panic.

mod common;

use std::path::Path;

use bearing_monitor::io::mat5::{self, ArrayClass, Limits, MatError, MatValue};
use bearing_monitor::io::{read_mat_bytes, ReadError, SampleRateSource, Unit};
use common::mat_builder::*;

fn signal(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| (i as f64 * 0.37).sin() * 1.5 + 0.25)
        .collect()
}

fn numeric(v: &MatValue) -> &mat5::NumericArray {
    v.as_numeric().expect("a numeric array")
}

/// A CWRU-like file: two signals and a speed, one of them compressed.
fn cwru_like(order: Order) -> MatBuilder {
    MatBuilder::new(order)
        .variable("X105_DE_time", &Value::column(&signal(50)))
        .compressed_variable("X105_FE_time", &Value::column(&signal(40)))
        .variable("X105RPM", &Value::scalar(1797.0))
}

/// An MFPT-like file: a compressed struct `bearing` plus loose scalars.
fn mfpt_like() -> MatBuilder {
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
    assert_eq!(gs.unit, Unit::G);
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
        assert_eq!(ch.unit, Unit::G);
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
fn file_without_a_signal_is_an_error_naming_its_variables() {
    let bytes = MatBuilder::new(Order::Little)
        .variable("speed", &Value::scalar(3.0))
        .build();
    let err = read_mat_bytes(&bytes, Path::new("x.mat")).expect_err("no signal");
    assert!(matches!(err, ReadError::NoSignal { .. }));
    assert!(err.to_string().contains("speed"), "{err}");
}

#[test]
fn headers_of_other_formats_are_refused() {
    let valid = cwru_like(Order::Little).build();
    let mut v73 = valid.clone();
    v73[..10].copy_from_slice(b"MATLAB 7.3");
    assert!(matches!(
        mat5::parse(&v73),
        Err(MatError::Unsupported { .. })
    ));
    let mut v4 = valid.clone();
    v4[..4].copy_from_slice(&[0, 0, 0, 0]);
    assert!(matches!(
        mat5::parse(&v4),
        Err(MatError::Unsupported { .. })
    ));
    let mut endian = valid.clone();
    endian[126..128].copy_from_slice(b"XX");
    let err = mat5::parse(&endian).expect_err("bad endian indicator");
    assert!(err.to_string().contains("endian"), "{err}");
    assert!(matches!(
        mat5::parse(&valid[..100]),
        Err(MatError::Truncated { part: "header", .. })
    ));
}

#[test]
fn every_truncation_is_an_error_except_at_element_boundaries() {
    for builder in [cwru_like(Order::Little), cwru_like(Order::Big), mfpt_like()] {
        let full = mat5::parse(builder.bytes()).expect("valid file");
        for len in 0..builder.bytes().len() {
            let result = mat5::parse(&builder.bytes()[..len]);
            let at_boundary = builder.boundaries().contains(&len);
            match result {
                Ok(file) => {
                    assert!(at_boundary, "prefix of {len} bytes parsed without error");
                    assert!(file.variables.len() < full.variables.len());
                    assert_eq!(file.variables[..], full.variables[..file.variables.len()]);
                }
                Err(e) => assert!(!at_boundary, "prefix of {len} bytes (a boundary): {e}"),
            }
        }
    }
}

#[test]
fn truncation_errors_name_the_part_and_offset() {
    let bytes = cwru_like(Order::Little).build();
    // Cut inside the first array's data: 128 header + 8 tag + 16 flags + 16 dims + 16 name.
    let err = mat5::parse(&bytes[..128 + 8 + 16 + 16 + 16 + 12]).expect_err("truncated");
    let text = err.to_string();
    assert!(text.contains("top-level data element"), "{text}");
    // The location is where the missing payload starts: right after the 8-byte tag.
    assert!(text.contains("at byte 136"), "{text}");
    assert!(matches!(err, MatError::Truncated { .. }));
}

#[test]
fn flipped_bytes_never_panic() {
    for builder in [cwru_like(Order::Little), mfpt_like()] {
        let valid = builder.build();
        for at in 0..valid.len() {
            for mask in [0xFFu8, 0x80, 0x01] {
                let mut bytes = valid.clone();
                bytes[at] ^= mask;
                // The result may be Ok (a flipped sample value) or Err; it must return.
                let _ = mat5::parse(&bytes);
                let _ = read_mat_bytes(&bytes, Path::new("flipped.mat"));
            }
        }
    }
}

/// A top-level miMATRIX built from raw payload elements.
fn raw_matrix(payload: &[u8]) -> Vec<u8> {
    MatBuilder::new(Order::Little)
        .raw(&element(MI_MATRIX, payload, Order::Little))
        .build()
}

fn flags(class: u8) -> Vec<u8> {
    let mut p = u32::from(class).to_le_bytes().to_vec();
    p.extend([0; 4]);
    element(MI_UINT32, &p, Order::Little)
}

fn dims(d: &[i32]) -> Vec<u8> {
    let raw: Vec<u8> = d.iter().flat_map(|v| v.to_le_bytes()).collect();
    element(MI_INT32, &raw, Order::Little)
}

#[test]
fn absurd_dimensions_and_counts_are_errors_without_huge_allocations() {
    let name = small_element(MI_INT8, b"a", Order::Little);
    let tiny_data = element(MI_DOUBLE, &1.0f64.to_le_bytes(), Order::Little);
    let cases: Vec<(&str, Vec<u8>)> = vec![
        (
            "huge double",
            [
                flags(MX_DOUBLE),
                dims(&[i32::MAX, i32::MAX]),
                name.clone(),
                tiny_data.clone(),
            ]
            .concat(),
        ),
        (
            "overflowing product",
            [
                flags(MX_DOUBLE),
                dims(&[i32::MAX; 6]),
                name.clone(),
                tiny_data.clone(),
            ]
            .concat(),
        ),
        (
            "negative dim",
            [
                flags(MX_DOUBLE),
                dims(&[-1, 1]),
                name.clone(),
                tiny_data.clone(),
            ]
            .concat(),
        ),
        (
            "no dims",
            [
                flags(MX_DOUBLE),
                element(MI_INT32, &[], Order::Little),
                name.clone(),
            ]
            .concat(),
        ),
        (
            "huge cell",
            [flags(MX_CELL), dims(&[65_535, 65_535]), name.clone()].concat(),
        ),
        (
            "huge struct",
            [
                flags(MX_STRUCT),
                dims(&[100_000, 100_000]),
                name.clone(),
                small_element(MI_INT32, &4i32.to_le_bytes(), Order::Little),
                element(MI_INT8, b"abc\0def\0", Order::Little),
            ]
            .concat(),
        ),
        (
            "field names not a multiple",
            [
                flags(MX_STRUCT),
                dims(&[1, 1]),
                name.clone(),
                small_element(MI_INT32, &3i32.to_le_bytes(), Order::Little),
                element(MI_INT8, b"abcd", Order::Little),
            ]
            .concat(),
        ),
        (
            "wrong count",
            [
                flags(MX_DOUBLE),
                dims(&[3, 1]),
                name.clone(),
                tiny_data.clone(),
            ]
            .concat(),
        ),
        (
            "text as data",
            [
                flags(MX_DOUBLE),
                dims(&[1, 1]),
                name.clone(),
                element(MI_UTF8, b"12345678", Order::Little),
            ]
            .concat(),
        ),
        (
            "small element over 4 bytes",
            [
                flags(MX_DOUBLE),
                0x0008_0005u32.to_le_bytes().to_vec(),
                vec![0; 4],
            ]
            .concat(),
        ),
    ];
    for (what, payload) in cases {
        let result = mat5::parse(&raw_matrix(&payload));
        assert!(result.is_err(), "{what}: {result:?}");
    }
    // A length field far beyond the file.
    let mut huge_tag = MI_MATRIX.to_le_bytes().to_vec();
    huge_tag.extend(u32::MAX.to_le_bytes());
    let err =
        mat5::parse(&MatBuilder::new(Order::Little).raw(&huge_tag).build()).expect_err("huge");
    assert!(matches!(err, MatError::Truncated { needed, .. } if needed == u64::from(u32::MAX)));
}

#[test]
fn decompression_is_bounded_by_the_limit() {
    // 8 MiB of zeros compress to a few kB.
    let payload = [
        flags(MX_UINT8),
        dims(&[8 << 20, 1]),
        small_element(MI_INT8, b"z", Order::Little),
        element(MI_UINT8, &vec![0u8; 8 << 20], Order::Little),
    ]
    .concat();
    let compressed = zlib(&element(MI_MATRIX, &payload, Order::Little));
    assert!(compressed.len() < 64 << 10);
    let mut el = MI_COMPRESSED.to_le_bytes().to_vec();
    el.extend((compressed.len() as u32).to_le_bytes());
    el.extend(compressed);
    let bytes = MatBuilder::new(Order::Little).raw(&el).build();
    let small = Limits {
        max_decompressed_bytes: 1 << 20,
        ..Limits::default()
    };
    let err = mat5::parse_with_limits(&bytes, &small).expect_err("over the limit");
    assert!(matches!(err, MatError::LimitExceeded { .. }), "{err}");
    let file = mat5::parse(&bytes).expect("within the default limit");
    assert_eq!(numeric(file.variable("z").expect("z")).len(), 8 << 20);
}

#[test]
fn corrupt_zlib_is_an_error() {
    let mut bytes = mfpt_like().build();
    // Overwrite the middle of the compressed stream.
    for b in bytes.iter_mut().skip(150).take(40) {
        *b = 0x5A;
    }
    assert!(mat5::parse(&bytes).is_err());
}

#[test]
fn nesting_depth_is_bounded() {
    let nest = |levels: usize| {
        let mut v = Value::scalar(1.0);
        for _ in 0..levels {
            v = Value::Struct(vec![("a".into(), v)]);
        }
        MatBuilder::new(Order::Little).variable("s", &v).build()
    };
    let ok = mat5::parse(&nest(10)).expect("10 levels");
    let path = format!("s{}", ".a".repeat(9));
    assert!(ok.lookup(&path).and_then(MatValue::as_struct).is_some());
    let err = mat5::parse(&nest(40)).expect_err("40 levels");
    assert!(matches!(err, MatError::LimitExceeded { .. }), "{err}");
}

mod fuzz {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

        #[test]
        fn random_bytes_after_a_valid_header_never_panic(body in proptest::collection::vec(any::<u8>(), 0..600)) {
            let mut bytes = MatBuilder::new(Order::Little).build();
            bytes.extend(body);
            let _ = mat5::parse(&bytes);
            let _ = read_mat_bytes(&bytes, Path::new("fuzz.mat"));
        }

        #[test]
        fn mutated_valid_files_never_panic(
            edits in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..8),
            cut in any::<prop::sample::Index>(),
            compressed in any::<bool>(),
        ) {
            let mut bytes = if compressed { mfpt_like().build() } else { cwru_like(Order::Big).build() };
            for (at, value) in edits {
                let i = at.index(bytes.len());
                bytes[i] = value;
            }
            let keep = 128 + cut.index(bytes.len() - 128);
            let _ = mat5::parse(&bytes[..keep]);
            let _ = read_mat_bytes(&bytes, Path::new("fuzz.mat"));
        }
    }
}
