//! Wave module: spectrum moments, spreading, sea-state grid, realizations (Hs, Tz, no repetition,
//! determinism), encounter (NR 667 App 1 [3.1.3]), kinematics (fast synthesis vs exact).

use paroll::units::{G, RHO_SEA, kn_to_ms};
use paroll::waves::encounter::{
    WaveSide, encounter_frequency, encounter_jacobian, parametric_resonance_speed_cos_beta,
    relative_wave, wave_frequencies_for_encounter,
};
use paroll::waves::kinematics::{Quantity, phasor_drift};
use paroll::waves::spreading::cos_n_normalisation;
use paroll::waves::stats::{autocorrelation, record_stats, welch_spectrum};
use paroll::waves::{
    DirectionSampler, Discretisation, EncounterField, FieldPoint, KinematicsTable, Outputs,
    PM_TP_OVER_TZ, Realization, SeaStateGrid, Spectrum, Spreading, WaveComponent, WaveSpec,
    incident_pressure_pa,
};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};

fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        s += if i % 2 == 1 { 4.0 } else { 2.0 } * f(a + h * i as f64);
    }
    s * h / 3.0
}

/// Elevation record at the origin (ship at rest), unit Hs.
fn record(real: &Realization, dt: f64, n: usize) -> Vec<f64> {
    let field = EncounterField::new(real, PI, 0.0).unwrap();
    let p = [FieldPoint {
        x_m: 0.0,
        y_m: 0.0,
        z_m: 0.0,
    }];
    KinematicsTable::compute(&field, &p, Outputs::ELEVATION, dt, 0.0, n)
        .unwrap()
        .series(Quantity::Elevation, 0)
        .unwrap()
}

// ---------------------------------------------------------------- spectrum

#[test]
fn pm_moments_are_analytic() {
    // m_n = A/4·B^((n−4)/4)·Γ((4−n)/4) for S = A ω⁻⁵ exp(−B ω⁻⁴): m0 = Hs²/16 and
    // Tz = 2π√(m0/m2) (NI 638 Sec 2 [2.2.4] form in Hs, Tz).
    for &tz in &[4.5, 10.5, 17.5] {
        let s = Spectrum::pierson_moskowitz(tz).unwrap();
        let wz = 2.0 * PI / tz;
        let (a, b) = (wz.powi(4) / (4.0 * PI), wz.powi(4) / PI);
        let m0 = a / 4.0 / b;
        let m2 = a / 4.0 * b.powf(-0.5) * PI.sqrt();
        assert!((m0 - 1.0 / 16.0).abs() < 1e-15);
        assert!((2.0 * PI * (m0 / m2).sqrt() - tz).abs() < 1e-12);
        assert!((s.moment(0) - m0).abs() < 1e-7 * m0, "m0 at Tz {tz}");
        assert!((s.moment(2) - m2).abs() < 1e-4 * m2, "m2 at Tz {tz}");
        // peak period Tp = (5π/4)^¼ Tz ≈ 1.408 Tz, and the density peaks there
        assert!((s.tp_s() / tz - PM_TP_OVER_TZ).abs() < 1e-12);
        let wp = s.omega_p();
        assert!(s.density(wp) > s.density(wp * 1.01) && s.density(wp) > s.density(wp * 0.99));
    }
    let tp = Spectrum::pierson_moskowitz_tp(12.5).unwrap();
    assert!((tp.tz_s() - 12.5 / 1.407_715_755_684_721).abs() < 1e-12);
}

#[test]
fn jonswap_keeps_hs_and_reduces_to_pm() {
    let pm = Spectrum::pierson_moskowitz_tp(12.0).unwrap();
    let j1 = Spectrum::jonswap(12.0, 1.0).unwrap();
    for &w in &[0.3, 0.5, 0.7, 1.5] {
        assert!((pm.density(w) - j1.density(w)).abs() < 1e-14);
    }
    let j = Spectrum::jonswap(12.0, 3.3).unwrap();
    assert!((j.moment(0) - 1.0 / 16.0).abs() < 1e-9);
    assert!(j.density(j.omega_p()) > 1.5 * pm.density(pm.omega_p()));
    // A peaked spectrum has a Tz/Tp ratio closer to 1 than PM's 1/1.408.
    assert!(j.tz_s() / j.tp_s() > 1.0 / PM_TP_OVER_TZ);
    // Published fits (DNV-RP-C205 §3.5.5): Tz/Tp = 0.6673 + 0.05037γ − 0.00623γ² + 0.0003341γ³
    // and the normalisation Aγ = 1 − 0.287·ln γ.
    for &g in &[2.0, 3.3, 5.0] {
        let j = Spectrum::jonswap(12.0, g).unwrap();
        let fit = 0.6673 + 0.05037 * g - 0.00623 * g * g + 0.0003341 * g * g * g;
        assert!(
            (j.tz_s() / j.tp_s() / fit - 1.0).abs() < 0.005,
            "γ {g}: {}",
            j.tz_s() / j.tp_s()
        );
        let a_gamma = j.density(j.omega_p()) / (g * pm.density(pm.omega_p()));
        assert!(
            (a_gamma / (1.0 - 0.287 * g.ln()) - 1.0).abs() < 0.02,
            "γ {g}: Aγ {a_gamma}"
        );
    }
    assert!(Spectrum::jonswap(12.0, 0.5).is_err());
    assert!(Spectrum::pierson_moskowitz(f64::NAN).is_err());
}

// ---------------------------------------------------------------- spreading

/// ∫θ²·(2/π)cos²θ dθ over [−π/2, π/2] = π²/12 − 1/2 (closed form).
const SECOND_MOMENT_COS2: f64 = PI * PI / 12.0 - 0.5;

#[test]
fn cos_n_is_normalised_and_second_moment_known() {
    for &n in &[1.0, 2.0, 4.0, 8.0, 15.5] {
        let d = Spreading::cos_n(n).unwrap();
        let integral = simpson(|t| d.density(t), -FRAC_PI_2, FRAC_PI_2, 20_000);
        assert!((integral - 1.0).abs() < 1e-8, "∫D for n = {n}: {integral}");
    }
    assert!((cos_n_normalisation(2.0) - 2.0 / PI).abs() < 1e-14);
    // C8 = Γ(5)/(√π·Γ(9/2)) = 24/(√π·(105/16)·√π) = 128/(35π)
    assert!((cos_n_normalisation(8.0) - 128.0 / (35.0 * PI)).abs() < 1e-12);
    let d2 = Spreading::cos_n(2.0).unwrap();
    let m2 = simpson(|t| t * t * d2.density(t), -FRAC_PI_2, FRAC_PI_2, 20_000);
    assert!((m2 - SECOND_MOMENT_COS2).abs() < 1e-9);
}

/// Second moment of D by the sampler's quantiles at stratum midpoints.
fn sampled_moments(sampler: &DirectionSampler, m: usize) -> (f64, f64) {
    let th: Vec<f64> = (0..m)
        .map(|i| sampler.inverse((i as f64 + 0.5) / m as f64))
        .collect();
    let mean = th.iter().sum::<f64>() / m as f64;
    let m2 = th.iter().map(|t| t * t).sum::<f64>() / m as f64;
    (mean, m2)
}

#[test]
fn spreading_discretisation_reproduces_integral_and_second_moment() {
    // The inverse-CDF sampler reproduces ∫D = 1 (equal-probability strata) and ∫θ²D.
    let d8 = Spreading::default();
    let exact8 = simpson(|t| t * t * d8.density(t), -FRAC_PI_2, FRAC_PI_2, 20_000);
    let s8 = DirectionSampler::new(&d8);
    let (mean, m2) = sampled_moments(&s8, 200);
    assert!(mean.abs() < 1e-12);
    assert!((m2 / exact8 - 1.0).abs() < 0.01, "cos8: {m2} vs {exact8}");
    let (_, m2c2) = sampled_moments(&DirectionSampler::new(&Spreading::cos_n(2.0).unwrap()), 200);
    assert!((m2c2 / SECOND_MOMENT_COS2 - 1.0).abs() < 0.01);

    // The components of a realization: energy sums to m0 of the truncated spectrum (the
    // integral of S·D), and their energy-weighted Δθ² reproduces ∫θ²D over 20 realizations.
    let spec = WaveSpec::nr667(10.5).unwrap();
    let mut acc = 0.0;
    for r in 0..20 {
        let real = Realization::generate(&spec, 7, r).unwrap();
        let m0 = real.m0();
        assert!((m0 * 16.0 - 1.0).abs() < 2e-3, "m0 {m0}");
        assert!(
            real.components
                .iter()
                .all(|c| c.dtheta_rad.abs() <= FRAC_PI_2)
        );
        // unweighted: the directions themselves are a stratified sample of D
        let n = real.components.len() as f64;
        let unweighted: f64 = real
            .components
            .iter()
            .map(|c| c.dtheta_rad.powi(2))
            .sum::<f64>()
            / n;
        assert!(
            (unweighted / exact8 - 1.0).abs() < 0.03,
            "unweighted {unweighted}"
        );
        acc += real
            .components
            .iter()
            .map(|c| 0.5 * c.amplitude_m.powi(2) * c.dtheta_rad.powi(2))
            .sum::<f64>()
            / m0;
    }
    assert!((acc / 20.0 / exact8 - 1.0).abs() < 0.03, "{}", acc / 20.0);

    // Several directions per frequency: each bin's directions reproduce the moment.
    let mut spec_nd = spec;
    spec_nd.discretisation = Discretisation {
        n_freq: 40,
        n_dir: 16,
        ..Default::default()
    };
    let real = Realization::generate(&spec_nd, 1, 0).unwrap();
    assert_eq!(real.components.len(), 640);
    let w: f64 = real
        .components
        .iter()
        .map(|c| 0.5 * c.amplitude_m.powi(2) * c.dtheta_rad.powi(2))
        .sum::<f64>()
        / real.m0();
    assert!((w / exact8 - 1.0).abs() < 0.03, "{w} vs {exact8}");
}

// ---------------------------------------------------------------- sea-state grid

#[test]
fn default_grid_has_165_sea_states_on_or_under_the_contour() {
    let grid = SeaStateGrid::default();
    let states = grid.sea_states();
    assert_eq!(states.len(), 165);
    for s in &states {
        assert!(s.hs_m <= s.hs_max_m + 1e-9 && s.hs_m >= 1.0);
        assert!((s.tp_s - 1.4077 * s.tz_s).abs() < 1e-3 * s.tz_s);
    }
    let at = |tz: f64| states.iter().filter(|s| s.tz_s == tz).count();
    assert_eq!(at(4.5), 2);
    assert_eq!(at(12.5), 16);
    assert_eq!(at(17.5), 10);
    // Hs = 16 m at Tz 13.5 is on the contour (16.0) and included.
    assert!(states.iter().any(|s| s.tz_s == 13.5 && s.hs_m == 16.0));
    let with = SeaStateGrid::new(1.0, 1.0, true).unwrap().sea_states();
    assert_eq!(with.len(), 165 + 13); // every contour point but Tz 13.5 is off the lattice
    let half = SeaStateGrid::new(0.5, 0.5, false).unwrap().sea_states();
    assert!(half.len() > 2 * 165);
    let sub = SeaStateGrid::default()
        .with_tz_subset(&[4.5, 17.5])
        .unwrap();
    assert_eq!(sub.sea_states().len(), 12);
    assert!(SeaStateGrid::default().with_tz_subset(&[5.0]).is_err());
}

// ---------------------------------------------------------------- realizations

#[test]
fn hs_and_tz_of_one_hour_records_match_targets_over_20_realizations() {
    for &tz in &[4.5, 10.5, 17.5] {
        let spec = WaveSpec::nr667(tz).unwrap();
        let dt = tz / 40.0;
        let n = (3600.0 / dt) as usize + 1;
        let (mut hs, mut tzc) = (0.0, 0.0);
        for r in 0..20 {
            let real = Realization::generate(&spec, 2019, r).unwrap();
            let st = record_stats(&record(&real, dt, n), dt);
            hs += st.hs_m / 20.0;
            tzc += st.tz_upcrossing_s / 20.0;
        }
        eprintln!("Tz {tz}: mean of 20 one-hour records: Hs {hs:.4} m (target 1), Tz {tzc:.3} s");
        assert!((hs - 1.0).abs() < 0.03, "Tz {tz}: mean Hs {hs}");
        assert!(
            (tzc / tz - 1.0).abs() < 0.03,
            "Tz {tz}: mean up-crossing period {tzc}"
        );
    }
}

#[test]
fn one_hour_record_does_not_repeat() {
    // Stratified random frequencies: no autocorrelation peak above 0.2 beyond one minute, for
    // lags up to half the hour, in several realizations of short, middle and long periods.
    for &tz in &[4.5, 10.5, 17.5] {
        let spec = WaveSpec::nr667(tz).unwrap();
        let dt = tz / 20.0;
        let n = (3600.0 / dt) as usize + 1;
        let mut worst = 0.0f64;
        for r in 0..3 {
            let real = Realization::generate(&spec, 3, r).unwrap();
            let rho = autocorrelation(&record(&real, dt, n), n / 2);
            let l0 = (60.0 / dt).ceil() as usize;
            worst = rho[l0..].iter().fold(worst, |m, v| m.max(v.abs()));
        }
        eprintln!("Tz {tz}: largest |autocorrelation| beyond 60 s: {worst:.3}");
        assert!(worst < 0.2, "Tz {tz}: autocorrelation {worst} beyond 60 s");
    }
    let (dt, n) = (0.5, 7201);
    // Control: the same energies at equally spaced frequencies repeat after 2π/Δω, and the test
    // sees it.
    let spec = WaveSpec::nr667(10.5).unwrap();
    let real = Realization::generate(&spec, 3, 0).unwrap();
    let d_omega = 2.0 * PI / 900.0;
    let eq: Vec<WaveComponent> = real
        .components
        .iter()
        .map(|c| {
            let omega = (c.omega / d_omega).round().max(1.0) * d_omega;
            WaveComponent {
                omega,
                k: omega * omega / G,
                ..*c
            }
        })
        .collect();
    let rho = autocorrelation(&record(&Realization::from_components(eq), dt, n), 3600);
    eprintln!(
        "equal spacing control: autocorrelation {:.3} at 900 s",
        rho[1800]
    );
    assert!(
        rho[1800] > 0.6,
        "equal spacing must repeat at 900 s: {}",
        rho[1800]
    );
}

#[test]
fn realizations_are_bit_identical_across_runs_and_thread_counts() {
    use rayon::prelude::*;
    let spec = WaveSpec::nr667(8.5).unwrap();
    let a = Realization::generate(&spec, 42, 5).unwrap();
    let b = Realization::generate(&spec, 42, 5).unwrap();
    assert_eq!(a, b);
    assert_ne!(a, Realization::generate(&spec, 42, 6).unwrap());
    assert_ne!(a, Realization::generate(&spec, 43, 5).unwrap());
    let pts: Vec<FieldPoint> = (0..8)
        .map(|i| FieldPoint {
            x_m: 20.0 * i as f64,
            y_m: 5.0,
            z_m: -3.0,
        })
        .collect();
    let run = |threads: usize| -> Vec<Vec<u64>> {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                (0..6u32)
                    .into_par_iter()
                    .map(|r| {
                        let real = Realization::generate(&spec, 42, r).unwrap();
                        let f = EncounterField::new(&real, 2.0, 6.0).unwrap();
                        KinematicsTable::compute(&f, &pts, Outputs::ALL, 0.3, 0.0, 1000)
                            .unwrap()
                            .values()
                            .iter()
                            .map(|v| v.to_bits())
                            .collect()
                    })
                    .collect()
            })
    };
    assert_eq!(run(1), run(2));
}

// ---------------------------------------------------------------- encounter

#[test]
fn encounter_agrees_with_nr667_app1_for_head_and_following_seas() {
    let v = kn_to_ms(15.0);
    for &tw in &[6.0, 10.0, 14.0] {
        let w = 2.0 * PI / tw;
        // head seas: ωe = 2π/TW + (2π)²·V/(g·TW²)
        let head = 2.0 * PI / tw + (2.0 * PI).powi(2) * v / (G * tw * tw);
        assert!((encounter_frequency(w, v, PI) - head).abs() < 1e-12);
        // following seas: ωe = 2π/TW − (2π)²·V/(g·TW²)
        let fol = 2.0 * PI / tw - (2.0 * PI).powi(2) * v / (G * tw * tw);
        assert!((encounter_frequency(w, v, 0.0) - fol).abs() < 1e-12);
    }
    // ωe = 2ωθ ⇔ V·cos β = (g·TW/2π)(1 − 2TW/Tθ): App 3 ship, Tθ = 25.1 s.
    let t_roll = 25.1;
    for &tw in &[8.0, 10.0, 12.5, 16.0] {
        let vc = parametric_resonance_speed_cos_beta(tw, t_roll);
        let (v, beta) = if vc >= 0.0 { (vc, 0.0) } else { (-vc, PI) };
        let we = encounter_frequency(2.0 * PI / tw, v, beta);
        assert!((we - 4.0 * PI / t_roll).abs() < 1e-12, "TW {tw}");
    }
    // the field uses the same mapping per component
    let spec = WaveSpec {
        spreading: Spreading::LongCrested,
        ..WaveSpec::nr667(9.0).unwrap()
    };
    let real = Realization::generate(&spec, 0, 0).unwrap();
    let f = EncounterField::new(&real, PI, v).unwrap();
    for (c, r) in f.components.iter().zip(&real.components) {
        assert!((c.omega_e - encounter_frequency(r.omega, v, PI)).abs() < 1e-12);
    }
}

#[test]
fn following_seas_have_several_wave_frequencies_per_encounter_frequency() {
    let v = kn_to_ms(20.0);
    // turning point ω* = g/(2V): ωe max = g/(4V)
    let w_star = G / (2.0 * v);
    assert!(encounter_jacobian(w_star, v, 0.0).abs() < 1e-12);
    let roots = wave_frequencies_for_encounter(0.5 * G / (4.0 * v), v, 0.0);
    assert_eq!(roots.len(), 3, "{roots:?}");
    assert!(roots[0] < w_star && roots[1] > w_star);
    // negative ωe: the ship overtakes the waves
    assert!(encounter_frequency(roots[2], v, 0.0) < 0.0);
    assert_eq!(wave_frequencies_for_encounter(0.5, v, PI).len(), 1);
    assert_eq!(wave_frequencies_for_encounter(0.5, 0.0, 0.0), vec![0.5]);
}

#[test]
fn encounter_spectrum_conserves_energy_band_by_band() {
    // S_e(|ωe|)·Δ equals ∫ S(ω)·1[|ωe(ω)| ∈ band] dω, computed by direct quadrature over ω
    // (no root finding), in following (three roots), beam and head seas.
    use paroll::waves::encounter::encounter_spectrum;
    let s = Spectrum::pierson_moskowitz(10.5).unwrap();
    let v = kn_to_ms(15.0);
    for &mu in &[0.0, 0.5, FRAC_PI_2, PI] {
        let turning = if mu < FRAC_PI_2 {
            G / (4.0 * v * mu.cos())
        } else {
            f64::INFINITY
        };
        let dw = 2e-5;
        let band = 0.01;
        let mut checked = 0;
        for we in (1..=24).map(|i| i as f64 * 0.04) {
            if (we - turning).abs() < 0.05 {
                continue; // the integrable singularity at the turning point
            }
            let (lo, hi) = (we - band / 2.0, we + band / 2.0);
            let mut direct = 0.0;
            let mut w = dw / 2.0;
            while w < 6.0 {
                let e = encounter_frequency(w, v, mu).abs();
                if e >= lo && e < hi {
                    direct += s.density(w) * dw;
                }
                w += dw;
            }
            let mapped = simpson(|x| encounter_spectrum(&s, v, mu, x), lo, hi, 20);
            if direct > 1e-4 {
                checked += 1;
            }
            assert!(
                (mapped - direct).abs() < 0.02 * direct.max(1e-6),
                "μ {mu}, |ωe| {we}: mapped {mapped} vs direct {direct}"
            );
        }
        assert!(checked >= 2, "μ {mu}: only {checked} bands carry energy");
    }
}
#[test]
fn short_crested_encounter_spectrum_keeps_the_energy_and_matches_records() {
    use paroll::waves::encounter::encounter_spectrum_short_crested;
    let spec = WaveSpec::nr667(8.88).unwrap();
    let v = kn_to_ms(15.0);
    for &beta_deg in &[0.0f64, 30.0, 90.0, 180.0] {
        let beta = beta_deg.to_radians();
        let m0 = simpson(
            |w| encounter_spectrum_short_crested(&spec.spectrum, &spec.spreading, v, beta, w),
            1e-4,
            8.0,
            4000,
        );
        assert!(
            (m0 * 16.0 - 1.0).abs() < 0.03,
            "β {beta_deg}: ∫S_e = {}",
            m0 * 16.0
        );
    }
    // Stern-quartering seas at 15 kn: the component energy with |ωe| in 0.2025–0.4025 rad/s
    // (mean of 8 realizations) and the Welch estimate of one-hour records (mean of 16: the narrow
    // encounter peak makes one record's band energy scatter by ~20 %) follow the theory.
    let beta = 30f64.to_radians();
    let dt = 0.5;
    let om: Vec<f64> = (1..=40).map(|i| 0.2 + i as f64 * 0.005).collect();
    let mut est = vec![0.0; om.len()];
    let mut discrete = 0.0;
    for r in 0..16 {
        let real = Realization::generate(&spec, 12, r).unwrap();
        let f = EncounterField::new(&real, beta, v).unwrap();
        if r < 8 {
            discrete += f
                .components
                .iter()
                .filter(|c| (0.2025..0.4025).contains(&c.omega_e.abs()))
                .map(|c| 0.5 * c.amplitude_m * c.amplitude_m)
                .sum::<f64>()
                / 8.0;
        }
        let p = [FieldPoint {
            x_m: 0.0,
            y_m: 0.0,
            z_m: 0.0,
        }];
        let x = KinematicsTable::compute(&f, &p, Outputs::ELEVATION, dt, 0.0, 7201)
            .unwrap()
            .series(Quantity::Elevation, 0)
            .unwrap();
        for (e, s) in est.iter_mut().zip(welch_spectrum(&x, dt, 500, &om)) {
            *e += s / 16.0;
        }
    }
    let th: Vec<f64> = om
        .iter()
        .map(|&w| encounter_spectrum_short_crested(&spec.spectrum, &spec.spreading, v, beta, w))
        .collect();
    let band = |v: &[f64]| v.iter().sum::<f64>() * 0.005;
    let (e_est, e_th) = (band(&est), band(&th));
    eprintln!(
        "β 30°, 15 kn: energy in |ωe| 0.2025–0.4025: components {discrete:.5}, records {e_est:.5}, theory {e_th:.5}"
    );
    assert!((discrete / e_th - 1.0).abs() < 0.02, "{discrete} vs {e_th}");
    assert!((e_est / e_th - 1.0).abs() < 0.15, "{e_est} vs {e_th}");
}

proptest! {
    #[test]
    fn encounter_roots_satisfy_the_mapping(we in 0.01f64..3.0, v in 0.0f64..13.0, mu in 0.0f64..PI) {
        for w in wave_frequencies_for_encounter(we, v, mu) {
            prop_assert!(w > 0.0);
            prop_assert!((encounter_frequency(w, v, mu).abs() - we).abs() < 1e-9 * (1.0 + w * w));
        }
        // a head-sea component always has exactly one root
        if mu > FRAC_PI_2 + 1e-6 {
            prop_assert_eq!(wave_frequencies_for_encounter(we, v, mu).len(), 1);
        }
    }

    #[test]
    fn relative_wave_is_consistent(from in -720.0f64..720.0, course in 0.0f64..360.0) {
        let r = relative_wave(from, course);
        prop_assert!((0.0..=180.0).contains(&r.beta_deg));
        prop_assert!((r.mu_deg.abs() - r.beta_deg).abs() < 1e-9);
        // turning the ship to the mirror course gives the same β from the other side
        let m = relative_wave(from, 2.0 * from - course);
        prop_assert!((m.beta_deg - r.beta_deg).abs() < 1e-6);
    }

    #[test]
    fn spreading_sampler_is_monotone(p in 0.0f64..1.0, q in 0.0f64..1.0) {
        let s = DirectionSampler::new(&Spreading::default());
        let (a, b) = (s.inverse(p.min(q)), s.inverse(p.max(q)));
        prop_assert!(a <= b && a >= -FRAC_PI_2 && b <= FRAC_PI_2);
    }
}

#[test]
fn wave_from_direction_and_course_give_nr667_heading() {
    // waves from dead ahead: head seas
    let r = relative_wave(90.0, 90.0);
    assert!((r.beta_deg - 180.0).abs() < 1e-12);
    assert_eq!(r.from_side, WaveSide::AheadOrAstern);
    // waves from astern: following seas
    let r = relative_wave(270.0, 90.0);
    assert!(r.beta_deg.abs() < 1e-12);
    // ship heading north, waves from the east (starboard beam): travelling west = to port, μ = +90
    let r = relative_wave(90.0, 0.0);
    assert!((r.beta_deg - 90.0).abs() < 1e-12 && (r.mu_deg - 90.0).abs() < 1e-12);
    assert_eq!(r.from_side, WaveSide::Starboard);
    // waves from the port bow (north-west, ship north): bow quartering seas β = 135°
    let r = relative_wave(315.0, 0.0);
    assert!((r.beta_deg - 135.0).abs() < 1e-12);
    assert_eq!(r.from_side, WaveSide::Port);
    // wrap-around: from 350°, course 10° → 20° on the port bow
    let r = relative_wave(350.0, 10.0);
    assert!((r.beta_deg - 160.0).abs() < 1e-9);
    assert_eq!(r.from_side, WaveSide::Port);
}

// ---------------------------------------------------------------- kinematics

#[test]
fn moving_frame_matches_earth_frame_evaluation() {
    // η at ship point x at time t equals the earth-frame wave at X = x + V t, evaluated with ω.
    let spec = WaveSpec::nr667(9.5).unwrap();
    let real = Realization::generate(&spec, 11, 2).unwrap();
    let (beta, v) = (2.4, kn_to_ms(18.0));
    let f = EncounterField::new(&real, beta, v).unwrap();
    for &(x, y, t) in &[(0.0, 0.0, 0.0), (131.0, 10.0, 37.3), (262.0, -20.0, 1800.0)] {
        let xe = x + v * t;
        let earth: f64 = real
            .components
            .iter()
            .map(|c| {
                let mu = beta + c.dtheta_rad;
                c.amplitude_m
                    * (c.k * (xe * mu.cos() + y * mu.sin()) - c.omega * t + c.phase_rad).cos()
            })
            .sum();
        assert!(
            (f.elevation(x, y, t) - earth).abs() < 1e-9,
            "at {x},{y},{t}"
        );
    }
}

#[test]
fn fast_synthesis_matches_exact_evaluation() {
    let spec = WaveSpec::nr667(11.5).unwrap();
    let real = Realization::generate(&spec, 5, 1).unwrap();
    let f = EncounterField::new(&real, 0.3, kn_to_ms(20.0)).unwrap(); // stern-quartering
    assert!(f.components.iter().any(|c| c.omega_e < 0.0));
    let pts = [
        FieldPoint {
            x_m: 10.0,
            y_m: -15.0,
            z_m: -8.0,
        },
        FieldPoint {
            x_m: 200.0,
            y_m: 19.0,
            z_m: 0.0,
        },
        FieldPoint {
            x_m: 131.0,
            y_m: 0.0,
            z_m: 2.0,
        },
    ];
    let dt = 0.25;
    let n = 3000;
    let tab = KinematicsTable::compute(&f, &pts, Outputs::ALL_WITH_GRADIENT, dt, 100.0, n).unwrap();
    let mut worst: f64 = 0.0;
    for j in (0..n).step_by(37).chain([n - 1]) {
        let t = 100.0 + j as f64 * dt;
        for (p, pt) in pts.iter().enumerate() {
            let e = f.elevation(pt.x_m, pt.y_m, t);
            let h = f.pressure_head(pt.x_m, pt.y_m, pt.z_m, t);
            let eps = 1e-6;
            let dh = (f.pressure_head(pt.x_m, pt.y_m, pt.z_m.min(0.0) + eps, t)
                - f.pressure_head(pt.x_m, pt.y_m, pt.z_m.min(0.0) - eps, t))
                / (2.0 * eps);
            worst = worst
                .max((tab.get(Quantity::Elevation, p, j).unwrap() - e).abs())
                .max((tab.get(Quantity::PressureHead, p, j).unwrap() - h).abs());
            // horizontal gradient vs central differences of the exact head
            let zc = pt.z_m.min(0.0);
            let hx = (f.pressure_head(pt.x_m + eps, pt.y_m, zc, t)
                - f.pressure_head(pt.x_m - eps, pt.y_m, zc, t))
                / (2.0 * eps);
            let hy = (f.pressure_head(pt.x_m, pt.y_m + eps, zc, t)
                - f.pressure_head(pt.x_m, pt.y_m - eps, zc, t))
                / (2.0 * eps);
            assert!((tab.get(Quantity::PressureHeadDx, p, j).unwrap() - hx).abs() < 1e-6);
            assert!((tab.get(Quantity::PressureHeadDy, p, j).unwrap() - hy).abs() < 1e-6);
            let dhf = tab.get(Quantity::PressureHeadDz, p, j).unwrap();
            if pt.z_m < 0.0 {
                assert!((dhf - dh).abs() < 1e-6, "dh/dz {dhf} vs {dh}");
            }
        }
    }
    assert!(worst < 1e-11, "synthesis vs exact: {worst}");
    let t32 = KinematicsTable::compute_with_precision(
        &f,
        &pts,
        Outputs::ALL_WITH_GRADIENT,
        dt,
        100.0,
        n,
        paroll::waves::Precision::F32,
    )
    .unwrap();
    let d32 = t32
        .values()
        .iter()
        .zip(tab.values())
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    eprintln!("f32 product vs f64: largest difference {d32:.2e} m per m of Hs");
    assert!(d32 < 2e-5 && d32 > 0.0, "{d32}");
    // Recurrence drift without re-seeding, one hour at 0.1 s: small but growing; the blocks
    // re-seed every 128 steps.
    let we: Vec<f64> = f.components.iter().map(|c| c.omega_e).collect();
    let hour = phasor_drift(&we, 0.1, 36_000);
    let block = phasor_drift(&we, 0.1, 128);
    eprintln!(
        "phasor drift {block:.2e} after 128 steps, {hour:.2e} after 36 000; synthesis vs exact {worst:.2e}"
    );
    assert!(
        block < 1e-13 && hour < 1e-9 && hour > block,
        "{block} {hour}"
    );
}

#[test]
fn pressure_is_continuous_through_the_calm_level() {
    // z_ref = 0 (a waterline point): just below and just above z = 0 agree, and p = ρg(η − z).
    let (hs, eta1, dh) = (4.0, 0.4, 0.05);
    let below = incident_pressure_pa(hs, eta1, eta1, dh, 0.0, -1e-9, RHO_SEA);
    let above = incident_pressure_pa(hs, eta1, eta1, dh, 0.0, 1e-9, RHO_SEA);
    assert!((below - above).abs() < 1e-3);
    let z = 0.7;
    assert!(
        (incident_pressure_pa(hs, eta1, eta1, dh, 0.0, z, RHO_SEA) - RHO_SEA * G * (hs * eta1 - z))
            .abs()
            < 1e-9
    );
    // a trough deeper than the point: dry
    assert_eq!(
        incident_pressure_pa(hs, -0.5, -0.45, dh, -1.0, -1.0, RHO_SEA),
        0.0
    );
}

#[test]
fn pressure_is_hydrostatic_in_calm_water_and_zero_at_the_surface() {
    let spec = WaveSpec::nr667(10.5).unwrap();
    let real = Realization::generate(&spec, 1, 0).unwrap();
    let f = EncounterField::new(&real, PI, 5.0).unwrap();
    let (x, y, t) = (50.0, 3.0, 123.4);
    let eta1 = f.elevation(x, y, t);
    let hs = 8.0;
    // calm water: p = −ρgz
    assert!(
        (incident_pressure_pa(0.0, eta1, 0.3, 0.01, -5.0, -5.0, RHO_SEA) - RHO_SEA * G * 5.0).abs()
            < 1e-9
    );
    // at the free surface both treatments give zero; above it the point is dry
    let eta = hs * eta1;
    assert!(f.pressure_wheeler_pa(hs, x, y, eta, t, RHO_SEA).abs() < 1e-9);
    let lin = incident_pressure_pa(hs, eta1, eta1, 0.0, 0.0, eta.max(0.0), RHO_SEA);
    if eta >= 0.0 {
        assert!(lin.abs() < 1e-9);
    }
    assert_eq!(
        incident_pressure_pa(hs, eta1, eta1, 0.0, 0.0, eta.abs() + 0.1, RHO_SEA),
        0.0
    );
    // depth decay: the variance of the head at depth z is Σ a²/2·e^{2kz}, the discrete form of
    // ∫ S(ω)·e^{2ω²z/g} dω (independent quadrature), and the synthesised record has it
    for &z in &[-5.0, -20.0] {
        let disc: f64 = real
            .components
            .iter()
            .map(|c| 0.5 * c.amplitude_m.powi(2) * (2.0 * c.k * z).exp())
            .sum();
        let cont = simpson(
            |w| spec.spectrum.density(w) * (2.0 * w * w / G * z).exp(),
            0.01,
            6.0,
            20_000,
        );
        assert!((disc / cont - 1.0).abs() < 0.01, "z {z}: {disc} vs {cont}");
        let pts = [FieldPoint {
            x_m: x,
            y_m: y,
            z_m: z,
        }];
        let tab = KinematicsTable::compute(&f, &pts, Outputs::ALL, 0.5, 0.0, 7201).unwrap();
        let h = tab.series(Quantity::PressureHead, 0).unwrap();
        let var = h.iter().map(|v| v * v).sum::<f64>() / h.len() as f64;
        assert!(
            (var / disc - 1.0).abs() < 0.15,
            "z {z}: record {var} vs {disc}"
        );
    }
    assert!(
        f.pressure_head(x, y, -300.0, t).abs()
            < real
                .components
                .iter()
                .map(|c| c.amplitude_m * (-300.0 * c.k).exp())
                .sum::<f64>()
    );
    // linear and Wheeler agree to first order in Hs well below the surface
    let z = -12.0;
    let lin = RHO_SEA * G * (hs * f.pressure_head(x, y, z, t) - z);
    let wh = f.pressure_wheeler_pa(hs, x, y, z, t, RHO_SEA);
    assert!((lin - wh).abs() < 0.1 * RHO_SEA * G * hs, "{lin} {wh}");
}

#[test]
fn welch_estimate_integrates_to_the_variance_and_follows_the_target() {
    let tz = 10.5;
    let spec = WaveSpec::nr667(tz).unwrap();
    let dt = 0.5;
    let x = record(&Realization::generate(&spec, 9, 0).unwrap(), dt, 7201);
    let var = record_stats(&x, dt).hs_m.powi(2) / 16.0;
    let dw = 0.005;
    let om: Vec<f64> = (1..800).map(|i| i as f64 * dw).collect();
    let s = welch_spectrum(&x, dt, 600, &om);
    // Parseval: ∫₀^{π/Δt} S dω is the mean window-weighted variance of the segments.
    let w: Vec<f64> = (0..600)
        .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / 600.0).cos())
        .collect();
    let sw2: f64 = w.iter().map(|v| v * v).sum();
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let (mut acc, mut count, mut start) = (0.0, 0, 0);
    while start + 600 <= x.len() {
        acc += (0..600)
            .map(|i| (w[i] * (x[start + i] - mean)).powi(2))
            .sum::<f64>()
            / sw2;
        count += 1;
        start += 300;
    }
    let om_all: Vec<f64> = (1..=1256).map(|i| i as f64 * dw).collect();
    let all = welch_spectrum(&x, dt, 600, &om_all);
    let integral: f64 = all.iter().sum::<f64>() * dw;
    assert!(
        (integral / (acc / count as f64) - 1.0).abs() < 2e-3,
        "{integral}"
    );
    // ... and, statistically, the record variance
    assert!((integral / var - 1.0).abs() < 0.06, "{integral} vs {var}");
    // the estimated peak sits near ωp
    let (imax, _) = s
        .iter()
        .enumerate()
        .fold((0, 0.0), |b, (i, &v)| if v > b.1 { (i, v) } else { b });
    let wp = spec.spectrum.omega_p();
    assert!(
        (om[imax] / wp - 1.0).abs() < 0.25,
        "peak {} vs {wp}",
        om[imax]
    );
}

#[test]
fn depth_shift_by_taylor_has_the_predicted_error() {
    // h₁(z_ref + δz) ≈ h₁(z_ref) + δz·∂h₁/∂z: the rms error over a record matches the rms of
    // the per-component remainder a·e^{k z_ref}·(e^{kδz} − 1 − kδz) (an independent estimate).
    for &tz in &[7.5, 10.5] {
        let spec = WaveSpec::nr667(tz).unwrap();
        let real = Realization::generate(&spec, 4, 0).unwrap();
        let f = EncounterField::new(&real, PI, kn_to_ms(10.0)).unwrap();
        let z_ref = -6.0;
        let pts = [FieldPoint {
            x_m: 30.0,
            y_m: 8.0,
            z_m: z_ref,
        }];
        let dt = 0.5;
        let n = 7201;
        let tab = KinematicsTable::compute(&f, &pts, Outputs::ALL, dt, 0.0, n).unwrap();
        for &dz in &[1.0, 3.0] {
            let (mut err2, mut h2) = (0.0, 0.0);
            for j in (0..n).step_by(3) {
                let t = j as f64 * dt;
                let exact = f.pressure_head(30.0, 8.0, z_ref + dz, t);
                let h = tab.get(Quantity::PressureHead, 0, j).unwrap();
                let d = tab.get(Quantity::PressureHeadDz, 0, j).unwrap();
                err2 += (h + dz * d - exact).powi(2);
                h2 += exact * exact;
            }
            let rel = (err2 / h2).sqrt();
            let pred2: f64 = real
                .components
                .iter()
                .map(|c| {
                    let kd = c.k * dz;
                    0.5 * (c.amplitude_m * (c.k * z_ref).exp() * (kd.exp() - 1.0 - kd)).powi(2)
                })
                .sum();
            let pred_h2: f64 = real
                .components
                .iter()
                .map(|c| 0.5 * (c.amplitude_m * (c.k * (z_ref + dz)).exp()).powi(2))
                .sum();
            let pred = (pred2 / pred_h2).sqrt();
            eprintln!(
                "Tz {tz}, δz {dz} m: Taylor depth shift rms error {rel:.4} (predicted {pred:.4})"
            );
            assert!((rel / pred - 1.0).abs() < 0.1, "{rel} vs {pred}");
            assert!(rel < 0.05);
        }
    }
}

#[test]
fn lateral_shift_by_gradient_has_the_predicted_error() {
    // h₁(y + Δy) ≈ h₁(y) + Δy·∂h₁/∂y (a bilge panel moved by roll): rms error vs the rms of the
    // per-component remainder a·e^{kz}·|e^{i·ky·Δy} − 1 − i·ky·Δy|, beam seas (largest ky).
    let spec = WaveSpec::nr667(10.5).unwrap();
    let real = Realization::generate(&spec, 6, 0).unwrap();
    let f = EncounterField::new(&real, FRAC_PI_2, kn_to_ms(10.0)).unwrap();
    let (x, y, z) = (100.0, -12.0, -8.0);
    let pts = [FieldPoint {
        x_m: x,
        y_m: y,
        z_m: z,
    }];
    let (dt, n) = (0.5, 7201);
    let tab = KinematicsTable::compute(&f, &pts, Outputs::ALL_WITH_GRADIENT, dt, 0.0, n).unwrap();
    for &dy in &[2.0, 5.0] {
        let (mut err2, mut h2) = (0.0, 0.0);
        for j in (0..n).step_by(3) {
            let t = j as f64 * dt;
            let exact = f.pressure_head(x, y + dy, z, t);
            let h = tab.get(Quantity::PressureHead, 0, j).unwrap();
            let d = tab.get(Quantity::PressureHeadDy, 0, j).unwrap();
            err2 += (h + dy * d - exact).powi(2);
            h2 += exact * exact;
        }
        let rel = (err2 / h2).sqrt();
        let (mut p2, mut q2) = (0.0, 0.0);
        for c in &f.components {
            let (ph, w) = (c.ky * dy, c.amplitude_m * (c.k * z).exp());
            p2 += 0.5 * w * w * ((ph.cos() - 1.0).powi(2) + (ph.sin() - ph).powi(2));
            q2 += 0.5 * w * w;
        }
        let pred = (p2 / q2).sqrt();
        eprintln!("beam seas, Δy {dy} m: lateral shift rms error {rel:.4} (predicted {pred:.4})");
        assert!((rel / pred - 1.0).abs() < 0.1, "{rel} vs {pred}");
    }
}

#[test]
fn wheeler_and_constant_extrapolation_differ_by_a_second_order_amount() {
    // Total pressure at fixed depths, Hs = 6 m, Tz = 10.5 s: constant extrapolation (linear in Hs)
    // vs Wheeler stretching; rms difference relative to ρg·Hs/4 (the rms dynamic pressure).
    let spec = WaveSpec::nr667(10.5).unwrap();
    let real = Realization::generate(&spec, 8, 0).unwrap();
    let f = EncounterField::new(&real, PI, 0.0).unwrap();
    let hs = 6.0;
    let scale = RHO_SEA * G * hs / 4.0;
    for &z in &[-2.0, -8.0] {
        let (mut d2, mut m) = (0.0, 0);
        for j in 0..720 {
            let t = j as f64 * 5.0;
            let eta1 = f.elevation(0.0, 0.0, t);
            let h1 = f.pressure_head(0.0, 0.0, z, t);
            let lin = incident_pressure_pa(hs, eta1, h1, 0.0, z, z, RHO_SEA);
            let wh = f.pressure_wheeler_pa(hs, 0.0, 0.0, z, t, RHO_SEA);
            d2 += (lin - wh).powi(2);
            m += 1;
        }
        let rel = (d2 / m as f64).sqrt() / scale;
        eprintln!("z {z} m: rms(constant extrapolation − Wheeler) = {rel:.3} of ρg·Hs/4");
        // second order: of the order of the wave steepness, well below the dynamic pressure
        assert!(rel > 1e-4 && rel < 0.3, "{rel}");
    }
}

#[test]
fn realization_components_are_pinned_bit_for_bit() {
    // Golden value: the FNV-1a hash of every bit of the components of (PM Tz 10.5 s, cos8,
    // defaults, seed 0, realization 0). Seeds (ChaCha8), and the arithmetic (IEEE + pure-Rust
    // libm) are platform-independent, so this holds on every machine; a change of the
    // generator must change this value deliberately (and invalidates stored databases).
    let real = Realization::generate(&WaveSpec::nr667(10.5).unwrap(), 0, 0).unwrap();
    let mut bytes = Vec::new();
    for c in &real.components {
        for v in [c.omega, c.k, c.amplitude_m, c.dtheta_rad, c.phase_rad] {
            bytes.extend_from_slice(&v.to_bits().to_le_bytes());
        }
    }
    let h = paroll::waves::seed::fnv1a64(&bytes);
    eprintln!("components hash {h:#018x}");
    assert_eq!(h, GOLDEN);
}
const GOLDEN: u64 = 0x0ec3_cffd_64b4_0823;

/// `KinematicsSynth::from_transfer` with the transfer functions of the elevation and its
/// slopes reproduces the exact evaluation of the field (independent closed-form sum) at the
/// same points: the time-domain solver's station input rests on it.
#[test]
fn synthesis_from_transfer_functions_matches_exact_evaluation() {
    use nalgebra::Complex;
    use paroll::waves::{KinematicsBlock, KinematicsSynth};
    let spec = WaveSpec::nr667(9.5).unwrap();
    let real = Realization::generate(&spec, 11, 2).unwrap();
    let f = EncounterField::new(&real, 2.6, kn_to_ms(10.0)).unwrap();
    let (x, dt) = (87.0, 0.1);
    let mut s = KinematicsSynth::from_transfer(&f, 3, dt, 0.0, |r, _, c| {
        let p = Complex::from_polar(1.0, c.kx * x);
        match r {
            0 => p,
            1 => p * Complex::new(0.0, c.ky),
            _ => p * Complex::new(0.0, c.kx),
        }
    })
    .unwrap();
    assert_eq!(s.row(Quantity::Elevation, 0), None, "rows are the caller's");
    let mut b = KinematicsBlock::default();
    let mut worst: f64 = 0.0;
    for blk in 0..4 {
        s.next_block(&mut b);
        for j in 0..b.n_steps {
            let t = (blk * b.n_steps + j) as f64 * dt;
            let v = b.step(j);
            let eps = 1e-5;
            let ey = (f.elevation(x, eps, t) - f.elevation(x, -eps, t)) / (2.0 * eps);
            let ex = (f.elevation(x + eps, 0.0, t) - f.elevation(x - eps, 0.0, t)) / (2.0 * eps);
            worst = worst
                .max((v[0] - f.elevation(x, 0.0, t)).abs())
                .max((v[1] - ey).abs())
                .max((v[2] - ex).abs());
        }
    }
    assert!(worst < 1e-7, "from_transfer vs exact: {worst}");
}
