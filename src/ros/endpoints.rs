//! Publishers and subscriptions on topic names resolved through the node's namespace and
//! the command line's remaps: the one place where every node of ours creates them, and
//! the "ready" line that tests and scripts wait for.

use anyhow::Context as _;
use ros2_client::{Node, Publisher, QosProfile, Subscription};

use super::args::RosArgs;
use super::messages::RosMessage;
use super::node::NodeSetup;

/// A publisher of `M` on `name` (relative names resolve under the node's namespace;
/// `-r` remaps apply).
pub fn publisher<M: RosMessage + serde::Serialize>(
    node: &mut Node,
    setup: &NodeSetup,
    ros: &RosArgs,
    name: &str,
    qos: &QosProfile,
) -> anyhow::Result<Publisher<M>> {
    let topic = node
        .create_topic(&setup.topic_name(ros, name)?, M::type_name(), qos)
        .with_context(|| format!("topic {name}"))?;
    node.create_publisher::<M>(&topic, None)
        .with_context(|| format!("publisher on {name}"))
}

/// A subscription to `M` on `name`, resolved as for [`publisher`].
pub fn subscription<M: RosMessage + 'static>(
    node: &mut Node,
    setup: &NodeSetup,
    ros: &RosArgs,
    name: &str,
    qos: &QosProfile,
) -> anyhow::Result<Subscription<M>> {
    let topic = node
        .create_topic(&setup.topic_name(ros, name)?, M::type_name(), qos)
        .with_context(|| format!("topic {name}"))?;
    node.create_subscription::<M>(&topic, None)
        .with_context(|| format!("subscription to {name}"))
}

/// Prints [`ready_line`] on stdout: the line launch scripts and tests wait for.
pub fn announce_ready(node: &Node, extra: &str) {
    println!("{}", ready_line(node, extra));
}

/// `ready node=<fully qualified name> domain=<id>` and `extra` (`key=value ...`); a node
/// whose stdout holds JSON lines (`--json`) prints it on stderr.
pub fn ready_line(node: &Node, extra: &str) -> String {
    let sep = if extra.is_empty() { "" } else { " " };
    format!(
        "ready node={} domain={}{sep}{extra}",
        node.fully_qualified_name(),
        node.domain_id()
    )
}
