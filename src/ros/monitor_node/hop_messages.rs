//! The core's plain results as messages, field for field: a hop's [`HopResult`] as
//! FaultSeverity, DiagnosticSpectrum and ShaftSpeed ([`HopOutput`]), a channel's
//! [`ChannelStatus`] as DiagnosticStatus.

use crate::diagnosis::Level;
use crate::monitor::hop_report::fault_name;
use crate::monitor::{
    ChannelStatus, HopReport, HopResult, HopSpectrum, MarkedLine, SpectrumKind, StatusLevel,
};
use crate::ros::messages::builtin_interfaces::Time;
use crate::ros::messages::diagnostic_msgs::{DiagnosticStatus, KeyValue};
use crate::ros::messages::std_msgs::Header;
use crate::ros::messages::{DiagnosticSpectrum, FaultSeverity, ShaftSpeed};

use super::message_monitor::HopOutput;

/// The messages of the hop `h`, all stamped with the hop window's end.
pub fn hop_output(h: HopResult) -> HopOutput {
    let r = &h.report;
    let header = Header::new(Time::from_nanos((r.end_s * 1e9) as i64), &r.frame_id);
    let spectra = h
        .spectra
        .iter()
        .map(|s| diagnostic_spectrum(header.clone(), s))
        .collect();
    let speed_estimate = h.speed_estimate_rpm.map(|rpm| ShaftSpeed {
        header: header.clone(),
        rpm,
    });
    HopOutput {
        severity: fault_severity(header, r),
        spectra,
        speed_estimate,
        trend: h.trend,
    }
}

/// The FaultSeverity of the report `r` under `header`.
pub fn fault_severity(header: Header, r: &HopReport) -> FaultSeverity {
    let mut m = FaultSeverity::kinematics(header, &r.bearing_id, r.shaft_rpm, &r.frequencies);
    m.fault = fault_name(r.fault).to_string();
    m.confidence = r.confidence;
    m.severity_index = r.severity_index;
    m.level = level_byte(r.level);
    m.equivalent_defect_um = r.equivalent_defect_um;
    m.calibrated = r.calibrated;
    m.velocity_rms_mm_s = r.velocity_rms_mm_s;
    m.iso_zone.clone_from(&r.iso_zone);
    for l in &r.lines {
        let line = MarkedLine {
            name: l.name.clone(),
            hz: l.hz,
        };
        m.push_line(&line, l.expected, l.measured);
    }
    m
}

/// The FaultSeverity level byte of `l`.
pub fn level_byte(l: Level) -> u8 {
    match l {
        Level::Ok => FaultSeverity::OK,
        Level::Warn => FaultSeverity::WARN,
        Level::Error => FaultSeverity::ERROR,
    }
}

/// The DiagnosticSpectrum of `s` under `header`.
pub fn diagnostic_spectrum(header: Header, s: &HopSpectrum) -> DiagnosticSpectrum {
    let kind = match s.kind {
        SpectrumKind::Raw => DiagnosticSpectrum::RAW,
        SpectrumKind::Envelope => DiagnosticSpectrum::ENVELOPE,
    };
    DiagnosticSpectrum::from_spectrum(header, kind, &s.spectrum, &s.marks)
}

/// The DiagnosticStatus level byte of `l`.
pub fn status_byte(l: StatusLevel) -> u8 {
    match l {
        StatusLevel::Ok => DiagnosticStatus::OK,
        StatusLevel::Warn => DiagnosticStatus::WARN,
        StatusLevel::Error => DiagnosticStatus::ERROR,
        StatusLevel::Stale => DiagnosticStatus::STALE,
    }
}

/// The DiagnosticStatus of a channel's status `s`.
pub fn diagnostic_status(s: ChannelStatus) -> DiagnosticStatus {
    DiagnosticStatus {
        level: status_byte(s.level),
        name: s.name,
        message: s.message,
        hardware_id: s.hardware_id,
        values: s
            .values
            .into_iter()
            .map(|(key, value)| KeyValue { key, value })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The status levels keep diagnostic_msgs' order, so a floor raised with `max` in the
    /// core is the byte's `max`.
    #[test]
    fn status_levels_map_in_order() {
        let all = [
            StatusLevel::Ok,
            StatusLevel::Warn,
            StatusLevel::Error,
            StatusLevel::Stale,
        ];
        let bytes: Vec<u8> = all.iter().map(|&l| status_byte(l)).collect();
        assert_eq!(bytes, [0, 1, 2, 3]);
        for a in all {
            for b in all {
                assert_eq!(status_byte(a.max(b)), status_byte(a).max(status_byte(b)));
            }
        }
        assert_eq!(level_byte(Level::Error), FaultSeverity::ERROR);
    }
}
