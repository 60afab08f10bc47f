//! Froude-Krylov + hydrostatic loads on the instantaneous wetted hull (NR 667 Sec 1 [3.1.2]).
//! Interim panel implementation (exact clipped-panel integration of the hull mesh with the
//! station waves interpolated along x); the sectional fast path replaces it.

use crate::geometry::Hull;
use crate::hydrostatics::{Pose, integrate};
use crate::units::G;
use nalgebra::Vector3;
use thiserror::Error;

/// Errors building the restoring model.
#[derive(Debug, Error)]
pub enum RestoringError {
    /// Bad input (named).
    #[error("restoring model: {0}")]
    Input(String),
}

/// Incident wave at one station at one instant, already scaled by Hs (SI).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StationWave {
    /// Elevation at the station's centreline point, m.
    pub eta_m: f64,
    /// Transverse slope ∂η/∂y (y to port).
    pub deta_dy: f64,
    /// Longitudinal slope ∂η/∂x.
    pub deta_dx: f64,
    /// Mean vertical gradient of the dynamic pressure head over the station's draft (per m).
    pub dhead_dz: f64,
}

/// Pressure load in the earth frame: force (N) and moment about the earth origin (N·m).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PressureLoad {
    /// Force, N.
    pub force_n: Vector3<f64>,
    /// Moment about the earth origin, N·m.
    pub moment_nm: Vector3<f64>,
}

/// The restoring model of a hull.
#[derive(Debug, Clone)]
pub struct SectionRestoring {
    hull: Hull,
    x: Vec<f64>,
    rho: f64,
}

impl SectionRestoring {
    /// Builds the model with `n_stations` evenly spread stations.
    pub fn new(hull: &Hull, n_stations: usize, rho_kg_m3: f64) -> Result<Self, RestoringError> {
        if n_stations < 3 {
            return Err(RestoringError::Input("need ≥ 3 stations".into()));
        }
        let (x0, x1) = hull.x_range_m();
        let x = (0..n_stations)
            .map(|i| x0 + (x1 - x0) * (i as f64 + 0.5) / n_stations as f64)
            .collect();
        Ok(SectionRestoring {
            hull: hull.clone(),
            x,
            rho: rho_kg_m3,
        })
    }

    /// Body x of each station, m.
    pub fn stations_x_m(&self) -> &[f64] {
        &self.x
    }

    /// Keel depth of each station below the calm water at `pose`, m (≥ 0).
    pub fn station_drafts_m(&self, pose: &Pose) -> Vec<f64> {
        self.x.iter().map(|&x| pose.draft_at(x).max(0.0)).collect()
    }

    /// Load at `pose` in the wave `waves` (one per station).
    pub fn load(&self, pose: &Pose, waves: &[StationWave]) -> PressureLoad {
        let x = &self.x;
        let eta = |xe: f64, ye: f64| {
            let j = x.partition_point(|&v| v < xe).clamp(1, x.len() - 1);
            let t = ((xe - x[j - 1]) / (x[j] - x[j - 1])).clamp(0.0, 1.0);
            let (a, b) = (waves[j - 1], waves[j]);
            (1.0 - t) * (a.eta_m + a.deta_dy * ye) + t * (b.eta_m + b.deta_dy * ye)
        };
        let w = integrate(&self.hull.mesh, pose, eta);
        PressureLoad {
            force_n: w.force * self.rho * G,
            moment_nm: w.moment * self.rho * G,
        }
    }

    /// Load in calm water.
    pub fn load_calm(&self, pose: &Pose) -> PressureLoad {
        let w = integrate(&self.hull.mesh, pose, |_, _| 0.0);
        PressureLoad {
            force_n: w.force * self.rho * G,
            moment_nm: w.moment * self.rho * G,
        }
    }
}
