//! The verdicts of a channel's long blocks ([`super::long_block`]), latched: a fault is
//! taken after two consecutive blocks name it and left after two name something else,
//! and it is in force (the alarm follows it) only once two blocks of the current long
//! block have been diagnosed.
//!
//! Why a latch: a single block's pre-whitened paths can miss what the record shows (dev
//! set 144: 3 of 12 blocks of 2-5 s say `none` where the whole record says outer race on
//! 3 of 3 paths), and a block that holds the join of two unrelated stretches (a record
//! replayed) loses its pre-whitened lines. Why only a fault is in force: where the long
//! blocks say `none`, the evidence of the hops may still name one (fan-end 298 and 299,
//! outer race, named by the evidence and not by the blocks).

use crate::diagnosis::{Diagnosis, Fault};

use super::alarm::{Hysteresis, Latch};

/// Consecutive long blocks that raise and that clear a fault.
pub const LONG_HYSTERESIS: Hysteresis = Hysteresis {
    raise_hops: 2,
    clear_hops: 2,
};

/// A diagnosed long block.
#[derive(Debug, Clone)]
pub struct LongVerdict {
    pub diagnosis: Diagnosis,
    /// The block's length [s].
    pub len_s: f64,
}

/// The latched verdicts of the current long block.
#[derive(Debug, Clone)]
pub struct LongVerdicts {
    latch: Latch<Fault>,
    blocks: u32,
    /// The newest block naming the latched fault.
    latched: Option<LongVerdict>,
}

impl Default for LongVerdicts {
    fn default() -> Self {
        LongVerdicts {
            latch: Latch::new(Fault::None),
            blocks: 0,
            latched: None,
        }
    }
}

impl LongVerdicts {
    /// The long block restarted: its verdicts are gone.
    pub fn forget(&mut self) {
        *self = LongVerdicts::default();
    }

    /// A diagnosis of the current long block, `len_s` long.
    pub fn take(&mut self, diagnosis: Diagnosis, len_s: f64) {
        self.blocks += 1;
        let seen = diagnosis.fault;
        let latched = *self
            .latch
            .update(seen, seen == Fault::None, LONG_HYSTERESIS);
        if seen == latched {
            self.latched = Some(LongVerdict { diagnosis, len_s });
        }
    }

    /// The newest block naming the latched verdict (`none` included).
    pub fn latched(&self) -> Option<&LongVerdict> {
        self.latched.as_ref()
    }

    /// The verdict the alarm follows: once two blocks are diagnosed, the latched one if
    /// it names a fault.
    pub fn in_force(&self) -> Option<&LongVerdict> {
        self.latched.as_ref().filter(|v| {
            self.blocks >= LONG_HYSTERESIS.raise_hops && v.diagnosis.fault != Fault::None
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bearing::Catalog;
    use crate::diagnosis::{analyze, AnalysisConfig, Unit};
    use crate::dsp::synthetic::white_noise;

    fn verdict(fault: Fault) -> Diagnosis {
        let bearing = Catalog::builtin().get("SKF-6205").unwrap();
        let x = white_noise(12_000, 0.1, 3);
        let mut d = analyze(
            &x,
            12_000.0,
            Unit::G,
            29.95,
            bearing,
            &AnalysisConfig::default(),
            None,
        )
        .unwrap();
        d.fault = fault;
        d
    }

    #[test]
    fn a_fault_is_in_force_after_two_blocks_and_survives_one_dissenting_block() {
        use Fault::{InnerRace, None as No, OuterRace};
        let mut v = LongVerdicts::default();
        v.take(verdict(OuterRace), 2.0);
        assert!(v.in_force().is_none(), "one block does not decide");
        v.take(verdict(OuterRace), 4.0);
        assert_eq!(
            v.in_force().map(|l| (l.diagnosis.fault, l.len_s)),
            Some((OuterRace, 4.0))
        );
        // one `none` and one other family: still outer race, from the 4 s block
        v.take(verdict(No), 8.0);
        v.take(verdict(InnerRace), 10.0);
        assert_eq!(v.in_force().map(|l| l.len_s), Some(4.0));
        // two `none` in a row: cleared; nothing in force (the evidence decides)
        v.take(verdict(No), 10.0);
        v.take(verdict(No), 10.0);
        assert!(v.in_force().is_none());
        assert_eq!(v.latched().map(|l| l.diagnosis.fault), Some(No));
        v.forget();
        assert!(v.latched().is_none());
    }
}
