//! The managed variant of the monitor (`lifecycle: true`): the node starts unconfigured
//! and follows the lifecycle services ([`crate::ros::lifecycle`]). configure creates the
//! publishers and the analysis workers with the parameters as they are then; activate
//! subscribes to the inputs and starts /diagnostics; deactivate deletes the
//! subscriptions and stops every output (inactive: subscribed to nothing, publishing
//! nothing); cleanup and shutdown also drop the workers and publishers.

use ros2_client::Node;

use crate::ros::endpoints::announce_ready;
use crate::ros::lifecycle::machine::Callback;
use crate::ros::lifecycle::{LifecycleServices, Managed};

use super::{activate, configure, Active, Configured, Wiring};

struct ManagedMonitor<'a> {
    node: &'a mut Node,
    wiring: &'a Wiring,
    configured: Option<Configured>,
    active: Option<Active>,
}

impl Managed for ManagedMonitor<'_> {
    fn on_transition(&mut self, callback: Callback) -> Result<(), String> {
        match callback {
            Callback::Configure => {
                let c = configure(self.node, self.wiring).map_err(|e| format!("{e:#}"))?;
                self.configured = Some(c);
            }
            Callback::Activate => {
                let c = self.configured.as_ref().ok_or("not configured")?;
                let a = activate(self.node, self.wiring, c).map_err(|e| format!("{e:#}"))?;
                self.active = Some(a);
            }
            Callback::Deactivate => self.active = None,
            Callback::Cleanup | Callback::Shutdown => {
                self.active = None;
                self.configured = None;
            }
        }
        Ok(())
    }
}

/// Serves the monitor's lifecycle until the process is stopped.
pub async fn serve(node: &mut Node, wiring: &Wiring) -> anyhow::Result<()> {
    let services = LifecycleServices::create(node, &wiring.setup, &wiring.ros)?;
    announce_ready(node, "lifecycle=unconfigured");
    let mut monitor = ManagedMonitor {
        node,
        wiring,
        configured: None,
        active: None,
    };
    services.serve(&mut monitor).await
}
