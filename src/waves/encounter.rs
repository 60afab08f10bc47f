//! Encounter frequency and relative wave direction (NR 667 App 1 [3.1.3], Sec 1 [4.3.2]).
//!
//! A deep-water component of frequency ω travelling at angle μ from the ship's heading (μ = 0
//! following, π head) is met by a ship at speed V with ωe = ω − k·V·cos μ, k = ω²/g. In
//! following and quartering seas ωe falls to zero (waves as fast as the ship along its course)
//! and becomes negative (the ship overtakes the waves); one apparent frequency |ωe| then belongs
//! to up to three wave frequencies ([`wave_frequencies_for_encounter`]).

use crate::units::G;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Encounter frequency ωe = ω − (ω²/g)·V·cos μ, rad/s (signed), NR 667 App 1 [3.1.3].
pub fn encounter_frequency(omega: f64, speed_ms: f64, mu_rad: f64) -> f64 {
    omega - omega * omega / G * speed_ms * libm::cos(mu_rad)
}

/// dωe/dω = 1 − 2ω·V·cos μ / g (its zero is the following-sea turning point ω = g/(2V cos μ)).
pub fn encounter_jacobian(omega: f64, speed_ms: f64, mu_rad: f64) -> f64 {
    1.0 - 2.0 * omega * speed_ms * libm::cos(mu_rad) / G
}

/// Every wave frequency ω > 0 (rad/s, increasing) whose encounter frequency has magnitude
/// `omega_e_abs` (rad/s) at speed `speed_ms` and relative direction `mu_rad`: roots of
/// c·ω² − ω ± |ωe| = 0 with c = V·cos μ / g. Head seas give one, following seas up to three.
pub fn wave_frequencies_for_encounter(omega_e_abs: f64, speed_ms: f64, mu_rad: f64) -> Vec<f64> {
    let w = omega_e_abs.abs();
    let c = speed_ms * libm::cos(mu_rad) / G;
    let mut out = Vec::new();
    if c.abs() < 1e-15 {
        if w > 0.0 {
            out.push(w);
        }
        return out;
    }
    for s in [w, -w] {
        // c·ω² − ω + s = 0, stable form: q = (1 + √(1 − 4cs))/2, roots q/c and s/q.
        let disc = 1.0 - 4.0 * c * s;
        if disc < 0.0 {
            continue;
        }
        let q = 0.5 * (1.0 + disc.sqrt());
        for r in [q / c, s / q] {
            if r > 0.0 && r.is_finite() {
                out.push(r);
            }
        }
    }
    out.sort_by(f64::total_cmp);
    out.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * a.abs().max(1.0));
    out
}

/// Encounter spectrum of a long-crested sea at relative direction `mu_rad` met at `speed_ms`:
/// the density (m²·s/rad per m² of Hs²) of the apparent frequency |ωe|,
/// S_e(|ωe|) = Σ over the roots ω of S(ω) / |dωe/dω| (energy conserved; infinite at the
/// following-sea turning point |ωe| = g/(4V·cos μ), where dωe/dω = 0).
pub fn encounter_spectrum(
    spectrum: &super::Spectrum,
    speed_ms: f64,
    mu_rad: f64,
    omega_e_abs: f64,
) -> f64 {
    wave_frequencies_for_encounter(omega_e_abs, speed_ms, mu_rad)
        .into_iter()
        .map(|w| spectrum.density(w) / encounter_jacobian(w, speed_ms, mu_rad).abs())
        .sum()
}

/// Encounter spectrum of a short-crested sea: [`encounter_spectrum`] averaged over the
/// spreading, S_e(|ωe|) = ∫ D(Δθ)·S_e,long(|ωe|; μ = β + Δθ) dΔθ, by the midpoint rule on 360
/// directions (m²·s/rad per m² of Hs²). The spreading smooths the turning-point singularity.
pub fn encounter_spectrum_short_crested(
    spectrum: &super::Spectrum,
    spreading: &super::Spreading,
    speed_ms: f64,
    beta_rad: f64,
    omega_e_abs: f64,
) -> f64 {
    match spreading {
        super::Spreading::LongCrested => {
            encounter_spectrum(spectrum, speed_ms, beta_rad, omega_e_abs)
        }
        super::Spreading::CosN { .. } => {
            const N: usize = 360;
            let h = PI / N as f64;
            (0..N)
                .map(|i| {
                    let d = -PI / 2.0 + (i as f64 + 0.5) * h;
                    spreading.density(d)
                        * encounter_spectrum(spectrum, speed_ms, beta_rad + d, omega_e_abs)
                        * h
                })
                .sum()
        }
    }
}

/// Speed component along the waves, V·cos β (m/s), at which the encounter frequency of a wave
/// of period `tw_s` is twice the roll natural frequency (period `t_roll_s`):
/// V·cos β = (g·TW/2π)·(1 − 2·TW/Tθ), NR 667 App 1 [3.1.3].
pub fn parametric_resonance_speed_cos_beta(tw_s: f64, t_roll_s: f64) -> f64 {
    G * tw_s / (2.0 * PI) * (1.0 - 2.0 * tw_s / t_roll_s)
}

/// Side of the ship the waves come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WaveSide {
    /// Exactly from ahead or astern.
    AheadOrAstern,
    /// From the starboard side.
    Starboard,
    /// From the port side.
    Port,
}

/// Waves relative to the ship, from the onboard (compass) quantities.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RelativeWave {
    /// NR 667 heading β, deg, in [0, 180]: 0 following, 180 head seas (symmetric in side).
    pub beta_deg: f64,
    /// Propagation direction relative to the bow, deg, in (−180, 180], counter-clockwise seen
    /// from above (positive towards port): the μ of the kinematics.
    pub mu_deg: f64,
    /// Side the waves come from.
    pub from_side: WaveSide,
}

/// Wraps an angle in degrees to (−180, 180].
pub fn wrap_deg_180(a_deg: f64) -> f64 {
    let r = a_deg.rem_euclid(360.0);
    if r > 180.0 { r - 360.0 } else { r }
}

/// Relative wave from the mean wave direction **from which waves come** (deg true, clockwise
/// from north, as onboard sensors and MQTT give it) and the ship's course (deg true), for the
/// query of NR 667 Sec 1 [4.3.2]. Waves from dead ahead give β = 180°; from astern β = 0°.
pub fn relative_wave(wave_from_true_deg: f64, course_true_deg: f64) -> RelativeWave {
    // Propagation direction (towards), compass; relative to the bow, clockwise positive.
    let rel_cw = wrap_deg_180(wave_from_true_deg + 180.0 - course_true_deg);
    let mu_deg = wrap_deg_180(-rel_cw);
    let beta_deg = mu_deg.abs();
    // Travelling towards port (μ > 0) means coming from starboard.
    let from_side = if beta_deg < 1e-9 || (180.0 - beta_deg) < 1e-9 {
        WaveSide::AheadOrAstern
    } else if mu_deg > 0.0 {
        WaveSide::Starboard
    } else {
        WaveSide::Port
    };
    RelativeWave {
        beta_deg,
        mu_deg,
        from_side,
    }
}
