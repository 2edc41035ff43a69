//! The ROS 2 managed-node state machine (design.ros2.org "Managed nodes", as rcl_lifecycle
//! implements it), as plain data: primary states, the transitions a client may request
//! from each, the transition state a request passes through, and where success or
//! failure of the node's callback leads. Ids and labels are lifecycle_msgs'.

/// A state: primary (`Unconfigured`, `Inactive`, `Active`, `Finalized`) or transitional.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    /// lifecycle_msgs/State PRIMARY_STATE_UNCONFIGURED.
    Unconfigured,
    /// PRIMARY_STATE_INACTIVE.
    Inactive,
    /// PRIMARY_STATE_ACTIVE.
    Active,
    /// PRIMARY_STATE_FINALIZED.
    Finalized,
    /// TRANSITION_STATE_CONFIGURING.
    Configuring,
    /// TRANSITION_STATE_CLEANINGUP.
    CleaningUp,
    /// TRANSITION_STATE_SHUTTINGDOWN.
    ShuttingDown,
    /// TRANSITION_STATE_ACTIVATING.
    Activating,
    /// TRANSITION_STATE_DEACTIVATING.
    Deactivating,
    /// TRANSITION_STATE_ERRORPROCESSING.
    ErrorProcessing,
}

impl State {
    /// Every state of the machine (what `get_available_states` lists).
    pub const ALL: [State; 10] = [
        State::Unconfigured,
        State::Inactive,
        State::Active,
        State::Finalized,
        State::Configuring,
        State::CleaningUp,
        State::ShuttingDown,
        State::Activating,
        State::Deactivating,
        State::ErrorProcessing,
    ];

    /// The lifecycle_msgs/State id.
    pub fn id(self) -> u8 {
        match self {
            State::Unconfigured => 1,
            State::Inactive => 2,
            State::Active => 3,
            State::Finalized => 4,
            State::Configuring => 10,
            State::CleaningUp => 11,
            State::ShuttingDown => 12,
            State::Activating => 13,
            State::Deactivating => 14,
            State::ErrorProcessing => 15,
        }
    }

    /// The label rcl_lifecycle gives it.
    pub fn label(self) -> &'static str {
        match self {
            State::Unconfigured => "unconfigured",
            State::Inactive => "inactive",
            State::Active => "active",
            State::Finalized => "finalized",
            State::Configuring => "configuring",
            State::CleaningUp => "cleaningup",
            State::ShuttingDown => "shuttingdown",
            State::Activating => "activating",
            State::Deactivating => "deactivating",
            State::ErrorProcessing => "errorprocessing",
        }
    }
}

/// A transition a client can request (lifecycle_msgs/Transition ids 1..=7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Transition {
    /// TRANSITION_CONFIGURE: unconfigured -> inactive.
    Configure,
    /// TRANSITION_CLEANUP: inactive -> unconfigured.
    Cleanup,
    /// TRANSITION_ACTIVATE: inactive -> active.
    Activate,
    /// TRANSITION_DEACTIVATE: active -> inactive.
    Deactivate,
    /// TRANSITION_UNCONFIGURED_SHUTDOWN / INACTIVE_SHUTDOWN / ACTIVE_SHUTDOWN: -> finalized
    /// (the id is the one of the state it leaves).
    Shutdown(State),
}

/// The node's callback for a transition, as the machine calls it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Callback {
    /// on_configure.
    Configure,
    /// on_cleanup.
    Cleanup,
    /// on_activate.
    Activate,
    /// on_deactivate.
    Deactivate,
    /// on_shutdown.
    Shutdown,
}

impl Transition {
    /// The lifecycle_msgs/Transition id.
    pub fn id(self) -> u8 {
        match self {
            Transition::Configure => 1,
            Transition::Cleanup => 2,
            Transition::Activate => 3,
            Transition::Deactivate => 4,
            Transition::Shutdown(State::Inactive) => 6,
            Transition::Shutdown(State::Active) => 7,
            Transition::Shutdown(_) => 5,
        }
    }

    /// Its label (rcl_lifecycle's).
    pub fn label(self) -> &'static str {
        match self {
            Transition::Configure => "configure",
            Transition::Cleanup => "cleanup",
            Transition::Activate => "activate",
            Transition::Deactivate => "deactivate",
            Transition::Shutdown(_) => "shutdown",
        }
    }

    /// The transitions a client may request in `state`.
    pub fn available(state: State) -> Vec<Transition> {
        match state {
            State::Unconfigured => vec![Transition::Configure, Transition::Shutdown(state)],
            State::Inactive => vec![
                Transition::Cleanup,
                Transition::Activate,
                Transition::Shutdown(state),
            ],
            State::Active => vec![Transition::Deactivate, Transition::Shutdown(state)],
            _ => Vec::new(),
        }
    }

    /// The transition requested in `state` by `id` (or, when `id` is 0, by `label`), if
    /// it is available there.
    pub fn requested(state: State, id: u8, label: &str) -> Option<Transition> {
        Transition::available(state).into_iter().find(|t| {
            if id == 0 {
                t.label() == label
            } else {
                t.id() == id
            }
        })
    }

    /// The state it passes through and the callback run there.
    pub fn via(self) -> (State, Callback) {
        match self {
            Transition::Configure => (State::Configuring, Callback::Configure),
            Transition::Cleanup => (State::CleaningUp, Callback::Cleanup),
            Transition::Activate => (State::Activating, Callback::Activate),
            Transition::Deactivate => (State::Deactivating, Callback::Deactivate),
            Transition::Shutdown(_) => (State::ShuttingDown, Callback::Shutdown),
        }
    }

    /// Where it ends: the goal after a successful callback, the start state after a
    /// failed one (shutdown ends finalized either way).
    pub fn goal(self, start: State, succeeded: bool) -> State {
        match (self, succeeded) {
            (Transition::Shutdown(_), _) => State::Finalized,
            (_, false) => start,
            (Transition::Configure | Transition::Deactivate, true) => State::Inactive,
            (Transition::Cleanup, true) => State::Unconfigured,
            (Transition::Activate, true) => State::Active,
        }
    }

    /// The id of the second event of the transition (transition state -> goal):
    /// TRANSITION_ON_<X>_SUCCESS (10, 20, ..., 50) or _FAILURE (one more).
    pub fn outcome_id(self, succeeded: bool) -> u8 {
        let base = match self {
            Transition::Configure => 10,
            Transition::Cleanup => 20,
            Transition::Activate => 30,
            Transition::Deactivate => 40,
            Transition::Shutdown(_) => 50,
        };
        base + u8::from(!succeeded)
    }
}

/// The label of the second event (rcl_lifecycle's).
pub fn outcome_label(succeeded: bool) -> &'static str {
    if succeeded {
        "transition_success"
    } else {
        "transition_failure"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_primary_paths_and_refusals() {
        let t = |s, id| Transition::requested(s, id, "");
        assert_eq!(t(State::Unconfigured, 1), Some(Transition::Configure));
        assert_eq!(t(State::Unconfigured, 3), None, "activate before configure");
        assert_eq!(t(State::Inactive, 3), Some(Transition::Activate));
        assert_eq!(t(State::Active, 4), Some(Transition::Deactivate));
        assert_eq!(t(State::Active, 7).map(Transition::id), Some(7));
        assert_eq!(t(State::Active, 6), None, "inactive shutdown from active");
        assert_eq!(t(State::Finalized, 1), None);
        assert_eq!(
            Transition::requested(State::Inactive, 0, "shutdown").map(Transition::id),
            Some(6)
        );
        let c = Transition::Configure;
        assert_eq!(c.via(), (State::Configuring, Callback::Configure));
        assert_eq!(c.goal(State::Unconfigured, true), State::Inactive);
        assert_eq!(c.goal(State::Unconfigured, false), State::Unconfigured);
        assert_eq!(
            Transition::Cleanup.goal(State::Inactive, true),
            State::Unconfigured
        );
        assert_eq!(
            Transition::Shutdown(State::Active).goal(State::Active, false),
            State::Finalized
        );
        assert_eq!(c.outcome_id(true), 10);
        assert_eq!(Transition::Deactivate.outcome_id(false), 41);
        let ids: Vec<u8> = State::ALL.iter().map(|s| s.id()).collect();
        assert_eq!(ids, [1, 2, 3, 4, 10, 11, 12, 13, 14, 15]);
    }
}
