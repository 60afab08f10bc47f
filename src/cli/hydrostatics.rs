//! `paroll hydrostatics`: the hydrostatic table of a ship at a list of drafts (calm water).

use super::Output;
use clap::Args;
use paroll::hydrostatics::Hydrostatics;
use paroll::ranges;
use paroll::ship::Ship;
use std::path::PathBuf;

/// Arguments of `paroll hydrostatics`.
#[derive(Debug, Args)]
pub struct HydrostaticsArgs {
    /// Ship definition file (TOML).
    #[arg(long)]
    pub ship: PathBuf,
    /// Drafts amidships, m (comma-separated); default: 10 drafts up to the full-load draft.
    #[arg(long = "draft-m", alias = "draft", value_delimiter = ',')]
    pub draft: Vec<f64>,
    /// Trim angle, deg, positive bow down.
    #[arg(long, default_value_t = 0.0)]
    pub trim_deg: f64,
    /// Heel angle, deg, positive starboard down.
    #[arg(long, default_value_t = 0.0)]
    pub heel_deg: f64,
}

/// Runs the command.
pub fn run(args: &HydrostaticsArgs, out: &Output) -> anyhow::Result<()> {
    ranges::TRIM_DEG.check("--trim-deg", args.trim_deg)?;
    ranges::HEEL_DEG.check("--heel-deg", args.heel_deg)?;
    ranges::DRAFT_M.check_all("--draft-m", &args.draft)?;
    ranges::check_count("--draft-m", "drafts", args.draft.len() as u64, MAX_DRAFTS)?;
    let ship = Ship::load(&args.ship)?;
    let p = ship.particulars();
    let drafts: Vec<f64> = if args.draft.is_empty() {
        (1..=10)
            .map(|i| p.full_load_draft_m * i as f64 / 10.0)
            .collect()
    } else {
        args.draft.clone()
    };
    for &t in &drafts {
        if !(t > 0.0 && t < p.depth_m) {
            anyhow::bail!(
                "--draft-m {t}: must be below the depth {} m of {}",
                p.depth_m,
                super::show_path(&args.ship)
            );
        }
    }
    let rows: Vec<Hydrostatics> = drafts
        .iter()
        .map(|&t| {
            Hydrostatics::at(
                &ship.hull,
                p.lpp_m,
                ship.rho(),
                t,
                args.trim_deg.to_radians(),
                args.heel_deg.to_radians(),
            )
        })
        .collect();
    let upright = args.heel_deg == 0.0 && args.trim_deg == 0.0;
    let doc = serde_json::json!({
        "ship": ship.name(),
        "lpp_m": p.lpp_m,
        "water_density_kg_m3": ship.rho(),
        "trim_deg": args.trim_deg,
        "heel_deg": args.heel_deg,
        "frame": FRAME_NOTE,
        "rows": rows,
    });
    out.emit(&doc, || {
        println!(
            "{} — hydrostatics (Lpp {} m, ρ {} kg/m³, trim {}°, heel {}°)",
            super::escape(ship.name()),
            p.lpp_m,
            ship.rho(),
            args.trim_deg,
            args.heel_deg
        );
        if upright {
            println!(
                "{:>7} {:>10} {:>10} {:>8} {:>7} {:>9} {:>8} {:>7} {:>7} {:>8} {:>6} {:>6} {:>6} {:>6} {:>9}",
                "T m", "Vol m3", "Disp t", "LCB m", "KB m", "Awp m2", "LCF m", "BMt m", "KMt m", "BMl m", "Cb", "Cm", "Cp", "Cw", "Swet m2"
            );
            for h in &rows {
                println!(
                    "{:>7.3} {:>10.1} {:>10.1} {:>8.3} {:>7.3} {:>9.1} {:>8.3} {:>7.3} {:>7.3} {:>8.2} {:>6.4} {:>6.4} {:>6.4} {:>6.4} {:>9.1}",
                    h.draft_m, h.volume_m3, h.displacement_t, h.lcb_m, h.kb_m, h.waterplane_area_m2, h.lcf_m,
                    h.bmt_m, h.kmt_m, h.bml_m, h.cb, h.cm, h.cp, h.cw, h.wetted_area_m2
                );
            }
        } else {
            // Heeled or trimmed: the ship-frame centres are labelled so, B is also given in the
            // earth frame, and the form coefficients (upright only) are left out.
            println!("{FRAME_NOTE}");
            println!(
                "{:>7} {:>10} {:>10} {:>8} {:>8} {:>7} {:>8} {:>8} {:>9} {:>8} {:>7} {:>7} {:>8} {:>9}",
                "T m", "Vol m3", "Disp t", "LCB m", "TCB m", "KB m", "TCBe m", "VCBe m", "Awp m2", "LCF m", "BMt m", "KMt m", "BMl m", "Swet m2"
            );
            for h in &rows {
                println!(
                    "{:>7.3} {:>10.1} {:>10.1} {:>8.3} {:>8.3} {:>7.3} {:>8.3} {:>8.3} {:>9.1} {:>8.3} {:>7.3} {:>7.3} {:>8.2} {:>9.1}",
                    h.draft_m, h.volume_m3, h.displacement_t, h.lcb_m, h.tcb_m, h.kb_m, h.tcb_earth_m,
                    h.vcb_earth_m, h.waterplane_area_m2, h.lcf_m, h.bmt_m, h.kmt_m, h.bml_m, h.wetted_area_m2
                );
            }
        }
    })
}

/// Most drafts in one table.
const MAX_DRAFTS: u64 = 1000;

/// Which frame the centres are in (printed at heel or trim, and in the JSON).
const FRAME_NOTE: &str = "LCB, TCB, KB, LCF in the ship frame (heeled and trimmed with the ship; TCB to port, KB above the base line); TCBe, VCBe: B in the earth frame, horizontal to port and vertical above the keel amidships; Cb, Cm, Cp, Cw, Am, Bwl are defined upright only";
