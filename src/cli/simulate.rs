//! `bearing simulate`: run the defect model for a catalog bearing and report the
//! expected lines (JSON or a table), optionally a spectrum plot and a CSV time series.

use crate::bearing::Catalog;
use crate::dsp::refine_peak;
use crate::model::{
    expected_lines, simulate_with_progress, DefectSpec, HousingParams, IntegratorConfig,
    ModelConfig, ModelKind, Response, StepControl,
};
use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum ModelArg {
    Full,
    Reduced,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum IntegratorArg {
    /// Fixed-step RK4.
    Rk4,
    /// Adaptive Dormand-Prince 5(4) (the reduced model's default).
    Dopri5,
    /// Adaptive RK4 with a 3rd-order error estimate (the full model's default).
    Rk43,
}

#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// Bearing id from the catalog, e.g. DFM-85 or SKF-6205.
    #[arg(long)]
    pub bearing: String,
    /// Shaft speed [r/min].
    #[arg(long, allow_negative_numbers = true)]
    pub rpm: f64,
    /// Radial load [N].
    #[arg(long, default_value_t = 50.0, allow_negative_numbers = true)]
    pub load_n: f64,
    /// Inner-race defect amplitude Ra [um]; 0 for a healthy bearing.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub defect_um: f64,
    /// Number of waves of the defect (default from params/model.yaml).
    #[arg(long)]
    pub waves: Option<u32>,
    /// Recorded duration after the transient [s].
    #[arg(long, allow_negative_numbers = true)]
    pub duration_s: Option<f64>,
    /// Output sample rate [Hz].
    #[arg(long, allow_negative_numbers = true)]
    pub fs: Option<f64>,
    #[arg(long, value_enum, default_value_t = ModelArg::Full)]
    pub model: ModelArg,
    /// Integrator (default: the model's, from params/model.yaml).
    #[arg(long, value_enum)]
    pub integrator: Option<IntegratorArg>,
    /// RK4 step [s] (default 2e-6).
    #[arg(long, allow_negative_numbers = true)]
    pub step_s: Option<f64>,
    /// Relative tolerance of an adaptive method; the position tolerance is scaled with it.
    #[arg(long, allow_negative_numbers = true)]
    pub rtol: Option<f64>,
    /// Position tolerance of an adaptive method [m] (velocities scale with it; overrides
    /// the scaling by --rtol).
    #[arg(long, allow_negative_numbers = true)]
    pub atol_m: Option<f64>,
    /// Longest step of an adaptive method [s].
    #[arg(long, allow_negative_numbers = true)]
    pub max_step_s: Option<f64>,
    /// Add the housing (pedestal + resonator) and report its sensor signal.
    #[arg(long)]
    pub housing: bool,
    /// Harmonics K and sidebands M of the line table.
    #[arg(long, default_value_t = 3)]
    pub harmonics: u32,
    #[arg(long, default_value_t = 2)]
    pub sidebands: u32,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Write the spectrum with the expected lines to this PNG.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Write the time series to this CSV.
    #[arg(long)]
    pub csv: Option<PathBuf>,
}

fn config_from(args: &SimulateArgs) -> Result<ModelConfig> {
    let mut c = ModelConfig::at(args.rpm, args.load_n);
    c.model = match args.model {
        ModelArg::Full => ModelKind::Full,
        ModelArg::Reduced => ModelKind::Reduced,
    };
    if !(args.defect_um.is_finite() && args.defect_um >= 0.0) {
        bail!("--defect-um must be >= 0, got {}", args.defect_um);
    }
    if args.defect_um > 0.0 {
        let mut d = DefectSpec::with_amplitude(args.defect_um * 1e-6);
        if let Some(w) = args.waves {
            d.waves = w;
        }
        c.defect = Some(d);
    }
    if let Some(t) = args.duration_s {
        c.output.duration_s = t;
    }
    if let Some(fs) = args.fs {
        c.output.sample_rate_hz = fs;
    }
    if args.housing {
        c.housing = Some(HousingParams::default());
    }
    // The CSV has the contact-load columns.
    c.output.contact_loads = args.csv.is_some();
    // The model's default method keeps its tolerances; another method asked for gets
    // its own documented ones.
    let in_use = c.integrator_in_use();
    let own = |is_method: fn(&IntegratorConfig) -> bool| {
        IntegratorConfig::default_step_control(is_method)
            .expect("params/model.yaml has defaults for both adaptive methods")
    };
    let method = match (args.integrator, in_use) {
        (None, m)
        | (Some(IntegratorArg::Rk4), m @ IntegratorConfig::Rk4 { .. })
        | (Some(IntegratorArg::Dopri5), m @ IntegratorConfig::Dopri5(_))
        | (Some(IntegratorArg::Rk43), m @ IntegratorConfig::Rk43(_)) => m,
        (Some(IntegratorArg::Rk4), _) => IntegratorConfig::Rk4 { step_s: 2e-6 },
        (Some(IntegratorArg::Dopri5), _) => {
            IntegratorConfig::Dopri5(own(|d| matches!(d, IntegratorConfig::Dopri5(_))))
        }
        (Some(IntegratorArg::Rk43), _) => {
            IntegratorConfig::Rk43(own(|d| matches!(d, IntegratorConfig::Rk43(_))))
        }
    };
    let with_args = |d: StepControl| {
        // Positions and velocities tighten with the relative tolerance.
        let rtol = args.rtol.unwrap_or(d.rtol);
        StepControl {
            rtol,
            atol_position_m: args.atol_m.unwrap_or(d.atol_position_m * rtol / d.rtol),
            max_step_s: args.max_step_s.unwrap_or(d.max_step_s),
        }
    };
    c.integrator = Some(match method {
        IntegratorConfig::Rk4 { step_s } => IntegratorConfig::Rk4 {
            step_s: args.step_s.unwrap_or(step_s),
        },
        IntegratorConfig::Dopri5(d) => IntegratorConfig::Dopri5(with_args(d)),
        IntegratorConfig::Rk43(d) => IntegratorConfig::Rk43(with_args(d)),
    });
    Ok(c)
}

/// CPU time consumed by the calling thread [s], from Linux's
/// `/proc/thread-self/schedstat` (NaN where that is not available). On a shared
/// machine it measures the model's cost better than the wall clock.
pub fn thread_cpu_seconds() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(f64::NAN, |ns| ns * 1e-9)
}

pub fn run(args: &SimulateArgs) -> Result<()> {
    let bearing = Catalog::builtin().get(&args.bearing)?;
    let config = config_from(args)?;
    let started = Instant::now();
    let cpu_start = thread_cpu_seconds();
    let bar = ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::hidden());
    bar.set_style(
        ProgressStyle::with_template("{spinner} simulating [{bar:40}] {percent}% ({eta} left)")
            .context("progress bar template")?,
    );
    let mut shown = false;
    let response = simulate_with_progress(bearing, &config, |f| {
        if !shown && started.elapsed().as_secs_f64() > 1.0 {
            bar.set_draw_target(ProgressDrawTarget::stderr());
            shown = true;
        }
        bar.set_position((f * 1000.0) as u64);
    })
    .with_context(|| format!("simulating {} at {} r/min", bearing.id, args.rpm))?;
    bar.finish_and_clear();
    let wall_s = started.elapsed().as_secs_f64();
    let cpu_s = thread_cpu_seconds() - cpu_start;
    let simulated_s = config.output.transient_s + config.output.duration_s;
    let f = response.frequencies;
    let signal = response.signals.measured();
    let fs = response.sample_rate_hz;
    let lines = expected_lines(
        signal,
        fs,
        f.bpfi_hz,
        f.shaft_hz,
        args.harmonics,
        args.sidebands,
    )?;
    let band = |hz: f64| refine_peak(signal, fs, 0.99 * hz, 1.01 * hz);
    let bpfo = band(f.bpfo_hz)?;
    if let Some(path) = &args.csv {
        let note = csv_note(args.defect_um, config.housing.is_some());
        write_csv(path, &response, &note)?;
    }
    if let Some(path) = &args.plot {
        let title = format!(
            "{} {} r/min, {} N, defect {} um ({:?} model)",
            bearing.id, args.rpm, args.load_n, args.defect_um, args.model
        );
        let resonance_hz = config.housing.map(|h| h.resonator_frequency_hz);
        super::simulate_plot::plot(
            path,
            &title,
            &response,
            &lines,
            (f.bpfo_hz, bpfo.hz),
            resonance_hz,
        )?;
    }
    let stats = response.stats;
    if args.json {
        let out = serde_json::json!({
            "bearing": bearing.id,
            "rpm": args.rpm,
            "load_n": args.load_n,
            "defect_um": args.defect_um,
            "model": format!("{:?}", args.model).to_lowercase(),
            "integrator": config.integrator_in_use(),
            "shaft_hz": f.shaft_hz,
            "bpfi_hz": f.bpfi_hz,
            "bpfo_hz": f.bpfo_hz,
            "bpfo_line": {"hz": bpfo.hz, "amplitude": bpfo.amplitude},
            "lines": lines.iter().map(|l| serde_json::json!({
                "name": l.name, "hz": l.hz, "measured_hz": l.measured_hz, "amplitude": l.amplitude,
            })).collect::<Vec<_>>(),
            "signal": if response.signals.sensor_accel_m_s2.is_empty() { "inner_race_accel_y_m_s2" } else { "sensor_accel_m_s2" },
            "samples": signal.len(),
            "sample_rate_hz": fs,
            "steps": stats.steps,
            "rejected_steps": stats.rejected,
            "rhs_evaluations": stats.rhs_evaluations,
            "simulated_s": simulated_s,
            "wall_s": wall_s,
            "realtime_factor": simulated_s / wall_s,
            "cpu_s": if cpu_s.is_finite() { Some(cpu_s) } else { None },
            "cpu_realtime_factor": if cpu_s.is_finite() { Some(simulated_s / cpu_s) } else { None },
        });
        writeln!(std::io::stdout().lock(), "{}", serde_json::to_string(&out)?)
            .context("writing the JSON to stdout")?;
    } else {
        println!(
            "{} at {} r/min, {} N, defect {} um: BPFI {:.3} Hz, f_r {:.3} Hz",
            bearing.id, args.rpm, args.load_n, args.defect_um, f.bpfi_hz, f.shaft_hz
        );
        println!("  line           expected          read at          amplitude (m/s^2, peak)");
        for l in &lines {
            println!(
                "  {:<14} {:9.3} Hz  (read {:9.3} Hz)  {:.4e} m/s^2",
                l.name, l.hz, l.measured_hz, l.amplitude
            );
        }
        println!(
            "  BPFO           {:9.3} Hz  (read {:9.3} Hz)  {:.4e} m/s^2",
            f.bpfo_hz, bpfo.hz, bpfo.amplitude
        );
        if args.csv.is_some() {
            println!("  {}", csv_note(args.defect_um, config.housing.is_some()));
        }
        println!(
            "  {} steps ({} rejected), {} rhs calls, {:.3} s wall ({:.1} x real time), {:.3} s CPU ({:.1} x)",
            stats.steps,
            stats.rejected,
            stats.rhs_evaluations,
            wall_s,
            simulated_s / wall_s,
            cpu_s,
            simulated_s / cpu_s
        );
    }
    Ok(())
}

/// What the CSV holds, for its first line and the text output: noise-free model output,
/// where even a healthy bearing vibrates at the ball-pass rate (varying compliance).
pub fn csv_note(defect_um: f64, housing: bool) -> String {
    let what = if housing {
        "inner race and housing sensor"
    } else {
        "inner race"
    };
    let health = if defect_um > 0.0 {
        format!("inner-race defect {defect_um} um")
    } else {
        "healthy bearing".to_string()
    };
    format!(
        "{NOISE_FREE_NOTE} ({health}; {what} accelerations): the balls passing the load \
         zone make even a healthy bearing vibrate at BPFO and its harmonics (varying \
         compliance), which a diagnosis of these columns reads as outer race; add sensor \
         noise, or use bearing_sim, for a plant-like signal"
    )
}

/// Start of the note `bearing simulate --csv` writes as the CSV's first (comment) line.
pub const NOISE_FREE_NOTE: &str = "bearing simulate: noise-free model output";

fn write_csv(path: &Path, r: &Response, note: &str) -> Result<()> {
    let mut file =
        std::fs::File::create(path).with_context(|| format!("creating {}", path.display()))?;
    writeln!(file, "# {note}").with_context(|| format!("writing {}", path.display()))?;
    let mut w = csv::Writer::from_writer(file);
    let s = &r.signals;
    let housing = !s.sensor_accel_m_s2.is_empty();
    if s.inner_force_n.len() != s.len() {
        bail!("the simulation recorded no contact loads (output.contact_loads is off)");
    }
    let mut header = vec![
        "t_s",
        "accel_x_m_s2",
        "accel_y_m_s2",
        "inner_force_n",
        "max_ball_load_n",
    ];
    if housing {
        header.push("sensor_accel_m_s2");
    }
    w.write_record(&header)?;
    for i in 0..s.len() {
        let t = r.start_time_s + i as f64 / r.sample_rate_hz;
        let mut row = vec![
            t,
            s.accel_x_m_s2[i],
            s.accel_y_m_s2[i],
            s.inner_force_n[i],
            s.max_ball_load_n[i],
        ];
        if housing {
            row.push(s.sensor_accel_m_s2[i]);
        }
        w.write_record(row.iter().map(|v| format!("{v:.9e}")))?;
    }
    w.flush()
        .with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}
