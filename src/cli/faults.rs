//! `bearing faults`: the kinematic fault frequencies of a catalog bearing at a speed.

use crate::bearing::{fault_frequencies, Catalog, FaultOrders};
use anyhow::{bail, Result};
use clap::Args;

#[derive(Args, Debug)]
pub struct FaultsArgs {
    /// Bearing id from the catalog (params/bearings.yaml), e.g. SKF-6205.
    #[arg(long)]
    pub bearing: String,
    /// Shaft speed [r/min].
    #[arg(long, allow_negative_numbers = true)]
    pub rpm: f64,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &FaultsArgs) -> Result<()> {
    if !(args.rpm.is_finite() && args.rpm > 0.0) {
        bail!("--rpm must be a finite speed > 0 r/min, got {}", args.rpm);
    }
    let bearing = Catalog::builtin().get(&args.bearing)?;
    let f = fault_frequencies(bearing, args.rpm / 60.0);
    let orders = FaultOrders::of(bearing);
    if args.json {
        let out = serde_json::json!({
            "bearing": bearing.id,
            "rpm": args.rpm,
            "shaft_hz": f.shaft_hz,
            "bpfi_hz": f.bpfi_hz,
            "bpfo_hz": f.bpfo_hz,
            "bsf_hz": f.bsf_hz,
            "ftf_hz": f.ftf_hz,
            "orders": orders,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!(
            "{} at {} r/min (f_r = {:.4} Hz)",
            bearing.id, args.rpm, f.shaft_hz
        );
        println!("  BPFI {:10.4} Hz  ({:.5} x f_r)", f.bpfi_hz, orders.bpfi);
        println!("  BPFO {:10.4} Hz  ({:.5} x f_r)", f.bpfo_hz, orders.bpfo);
        println!(
            "  BSF  {:10.4} Hz  ({:.5} x f_r; ball faults show 2 x BSF)",
            f.bsf_hz, orders.bsf
        );
        println!("  FTF  {:10.4} Hz  ({:.5} x f_r)", f.ftf_hz, orders.ftf);
    }
    Ok(())
}
