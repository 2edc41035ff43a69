//! Alarm stages with hysteresis: `ok`, `alert` (a significant change from the
//! baseline), `danger` (failure is near). A point's verdict goes through the monitor's
//! [`Latch`]: a higher stage is raised after it held for `raise_points` consecutive
//! points, a lower one taken after `clear_points`, so one burst does not raise an alarm
//! and one quiet snapshot does not clear it.

use crate::monitor::alarm::{Hysteresis, Latch};
use serde::{Deserialize, Serialize};

/// The stage of a bearing's condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AlarmStage {
    Ok,
    Alert,
    Danger,
}

impl AlarmStage {
    pub fn name(self) -> &'static str {
        match self {
            AlarmStage::Ok => "ok",
            AlarmStage::Alert => "alert",
            AlarmStage::Danger => "danger",
        }
    }

    /// The stage named `name` (`ok`, `alert`, `danger`).
    pub fn from_name(name: &str) -> Option<AlarmStage> {
        [AlarmStage::Ok, AlarmStage::Alert, AlarmStage::Danger]
            .into_iter()
            .find(|s| s.name() == name)
    }
}

/// The latched stage of one channel.
#[derive(Debug, Clone, PartialEq)]
pub struct StageLatch {
    latch: Latch<AlarmStage>,
    hysteresis: Hysteresis,
}

impl StageLatch {
    pub fn new(hysteresis: Hysteresis) -> StageLatch {
        StageLatch {
            latch: Latch::new(AlarmStage::Ok),
            hysteresis,
        }
    }

    /// A latch resumed in `stage` with the candidate that was holding (after a restart).
    pub fn resumed(
        stage: AlarmStage,
        pending: Option<(AlarmStage, u32)>,
        hysteresis: Hysteresis,
    ) -> StageLatch {
        StageLatch {
            latch: Latch::resumed(stage, pending),
            hysteresis,
        }
    }

    /// The candidate stage holding and its points, if any.
    pub fn pending(&self) -> Option<(AlarmStage, u32)> {
        self.latch.pending().map(|(s, n)| (*s, n))
    }

    pub fn stage(&self) -> AlarmStage {
        *self.latch.state()
    }

    /// One point's verdict; returns the latched stage.
    pub fn update(&mut self, seen: AlarmStage) -> AlarmStage {
        let lowering = seen < self.stage();
        *self.latch.update(seen, lowering, self.hysteresis)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stages_are_ordered_named_and_latched() {
        assert!(AlarmStage::Ok < AlarmStage::Alert && AlarmStage::Alert < AlarmStage::Danger);
        for s in [AlarmStage::Ok, AlarmStage::Alert, AlarmStage::Danger] {
            assert_eq!(AlarmStage::from_name(s.name()), Some(s));
            assert_eq!(
                serde_json::to_string(&s).unwrap(),
                format!("\"{}\"", s.name())
            );
        }
        let mut l = StageLatch::new(Hysteresis {
            raise_hops: 2,
            clear_hops: 3,
        });
        assert_eq!(l.update(AlarmStage::Danger), AlarmStage::Ok);
        assert_eq!(l.update(AlarmStage::Ok), AlarmStage::Ok);
        assert_eq!(l.update(AlarmStage::Alert), AlarmStage::Ok);
        assert_eq!(l.update(AlarmStage::Alert), AlarmStage::Alert);
        assert_eq!(l.update(AlarmStage::Ok), AlarmStage::Alert);
        assert_eq!(l.update(AlarmStage::Ok), AlarmStage::Alert);
        assert_eq!(l.update(AlarmStage::Ok), AlarmStage::Ok);
    }
}
