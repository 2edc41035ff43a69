//! The bearing catalog: `params/bearings.yaml`, compiled in, or a user's file of the same form.

use super::{Bearing, BearingError, Material};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::sync::OnceLock;
use thiserror::Error;

const BUILTIN_YAML: &str = include_str!("../../params/bearings.yaml");

#[derive(Debug, Error)]
pub enum CatalogError {
    #[error("bearing catalog is not valid YAML of the expected form: {0}")]
    Parse(String),
    #[error("bearing `{id}` uses material `{material}`, which the catalog does not define")]
    UnknownMaterial { id: String, material: String },
    #[error("no bearing `{id}` in the catalog; known ids: {known}")]
    UnknownBearing { id: String, known: String },
    #[error(transparent)]
    Invalid(#[from] BearingError),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialEntry {
    youngs_modulus_gpa: f64,
    poisson_ratio: f64,
    density_kg_m3: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BearingEntry {
    #[serde(default)]
    description: String,
    #[serde(default)]
    source: String,
    balls: u32,
    ball_diameter_mm: f64,
    pitch_diameter_mm: f64,
    #[serde(default)]
    contact_angle_deg: f64,
    conformity_inner: f64,
    conformity_outer: f64,
    #[serde(default)]
    diametral_clearance_um: f64,
    material: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CatalogFile {
    #[serde(default)]
    materials: BTreeMap<String, MaterialEntry>,
    bearings: BTreeMap<String, BearingEntry>,
}

/// One catalog entry with its human-readable provenance.
#[derive(Debug, Clone)]
pub struct CatalogEntry {
    pub bearing: Bearing,
    pub description: String,
    pub source: String,
}

/// Bearings by id, validated on load.
#[derive(Debug, Clone)]
pub struct Catalog {
    entries: BTreeMap<String, CatalogEntry>,
}

impl Catalog {
    /// The catalog compiled in from `params/bearings.yaml`.
    pub fn builtin() -> &'static Catalog {
        static BUILTIN: OnceLock<Catalog> = OnceLock::new();
        BUILTIN.get_or_init(|| {
            Catalog::from_yaml_str(BUILTIN_YAML)
                .expect("params/bearings.yaml is checked by the unit tests")
        })
    }

    /// Parse and validate a catalog in the `params/bearings.yaml` form.
    pub fn from_yaml_str(text: &str) -> Result<Catalog, CatalogError> {
        let file: CatalogFile =
            serde_norway::from_str(text).map_err(|e| CatalogError::Parse(e.to_string()))?;
        let mut entries = BTreeMap::new();
        for (id, e) in file.bearings {
            let material = match file.materials.get(&e.material) {
                Some(m) => Material {
                    youngs_modulus_pa: m.youngs_modulus_gpa * 1e9,
                    poisson_ratio: m.poisson_ratio,
                    density_kg_m3: m.density_kg_m3,
                },
                None if e.material == "bearing_steel" => Material::BEARING_STEEL,
                None => {
                    return Err(CatalogError::UnknownMaterial {
                        id,
                        material: e.material,
                    })
                }
            };
            let bearing = Bearing {
                id: id.clone(),
                balls: e.balls,
                ball_diameter_m: e.ball_diameter_mm * 1e-3,
                pitch_diameter_m: e.pitch_diameter_mm * 1e-3,
                contact_angle_rad: e.contact_angle_deg.to_radians(),
                conformity_inner: e.conformity_inner,
                conformity_outer: e.conformity_outer,
                diametral_clearance_m: e.diametral_clearance_um * 1e-6,
                material,
            };
            bearing.validate()?;
            entries.insert(
                id,
                CatalogEntry {
                    bearing,
                    description: e.description,
                    source: e.source,
                },
            );
        }
        Ok(Catalog { entries })
    }

    /// The bearing with this id, or an error that lists the known ids.
    pub fn get(&self, id: &str) -> Result<&Bearing, CatalogError> {
        self.entry(id).map(|e| &e.bearing)
    }

    /// The entry (bearing plus provenance) with this id.
    pub fn entry(&self, id: &str) -> Result<&CatalogEntry, CatalogError> {
        self.entries
            .get(id)
            .ok_or_else(|| CatalogError::UnknownBearing {
                id: id.to_string(),
                known: self.ids().collect::<Vec<_>>().join(", "),
            })
    }

    /// All ids, sorted.
    pub fn ids(&self) -> impl Iterator<Item = &str> {
        self.entries.keys().map(String::as_str)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bearing::FaultOrders;

    #[test]
    fn builtin_catalog_loads_and_has_the_required_ids() {
        let cat = Catalog::builtin();
        for id in ["SKF-6205", "SKF-6203", "MFPT", "DFM-85", "PRONOSTIA"] {
            cat.get(id).unwrap();
        }
        assert!(cat.ids().count() >= 8);
    }

    #[test]
    fn cwru_drive_end_orders_match_the_published_multiples() {
        let o = FaultOrders::of(Catalog::builtin().get("SKF-6205").unwrap());
        let sig4 = |a: f64, b: f64| ((a - b) / b).abs() < 0.5e-4;
        assert!(sig4(o.bpfi, 5.4152), "BPFI {}", o.bpfi);
        assert!(sig4(o.bpfo, 3.5848), "BPFO {}", o.bpfo);
        assert!(sig4(o.bsf, 2.3567), "BSF {}", o.bsf);
        // 0.39828 to 4 significant digits is 0.3983
        assert!((o.ftf - 0.39828).abs() < 0.5e-4, "FTF {}", o.ftf);
    }

    #[test]
    fn cwru_fan_end_and_mfpt_orders() {
        let fe = FaultOrders::of(Catalog::builtin().get("SKF-6203").unwrap());
        assert!((fe.bpfi - 4.9469).abs() < 5e-4 && (fe.bpfo - 3.0530).abs() < 5e-4);
        let mfpt = FaultOrders::of(Catalog::builtin().get("MFPT").unwrap()).at(25.0);
        assert!((mfpt.bpfo_hz - 81.125).abs() < 0.01, "{}", mfpt.bpfo_hz);
        assert!((mfpt.bpfi_hz - 118.875).abs() < 0.01, "{}", mfpt.bpfi_hz);
    }

    #[test]
    fn pronostia_matches_the_challenge_document_at_1800_rpm() {
        let f = FaultOrders::of(Catalog::builtin().get("PRONOSTIA").unwrap()).at(30.0);
        assert!((f.bpfo_hz - 168.3).abs() < 0.05, "BPFO {}", f.bpfo_hz);
        assert!((f.bpfi_hz - 221.7).abs() < 0.05, "BPFI {}", f.bpfi_hz);
        assert!((f.bsf_hz - 107.7).abs() < 0.05, "BSF {}", f.bsf_hz);
        assert!((f.ftf_hz - 12.95).abs() < 0.005, "FTF {}", f.ftf_hz);
    }

    #[test]
    fn article_bearing_reproduces_its_theoretical_bpfi() {
        let f = FaultOrders::of(Catalog::builtin().get("DFM-85").unwrap()).at(900.0 / 60.0);
        assert!((f.bpfi_hz - 68.44).abs() < 0.01, "{}", f.bpfi_hz);
    }

    #[test]
    fn unknown_id_lists_the_known_ones() {
        let err = Catalog::builtin().get("NOPE-1").unwrap_err().to_string();
        assert!(err.contains("NOPE-1") && err.contains("SKF-6205"), "{err}");
    }

    #[test]
    fn unphysical_entries_are_rejected() {
        let base = |balls: u32, d: f64| {
            format!(
                "bearings:\n  X:\n    balls: {balls}\n    ball_diameter_mm: {d}\n    pitch_diameter_mm: 40\n    conformity_inner: 0.52\n    conformity_outer: 0.53\n    material: bearing_steel\n"
            )
        };
        assert!(Catalog::from_yaml_str(&base(9, 8.0)).is_ok());
        assert!(Catalog::from_yaml_str(&base(0, 8.0)).is_err());
        assert!(Catalog::from_yaml_str(&base(9, -8.0)).is_err());
        assert!(Catalog::from_yaml_str(&base(9, f64::NAN)).is_err());
        // 20 balls of 8 mm do not fit on a 40 mm pitch circle
        let err = Catalog::from_yaml_str(&base(20, 8.0))
            .unwrap_err()
            .to_string();
        assert!(err.contains("do not fit"), "{err}");
        assert!(Catalog::from_yaml_str("bearings: [1, 2").is_err());
    }
}
