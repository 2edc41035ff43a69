//! Recording readers (an imperative shell): MATLAB v5 `.mat` (CWRU, MFPT), WAV and CSV
//! files into one [`Recording`] of named channels with sample rate, speed and unit.
//!
//! Entry point: [`read_recording`] (dispatch on the extension); then
//! [`Recording::channel`] picks a signal: an exact name, a short name (`"DE"`, `"FE"`,
//! `"BA"` for CWRU `X<nnn>_DE_time`..., `"gs"` for MFPT `bearing.gs`), or `None` for the
//! only signal of the file.
//!
//! What the files state, and what they do not:
//! - CWRU `.mat`: signals in g, speed `X<nnn>RPM` in r/min, **no sample rate**. The
//!   12 kHz records (`12k_*`) are 12 000 Hz, the 48 kHz ones (`48k_*`) and the normal
//!   baselines (`normal_*`) 48 000 Hz; the reader infers that from the file name and
//!   says so ([`SampleRateSource::FileName`]); a caller's `--fs` should override it.
//! - MFPT `.mat`: struct `bearing`: `gs` (g), `sr` (Hz), `rate` (shaft Hz, so
//!   `rpm = 60 * rate`), `load` (text, kept as the scalar `bearing.load`).
//! - WAV: rate from the header, channels `ch0`, `ch1`..., unit unknown (see [`wav`]).
//! - CSV: header names, optional time column for the rate, units in brackets (see [`csv`]);
//!   [`csv::write_csv`] writes files it reads back.
//! - FEMTO / PRONOSTIA run-to-failure folders of `acc_NNNNN.csv` snapshots: [`femto`].
//! - The trend store (SQLite: trend points and engine states per channel): [`trend_store`].

pub mod csv;
mod error;
pub mod femto;
pub mod mat5;
mod mat_recording;
mod recording;
pub mod trend_store;
pub mod wav;

pub use error::{ChannelError, ReadError};
pub use mat_recording::read_mat_bytes;
pub use recording::{
    read_recording, read_recording_at, Channel, Recording, SampleRateSource, Unit, MAX_FILE_BYTES,
};
