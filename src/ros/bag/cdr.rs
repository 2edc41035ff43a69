//! Serialized messages as rosbag2 stores them: the 4-byte encapsulation header (CDR,
//! little or big endian) followed by the CDR body, written by the same serializer that
//! ros2-client (RustDDS) puts on the wire (`cdr-encoding`).

use byteorder::{BigEndian, LittleEndian};
use serde::de::DeserializeOwned;
use serde::Serialize;

/// Encapsulation header of plain CDR, little endian (what rclcpp/rclpy write on x86/ARM).
pub const CDR_LE_HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];
/// Encapsulation header of plain CDR, big endian.
pub const CDR_BE_HEADER: [u8; 4] = [0x00, 0x00, 0x00, 0x00];

/// `msg` as a serialized message: the CDR_LE header and the little-endian CDR body.
pub fn encode<M: Serialize>(msg: &M) -> Result<Vec<u8>, String> {
    let body = cdr_encoding::to_vec::<M, LittleEndian>(msg).map_err(|e| e.to_string())?;
    let mut out = Vec::with_capacity(body.len() + 4);
    out.extend_from_slice(&CDR_LE_HEADER);
    out.extend_from_slice(&body);
    Ok(out)
}

/// The message in a serialized message (CDR, either byte order; the options bytes are
/// ignored). Truncated or garbled data is an error, never a panic.
pub fn decode<M: DeserializeOwned>(data: &[u8]) -> Result<M, String> {
    let (header, body) = data.split_first_chunk::<4>().ok_or_else(|| {
        format!(
            "{} bytes: shorter than the encapsulation header",
            data.len()
        )
    })?;
    let decoded = match [header[0], header[1]] {
        [0x00, 0x01] => cdr_encoding::from_bytes::<M, LittleEndian>(body),
        [0x00, 0x00] => cdr_encoding::from_bytes::<M, BigEndian>(body),
        other => {
            return Err(format!(
                "unsupported encapsulation {other:02x?} (not plain CDR)"
            ))
        }
    };
    decoded.map(|(m, _)| m).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ros::messages::std_msgs::Header;
    use crate::ros::messages::VibrationBatch;

    #[test]
    fn round_trip_and_known_layout() {
        let m = VibrationBatch {
            header: Header {
                stamp: crate::ros::messages::builtin_interfaces::Time { sec: 3, nanosec: 5 },
                frame_id: "DE".into(),
            },
            sample_rate: 12_000.0,
            unit: "g".into(),
            samples: vec![1.0, -2.5],
        };
        let data = encode(&m).unwrap();
        // header, sec, nanosec, frame_id length 3 ("DE\0")
        assert_eq!(&data[..4], &CDR_LE_HEADER);
        assert_eq!(&data[4..16], &[3, 0, 0, 0, 5, 0, 0, 0, 3, 0, 0, 0]);
        assert_eq!(&data[16..19], b"DE\0");
        let back: VibrationBatch = decode(&data).unwrap();
        assert_eq!(back, m);
        for n in 0..data.len() {
            assert!(
                decode::<VibrationBatch>(&data[..n]).is_err(),
                "truncated at {n}"
            );
        }
        assert!(decode::<VibrationBatch>(&[0x01, 0x01, 0, 0, 0]).is_err());
    }
}
