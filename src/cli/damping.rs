//! `paroll damping --ship FILE`: the roll damping the ship file's `[roll_damping]` implies for
//! each loading condition (NR 667 Sec 1 [3.2.5]): linear + quadratic viscous coefficients, how
//! the wave damping is treated, and Ikeda's components when the method is `ikeda`.
//!
//! By default everything is evaluated at the natural roll frequency ω_φ with the added inertia
//! A₄₄(ω_φ) of strip theory, through the same [`rao::ship_roll_damping`] that `paroll rao
//! --roll-damping ship` and the time-domain model (`paroll simulate`, `polar`) use, so the
//! equivalent damping printed here is the one they apply.

use super::Output;
use anyhow::Context;
use clap::Args;
use paroll::damping::coefficients::{self, EvaluationPoint, ViscousRollDamping};
use paroll::hydrodynamics::rao::{self, MassProperties, Waterplane};
use paroll::hydrodynamics::strip::{StripModel, StripOptions};
use paroll::ranges;
use paroll::ship::{Condition, Ship};
use std::path::PathBuf;

/// Arguments of `paroll damping`.
#[derive(Debug, Args)]
pub struct DampingArgs {
    /// Ship definition file (TOML).
    #[arg(long)]
    pub ship: PathBuf,
    /// Only this loading condition (name as in the ship file).
    #[arg(long)]
    pub condition: Option<String>,
    /// Ship speeds, kn (comma-separated).
    #[arg(long, value_delimiter = ',', default_value = "0")]
    pub speed_kn: Vec<f64>,
    /// Roll amplitude, deg (Ikeda's amplitude-dependent parts, equivalent linearisation).
    #[arg(long, default_value_t = 10.0)]
    pub amplitude_deg: f64,
    /// Roll frequency, rad/s (default: the natural roll frequency of each condition with the
    /// added inertia of strip theory, as `rao` and `simulate` use).
    #[arg(long = "omega-rad-s", alias = "omega")]
    pub omega: Option<f64>,
}

/// One row: the damping of a condition at a speed.
struct Row {
    condition: String,
    gm_m: f64,
    speed_kn: f64,
    damping: ViscousRollDamping,
    /// Where ω came from.
    omega_source: &'static str,
    /// The viscous B1, B2 the solvers add to the computed wave damping (the wave part removed
    /// when the ship's coefficients include it) and their equivalent linear value at ω, or None
    /// with a given --omega-rad-s.
    solver: Option<(f64, f64, f64)>,
}

/// The damping of `c` at `speed_kn`: at `omega` if given, else at the natural roll frequency
/// with added inertia through [`rao::ship_roll_damping`] (the solvers' own evaluation).
fn evaluate(
    ship: &Ship,
    c: &Condition,
    speed_kn: f64,
    amplitude_rad: f64,
    omega: Option<f64>,
    natural: Option<&(StripModel, rao::NaturalFrequencies)>,
) -> anyhow::Result<Row> {
    let (damping, omega_source, solver) = match natural {
        None => {
            let at = EvaluationPoint {
                speed_kn,
                amplitude_rad,
                omega_rad_s: omega,
            };
            let source = if omega.is_some() {
                "--omega-rad-s"
            } else {
                "the estimate √(g·GM)/kxx without added inertia"
            };
            (coefficients::from_ship(ship, c, &at)?, source, None)
        }
        Some((strips, nat)) => {
            let sd = rao::ship_roll_damping(ship, c, strips, nat, speed_kn, amplitude_rad)?;
            let (b1, b2) = match sd.model {
                rao::RollDamping::Viscous {
                    b1_nms, b2_nms2, ..
                } => (b1_nms, b2_nms2),
                rao::RollDamping::Ratio { .. } => (f64::NAN, f64::NAN),
            };
            let w = sd.ship.omega_rad_s;
            let beq = sd.model.at(w, w, 0.0);
            (
                sd.ship,
                "natural roll frequency with added inertia A44 (strip theory), as rao and simulate use",
                Some((b1, b2, beq)),
            )
        }
    };
    Ok(Row {
        condition: c.name.clone(),
        gm_m: c.gm_m,
        speed_kn,
        damping,
        omega_source,
        solver,
    })
}

/// Runs the command.
pub fn run(args: &DampingArgs, out: &Output) -> anyhow::Result<()> {
    ranges::ROLL_AMPLITUDE_DEG.check("--amplitude-deg", args.amplitude_deg)?;
    ranges::OMEGA_RAD_S.check_opt("--omega-rad-s", args.omega)?;
    ranges::SPEED_KN.check_all("--speed-kn", &args.speed_kn)?;
    ranges::check_count(
        "--speed-kn",
        "speeds",
        args.speed_kn.len() as u64,
        MAX_SPEEDS,
    )?;
    let ship = Ship::load(&args.ship)?;
    let conds = ship.conditions()?;
    let conds: Vec<_> = match &args.condition {
        Some(n) => {
            let c: Vec<_> = conds.into_iter().filter(|c| &c.name == n).collect();
            if c.is_empty() {
                anyhow::bail!(
                    "--condition '{}': no loading condition of that name in {}",
                    super::escape(n),
                    super::show_path(&args.ship)
                );
            }
            c
        }
        None => conds,
    };
    let amplitude_rad = args.amplitude_deg.to_radians();
    let mut rows = Vec::new();
    for c in &conds {
        // The strips (added inertia) once per condition, unless ω is given.
        let natural = match args.omega {
            Some(_) => None,
            None => {
                let strips = StripModel::for_condition(&ship, c, StripOptions::default())
                    .with_context(|| format!("strip model of '{}'", super::escape(&c.name)))?;
                let nat = rao::natural_frequencies(
                    &strips,
                    &MassProperties::of_condition(c),
                    &Waterplane::of_strips(&strips),
                )?;
                Some((strips, nat))
            }
        };
        for &v in &args.speed_kn {
            rows.push(evaluate(
                &ship,
                c,
                v,
                amplitude_rad,
                args.omega,
                natural.as_ref(),
            )?);
        }
    }
    let doc = serde_json::json!({
        "ship": ship.name(),
        "amplitude_deg": args.amplitude_deg,
        "rows": rows.iter().map(|r| {
            let d = &r.damping;
            serde_json::json!({
                "condition": r.condition,
                "gm_m": r.gm_m,
                "speed_kn": r.speed_kn,
                "omega_rad_s": d.omega_rad_s,
                "omega_source": r.omega_source,
                "damping": d,
                "equivalent_linear_nms": d.coefficients.equivalent_linear(d.omega_rad_s, d.amplitude_rad),
                "solver_viscous": r.solver.map(|(b1, b2, beq)| serde_json::json!({
                    "b1_nms": b1,
                    "b2_nms2": b2,
                    "equivalent_linear_nms": beq,
                })),
            })
        }).collect::<Vec<_>>(),
    });
    out.emit(&doc, || {
        println!(
            "{} — roll damping (amplitude {}°)",
            super::escape(ship.name()),
            args.amplitude_deg
        );
        for r in &rows {
            let d = &r.damping;
            println!(
                "\n{} (GM {:.3} m), {} kn: method {:?}, ω {:.4} rad/s ({})",
                super::escape(&r.condition),
                r.gm_m,
                r.speed_kn,
                d.method,
                d.omega_rad_s,
                r.omega_source
            );
            println!(
                "  B1 = {:.4e} N·m·s/rad, B2 = {:.4e} N·m·s²/rad², B_eq = {:.4e} N·m·s/rad; wave damping {}",
                d.coefficients.b1_nms,
                d.coefficients.b2_nms2,
                d.coefficients.equivalent_linear(d.omega_rad_s, d.amplitude_rad),
                match d.wave_damping {
                    coefficients::WaveDampingTreatment::Excluded => "excluded (the solver adds the computed B44(ω))",
                    coefficients::WaveDampingTreatment::Included => "included (the computed B44 at ω is subtracted from B1)",
                }
            );
            if let Some((b1, b2, beq)) = r.solver {
                println!(
                    "  applied by rao and simulate (wave part removed): B1 = {b1:.4e} N·m·s/rad, B2 = {b2:.4e} N·m·s²/rad², B_eq at ω {beq:.4e} N·m·s/rad"
                );
            }
            if let Some(ik) = &d.ikeda {
                println!(
                    "  Ikeda (simplified, ω̂ = {:.4}; B/d {:.3}, Cb {:.4}, Cm {:.4}, OG/d {:.3}):",
                    ik.omega_hat,
                    ik.input.breadth_m / ik.input.draft_m,
                    ik.input.cb,
                    ik.input.cm,
                    ik.input.og_m / ik.input.draft_m
                );
                println!("    {:<12} {:>12} {:>14}", "component", "B̂44", "B44 N·m·s/rad");
                let (h, n) = (&ik.hat, &ik.dimensional_nms);
                for (label, a, b) in [
                    ("friction", h.friction, n.friction),
                    ("wave", h.wave, n.wave),
                    ("eddy", h.eddy, n.eddy),
                    ("lift", h.lift, n.lift),
                    ("bilge keel", h.bilge_keel, n.bilge_keel),
                    ("total", ik.total_hat, ik.total_nms),
                ] {
                    println!("    {label:<12} {a:>12.6} {b:>14.4e}");
                }
                println!(
                    "    viscous (total − wave) {:.4e} N·m·s/rad = B1 + (8/3π)·ω·φa·B2",
                    ik.viscous_nms()
                );
            }
            for w in &d.warnings {
                println!("  warning: {w}");
            }
        }
    })
}

/// Most speeds in one `--speed-kn` list.
const MAX_SPEEDS: u64 = 100;
