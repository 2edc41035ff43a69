//! The async runtime of every node shell: tokio's multi-thread runtime (ros2-client's
//! streams and futures are runtime-agnostic; RustDDS runs its own event-loop thread and
//! wakes them). The node's spinner runs as a task on it; the node's own work (publish
//! loop, subscription handlers) is the future the runtime blocks on.

use anyhow::Context as _;
use ros2_client::Node;

/// Cores this process may use (at least 1).
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// A multi-thread tokio runtime with `worker_threads` workers (at least 1), timers on.
pub fn runtime(worker_threads: usize) -> anyhow::Result<tokio::runtime::Runtime> {
    tokio::runtime::Builder::new_multi_thread()
        .worker_threads(worker_threads.max(1))
        .thread_name("ros-async")
        .enable_time()
        .build()
        .context("cannot start the tokio runtime")
}

/// Spawns the node's spinner (parameter services, graph events, /rosout) on `rt`; it
/// runs until the node is dropped. A spinner error is reported on stderr.
pub fn spawn_spinner(rt: &tokio::runtime::Runtime, node: &mut Node) -> anyhow::Result<()> {
    let spinner = node.spinner().context("cannot start the node's spinner")?;
    rt.spawn(async move {
        if let Err(e) = spinner.spin().await {
            eprintln!("warning: node spinner stopped: {e:?}");
        }
    });
    Ok(())
}

/// Sleeps `d` on the runtime's timer (the one place the shells wait for time).
pub async fn sleep(d: std::time::Duration) {
    tokio::time::sleep(d).await;
}

/// The system time [ns since the epoch] (ros2-client keeps its clock private).
pub fn system_time_ns() -> i64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| i64::try_from(d.as_nanos()).unwrap_or(i64::MAX))
}
