//! Given-coefficient hydrodynamics (`[hydrodynamics] model = "given"`, docs/timedomain.md):
//! a wall-sided box barge with constant added mass and linear + quadratic damping from its
//! ship file, through the prepared-simulation path of every command
//! (`PreparedCondition::new` → `MotionModel::build` → `simulators`), decays in calm water at
//! the period and with the decrement those coefficients imply in closed form.
//!
//! The barge (L 100 m, B 20 m, D 10 m, T 5 m, GM 1.5 m, kxx 8 m, kyy 25 m) has, with
//! Δ = ρ·L·B·T: C33 = ρg·L·B, C44 = Δg·GM, C55 = Δg·GML with GML = T/2 + L²/(12T) − KG and
//! KG = T/2 + B²/(12T) − GM (wall-sided: KB = T/2, BM = B²/12T, BML = L²/12T). Its restoring is
//! the non-linear wetted-hull one of Sec 1 [3.1.2]; for a wall-sided box it is exactly linear
//! in heave and, in roll, GZ = sin φ·(GM + ½·BM·tan²φ): the relative rise of the roll frequency
//! at amplitude a is (3/8)·ε·a² with ε = (BM/2 − GM/6)/GM = 2.06, i.e. 2.5·10⁻⁴ at 1° and
//! 9.4·10⁻⁴ at 2° — the physics bound behind the tolerances below. In pitch the restoring's 40
//! sections (midpoint rule) give ∫x²·b dx short by 1/n² = 6.25·10⁻⁴, C55 −0.06 % and the pitch
//! period +0.03 %. RK4 at Δt = 0.05 s adds a relative frequency error (ωΔt)⁴/120 < 10⁻⁷, the
//! parabolic peak refinement of `damping::decay::find_peaks` far less than that on amplitudes.

use crate::barge;

use paroll::assessment::PreparedCondition;
use paroll::damping::decay::{Peak, find_peaks};
use paroll::ship::{Condition, Ship};
use paroll::timedomain::loads::{Load, Slot, Stage};
use paroll::timedomain::model::ModelOptions;
use paroll::timedomain::restoring::SectionRestoring;
use paroll::timedomain::simulate::{Record, SimulationOptions};
use paroll::units::{G, RHO_SEA};
use paroll::waves::{EncounterComponent, EncounterField};
use std::f64::consts::PI;
use std::path::Path;

const L: f64 = 100.0;
const B: f64 = 20.0;
const D: f64 = 10.0;
const T: f64 = 5.0;
const GM: f64 = 1.5;
const KXX: f64 = 8.0;
const KYY: f64 = 0.25 * L;
const DT: f64 = 0.05;

/// Closed-form mass and restoring of the barge: (Δ kg, C33 N/m, C44 N·m/rad, C55 N·m/rad).
fn closed_form() -> (f64, f64, f64, f64) {
    closed_form_gm(GM)
}

/// [`closed_form`] for the barge with GM `gm` (m).
fn closed_form_gm(gm: f64) -> (f64, f64, f64, f64) {
    let mass = RHO_SEA * L * B * T;
    let kg = 0.5 * T + B * B / (12.0 * T) - gm;
    let gml = 0.5 * T + L * L / (12.0 * T) - kg;
    (mass, RHO_SEA * G * L * B, mass * G * gm, mass * G * gml)
}

fn toml_matrix(m: [[f64; 3]; 3]) -> String {
    let row = |r: [f64; 3]| format!("[{:e}, {:e}, {:e}]", r[0], r[1], r[2]);
    format!("[{}, {}, {}]", row(m[0]), row(m[1]), row(m[2]))
}

/// The barge's ship file with `[hydrodynamics] model = "given"` and these matrices.
fn given_barge(
    dir: &Path,
    a: [[f64; 3]; 3],
    b_lin: [[f64; 3]; 3],
    b_quad: [[f64; 3]; 3],
) -> (Ship, Condition) {
    given_barge_gm(dir, GM, a, b_lin, b_quad)
}

/// [`given_barge`] with GM `gm` (m).
fn given_barge_gm(
    dir: &Path,
    gm: f64,
    a: [[f64; 3]; 3],
    b_lin: [[f64; 3]; 3],
    b_quad: [[f64; 3]; 3],
) -> (Ship, Condition) {
    barge::box_barge(dir, L, B, D, T, gm, KXX);
    let p = dir.join("barge.toml");
    let mut text = std::fs::read_to_string(&p).unwrap();
    text += &format!(
        "[hydrodynamics]\nmodel = \"given\"\nsource = \"test coefficients\"\ndraft_m = {T}\n\
         added_mass = {}\ndamping_linear = {}\ndamping_quadratic = {}\n",
        toml_matrix(a),
        toml_matrix(b_lin),
        toml_matrix(b_quad)
    );
    std::fs::write(&p, text).unwrap();
    let ship = Ship::load(&p).unwrap();
    let cond = ship.conditions().unwrap()[0].clone();
    (ship, cond)
}

fn diag(a: [f64; 3]) -> [[f64; 3]; 3] {
    [[a[0], 0.0, 0.0], [0.0, a[1], 0.0], [0.0, 0.0, a[2]]]
}

/// A calm sea (the runs have Hs 0): any field will do.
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
        beta_rad: PI,
        speed_ms: 0.0,
    }
}

/// A short push: the generalised force `force` (N, N·m, N·m) while t < `until_s`, nothing
/// after (the decay that follows is free).
struct Kick {
    force: [f64; 3],
    until_s: f64,
}

impl Load for Kick {
    fn eval(&self, stage: &Stage<'_>, _slot: Slot, _dy: &mut [f64], force: &mut [f64]) {
        if stage.t_s < self.until_s {
            for (f, k) in force.iter_mut().zip(self.force) {
                *f += k;
            }
        }
    }
}

fn options(duration_s: f64, heel_deg: f64) -> SimulationOptions {
    SimulationOptions {
        dt_s: DT,
        duration_s,
        ramp_s: 0.0,
        initial_heel_rad: heel_deg.to_radians(),
        ..SimulationOptions::default()
    }
}

/// Runs a calm-water decay of `ship` through the prepared path: from the initial heel
/// `heel_deg`, and with the push `kick` if given.
fn decay(
    ship: &Ship,
    cond: &Condition,
    speed_kn: f64,
    duration_s: f64,
    heel_deg: f64,
    kick: Option<Kick>,
) -> Record {
    let rest = SectionRestoring::new(&ship.hull, 40, ship.rho()).unwrap();
    let prep =
        PreparedCondition::new(ship, cond, &rest, &[speed_kn], &ModelOptions::default()).unwrap();
    let opts = options(duration_s, heel_deg);
    let mut input = prep.wave_input(&calm(), 0, DT).unwrap();
    let sim = prep.simulators().unwrap().into_iter().next().unwrap();
    match kick {
        Some(k) => sim
            .with_load(k)
            .unwrap()
            .run(&mut input, 0.0, &opts)
            .unwrap(),
        None => sim.run(&mut input, 0.0, &opts).unwrap(),
    }
}

/// The extrema of `x` (one per half cycle) after `t_from_s`, as (time, |amplitude|).
fn peaks(rec: &Record, x: &[f64], t_from_s: f64) -> Vec<Peak> {
    let t: Vec<f64> = (0..x.len()).map(|i| i as f64 * rec.dt_s).collect();
    let amax = x.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    find_peaks(&t, x, 0.0, 1e-6 * amax)
        .into_iter()
        .filter(|p| p.time_s > t_from_s)
        .map(|p| Peak {
            time_s: p.time_s,
            roll_rad: p.roll_rad.abs(),
        })
        .collect()
}

/// Damped period (mean spacing of the extrema × 2) and mean logarithmic decrement per full
/// cycle (2 × the mean ln of successive half-cycle amplitudes) of a linear decay.
fn period_and_decrement(p: &[Peak]) -> (f64, f64) {
    let n = p.len();
    assert!(n >= 6, "{n} extrema");
    let td = 2.0 * (p[n - 1].time_s - p[0].time_s) / (n - 1) as f64;
    let delta = 2.0 * (p[0].roll_rad / p[n - 1].roll_rad).ln() / (n - 1) as f64;
    (td, delta)
}

/// Roll: T = 2π·√((Ixx + A44)/(Δg·GM)) and, with linear B44, the logarithmic decrement
/// δ = 2πζ/√(1 − ζ²), ζ = B44/(2√((Ixx + A44)·C44)); the damped period T/√(1 − ζ²). The given
/// B44 is the whole roll damping (the ship file's `[roll_damping]` and Sec 1 [3.2.5] are not
/// added). Heave and pitch likewise after a short push, with A33, B33 and A55, B55.
/// Tolerances: the period within 0.1 % (4× the Duffing rise 2.5·10⁻⁴ of a 1° roll, 3× the
/// +0.03 % of the 40-section pitch restoring; heave is exactly linear for a box), δ within
/// 0.5 % (the amplitude dependence of the wall-sided restoring changes the energy per cycle by
/// O(ε·a²) ≈ 0.1 % at 1°; ζ is √(C55) off by the same 0.03 % in pitch).
#[test]
fn linear_decays_have_the_period_and_decrement_of_the_given_coefficients() {
    let (mass, c33, c44, c55) = closed_form();
    let (i44, i55) = (mass * KXX * KXX, mass * KYY * KYY);
    let a = [0.8 * mass, 0.25 * i44, 0.9 * i55];
    let zeta = [0.10, 0.05, 0.08];
    let c = [c33, c44, c55];
    let m = [mass, i44, i55];
    let b: Vec<f64> = (0..3)
        .map(|k| 2.0 * zeta[k] * ((m[k] + a[k]) * c[k]).sqrt())
        .collect();
    let dir = tempfile::tempdir().unwrap();
    let (ship, cond) = given_barge(
        dir.path(),
        diag(a),
        diag([b[0], b[1], b[2]]),
        diag([0.0; 3]),
    );
    assert!((cond.displacement_t * 1000.0 / mass - 1.0).abs() < 1e-9);

    // The model: no strip theory, A in A∞, no filters, zero diffraction, no viscous roll.
    let rest = SectionRestoring::new(&ship.hull, 40, ship.rho()).unwrap();
    let prep = PreparedCondition::new(&ship, &cond, &rest, &[0.0, 10.0], &ModelOptions::default())
        .unwrap();
    for v in 0..2 {
        let model = prep.model(v);
        assert!(model.filters.is_empty() && model.section_solutions.is_empty());
        assert_eq!(model.hydrodynamics.model.key(), "given");
        assert!(
            model
                .hydrodynamics
                .description
                .contains("test coefficients")
        );
        assert_eq!(model.roll_damping.b1_nms + model.roll_damping.b2_nms2, 0.0);
        for (k, ak) in a.iter().enumerate() {
            assert_eq!(model.added_mass_inf[(k, k)], *ak);
        }
        for mu in [0.0, 0.5 * PI, PI] {
            assert!(model.diffraction(0.6, mu).iter().all(|f| f.norm() == 0.0));
        }
    }
    // No radiation or speed-term states at 10 kn either: the layout is the body's 6 states.
    assert!(prep.simulators().unwrap().iter().all(|s| s.n_states() == 6));

    let names = ["heave", "roll", "pitch"];
    for k in 0..3 {
        let tn = 2.0 * PI * ((m[k] + a[k]) / c[k]).sqrt();
        let td_expected = tn / (1.0 - zeta[k] * zeta[k]).sqrt();
        let delta_expected = 2.0 * PI * zeta[k] / (1.0 - zeta[k] * zeta[k]).sqrt();
        let cycles = 6.0;
        let rec = match k {
            1 => decay(&ship, &cond, 0.0, cycles * td_expected, 1.0, None),
            _ => {
                // A push of 0.2 s giving about 1 cm/s of heave or 10⁻³ rad/s of pitch.
                let mut force = [0.0; 3];
                force[k] = [0.01, 0.0, 1e-3][k] * (m[k] + a[k]) / 0.2;
                let kick = Kick {
                    force,
                    until_s: 0.2,
                };
                decay(&ship, &cond, 0.0, cycles * td_expected, 0.0, Some(kick))
            }
        };
        let x = [&rec.heave_m, &rec.roll_rad, &rec.pitch_rad][k];
        // Roll: the release at t = 0 is the first extremum, taken raw; skip it.
        let p = peaks(&rec, x, if k == 1 { 1.0 } else { 0.2 });
        let (td, delta) = period_and_decrement(&p);
        println!(
            "{}: damped period {td:.4} s (expected {td_expected:.4} s, {:+.4} %), decrement \
             {delta:.5} (expected {delta_expected:.5}, {:+.3} %) over {} extrema",
            names[k],
            100.0 * (td / td_expected - 1.0),
            100.0 * (delta / delta_expected - 1.0),
            p.len()
        );
        assert!(
            (td / td_expected - 1.0).abs() < 1e-3,
            "{}: period {td} s vs {td_expected} s",
            names[k]
        );
        assert!(
            (delta / delta_expected - 1.0).abs() < 5e-3,
            "{}: decrement {delta} vs {delta_expected}",
            names[k]
        );
    }
}

/// The half-cycle amplitude a₁ after a₀ of x'' + p2·ẋ|ẋ| + ω²x = 0 (pure quadratic damping,
/// linear spring), exactly: within a half cycle ẋ keeps its sign, so u = ẋ² obeys the linear
/// du/dx = −2p2·u − 2ω²x, whose solution through u(−a₀) = 0 = u(a₁) gives
/// (1 − s₁)·e^{s₁} = (1 + s₀)·e^{−s₀}, s = 2p2·a, whatever ω. Solved by bisection
/// ((1 − s)e^s decreases for s > 0).
fn next_amplitude(a0: f64, p2: f64) -> f64 {
    let f = |s: f64| (1.0 - s) * s.exp();
    let target = (1.0 + 2.0 * p2 * a0) * (-2.0 * p2 * a0).exp();
    let (mut lo, mut hi) = (0.0, 2.0 * p2 * a0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi) / (2.0 * p2)
}

/// Roll with quadratic damping only, B2 = p2·(Ixx + A44) with p2 = 1 /rad, from 2°: every
/// half-cycle decrement is the one of the exact relation of [`next_amplitude`]. Its first-order
/// form is the equivalent linearisation: B_eq = (8/(3π))·B2·ω·φa dissipates the same energy per
/// cycle, so Δφ per cycle = 2π·ζ_eq·φa = (8/3)·p2·φa² (per half cycle (4/3)·p2·φm², Froude's
/// decrement curve of `damping::decay`), i.e. 1/φ grows by (8/3)·p2 per cycle.
///
/// G is put on the waterline (KG = T, GM = T/2 + B²/12T − T): a wall-sided box heeled about a
/// point of its waterplane keeps its displacement exactly, so the heel forces no heave (with G
/// above the waterline the heeled hull rises by (KG − T)·(1 − cos φ), forcing heave at twice
/// the roll frequency, whose damping then drains the roll: +0.3 % on the decrement at 1.5°
/// with G 2.7 m above). The roll spring is then GZ = sin φ·(GM + ½·BM·tan²φ) with
/// ε = (BM/2 − GM/6)/GM = 0.63: the energy dissipated per half cycle changes by
/// −0.4·ε·a² = −0.03 % at 2°. Tolerances: each half-cycle decrement within 0.1 % of the exact
/// relation (3× that spring bound); the first-order form within 0.75·(Δφ/φm)² + 0.1 % (its own
/// truncation: (4/3)·p2·(φm² + 3Δφ²/4) is exact to O(p2²·a³)).
#[test]
fn quadratic_roll_damping_decays_as_its_exact_decrement_relation() {
    let gm = 0.5 * T + B * B / (12.0 * T) - T;
    let (mass, c33, c44, c55) = closed_form_gm(gm);
    let i44 = mass * KXX * KXX;
    let a44 = 0.25 * i44;
    let p2 = 1.0;
    let b2 = p2 * (i44 + a44);
    let dir = tempfile::tempdir().unwrap();
    let (m33, m55) = (1.8 * mass, 1.9 * mass * KYY * KYY);
    let (ship, cond) = given_barge_gm(
        dir.path(),
        gm,
        diag([0.8 * mass, a44, 0.9 * mass * KYY * KYY]),
        diag([0.2 * (m33 * c33).sqrt(), 0.0, 0.2 * (m55 * c55).sqrt()]),
        diag([0.0, b2, 0.0]),
    );
    assert!(
        (cond.kg_corrected_m / T - 1.0).abs() < 1e-9,
        "KG {}",
        cond.kg_corrected_m
    );
    let tn = 2.0 * PI * ((i44 + a44) / c44).sqrt();
    let rec = decay(&ship, &cond, 0.0, 8.0 * tn, 2.0, None);
    let p = peaks(&rec, &rec.roll_rad, 1.0);
    assert!(p.len() >= 10, "{} extrema", p.len());
    let mut a_prev = 2f64.to_radians();
    let mut worst_exact = 0.0f64;
    let mut worst_first = 0.0f64;
    for q in &p {
        let a1 = q.roll_rad;
        let exact = a_prev - next_amplitude(a_prev, p2);
        let measured = a_prev - a1;
        let phim = 0.5 * (a_prev + a1);
        let first = 4.0 / 3.0 * p2 * phim * phim;
        let e_exact = measured / exact - 1.0;
        let e_first = measured / first - 1.0;
        let bound_first = 0.75 * (measured / phim).powi(2) + 1e-3;
        assert!(
            e_exact.abs() < 1e-3,
            "half cycle from {:.4}°: decrement {:.5}° vs exact {:.5}°",
            a_prev.to_degrees(),
            measured.to_degrees(),
            exact.to_degrees()
        );
        assert!(
            e_first.abs() < bound_first,
            "half cycle from {:.4}°: decrement {:.5}° vs first-order {:.5}°",
            a_prev.to_degrees(),
            measured.to_degrees(),
            first.to_degrees()
        );
        worst_exact = worst_exact.max(e_exact.abs());
        worst_first = worst_first.max(e_first.abs());
        a_prev = a1;
    }
    println!(
        "quadratic roll damping, {} half cycles from 2° to {:.3}°: worst decrement error {:.3} % \
         (exact relation), {:.3} % (first order (4/3)·p2·φm²)",
        p.len(),
        a_prev.to_degrees(),
        100.0 * worst_exact,
        100.0 * worst_first
    );
}

/// Heave–pitch coupling A35 = A53 enters: the undamped 2-DOF problem
/// det(C − ω²(M + A)) = 0 with C = diag(C33, C55) (G above the centre of flotation: C35 = 0)
/// and M + A = [[Δ + A33, A35], [A35, Iyy + A55]] has two modes; a push along (M + A)·v of the
/// pitch-like mode v excites that mode only (modal orthogonality), so heave and pitch oscillate
/// together at its period with the ratio of v. Periods within 0.1 % (linear at these
/// amplitudes; 3× the +0.03 % of the 40-section pitch restoring), the heave/pitch amplitude
/// ratio within 0.5 % (peaks of the two records at different instants, the same C55 offset),
/// and the coupling shifts the period by far more than that from the uncoupled
/// pitch period 2π·√((Iyy + A55)/C55).
#[test]
fn heave_pitch_coupling_gives_the_two_dof_eigenperiod() {
    let (mass, c33, _, c55) = closed_form();
    let i55 = mass * KYY * KYY;
    let (a33, a55) = (0.8 * mass, 0.9 * i55);
    let a35 = 0.6 * (a33 * a55).sqrt();
    let mut a = diag([a33, 0.25 * mass * KXX * KXX, a55]);
    a[0][2] = a35;
    a[2][0] = a35;
    let dir = tempfile::tempdir().unwrap();
    let (ship, cond) = given_barge(dir.path(), a, diag([0.0; 3]), diag([0.0; 3]));
    // 2-DOF eigenproblem: (m11·m22 − m12²)·λ² − (c1·m22 + c2·m11)·λ + c1·c2 = 0, λ = ω².
    let (m11, m12, m22) = (mass + a33, a35, i55 + a55);
    let (qa, qb, qc) = (m11 * m22 - m12 * m12, -(c33 * m22 + c55 * m11), c33 * c55);
    let disc = (qb * qb - 4.0 * qa * qc).sqrt();
    let lambdas = [(-qb - disc) / (2.0 * qa), (-qb + disc) / (2.0 * qa)];
    let uncoupled_pitch = 2.0 * PI * (m22 / c55).sqrt();
    for (i, lambda) in lambdas.iter().enumerate() {
        let period = 2.0 * PI / lambda.sqrt();
        // Mode (ζ, θ) = (λ·m12, c1 − λ·m11) from the first row of (C − λM)·v = 0.
        let v = [lambda * m12, c33 - lambda * m11];
        let scale = 1e-3 / v[1].abs().max(1e-30); // 10⁻³ rad/s of pitch
        let vel = [v[0] * scale, v[1] * scale];
        let until = 0.2;
        let force = [
            (m11 * vel[0] + m12 * vel[1]) / until,
            0.0,
            (m12 * vel[0] + m22 * vel[1]) / until,
        ];
        let rec = decay(
            &ship,
            &cond,
            0.0,
            8.0 * period,
            0.0,
            Some(Kick {
                force,
                until_s: until,
            }),
        );
        let ph = peaks(&rec, &rec.pitch_rad, until);
        let hv = peaks(&rec, &rec.heave_m, until);
        let (tp, _) = period_and_decrement(&ph);
        let (th, _) = period_and_decrement(&hv);
        let ratio = hv[1].roll_rad / ph[1].roll_rad;
        let ratio_expected = (v[0] / v[1]).abs();
        println!(
            "mode {i}: period pitch {tp:.4} s, heave {th:.4} s, 2-DOF {period:.4} s \
             ({:+.4} %); uncoupled pitch {uncoupled_pitch:.4} s; heave/pitch amplitude \
             {ratio:.4} m/rad vs mode {ratio_expected:.4}",
            100.0 * (tp / period - 1.0)
        );
        assert!((tp / period - 1.0).abs() < 1e-3, "pitch {tp} vs {period}");
        assert!((th / period - 1.0).abs() < 1e-3, "heave {th} vs {period}");
        assert!(
            (ratio / ratio_expected - 1.0).abs() < 5e-3,
            "{ratio} vs {ratio_expected}"
        );
    }
    // The pitch-like mode (the one nearer the uncoupled pitch period) moved by > 1 %.
    let near = lambdas
        .iter()
        .map(|l| 2.0 * PI / l.sqrt())
        .min_by(|x, y| {
            (x - uncoupled_pitch)
                .abs()
                .total_cmp(&(y - uncoupled_pitch).abs())
        })
        .unwrap();
    assert!(
        (near / uncoupled_pitch - 1.0).abs() > 0.01,
        "{near} vs {uncoupled_pitch}"
    );
}

/// The roll period given as the booklet's Tθ without kxx sets kxx from the given A44 in closed
/// form, kxx = √((C44/ω² − A44)/Δ), and a Tθ the added inertia alone exceeds is refused naming
/// the condition and the key.
#[test]
fn booklet_roll_period_calibrates_kxx_with_the_given_a44() {
    let (mass, _, c44, _) = closed_form();
    let a44 = 0.25 * mass * KXX * KXX;
    let dir = tempfile::tempdir().unwrap();
    let (mut ship, _) = given_barge(
        dir.path(),
        diag([0.8 * mass, a44, 0.9 * mass * KYY * KYY]),
        diag([0.0; 3]),
        diag([0.0; 3]),
    );
    ship.file.loading[0].kxx_m = None;
    ship.file.loading[0].roll_period_s = Some(15.0);
    let cond = ship.conditions().unwrap()[0].clone();
    let model =
        paroll::timedomain::model::MotionModel::build(&ship, &cond, 0.0, &ModelOptions::default())
            .unwrap();
    let w = 2.0 * PI / 15.0;
    let kxx = ((c44 / (w * w) - a44) / mass).sqrt();
    let ri = &model.roll_inertia;
    assert!((ri.kxx_m / kxx - 1.0).abs() < 1e-9, "{} vs {kxx}", ri.kxx_m);
    assert!((2.0 * PI / model.natural_roll_rad_s / 15.0 - 1.0).abs() < 1e-9);
    ship.file.loading[0].roll_period_s = Some(2.0);
    let cond = ship.conditions().unwrap()[0].clone();
    let err =
        paroll::timedomain::model::MotionModel::build(&ship, &cond, 0.0, &ModelOptions::default())
            .unwrap_err()
            .to_string();
    assert!(
        err.contains("barge") && err.contains("roll_period_s") && err.contains("added_mass[1][1]"),
        "{err}"
    );
}

fn paroll(args: &[&str]) -> std::process::Output {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_paroll"))
        .args(args)
        .output()
        .expect("paroll runs");
    assert!(
        o.status.success(),
        "paroll {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// The commands say which hydrodynamics they used: `paroll simulate` (text and JSON), and a
/// database built with given coefficients records them in its header (`options.hydrodynamics`,
/// shown by `paroll db info`), with a build warning — it cannot be taken for a strip-theory one.
#[test]
fn simulate_and_the_database_header_name_the_given_hydrodynamics() {
    let (mass, c33, c44, c55) = closed_form();
    let (i44, i55) = (mass * KXX * KXX, mass * KYY * KYY);
    let dir = tempfile::tempdir().unwrap();
    let b = |m: f64, c: f64| 0.2 * (m * c).sqrt();
    given_barge(
        dir.path(),
        diag([0.8 * mass, 0.25 * i44, 0.9 * i55]),
        diag([b(1.8 * mass, c33), b(1.25 * i44, c44), b(1.9 * i55, c55)]),
        diag([0.0; 3]),
    );
    let ship = dir.path().join("barge.toml");
    let ship = ship.to_str().unwrap();
    let sim = [
        "simulate",
        "--ship",
        ship,
        "--hs-m",
        "2",
        "--tz-s",
        "8",
        "--duration-s",
        "60",
    ];
    let text = String::from_utf8(paroll(&sim).stdout).unwrap();
    assert!(
        text.contains("hydrodynamics: given coefficients of [hydrodynamics] (test coefficients)"),
        "{text}"
    );
    let json: serde_json::Value =
        serde_json::from_slice(&paroll(&[&["--json"], &sim[..]].concat()).stdout).unwrap();
    assert_eq!(json["hydrodynamics"]["model"], "given");
    assert_eq!(
        json["hydrodynamics"]["given"]["added_mass"][0][0],
        0.8 * mass
    );

    let db = dir.path().join("given.prdb");
    let db = db.to_str().unwrap();
    let o = paroll(&[
        "build-db",
        "--ship",
        ship,
        "--condition",
        "barge",
        "--tz-s",
        "8",
        "--hs-m",
        "2",
        "--heading-step-deg",
        "90",
        "--speed-step-kn",
        "10",
        "--max-speed-kn",
        "10",
        "--realizations",
        "1",
        "--duration-s",
        "60",
        "--quiet",
        "--out",
        db,
    ]);
    let log = String::from_utf8_lossy(&o.stdout).to_string() + &String::from_utf8_lossy(&o.stderr);
    assert!(log.contains("hydrodynamics.model = \"given\""), "{log}");
    let info = String::from_utf8(paroll(&["db", "info", db]).stdout).unwrap();
    assert!(info.contains("hydrodynamics: given coefficients"), "{info}");
    let json: serde_json::Value =
        serde_json::from_slice(&paroll(&["--json", "db", "info", db]).stdout).unwrap();
    let h = &json["header"]["options"]["hydrodynamics"];
    assert_eq!(h["model"], "given", "{h}");
    assert_eq!(h["given"]["source"], "test coefficients", "{h}");
}

/// A given damping whose decay the explicit step cannot follow (an overdamped heave with
/// B33/(Δ + A33) = 20 /s: RK4 needs Δt ≤ 2.5/20 s) is refused before the run, not integrated
/// into a divergence.
#[test]
fn a_step_too_large_for_the_given_damping_is_refused() {
    let (mass, ..) = closed_form();
    let dir = tempfile::tempdir().unwrap();
    let a33 = 0.8 * mass;
    let (ship, cond) = given_barge(
        dir.path(),
        diag([a33, 0.25 * mass * KXX * KXX, 0.9 * mass * KYY * KYY]),
        diag([20.0 * (mass + a33), 0.0, 0.0]),
        diag([0.0; 3]),
    );
    let rest = SectionRestoring::new(&ship.hull, 40, ship.rho()).unwrap();
    let prep =
        PreparedCondition::new(&ship, &cond, &rest, &[0.0], &ModelOptions::default()).unwrap();
    let sim = prep.simulators().unwrap().into_iter().next().unwrap();
    assert!(
        (sim.max_dt_s() - 2.5 / 20.0).abs() < 1e-9,
        "{}",
        sim.max_dt_s()
    );
    let opts = SimulationOptions {
        dt_s: 0.25,
        ..options(60.0, 1.0)
    };
    let mut input = prep.wave_input(&calm(), 0, 0.25).unwrap();
    let err = sim.run(&mut input, 0.0, &opts).unwrap_err().to_string();
    assert!(
        err.contains("stability limit") && err.contains("given damping"),
        "{err}"
    );
}
