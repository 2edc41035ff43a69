use bearing_monitor::bearing::Catalog;
use bearing_monitor::io::trend_store::TrendStore;
use bearing_monitor::monitor::TrendFeed;
use bearing_monitor::trend::TrendSettings;
use std::time::Instant;
fn main() {
    let b = Catalog::builtin().get("SKF-6205").unwrap().clone();
    let fs = 25_600.0;
    let n = 25_600;
    let mut x = 1u64;
    let w: Vec<f64> = (0..n).map(|_| { x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407); (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5 }).collect();
    let mut f = TrendFeed::new(TrendSettings::new(10.0, 196.133), 10.0, None).unwrap();
    let mut times = Vec::new();
    let mut ups = Vec::new();
    for k in 0..400 {
        let t0 = Instant::now();
        let u = f.on_window(k as f64 * 10.0, &w, fs, 29.95, &b).unwrap().unwrap();
        times.push(t0.elapsed().as_secs_f64() * 1e3);
        ups.push(u);
    }
    times.sort_by(f64::total_cmp);
    println!("hop path (indicators + engine + state clone), 1 s @ 25.6 kHz: median {:.2} ms, p99 {:.2} ms", times[200], times[396]);
    let dir = std::env::args().nth(1).unwrap();
    let mut s = TrendStore::open(std::path::Path::new(&format!("{dir}/cost.sqlite"))).unwrap();
    let mut wt = Vec::new();
    for u in &ups {
        let t0 = Instant::now();
        s.append_at("/x/de", Some(0.0), &u.point, &u.state).unwrap();
        wt.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    wt.sort_by(f64::total_cmp);
    println!("store append (WAL, synchronous FULL): median {:.2} ms, p99 {:.2} ms, max {:.2}", wt[200], wt[396], wt[399]);
    let json = serde_json::to_string(&ups[399].state).unwrap();
    println!("state json {} bytes", json.len());
}
