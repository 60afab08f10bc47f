//! `paroll guidance` (NR 667 Sec 1 [4.3.1], [4.3.4]): the database-only answer (`--db`) on the
//! bundled sample database, the device states of a PaRoll2 database (tests/guidance_common), the
//! refusal of absurd situations, and `--once` against a running
//! `paroll daemon --demo`.
#![cfg(feature = "onboard")]

mod guidance_common;

use std::path::PathBuf;
use std::process::{Child, Command, Output, Stdio};

fn paroll() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_paroll"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

fn demo_db() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tools/demo/app3-demo.prdb")
}

/// `paroll [json] guidance --db <sample> <situation>`: App 3 condition (GM 2.75 m), Hs 7 m,
/// Tp 12.5 s, 20 kn, course 000°, waves from 135° (starboard quarter, β 45°), a cell of the
/// region to avoid; `set` replaces the value of an option of the situation.
fn db_run(json: bool, set: &[(&str, &str)]) -> Output {
    let mut c = paroll();
    if json {
        c.arg("--json");
    }
    c.arg("guidance").arg("--db").arg(demo_db());
    for (opt, value) in [
        ("--hs-m", "7"),
        ("--tp-s", "12.5"),
        ("--wave-from-deg", "135"),
        ("--course-deg", "0"),
        ("--speed-kn", "20"),
        ("--gm-m", "2.75"),
    ] {
        let v = set
            .iter()
            .find(|(o, _)| *o == opt)
            .map_or(value, |(_, v)| *v);
        c.args([opt, v]);
    }
    c.output().expect("run paroll")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[test]
fn db_mode_forbidden_cell_with_alternatives_and_plot() {
    let out = db_run(false, &[]);
    let stdout = text(&out.stdout);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(stdout.contains("FORBIDDEN"), "{stdout}");
    assert!(stdout.contains("App 3 condition"), "{stdout}");
    assert!(stdout.contains("from starboard"), "{stdout}");
    assert!(stdout.contains("Nearest safe alternatives:"), "{stdout}");
    assert!(stdout.contains("Margins:"), "{stdout}");
    assert!(
        stdout.contains("speed: 0 kn (in a forbidden cell)"),
        "{stdout}"
    );
    // The polar plot: forbidden cells and the ship's point on the starboard (right) half.
    let plot_start = stdout.find("Polar plot").expect("plot");
    let plot = &stdout[plot_start..];
    assert!(plot.matches('#').count() > 5, "{plot}");
    assert_eq!(plot.matches('@').count(), 2, "legend and the ship: {plot}");
    let ship_line = plot
        .lines()
        .skip(1)
        .find(|l| l.contains('@'))
        .expect("ship line");
    let centre = plot
        .lines()
        .find(|l| l.contains("port") && l.contains("stbd"))
        .map(|l| (l.find("port").unwrap_or(0) + l.find("stbd").unwrap_or(0)) / 2)
        .expect("beam line");
    assert!(ship_line.find('@').expect("@") > centre, "{plot}");
    // No escape codes in the plain text.
    assert!(!stdout.contains('\u{1b}'));

    // The JSON guidance: verdict and alternatives that are allowed.
    let out = db_run(true, &[]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let g: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(g["cell"]["verdict"], "forbidden");
    assert_eq!(g["relative"]["from_side"], "starboard");
    assert!((g["relative"]["beta_deg"].as_f64().expect("β") - 45.0).abs() < 1e-9);
    assert_eq!(g["plot"]["condition"], "App 3 condition");
    assert_eq!(g["margins"]["speed_kn"], 0.0);
    let alt = &g["alternatives"];
    let speed = alt["speed"]["speed_kn"]
        .as_f64()
        .expect("speed alternative");
    assert!((speed - 20.0).abs() >= 1.0, "{alt}");
    let port = alt["port"]["change_deg"]
        .as_f64()
        .expect("port alternative");
    let stbd = alt["starboard"]["change_deg"].as_f64().expect("starboard");
    assert!(port > 0.0 && stbd > 0.0, "{alt}");
    // Each alternative printed in the text.
    let course = |side: &str| alt[side]["course_true_deg"].as_f64().expect("course");
    assert!(
        stdout.contains(&format!("{:05.1}° T", course("port"))),
        "{stdout}"
    );
    assert!(
        stdout.contains(&format!("{:05.1}° T", course("starboard"))),
        "{stdout}"
    );
    assert!(stdout.contains(&format!("speed {speed:.1} kn")), "{stdout}");
}

#[test]
fn db_mode_allowed_at_beam_seas() {
    let out = db_run(true, &[("--course-deg", "45")]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let g: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(g["relative"]["beta_deg"], 90.0);
    assert_eq!(g["cell"]["verdict"], "allowed");
}

#[test]
fn db_mode_refuses_absurd_values() {
    for (opt, value) in [
        ("--hs-m", "-1"),
        ("--hs-m", "99"),
        ("--speed-kn", "500"),
        ("--gm-m", "0"),
        ("--course-deg", "400"),
        ("--wave-from-deg", "-10"),
        ("--tp-s", "0.5"),
    ] {
        let out = db_run(false, &[(opt, value)]);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{opt} {value}: {err}");
        assert!(err.contains(opt), "{opt} {value}: {err}");
        assert!(out.stdout.is_empty());
    }
    // A missing database is a clear failure.
    let out = paroll()
        .args(["guidance", "--db", "/nonexistent.prdb", "--hs-m", "5"])
        .args(["--tz-s", "9", "--wave-from-deg", "0", "--course-deg", "0"])
        .args(["--speed-kn", "10", "--gm-m", "2"])
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("nonexistent.prdb"));
    // A situation option without --db is a usage error.
    let out = paroll()
        .args(["guidance", "--once", "--hs-m", "5"])
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("--hs-m needs --db"));
}

/// Kills the daemon when the test ends, passed or not.
struct Daemon(Child);

impl Drop for Daemon {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free port")
}

#[test]
fn once_against_the_demo_daemon() {
    let port = free_port();
    let _daemon = Daemon(
        paroll()
            .args(["daemon", "--demo", "--port", &port.to_string()])
            .args(["--speed-up", "50", "--duration-s", "20"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("start the daemon"),
    );
    // The first status may precede the demo's sea state (retained, delivered just after the
    // daemon subscribes): ask again until the status has it.
    let t0 = std::time::Instant::now();
    let (out, stdout) = loop {
        let out = paroll()
            .args(["guidance", "--once", "--port", &port.to_string()])
            .args(["--timeout-s", "15"])
            .output()
            .expect("run guidance");
        let stdout = text(&out.stdout);
        if stdout.contains("sea state Hs ") || t0.elapsed().as_secs() > 15 {
            break (out, stdout);
        }
        std::thread::sleep(std::time::Duration::from_millis(300));
    };
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(stdout.contains("NR 667 App 3 sample ship"), "{stdout}");
    assert!(stdout.contains("Verdict:"), "{stdout}");
    assert!(
        ["ALLOWED", "FORBIDDEN", "NO VERDICT", "NO GUIDANCE"]
            .iter()
            .any(|w| stdout.contains(w)),
        "{stdout}"
    );
    assert!(stdout.contains("Alerts:"), "{stdout}");
    assert!(stdout.contains("Inputs:"), "{stdout}");
    assert!(stdout.contains("° T (HEHDT), age "), "{stdout}");
    assert!(stdout.contains(" kn (VDVHW), age "), "{stdout}");
    assert!(stdout.contains("sea state Hs "), "{stdout}");
    assert!(stdout.contains("received"), "{stdout}");
    assert!(!stdout.contains('\u{1b}'));

    // Nothing on a port without a broker: a clear error after the timeout.
    let out = paroll()
        .args(["guidance", "--once", "--port", &free_port().to_string()])
        .args(["--timeout-s", "1"])
        .output()
        .expect("run guidance");
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(err.contains("no status on topic paroll/status"), "{err}");
}

/// Sec 1 [1.2.1] PaRoll2: `--device-state` reads that state's plots, by default the worst of
/// all; `--gm-includes-tank-free-surface` adds the state's tank loss to the GM given.
#[test]
fn db_mode_reads_the_device_state_asked_for_or_the_worst_of_all() {
    let dir = tempfile::tempdir().expect("tempdir");
    let db = dir.path().join("devices.prdb");
    guidance_common::write_device_test_db(&db);
    // Head seas at rest, Hs 6 m, Tz 8 s, "Test condition" (GM 2.0 m).
    let run = |extra: &[&str], gm: &str| {
        let mut c = paroll();
        c.arg("guidance").arg("--db").arg(&db);
        c.args([
            "--hs-m",
            "6",
            "--tz-s",
            "8",
            "--wave-from-deg",
            "0",
            "--course-deg",
            "0",
            "--speed-kn",
            "0",
            "--gm-m",
            gm,
        ]);
        c.args(extra).output().expect("run paroll")
    };
    let out = run(&[], "2.0");
    let stdout = text(&out.stdout);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(stdout.contains("FORBIDDEN"), "{stdout}");
    assert!(
        stdout.contains(
            r#"anti-rolling devices: the worst of "tank 3.0 m", "tank 4.0 m", "tank empty" ("tank empty" here)"#
        ),
        "{stdout}"
    );
    let out = run(&["--device-state", "tank 3.0 m"], "2.0");
    let stdout = text(&out.stdout);
    assert!(stdout.contains("ALLOWED"), "{stdout}");
    assert!(
        stdout.contains(r#"anti-rolling devices: "tank 3.0 m""#),
        "{stdout}"
    );
    let out = run(&["--device-state", "tank 9 m"], "2.0");
    let stderr = text(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains(r#"the database has "tank 3.0 m", "tank 4.0 m", "tank empty""#),
        "{stderr}"
    );
    // A loading computer's 1.6 m with the tank at 3.0 m: 2.1 m on the axis, "Test condition".
    let out = run(
        &[
            "--device-state",
            "tank 3.0 m",
            "--gm-includes-tank-free-surface",
        ],
        "1.6",
    );
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains(
            r#""Test condition" GM 2.00 m (ship 1.60 m, 2.10 m without the tank's free surface)"#
        ),
        "{stdout}"
    );
}
