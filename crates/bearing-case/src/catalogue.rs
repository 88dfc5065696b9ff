//! The bearing catalogue as a user reads it: `bearing catalogue --json` and
//! the Python package's `catalogue()` are these rows, in user units like a
//! case file's, with each bearing's fault frequencies as orders (multiples
//! of the shaft frequency), which need no speed.

use bearing_dynamics::FaultFrequencies;
use bearing_dynamics::catalogue::CATALOGUE;
use serde_json::{Value, json};

/// One object per catalogue entry, in catalogue order: `name`, `source`,
/// `is_estimate`, `ball_count`, `ball_diameter_mm`, `pitch_diameter_mm`,
/// `contact_angle_deg` and `orders` {`ftf`, `bpfo`, `bpfi`, `bsf`}.
pub fn catalogue_json() -> Vec<Value> {
    CATALOGUE
        .iter()
        .map(|entry| {
            let geometry = entry.geometry();
            // One revolution a second: frequencies in Hz are orders.
            let orders = FaultFrequencies::new(&geometry, 2.0 * std::f64::consts::PI);
            json!({
                "name": entry.name,
                "source": entry.source,
                "is_estimate": entry.is_estimate,
                "ball_count": entry.ball_count,
                "ball_diameter_mm": entry.ball_diameter * 1e3,
                "pitch_diameter_mm": entry.pitch_diameter * 1e3,
                "contact_angle_deg": entry.contact_angle.to_degrees(),
                "orders": {"ftf": orders.ftf, "bpfo": orders.bpfo, "bpfi": orders.bpfi, "bsf": orders.bsf},
            })
        })
        .collect()
}
