//! The MATLAB v5 reader on malformed input: truncations at every length, flipped bytes,
//! absurd dimensions and counts, zlib bombs and deep nesting give a typed error, never a
//! panic or a huge allocation; plus a bounded fuzz.

mod common;

use std::path::Path;

use bearing_monitor::io::mat5::{self, Limits, MatError, MatValue};
use bearing_monitor::io::read_mat_bytes;
use common::mat_builder::*;
use common::mat_fixtures::{cwru_like, mfpt_like};

fn numeric(v: &MatValue) -> &mat5::NumericArray {
    v.as_numeric().expect("a numeric array")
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
fn decoded_values_are_bounded_by_the_limit() {
    // 1-byte integers become 8-byte f64: the value budget caps that expansion.
    let bytes = MatBuilder::new(Order::Little)
        .variable("a", &Value::column(&[1.0; 600]))
        .variable("b", &Value::column(&[2.0; 600]))
        .build();
    let tight = Limits {
        max_values: 1000,
        ..Limits::default()
    };
    let err = mat5::parse_with_limits(&bytes, &tight).expect_err("1200 values > 1000");
    assert!(matches!(err, MatError::LimitExceeded { .. }), "{err}");
    let roomy = Limits {
        max_values: 1200,
        ..Limits::default()
    };
    assert_eq!(
        mat5::parse_with_limits(&bytes, &roomy).map(|f| f.variables.len()),
        Ok(2)
    );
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
