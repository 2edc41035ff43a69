//! A channel's verdict at each hop: the alarm latches the verdict in force (the long
//! block's once it has one, else the accumulated evidence's) with hysteresis
//! (`alarm_raise_hops`, `alarm_clear_hops`), and the ISO level of the hop; the hop's
//! [`HopReport`] and the channel's [`LastResult`] for /diagnostics come from it.

use crate::bearing::{fault_frequencies, Bearing};
use crate::diagnosis::levels::iso_index;
use crate::diagnosis::severity::level_of;
use crate::diagnosis::{AnalysisConfig, Diagnosis, Fault, Level};
use crate::monitor::hop_report::{fault_name, level_text, HopReport};
use crate::monitor::settings::MonitorSettings;
use crate::monitor::LongVerdicts;

use super::Channel;

/// The latest result of a channel, for /diagnostics.
#[derive(Debug, Clone)]
pub struct LastResult {
    /// Latched fault family name (the alarm).
    pub fault: &'static str,
    /// The accumulated evidence's verdict this hop.
    pub evidence_fault: &'static str,
    /// Confidence 0..1 (of the accumulated verdict).
    pub confidence: f64,
    /// Severity index 0..1.
    pub severity: f64,
    /// Latched OK / WARN / ERROR.
    pub level: Level,
    /// Shaft speed used [r/min].
    pub rpm: f64,
    /// Kinematic BPFI at that speed [Hz].
    pub bpfi_hz: f64,
    /// The status text: level, overall velocity and ISO zone, fault and why.
    pub message: String,
    /// Whether the model's prediction was used.
    pub model_used: bool,
    /// Effective number of averaged spectra, and the evidence's age [s].
    pub averages: f64,
    pub evidence_age_s: f64,
    /// The long block's verdict in force, and that block's length [s] (0: none yet).
    pub long_block_fault: &'static str,
    pub long_block_s: f64,
}

impl Channel {
    /// The report of the hop `d` (its lines still empty): the latched fault and level (hysteresis on the
    /// verdict in force, the long block's once it has one, else the accumulated
    /// evidence's, and on the ISO level of the hop), the verdict's confidence and severity.
    pub(super) fn report(
        &mut self,
        d: &Diagnosis,
        end_s: f64,
        bearing: &Bearing,
        rpm: f64,
        settings: &MonitorSettings,
    ) -> HopReport {
        // taken out for the call (a Diagnosis holds spectra: not cloned every hop)
        let long = std::mem::take(&mut self.long_verdicts);
        let m = self.report_with(d, &long, end_s, bearing, rpm, settings);
        self.long_verdicts = long;
        m
    }

    fn report_with(
        &mut self,
        d: &Diagnosis,
        long: &LongVerdicts,
        end_s: f64,
        bearing: &Bearing,
        rpm: f64,
        settings: &MonitorSettings,
    ) -> HopReport {
        let h = settings.hysteresis();
        let v = long.in_force().map_or(d, |l| &l.diagnosis);
        let fault = *self.fault_alarm.update(v.fault, v.fault == Fault::None, h);
        let config = AnalysisConfig::default();
        let iso_seen = level_of(iso_index(
            d.velocity_rms_mm_s,
            config.machine_group,
            config.support,
        ));
        let lowering = iso_seen < *self.iso_alarm.state();
        let iso_level = *self.iso_alarm.update(iso_seen, lowering, h);
        let fault_level = match fault {
            Fault::None => Level::Ok,
            f if f == v.fault => v.severity.level.max(Level::Warn),
            _ => Level::Warn,
        };
        let level = iso_level.max(fault_level);
        let f = fault_frequencies(bearing, rpm / 60.0);
        let confidence = if fault == v.fault { v.confidence } else { 0.0 };
        // not known (no fault latched, or not the verdict's): NaN, never a stand-in 0
        let equivalent_defect_um = match (fault, v.severity.equivalent_defect_um) {
            (Fault::None, _) => f64::NAN,
            (f, Some(um)) if f == v.fault => um,
            _ => f64::NAN,
        };
        let iso_zone = format!("{:?}", d.iso_zone);
        let verdict = match fault {
            Fault::None => "no bearing fault found".to_string(),
            f => format!("{} (confidence {:.2})", fault_name(f), confidence),
        };
        let averages = self.evidence.averages();
        let long_text = match long.latched() {
            Some(l) => format!(
                "long block: {:.1} s diagnosed, {}: {}",
                l.len_s,
                fault_name(l.diagnosis.fault),
                l.diagnosis.reason
            ),
            None => format!("long block: {:.1} s, not yet diagnosed", self.long.len_s()),
        };
        let message = format!(
            "level {}: overall velocity {:.1} mm/s, ISO zone {}; {verdict} [{long_text}] [evidence: {:.0} averages over {:.0} s: {}]",
            level_text(level),
            d.velocity_rms_mm_s,
            iso_zone,
            averages,
            self.evidence.age_s(),
            d.reason
        );
        self.last = Some(LastResult {
            fault: fault_name(fault),
            evidence_fault: fault_name(d.fault),
            confidence,
            severity: d.severity.index,
            level,
            rpm,
            bpfi_hz: f.bpfi_hz,
            message,
            model_used: false,
            averages,
            evidence_age_s: self.evidence.age_s(),
            long_block_fault: long
                .latched()
                .map_or("none", |l| fault_name(l.diagnosis.fault)),
            long_block_s: long.latched().map_or(0.0, |l| l.len_s),
        });
        HopReport {
            end_s,
            frame_id: self.frame_id.clone(),
            bearing_id: bearing.id.clone(),
            shaft_rpm: rpm,
            frequencies: f,
            fault,
            confidence,
            severity_index: v.severity.index,
            level,
            equivalent_defect_um,
            calibrated: v.severity.calibrated,
            velocity_rms_mm_s: d.velocity_rms_mm_s,
            iso_zone,
            lines: Vec::new(),
        }
    }
}
