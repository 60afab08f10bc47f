//! Operating guidance of a passive tank (NR 667 Sec 1 [3.2.6]: "filling level by loading
//! condition and wave period"): for a loading condition's motion model and the period of the
//! roll to be reduced, the filling level that minimises the steady linear roll amplitude of the
//! coupled ship–tank system ([`super`]'s equations, in the frequency domain).
//!
//! The roll to be reduced has the wave's encounter period for synchronous roll and twice it for
//! parametric roll (the roll at half the encounter frequency, Sec 1 [3.2]); the caller says
//! which by the period given. The ship's roll is the linear oscillator of the model at that
//! frequency: I(ω) = Ixx + A44(ω), C44 (the model's linear restoring), B(ω) = B1 + B44(ω);
//! the tank's quadratic duct loss is left out (linear response) and the condition (mass, G) is
//! kept for every filling level (the change of G with the tank's contents is the booklet's).
//! The response to a roll moment M·e^{iωt}:
//!
//! ```text
//! | C44 − k_r − ω²I + iωB     ω²a_τφ − c_τφ           | |φ|   |M|
//! | ω²a_τφ − c_τφ             c_ττ − ω²a_ττ + iωb_ττ  | |τ| = |0|
//! ```

use super::{TankCoefficients, TankModel};
use crate::hydrodynamics::Dof;
use crate::timedomain::model::MotionModel;
use nalgebra::Complex;
use std::f64::consts::PI;

/// The ship's linear roll oscillator at one frequency.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RollOscillator {
    /// Dry inertia + added inertia A44(ω) about G, kg·m².
    pub inertia_kg_m2: f64,
    /// Linear restoring C44, N·m/rad.
    pub stiffness_nm: f64,
    /// Viscous B1 + wave B44(ω), N·m·s/rad.
    pub damping_nms: f64,
}

impl RollOscillator {
    /// The oscillator of `model` at `omega` (rad/s), A44 and B44 interpolated linearly in the
    /// model's radiation coefficients (clamped at the ends of their frequency range).
    pub fn of_model(model: &MotionModel, omega: f64) -> RollOscillator {
        let r = &model.radiation;
        let k = r.index(Dof::Roll).unwrap_or(1);
        let w = &r.omega_rad_s;
        let at = |v: &dyn Fn(usize) -> f64| -> f64 {
            if omega <= w[0] {
                return v(0);
            }
            for i in 1..w.len() {
                if omega <= w[i] {
                    let s = (omega - w[i - 1]) / (w[i] - w[i - 1]);
                    return v(i - 1) * (1.0 - s) + v(i) * s;
                }
            }
            v(w.len() - 1)
        };
        RollOscillator {
            inertia_kg_m2: model.inertia_kg_m2[0] + at(&|i| r.added_mass[i][(k, k)]),
            stiffness_nm: model.restoring_linear[(1, 1)],
            damping_nms: model.roll_damping.b1_nms + at(&|i| r.damping[i][(k, k)]),
        }
    }

    /// Steady roll amplitude per unit roll moment at `omega` (rad/s), rad/(N·m), with the
    /// tank `tank` (none: the ship alone).
    pub fn amplitude(&self, tank: Option<&TankCoefficients>, omega: f64) -> f64 {
        let w2 = omega * omega;
        let ship = |k_r: f64| {
            Complex::new(
                self.stiffness_nm - k_r - w2 * self.inertia_kg_m2,
                omega * self.damping_nms,
            )
        };
        match tank {
            None => 1.0 / ship(0.0).norm(),
            Some(t) => {
                let dt = Complex::new(t.c_tt - w2 * t.a_tt, omega * t.b_linear);
                let x = w2 * t.a_tp - t.c_tp;
                (dt / (ship(t.residual_roll_stiffness) * dt - x * x)).norm()
            }
        }
    }
}

/// The best filling level for one roll period.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FillingAdvice {
    /// Period of the roll to be reduced, s.
    pub roll_period_s: f64,
    /// The filling level: `fluid_level_m` of a U-tube (above the duct bottom) or
    /// `fluid_depth_m` of a flume tank, m.
    pub level_m: f64,
    /// Natural period of the tank's fluid at that level, s.
    pub tank_period_s: f64,
    /// Roll amplitude with the tank at that level over that without the tank, –.
    pub amplitude_ratio: f64,
}

/// The levels a tank can be filled to: `n` levels evenly inside the open range of its key.
fn levels(tank: &TankModel, n: usize) -> (f64, f64, usize) {
    let (lo, hi) = tank.level_range_m();
    (lo, hi, n.max(2))
}

/// For the condition of `model` (G at `kg_m` above the base line) and each roll period of
/// `roll_periods_s` (s), the filling level of `tank` among `n` levels evenly inside its valid
/// range that gives the smallest steady linear roll amplitude.
pub fn filling_guidance(
    model: &MotionModel,
    kg_m: f64,
    tank: &TankModel,
    roll_periods_s: &[f64],
    n: usize,
) -> Vec<FillingAdvice> {
    let (lo, hi, n) = levels(tank, n);
    roll_periods_s
        .iter()
        .map(|&t| {
            let omega = 2.0 * PI / t;
            let ship = RollOscillator::of_model(model, omega);
            let bare = ship.amplitude(None, omega);
            let mut best: Option<FillingAdvice> = None;
            for i in 0..n {
                let level = lo + (hi - lo) * (i as f64 + 0.5) / n as f64;
                let c = tank.at_level(level).coefficients(kg_m);
                let ratio = ship.amplitude(Some(&c), omega) / bare;
                if best.is_none_or(|b| ratio < b.amplitude_ratio) {
                    best = Some(FillingAdvice {
                        roll_period_s: t,
                        level_m: level,
                        tank_period_s: c.natural_period_s(),
                        amplitude_ratio: ratio,
                    });
                }
            }
            best.unwrap_or(FillingAdvice {
                roll_period_s: t,
                level_m: f64::NAN,
                tank_period_s: f64::NAN,
                amplitude_ratio: f64::NAN,
            })
        })
        .collect()
}

/// The advice of one loading condition at one wave encounter period (Sec 1 [3.2.6]).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct GuidanceRow {
    /// The loading condition's name.
    pub condition: String,
    /// Its GM, m (without the tank's free surface: the tank model carries it).
    pub gm_m: f64,
    /// Wave encounter period Te, s.
    pub encounter_period_s: f64,
    /// Against parametric roll: the roll at twice the encounter period (Sec 1 [3.2]).
    pub parametric: FillingAdvice,
    /// Against synchronous roll: the roll at the encounter period.
    pub synchronous: FillingAdvice,
}

/// The tank's operating guidance (Sec 1 [3.2.6]): for each condition of `conditions` (with
/// its zero-speed motion model of `ship`) and each wave encounter period of
/// `encounter_periods_s` (s), the filling level among `n_levels` evenly inside the tank's
/// valid range that gives the smallest roll against parametric roll (roll period 2·Te) and
/// against synchronous roll (Te), from [`filling_guidance`].
pub fn operating_guidance(
    ship: &crate::ship::Ship,
    conditions: &[crate::ship::Condition],
    encounter_periods_s: &[f64],
    n_levels: usize,
    options: &crate::timedomain::model::ModelOptions,
) -> Result<Vec<GuidanceRow>, crate::timedomain::TimeDomainError> {
    let tank = super::DeviceModels::ship_tank(ship).ok_or_else(|| {
        crate::timedomain::TimeDomainError::Input(
            "the ship file has no simulated tank ([anti_rolling.u_tube] or [anti_rolling.flume]): \
             no filling level to advise"
                .into(),
        )
    })?;
    let mut rows = Vec::new();
    for c in conditions {
        let model = MotionModel::build(ship, c, 0.0, options)?;
        let double: Vec<f64> = encounter_periods_s.iter().map(|t| 2.0 * t).collect();
        let par = filling_guidance(&model, c.kg_corrected_m, &tank, &double, n_levels);
        let syn = filling_guidance(
            &model,
            c.kg_corrected_m,
            &tank,
            encounter_periods_s,
            n_levels,
        );
        for ((&te, p), s) in encounter_periods_s.iter().zip(par).zip(syn) {
            rows.push(GuidanceRow {
                condition: c.name.clone(),
                gm_m: c.gm_m,
                encounter_period_s: te,
                parametric: p,
                synchronous: s,
            });
        }
    }
    Ok(rows)
}
