//! Model benchmarks: right-hand side cost (criterion) and real-time factors of whole
//! runs (printed: simulated seconds per wall-clock and per CPU second, medians over
//! 5 single full-model runs and over 7 groups of 8 reduced-model runs).
//!
//! `cargo bench --bench model` (all), `taskset -c 1 cargo bench --bench model -- realtime`
//! (the real-time figures only, pinned to one core).

use bearing_monitor::bearing::Catalog;
use bearing_monitor::cli::simulate::thread_cpu_seconds;
use bearing_monitor::model::dynamics::BearingDynamics;
use bearing_monitor::model::integrate::OdeSystem;
use bearing_monitor::model::{
    simulate, DefectSpec, IntegratorConfig, ModelConfig, ModelKind, Simulation,
};
use criterion::Criterion;
use std::hint::black_box;
use std::time::Instant;

fn case(id: &str, rpm: f64, model: ModelKind) -> (bearing_monitor::bearing::Bearing, ModelConfig) {
    let b = Catalog::builtin().get(id).expect("catalog id").clone();
    let mut c = ModelConfig::at(rpm, 50.0);
    c.model = model;
    c.defect = Some(DefectSpec::with_amplitude(4.6764e-6));
    (b, c)
}

const CASES: [(&str, f64); 2] = [("DFM-85", 900.0), ("SKF-6205", 1797.0)];

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn realtime() {
    println!(
        "real-time factors (1 s recorded + 0.05 s transient at 20 kHz, Ra = 4.6764 um, 50 N, \
         each model's default integrator), medians of repeated runs:"
    );
    for (id, rpm) in CASES {
        for model in [ModelKind::Full, ModelKind::Reduced] {
            let (b, c) = case(id, rpm, model);
            let simulated = c.output.duration_s + c.output.transient_s;
            // The thread CPU clock advances in scheduler ticks (~4 ms): time groups of
            // runs long enough (~0.1 s) and take the median over the groups.
            let (groups, per_group) = if model == ModelKind::Full {
                (5, 1)
            } else {
                (7, 8)
            };
            let (mut walls, mut cpus, mut stats) = (Vec::new(), Vec::new(), None);
            for _ in 0..groups {
                let (w0, c0) = (Instant::now(), thread_cpu_seconds());
                for _ in 0..per_group {
                    stats = Some(simulate(&b, &c).expect("simulation").stats);
                }
                walls.push(w0.elapsed().as_secs_f64() / f64::from(per_group));
                cpus.push((thread_cpu_seconds() - c0) / f64::from(per_group));
            }
            let s = stats.expect("at least one run");
            let (wall, cpu) = (median(walls), median(cpus));
            let method = match c.integrator_in_use() {
                IntegratorConfig::Rk4 { .. } => "rk4",
                IntegratorConfig::Dopri5(_) => "dopri5",
                IntegratorConfig::Rk43(_) => "rk43",
            };
            println!(
                "  {id:9} {rpm:6} r/min {:7} {method:6}: {:7} steps, {:7} rhs, median of \
                 {groups} x {per_group}: wall {wall:.4} s -> {:6.1} x, cpu {cpu:.4} s -> {:6.1} x",
                format!("{model:?}"),
                s.steps,
                s.rhs_evaluations,
                simulated / wall,
                simulated / cpu
            );
        }
    }
}

fn rhs_cost(crit: &mut Criterion) {
    for (id, rpm) in CASES {
        for model in [ModelKind::Full, ModelKind::Reduced] {
            let (b, c) = case(id, rpm, model);
            let sim = Simulation::new(&b, &c).expect("model");
            let y = sim.state().to_vec();
            let dynamics: &BearingDynamics = sim.dynamics();
            let mut dy = vec![0.0; y.len()];
            let mut t = 0.0;
            crit.bench_function(&format!("rhs {id} {model:?}"), |bench| {
                bench.iter(|| {
                    t += 1e-6;
                    dynamics.rhs(black_box(t), black_box(&y), &mut dy);
                    black_box(dy[2]);
                })
            });
        }
    }
}

fn main() {
    // `cargo bench` passes --bench; `cargo test --all-targets` does not: then only
    // criterion's one-shot test mode runs, without the slow real-time runs.
    let args: Vec<String> = std::env::args().collect();
    if args.iter().any(|a| a == "--bench") {
        realtime();
        if args.iter().any(|a| a == "realtime") {
            return;
        }
    }
    let mut crit = Criterion::default().configure_from_args();
    rhs_cost(&mut crit);
    crit.final_summary();
}
