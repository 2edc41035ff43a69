//! Generates the Rust message types of `src/ros/messages.rs` from the `.msg` files:
//! the project's own `msg/*.msg` (package `bearing_monitor_msgs`) and the vendored
//! standard messages `ros/vendor_msgs/<package>/msg/*.msg`. Output: `$OUT_DIR/ros_messages.rs`,
//! one `pub mod <package>` per package.

use std::error::Error;
use std::fs;
use std::path::{Path, PathBuf};

#[allow(dead_code)]
#[path = "src/ros/msg_definition/mod.rs"]
mod msg_definition;

fn msg_files(dir: &Path) -> Result<Vec<PathBuf>, Box<dyn Error>> {
    let mut files: Vec<PathBuf> = fs::read_dir(dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "msg"))
        .collect();
    files.sort();
    Ok(files)
}

fn package_module(package: &str, dir: &Path) -> Result<String, Box<dyn Error>> {
    let mut defs = Vec::new();
    for file in msg_files(dir)? {
        let name = file
            .file_stem()
            .and_then(|s| s.to_str())
            .ok_or_else(|| format!("bad file name {}", file.display()))?;
        let text = fs::read_to_string(&file)?;
        defs.push(msg_definition::parse_message(package, name, &text)?);
    }
    let body = msg_definition::rust_module(&defs)?;
    Ok(format!(
        "/// Messages of the ROS package `{package}` (generated from {}).\npub mod {package} {{\n{body}}}\n",
        dir.display()
    ))
}

fn main() -> Result<(), Box<dyn Error>> {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR")?);
    println!("cargo::rerun-if-changed=msg");
    println!("cargo::rerun-if-changed=ros/vendor_msgs");
    println!("cargo::rerun-if-changed=src/ros/msg_definition");

    let mut packages = vec![("bearing_monitor_msgs".to_string(), root.join("msg"))];
    let vendor = root.join("ros/vendor_msgs");
    let mut vendored: Vec<PathBuf> = fs::read_dir(&vendor)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.join("msg").is_dir())
        .collect();
    vendored.sort();
    for dir in vendored {
        let package = dir
            .file_name()
            .and_then(|s| s.to_str())
            .ok_or_else(|| format!("bad package folder {}", dir.display()))?
            .to_string();
        packages.push((package, dir.join("msg")));
    }

    let mut out = String::new();
    for (package, dir) in &packages {
        out.push_str(&package_module(package, dir)?);
    }
    let out_dir = PathBuf::from(std::env::var("OUT_DIR")?);
    fs::write(out_dir.join("ros_messages.rs"), out)?;
    Ok(())
}
