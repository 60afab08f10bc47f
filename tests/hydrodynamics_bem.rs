//! Capytaine import: layout, matrix orientation, e^{−iωt} → e^{iωt} conjugation, phase
//! reference, and a round trip of paroll's own strip-theory coefficients through the layout.
use crate::common;

use paroll::hydrodynamics::Dof;
use paroll::hydrodynamics::bem_import::read_capytaine_csv;
use paroll::hydrodynamics::sectional::C64;
use paroll::hydrodynamics::strip::{StripModel, StripOptions};
use paroll::ship::Ship;
use std::io::Write;
use std::path::Path;

/// Hand-made file (tests/data/capytaine_radiation.csv): paroll's matrix row is the influenced
/// DOF and the column the radiating DOF, A∞ comes from the `inf` rows, extra columns are
/// ignored, and the complex excitation is conjugated (Capytaine e^{−iωt}). With the origin at
/// the reference point the phase is unchanged apart from the conjugation. Exact comparisons:
/// the values pass through unchanged.
#[test]
fn hand_made_file_orientation_and_conjugation() {
    let r = read_capytaine_csv(
        Path::new("tests/data/capytaine_radiation.csv"),
        Some(Path::new("tests/data/capytaine_excitation.csv")),
        [80.0, 0.0, 9.5],
        [80.0, 0.0, 9.5],
    )
    .unwrap();
    let rc = &r.radiation;
    assert_eq!(rc.dofs, vec![Dof::Heave, Dof::Pitch]);
    assert_eq!(rc.omega_rad_s, vec![0.5, 1.0]);
    assert!(!r.added_mass_inf_estimated);
    // Force on pitch (row 1) due to heave motion (column 0): the file's Heave → Pitch row.
    assert_eq!(rc.added_mass[0][(1, 0)], -1.0e8);
    assert_eq!(rc.added_mass[0][(0, 1)], -2.0e8);
    assert_eq!(rc.damping[1][(1, 0)], 2.0e7);
    assert_eq!(rc.added_mass_inf[(1, 1)], 3.5e10);
    let ex = r.excitation.unwrap();
    assert_eq!(ex.headings_deg, vec![180.0]);
    assert_eq!(ex.froude_krylov[0][0][0], C64::new(3.0e7, -1.0e6));
    assert_eq!(ex.diffraction[0][1][1], C64::new(2.0e6, 2.0e6));
}

/// A file without `inf` rows: A∞ is estimated from the highest frequency and flagged; a missing
/// matrix entry is an error naming the entry.
#[test]
fn missing_infinite_frequency_and_missing_entry() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("rad.csv");
    let mut f = std::fs::File::create(&p).unwrap();
    writeln!(
        f,
        "omega,radiating_dof,influenced_dof,added_mass,radiation_damping"
    )
    .unwrap();
    writeln!(f, "0.5,Heave,Heave,3.0e7,2.0e6").unwrap();
    writeln!(f, "1.0,Heave,Heave,2.5e7,1.0e6").unwrap();
    drop(f);
    let r = read_capytaine_csv(&p, None, [0.0; 3], [0.0; 3]).unwrap();
    assert!(r.added_mass_inf_estimated);
    assert_eq!(r.radiation.added_mass_inf[(0, 0)], 2.5e7);
    let mut f = std::fs::OpenOptions::new().append(true).open(&p).unwrap();
    writeln!(f, "1.0,Roll,Heave,1.0,1.0").unwrap();
    drop(f);
    let e = read_capytaine_csv(&p, None, [0.0; 3], [0.0; 3])
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing entry"), "{e}");
}

/// Round trip: S-175 strip-theory coefficients (0 kn) and excitation (head and beam seas)
/// written in Capytaine's layout and conventions (conjugated, phase at an origin 2.55 m forward
/// of G) are read back identical to 1e-9 relative (CSV round-off of 17-digit numbers).
#[test]
fn strip_theory_round_trip_through_capytaine_layout() {
    let ship = Ship::load(Path::new("config/s175.toml")).unwrap();
    let cond = &ship.conditions().unwrap()[0];
    let cog = cond.cog_m();
    let opts = StripOptions {
        n_strips: 15,
        n_panels: 16,
        lid: true,
    };
    let model = StripModel::for_condition(&ship, cond, opts).unwrap();
    let dofs = [Dof::Heave, Dof::Roll, Dof::Pitch];
    let omegas = [0.4, 0.6];
    let rc = model.radiation_coefficients(&omegas, 0.0, &dofs).unwrap();
    let origin = [87.5, 0.0, cond.draft_mid_m];
    let dir = tempfile::tempdir().unwrap();
    let (rad, exc, want) =
        common::write_capytaine_layout(&model, &rc, &[90.0, 180.0], cog, origin, dir.path());
    let r = read_capytaine_csv(&rad, Some(&exc), cog, origin).unwrap();
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
    for k in 0..2 {
        for i in 0..3 {
            for j in 0..3 {
                assert!(close(
                    r.radiation.added_mass[k][(i, j)],
                    rc.added_mass[k][(i, j)]
                ));
                assert!(close(r.radiation.damping[k][(i, j)], rc.damping[k][(i, j)]));
            }
        }
    }
    let ex = r.excitation.unwrap();
    for (beta_deg, w, d, fk, df) in want {
        let h = ex
            .headings_deg
            .iter()
            .position(|b| (b - beta_deg).abs() < 1e-9)
            .unwrap();
        let o = ex.omega_rad_s.iter().position(|x| *x == w).unwrap();
        let j = ex.dofs.iter().position(|x| *x == d).unwrap();
        for (got, exp) in [
            (ex.froude_krylov[h][o][j], fk),
            (ex.diffraction[h][o][j], df),
        ] {
            assert!(
                (got - exp).norm() <= 1e-9 * exp.norm().max(1.0),
                "{got} vs {exp}"
            );
        }
    }
}
