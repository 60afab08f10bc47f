//! Sections against panels in the regular beam wave at 2:1 with the roll of the NR 667 App 3
//! sample ship (12.55 s, half its Tθ of 25.1 s, λ 246 m; docs/timedomain.md, "Sections against
//! panels, statistically"): the generalised forces [F_z, M_x] about G of the two restorings
//! (App 2 [3.2.3]) on the same hull, pose and wave over one wave period, along the heave the
//! ship has in that wave, decomposed into
//!
//! * the direct roll moment M_x(φ = 0),
//! * the GM in the wave, −dM_x/dφ / (ρg∇) from ±5° of heel (the parametric excitation),
//! * the heave–roll coupling dF_z/dφ,
//!
//! each by its mean, first and second harmonic over the wave period (amplitude and phase).
//!
//! A third integration attributes the differences: the hull's own sections at the same
//! stations integrated on a fine grid (5 cm) with a chosen head, from the exact linear head
//! a·e^{kz}·cos(k y + θ) (which must give the panels' figures) to the sections' planar head
//! with the Smith chord (which must give the sections' figures), one approximation at a time.

use paroll::assessment::PreparedCondition;
use paroll::hydrostatics::Pose;
use paroll::ship::{Condition, Ship};
use paroll::timedomain::input::WaveInput;
use paroll::timedomain::loads::{Load, PanelLoad, Restoring, Sea, Slot, Stage};
use paroll::timedomain::model::ModelOptions;
use paroll::timedomain::restoring::{
    PanelRestoring, SectionRestoring, StationWave, transverse_fit,
};
use paroll::timedomain::simulate::{SimulationOptions, pose_of};
use paroll::units::G;
use paroll::waves::EncounterField;
use paroll::waves::kinematics::EncounterComponent;
use std::f64::consts::PI;
use std::path::Path;

/// Wave period of the 2:1 case, s.
const PERIOD_S: f64 = 12.55;
/// Phases per wave period (harmonics 0–2 need at least 5).
const PHASES: usize = 8;

/// The regular beam wave of height `height_m` at 0 kn, crest on the centreline at t = 0 (the
/// component of `paroll simulate --wave-height-m`: amplitude 0.5 per m of H).
fn beam_wave() -> EncounterField {
    let omega = 2.0 * PI / PERIOD_S;
    let k = omega * omega / G;
    EncounterField {
        components: vec![EncounterComponent {
            amplitude_m: 0.5,
            omega,
            omega_e: omega,
            k,
            kx: 0.0,
            ky: k,
            phase_rad: 0.0,
        }],
        beta_rad: PI / 2.0,
        speed_ms: 0.0,
    }
}

/// Harmonics 0, 1, 2 of one period sampled evenly: (mean, 0), then (amplitude, phase) of
/// amplitude·cos(n·ωt − phase).
fn harmonics(v: &[f64]) -> [(f64, f64); 3] {
    let n = v.len() as f64;
    let mut out = [(0.0, 0.0); 3];
    for (h, o) in out.iter_mut().enumerate() {
        let (mut c, mut s) = (0.0, 0.0);
        for (i, x) in v.iter().enumerate() {
            let p = 2.0 * PI * h as f64 * i as f64 / n;
            c += x * p.cos();
            s += x * p.sin();
        }
        *o = if h == 0 {
            (c / n, 0.0)
        } else {
            (2.0 * c.hypot(s) / n, s.atan2(c))
        };
    }
    out
}

fn show(h: &[(f64, f64); 3]) -> String {
    format!(
        "{:+.4} | {:.4} ∠{:+4.0}° | {:.4} ∠{:+4.0}°",
        h[0].0,
        h[1].0,
        h[1].1.to_degrees(),
        h[2].0,
        h[2].1.to_degrees()
    )
}

/// The head approximations of the grid integration.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Head {
    /// a·e^{k min(z,0)}·cos(k y + θ): the panels' head.
    Exact,
    /// The sections' planar head with the Smith chord, without the transverse-decay correction.
    PlanarChord,
    /// The same with the transverse slope decaying by the chord too (bilinear y·z term), on the
    /// instantaneous wet section: what the correction of `src/timedomain/loads.rs` stands for.
    PlanarChordSlopeDecay,
    /// The exact shape across the breadth, the Smith chord in depth.
    ExactAcrossChord,
    /// The fitted plane across the breadth, the exact decay e^{kz} in depth.
    PlanarExactDecay,
}

/// One station's wave for the grid heads: amplitude, wavenumber, phase θ, the transverse fit
/// factors and the Smith chord slope (1 − e^{−kT})/T.
#[derive(Debug, Clone, Copy)]
struct GridWave {
    a: f64,
    k: f64,
    theta: f64,
    fit: (f64, f64),
    chord: f64,
}

impl GridWave {
    /// Head per ρg at earth (y, z) and its gradient: (P, ∂P/∂y, ∂P/∂z).
    fn head(&self, head: Head, y: f64, z: f64) -> (f64, f64, f64) {
        let GridWave {
            a,
            k,
            theta,
            fit: (fm, fs),
            chord: s,
        } = *self;
        let zm = z.min(0.0);
        let below = if z < 0.0 { 1.0 } else { 0.0 };
        let (sn, cs) = theta.sin_cos();
        let (mean, slope) = (a * fm * cs, -a * k * fs * sn);
        match head {
            Head::Exact => {
                let e = (k * zm).exp();
                let (sy, cy) = (k * y + theta).sin_cos();
                (
                    a * e * cy - z,
                    -a * k * e * sy,
                    a * k * e * cy * below - 1.0,
                )
            }
            Head::PlanarChord => (
                mean * (1.0 + s * zm) + slope * y - z,
                slope,
                mean * s * below - 1.0,
            ),
            Head::PlanarChordSlopeDecay => (
                (mean + slope * y) * (1.0 + s * zm) - z,
                slope * (1.0 + s * zm),
                (mean + slope * y) * s * below - 1.0,
            ),
            Head::ExactAcrossChord => {
                let (sy, cy) = (k * y + theta).sin_cos();
                (
                    a * cy * (1.0 + s * zm) - z,
                    -a * k * sy * (1.0 + s * zm),
                    a * cy * s * below - 1.0,
                )
            }
            Head::PlanarExactDecay => {
                let e = (k * zm).exp();
                (
                    (mean + slope * y) * e - z,
                    slope * e,
                    (mean + slope * y) * k * e * below - 1.0,
                )
            }
        }
    }
}

struct Case {
    ship: Ship,
    condition: Condition,
    sections: SectionRestoring,
    panels: PanelRestoring,
}

impl Case {
    fn new() -> Case {
        let ship =
            Ship::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("config/nr667-app3.toml"))
                .expect("ship");
        let condition = ship
            .conditions()
            .expect("conditions")
            .into_iter()
            .find(|c| c.name.contains("App 3"))
            .expect("the App 3 condition");
        let rho = ship.rho();
        let sections = SectionRestoring::new(&ship.hull, 40, rho).expect("sections");
        let panels = PanelRestoring::new(&ship.hull, 2000, rho).expect("panels");
        Case {
            ship,
            condition,
            sections,
            panels,
        }
    }

    /// [F_z, M_x about G] per ρg (m³, m⁴) of `head` on the hull's sections at the stations of
    /// the sectional model, each cut into cells of about `cell_m` (midpoint rule, wet where the
    /// head is positive: the pressure vanishes on the closing surface, so the load is the
    /// volume integral of ∇P as in `src/timedomain/restoring.rs`).
    fn grid_load(&self, head: Head, pose: &Pose, a: f64, theta: f64, cell_m: f64) -> [f64; 2] {
        use nalgebra::Vector3;
        let g = self.condition.cog_m();
        let k = (2.0 * PI / PERIOD_S).powi(2) / G;
        let drafts = self.sections.station_drafts_m(&self.condition.pose);
        let ge = pose.to_earth(Vector3::new(g[0], g[1], g[2]));
        let (mut fz, mut mx) = (0.0, 0.0);
        let xs = self.sections.stations_x_m();
        for (s, (&x, &dx)) in xs.iter().zip(self.sections.stations_dx_m()).enumerate() {
            let Some(sec) = self.ship.hull.section_at(x) else {
                continue;
            };
            let t = drafts[s];
            let wave = GridWave {
                a,
                k,
                theta,
                fit: transverse_fit(k, self.sections.stations_half_breadth_m()[s]),
                chord: if k * t > 1e-9 {
                    (1.0 - (-k * t).exp()) / t
                } else {
                    k
                },
            };
            let o = pose.to_earth(Vector3::new(x, 0.0, 0.0));
            let eu = pose.to_earth(Vector3::new(x, 1.0, 0.0)) - o;
            let ev = pose.to_earth(Vector3::new(x, 0.0, 1.0)) - o;
            // Up to 6 m above the calm waterline: above the highest crest at these heels.
            let top = sec.top_z_m().min(self.condition.pose.draft_at(x) + 6.0);
            let (z0, nv) = (sec.keel_z_m(), ((top - sec.keel_z_m()) / cell_m).ceil());
            let hv = (top - z0) / nv;
            for iv in 0..nv as usize {
                let v = z0 + (iv as f64 + 0.5) * hv;
                let yb = sec.half_breadth_at(v);
                if yb <= 0.0 {
                    continue;
                }
                let nu = (2.0 * yb / cell_m).ceil();
                let hu = 2.0 * yb / nu;
                let da = hu * hv * dx;
                for iu in 0..nu as usize {
                    let u = -yb + (iu as f64 + 0.5) * hu;
                    let (ye, ze) = (o.y + eu.y * u + ev.y * v, o.z + eu.z * u + ev.z * v);
                    let (p, py, pz) = wave.head(head, ye, ze);
                    if p > 0.0 {
                        fz -= pz * da;
                        mx += (py * (ze - ge.z) - pz * (ye - ge.y)) * da;
                    }
                }
            }
        }
        [fz, mx]
    }
}

/// The decomposition over one period of one integration: direct moment / (ρg∇) (m), GM (m),
/// dF_z/dφ / (ρg∇) (per rad).
struct Decomposition {
    mx0: [(f64, f64); 3],
    gm: [(f64, f64); 3],
    dfz: [(f64, f64); 3],
}

impl Decomposition {
    /// From `load(heel_rad, phase index)` = [F_z, M_x about G] over ρg∇, at ±5° of heel
    /// (from ±2° the roll of `beam_wave_at_two_to_one_roll_with_the_panels_gm` is the same
    /// within 2.1 %).
    fn of(mut load: impl FnMut(f64, usize) -> [f64; 2]) -> Decomposition {
        let d = 5f64.to_radians();
        let (mut mx0, mut gm, mut dfz) = (Vec::new(), Vec::new(), Vec::new());
        for p in 0..PHASES {
            let (up, down, level) = (load(d, p), load(-d, p), load(0.0, p));
            mx0.push(level[1]);
            gm.push(-(up[1] - down[1]) / (2.0 * d));
            dfz.push((up[0] - down[0]) / (2.0 * d));
        }
        Decomposition {
            mx0: harmonics(&mx0),
            gm: harmonics(&gm),
            dfz: harmonics(&dfz),
        }
    }

    fn print(&self, name: &str) {
        println!(
            "{name:34} Mx(φ=0)/ρg∇ {}\n{:34} GM          {}\n{:34} dFz/dφ/ρg∇  {}",
            show(&self.mx0),
            "",
            show(&self.gm),
            "",
            show(&self.dfz)
        );
    }
}

/// The heave of the App 3 ship in the 2:1 beam wave and the poses along it.
struct AlongHeave {
    cog_m: [f64; 3],
    zg_eq_m: f64,
    trim_rad: f64,
    /// Heave of G = `cos_m`·cos ωt + `sin_m`·sin ωt (crest on the centreline at t = 0).
    cos_m: f64,
    sin_m: f64,
}

impl AlongHeave {
    fn heave_m(&self, p: usize) -> f64 {
        let wt = 2.0 * PI * p as f64 / PHASES as f64;
        self.cos_m * wt.cos() + self.sin_m * wt.sin()
    }
    fn pose(&self, heel_rad: f64, p: usize) -> Pose {
        pose_of(
            self.cog_m,
            self.zg_eq_m + self.heave_m(p),
            heel_rad,
            self.trim_rad,
        )
    }
}

/// The motion model of the App 3 condition at 0 kn with the sectional restoring.
fn sectional_model(c: &Case) -> PreparedCondition<'_> {
    PreparedCondition::new(
        &c.ship,
        &c.condition,
        &c.sections,
        &[0.0],
        &ModelOptions::default(),
    )
    .expect("model")
}

/// The heave of the ship in the wave of height `height_m` (simulated by sections, upright) and
/// the decompositions of the solver's loads along it: sections as solved, sections without the
/// transverse-decay correction, panels (2 052).
fn solver_decompositions(
    c: &Case,
    prep: &PreparedCondition<'_>,
    height_m: f64,
) -> (AlongHeave, [Decomposition; 3]) {
    let sims = prep.simulators().expect("simulator");
    let eq = sims[0].equilibrium();
    let model = prep.model(0);
    let eq_pose = pose_of(model.cog_m, eq.zg_earth_m, 0.0, eq.trim_rad);
    let field = beam_wave();
    let omega = 2.0 * PI / PERIOD_S;
    // The heave in this wave (upright: no roll seed), its first harmonic over the last 20
    // periods of 40 after the ramp.
    let opts = SimulationOptions {
        dt_s: PERIOD_S / 16.0,
        duration_s: 40.0 * PERIOD_S,
        ramp_s: 5.0 * PERIOD_S,
        ..SimulationOptions::default()
    };
    let mut input = prep.wave_input(&field, 0, opts.dt_s).expect("input");
    let rec = sims[0].run(&mut input, height_m, &opts).expect("run");
    let n = rec.heave_m.len();
    let (mut hc, mut hs) = (0.0, 0.0);
    for (i, z) in rec.heave_m.iter().enumerate().skip(n / 2) {
        let t = rec.ramp_s + i as f64 * rec.dt_s;
        hc += z * (omega * t).cos();
        hs += z * (omega * t).sin();
    }
    let m = (n - n / 2) as f64;
    let along = AlongHeave {
        cog_m: model.cog_m,
        zg_eq_m: eq.zg_earth_m,
        trim_rad: eq.trim_rad,
        cos_m: 2.0 * hc / m,
        sin_m: 2.0 * hs / m,
    };
    println!(
        "heave in the wave: {:.3} m ∠{:+.0}° (of the crest on the centreline), wave amplitude {} m",
        along.cos_m.hypot(along.sin_m),
        along.sin_m.atan2(along.cos_m).to_degrees(),
        height_m / 2.0
    );

    // The station input as the solver samples it, at the phases.
    let dt = PERIOD_S / PHASES as f64;
    let mut input = WaveInput::new(&field, model, &c.sections, &eq_pose, dt).expect("input");
    let ns = c.sections.n_stations();
    let mut samples = Vec::new();
    for p in 0..PHASES {
        let mut waves = vec![StationWave::default(); ns];
        let mut slope = vec![0.0; ns];
        let mut diff = [0.0; 3];
        input.sample(2 * p as u64, &mut waves, &mut slope, &mut diff);
        for w in &mut waves {
            *w = StationWave {
                eta_m: w.eta_m * height_m,
                deta_dy: w.deta_dy * height_m,
                deta_dx: w.deta_dx * height_m,
                dhead_dz: w.dhead_dz * height_m,
            };
        }
        samples.push((waves, slope, diff));
    }
    let comps = input.components().clone();
    let restoring = Restoring::new(model, &c.sections, &c.ship.hull, &eq_pose);
    let panel_load = PanelLoad::new(model, &c.panels);
    let w_n = model.mass_kg * G;
    let zero = vec![0.0; ns];
    let solver = |which: usize, heel: f64, p: usize| -> [f64; 2] {
        let (waves, slope, diff) = &samples[p];
        let y = [0.0; 6];
        let stage = Stage {
            t_s: p as f64 * dt,
            y: &y,
            n_q: 3,
            pose: along.pose(heel, p),
            zg_earth_m: along.zg_eq_m + along.heave_m(p),
            sea: Sea {
                scale: height_m,
                waves,
                slope_dz: if which == 1 { &zero } else { slope },
                diffraction: diff,
                components: &comps,
            },
        };
        let (mut f, mut dy) = ([0.0; 3], [0.0; 6]);
        let slot = Slot { dof: 3, state: 6 };
        match which {
            0 | 1 => restoring.eval(&stage, slot, &mut dy, &mut f),
            _ => panel_load.eval(&stage, slot, &mut dy, &mut f),
        }
        [f[0] / w_n, f[1] / w_n]
    };
    println!("\nH {height_m} m, T {PERIOD_S} s: mean | 1st ∠phase | 2nd ∠phase");
    let out = [0, 1, 2].map(|which| Decomposition::of(|h, p| solver(which, h, p)));
    out[0].print("sections (as solved)");
    out[1].print("sections, no decay correction");
    out[2].print("panels (2 052)");
    (along, out)
}

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

fn first(h: &[(f64, f64); 3]) -> f64 {
    h[1].0
}

/// The App 3 ship in the 2:1 regular beam wave, H 4 and 6 m, 0 kn, along the heave it has there:
/// what the sections get right against the panels, and the GM swing they over-state.
#[test]
fn beam_wave_at_two_to_one_sections_and_panels() {
    let c = Case::new();
    let prep = sectional_model(&c);
    for height_m in [4.0, 6.0] {
        let (_, [sections, no_corr, panels]) = solver_decompositions(&c, &prep, height_m);
        // The direct roll moment of the sections with the decay correction is the panels' within
        // 5 % (measured −4 %; without the correction +41 %), the mean GM within 5 cm (measured
        // 2.6 cm).
        assert!(rel(first(&sections.mx0), first(&panels.mx0)) < 0.05);
        assert!(rel(first(&no_corr.mx0), first(&panels.mx0)) > 0.3);
        assert!((sections.gm[0].0 - panels.gm[0].0).abs() < 0.05);
        // What differs (docs/timedomain.md): along the heave the ship has in this wave, the GM's
        // first harmonic (the parametric excitation at 2:1) is 36 % larger by sections (0.167 m
        // against 0.123 m), and the heave–roll coupling dF_z/dφ 30 % larger. Kept as measured
        // facts, so that a change of either integration shows here: the sections' GM swing between
        // 1.2 and 1.5 times the panels', the coupling between 1.15 and 1.45 times.
        let gm_ratio = first(&sections.gm) / first(&panels.gm);
        let dfz_ratio = first(&sections.dfz) / first(&panels.dfz);
        println!("GM swing sections/panels {gm_ratio:.3}, dFz/dφ {dfz_ratio:.3}");
        assert!((1.2..1.5).contains(&gm_ratio), "GM swing ratio {gm_ratio}");
        assert!(
            (1.15..1.45).contains(&dfz_ratio),
            "coupling ratio {dfz_ratio}"
        );
    }
}

/// Which approximation of the sections' head the differences come from: the grid integration
/// of the hull's sections with one approximation at a time, on the same poses
/// (`cargo test --release --test suite restoring_beam -- --ignored --nocapture`; about a
/// minute in release).
#[test]
#[ignore = "a minute in release: cargo test --release --test suite restoring_beam -- --ignored --nocapture"]
fn beam_wave_at_two_to_one_attribution() {
    let c = Case::new();
    // The 2:1 runs of docs/timedomain.md at H 4 m.
    let height_m = 4.0;
    let prep = sectional_model(&c);
    let (along, [_, no_corr, panels]) = solver_decompositions(&c, &prep, height_m);
    let vol = c.condition.volume_m3;
    let heads = [
        (Head::Exact, "grid: exact head"),
        (Head::PlanarChord, "grid: planar + chord"),
        (
            Head::PlanarChordSlopeDecay,
            "grid: planar + chord, slope decays",
        ),
        (Head::ExactAcrossChord, "grid: exact across, chord"),
        (Head::PlanarExactDecay, "grid: planar, exact decay"),
    ];
    let by_head: Vec<Decomposition> = heads
        .iter()
        .map(|&(head, name)| {
            let d = Decomposition::of(|heel, p| {
                let theta = -2.0 * PI * p as f64 / PHASES as f64;
                let r = c.grid_load(head, &along.pose(heel, p), height_m / 2.0, theta, 0.05);
                [r[0] / vol, r[1] / vol]
            });
            d.print(name);
            d
        })
        .collect();
    let [exact, planar, slope_decay, exact_across, exact_decay] = &by_head[..] else {
        unreachable!("five heads")
    };
    // The grid with the exact head is the panels (a second integration of the same pressure on
    // the same hull): direct moment and coupling within 2 %, the GM's first harmonic within
    // 5 % (the mesh against the 5 cm cells), the mean GM within 3 cm.
    assert!(rel(first(&exact.mx0), first(&panels.mx0)) < 0.02);
    assert!(rel(first(&exact.dfz), first(&panels.dfz)) < 0.02);
    assert!(rel(first(&exact.gm), first(&panels.gm)) < 0.05);
    assert!((exact.gm[0].0 - panels.gm[0].0).abs() < 0.03);
    // The grid with the planar head is the sections without the correction (the same head on
    // the same sections; only the integration differs).
    assert!(rel(first(&planar.mx0), first(&no_corr.mx0)) < 0.02);
    assert!(rel(first(&planar.dfz), first(&no_corr.dfz)) < 0.02);
    assert!(rel(first(&planar.gm), first(&no_corr.gm)) < 0.02);
    // The slope decaying with depth on the instantaneous wet section gives the panels' heave–
    // roll coupling (within 2 %), which the correction on the mean upright section lacks; it
    // leaves the GM swing as it is (within 1 %).
    assert!(rel(first(&slope_decay.dfz), first(&panels.dfz)) < 0.02);
    assert!(rel(first(&slope_decay.gm), first(&planar.gm)) < 0.01);
    // The GM swing's excess is the head across the breadth (the wave's curvature, which the
    // fitted plane leaves out) and in depth (the chord of e^{kz}): each alone takes away
    // between a third and two thirds of it, both together leave the exact head's.
    let excess = first(&planar.gm) - first(&exact.gm);
    for (name, d) in [("across", exact_across), ("decay", exact_decay)] {
        let share = (first(&planar.gm) - first(&d.gm)) / excess;
        println!("share of the GM-swing excess taken by the exact head {name}: {share:.2}");
        assert!((0.33..0.67).contains(&share), "{name}: {share}");
    }
}

/// A roll moment −ΔGM(t)·ρg∇·φ and a heave force −Δ(dF_z/dφ)(t)·ρg∇·φ added to the sections: the
/// difference of the panels' decomposition from the sections' (harmonics 0–2 over the period of
/// the regular wave, crest on the centreline at t = 0), scaled by the ramp.
struct TowardPanels {
    gm: [[(f64, f64); 3]; 2],
    dfz: Option<[[(f64, f64); 3]; 2]>,
    weight_n: f64,
    height_m: f64,
    /// Also the panels' mean GM in the wave (else each keeps its own).
    mean: bool,
}

impl TowardPanels {
    fn series(h: &[(f64, f64); 3], wt: f64) -> f64 {
        h[0].0 + h[1].0 * (wt - h[1].1).cos() + h[2].0 * (2.0 * wt - h[2].1).cos()
    }
}

impl Load for TowardPanels {
    fn eval(&self, stage: &Stage<'_>, _slot: Slot, _dy: &mut [f64], force: &mut [f64]) {
        let wt = 2.0 * PI * stage.t_s / PERIOD_S;
        let r = stage.sea.scale / self.height_m;
        let phi = stage.q(1);
        let [s, p] = &self.gm;
        // The mean GM is each restoring's own (its calm GM): only the wave's part is moved.
        let own = if self.mean { 0.0 } else { s[0].0 - p[0].0 };
        let d_gm = Self::series(s, wt) - Self::series(p, wt) - own;
        force[1] += r * d_gm * self.weight_n * phi;
        if let Some([s, p]) = &self.dfz {
            force[0] -= r * (Self::series(s, wt) - Self::series(p, wt)) * self.weight_n * phi;
        }
    }
}

/// The roll in the 2:1 beam wave (0 kn, 2° initial heel, 1200 s, as in docs/timedomain.md) by
/// sections, by panels, and by sections with the panels' GM in the wave (mean and swing, and
/// then the coupling too) put in the place of their own: the decomposition accounts for the
/// difference of the roll (`cargo test --release --test suite restoring_beam -- --ignored
/// --nocapture`).
#[test]
#[ignore = "a minute in release: cargo test --release --test suite restoring_beam -- --ignored --nocapture"]
fn beam_wave_at_two_to_one_roll_with_the_panels_gm() {
    use paroll::timedomain::restoring::RestoringRef;
    let c = Case::new();
    let field = beam_wave();
    let opts = SimulationOptions {
        duration_s: 1200.0,
        initial_heel_rad: 2f64.to_radians(),
        ..SimulationOptions::default()
    };
    let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
    let prep = sectional_model(&c);
    let pprep = PreparedCondition::new(
        &c.ship,
        &c.condition,
        RestoringRef::Panels(&c.sections, &c.panels),
        &[0.0],
        &ModelOptions::default(),
    )
    .expect("model");
    let weight_n = prep.model(0).mass_kg * G;
    for height_m in [4.0, 6.0] {
        let (_, [sections, _, panels]) = solver_decompositions(&c, &prep, height_m);
        let roll = |p: &PreparedCondition<'_>, extra: Option<TowardPanels>| {
            let sim = p.simulators().expect("simulator").remove(0);
            let mut input = p.wave_input(&field, 0, opts.dt_s).expect("input");
            let rec = match extra {
                None => sim.run(&mut input, height_m, &opts),
                Some(e) => sim
                    .with_load(e)
                    .expect("load")
                    .run(&mut input, height_m, &opts),
            }
            .expect("run");
            rms(&rec.roll_rad).to_degrees()
        };
        let toward = |mean: bool, dfz: bool| TowardPanels {
            gm: [sections.gm, panels.gm],
            dfz: dfz.then_some([sections.dfz, panels.dfz]),
            weight_n,
            height_m,
            mean,
        };
        let by_sections = roll(&prep, None);
        let swing = roll(&prep, Some(toward(false, false)));
        let gm = roll(&prep, Some(toward(true, false)));
        let gm_coupling = roll(&prep, Some(toward(true, true)));
        let by_panels = roll(&pprep, None);
        println!(
            "H {height_m} m, rms roll: sections {by_sections:.3}°, with the panels' GM swing \
             {swing:.3}°, with their GM (mean and swing) {gm:.3}°, and their coupling \
             {gm_coupling:.3}°; panels {by_panels:.3}°"
        );
        // Measured: sections 1.819° and 2.773°, panels 1.373° and 2.056° (1.32–1.35 times);
        // with the panels' GM in the wave the sections roll 1.391° and 2.068° (+1.3 %, +0.6 %),
        // with the coupling too 1.375° and 2.022° (+0.1 %, −1.7 %). The GM swing alone
        // over-corrects (1.085°, 1.463°): the 2.6–3.0 cm of mean GM the sections have more in
        // the wave detune the 2:1 resonance.
        assert!(by_sections / by_panels > 1.25, "H {height_m} m");
        assert!(
            (gm / by_panels - 1.0).abs() < 0.03,
            "H {height_m} m: {gm}° against {by_panels}°"
        );
        assert!(
            (gm_coupling / by_panels - 1.0).abs() < 0.03,
            "H {height_m} m: {gm_coupling}° against {by_panels}°"
        );
    }
}
