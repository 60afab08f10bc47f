//! Malformed ship files and hull files give a clear error naming the file, the key and what is
//! wrong — and never a panic.

use paroll::ship::Ship;
use std::path::{Path, PathBuf};

const GOOD_OFFSETS: &str =
    "station,x_m,y_m,z_m\n0,0,0,0\n0,0,5,0\n0,0,5,8\n1,50,0,0\n1,50,5,0\n1,50,5,8\n";

fn ship_toml(extra_particulars: &str, hull: &str) -> String {
    format!(
        r#"[ship]
name = "test barge"
[particulars]
rule_length_m = 50.0
lpp_m = 50.0
depth_m = 8.0
full_load_draft_m = 4.0
service_speed_kn = 10.0
{extra_particulars}
[hull]
{hull}
"#
    )
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn load_err(toml: &str, files: &[(&str, &str)]) -> String {
    let dir = tempfile::tempdir().unwrap();
    for (n, t) in files {
        write(dir.path(), n, t);
    }
    let p = write(dir.path(), "ship.toml", toml);
    let e = Ship::load(&p).expect_err("must be refused").to_string();
    assert!(e.contains("ship.toml"), "the error must name the file: {e}");
    e
}

#[test]
fn a_good_file_loads() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "o.csv", GOOD_OFFSETS);
    let p = write(
        dir.path(),
        "ship.toml",
        &ship_toml("breadth_m = 10.0", "format = \"offsets\"\nfile = \"o.csv\""),
    );
    let ship = Ship::load(&p).unwrap();
    assert_eq!(ship.hull.sections.len(), 2);
}

#[test]
fn missing_key() {
    let e = load_err(
        &ship_toml("", "format = \"offsets\"\nfile = \"o.csv\""),
        &[("o.csv", GOOD_OFFSETS)],
    );
    assert!(e.contains("missing field `breadth_m`"), "{e}");
}

#[test]
fn negative_breadth() {
    let e = load_err(
        &ship_toml(
            "breadth_m = -10.0",
            "format = \"offsets\"\nfile = \"o.csv\"",
        ),
        &[("o.csv", GOOD_OFFSETS)],
    );
    assert!(
        e.contains("particulars.breadth_m") && e.contains("positive"),
        "{e}"
    );
}

#[test]
fn unknown_key_is_refused() {
    let e = load_err(
        &ship_toml(
            "breadth_m = 10.0\nbreadht_m = 10.0",
            "format = \"offsets\"\nfile = \"o.csv\"",
        ),
        &[("o.csv", GOOD_OFFSETS)],
    );
    assert!(e.contains("unknown field `breadht_m`"), "{e}");
}

#[test]
fn unknown_units() {
    let e = load_err(
        &ship_toml(
            "breadth_m = 10.0",
            "format = \"offsets\"\nfile = \"o.csv\"\nlength_unit = \"furlong\"",
        ),
        &[("o.csv", GOOD_OFFSETS)],
    );
    assert!(e.contains("furlong") && e.contains("`mm`"), "{e}");
}

#[test]
fn offsets_out_of_order() {
    let bad = "station,x_m,y_m,z_m\n0,0,0,0\n0,0,5,8\n0,0,5,4\n1,50,0,0\n1,50,5,8\n";
    let e = load_err(
        &ship_toml("breadth_m = 10.0", "format = \"offsets\"\nfile = \"o.csv\""),
        &[("o.csv", bad)],
    );
    assert!(
        e.contains("o.csv") && e.contains("out of order") && e.contains("line 4"),
        "{e}"
    );
    let bad = "station,x_m,y_m,z_m\n0,0,0,0\n0,0,5,8\n1,50,0,0\n1,50,5,8\n2,20,0,0\n2,20,5,8\n";
    let e = load_err(
        &ship_toml("breadth_m = 10.0", "format = \"offsets\"\nfile = \"o.csv\""),
        &[("o.csv", bad)],
    );
    assert!(e.contains("stations out of order"), "{e}");
}

fn cube_stl(skip: usize) -> String {
    // A unit cube from 12 facets; `skip` of them left out.
    let v = |i: usize| [(i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64];
    let faces = [
        [0, 2, 1],
        [1, 2, 3],
        [4, 5, 6],
        [5, 7, 6],
        [0, 1, 4],
        [1, 5, 4],
        [2, 6, 3],
        [3, 6, 7],
        [0, 4, 2],
        [2, 4, 6],
        [1, 3, 5],
        [3, 7, 5],
    ];
    let mut s = String::from("solid cube\n");
    for f in faces.iter().skip(skip) {
        s += "facet normal 0 0 0\nouter loop\n";
        for &i in f {
            let p = v(i);
            s += &format!("vertex {} {} {}\n", p[0], p[1], p[2]);
        }
        s += "endloop\nendfacet\n";
    }
    s + "endsolid cube\n"
}

#[test]
fn non_closed_stl() {
    // Two facets of the bottom missing: a hole that is not at the top.
    let e = load_err(
        &ship_toml(
            "breadth_m = 10.0",
            "format = \"stl\"\nfile = \"h.stl\"\nscale_xyz = [50.0, 10.0, 8.0]\noffset_m = [0.0, 0.0, 0.0]",
        ),
        &[("h.stl", &cube_stl(2))],
    );
    assert!(e.contains("not closed") && e.contains("h.stl"), "{e}");
}

#[test]
fn closed_stl_loads_and_is_exact() {
    let dir = tempfile::tempdir().unwrap();
    // A cube spanning y ∈ [−1, 1] (symmetric about the centreline), scaled to 50 × 10 × 8 m.
    let stl = cube_stl(0)
        .replace("vertex 0 0", "vertex 0 -1")
        .replace("vertex 1 0", "vertex 1 -1");
    write(dir.path(), "h.stl", &stl);
    let p = write(
        dir.path(),
        "ship.toml",
        &ship_toml(
            "breadth_m = 10.0",
            "format = \"stl\"\nfile = \"h.stl\"\nscale_xyz = [50.0, 5.0, 8.0]\nstations = 20",
        ),
    );
    let ship = Ship::load(&p).unwrap();
    let h = paroll::hydrostatics::Hydrostatics::at(&ship.hull, 50.0, 1025.0, 4.0, 0.0, 0.0);
    // Box 50 × 10 × 4 (stations inset by 1e-5 L at the ends).
    assert!(
        (h.volume_m3 - 2000.0).abs() < 2000.0 * 1e-4,
        "{}",
        h.volume_m3
    );
}

#[test]
fn missing_hull_file_and_garbage_stl() {
    let e = load_err(
        &ship_toml(
            "breadth_m = 10.0",
            "format = \"offsets\"\nfile = \"nowhere.csv\"",
        ),
        &[],
    );
    assert!(
        e.contains("nowhere.csv") && e.contains("cannot read"),
        "{e}"
    );
    let e = load_err(
        &ship_toml("breadth_m = 10.0", "format = \"stl\"\nfile = \"h.stl\""),
        &[("h.stl", "this is not an stl")],
    );
    assert!(e.contains("h.stl") && e.contains("not an STL"), "{e}");
}

#[test]
fn loading_condition_errors() {
    let base = ship_toml("breadth_m = 10.0", "format = \"offsets\"\nfile = \"o.csv\"");
    let e = load_err(
        &format!(
            "{base}\n[[loading]]\nname = \"a\"\nrole = \"gm_min\"\ndraft_m = 3.0\n[[loading]]\nname = \"b\"\nrole = \"gm_max\"\ndraft_m = 2.0\ngm_m = 2.0\n"
        ),
        &[("o.csv", GOOD_OFFSETS)],
    );
    assert!(e.contains("loading[0].gm_m") && e.contains("vcg_m"), "{e}");
    // One condition without a role is a valid ship (the commands that need GMmin and GMmax ask
    // for them); two conditions claiming the same end of Sec 1 [2.1.1] are not.
    let e = load_err(
        &format!(
            "{base}\n[[loading]]\nname = \"a\"\nrole = \"gm_min\"\ndraft_m = 3.0\ngm_m = 1.0\n[[loading]]\nname = \"b\"\nrole = \"gm_min\"\ndraft_m = 2.0\ngm_m = 2.0\n"
        ),
        &[("o.csv", GOOD_OFFSETS)],
    );
    assert!(
        e.contains("role = \"gm_min\"") && e.contains("at most one"),
        "{e}"
    );
}

/// `[hydrodynamics]` (given-coefficient time-domain hydrodynamics): the matrices apply only
/// with `model = "given"`; every element finite; the added mass symmetric and positive
/// semi-definite; the linear damping dissipative (ẋᵀ·B·ẋ ≥ 0, asymmetry allowed); the
/// quadratic damping's diagonal ≥ 0 — each refused naming the key.
#[test]
fn given_hydrodynamics_errors() {
    let base = ship_toml("breadth_m = 10.0", "format = \"offsets\"\nfile = \"o.csv\"");
    let with = |h: &str| format!("{base}\n[hydrodynamics]\n{h}\n");
    let files = [("o.csv", GOOD_OFFSETS)];
    let good = "model = \"given\"\nadded_mass = [[2e6, 0, 1e6], [0, 3e7, 0], [1e6, 0, 4e8]]\n\
                damping_linear = [[1e5, 0, 2e5], [0, 1e6, 0], [-1e5, 0, 1e7]]\n\
                damping_quadratic = [[0, 0, 0], [0, 1e7, 0], [0, 0, 0]]\ndraft_m = 4.0";
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "o.csv", GOOD_OFFSETS);
    let p = write(dir.path(), "ship.toml", &with(good));
    let ship = Ship::load(&p).unwrap();
    assert_eq!(ship.file.hydrodynamics.model.key(), "given");
    for (h, key, what) in [
        (
            "added_mass = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]",
            "hydrodynamics.added_mass",
            "strip_theory",
        ),
        ("model = \"cfd\"", "model", "unknown variant"),
        (
            "model = \"given\"\nadded_mass = [[2e6, 0, 1e6], [0, 3e7, 0], [1.1e6, 0, 4e8]]",
            "hydrodynamics.added_mass",
            "symmetric",
        ),
        (
            "model = \"given\"\nadded_mass = [[2e6, 0, 0], [0, -3e7, 0], [0, 0, 4e8]]",
            "hydrodynamics.added_mass[1][1]",
            "≥ 0",
        ),
        (
            "model = \"given\"\nadded_mass = [[2e6, 0, 3e7], [0, 3e7, 0], [3e7, 0, 4e8]]",
            "hydrodynamics.added_mass",
            "positive semi-definite",
        ),
        (
            "model = \"given\"\ndamping_linear = [[1e5, 0, 3e6], [0, 1e6, 0], [3e6, 0, 1e7]]",
            "hydrodynamics.damping_linear",
            "dissipate",
        ),
        (
            "model = \"given\"\ndamping_linear = [[1e5, nan, 0], [0, 1e6, 0], [0, 0, 1e7]]",
            "hydrodynamics.damping_linear[0][1]",
            "number",
        ),
        (
            "model = \"given\"\ndamping_quadratic = [[0, 0, 0], [0, 1e7, 0], [0, 0, -1]]",
            "hydrodynamics.damping_quadratic[2][2]",
            "≥ 0",
        ),
        (
            "model = \"given\"\ndraft_m = 9.0",
            "hydrodynamics.draft_m",
            "deck",
        ),
        (
            "model = \"given\"\nadded_mass = [[1, 0], [0, 1]]",
            "added_mass",
            "",
        ),
    ] {
        let e = load_err(&with(h), &files);
        assert!(e.contains(key) && e.contains(what), "{h}: {e}");
    }
}
