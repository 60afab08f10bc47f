//! Parametric roll onset (App 1 [3.1.1]) by bisection on the time-domain solver against the
//! damped Mathieu limit with the GM variation in closed form, on a barge built so that the
//! limit is a clean first-order one.
//!
//! Why not a box: a wall-sided hull has no first-order GM change on a wave (the waterplane does
//! not change with immersion, and the sinkage keeps the volume), so the GM of a box barge with
//! the crest amidships equals that with the trough amidships (`gm_on_wave`: 0.50004 m both for
//! a 100 × 20 m barge of GM 0.5 m in 3 m waves of 70–225 m); its GM varies at twice the
//! encounter frequency only, and there is no principal resonance at Te = Tφ/2.
//!
//! The barge here is wall-sided at its ends and flared (half-breadth B/2 + s·(z − T), s = 0.5)
//! over the middle λ/2, with L = 2λ: its calm waterline is uniform, so the Froude-Krylov heave
//! force and the quasi-static sinkage vanish for every crest position (∫η dx = 0 over 2λ), and
//! pitch does not change the immersion of the flared part on average (it is symmetric about
//! midship): the heave and pitch dynamics drop out of the GM variation to first order, which is
//! then δGM = δI/∇ with δI = ∫2y²·s·η dx over the flared part — a closed form.

use paroll::damping::LinearQuadratic;
use paroll::hydrodynamics::strip::StripOptions;
use paroll::ship::{Condition, Ship};
use paroll::timedomain::input::WaveInput;
use paroll::timedomain::model::{ModelOptions, MotionModel, RollDampingChoice};
use paroll::timedomain::restoring::SectionRestoring;
use paroll::timedomain::simulate::{Record, SimulationOptions, Simulator};
use paroll::units::G;
use paroll::waves::{EncounterComponent, EncounterField};
use std::f64::consts::PI;
use std::path::Path;

/// Length, breadth, depth, draft (m), flare ds/dz of the middle part, and the wave length λ
/// (m) the barge is made for (L = 2λ).
const L: f64 = 120.0;
const B: f64 = 20.0;
const D: f64 = 10.0;
const T: f64 = 5.0;
const FLARE: f64 = 0.5;
const LAMBDA: f64 = 0.5 * L;

/// The barge as a ship file (offsets): box sections at the ends, flared ones over the middle
/// λ/2, 0.5 m transitions; its natural roll period is the booklet's `roll_period_s`, twice the
/// period of waves of length λ (deep water), so that ωe = 2ωφ at zero speed meets λ.
fn flared_barge(dir: &Path) -> (Ship, Condition) {
    let (x1, x2) = (0.5 * L - 0.25 * LAMBDA, 0.5 * L + 0.25 * LAMBDA);
    let boxed = |x: f64| format!("{x},0,0\n{x},{},0\n{x},{},{D}\n", 0.5 * B, 0.5 * B);
    let flared = |x: f64| {
        format!(
            "{x},0,0\n{x},{},0\n{x},{},{D}\n",
            0.5 * B - FLARE * T,
            0.5 * B + FLARE * (D - T)
        )
    };
    let mut csv = String::from("x_m,y_m,z_m\n");
    csv += &boxed(0.0);
    csv += &boxed(x1 - 0.5);
    csv += &flared(x1);
    csv += &flared(x2);
    csv += &boxed(x2 + 0.5);
    csv += &boxed(L);
    std::fs::write(dir.join("barge.csv"), csv).unwrap();
    let wave_period = (2.0 * PI * LAMBDA / G).sqrt();
    let toml = format!(
        r#"[ship]
name = "barge flared amidships"
[particulars]
rule_length_m = {L}
lpp_m = {L}
breadth_m = {b_max}
depth_m = {D}
full_load_draft_m = {T}
service_speed_kn = 10.0
[hull]
format = "offsets"
file = "barge.csv"
columns = {{ x = "x_m", y = "y_m", z = "z_m" }}
[[loading]]
name = "barge"
draft_m = {T}
gm_m = 2.0
roll_period_s = {tr}
kyy_m = {kyy}
"#,
        // B at the widest point below the deck (the flare), as the hull check allows.
        b_max = B + 2.0 * FLARE * (D - T),
        tr = 2.0 * wave_period,
        kyy = 0.25 * L
    );
    let p = dir.join("barge.toml");
    std::fs::write(&p, toml).unwrap();
    let ship = Ship::load(&p).unwrap();
    let cond = ship.conditions().unwrap()[0].clone();
    (ship, cond)
}

fn options(b1: f64) -> ModelOptions {
    ModelOptions {
        strips: StripOptions {
            n_strips: 21,
            n_panels: 20,
            lid: true,
        },
        radiation_omegas: (0.1, 3.0, 40),
        roll_damping: RollDampingChoice::Given(LinearQuadratic {
            b1_nms: b1,
            b2_nms2: 0.0,
        }),
        ..ModelOptions::default()
    }
}

/// A regular head wave of amplitude 1 m (scaled by the run's "Hs", here the amplitude).
fn head_wave(omega: f64) -> EncounterField {
    let k = omega * omega / G;
    EncounterField {
        components: vec![EncounterComponent {
            amplitude_m: 1.0,
            omega,
            omega_e: omega,
            k,
            kx: -k,
            ky: 0.0,
            phase_rad: 0.0,
        }],
        beta_rad: PI,
        speed_ms: 0.0,
    }
}

fn up_crossings(x: &[f64], dt: f64) -> Vec<f64> {
    (1..x.len())
        .filter(|&i| x[i - 1] < 0.0 && x[i] >= 0.0)
        .map(|i| (i as f64 - 1.0 + x[i - 1] / (x[i - 1] - x[i])) * dt)
        .collect()
}

/// Exponential rate of the envelope of `x` (sampled at `dt`, s) after `skip_s`, 1/s: the
/// least-squares slope of ln|x| at its peaks, each peak refined by the parabola through its
/// three samples (a sampled peak is up to (π·dt/T)²/2 low, 0.2 % here: too much for 5 %).
fn envelope_rate(x: &[f64], dt: f64, skip_s: f64) -> f64 {
    let a: Vec<f64> = x.iter().map(|v| v.abs()).collect();
    let skip = ((skip_s / dt) as usize).max(1);
    let pts: Vec<(f64, f64)> = (skip..a.len() - 1)
        .filter(|&i| a[i] > a[i - 1] && a[i] >= a[i + 1])
        .map(|i| {
            let (ym, y0, yp) = (a[i - 1], a[i], a[i + 1]);
            let den = ym - 2.0 * y0 + yp;
            let p = if den < 0.0 {
                0.5 * (ym - yp) / den
            } else {
                0.0
            };
            ((i as f64 + p) * dt, (y0 - 0.25 * (ym - yp) * p).ln())
        })
        .collect();
    let n = pts.len() as f64;
    let (mt, my) = pts
        .iter()
        .fold((0.0, 0.0), |(s, r), (t, y)| (s + t / n, r + y / n));
    let (sty, stt) = pts.iter().fold((0.0, 0.0), |(s, r), (t, y)| {
        (s + (t - mt) * (y - my), r + (t - mt) * (t - mt))
    });
    sty / stt
}

/// The damped Mathieu equation φ̈ + 2ζω₀φ̇ + ω₀²(1 + h·cos ωe t)φ = 0 is unstable at ωe = 2ω₀
/// when h > 4ζ (first order in h). h per metre of wave height in closed form (see the module
/// docs); ζ and ω₀ from the model's own free decay in calm water (20 cycles after the first
/// three), with 0.4 % of critical viscous damping on top of the small wave damping so that the
/// onset wave is low (0.48 m in 60 m waves) and the O(H²) detuning by the mean GM on the wave
/// stays below 0.1 % of ω₀. The time domain uses the hydrostatic wave pressure (no Smith
/// effect), as the closed form. Its onset wave height — bisection on the sign of the growth
/// rate of a 0.5° seed (least-squares slope of the log of the refined roll peaks over 30 roll
/// cycles) — is within 5 % of the Mathieu limit (measured +3.5 %).
#[test]
fn parametric_roll_onset_follows_the_damped_mathieu_limit() {
    let dir = tempfile::tempdir().unwrap();
    let (ship, cond) = flared_barge(dir.path());
    // A linear viscous damping of 0.4 % of critical on top of the (small) wave damping.
    let probe = MotionModel::build(&ship, &cond, 0.0, &options(0.0)).unwrap();
    let b1 = 2.0 * 0.004 * probe.restoring_linear[(1, 1)] / probe.natural_roll_rad_s;
    let model = MotionModel::build(&ship, &cond, 0.0, &options(b1)).unwrap();
    let rest = SectionRestoring::new(&ship.hull, 40, ship.rho()).unwrap();
    let sim = Simulator::new(&model, &rest, &ship.hull, &cond.pose).unwrap();
    let run = |omega: f64, amplitude: f64, opts: &SimulationOptions| -> Record {
        let mut input = WaveInput::new(&head_wave(omega), &model, &rest, &cond.pose, opts.dt_s)
            .unwrap()
            .hydrostatic_only();
        sim.run(&mut input, amplitude, opts).unwrap()
    };
    // ω0 and ζ from the free decay.
    let decay = run(
        1.0,
        0.0,
        &SimulationOptions {
            duration_s: 24.0 * cond.roll_period_s.unwrap(),
            ramp_s: 0.0,
            initial_heel_rad: 1f64.to_radians(),
            ..SimulationOptions::default()
        },
    );
    // After three cycles (the memory's transient), over 20.
    let skip_s = 3.0 * cond.roll_period_s.unwrap();
    let ups: Vec<f64> = up_crossings(&decay.roll_rad, decay.dt_s)
        .into_iter()
        .filter(|t| *t > skip_s)
        .collect();
    let wd = 2.0 * PI * (ups.len() - 1) as f64 / (ups[ups.len() - 1] - ups[0]);
    // ζ from the decay rate of the envelope, the same estimator as the growth below.
    let zeta_wd = -envelope_rate(&decay.roll_rad, decay.dt_s, skip_s) / wd;
    let zeta = zeta_wd / (1.0 + zeta_wd * zeta_wd).sqrt();
    let w0 = wd / (1.0 - zeta * zeta).sqrt();
    let omega = 2.0 * w0;
    let lambda = 2.0 * PI * G / (omega * omega);
    // The GM variation in closed form: immersing the flared part by η(x) widens its waterline
    // by 2s·η, the waterplane inertia I = ∫(2/3)·y³ dx grows by ∫2y²·s·η dx (y = B/2 at the
    // calm waterline), while the first-order change of ∇·KB cancels (a uniform calm waterline,
    // ∫η dx = 0 over 2λ: no sinkage, no trim). With the crest amidships,
    // ∫η dx over the flared part = (2a/k)·sin(k·λf/2) (λf its length): δGM = δI/∇ is the first
    // harmonic of GM over the crest position, h = δGM/GM.
    let k = omega * omega / G;
    let flared = 0.5 * LAMBDA;
    let h_per_m = 2.0 * (0.5 * B).powi(2) * FLARE * (2.0 * 0.5 / k) * (0.5 * k * flared).sin()
        / cond.volume_m3
        / cond.gm_m;
    let h_mathieu = 4.0 * zeta / h_per_m;
    // Growth rate of a 0.5° seed at wave height H, 1/s.
    let t_roll = 2.0 * PI / w0;
    let growth = |height: f64| {
        let rec = run(
            omega,
            0.5 * height,
            &SimulationOptions {
                duration_s: 35.0 * t_roll,
                ramp_s: 20.0,
                initial_heel_rad: 0.5f64.to_radians(),
                ..SimulationOptions::default()
            },
        );
        envelope_rate(&rec.roll_rad, rec.dt_s, 5.0 * t_roll)
    };
    let (mut lo, mut hi) = (0.5 * h_mathieu, 2.0 * h_mathieu);
    assert!(
        growth(lo) < 0.0 && growth(hi) > 0.0,
        "onset not within 0.5–2 × the Mathieu limit {h_mathieu:.3} m"
    );
    for _ in 0..9 {
        let mid = 0.5 * (lo + hi);
        if growth(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let h_onset = 0.5 * (lo + hi);
    assert!(
        (h_onset / h_mathieu - 1.0).abs() < 0.05,
        "onset H {h_onset:.3} m in the time domain vs {h_mathieu:.3} m of the damped Mathieu \
         limit (ζ {zeta:.4}, ω0 {w0:.4} rad/s, λ {lambda:.1} m)"
    );
}
