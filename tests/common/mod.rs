//! Shared helpers of the integration tests: where the real recordings are, and their
//! manifest. Each test crate compiles this module on its own, so not every crate uses
//! every item.
#![allow(dead_code)]

pub mod mat_builder;
pub mod mat_fixtures;
pub mod ros_procs;
pub mod run_up;

use std::path::PathBuf;

/// A fresh folder under the system temp dir (removed when dropped).
pub struct TempDir(pub PathBuf);

impl TempDir {
    pub fn new(tag: &str) -> TempDir {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0);
        let dir =
            std::env::temp_dir().join(format!("bearing-{tag}-{}-{nanos}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Environment variable that points at the recordings folder.
pub const DATA_DIR_ENV: &str = "BEARING_DATA_DIR";

/// The recordings folder: `$BEARING_DATA_DIR`, else `<crate>/../shared/data`.
///
/// Panics with the reason when the folder is missing: the tests that call it are
/// `#[ignore]`d and run only on purpose, so a missing folder must fail, never pass.
pub fn data_dir() -> PathBuf {
    let dir = std::env::var_os(DATA_DIR_ENV)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/data"));
    assert!(
        dir.is_dir(),
        "recordings folder {} not found: set {DATA_DIR_ENV} to the folder holding \
         MANIFEST.tsv, cwru/ and mfpt/ (e.g. /work/shared/data)",
        dir.display()
    );
    dir
}

/// Path of one recording, e.g. `recording_path("cwru/12k_Drive_End_IR007_0_105.mat")`.
/// Panics when the file is missing.
pub fn recording_path(name: &str) -> PathBuf {
    let path = data_dir().join(name);
    assert!(
        path.is_file(),
        "recording {} not found in the data folder (see {DATA_DIR_ENV})",
        path.display()
    );
    path
}

/// One row of MANIFEST.tsv (the library's parser: one place for the format).
pub type ManifestEntry = bearing_monitor::evaluation::ManifestRow;

/// All rows of MANIFEST.tsv. Panics (naming the file and the line) when the manifest is
/// missing or a row does not parse.
pub fn manifest() -> Vec<ManifestEntry> {
    let path = data_dir().join("MANIFEST.tsv");
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    bearing_monitor::evaluation::parse_manifest(&text)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The manifest row of `path` (relative to the data folder). Panics when absent.
pub fn manifest_entry(path: &str) -> ManifestEntry {
    manifest()
        .into_iter()
        .find(|e| e.path == path)
        .unwrap_or_else(|| panic!("MANIFEST.tsv has no row for {path}"))
}

/// The arguments of `bearing bag write --recording <data>/name --bearing B --channel C
/// --out OUT --start-s 1.7e9` (10 s at most, speeds at 10 Hz, batches of `batch`).
pub fn recording_bag_args(
    name: &str,
    bearing: &str,
    channel: &str,
    out: &std::path::Path,
    batch: usize,
) -> bearing_monitor::cli::bag::WriteArgs {
    bearing_monitor::cli::bag::WriteArgs {
        recording: Some(recording_path(name)),
        sim: false,
        out: out.to_path_buf(),
        bearing: bearing.into(),
        channel: Some(channel.into()),
        rpm: None,
        fs: None,
        batch,
        frame_id: None,
        speed_rate_hz: 10.0,
        start_s: Some(1_700_000_000.0),
        duration_s: 10.0,
        defect_um: 0.0,
        load_n: 50.0,
        seed: 1,
        repeat: 1,
    }
}
