//! `paroll loading` and `paroll check` on the App 3 ship with its example U-tube tank
//! (config/nr667-app3-tank.toml): the notation PaRoll2 names the device it is based on
//! (Sec 1 [1.2.1]), and every booklet condition says which GM loss each device has and whether
//! it is in KG (Sec 1 [3.2.6]), in the JSON and in the text.

use std::process::Command;

const SHIP: &str = "config/nr667-app3-tank.toml";

fn paroll(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_paroll"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "paroll {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The tank's loss is ρ·A_r·w²/(2Δ) = 1025·80·32²/2/85 142 200 kg = 0.4931 m, not in KG: the
/// App 3 condition keeps GMC = 2.75 m.
#[test]
fn loading_reports_the_tank_gm_loss_not_in_kg() {
    let v: serde_json::Value =
        serde_json::from_str(&paroll(&["loading", "--ship", SHIP, "--json"])).unwrap();
    let c = v["booklet_conditions"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "App 3 condition")
        .unwrap();
    assert!((c["gm_m"].as_f64().unwrap() - 2.75).abs() < 1e-9);
    let d = &c["device_gm_losses"][0];
    assert_eq!(d["in_kg"], false);
    let closed = 1025.0 * 80.0 * 32.0 * 32.0 / 2.0 / (c["displacement_t"].as_f64().unwrap() * 1e3);
    assert!((d["gm_loss_m"].as_f64().unwrap() / closed - 1.0).abs() < 1e-9);
    assert!((closed - 0.4931).abs() < 1e-4, "{closed}");
    let text = paroll(&["loading", "--ship", SHIP]);
    assert!(
        text.contains("device 0 GM loss 0.4931 m") && text.contains("not in KG"),
        "{text}"
    );
}

#[test]
fn check_names_the_devices_of_the_notation() {
    let v: serde_json::Value =
        serde_json::from_str(&paroll(&["check", "--ship", SHIP, "--json"])).unwrap();
    assert_eq!(v["notation"], "PaRoll2");
    let d = v["notation_devices"][0].as_str().unwrap();
    assert!(d.contains("U-tube tank, simulated"), "{d}");
    let text = paroll(&["check", "--ship", SHIP]);
    assert!(
        text.contains("PaRoll2 device: anti_rolling[0] Tank"),
        "{text}"
    );
}

/// `paroll tank-guidance` (Sec 1 [3.2.6]): the App 3 condition (Tθ 25.1 s) at Te = 12.5 s,
/// where parametric roll is at 2·Te = 25 s, the tank's own period (24.8–25.4 s over its
/// levels): the advised level cuts the steady roll to a small fraction, and no level of the
/// tank's range does better than the advised one (checked against the frequency-domain
/// response of the coupled ship–tank system at every level, independently of the command).
#[test]
fn tank_guidance_advises_the_level_with_the_least_roll_and_draws_it() {
    use paroll::devices::guidance::RollOscillator;
    use paroll::devices::{DeviceModels, TankModel};
    let dir = tempfile::tempdir().unwrap();
    let v: serde_json::Value = serde_json::from_str(&paroll(&[
        "tank-guidance",
        "--ship",
        SHIP,
        "--condition",
        "App 3 condition",
        "--te-s",
        "12.5",
        "--levels",
        "40",
        "--out",
        &dir.path().display().to_string(),
        "--json",
    ]))
    .unwrap();
    let row = &v["rows"][0];
    assert_eq!(row["condition"], "App 3 condition");
    let par = &row["parametric"];
    assert!((par["roll_period_s"].as_f64().unwrap() - 25.0).abs() < 1e-12);
    let level = par["level_m"].as_f64().unwrap();
    let ratio = par["amplitude_ratio"].as_f64().unwrap();
    assert!(ratio < 0.1, "{par}");
    for f in ["tank_guidance.svg", "tank_guidance.png"] {
        assert!(dir.path().join(f).exists(), "{f}");
    }
    // Independently: the response at every level of a finer sweep is not below the advice
    // by more than the 40-level sampling allows.
    let ship =
        paroll::ship::Ship::load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(SHIP))
            .unwrap();
    let cond = ship
        .conditions()
        .unwrap()
        .into_iter()
        .find(|c| c.name == "App 3 condition")
        .unwrap();
    let model = paroll::timedomain::model::MotionModel::build(
        &ship,
        &cond,
        0.0,
        &paroll::timedomain::model::ModelOptions::default(),
    )
    .unwrap();
    let tank: TankModel = DeviceModels::ship_tank(&ship).unwrap();
    let omega = 2.0 * std::f64::consts::PI / 25.0;
    let osc = RollOscillator::of_model(&model, omega);
    let bare = osc.amplitude(None, omega);
    let at = |l: f64| {
        osc.amplitude(
            Some(&tank.at_level(l).coefficients(cond.kg_corrected_m)),
            omega,
        ) / bare
    };
    assert!((at(level) - ratio).abs() < 1e-9 * ratio.max(1.0));
    let (lo, hi) = tank.level_range_m();
    let best = (1..400)
        .map(|i| at(lo + (hi - lo) * i as f64 / 400.0))
        .fold(f64::INFINITY, f64::min);
    eprintln!("advised {level:.3} m: ratio {ratio:.4}; best of 400 levels {best:.4}");
    assert!(
        ratio <= best * 1.5 + 0.01,
        "advice {ratio} against the best {best}"
    );
}
