//! `bearing diagnose`: read a recording, run `diagnosis::analyze`, print text or JSON,
//! optionally plot the envelope spectrum and the kurtogram.

use crate::bearing::{Bearing, Catalog};
use crate::diagnosis::{self, AnalysisConfig, BandChoice, Diagnosis, Expectation, Fault, Unit};
use crate::io::{read_recording_at, SampleRateSource};
use anyhow::{bail, Context, Result};
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct DiagnoseArgs {
    /// Recording: .mat (CWRU, MFPT), .wav or .csv.
    pub file: PathBuf,
    /// Bearing id from the catalog (params/bearings.yaml), e.g. SKF-6205.
    #[arg(long)]
    pub bearing: String,
    /// Shaft speed [r/min] (overrides the file's).
    #[arg(long, allow_negative_numbers = true)]
    pub rpm: Option<f64>,
    /// Estimate the shaft speed from the vibration, searched +-15 % around this nameplate
    /// speed [r/min], and diagnose at the estimate (for files without a usable speed).
    #[arg(long, value_name = "NOMINAL_RPM", conflicts_with = "rpm")]
    pub speed_estimate: Option<f64>,
    /// Sample rate [Hz] (overrides the file's or the one implied by its name).
    #[arg(long, allow_negative_numbers = true)]
    pub fs: Option<f64>,
    /// Channel: exact name or DE / FE / BA / gs. Default: the only one, else DE.
    #[arg(long)]
    pub channel: Option<String>,
    /// Fixed demodulation band LOW,HIGH [Hz] instead of the kurtogram's.
    #[arg(long, value_parser = parse_band)]
    pub band: Option<(f64, f64)>,
    /// Skip cepstral pre-whitening (paths M2/M3 then use the raw signal).
    #[arg(long)]
    pub no_prewhiten: bool,
    /// Unit of the samples when the file does not say: g or m/s2.
    #[arg(long)]
    pub unit: Option<String>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Write a PNG: envelope spectrum with the family lines, and the kurtogram.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Radial bearing load for the model's amplitude-versus-defect curve [N].
    #[arg(long, default_value_t = 50.0, allow_negative_numbers = true)]
    pub load_n: f64,
    /// Calibration gain for this machine (from a known state): measured line amplitude x
    /// gain = the model's amplitude. Without it the equivalent defect size is relative.
    #[arg(long, allow_negative_numbers = true)]
    pub calibration_gain: Option<f64>,
    /// Do not run the defect model (no equivalent defect size).
    #[arg(long)]
    pub no_model: bool,
}

fn parse_band(s: &str) -> std::result::Result<(f64, f64), String> {
    let (a, b) = s
        .split_once(',')
        .ok_or_else(|| format!("expected LOW,HIGH in Hz, got `{s}`"))?;
    let low: f64 = a
        .trim()
        .parse()
        .map_err(|e| format!("band low `{a}`: {e}"))?;
    let high: f64 = b
        .trim()
        .parse()
        .map_err(|e| format!("band high `{b}`: {e}"))?;
    if !(low.is_finite() && high.is_finite() && low >= 0.0 && high > low) {
        return Err(format!(
            "band must satisfy 0 <= LOW < HIGH, got {low},{high}"
        ));
    }
    Ok((low, high))
}

/// Everything the diagnosis needs from a file and the options.
pub struct Input {
    pub samples: Vec<f64>,
    pub fs: f64,
    pub unit: Unit,
    pub shaft_hz: f64,
    pub channel: String,
    /// The file's comment lines (shown: they may say what the signal is).
    pub comments: Vec<String>,
    /// The speed estimated from the vibration (`--speed-estimate`).
    pub speed_estimate: Option<super::speed_estimate::CliSpeedEstimate>,
}

/// Read the file and resolve channel, rate, unit and speed (errors name what is missing).
pub fn load_input(args: &DiagnoseArgs) -> Result<Input> {
    let rec = read_recording_at(&args.file, args.fs)
        .with_context(|| format!("reading {}", args.file.display()))?;
    let channel = match rec.channel(args.channel.as_deref()) {
        Ok(c) => c,
        Err(e) if args.channel.is_none() => rec.channel(Some("DE")).map_err(|_| e)?,
        Err(e) => return Err(e.into()),
    };
    let fs = match (args.fs, rec.sample_rate_hz) {
        (Some(fs), _) => fs,
        (None, Some(fs)) => {
            if rec.sample_rate_source == Some(SampleRateSource::FileName) {
                tracing::info!("sample rate {fs} Hz inferred from the file name; --fs overrides");
            }
            fs
        }
        (None, None) => bail!(
            "{} does not state its sample rate: pass --fs HZ",
            args.file.display()
        ),
    };
    if !(fs.is_finite() && fs > 0.0) {
        bail!("sample rate must be a finite rate > 0 Hz, got {fs}");
    }
    let speed_estimate = match args.speed_estimate {
        Some(nominal) => Some(super::speed_estimate::estimate(
            &channel.samples,
            fs,
            nominal,
            rec.rpm,
            &config_of(args),
        )?),
        None => None,
    };
    let rpm = match (speed_estimate.as_ref().map(|e| e.rpm).or(args.rpm), rec.rpm) {
        (Some(r), _) => r,
        (None, Some(r)) => r,
        (None, None) => bail!(
            "{} does not state the shaft speed: pass --rpm R",
            args.file.display()
        ),
    };
    if !(rpm.is_finite() && rpm > 0.0) {
        bail!("shaft speed must be a finite speed > 0 r/min, got {rpm}");
    }
    let unit = match args.unit.as_deref() {
        Some(text) => match Unit::parse(text) {
            Some(unit) => unit,
            None => bail!("--unit must be g or m/s2, got `{text}`"),
        },
        None => match channel.unit {
            Some(unit) => unit,
            None => bail!(
                "the unit of channel {} is not stated in the file: pass --unit g|m/s2",
                channel.name
            ),
        },
    };
    Ok(Input {
        samples: channel.samples.clone(),
        fs,
        unit,
        shaft_hz: rpm / 60.0,
        channel: channel.name.clone(),
        comments: rec.comments.clone(),
        speed_estimate,
    })
}

/// The analysis settings the options ask for.
pub fn config_of(args: &DiagnoseArgs) -> AnalysisConfig {
    AnalysisConfig {
        band: match args.band {
            Some((low_hz, high_hz)) => BandChoice::Fixed { low_hz, high_hz },
            None => BandChoice::Kurtogram,
        },
        prewhiten: !args.no_prewhiten,
        calibration_gain: args.calibration_gain,
        ..AnalysisConfig::default()
    }
}

/// The model's expectation at this speed and load, as the monitor predicts it
/// ([`crate::diagnosis::prediction::predict`]: the same severity from both on the same
/// samples): the 1 x BPFI amplitude versus the inner-race defect size, for the severity
/// inversion.
pub fn model_expectation(
    bearing: &Bearing,
    rpm: f64,
    load_n: f64,
    sample_rate_hz: f64,
) -> Result<Expectation> {
    let p = crate::diagnosis::prediction::predict(bearing, rpm, load_n, sample_rate_hz)
        .map_err(anyhow::Error::msg)
        .with_context(|| format!("model prediction at {rpm:.0} r/min, {load_n} N"))?;
    Ok(p.expectation)
}

pub fn run(args: &DiagnoseArgs) -> Result<()> {
    let bearing = Catalog::builtin().get(&args.bearing)?;
    let input = load_input(args)?;
    let config = config_of(args);
    let expectation = if args.no_model {
        None
    } else {
        match model_expectation(bearing, input.shaft_hz * 60.0, args.load_n, input.fs) {
            Ok(e) => Some(e),
            Err(e) => {
                tracing::warn!("no model expectation, severity from line excess only: {e:#}");
                None
            }
        }
    };
    let d = diagnosis::analyze(
        &input.samples,
        input.fs,
        input.unit,
        input.shaft_hz,
        bearing,
        &config,
        expectation.as_ref(),
    )
    .with_context(|| format!("diagnosing {} ({})", args.file.display(), input.channel))?;
    if let Some(path) = &args.plot {
        super::diagnose_plot::plot(path, &d, &input)?;
    }
    if args.json {
        let mut v = serde_json::to_value(&d)?;
        if let Some(obj) = v.as_object_mut() {
            obj.insert("file".into(), args.file.display().to_string().into());
            obj.insert("channel".into(), input.channel.clone().into());
            obj.insert("file_comments".into(), input.comments.clone().into());
            if let Some(e) = &input.speed_estimate {
                obj.insert("speed_estimate".into(), serde_json::to_value(e)?);
            }
        }
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        if let Some(e) = &input.speed_estimate {
            println!("{}", super::speed_estimate::describe(e));
        }
        print_text(&d, &input);
    }
    Ok(())
}

fn print_text(d: &Diagnosis, input: &Input) {
    println!(
        "{} channel {} at {:.0} Hz, shaft {:.3} Hz ({:.0} r/min)",
        d.bearing,
        input.channel,
        d.fs_hz,
        d.shaft_hz,
        d.shaft_hz * 60.0
    );
    let fault = match d.fault {
        Fault::None => "none".to_string(),
        f => serde_json::to_value(f)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default(),
    };
    for note in &input.comments {
        println!("file says: {note}");
    }
    println!(
        "fault: {fault}  confidence {:.2}  ({})",
        d.confidence, d.reason
    );
    if d.fault != Fault::None
        && input
            .comments
            .iter()
            .any(|c| c.starts_with(super::simulate::NOISE_FREE_NOTE))
    {
        println!(
            "note: this file is noise-free model output (see above): a {fault} verdict on it \
             is the model's physics, not a plant's fault"
        );
    }
    for p in &d.paths {
        println!(
            "  {:<18} band {:>6.0}-{:<6.0} Hz: {:?} ({:.2}) {}",
            p.name,
            p.band_hz[0],
            p.band_hz[1],
            p.verdict.fault,
            p.verdict.confidence,
            p.verdict.reason
        );
    }
    println!(
        "families searched on path {} (found in the envelope spectrum; the verdict is {fault}):",
        d.primary_path
    );
    for f in &d.families {
        println!(
            "  {:<10} expected {:8.2} Hz  found {:8.2} Hz  slip {:.4}  snr {:5.1} dB  harmonics {:?}{}",
            f.family.name(),
            f.expected_hz,
            f.found_hz,
            f.slip,
            f.snr_db,
            f.harmonics,
            family_status(f.detected, Fault::from(f.family) == d.fault, &fault)
        );
    }
    if let Some(a) = d.fault_line_amplitude_m_s2 {
        println!("fault line amplitude: {a:.4e} m/s^2 (peak, in the acceleration)");
    }
    let l = &d.levels;
    println!(
        "levels: a_rms {:.3} m/s^2, v_rms {:.3} mm/s ({:.0}-{:.0} Hz, ISO zone {:?}), crest {:.2}, kurtosis {:.2}",
        l.acceleration_rms_m_s2,
        l.velocity_rms_mm_s,
        crate::dsp::ISO_VELOCITY_BAND_HZ.0,
        crate::dsp::ISO_VELOCITY_BAND_HZ.1.min(d.fs_hz / 2.0),
        l.iso_zone,
        l.crest_factor,
        l.kurtosis
    );
    let s = &d.severity;
    println!(
        "severity: index {:.2}, level {:?}, equivalent defect {} ({})",
        s.index,
        s.level,
        s.equivalent_defect_um
            .map_or("n/a".to_string(), |v| format!("{v:.0} um")),
        if s.calibrated {
            "calibrated"
        } else {
            "relative"
        }
    );
    println!("  why: {}", s.why);
}

/// A family's mark in the text output: detected and the verdict, or detected but not
/// retained by it.
pub fn family_status(detected: bool, is_verdict: bool, verdict: &str) -> String {
    match (detected, is_verdict) {
        (true, true) => "  DETECTED: the verdict".to_string(),
        (true, false) => format!("  detected, not retained (the verdict is {verdict})"),
        (false, _) => String::new(),
    }
}
