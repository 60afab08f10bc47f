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
