//! Roll assessment of one loading condition at one wave period over Hs levels, headings and
//! speeds (NR 667 Sec 1 [3.2]–[3.3]), reduced to the criterion of Sec 1 [4.1] and the polar
//! plots of Sec 1 [4.2]: for every (speed, heading) cell and Hs, `realizations` one-hour
//! simulations of the same spectrum with different random phases (Sec 1 [3.3.1]–[3.3.2]), the
//! maximum |roll| of each, and θsh = their median, the one-hour maximum with exceedance
//! probability 0.5 (Sec 1 [3.3.3]).
//!
//! With several Hs levels the reductions of Sec 1 [3.2.7] are applied per cell
//! ([`crate::statistics::infer_hs_levels`]): the levels are simulated in the order that settles
//! the most others (the middle one of those left), and a level that the rule settles — below 5°
//! because a larger Hs was, or over the limit because a smaller one was — is not simulated.
//!
//! Work is spread over all cores by rayon (cells, and the realizations within a cell); every
//! realization is a pure function of (Tz, seed, index) (`waves::seed`), the same for all Hs,
//! headings and speeds, so the result does not depend on the number of threads.

use crate::plots::polar::PolarCell;
use crate::ship::{Condition, Ship};
use crate::statistics::{self, HsStatus, MaximumEstimate};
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

/// The result of one Hs level of one (speed, heading) cell.
#[derive(Debug, Clone, serde::Serialize)]
pub struct LevelResult {
    /// Significant wave height, m.
    pub hs_m: f64,
    /// What Sec 1 [3.2.7] made of this level: simulated (`known`) or settled from another.
    pub status: HsStatus,
    /// θsh: median of the maxima, deg (Sec 1 [3.3.3]); `None` when settled without simulation.
    pub theta_sh_deg: Option<f64>,
    /// Whether the criterion θsh < θPR/γPR fails (Sec 1 [4.1.1]).
    pub forbidden: bool,
    /// The maximum |roll| of each realization, deg, sorted (capsized runs: at least the capsize
    /// heel); empty when not simulated.
    pub maxima_deg: Vec<f64>,
    /// The median with its distribution-free interval and the Gumbel estimate (rad), when
    /// there are at least two realizations.
    pub estimate: Option<MaximumEstimate>,
    /// Runs stopped at the capsize heel.
    pub capsized: usize,
}

/// One (speed, heading) cell over the Hs levels.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CellResult {
    /// Speed, kn.
    pub speed_kn: f64,
    /// Heading β, deg.
    pub heading_deg: f64,
    /// One per Hs level, in the order of [`Assessment::hs_m`].
    pub levels: Vec<LevelResult>,
}

/// The assessment of one condition at one wave period over Hs levels.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Assessment {
    /// Condition name.
    pub condition: String,
    /// Corrected GM, m.
    pub gm_m: f64,
    /// Hs levels, m, increasing.
    pub hs_m: Vec<f64>,
    /// Mean zero up-crossing period, s.
    pub tz_s: f64,
    /// The criterion limit θPR/γPR, deg.
    pub limit_deg: f64,
    /// The cells, speed-major.
    pub cells: Vec<CellResult>,
    /// Simulated hours.
    pub simulated_hours: f64,
    /// Hours Sec 1 [3.2.7] saved (levels settled without simulation).
    pub saved_hours: f64,
    /// Wall time, s.
    pub wall_s: f64,
    /// Model warnings.
    pub warnings: Vec<String>,
}

impl Assessment {
    /// The polar-plot cells of Hs level `level` (index into [`Assessment::hs_m`]).
    pub fn polar_cells(&self, level: usize) -> Vec<PolarCell> {
        self.cells
            .iter()
            .filter_map(|c| c.levels.get(level).map(|l| (c, l)))
            .map(|(c, l)| PolarCell {
                speed_kn: c.speed_kn,
                heading_deg: c.heading_deg,
                roll_deg: l.theta_sh_deg,
                forbidden: l.forbidden,
            })
            .collect()
    }

    /// Number of forbidden cells at Hs level `level`.
    pub fn forbidden_cells(&self, level: usize) -> usize {
        self.cells
            .iter()
            .filter(|c| c.levels.get(level).is_some_and(|l| l.forbidden))
            .count()
    }
}

/// What the simulations of one level gave: sorted maxima (rad), capsized runs, the estimate.
type LevelRuns = (Vec<f64>, usize, Option<MaximumEstimate>);

/// Runs the assessment of `cond` of `ship` in the NR 667 seas (PM, cos^8) of Tz `tz_s` and the
/// Hs levels `hs_m` (m, strictly increasing), against the criterion limit `limit_deg`
/// (θPR/γPR, deg).
pub fn assess(
    ship: &Ship,
    cond: &Condition,
    hs_m: &[f64],
    tz_s: f64,
    limit_deg: f64,
    opts: &AssessmentOptions,
) -> Result<Assessment, TimeDomainError> {
    let start = std::time::Instant::now();
    if opts.headings_deg.is_empty() || opts.speeds_kn.is_empty() || opts.realizations == 0 {
        return Err(TimeDomainError::Input(
            "assessment: need ≥ 1 heading, ≥ 1 speed and ≥ 1 realization".into(),
        ));
    }
    if hs_m.is_empty() || hs_m.iter().any(|h| !(h.is_finite() && *h > 0.0)) {
        return Err(TimeDomainError::Input(
            "assessment: Hs levels must be > 0 m".into(),
        ));
    }
    let limit = limit_deg.to_radians();
    // Checks the levels (increasing) and the limit once, before any simulation.
    statistics::infer_hs_levels(hs_m, &vec![None; hs_m.len()], limit)?;
    let spec = WaveSpec::nr667(tz_s)?;
    let reals: Vec<Realization> = (0..opts.realizations)
        .map(|i| Realization::generate(&spec, opts.seed, i))
        .collect::<Result<_, _>>()?;
    let restoring = SectionRestoring::new(&ship.hull, opts.stations, ship.rho())?;
    let mut warnings = Vec::new();
    // The 2-D solutions and kernels are speed-independent: one build, one model per speed.
    let base = MotionModel::build(ship, cond, kn_to_ms(opts.speeds_kn[0]), &opts.model)?;
    let models = opts
        .speeds_kn
        .iter()
        .map(|&v| base.at_speed(ship, cond, kn_to_ms(v), &opts.model))
        .collect::<Result<Vec<_>, _>>()?;
    for m in &models {
        warnings.extend(m.warnings.iter().cloned());
    }
    let sims = models
        .iter()
        .map(|m| Simulator::new(m, &restoring, &ship.hull, &cond.pose))
        .collect::<Result<Vec<_>, _>>()?;
    let jobs: Vec<(usize, usize)> = (0..opts.speeds_kn.len())
        .flat_map(|v| (0..opts.headings_deg.len()).map(move |h| (v, h)))
        .collect();
    let cells = jobs
        .par_iter()
        .map(|&(v, h)| {
            let speed = kn_to_ms(opts.speeds_kn[v]);
            let beta = opts.headings_deg[h].to_radians();
            let (model, sim) = (&models[v], &sims[v]);
            let mut known: Vec<Option<f64>> = vec![None; hs_m.len()];
            let mut runs: Vec<Option<LevelRuns>> = vec![None; hs_m.len()];
            let mut statuses = statistics::infer_hs_levels(hs_m, &known, limit)?;
            // Next: the middle of the levels the rule has not settled (as
            // `statistics::suggest_next_hs`, also counting "< 5°" as unsettled when the limit is
            // 5° or less).
            let next = |st: &[HsStatus], known: &[Option<f64>]| {
                let left: Vec<usize> = (0..st.len())
                    .filter(|&i| known[i].is_none() && st[i].meets_criterion(limit).is_none())
                    .collect();
                left.get(left.len() / 2).copied()
            };
            while let Some(i) = next(&statuses, &known) {
                let maxima: Vec<(f64, bool)> = reals
                    .par_iter()
                    .map(|real| {
                        let field = EncounterField::new(real, beta, speed)?;
                        let mut input = WaveInput::new(
                            &field,
                            model,
                            &restoring,
                            &cond.pose,
                            opts.simulation.dt_s,
                        )?;
                        let rec = sim.run(&mut input, hs_m[i], &opts.simulation)?;
                        let m = statistics::record_abs_maximum(&rec.roll_rad, rec.dt_s)?.abs_max;
                        // A capsized run stopped at the capsize heel: its maximum is at least
                        // that.
                        let capsized = rec.capsized_at_s.is_some();
                        let m = if capsized {
                            m.max(opts.simulation.capsize_heel_rad)
                        } else {
                            m
                        };
                        Ok((m, capsized))
                    })
                    .collect::<Result<_, TimeDomainError>>()?;
                let mut m: Vec<f64> = maxima.iter().map(|x| x.0).collect();
                m.sort_by(|a, b| a.total_cmp(b));
                let estimate = if m.len() >= 2 {
                    Some(statistics::median_maximum(
                        &m,
                        statistics::DEFAULT_CONFIDENCE,
                    )?)
                } else {
                    None
                };
                known[i] = Some(estimate.as_ref().map_or(m[0], |e| e.median_rad));
                runs[i] = Some((m, maxima.iter().filter(|x| x.1).count(), estimate));
                statuses = statistics::infer_hs_levels(hs_m, &known, limit)?;
            }
            let levels: Vec<LevelResult> = (0..hs_m.len())
                .map(|i| {
                    let status = statuses[i];
                    let forbidden = !status.meets_criterion(limit).unwrap_or(false);
                    let (maxima, capsized, estimate) = runs[i].take().unwrap_or_default();
                    LevelResult {
                        hs_m: hs_m[i],
                        status,
                        theta_sh_deg: known[i].map(f64::to_degrees),
                        forbidden,
                        maxima_deg: maxima.iter().map(|x| x.to_degrees()).collect(),
                        estimate,
                        capsized,
                    }
                })
                .collect();
            Ok(CellResult {
                speed_kn: opts.speeds_kn[v],
                heading_deg: opts.headings_deg[h],
                levels,
            })
        })
        .collect::<Result<Vec<_>, TimeDomainError>>()?;
    warnings.sort();
    warnings.dedup();
    let hour = |n: usize| n as f64 * opts.realizations as f64 * opts.simulation.duration_s / 3600.0;
    let simulated = cells
        .iter()
        .flat_map(|c| &c.levels)
        .filter(|l| l.theta_sh_deg.is_some())
        .count();
    let total = cells.len() * hs_m.len();
    Ok(Assessment {
        condition: cond.name.clone(),
        gm_m: cond.gm_m,
        hs_m: hs_m.to_vec(),
        tz_s,
        limit_deg,
        cells,
        simulated_hours: hour(simulated),
        saved_hours: hour(total - simulated),
        wall_s: start.elapsed().as_secs_f64(),
        warnings,
    })
}
