//! A roll database with a known forbidden region, for the guidance and daemon tests: written by
//! the library's own builder to a real file and opened memory-mapped, like any database.
//!
//! One loading condition `Test condition` (GM 2.0 m), Tz 8 and 10 s, Hs 4, 6 and 8 m, headings
//! 0–180° every 15°, speeds 0–20 kn every 5 kn. θsh is 20° (over the 12.5° limit of the first
//! notation: forbidden) in the cells with β ≥ 150° and speed ≤ 5 kn at Hs ≥ 6 m, 5° elsewhere.
//! With the nearest lookup of Sec 1 [4.3.3] the forbidden region is therefore β ≥ 142.5°
//! (halfway between the 135° and 150° cells) and speed < 7.5 kn, at Hs ≥ 5 m (the tie at 5 m
//! goes to the larger Hs).
#![allow(dead_code)]

use paroll::database::{
    Axes, CellStatus, CellValue, ConditionAxis, DatabaseBuilder, DbHeader, DeviceStateAxis,
    FORMAT_VERSION, NotationCriterion, ShipIdentity, sha256_hex,
};
use std::path::Path;

/// The ship file bytes the database is tied to.
pub const SHIP_BYTES: &[u8] = b"guidance test ship";

/// Whether cell (hs, speed, heading) of the test database is forbidden.
pub fn forbidden(hs_m: f64, speed_kn: f64, heading_deg: f64) -> bool {
    hs_m >= 6.0 && speed_kn <= 5.0 && heading_deg >= 150.0
}

/// Writes the test database to `path`.
pub fn write_test_db(path: &Path) {
    let headings: Vec<f64> = (0..=12).map(|i| 15.0 * i as f64).collect();
    let speeds = vec![0.0, 5.0, 10.0, 15.0, 20.0];
    let header = DbHeader {
        format_version: FORMAT_VERSION,
        software_version: "paroll test".into(),
        created: "2026-12-16T00:00:00Z".into(),
        ship: ShipIdentity {
            name: "Guidance test ship".into(),
            file_name: "guidance-test.toml".into(),
            file_sha256: sha256_hex(SHIP_BYTES),
        },
        axes: Axes {
            device_states: vec![DeviceStateAxis::no_devices(1)],
            conditions: vec![ConditionAxis {
                name: "Test condition".into(),
                gm_m: 2.0,
                draft_m: 10.0,
            }],
            tz_s: vec![8.0, 10.0],
            hs_m: vec![4.0, 6.0, 8.0],
            headings_deg: headings.clone(),
            speeds_kn: speeds.clone(),
        },
        criteria: vec![NotationCriterion {
            notation: "none".into(),
            gamma_pr: 1.6,
            theta_pr_deg: vec![20.0],
            limit_deg: vec![12.5],
        }],
        options: serde_json::json!({"test": true}),
        shard: None,
        failures: vec![],
    };
    let mut b = DatabaseBuilder::new(header).expect("valid header");
    let d = b.dims();
    for t in 0..d.n_tz {
        for (h, &hs) in [4.0, 6.0, 8.0].iter().enumerate() {
            for (v, &speed) in speeds.iter().enumerate() {
                for (k, &beta) in headings.iter().enumerate() {
                    let th = if forbidden(hs, speed, beta) {
                        20.0
                    } else {
                        5.0
                    };
                    b.set(
                        d.index(0, 0, t, h, v, k),
                        CellValue {
                            theta_sh_deg: th,
                            ci_lower_deg: th * 0.9,
                            ci_upper_deg: th * 1.1,
                            gumbel_deg: th,
                            status: CellStatus::Simulated,
                            runs: 20,
                            capsized: 0,
                        },
                    );
                }
            }
        }
    }
    b.write_atomic(path).expect("write database");
}
