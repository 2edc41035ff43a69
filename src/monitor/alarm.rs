//! Alarm hysteresis of a condition monitor: a new state (a fault, a higher level) is
//! raised only after it held for `raise_hops` consecutive hops, and a state is cleared
//! (back to no fault, down to a lower level) only after `clear_hops` consecutive hops
//! said so. One verdict now and then does not make the alarm flap.

/// Raise and clear counts, in hops.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Hysteresis {
    /// Consecutive hops a new, higher state must hold before it is raised.
    pub raise_hops: u32,
    /// Consecutive hops a lower state (or no fault) must hold before it is taken.
    pub clear_hops: u32,
}

impl Default for Hysteresis {
    fn default() -> Self {
        Hysteresis {
            raise_hops: 3,
            clear_hops: 6,
        }
    }
}

/// A latched state: what the alarm says, and the candidate that is holding.
#[derive(Debug, Clone, PartialEq)]
pub struct Latch<T> {
    state: T,
    candidate: Option<(T, u32)>,
}

impl<T: PartialEq + Clone> Latch<T> {
    /// A latch in `initial` (e.g. no fault, level OK).
    pub fn new(initial: T) -> Latch<T> {
        Latch {
            state: initial,
            candidate: None,
        }
    }

    /// A latch in `state` with `pending` = (candidate, hops it held) as
    /// [`Latch::pending`] gave it: a stored latch resumed exactly.
    pub fn resumed(state: T, pending: Option<(T, u32)>) -> Latch<T> {
        Latch {
            state,
            candidate: pending,
        }
    }

    /// The candidate holding and its hops, if any.
    pub fn pending(&self) -> Option<(&T, u32)> {
        self.candidate.as_ref().map(|(c, n)| (c, *n))
    }

    /// The latched state.
    pub fn state(&self) -> &T {
        &self.state
    }

    /// Consecutive hops the pending candidate has held (0 without one).
    pub fn pending_hops(&self) -> u32 {
        self.candidate.as_ref().map_or(0, |c| c.1)
    }

    /// One hop's verdict `seen`; `lowering` says whether taking it would lower the alarm
    /// (needs `clear_hops`) rather than raise or change it (`raise_hops`). Returns the
    /// latched state after this hop.
    pub fn update(&mut self, seen: T, lowering: bool, h: Hysteresis) -> &T {
        if seen == self.state {
            self.candidate = None;
            return &self.state;
        }
        let count = match &self.candidate {
            Some((c, n)) if *c == seen => n + 1,
            _ => 1,
        };
        let needed = if lowering { h.clear_hops } else { h.raise_hops };
        if count >= needed.max(1) {
            self.state = seen;
            self.candidate = None;
        } else {
            self.candidate = Some((seen, count));
        }
        &self.state
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn raised_after_k_cleared_after_m_and_single_hops_do_not_flap() {
        let h = Hysteresis {
            raise_hops: 3,
            clear_hops: 5,
        };
        let mut l = Latch::new("none");
        let verdict = |v: &'static str| (v, v == "none");
        // alternating verdicts never raise
        for k in 0..20 {
            let (v, low) = verdict(if k % 2 == 0 { "inner_race" } else { "none" });
            assert_eq!(*l.update(v, low, h), "none");
        }
        for k in 0..3 {
            let s = *l.update("inner_race", false, h);
            assert_eq!(s, if k < 2 { "none" } else { "inner_race" });
        }
        // four hops of none and one of the fault again: still raised
        for _ in 0..4 {
            assert_eq!(*l.update("none", true, h), "inner_race");
        }
        assert_eq!(*l.update("inner_race", false, h), "inner_race");
        for k in 0..5 {
            let s = *l.update("none", true, h);
            assert_eq!(s, if k < 4 { "inner_race" } else { "none" });
        }
        assert_eq!(l.pending_hops(), 0);
    }
}
