//! Managed (lifecycle) nodes over ros2-client, as rclcpp_lifecycle serves them: the
//! lifecycle_msgs services `~/change_state`, `~/get_state`, `~/get_available_states`,
//! `~/get_available_transitions` and the topic `~/transition_event`, driving a
//! [`Managed`] node through the state machine of [`machine`]. A node starts
//! unconfigured; a requested transition that is not available in the current state is
//! refused (`success: false`, state unchanged). Each accepted transition publishes two
//! events: start -> transition state (the requested transition), then transition state
//! -> goal (TRANSITION_ON_<X>_SUCCESS or _FAILURE).

pub mod machine;

use anyhow::Context as _;
use ros2_client::service::{Server, ServiceMapping};
use ros2_client::{Message, Node, Publisher, ServiceTypeName};
use serde::{Deserialize, Serialize};

use crate::ros::args::RosArgs;
use crate::ros::endpoints::publisher;
use crate::ros::messages::lifecycle_msgs::{
    State as StateMsg, Transition as TransitionMsg, TransitionDescription, TransitionEvent,
};
use crate::ros::node::NodeSetup;
use crate::ros::qos;

use machine::{outcome_label, Callback, State, Transition};

/// A node driven by the lifecycle services.
pub trait Managed {
    /// Runs the node's callback of a transition; `Err(reason)` is a failure (reported on
    /// stderr; the node returns to the state it started from, shutdown still finalizes).
    fn on_transition(&mut self, callback: Callback) -> Result<(), String>;
}

/// lifecycle_msgs/srv/ChangeState request.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ChangeStateRequest {
    /// The transition (by id, or by label with id 0).
    pub transition: TransitionMsg,
}
/// lifecycle_msgs/srv/ChangeState response.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ChangeStateResponse {
    /// Whether the transition ran and succeeded.
    pub success: bool,
}
/// The empty request of GetState, GetAvailableStates, GetAvailableTransitions.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct EmptyRequest {
    /// DDS needs a member (see docs/ROS2.md).
    pub structure_needs_at_least_one_member: u8,
}
/// lifecycle_msgs/srv/GetState response.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct GetStateResponse {
    /// The current state.
    pub current_state: StateMsg,
}
/// lifecycle_msgs/srv/GetAvailableStates response.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct GetAvailableStatesResponse {
    /// Every state of the machine.
    pub available_states: Vec<StateMsg>,
}
/// lifecycle_msgs/srv/GetAvailableTransitions response.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct GetAvailableTransitionsResponse {
    /// The transitions available in the current state.
    pub available_transitions: Vec<TransitionDescription>,
}
impl Message for ChangeStateRequest {}
impl Message for ChangeStateResponse {}
impl Message for EmptyRequest {}
impl Message for GetStateResponse {}
impl Message for GetAvailableStatesResponse {}
impl Message for GetAvailableTransitionsResponse {}

fn state_msg(s: State) -> StateMsg {
    StateMsg {
        id: s.id(),
        label: s.label().into(),
    }
}

fn transition_msg(id: u8, label: &str) -> TransitionMsg {
    TransitionMsg {
        id,
        label: label.into(),
    }
}

/// The lifecycle endpoints of one node.
pub struct LifecycleServices {
    change_state: Server<ChangeStateRequest, ChangeStateResponse>,
    get_state: Server<EmptyRequest, GetStateResponse>,
    get_available_states: Server<EmptyRequest, GetAvailableStatesResponse>,
    get_available_transitions: Server<EmptyRequest, GetAvailableTransitionsResponse>,
    events: Publisher<TransitionEvent>,
}

fn server<Req: Message + Clone + 'static, Resp: Message + 'static>(
    node: &mut Node,
    setup: &NodeSetup,
    ros: &RosArgs,
    name: &str,
    type_name: &str,
) -> anyhow::Result<Server<Req, Resp>> {
    let service_name = setup.topic_name(ros, &format!("~/{name}"))?;
    let qos = qos::reliable(qos::DEFAULT_DEPTH);
    node.create_server(
        ServiceMapping::Enhanced,
        &service_name,
        &ServiceTypeName::new("lifecycle_msgs", type_name),
        qos.clone(),
        qos,
    )
    .with_context(|| format!("service ~/{name}"))
}

impl LifecycleServices {
    /// Creates the four services and the event publisher under the node's name.
    pub fn create(node: &mut Node, setup: &NodeSetup, ros: &RosArgs) -> anyhow::Result<Self> {
        Ok(LifecycleServices {
            change_state: server(node, setup, ros, "change_state", "ChangeState")?,
            get_state: server(node, setup, ros, "get_state", "GetState")?,
            get_available_states: server(
                node,
                setup,
                ros,
                "get_available_states",
                "GetAvailableStates",
            )?,
            get_available_transitions: server(
                node,
                setup,
                ros,
                "get_available_transitions",
                "GetAvailableTransitions",
            )?,
            events: publisher(
                node,
                setup,
                ros,
                "~/transition_event",
                &qos::reliable(qos::DEFAULT_DEPTH),
            )?,
        })
    }

    fn event(&self, id: u8, label: &str, start: State, goal: State) {
        let timestamp = crate::ros::runtime::system_time_ns().max(0) as u64;
        let event = TransitionEvent {
            timestamp,
            transition: transition_msg(id, label),
            start_state: state_msg(start),
            goal_state: state_msg(goal),
        };
        if let Err(e) = self.events.publish(event) {
            eprintln!("warning: TransitionEvent not sent: {e:?}");
        }
    }

    /// Runs `request` in `state` on `node`: the new state, and whether it succeeded.
    fn change(
        &self,
        state: State,
        request: &TransitionMsg,
        node: &mut impl Managed,
    ) -> (State, bool) {
        let Some(t) = Transition::requested(state, request.id, &request.label) else {
            eprintln!(
                "lifecycle: transition {} {:?} refused in state {}",
                request.id,
                request.label,
                state.label()
            );
            return (state, false);
        };
        let (via, callback) = t.via();
        self.event(t.id(), t.label(), state, via);
        let result = node.on_transition(callback);
        if let Err(e) = &result {
            eprintln!("lifecycle: {} failed: {e}", t.label());
        }
        let goal = t.goal(state, result.is_ok());
        self.event(
            t.outcome_id(result.is_ok()),
            outcome_label(result.is_ok()),
            via,
            goal,
        );
        println!("lifecycle state={}", goal.label());
        (goal, result.is_ok())
    }

    /// Serves the lifecycle of `node`, which starts unconfigured, until the process ends.
    pub async fn serve(&self, node: &mut impl Managed) -> anyhow::Result<()> {
        let mut state = State::Unconfigured;
        loop {
            tokio::select! {
                r = self.change_state.async_receive_request() => {
                    let (id, req) = r.context("change_state request")?;
                    let (next, success) = self.change(state, &req.transition, node);
                    state = next;
                    respond(self.change_state.send_response(id, ChangeStateResponse { success }));
                }
                r = self.get_state.async_receive_request() => {
                    let (id, _) = r.context("get_state request")?;
                    let current_state = state_msg(state);
                    respond(self.get_state.send_response(id, GetStateResponse { current_state }));
                }
                r = self.get_available_states.async_receive_request() => {
                    let (id, _) = r.context("get_available_states request")?;
                    let available_states = State::ALL.into_iter().map(state_msg).collect();
                    let response = GetAvailableStatesResponse { available_states };
                    respond(self.get_available_states.send_response(id, response));
                }
                r = self.get_available_transitions.async_receive_request() => {
                    let (id, _) = r.context("get_available_transitions request")?;
                    let available_transitions = Transition::available(state)
                        .into_iter()
                        .map(|t| TransitionDescription {
                            transition: transition_msg(t.id(), t.label()),
                            start_state: state_msg(state),
                            goal_state: state_msg(t.via().0),
                        })
                        .collect();
                    let response = GetAvailableTransitionsResponse { available_transitions };
                    respond(self.get_available_transitions.send_response(id, response));
                }
            }
        }
    }
}

fn respond<E: std::fmt::Debug>(result: Result<(), E>) {
    if let Err(e) = result {
        eprintln!("warning: lifecycle response not sent: {e:?}");
    }
}
