//! Recording readers (an imperative shell): MATLAB v5 `.mat` (CWRU, MFPT), WAV and CSV
//! files into one [`Recording`] of named channels with sample rate, speed and unit.
//!
//! Entry point: [`read_recording`]; then [`Recording::channel`] picks a signal
//! (`"DE"`, `"gs"`, an exact name, or the only one).

pub mod csv;
mod error;
pub mod mat5;
mod mat_recording;
mod recording;
pub mod wav;

pub use error::{ChannelError, ReadError};
pub use mat_recording::read_mat_bytes;
pub use recording::{read_recording, Channel, Recording, SampleRateSource, Unit, MAX_FILE_BYTES};
