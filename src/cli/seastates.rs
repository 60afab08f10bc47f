//! `paroll seastates`: the NR 667 Sec 1 [3.2.1] sea-state grid (every Hs on the lattice, on or
//! under the Tab 2 contour, for each Tz).

use super::Output;
use anyhow::Context;
use clap::Args;
use paroll::waves::{SeaState, SeaStateGrid};

/// Arguments of `paroll seastates`.
#[derive(Debug, Args)]
pub struct SeastatesArgs {
    /// Lowest significant wave height, m.
    #[arg(long, default_value_t = 1.0)]
    pub hs_min_m: f64,
    /// Significant wave height step, m.
    #[arg(long, default_value_t = 1.0)]
    pub hs_step_m: f64,
    /// Also include each contour point (Tz, Hs max) when it is not on the Hs lattice.
    #[arg(long)]
    pub include_contour: bool,
    /// Only these Tz of the contour, s (comma-separated); default all 14.
    #[arg(long, value_delimiter = ',')]
    pub tz_s: Vec<f64>,
}

/// Runs the command.
pub fn run(args: &SeastatesArgs, out: &Output) -> anyhow::Result<()> {
    paroll::ranges::HS_M.check("--hs-min-m", args.hs_min_m)?;
    paroll::ranges::HS_STEP_M.check("--hs-step-m", args.hs_step_m)?;
    paroll::ranges::TZ_S.check_all("--tz-s", &args.tz_s)?;
    let mut grid = SeaStateGrid::new(args.hs_min_m, args.hs_step_m, args.include_contour)
        .context("--hs-min-m, --hs-step-m")?;
    if !args.tz_s.is_empty() {
        grid = grid.with_tz_subset(&args.tz_s).context("--tz-s")?;
    }
    let states: Vec<SeaState> = grid.sea_states();
    let contour: Vec<serde_json::Value> = grid
        .contour
        .iter()
        .map(|&(tz, hs)| serde_json::json!({"tz_s": tz, "hs_max_m": hs}))
        .collect();
    let doc = serde_json::json!({
        "contour_source": "NR 667 Sec 1 [3.2.1] Tab 2 (IACS Rec. 34 North Atlantic 25-year contour)",
        "spectrum": "pierson_moskowitz",
        "hs_min_m": grid.hs_min_m,
        "hs_step_m": grid.hs_step_m,
        "include_contour": grid.include_contour,
        "count": states.len(),
        "contour": contour,
        "sea_states": states,
    });
    out.emit(&doc, || {
        println!(
            "NR 667 sea states (Tab 2 contour, Pierson-Moskowitz, Hs from {} m by {} m{}): {}",
            grid.hs_min_m,
            grid.hs_step_m,
            if grid.include_contour {
                ", contour points included"
            } else {
                ""
            },
            states.len()
        );
        println!(
            "{:>6} {:>7} {:>10} {:>4}  Hs m",
            "Tz s", "Tp s", "Hs max m", "n"
        );
        for &(tz, hs_max) in &grid.contour {
            let hs: Vec<String> = states
                .iter()
                .filter(|s| s.tz_s == tz)
                .map(|s| format!("{}", s.hs_m))
                .collect();
            println!(
                "{:>6.1} {:>7.2} {:>10.1} {:>4}  {}",
                tz,
                paroll::waves::PM_TP_OVER_TZ * tz,
                hs_max,
                hs.len(),
                hs.join(" ")
            );
        }
    })
}
