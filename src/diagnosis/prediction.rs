//! The model's prediction at one operating point, for the diagnosis and the monitor's
//! reports: the 1..3 x BPFI lines and their +-1, +-2 x f_r sidebands read from model runs
//! at each of [`CURVE_DEFECTS_M`] ([`LineTable`]: amplitude versus defect size per line),
//! and the 1 x BPFI column as the diagnosis's defect curve ([`Expectation`]), from which
//! the equivalent defect size is inverted. One computation for `bearing diagnose` and the
//! monitor, so that both give the same severity on the same samples.

use crate::bearing::Bearing;
use crate::diagnosis::{DefectCurve, Expectation, FaultFamily};
use crate::model::{expected_lines, simulate, DefectSpec, HousingParams, ModelConfig, ModelKind};

/// Defect sizes of the predicted amplitude curves [m].
pub const CURVE_DEFECTS_M: [f64; 4] = [1e-6, 2e-6, 5e-6, 10e-6];

/// Simulated seconds per curve point (reduced model + housing: ~40 ms of CPU each). The
/// response is a dense comb of n f_r + m FTF lines, some within 1 Hz of BPFI: read from
/// 1 s the line amplitudes scatter by 2-19 % from one second to the next; 4 s resolve
/// 0.25 Hz and keep them within a few % (a test).
pub const CURVE_DURATION_S: f64 = 4.0;

/// Harmonics of BPFI and shaft sidebands (+-1..SIDEBANDS x f_r) predicted.
pub const HARMONICS: u32 = 3;
pub const SIDEBANDS: u32 = 2;

/// The model configuration used for predictions at `rpm` and `load_n`: the reduced model
/// with the housing, as the simulator runs by default.
pub fn prediction_config(rpm: f64, load_n: f64, sample_rate_hz: f64) -> ModelConfig {
    let mut c = ModelConfig::at(rpm, load_n);
    c.model = ModelKind::Reduced;
    c.housing = Some(HousingParams::default());
    c.output.duration_s = CURVE_DURATION_S;
    c.output.sample_rate_hz = sample_rate_hz;
    c
}

/// The message's name of a model line: `1xBPFI` -> `BPFI`, `2xBPFI-1xFr` -> `2xBPFI-1xFR`.
pub fn message_line_name(model_name: &str) -> String {
    let name = model_name.strip_prefix("1x").unwrap_or(model_name);
    name.replace("xFr", "xFR")
}

/// Predicted amplitudes of the model's lines versus defect size, at one operating point.
#[derive(Debug, Clone, PartialEq)]
pub struct LineTable {
    /// Defect sizes [m], increasing.
    pub defects_m: Vec<f64>,
    /// Per line: message name (`BPFI`, `BPFI-1xFR`, ...), its order of the shaft speed,
    /// and the acceleration amplitude [m/s^2] at each defect size.
    pub lines: Vec<(String, f64, Vec<f64>)>,
}

impl LineTable {
    /// Amplitudes of every line at `defect_m`: a power law between the table's sizes
    /// (linear where an amplitude is 0), extrapolated with the end segments.
    pub fn at(&self, defect_m: f64) -> Vec<f64> {
        let d = &self.defects_m;
        let n = d.len();
        if n < 2 || defect_m.is_nan() || defect_m <= 0.0 {
            return vec![f64::NAN; self.lines.len()];
        }
        let seg = d.windows(2).position(|w| defect_m <= w[1]).unwrap_or(n - 2);
        let (d0, d1) = (d[seg], d[seg + 1]);
        let x = (defect_m.ln() - d0.ln()) / (d1.ln() - d0.ln());
        self.lines
            .iter()
            .map(|(_, _, a)| {
                let (a0, a1) = (a[seg], a[seg + 1]);
                if a0 > 0.0 && a1 > 0.0 {
                    (a0.ln() + x * (a1.ln() - a0.ln())).exp()
                } else {
                    (a0 + x * (a1 - a0)).max(0.0)
                }
            })
            .collect()
    }
}

/// A model prediction at one operating point.
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    /// For the diagnosis: the 1 x BPFI amplitude versus defect size.
    pub expectation: Expectation,
    /// Every predicted line versus defect size.
    pub lines: LineTable,
}

/// The inner-race prediction at one operating point (blocking: call off the receive path).
pub fn predict(
    bearing: &Bearing,
    rpm: f64,
    load_n: f64,
    sample_rate_hz: f64,
) -> Result<Prediction, String> {
    let config = prediction_config(rpm, load_n, sample_rate_hz);
    let shape = config
        .defect
        .unwrap_or_else(|| DefectSpec::with_amplitude(0.0));
    let mut table: Vec<(String, f64, Vec<f64>)> = Vec::new();
    for &ra in &CURVE_DEFECTS_M {
        let cfg = ModelConfig {
            defect: Some(DefectSpec {
                amplitude_m: ra,
                ..shape
            }),
            ..config.clone()
        };
        let r = simulate(bearing, &cfg).map_err(|e| e.to_string())?;
        let fr = r.frequencies.shaft_hz;
        let read = expected_lines(
            r.signals.measured(),
            r.sample_rate_hz,
            r.frequencies.bpfi_hz,
            fr,
            HARMONICS,
            SIDEBANDS,
        )
        .map_err(|e| e.to_string())?;
        if table.is_empty() {
            table = read
                .iter()
                .map(|l| (message_line_name(&l.name), l.hz / fr, Vec::new()))
                .collect();
        }
        if read.len() != table.len() {
            return Err("the model's lines changed between defect sizes".into());
        }
        for (row, l) in table.iter_mut().zip(&read) {
            row.2.push(l.amplitude);
        }
    }
    let fundamental = table
        .iter()
        .find(|(name, _, _)| name == "BPFI")
        .ok_or("no BPFI line predicted")?;
    let mut points: Vec<(f64, f64)> = CURVE_DEFECTS_M
        .iter()
        .copied()
        .zip(fundamental.2.iter().copied())
        .collect();
    // a defect deeper than the contact deflection unloads the ball and the line stops
    // growing: the curve the diagnosis inverts is the increasing part
    let increasing = 1 + points.windows(2).take_while(|w| w[1].1 > w[0].1).count();
    points.truncate(increasing);
    let curve = DefectCurve::new(&points).map_err(|e| format!("{e:?}"))?;
    Ok(Prediction {
        expectation: Expectation {
            family: FaultFamily::InnerRace,
            defect_curve: curve,
        },
        lines: LineTable {
            defects_m: CURVE_DEFECTS_M.to_vec(),
            lines: table,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bearing::Catalog;

    fn line(p: &Prediction, name: &str, defect_m: f64) -> f64 {
        let i = p.lines.lines.iter().position(|l| l.0 == name).unwrap();
        p.lines.at(defect_m)[i]
    }

    #[test]
    fn predicted_lines_follow_the_model_in_speed_load_and_defect() {
        let bearing = Catalog::builtin().get("SKF-6205").unwrap();
        let fs = 12_000.0;
        let base = predict(bearing, 1800.0, 50.0, fs).unwrap();
        let names: Vec<&str> = base.lines.lines.iter().map(|l| l.0.as_str()).collect();
        for want in [
            "BPFI",
            "2xBPFI",
            "3xBPFI",
            "BPFI-1xFR",
            "BPFI+2xFR",
            "3xBPFI-2xFR",
        ] {
            assert!(names.contains(&want), "{want} not in {names:?}");
        }
        // at a table size the prediction is what one model run reads there
        let mut cfg = prediction_config(1800.0, 50.0, fs);
        cfg.defect = Some(DefectSpec::with_amplitude(CURVE_DEFECTS_M[2]));
        let r = simulate(bearing, &cfg).unwrap();
        let f = &r.frequencies;
        let direct = expected_lines(r.signals.measured(), fs, f.bpfi_hz, f.shaft_hz, 2, 1).unwrap();
        let d2 = direct
            .iter()
            .find(|l| l.name == "2xBPFI")
            .unwrap()
            .amplitude;
        assert!((line(&base, "2xBPFI", CURVE_DEFECTS_M[2]) / d2 - 1.0).abs() < 1e-9);
        // grows with the defect; changes with speed and load as separate model runs say
        let (small, large) = (line(&base, "BPFI", 2e-6), line(&base, "BPFI", 8e-6));
        assert!(large > 1.5 * small, "{small} {large}");
        let slow = predict(bearing, 1200.0, 50.0, fs).unwrap();
        let loaded = predict(bearing, 1800.0, 400.0, fs).unwrap();
        for (other, what) in [(&slow, "speed"), (&loaded, "load")] {
            let a = line(other, "BPFI", 5e-6);
            let b = line(&base, "BPFI", 5e-6);
            assert!((a / b - 1.0).abs() > 0.05, "{what}: {a} vs {b}");
        }
    }

    #[test]
    fn predicted_amplitudes_are_stable_in_the_record_length() {
        // the 1 x BPFI amplitude from 4 s and from 6 s of the model agree within a few %
        let bearing = Catalog::builtin().get("SKF-6205").unwrap();
        let mut cfg = prediction_config(1797.0, 50.0, 12_000.0);
        cfg.defect = Some(DefectSpec::with_amplitude(5e-6));
        let read = |duration_s: f64| {
            let mut c = cfg.clone();
            c.output.duration_s = duration_s;
            let r = simulate(bearing, &c).unwrap();
            let f = &r.frequencies;
            expected_lines(r.signals.measured(), 12_000.0, f.bpfi_hz, f.shaft_hz, 2, 1).unwrap()
        };
        let (a, b) = (read(CURVE_DURATION_S), read(1.5 * CURVE_DURATION_S));
        for (x, y) in a.iter().zip(&b) {
            assert!(
                (x.amplitude / y.amplitude - 1.0).abs() < 0.05,
                "{}: {} vs {}",
                x.name,
                x.amplitude,
                y.amplitude
            );
        }
    }
}
