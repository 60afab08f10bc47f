//! RAOs from imported BEM (Capytaine) results: paroll's own S-175 strip-theory coefficients
//! and excitation written in Capytaine's CSV layout and conventions give back the strip-theory
//! RAOs through the same solver; refusals (speed, heading, frequency range) and malformed files
//! are errors naming the file.
use crate::common;

use paroll::hydrodynamics::Dof;
use paroll::hydrodynamics::bem_import::{BemImport, read_capytaine_csv};
use paroll::hydrodynamics::rao::{self, MassProperties, RaoRequest, RollDamping, Waterplane};
use paroll::hydrodynamics::strip::{StripModel, StripOptions};
use paroll::ship::Ship;
use std::path::{Path, PathBuf};

const HRP: [Dof; 3] = [Dof::Heave, Dof::Roll, Dof::Pitch];

struct Case {
    model: StripModel,
    mp: MassProperties,
    wp: Waterplane,
    bem: BemImport,
    omegas: Vec<f64>,
    _dir: tempfile::TempDir,
    rad: PathBuf,
}

/// S-175 design condition, 15 strips × 16 panels; coefficients (0 kn) and excitation at 90° and
/// 180° on `omegas`, written like Capytaine (e^{−iωt}: conjugated; phase at an origin 2.55 m
/// forward of G; wave direction in rad) and read back.
fn case(omegas: &[f64]) -> Case {
    let ship = Ship::load(Path::new("config/s175.toml")).unwrap();
    let cond = &ship.conditions().unwrap()[0];
    let cog = cond.cog_m();
    let opts = StripOptions {
        n_strips: 15,
        n_panels: 16,
        lid: true,
    };
    let model = StripModel::for_condition(&ship, cond, opts).unwrap();
    let mp = MassProperties::of_condition(cond);
    let wp = Waterplane::of_strips(&model);
    let rc = model.radiation_coefficients(omegas, 0.0, &HRP).unwrap();
    let origin = [87.5, 0.0, cond.draft_mid_m];
    let dir = tempfile::tempdir().unwrap();
    let (rad, exc, _) =
        common::write_capytaine_layout(&model, &rc, &[90.0, 180.0], cog, origin, dir.path());
    let bem = read_capytaine_csv(&rad, Some(&exc), cog, origin).unwrap();
    Case {
        model,
        mp,
        wp,
        bem,
        omegas: omegas.to_vec(),
        _dir: dir,
        rad,
    }
}

/// The BEM path through `rao::solve` equals the strip-theory path at 0 kn, heave, roll and
/// pitch, head and beam seas, to 1e-8 of the largest response (the coefficients pass a CSV with
/// `{:e}`, shortest round-trip digits: measured 1.7e-15). The viscous roll damping is given as
/// B1 (B2 = 0) so it does not depend on the natural roll frequency; with the ratio form it does,
/// and ω_φ from the file's coefficients (linear interpolation between 0.30 and 0.38 rad/s) is
/// within 0.5 % of the strip-theory fixed point (heave and pitch: the file's 0.7–0.9 rad/s).
#[test]
fn bem_path_reproduces_strip_theory_raos() {
    let c = case(&[0.30, 0.34, 0.38, 0.5, 0.7, 0.8, 0.9]);
    let damping = RollDamping::Viscous {
        b1_nms: 5.0e7,
        b2_nms2: 0.0,
        amplitude_rad: 0.1,
        source: "test".into(),
    };
    let nat_s = rao::natural_frequencies(&c.model, &c.mp, &c.wp).unwrap();
    let nat_b = rao::natural_frequencies(&c.bem, &c.mp, &c.wp).unwrap();
    for (s, b) in [
        (nat_s.roll_rad_s, nat_b.roll_rad_s),
        (nat_s.heave_rad_s, nat_b.heave_rad_s),
        (nat_s.pitch_rad_s, nat_b.pitch_rad_s),
    ] {
        assert!((s - b).abs() < 0.005 * s, "natural frequency {s} vs {b}");
    }
    let mut worst = 0.0f64;
    for heading in [90.0, 180.0] {
        let req = RaoRequest {
            omegas: &c.omegas,
            heading_deg: heading,
            speed_ms: 0.0,
            dofs: &HRP,
        };
        let rs = rao::solve(&c.model, &c.mp, &c.wp, &nat_s, &req, &damping).unwrap();
        let rb = rao::solve(&c.bem, &c.mp, &c.wp, &nat_b, &req, &damping).unwrap();
        assert_eq!(rs.points.len(), c.omegas.len());
        assert_eq!(rb.points.len(), c.omegas.len());
        assert!(rb.source.contains("Capytaine"));
        for (ps, pb) in rs.points.iter().zip(&rb.points) {
            let scale = ps.response.iter().map(|x| x.norm()).fold(0.0, f64::max);
            for (xs, xb) in ps.response.iter().zip(&pb.response) {
                let e = (xs - xb).norm() / scale;
                worst = worst.max(e);
                assert!(e < 1e-8, "β {heading}, ω {}: {xs} vs {xb}", ps.omega_rad_s);
            }
        }
    }
    eprintln!("worst relative difference BEM vs strip: {worst:.2e}");
}

/// Refusals: a forward speed, a heading not in the excitation file, a frequency outside the
/// file's range — each an error naming the file. Between two file frequencies the coefficients
/// are interpolated linearly (checked against the mean of the two neighbours).
#[test]
fn bem_refusals_and_interpolation() {
    let c = case(&[0.4, 0.6]);
    let nat = rao::natural_frequencies(&c.bem, &c.mp, &c.wp).unwrap();
    let damping = RollDamping::Ratio { ratio: 0.05 };
    let run = |omegas: &[f64], heading: f64, speed: f64| {
        rao::solve(
            &c.bem,
            &c.mp,
            &c.wp,
            &nat,
            &RaoRequest {
                omegas,
                heading_deg: heading,
                speed_ms: speed,
                dofs: &HRP,
            },
            &damping,
        )
    };
    let rad = c.rad.display().to_string();
    let e = run(&[0.5], 180.0, 2.0).unwrap_err().to_string();
    assert!(e.contains("zero speed") && e.contains(&rad), "{e}");
    let e = run(&[0.5], 150.0, 0.0).unwrap_err().to_string();
    assert!(e.contains("heading 150") && e.contains("exc.csv"), "{e}");
    let e = run(&[0.7], 180.0, 0.0).unwrap_err().to_string();
    assert!(e.contains("outside") && e.contains(&rad), "{e}");
    // Heading −180° is 180°.
    assert!(run(&[0.5], -180.0, 0.0).is_ok());
    let (a, b) = c.bem.radiation_at(0.5, &HRP, false).unwrap();
    let (a0, b0) = c.bem.radiation_at(0.4, &HRP, false).unwrap();
    let (a1, b1) = c.bem.radiation_at(0.6, &HRP, false).unwrap();
    assert!((&a - (&a0 + &a1) * 0.5).norm() < 1e-9 * a.norm());
    assert!((&b - (&b0 + &b1) * 0.5).norm() < 1e-9 * b.norm());
    let ex = c.bem.excitation_at(0.5, 90.0).unwrap();
    let e0 = c.bem.excitation_at(0.4, 90.0).unwrap();
    let e1 = c.bem.excitation_at(0.6, 90.0).unwrap();
    let r = Dof::Roll as usize;
    assert!(
        (ex.diffraction[r] - (e0.diffraction[r] + e1.diffraction[r]) * 0.5).norm()
            < 1e-9 * ex.diffraction[r].norm()
    );
    // A DOF the file lacks.
    let e = c
        .bem
        .radiation_at(0.5, &[Dof::Sway], false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("Sway") && e.contains(&rad), "{e}");
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Malformed files: each error names the file, and the line or the column at fault.
#[test]
fn malformed_capytaine_files() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let head = "omega,radiating_dof,influenced_dof,added_mass,radiation_damping\n";
    let good = write(d, "good.csv", &format!("{head}0.5,Heave,Heave,3e7,2e6\n"));
    let cases = [
        (
            "nocol.csv",
            "omega,radiating_dof,influenced_dof,added_mass\n0.5,Heave,Heave,3e7\n",
            "missing column `radiation_damping`",
        ),
        (
            "num.csv",
            &format!("{head}0.5,Heave,Heave,abc,2e6\n") as &str,
            "line 2, column `added_mass`: not a number: 'abc'",
        ),
        (
            "dof.csv",
            &format!("{head}0.5,Heave,Heav,3e7,2e6\n"),
            "unknown DOF 'Heav'",
        ),
        (
            "neg.csv",
            &format!("{head}-0.5,Heave,Heave,3e7,2e6\n"),
            "line 2: omega must be > 0",
        ),
        (
            "dup.csv",
            &format!("{head}0.5,Heave,Heave,3e7,2e6\n0.5,Heave,Heave,3e7,2e6\n"),
            "line 3: duplicate entry",
        ),
        ("empty.csv", head, "no coefficient rows"),
    ];
    for (name, text, want) in cases {
        let p = write(d, name, text);
        let e = read_capytaine_csv(&p, None, [0.0; 3], [0.0; 3])
            .unwrap_err()
            .to_string();
        assert!(e.contains(name) && e.contains(want), "{name}: {e}");
    }
    let exhead = "omega,wave_direction,influenced_dof,froude_krylov_re,froude_krylov_im,diffraction_re,diffraction_im\n";
    let ex_cases = [
        ("ex_empty.csv", exhead.to_string(), "no excitation rows"),
        (
            "ex_col.csv",
            "omega,wave_direction,influenced_dof\n0.5,0,Heave\n".into(),
            "missing column `froude_krylov_re`",
        ),
        (
            "ex_num.csv",
            format!("{exhead}0.5,3.14,Heave,1,x,0,0\n"),
            "line 2, column `froude_krylov_im`",
        ),
        (
            "ex_dof.csv",
            format!("{exhead}0.5,3.14,Pitch,1,0,0,0\n"),
            "missing Heave",
        ),
    ];
    for (name, text, want) in ex_cases {
        let p = write(d, name, &text);
        let e = read_capytaine_csv(&good, Some(&p), [0.0; 3], [0.0; 3])
            .unwrap_err()
            .to_string();
        assert!(e.contains(name) && e.contains(want), "{name}: {e}");
    }
    let e = read_capytaine_csv(&d.join("absent.csv"), None, [0.0; 3], [0.0; 3])
        .unwrap_err()
        .to_string();
    assert!(e.contains("cannot read") && e.contains("absent.csv"), "{e}");
}
