//! `bearing_play`: publishes a bag's topics onto the ROS graph with their original timing
//! (scaled by `--rate`) and `/clock` (rosgraph_msgs/Clock, the time of the bag), so that
//! nodes with `use_sim_time:=true` run on bag time. Each topic keeps its recorded QoS.

use std::time::{Duration, Instant};

use ros2_client::{Node, Publisher};
use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::ros::args::RosArgs;
use crate::ros::bag::{Bag, BagMessage, BagTopic};
use crate::ros::endpoints::{announce_ready, publisher};
use crate::ros::messages::builtin_interfaces::Time;
use crate::ros::messages::diagnostic_msgs::DiagnosticArray;
use crate::ros::messages::rosgraph_msgs::Clock;
use crate::ros::messages::sensor_msgs::Imu;
use crate::ros::messages::std_msgs::Float64;
use crate::ros::messages::{
    DiagnosticSpectrum, FaultSeverity, RosMessage, ShaftSpeed, VibrationBatch,
};
use crate::ros::node::NodeSetup;
use crate::ros::qos;
use crate::ros::runtime::{runtime, sleep, spawn_spinner};

/// How the bag is played.
#[derive(Debug, Clone, PartialEq)]
pub struct PlayOptions {
    /// Speed factor (2: twice as fast).
    pub rate: f64,
    /// /clock messages per second of wall time between messages.
    pub clock_hz: f64,
    /// Wall time to wait after start-up for subscribers to match [s].
    pub start_delay_s: f64,
}

type Publish = Box<dyn Fn(&Bag, &BagMessage) -> Result<(), String>>;

fn typed<M: RosMessage + Serialize + DeserializeOwned + std::fmt::Debug + 'static>(
    node: &mut Node,
    setup: &NodeSetup,
    ros: &RosArgs,
    topic: &BagTopic,
) -> anyhow::Result<Publish> {
    let profile = topic
        .offered_qos()
        .first()
        .map(|q| q.profile())
        .unwrap_or_else(|| qos::reliable(qos::DEFAULT_DEPTH));
    let publisher: Publisher<M> = publisher(node, setup, ros, &topic.name, &profile)?;
    Ok(Box::new(move |bag, m| {
        let msg: M = bag.decode(m).map_err(|e| e.to_string())?;
        publisher.publish(msg).map_err(|e| format!("{e:?}"))
    }))
}

fn publisher_for(
    node: &mut Node,
    setup: &NodeSetup,
    ros: &RosArgs,
    topic: &BagTopic,
) -> anyhow::Result<Option<Publish>> {
    let name = |m: &str, n: &str| format!("{m}/msg/{n}");
    let t = topic.type_name.as_str();
    Ok(Some(match t {
        _ if t == name(VibrationBatch::PACKAGE, VibrationBatch::NAME) => {
            typed::<VibrationBatch>(node, setup, ros, topic)?
        }
        _ if t == name(ShaftSpeed::PACKAGE, ShaftSpeed::NAME) => {
            typed::<ShaftSpeed>(node, setup, ros, topic)?
        }
        _ if t == name(FaultSeverity::PACKAGE, FaultSeverity::NAME) => {
            typed::<FaultSeverity>(node, setup, ros, topic)?
        }
        _ if t == name(DiagnosticSpectrum::PACKAGE, DiagnosticSpectrum::NAME) => {
            typed::<DiagnosticSpectrum>(node, setup, ros, topic)?
        }
        _ if t == name(DiagnosticArray::PACKAGE, DiagnosticArray::NAME) => {
            typed::<DiagnosticArray>(node, setup, ros, topic)?
        }
        _ if t == name(Imu::PACKAGE, Imu::NAME) => typed::<Imu>(node, setup, ros, topic)?,
        _ if t == name(Float64::PACKAGE, Float64::NAME) => {
            typed::<Float64>(node, setup, ros, topic)?
        }
        _ => return Ok(None),
    }))
}

/// Plays the bag at `path` until its last message (then exits).
pub fn run(
    ros: &RosArgs,
    domain_id: u16,
    path: &std::path::Path,
    o: &PlayOptions,
) -> anyhow::Result<()> {
    if !(o.rate.is_finite() && o.rate > 0.0 && o.clock_hz.is_finite() && o.clock_hz > 0.0) {
        anyhow::bail!("--rate and --clock-hz must be > 0");
    }
    let bag = Bag::open(path)?;
    let setup = NodeSetup::resolve("bearing_play", ros, domain_id, &[], &|_, _| Ok(()))?;
    let (_context, mut node) =
        setup.create_node(Box::new(|_, _| Ok(())), Box::new(|_, _| Ok(())))?;
    let mut publishers: Vec<Option<Publish>> = Vec::new();
    for t in &bag.topics {
        let p = publisher_for(&mut node, &setup, ros, t)?;
        if p.is_none() {
            eprintln!(
                "warning: topic {} ({}) not played: type not known",
                t.name, t.type_name
            );
        }
        publishers.push(p);
    }
    let clock = publisher::<Clock>(&mut node, &setup, ros, "/clock", &qos::clock())?;
    let rt = runtime(1)?;
    spawn_spinner(&rt, &mut node)?;
    announce_ready(&node, &format!("messages={}", bag.messages.len()));
    let publish_clock = |ns: u64| {
        let msg = Clock {
            clock: Time::from_nanos(ns as i64),
        };
        if let Err(e) = clock.publish(msg) {
            eprintln!("warning: /clock not sent: {e:?}");
        }
    };
    let play = async {
        sleep(Duration::from_secs_f64(o.start_delay_s.max(0.0))).await;
        let Some(first) = bag.messages.first().map(|m| m.log_time_ns) else {
            return anyhow::Ok(());
        };
        let wall0 = Instant::now();
        let bag_at = |wall: Instant| {
            first + (wall.duration_since(wall0).as_secs_f64() * o.rate * 1e9) as u64
        };
        let tick = Duration::from_secs_f64(1.0 / o.clock_hz);
        let (mut sent, mut failed) = (0_u64, 0_u64);
        publish_clock(first);
        for m in &bag.messages {
            let due =
                wall0 + Duration::from_secs_f64((m.log_time_ns - first) as f64 * 1e-9 / o.rate);
            loop {
                let now = Instant::now();
                if now >= due {
                    break;
                }
                sleep((due - now).min(tick)).await;
                let now = Instant::now();
                if now < due {
                    publish_clock(bag_at(now).min(m.log_time_ns));
                }
            }
            publish_clock(m.log_time_ns);
            if let Some(Some(p)) = publishers.get(m.topic) {
                match p(&bag, m) {
                    Ok(()) => sent += 1,
                    Err(e) => {
                        failed += 1;
                        eprintln!("warning: message not played: {e}");
                    }
                }
            }
        }
        println!(
            "played {sent} messages ({failed} failed) in {:.3} s",
            wall0.elapsed().as_secs_f64()
        );
        // let the last samples leave before the participant goes
        sleep(Duration::from_millis(500)).await;
        anyhow::Ok(())
    };
    rt.block_on(play)
}
