//! Roll assessment of one loading condition in one sea state over headings and speeds
//! (NR 667 Sec 1 [3.2]–[3.3]), reduced to the criterion of Sec 1 [4.1] and the polar plot of
//! Sec 1 [4.2]: for every (speed, heading) cell, `realizations` one-hour simulations of the same
//! spectrum with different random phases (Sec 1 [3.3.1]–[3.3.2]), the maximum |roll| of each,
//! and θsh = their median, the one-hour maximum with exceedance probability 0.5 (Sec 1 [3.3.3]).
//!
//! Work is spread over all cores by rayon, one simulation per task; every realization is a pure
//! function of (Tz, seed, index) (`waves::seed`), the same for all headings and speeds, so the
//! result does not depend on the number of threads.

use crate::plots::polar::PolarCell;
use crate::ship::{Condition, Ship};
use crate::statistics::{self, MaximumEstimate};
use crate::timedomain::TimeDomainError;
use crate::timedomain::input::WaveInput;
use crate::timedomain::model::{ModelOptions, MotionModel};
use crate::timedomain::restoring::SectionRestoring;
use crate::timedomain::simulate::{SimulationOptions, Simulator};
use crate::units::kn_to_ms;
use crate::waves::{EncounterField, Realization, WaveSpec};
use rayon::prelude::*;

/// What to compute.
#[derive(Debug, Clone)]
pub struct AssessmentOptions {
    /// Headings β, deg (Sec 1 [3.2.2]: 0 to 180 by ≤ 15).
    pub headings_deg: Vec<f64>,
    /// Speeds, kn (Sec 1 [3.2.3]: 0 to the service speed by ≤ 5).
    pub speeds_kn: Vec<f64>,
    /// Realizations per cell (Sec 1 [3.3.1]: ≥ 20).
    pub realizations: u32,
    /// Base seed of the random phases.
    pub seed: u64,
    /// Simulation options (duration ≥ 3600 s for the rule, Sec 1 [3.3.2]).
    pub simulation: SimulationOptions,
    /// Model options.
    pub model: ModelOptions,
    /// Sections of the restoring model.
    pub stations: usize,
}

impl AssessmentOptions {
    /// The rule's grid: headings 0–180° by 15°, speeds 0 to `max_speed_kn` by 5 kn, 20
    /// one-hour realizations.
    pub fn nr667(max_speed_kn: f64) -> AssessmentOptions {
        let n = (max_speed_kn / 5.0).ceil().max(0.0) as usize;
        AssessmentOptions {
            headings_deg: (0..=12).map(|i| 15.0 * i as f64).collect(),
            speeds_kn: (0..=n)
                .map(|i| (5.0 * i as f64).min(max_speed_kn))
                .collect(),
            realizations: 20,
            seed: 667,
            simulation: SimulationOptions::default(),
            model: ModelOptions::default(),
            stations: 40,
        }
    }
}

/// One (speed, heading) cell.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CellResult {
    /// Speed, kn.
    pub speed_kn: f64,
    /// Heading β, deg.
    pub heading_deg: f64,
    /// The maximum |roll| of each realization, deg (capsized runs: the heel where they stopped).
    pub maxima_deg: Vec<f64>,
    /// θsh: median of the maxima, deg (Sec 1 [3.3.3]).
    pub theta_sh_deg: f64,
    /// The median with its distribution-free interval and the Gumbel estimate (rad), when
    /// there are at least two realizations.
    pub estimate: Option<MaximumEstimate>,
    /// Runs stopped at the capsize heel.
    pub capsized: usize,
}

/// The assessment of one (condition, Hs, Tz).
#[derive(Debug, Clone, serde::Serialize)]
pub struct Assessment {
    /// Condition name.
    pub condition: String,
    /// Corrected GM, m.
    pub gm_m: f64,
    /// Significant wave height, m.
    pub hs_m: f64,
    /// Mean zero up-crossing period, s.
    pub tz_s: f64,
    /// The cells, speed-major.
    pub cells: Vec<CellResult>,
    /// Simulated hours.
    pub simulated_hours: f64,
    /// Wall time, s.
    pub wall_s: f64,
    /// Model warnings.
    pub warnings: Vec<String>,
}

impl Assessment {
    /// The polar-plot cells (θsh per speed and heading).
    pub fn polar_cells(&self) -> Vec<PolarCell> {
        self.cells
            .iter()
            .map(|c| PolarCell {
                speed_kn: c.speed_kn,
                heading_deg: c.heading_deg,
                roll_deg: c.theta_sh_deg,
            })
            .collect()
    }
}

/// Runs the assessment of `cond` of `ship` in the NR 667 sea (PM, cos^8) of `hs_m`, `tz_s`.
pub fn assess(
    ship: &Ship,
    cond: &Condition,
    hs_m: f64,
    tz_s: f64,
    opts: &AssessmentOptions,
) -> Result<Assessment, TimeDomainError> {
    let start = std::time::Instant::now();
    if opts.headings_deg.is_empty() || opts.speeds_kn.is_empty() || opts.realizations == 0 {
        return Err(TimeDomainError::Input(
            "assessment: need ≥ 1 heading, ≥ 1 speed and ≥ 1 realization".into(),
        ));
    }
    let spec = WaveSpec::nr667(tz_s)?;
    let reals: Vec<Realization> = (0..opts.realizations)
        .map(|i| Realization::generate(&spec, opts.seed, i))
        .collect::<Result<_, _>>()?;
    let restoring = SectionRestoring::new(&ship.hull, opts.stations, ship.rho())?;
    let mut warnings = Vec::new();
    let mut cells = Vec::new();
    // The 2-D solutions and kernels are speed-independent: one build, one model per speed.
    let base = MotionModel::build(ship, cond, kn_to_ms(opts.speeds_kn[0]), &opts.model)?;
    for &v in &opts.speeds_kn {
        let model = base.at_speed(ship, cond, kn_to_ms(v), &opts.model)?;
        warnings.extend(model.warnings.iter().cloned());
        let sim = Simulator::new(&model, &restoring, &ship.hull, &cond.pose)?;
        let jobs: Vec<(usize, usize)> = (0..opts.headings_deg.len())
            .flat_map(|h| (0..reals.len()).map(move |r| (h, r)))
            .collect();
        let maxima: Vec<(usize, f64, bool)> = jobs
            .par_iter()
            .map(|&(h, r)| {
                let beta = opts.headings_deg[h].to_radians();
                let field = EncounterField::new(&reals[r], beta, kn_to_ms(v))?;
                let mut input =
                    WaveInput::new(&field, &model, &restoring, &cond.pose, opts.simulation.dt_s)?;
                let rec = sim.run(&mut input, hs_m, &opts.simulation)?;
                let m = statistics::record_abs_maximum(&rec.roll_rad, rec.dt_s)?.abs_max;
                // A capsized run stopped at the capsize heel: its maximum is at least that.
                let m = if rec.capsized_at_s.is_some() {
                    m.max(opts.simulation.capsize_heel_rad)
                } else {
                    m
                };
                Ok((h, m, rec.capsized_at_s.is_some()))
            })
            .collect::<Result<_, TimeDomainError>>()?;
        for (h, &beta) in opts.headings_deg.iter().enumerate() {
            let mut m: Vec<f64> = maxima.iter().filter(|x| x.0 == h).map(|x| x.1).collect();
            let capsized = maxima.iter().filter(|x| x.0 == h && x.2).count();
            m.sort_by(|a, b| a.total_cmp(b));
            let estimate = if m.len() >= 2 {
                Some(statistics::median_maximum(
                    &m,
                    statistics::DEFAULT_CONFIDENCE,
                )?)
            } else {
                None
            };
            let theta = estimate.as_ref().map(|e| e.median_rad).unwrap_or(m[0]);
            cells.push(CellResult {
                speed_kn: v,
                heading_deg: beta,
                maxima_deg: m.iter().map(|x| x.to_degrees()).collect(),
                theta_sh_deg: theta.to_degrees(),
                estimate,
                capsized,
            });
        }
    }
    warnings.sort();
    warnings.dedup();
    let hours = (opts.speeds_kn.len() * opts.headings_deg.len() * opts.realizations as usize)
        as f64
        * opts.simulation.duration_s
        / 3600.0;
    Ok(Assessment {
        condition: cond.name.clone(),
        gm_m: cond.gm_m,
        hs_m,
        tz_s,
        cells,
        simulated_hours: hours,
        wall_s: start.elapsed().as_secs_f64(),
        warnings,
    })
}
