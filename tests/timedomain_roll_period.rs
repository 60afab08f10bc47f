//! The booklet's natural roll period Tθ sets the model (`loading[].roll_period_s`,
//! `timedomain::model::roll_inertia`): without `kxx_m`, the dry kxx is the one whose undamped
//! linear roll with the strips' added inertia has the period Tθ. Checked against the time
//! domain — a free roll decay in calm water (small heel, the non-linear wetted-hull restoring,
//! A∞ plus the radiation memory instead of A44(ω)), an independent path to the period — on the
//! NR 667 App 3 ship with App 3's Tθ = 25.1 s; and the refusals and warnings of the other cases.

use paroll::damping::LinearQuadratic;
use paroll::hydrodynamics::strip::StripOptions;
use paroll::ship::Ship;
use paroll::timedomain::input::WaveInput;
use paroll::timedomain::model::{KxxSource, ModelOptions, MotionModel, RollDampingChoice};
use paroll::timedomain::restoring::SectionRestoring;
use paroll::timedomain::simulate::{SimulationOptions, Simulator};
use paroll::units::G;
use paroll::waves::{EncounterComponent, EncounterField};
use std::path::Path;

fn app3() -> Ship {
    Ship::load(Path::new("config/nr667-app3.toml")).unwrap()
}

fn options() -> ModelOptions {
    ModelOptions {
        strips: StripOptions {
            n_strips: 21,
            n_panels: 20,
            lid: true,
        },
        radiation_omegas: (0.1, 2.5, 40),
        roll_damping: RollDampingChoice::Given(LinearQuadratic {
            b1_nms: 0.0,
            b2_nms2: 0.0,
        }),
        ..ModelOptions::default()
    }
}

/// A calm sea (the run's Hs is 0): any field will do.
fn calm() -> EncounterField {
    let omega: f64 = 0.5;
    EncounterField {
        components: vec![EncounterComponent {
            amplitude_m: 1.0,
            omega,
            omega_e: omega,
            k: omega * omega / G,
            kx: -omega * omega / G,
            ky: 0.0,
            phase_rad: 0.0,
        }],
        beta_rad: std::f64::consts::PI,
        speed_ms: 0.0,
    }
}

/// App 3's condition gives Tθ = 25.1 s and no kxx: the model's kxx is calibrated to it, and the
/// free roll decay of the time-domain model from 1° in calm water (wave damping only) has the
/// period 25.1 s within 0.5 % (mean of the up-crossing intervals over 8 cycles).
#[test]
fn the_app3_model_rolls_at_the_booklet_period() {
    let ship = app3();
    let conds = ship.conditions().unwrap();
    let cond = conds.iter().find(|c| c.name == "App 3 condition").unwrap();
    assert_eq!(cond.roll_period_s, Some(25.1));
    assert!(!cond.kxx_given);
    let model = MotionModel::build(&ship, cond, 0.0, &options()).unwrap();
    let ri = &model.roll_inertia;
    assert_eq!(ri.source, KxxSource::RollPeriod);
    assert!((ri.model_roll_period_s / 25.1 - 1.0).abs() < 1e-3, "{ri:?}");
    assert!(
        (2.0 * std::f64::consts::PI / model.natural_roll_rad_s / 25.1 - 1.0).abs() < 1e-3,
        "the model's natural frequency is that of the calibrated kxx"
    );
    // Plausible for a container ship (Sec 1 [2.1.2]'s 0.4125·B is 16.5 m here).
    assert!(
        (0.3..0.5).contains(&(ri.kxx_m / 40.0)),
        "kxx {:.2} m",
        ri.kxx_m
    );
    let rest = SectionRestoring::new(&ship.hull, 40, ship.rho()).unwrap();
    let sim = Simulator::new(&model, &rest, &ship.hull, &cond.pose).unwrap();
    let opts = SimulationOptions {
        duration_s: 9.0 * 25.1,
        ramp_s: 0.0,
        initial_heel_rad: 1f64.to_radians(),
        ..SimulationOptions::default()
    };
    let mut input = WaveInput::new(&calm(), &model, &rest, &cond.pose, opts.dt_s).unwrap();
    let rec = sim.run(&mut input, 0.0, &opts).unwrap();
    let x = &rec.roll_rad;
    let ups: Vec<f64> = (1..x.len())
        .filter(|&i| x[i - 1] < 0.0 && x[i] >= 0.0)
        .map(|i| (i as f64 - 1.0 + x[i - 1] / (x[i - 1] - x[i])) * rec.dt_s)
        .collect();
    assert!(ups.len() >= 8, "{} up-crossings", ups.len());
    let period = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64;
    assert!(
        (period / 25.1 - 1.0).abs() < 0.005,
        "free-decay period {period:.3} s vs Tθ 25.1 s (kxx {:.3} m)",
        ri.kxx_m
    );
}

/// A Tθ shorter than the added inertia alone allows is refused, naming the condition; kxx and
/// Tθ both given: kxx wins and a difference beyond 2 % is warned about, a closer one is not.
#[test]
fn unreachable_periods_are_refused_and_mismatches_warned() {
    let mut ship = app3();
    let i = ship
        .file
        .loading
        .iter()
        .position(|c| c.name == "App 3 condition")
        .unwrap();
    ship.file.loading[i].roll_period_s = Some(2.0);
    let cond = ship.conditions().unwrap()[i].clone();
    let err = MotionModel::build(&ship, &cond, 0.0, &options())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("App 3 condition") && err.contains("roll_period_s") && err.contains("kxx"),
        "{err}"
    );

    ship.file.loading[i].roll_period_s = Some(25.1);
    ship.file.loading[i].kxx_m = Some(14.0);
    let cond = ship.conditions().unwrap()[i].clone();
    let model = MotionModel::build(&ship, &cond, 0.0, &options()).unwrap();
    let ri = &model.roll_inertia;
    assert_eq!((ri.source, ri.kxx_m), (KxxSource::Given, 14.0));
    let w = ri.warning.as_deref().unwrap_or("");
    assert!(
        w.contains("App 3 condition") && model.warnings.iter().any(|m| m == w),
        "{ri:?}"
    );
    // The period of that kxx given back as Tθ: no warning.
    ship.file.loading[i].roll_period_s = Some(ri.model_roll_period_s * 1.01);
    let cond = ship.conditions().unwrap()[i].clone();
    let model = MotionModel::build(&ship, &cond, 0.0, &options()).unwrap();
    assert!(
        model.roll_inertia.warning.is_none(),
        "{:?}",
        model.roll_inertia
    );
}
