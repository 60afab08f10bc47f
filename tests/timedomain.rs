//! The time-domain solver (NR 667 Sec 1 [3.1], App 2 [3.2.3]) against independent references:
//! calm water (nothing moves), roll decay (the natural period of the linear model with added
//! inertia), small regular waves (the frequency-domain RAOs of the same strip theory: App 2
//! [3.2.2]'s linear reference) and parametric roll onset (the damped Mathieu stability limit
//! h = 4ζ, with the GM variation from the panel hydrostatics on a wave). S-175, coarse strip
//! model (21 strips, 20 panels) and short records to keep the tests fast.

use nalgebra::Complex;
use paroll::damping::LinearQuadratic;
use paroll::hydrodynamics::Dof;
use paroll::hydrodynamics::rao::{self, MassProperties, RaoRequest, RollDamping, Waterplane};
use paroll::hydrodynamics::strip::StripOptions;
use paroll::hydrostatics::{Wave, gm_on_wave};
use paroll::ship::{Condition, Ship};
use paroll::timedomain::input::WaveInput;
use paroll::timedomain::model::{ModelOptions, MotionModel, RollDampingChoice};
use paroll::timedomain::restoring::SectionRestoring;
use paroll::timedomain::simulate::{Record, SimulationOptions, Simulator};
use paroll::units::G;
use paroll::waves::{EncounterComponent, EncounterField};
use std::f64::consts::PI;
use std::path::Path;

fn s175() -> (Ship, Condition) {
    let ship = Ship::load(Path::new("config/s175.toml")).unwrap();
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
        radiation_omegas: (0.1, 2.5, 40),
        roll_damping: RollDampingChoice::Given(LinearQuadratic {
            b1_nms: b1,
            b2_nms2: 0.0,
        }),
        ..ModelOptions::default()
    }
}

/// A regular wave of amplitude 1 m (scaled by the run's "Hs", here the amplitude) of frequency
/// `omega` at heading `beta_deg`, zero speed.
fn regular(omega: f64, beta_deg: f64) -> EncounterField {
    let k = omega * omega / G;
    let (s, c) = beta_deg.to_radians().sin_cos();
    EncounterField {
        components: vec![EncounterComponent {
            amplitude_m: 1.0,
            omega,
            omega_e: omega,
            k,
            kx: k * c,
            ky: k * s,
            phase_rad: 0.0,
        }],
        beta_rad: beta_deg.to_radians(),
        speed_ms: 0.0,
    }
}

fn run(
    model: &MotionModel,
    ship: &Ship,
    cond: &Condition,
    field: &EncounterField,
    amplitude: f64,
    opts: &SimulationOptions,
    smith: bool,
) -> Record {
    let rest = SectionRestoring::new(&ship.hull, 40, ship.rho()).unwrap();
    let sim = Simulator::new(model, &rest, &ship.hull, &cond.pose).unwrap();
    let mut input = WaveInput::new(field, model, &rest, &cond.pose, opts.dt_s).unwrap();
    if !smith {
        input = input.hydrostatic_only();
    }
    sim.run(&mut input, amplitude, opts).unwrap()
}

fn up_crossings(x: &[f64], dt: f64) -> Vec<f64> {
    (1..x.len())
        .filter(|&i| x[i - 1] < 0.0 && x[i] >= 0.0)
        .map(|i| (i as f64 - 1.0 + x[i - 1] / (x[i - 1] - x[i])) * dt)
        .collect()
}

fn peaks(x: &[f64]) -> Vec<f64> {
    (1..x.len() - 1)
        .filter(|&i| x[i] > x[i - 1] && x[i] >= x[i + 1] && x[i] > 0.0)
        .map(|i| x[i])
        .collect()
}

/// Amplitude and phase (rad, of a·cos(ωt + ε)) of the steady part of `x` by least squares over
/// whole periods at the end of the record.
fn harmonic(x: &[f64], dt: f64, omega: f64, periods: f64) -> (f64, f64) {
    let n = (periods * 2.0 * PI / omega / dt).round() as usize;
    let start = x.len() - n;
    let (mut c, mut s) = (0.0, 0.0);
    for (i, v) in x[start..].iter().enumerate() {
        let t = (start + i) as f64 * dt;
        c += v * (omega * t).cos();
        s += v * (omega * t).sin();
    }
    let (a, b) = (2.0 * c / n as f64, 2.0 * s / n as f64);
    ((a * a + b * b).sqrt(), (-b).atan2(a))
}

/// Calm water, no initial heel: the model starts at its own equilibrium, so nothing moves.
#[test]
fn calm_water_stays_at_rest() {
    let (ship, cond) = s175();
    let model = MotionModel::build(&ship, &cond, 0.0, &options(0.0)).unwrap();
    let opts = SimulationOptions {
        duration_s: 100.0,
        ramp_s: 0.0,
        initial_heel_rad: 0.0,
        ..SimulationOptions::default()
    };
    let rec = run(&model, &ship, &cond, &regular(0.5, 180.0), 0.0, &opts, true);
    let amax = |v: &[f64]| v.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    assert!(amax(&rec.heave_m) < 1e-6, "heave {}", amax(&rec.heave_m));
    assert!(amax(&rec.roll_rad) < 1e-9 && amax(&rec.pitch_rad) < 1e-8);
}

/// Free roll decay from 3°: the period is the natural roll period of the linear model with the
/// added inertia A44(ω) (strip theory; `rao::natural_frequencies`) within 1.5 % — the restoring
/// here is the non-linear wetted-hull one (GZ at 3° is linear to < 0.5 %) and the added inertia
/// comes from A∞ plus the memory, so agreement checks both; and the decay per cycle matches the
/// damping ratio (B1 + B44(ω))/(2ω(I + A44(ω))) within 10 % (quadratic damping off).
#[test]
fn roll_decay_matches_the_linear_natural_period_and_damping() {
    let (ship, cond) = s175();
    let mp = MassProperties::of_condition(&cond);
    // A linear viscous damping of 3 % of critical at the natural frequency.
    let probe = MotionModel::build(&ship, &cond, 0.0, &options(0.0)).unwrap();
    let w0 = probe.natural_roll_rad_s;
    let c44 = probe.restoring_linear[(1, 1)];
    let b1 = 2.0 * 0.03 * c44 / w0;
    let model = MotionModel::build(&ship, &cond, 0.0, &options(b1)).unwrap();
    let opts = SimulationOptions {
        duration_s: 200.0,
        ramp_s: 0.0,
        initial_heel_rad: 3f64.to_radians(),
        ..SimulationOptions::default()
    };
    let rec = run(&model, &ship, &cond, &regular(0.5, 180.0), 0.0, &opts, true);
    let ups = up_crossings(&rec.roll_rad, rec.dt_s);
    let period = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64;
    let t0 = 2.0 * PI / w0;
    assert!(
        (period / t0 - 1.0).abs() < 0.015,
        "decay period {period:.3} s vs natural {t0:.3} s"
    );
    let pk = peaks(&rec.roll_rad);
    let decrement = (pk[0] / pk[4]).ln() / 4.0;
    let (a, b) = model.strips.assemble(
        &model
            .strips
            .solve_sections(paroll::hydrodynamics::sectional::Frequency::Finite(w0))
            .unwrap(),
        w0,
        0.0,
        &[Dof::Roll],
    );
    let i44 = mp.mass_kg * mp.radii_m[0].powi(2);
    let zeta = (b1 + b[(0, 0)]) / (2.0 * w0 * (i44 + a[(0, 0)]));
    let expected = 2.0 * PI * zeta / (1.0 - zeta * zeta).sqrt();
    assert!(
        (decrement / expected - 1.0).abs() < 0.10,
        "log decrement {decrement:.4} vs {expected:.4} (ζ {zeta:.4})"
    );
}

/// Small regular waves (amplitude 0.1 m, so the non-linear restoring is linear): the steady
/// heave and pitch in head seas and roll in beam seas equal the frequency-domain RAOs of the
/// same strip theory. Tolerance: the complex difference within 4 % of the RAO response, or of
/// the quasi-static response (a for heave, the wave slope k·a for pitch and roll) where the RAO
/// is near a cancellation — the sectional Froude-Krylov model takes the pressure decay as the
/// chord of e^{kz} over the draft (within (kT)²/8) where the RAO integrates e^{kz} on the
/// contour, and the state-space kernels carry their 1–2 % fit error (measured: heave 0.1–0.8 %,
/// pitch 1.6–3.1 %, roll 1.2 %; at the roll resonance amplitude 0.3 % and phase 3.9°).
#[test]
fn small_regular_waves_match_the_linear_raos() {
    let (ship, cond) = s175();
    let probe = MotionModel::build(&ship, &cond, 0.0, &options(0.0)).unwrap();
    let w0 = probe.natural_roll_rad_s;
    let b1 = 2.0 * 0.05 * probe.restoring_linear[(1, 1)] / w0;
    let model = MotionModel::build(&ship, &cond, 0.0, &options(b1)).unwrap();
    let mp = MassProperties::of_condition(&cond);
    let wp = Waterplane::of_strips(&model.strips);
    let nat = rao::natural_frequencies(&model.strips, &mp, &wp).unwrap();
    let damping = RollDamping::Viscous {
        b1_nms: b1,
        b2_nms2: 0.0,
        amplitude_rad: 0.1,
        source: "test".into(),
    };
    let dofs = [Dof::Heave, Dof::Roll, Dof::Pitch];
    let a = 0.1;
    for (omega, beta, checks) in [
        (0.5, 90.0, vec![(0, "heave"), (1, "roll")]),
        (0.25, 90.0, vec![(0, "heave"), (1, "roll")]),
        (0.55, 180.0, vec![(0usize, "heave"), (2, "pitch")]),
        (0.75, 180.0, vec![(0, "heave"), (2, "pitch")]),
        (w0, 90.0, vec![(1, "roll")]),
    ] {
        let req = RaoRequest {
            omegas: &[omega],
            heading_deg: beta,
            speed_ms: 0.0,
            dofs: &dofs,
        };
        let r = rao::solve(&model.strips, &mp, &wp, &nat, &req, &damping).unwrap();
        let p = &r.points[0];
        let periods = 6.0;
        let settle = if beta == 90.0 { 500.0 } else { 150.0 };
        let opts = SimulationOptions {
            dt_s: 0.1,
            duration_s: settle + periods * 2.0 * PI / omega,
            ramp_s: 30.0,
            initial_heel_rad: 0.0,
            ..SimulationOptions::default()
        };
        let rec = run(&model, &ship, &cond, &regular(omega, beta), a, &opts, true);
        for (dof, name) in checks {
            let x = match dof {
                0 => &rec.heave_m,
                1 => &rec.roll_rad,
                _ => &rec.pitch_rad,
            };
            let (amp, phase) = harmonic(x, rec.dt_s, omega, periods);
            // Record time 0 is the end of the ramp (absolute time `ramp_s`).
            let phase = phase - omega * opts.ramp_s;
            let lin = p.response[dof];
            // RAO phase in e^{iωt} with ζ = cos ωt at G: x = |X| cos(ωt + arg X); the
            // simulation's wave is cos(ωt − k·x_G·cos β) at G.
            let k = omega * omega / G;
            let xg = cond.cog_m()[0];
            let expected = lin * a * Complex::from_polar(1.0, -k * xg * beta.to_radians().cos());
            let got = Complex::from_polar(amp, phase);
            // Scale: the RAO itself, or the quasi-static response (a for heave, the wave slope
            // k·a for the angles) where the RAO is near a cancellation.
            let quasi_static = if dof == 0 { a } else { k * a };
            let err = (got - expected).norm() / expected.norm().max(quasi_static);
            let at_resonance = (omega - w0).abs() < 1e-12;
            if at_resonance {
                // At the roll resonance the phase turns by ~1/ζ per unit of relative frequency:
                // the 0.4 % between the two natural frequencies (decay test) is ~4° here.
                let ratio = amp / expected.norm();
                let dphi = ((phase - expected.arg() + PI).rem_euclid(2.0 * PI) - PI).to_degrees();
                assert!(
                    (ratio - 1.0).abs() < 0.04 && dphi.abs() < 6.0,
                    "{name} at resonance: amplitude ratio {ratio:.4}, phase {dphi:.1}°"
                );
                continue;
            }
            assert!(
                err < 0.04,
                "{name} ω {omega:.3} β {beta}: time domain {amp:.5} ∠{:.1}° vs RAO {:.5} ∠{:.1}° (error {:.1} %)",
                phase.to_degrees(),
                expected.norm(),
                expected.arg().to_degrees(),
                100.0 * err
            );
        }
    }
}

/// The strip model with the speed terms the time-domain model carries: STF without the
/// U²/ωe²·(A33(ωe) − A33∞) part of A55 and the U²/ωe²·B33(ωe) part of B55.
struct TimeDomainStf<'a>(&'a paroll::hydrodynamics::strip::StripModel);

impl rao::HydroSource for TimeDomainStf<'_> {
    fn describe(&self) -> String {
        "STF as in the time domain".into()
    }
    fn has_dof(&self, dof: Dof) -> bool {
        self.0.has_dof(dof)
    }
    fn radiation_for_natural(
        &self,
        omega_e: f64,
        dofs: &[Dof],
    ) -> Result<(nalgebra::DMatrix<f64>, nalgebra::DMatrix<f64>), paroll::hydrodynamics::HydroError>
    {
        self.0.radiation_for_natural(omega_e, dofs)
    }
    fn at(
        &self,
        omega: f64,
        omega_e: f64,
        heading_rad: f64,
        speed_ms: f64,
        dofs: &[Dof],
    ) -> Result<
        (
            nalgebra::DMatrix<f64>,
            nalgebra::DMatrix<f64>,
            paroll::hydrodynamics::excitation::ExcitationPoint,
        ),
        paroll::hydrodynamics::HydroError,
    > {
        use paroll::hydrodynamics::sectional::Frequency;
        let (mut a, mut b, ex) = self.0.at(omega, omega_e, heading_rad, speed_ms, dofs)?;
        let (a0, b0) = self.0.radiation_for_natural(omega_e, &[Dof::Heave])?;
        let sols = self.0.solve_sections(Frequency::Infinite)?;
        let (ainf, _) = self.0.assemble(&sols, f64::INFINITY, 0.0, &[Dof::Heave]);
        let (Some(i), u2) = (
            dofs.iter().position(|d| *d == Dof::Pitch),
            speed_ms * speed_ms / (omega_e * omega_e),
        ) else {
            return Ok((a, b, ex));
        };
        a[(i, i)] -= u2 * (a0[(0, 0)] - ainf[(0, 0)]);
        b[(i, i)] -= u2 * b0[(0, 0)];
        Ok((a, b, ex))
    }
}

/// At 20 kn (Fn 0.25) in small head waves, heave and pitch near the heave-pitch resonance at
/// speed and below it. The time-domain model carries the STF speed terms to first order in U
/// with the heave kernel, and U²·A33∞ (see `timedomain::model`); the U²/ωe² frequency-dependent
/// parts of A55 and B55 have no causal kernel and are left out. So the simulation is checked
/// against the frequency-domain solution of exactly those equations (6 %: as at zero speed plus
/// the speed terms' use of the K33 fit through ∫K33·x, its low-frequency part C·A⁻¹, which
/// carries more of the fit's error; measured 1.5–5.0 %), and the effect of the omitted terms is measured against full STF (3–11 % of the
/// RAO here, largest on pitch below the resonance; bound 12 %).
#[test]
fn small_head_waves_at_speed_match_the_linear_raos() {
    let (ship, cond) = s175();
    let u = paroll::units::kn_to_ms(20.0);
    let model = MotionModel::build(&ship, &cond, u, &options(0.0)).unwrap();
    let mp = MassProperties::of_condition(&cond);
    let wp = Waterplane::of_strips(&model.strips);
    let nat = rao::natural_frequencies(&model.strips, &mp, &wp).unwrap();
    let dofs = [Dof::Heave, Dof::Roll, Dof::Pitch];
    let damping = RollDamping::Ratio { ratio: 0.0 };
    let a = 0.1;
    for omega in [0.4, 0.5, 0.6] {
        let req = RaoRequest {
            omegas: &[omega],
            heading_deg: 180.0,
            speed_ms: u,
            dofs: &dofs,
        };
        let full = rao::solve(&model.strips, &mp, &wp, &nat, &req, &damping).unwrap();
        let td = TimeDomainStf(&model.strips);
        let r = rao::solve(&td, &mp, &wp, &nat, &req, &damping).unwrap();
        let p = &r.points[0];
        let we = p.omega_e_rad_s;
        let k = omega * omega / G;
        let mut field = regular(omega, 180.0);
        field.components[0].omega_e = we;
        field.speed_ms = u;
        let periods = 8.0;
        let opts = SimulationOptions {
            dt_s: 0.1,
            duration_s: 150.0 + periods * 2.0 * PI / we,
            ramp_s: 30.0,
            initial_heel_rad: 0.0,
            ..SimulationOptions::default()
        };
        let rec = run(&model, &ship, &cond, &field, a, &opts, true);
        for (dof, name, x) in [
            (0usize, "heave", &rec.heave_m),
            (2, "pitch", &rec.pitch_rad),
        ] {
            let (amp, phase) = harmonic(x, rec.dt_s, we, periods);
            let phase = phase - we * opts.ramp_s;
            let xg = cond.cog_m()[0];
            let expected = p.response[dof] * a * Complex::from_polar(1.0, k * xg);
            let got = Complex::from_polar(amp, phase);
            let err = (got - expected).norm() / expected.norm();
            let stf = full.points[0].response[dof] * a * Complex::from_polar(1.0, k * xg);
            let omitted = (stf - expected).norm() / stf.norm();
            assert!(
                err < 0.06,
                "{name} at 20 kn, ω {omega}: time domain vs its own linear equations {:.1} %",
                100.0 * err
            );
            assert!(
                omitted < 0.12,
                "{name} at 20 kn, ω {omega}: the omitted U² terms change the RAO by {:.1} %",
                100.0 * omitted
            );
        }
    }
}

/// Parametric roll onset in regular head seas at ωe = 2ωφ (App 1 [3.1.1]) against the damped
/// Mathieu equation φ̈ + 2ζω₀φ̇ + ω₀²(1 + h·cos ωe t)φ = 0, unstable when h > 4ζ: h from the
/// GM variation of the panel hydrostatics on the wave (`gm_on_wave`, crest vs trough amidships,
/// an independent code path), ζ from the model's own free decay. The simulation uses the same
/// hydrostatic wave pressure (no Smith effect) as `gm_on_wave`. At half the critical height the
/// seeded 1° roll dies out (below 0.5°); at twice it grows beyond 3° (it then levels off at a
/// few degrees, where the non-linear GZ detunes it — that is parametric roll, not divergence).
#[test]
fn parametric_roll_onset_follows_the_mathieu_limit() {
    let (ship, cond) = s175();
    let probe = MotionModel::build(&ship, &cond, 0.0, &options(0.0)).unwrap();
    let w_est = probe.natural_roll_rad_s;
    let b1 = 2.0 * 0.02 * probe.restoring_linear[(1, 1)] / w_est;
    let model = MotionModel::build(&ship, &cond, 0.0, &options(b1)).unwrap();
    // ω0 and ζ from the model's own decay.
    let decay = run(
        &model,
        &ship,
        &cond,
        &regular(0.5, 180.0),
        0.0,
        &SimulationOptions {
            duration_s: 150.0,
            ramp_s: 0.0,
            initial_heel_rad: 1f64.to_radians(),
            ..SimulationOptions::default()
        },
        false,
    );
    let ups = up_crossings(&decay.roll_rad, decay.dt_s);
    let w0 = 2.0 * PI * (ups.len() - 1) as f64 / (ups[ups.len() - 1] - ups[0]);
    let pk = peaks(&decay.roll_rad);
    let zeta = (pk[0] / pk[4]).ln() / 4.0 / (2.0 * PI);
    // GM variation per metre of wave height at λ of ωe = 2ω0 (zero speed: ω = ωe).
    let omega = 2.0 * w0;
    let lambda = 2.0 * PI * G / (omega * omega);
    let h_probe = 1.0;
    let xm = 0.5 * ship.file.particulars.lpp_m;
    let gm = |crest: f64| {
        gm_on_wave(
            &ship.hull.mesh,
            cond.volume_m3,
            cond.cog_m(),
            xm,
            cond.pose,
            Wave {
                length_m: lambda,
                height_m: h_probe,
                crest_x_m: crest,
            },
        )
        .unwrap()
    };
    let (gm_crest, gm_trough) = (gm(xm), gm(xm + 0.5 * lambda));
    let h_per_m = 0.5 * (gm_trough - gm_crest).abs() / cond.gm_m / h_probe;
    let h_crit = 4.0 * zeta / h_per_m;
    let grow = |height: f64| {
        let rec = run(
            &model,
            &ship,
            &cond,
            &regular(omega, 180.0),
            0.5 * height,
            &SimulationOptions {
                duration_s: 900.0,
                ramp_s: 30.0,
                initial_heel_rad: 1f64.to_radians(),
                ..SimulationOptions::default()
            },
            false,
        );
        let n = rec.roll_rad.len();
        let tail = rec.roll_rad[n - n / 6..]
            .iter()
            .fold(0.0f64, |a, b| a.max(b.abs()));
        tail / 1f64.to_radians()
    };
    let below = grow(0.5 * h_crit);
    let above = grow(2.0 * h_crit);
    assert!(
        below < 0.5,
        "H = {:.2} m (0.5 × critical {h_crit:.2} m, ζ {zeta:.4}, h/H {h_per_m:.4}): roll grew to {below:.2}×",
        0.5 * h_crit
    );
    assert!(
        above > 3.0,
        "H = {:.2} m (2 × critical {h_crit:.2} m): roll only {above:.2}×",
        2.0 * h_crit
    );
}

/// One build serves every speed: `at_speed` gives the model `build` gives at that speed (the
/// 2-D solutions and kernels are zero-speed; only the speed and the viscous roll damping —
/// here Ikeda's, with its forward-speed lift part — change).
#[test]
fn a_model_at_another_speed_equals_a_fresh_build() {
    let (ship, cond) = s175();
    let mut opts = options(0.0);
    opts.roll_damping = RollDampingChoice::Ship { amplitude_rad: 0.1 };
    let u = paroll::units::kn_to_ms(15.0);
    let fresh = MotionModel::build(&ship, &cond, u, &opts).unwrap();
    let base = MotionModel::build(&ship, &cond, 0.0, &opts).unwrap();
    let moved = base.at_speed(&ship, &cond, u, &opts).unwrap();
    assert_eq!(moved.speed_ms, fresh.speed_ms);
    assert_eq!(moved.roll_damping, fresh.roll_damping);
    assert!(
        moved.roll_damping.b1_nms > base.roll_damping.b1_nms,
        "Ikeda's lift damping grows with speed"
    );
    assert_eq!(moved.added_mass_inf, fresh.added_mass_inf);
    assert_eq!(moved.filters.len(), fresh.filters.len());
}

/// An anti-rolling device of the ship file given by its GM loss only (Sec 1 [3.2.6]) is not
/// silently ignored: its dynamics are not simulated, and the model says so.
#[test]
fn anti_rolling_devices_are_flagged() {
    let (mut ship, cond) = s175();
    ship.file
        .anti_rolling
        .push(paroll::ship::AntiRollingDevice {
            kind: paroll::ship::DeviceKind::Tank,
            description: "U-tank".into(),
            gm_loss_m: Some(0.05),
            ..Default::default()
        });
    let model = MotionModel::build(&ship, &cond, 0.0, &options(0.0)).unwrap();
    assert!(
        model
            .warnings
            .iter()
            .any(|w| w.contains("U-tank") && w.contains("Sec 1 [3.2.6]")),
        "{:?}",
        model.warnings
    );
}
