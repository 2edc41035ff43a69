//! The fault families and the lines each one predicts in an envelope spectrum.
//!
//! Every line is written as an order (a multiple of the nominal shaft frequency f_r);
//! the search scales all lines of one family by ONE common slip factor.

use crate::bearing::FaultOrders;
use serde::Serialize;

/// A bearing fault family.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, PartialOrd, Ord)]
#[serde(rename_all = "snake_case")]
pub enum FaultFamily {
    /// Inner race: BPFI harmonics, sidebands at +- f_r (load-zone modulation).
    InnerRace,
    /// Outer race: BPFO harmonics, unmodulated in the load zone.
    OuterRace,
    /// Rolling element: 2 x BSF harmonics, sidebands at +- FTF, odd BSF multiples.
    Ball,
    /// Cage: FTF harmonics.
    Cage,
}

impl FaultFamily {
    /// All families, in report order.
    pub const ALL: [FaultFamily; 4] = [
        FaultFamily::InnerRace,
        FaultFamily::OuterRace,
        FaultFamily::Ball,
        FaultFamily::Cage,
    ];

    /// Short name used in JSON and plots.
    pub fn name(self) -> &'static str {
        match self {
            FaultFamily::InnerRace => "inner_race",
            FaultFamily::OuterRace => "outer_race",
            FaultFamily::Ball => "ball",
            FaultFamily::Cage => "cage",
        }
    }

    /// Label of the fundamental, e.g. `BPFI`.
    pub fn line_label(self) -> &'static str {
        match self {
            FaultFamily::InnerRace => "BPFI",
            FaultFamily::OuterRace => "BPFO",
            FaultFamily::Ball => "2xBSF",
            FaultFamily::Cage => "FTF",
        }
    }
}

/// What a predicted line is within its family.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum LineKind {
    /// h x fundamental (h = 1 is the fundamental).
    Harmonic { h: u32 },
    /// h x fundamental + m x modulation frequency (m = +-1, +-2).
    Sideband { h: u32, m: i32 },
    /// A supporting line that is not a harmonic of the fundamental (odd BSF multiples).
    Support { k: u32 },
}

/// One predicted line: its kind and its order (multiple of f_r, before slip).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LineSpec {
    pub kind: LineKind,
    pub order: f64,
}

impl LineSpec {
    /// Whether this line is a harmonic of the fundamental.
    pub fn is_harmonic(&self) -> bool {
        matches!(self.kind, LineKind::Harmonic { .. })
    }

    /// Human label, e.g. `2xBPFI`, `1xBPFI-1xfr`, `3xBSF`.
    pub fn label(&self, family: FaultFamily) -> String {
        let f = family.line_label();
        let modulation = match family {
            FaultFamily::Ball => "FTF",
            _ => "fr",
        };
        match self.kind {
            LineKind::Harmonic { h } => format!("{h}x{f}"),
            LineKind::Sideband { h, m } => {
                let sign = if m < 0 { '-' } else { '+' };
                format!("{h}x{f}{sign}{}x{modulation}", m.unsigned_abs())
            }
            LineKind::Support { k } => format!("{k}xBSF"),
        }
    }
}

/// The orders of the fundamental and of the modulation (sideband spacing) of a family.
pub fn family_orders(family: FaultFamily, orders: &FaultOrders) -> (f64, f64) {
    match family {
        FaultFamily::InnerRace => (orders.bpfi, 1.0),
        FaultFamily::OuterRace => (orders.bpfo, 0.0),
        FaultFamily::Ball => (2.0 * orders.bsf, orders.ftf),
        FaultFamily::Cage => (orders.ftf, 0.0),
    }
}

/// The lines a family predicts: harmonics 1..=`harmonics`; inner race: sidebands at
/// +-1 and +-2 f_r around every harmonic; ball: +-1 FTF around every harmonic and the odd
/// BSF multiples below the last harmonic. Outer race and cage: harmonics only.
pub fn family_lines(family: FaultFamily, orders: &FaultOrders, harmonics: u32) -> Vec<LineSpec> {
    let (f0, fm) = family_orders(family, orders);
    let mut lines: Vec<LineSpec> = (1..=harmonics)
        .map(|h| LineSpec {
            kind: LineKind::Harmonic { h },
            order: f64::from(h) * f0,
        })
        .collect();
    let sideband_orders: &[i32] = match family {
        FaultFamily::InnerRace => &[-2, -1, 1, 2],
        FaultFamily::Ball => &[-1, 1],
        _ => &[],
    };
    for h in 1..=harmonics {
        for &m in sideband_orders {
            let order = f64::from(h) * f0 + f64::from(m) * fm;
            if order > 0.0 {
                lines.push(LineSpec {
                    kind: LineKind::Sideband { h, m },
                    order,
                });
            }
        }
    }
    if family == FaultFamily::Ball {
        for k in (1..2 * harmonics).step_by(2) {
            lines.push(LineSpec {
                kind: LineKind::Support { k },
                order: f64::from(k) * orders.bsf,
            });
        }
    }
    lines
}

/// Every line a family explains up to `max_hz` at `slip` [Hz], for deciding which lines
/// another family may not claim alone. Physics of non-identical rolling elements and of
/// the load zone:
/// - inner race: every multiple of f_r - FTF (= BPFI / Nb: one given ball meeting the
///   defect) and h x BPFI +- 1, 2 f_r;
/// - outer race: every multiple of FTF (= BPFO / Nb: one given ball passing the defect);
/// - ball: all 2 x BSF harmonics +- 1, 2 FTF (the load zone modulates the ball's impacts
///   once per cage turn, and not sinusoidally, as it does a race defect's once per f_r),
///   all odd BSF multiples, and the first `harmonics` multiples of FTF (the envelope's
///   own cage-rate modulation);
/// - cage: only its `harmonics` searched harmonics (a cage comb would cover BPFO).
pub fn extended_comb(
    family: FaultFamily,
    orders: &FaultOrders,
    shaft_hz: f64,
    slip: f64,
    max_hz: f64,
    harmonics: u32,
) -> Vec<f64> {
    let unit = shaft_hz * slip;
    let mut out = Vec::new();
    let multiples = |step_order: f64, out: &mut Vec<f64>| {
        let step = step_order * unit;
        if step > 0.0 {
            let mut k = 1.0;
            while k * step <= max_hz {
                out.push(k * step);
                k += 1.0;
            }
        }
    };
    match family {
        FaultFamily::InnerRace => {
            multiples(1.0 - orders.ftf, &mut out);
            let mut h = 1.0;
            while (h * orders.bpfi - 2.0) * unit <= max_hz {
                out.extend([-2.0, -1.0, 1.0, 2.0].map(|m| (h * orders.bpfi + m) * unit));
                h += 1.0;
            }
        }
        FaultFamily::OuterRace => {
            multiples(orders.ftf, &mut out);
            let mut h = 1.0;
            while (h * orders.bpfo - 2.0) * unit <= max_hz {
                out.extend([-2.0, -1.0, 1.0, 2.0].map(|m| (h * orders.bpfo + m) * unit));
                h += 1.0;
            }
        }
        FaultFamily::Ball => {
            multiples(2.0 * orders.bsf, &mut out);
            let base = out.clone();
            for f in base {
                out.extend([-2.0, -1.0, 1.0, 2.0].map(|m| f + m * orders.ftf * unit));
            }
            let mut k = 1.0;
            while k * orders.bsf * unit <= max_hz {
                out.push(k * orders.bsf * unit);
                k += 2.0;
            }
            out.extend((1..=harmonics).map(|h| f64::from(h) * orders.ftf * unit));
        }
        FaultFamily::Cage => {
            out.extend((1..=harmonics).map(|h| f64::from(h) * orders.ftf * unit));
        }
    }
    out.retain(|&f| f > 0.0 && f <= max_hz);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bearing::Catalog;

    #[test]
    fn inner_race_lines_have_shaft_sidebands() {
        let o = FaultOrders::of(Catalog::builtin().get("SKF-6205").unwrap());
        let lines = family_lines(FaultFamily::InnerRace, &o, 3);
        assert_eq!(lines.len(), 3 + 3 * 4);
        let sb = lines
            .iter()
            .find(|l| l.kind == LineKind::Sideband { h: 1, m: -1 })
            .unwrap();
        assert!((sb.order - (o.bpfi - 1.0)).abs() < 1e-12);
        assert_eq!(sb.label(FaultFamily::InnerRace), "1xBPFI-1xfr");
    }

    #[test]
    fn ball_lines_are_two_bsf_multiples_with_cage_sidebands() {
        let o = FaultOrders::of(Catalog::builtin().get("SKF-6205").unwrap());
        let lines = family_lines(FaultFamily::Ball, &o, 2);
        assert!((lines[1].order - 4.0 * o.bsf).abs() < 1e-12);
        assert!(
            lines
                .iter()
                .any(|l| l.kind == LineKind::Support { k: 3 }
                    && (l.order - 3.0 * o.bsf).abs() < 1e-12)
        );
        assert!(family_lines(FaultFamily::OuterRace, &o, 4)
            .iter()
            .all(LineSpec::is_harmonic));
    }

    #[test]
    fn a_ball_explains_its_harmonics_first_and_second_cage_sidebands() {
        // the second FTF sideband of 2 x BSF is a ball's line (its impacts pass the load
        // zone once per cage turn, not sinusoidally): on a simulated ball defect it sat
        // 1.6 % above BPFI and was read as an inner-race fundamental
        let o = FaultOrders::of(Catalog::builtin().get("SKF-6205").unwrap());
        let comb = extended_comb(FaultFamily::Ball, &o, 1.0, 1.0, 20.0, 3);
        let has = |order: f64| comb.iter().any(|&f| (f - order).abs() < 1e-12);
        for k in [1.0, 2.0, 3.0] {
            for m in [-2.0, -1.0, 0.0, 1.0, 2.0] {
                assert!(has(k * 2.0 * o.bsf + m * o.ftf), "{k} x 2BSF {m:+} FTF");
            }
        }
        assert!(!has(2.0 * o.bsf + 3.0 * o.ftf));
    }
}
