//! WAV recordings (hound): integer PCM (8..32 bit) and 32-bit float, any channel count.
//!
//! Channels are named `ch0`, `ch1`, ... in file order. Integer samples are scaled to
//! full scale +-1 (divided by 2^(bits-1)); float samples are kept as stored. The unit is
//! unit `None`; the sample rate is the header's.

use std::io::Cursor;
use std::path::Path;

use hound::{SampleFormat, WavReader};

use super::error::ReadError;
use super::recording::{Channel, Recording, SampleRateSource};

/// Reads a WAV file held in memory; `source` names it in errors and the result.
pub fn read_wav_bytes(bytes: &[u8], source: &Path) -> Result<Recording, ReadError> {
    let fail = |reason: String| ReadError::Wav {
        path: source.to_path_buf(),
        reason,
    };
    let reader = WavReader::new(Cursor::new(bytes)).map_err(|e| fail(format!("header: {e}")))?;
    let spec = reader.spec();
    let n_channels = usize::from(spec.channels);
    if n_channels == 0 {
        return Err(fail("header: zero channels".to_string()));
    }
    if spec.sample_rate == 0 {
        return Err(fail("header: sample rate 0 Hz".to_string()));
    }
    let bytes_per_sample = usize::from(spec.bits_per_sample).div_ceil(8).max(1);
    // The header's sample count is only a claim: never reserve more than the bytes hold.
    let claimed = usize::try_from(reader.len()).unwrap_or(usize::MAX);
    let capacity = claimed.min(bytes.len() / bytes_per_sample) / n_channels;
    let mut channels: Vec<Vec<f64>> = (0..n_channels)
        .map(|_| Vec::with_capacity(capacity))
        .collect();
    let interleaved = decode_samples(reader, &spec).map_err(|e| fail(format!("samples: {e}")))?;
    if interleaved.len() % n_channels != 0 {
        return Err(fail(format!(
            "samples: {} samples do not fill whole frames of {n_channels} channels",
            interleaved.len()
        )));
    }
    for frame in interleaved.chunks_exact(n_channels) {
        for (channel, &v) in channels.iter_mut().zip(frame) {
            channel.push(v);
        }
    }
    Ok(Recording {
        source: source.to_path_buf(),
        channels: channels
            .into_iter()
            .enumerate()
            .map(|(k, samples)| Channel {
                name: format!("ch{k}"),
                samples,
                unit: None,
            })
            .collect(),
        sample_rate_hz: Some(f64::from(spec.sample_rate)),
        sample_rate_source: Some(SampleRateSource::File),
        rpm: None,
        scalars: Vec::new(),
        comments: Vec::new(),
    })
}

/// All samples, interleaved, as f64 (integers scaled to +-1 full scale).
fn decode_samples(
    mut reader: WavReader<Cursor<&[u8]>>,
    spec: &hound::WavSpec,
) -> Result<Vec<f64>, String> {
    match (spec.sample_format, spec.bits_per_sample) {
        (SampleFormat::Float, 32) => reader
            .samples::<f32>()
            .map(|s| s.map(f64::from).map_err(|e| e.to_string()))
            .collect(),
        (SampleFormat::Int, bits @ 1..=32) => {
            let full_scale = f64::from(1u32 << (bits - 1));
            reader
                .samples::<i32>()
                .map(|s| {
                    s.map(|v| f64::from(v) / full_scale)
                        .map_err(|e| e.to_string())
                })
                .collect()
        }
        (format, bits) => Err(format!(
            "unsupported sample format {format:?} with {bits} bits"
        )),
    }
}
