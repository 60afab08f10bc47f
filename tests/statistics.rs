//! Statistics (NR 667 Sec 1 [3.3.1]–[3.3.3], App 2 [3.4.2]): up-crossings of coarsely sampled
//! sines, Rayleigh peaks of a narrow-band Gaussian process, the median of the maximum of N
//! Rayleigh peaks by the Weibull route and by 20 simulated maxima, Gumbel fits, the coverage of
//! the order-statistics interval, and bad input.
//!
//! Every random number comes from the project's deterministic seeding
//! ([`paroll::waves::seed::RealizationRng`]), so each test sees the same numbers on every run.

use paroll::statistics::{
    GumbelMethod, MaximumEstimate, MaximumWarning, StatisticsError, WeibullModel, fit_gumbel_mle,
    fit_gumbel_pwm, fit_weibull, kolmogorov_p_value, ks_distance, median_maximum,
    record_abs_maximum, upcrossing_analysis,
};
use paroll::waves::seed::RealizationRng;
use std::f64::consts::PI;

/// Rayleigh distribution function with parameter σ.
fn rayleigh_cdf(x: f64, sigma: f64) -> f64 {
    if x <= 0.0 {
        0.0
    } else {
        -(-0.5 * x * x / (sigma * sigma)).exp_m1()
    }
}

/// A Rayleigh(σ) variate by inversion.
fn rayleigh(rng: &mut RealizationRng, sigma: f64) -> f64 {
    sigma * (-2.0 * (1.0 - rng.uniform()).ln()).sqrt()
}

/// Median of the largest of N independent Rayleigh(σ) peaks, closed form.
fn rayleigh_max_median(sigma: f64, n: f64) -> f64 {
    // x = σ·√(−2 ln(1 − 0.5^(1/N))), with 1 − 0.5^(1/N) = −expm1(−ln 2 / N).
    let q = -(-std::f64::consts::LN_2 / n).exp_m1();
    sigma * (-2.0 * q.ln()).sqrt()
}

/// A narrow-band Gaussian process: `n_comp` cosines of equal amplitude (variance σ²) with
/// frequencies stratified in ω0·[1 − b/2, 1 + b/2] and random phases; `n` samples every `dt` s.
fn narrow_band(
    key: &str,
    index: u32,
    sigma: f64,
    omega0: f64,
    b: f64,
    dt: f64,
    n: usize,
) -> Vec<f64> {
    let n_comp = 100;
    let mut rng = RealizationRng::new(key, index);
    let a = sigma * (2.0 / n_comp as f64).sqrt();
    let comps: Vec<(f64, f64)> = (0..n_comp)
        .map(|i| {
            let w = omega0 * (1.0 - 0.5 * b + b * (i as f64 + rng.uniform()) / n_comp as f64);
            (w, 2.0 * PI * rng.uniform())
        })
        .collect();
    let mut x = vec![0.0; n];
    for &(w, phi) in &comps {
        // Rotation recurrence for cos(w·t + φ): exact to rounding over these lengths.
        let (s1, c1) = (w * dt).sin_cos();
        let (mut s, mut c) = phi.sin_cos();
        for v in x.iter_mut() {
            *v += a * c;
            let c2 = c * c1 - s * s1;
            s = s * c1 + c * s1;
            c = c2;
        }
    }
    x
}

#[test]
fn sine_upcrossings_at_coarse_sampling_are_tight() {
    let (amp, period) = (0.21, 9.3);
    let w = 2.0 * PI / period;
    let mut rng = RealizationRng::new("paroll-tests:statistics:sine", 0);
    for spp in [8.0, 9.7, 12.3, 16.0, 20.0] {
        for trial in 0..4 {
            let phi = 2.0 * PI * rng.uniform();
            let dt = period / spp;
            let n = (60.0 * spp) as usize + trial * 3;
            let x: Vec<f64> = (0..n)
                .map(|j| amp * (w * j as f64 * dt + phi).sin())
                .collect();
            let t_last = (n - 1) as f64 * dt;
            // Up-crossings of sin(w t + φ) are at w t + φ = 2πk.
            let expected = (0..200)
                .map(|k| (2.0 * PI * k as f64 - phi) / w)
                .filter(|&t| t > 0.0 && t <= t_last)
                .count();
            // Worst parabolic error for a sine over all phases: 0.85 % at 8 samples per period,
            // ≈ ∝ spp⁻⁴ (0.40 % at 9.7, 0.023 % at 20); the bound 0.90 %·(8/spp)⁴ covers it.
            let tol_amp = 0.0090 * (8.0 / spp).powi(4);
            // Worst linear-interpolation error of a sine's zero: ≈ 0.016·h³ rad per crossing
            // (h = 2π/spp the phase step), twice that on a period (0.25 % of T at 8 per period;
            // without interpolation it would be up to dt = 12.5 % of T).
            let h = 2.0 * PI / spp;
            let tol_period = 1.25 * 0.032 * h.powi(3) / (2.0 * PI);
            for mean in [Some(0.0), None] {
                let up = upcrossing_analysis(&x, dt, mean).expect("valid record");
                assert_eq!(up.upcrossing_times_s.len(), expected, "spp {spp}");
                assert_eq!(up.n_cycles(), expected - 1);
                let tz = up.zero_upcrossing_period_s.expect("crossings");
                assert!((tz / period - 1.0).abs() < 2e-5, "spp {spp}: Tz {tz}");
                let (mut worst_amp, mut worst_raw, mut worst_t) = (0.0f64, 0.0f64, 0.0f64);
                let mut worst_period = 0.0f64;
                for c in &up.cycles {
                    assert!(
                        (c.period_s / period - 1.0).abs() < tol_period,
                        "spp {spp}: {c:?}"
                    );
                    worst_period = worst_period.max((c.period_s / period - 1.0).abs());
                    worst_amp = worst_amp.max((c.max / amp - 1.0).abs());
                    worst_amp = worst_amp.max((-c.min / amp - 1.0).abs());
                    // The sample maximum of the cycle, unrefined.
                    let lo = (c.start_s / dt).ceil() as usize;
                    let hi = (c.end_s / dt).floor() as usize;
                    let raw = x[lo..=hi].iter().copied().fold(f64::MIN, f64::max);
                    worst_raw = worst_raw.max(1.0 - raw / amp);
                    // True peak time: w t + φ = π/2 (mod 2π) within the cycle.
                    let t_peak = c.start_s + period / 4.0;
                    worst_t = worst_t.max((c.t_max_s - t_peak).abs() / period);
                }
                assert!(
                    worst_amp < tol_amp,
                    "spp {spp}: amplitude error {worst_amp}"
                );
                assert!(worst_t < 0.01, "spp {spp}: peak time error {worst_t} T");
                if trial == 0 && mean.is_some() {
                    eprintln!(
                        "sine {spp} spp: refined amplitude error {worst_amp:.2e} (raw {worst_raw:.2e}), \
                         peak time error {worst_t:.1e} T, cycle period error {worst_period:.1e} \
                         (bound {tol_period:.1e}), Tz error {:.1e}",
                        tz / period - 1.0
                    );
                }
                // Without refinement the test would fail: the raw peaks miss by more (checked
                // where the samples sweep every phase of the peak, non-integer spp).
                if spp.fract() != 0.0 {
                    assert!(worst_raw > 3.0 * tol_amp, "spp {spp}: {worst_raw}");
                }
            }
            let e = record_abs_maximum(&x, dt).expect("valid record");
            assert!((e.abs_max / amp - 1.0).abs() < tol_amp, "spp {spp}: {e:?}");
        }
    }
}

#[test]
fn narrow_band_peaks_are_rayleigh() {
    let (sigma, omega0, dt) = (0.1, 0.5, 1.0);
    let x = narrow_band(
        "paroll-tests:statistics:narrow",
        0,
        sigma,
        omega0,
        0.2,
        dt,
        200_000,
    );
    let up = upcrossing_analysis(&x, dt, None).expect("valid record");
    let s = up.std_dev;
    assert!((s / sigma - 1.0).abs() < 0.03, "record σ {s}");
    let peaks = up.maxima_distribution().expect("cycles").values;
    // Successive peaks of a narrow band are correlated (the envelope lasts ≈ 2π/Δω = 63 s, five
    // cycles); every 10th peak is nearly independent, which makes the p-value meaningful.
    let thin: Vec<f64> = {
        let p = up.peak_amplitudes();
        let mut t: Vec<f64> = p.iter().step_by(10).copied().collect();
        t.sort_by(f64::total_cmp);
        t
    };
    let d = ks_distance(&peaks, |v| rayleigh_cdf(v, s));
    let d_thin = ks_distance(&thin, |v| rayleigh_cdf(v, s));
    let p_thin = kolmogorov_p_value(d_thin, thin.len());
    let d_wrong = ks_distance(&peaks, |v| rayleigh_cdf(v, 1.2 * s));
    let d_wrong_thin = ks_distance(&thin, |v| rayleigh_cdf(v, 1.2 * s));
    let p_wrong_thin = kolmogorov_p_value(d_wrong_thin, thin.len());
    eprintln!(
        "narrow band: {} peaks, Tz {:.3} s, σ {s:.4}; KS D {d:.4} (thinned {} peaks: D {d_thin:.4}, \
         p {p_thin:.3}); with 1.2σ: D {d_wrong:.4}, thinned p {p_wrong_thin:.1e}",
        peaks.len(),
        up.zero_upcrossing_period_s.unwrap_or(f64::NAN),
        thin.len()
    );
    assert!(peaks.len() > 15_000);
    assert!(d < 0.02, "{d}");
    assert!(p_thin > 0.01, "{p_thin}"); // not rejected at the 1 % level
    assert!(d_wrong > 0.1, "{d_wrong}");
    assert!(p_wrong_thin < 1e-6, "{p_wrong_thin}");
    let tz = up.zero_upcrossing_period_s.expect("crossings");
    assert!((tz * omega0 / (2.0 * PI) - 1.0).abs() < 0.01, "Tz {tz}");
}

#[test]
fn weibull_route_recovers_the_rayleigh_maximum() {
    let sigma = 0.1;
    // (a) Independent Rayleigh peaks.
    let mut rng = RealizationRng::new("paroll-tests:statistics:rayleigh", 0);
    let peaks: Vec<f64> = (0..5000).map(|_| rayleigh(&mut rng, sigma)).collect();
    let n_cycles = 300.0;
    let exact = rayleigh_max_median(sigma, n_cycles);
    for (u, model) in [
        (0.0, WeibullModel::TwoParameter),
        (sigma, WeibullModel::TwoParameter),
        (sigma, WeibullModel::ThreeParameter),
    ] {
        let f = fit_weibull(&peaks, u, model).expect("fit");
        let m = f.median_maximum(n_cycles).expect("median above threshold");
        eprintln!(
            "iid Rayleigh, {model:?} u = {u}: k {:.3}, α {:.4}, γ {:.4}, KS {:.4}; median max {m:.4} \
             vs {exact:.4} ({:+.2} %)",
            f.shape,
            f.scale,
            f.location,
            f.ks_distance,
            100.0 * (m / exact - 1.0)
        );
        assert!(
            (m / exact - 1.0).abs() < 0.03,
            "{model:?} {u}: {m} vs {exact}"
        );
        if model == WeibullModel::TwoParameter {
            assert!((f.shape - 2.0).abs() < 0.1, "{f:?}");
            assert!(
                (f.scale / (2f64.sqrt() * sigma) - 1.0).abs() < 0.03,
                "{f:?}"
            );
        }
        assert!(f.ks_p_value > 0.05, "{f:?}");
    }
    // (b) The record route: peaks of a narrow-band record, N = cycles in one hour.
    let dt = 1.0;
    let x = narrow_band(
        "paroll-tests:statistics:narrow",
        1,
        sigma,
        0.5,
        0.2,
        dt,
        100_000,
    );
    let up = upcrossing_analysis(&x, dt, None).expect("valid record");
    let n_hour = up.cycles_per_hour().expect("crossings");
    let exact = rayleigh_max_median(sigma, n_hour);
    // All peaks (u = 0) and the peaks above σ; the second fits the tail only and is the noisier
    // (measured over six seeds: −2.2 … +0.1 % with u = 0, −3.4 … +0.4 % with u = σ).
    for (u, tol) in [(0.0, 0.03), (sigma, 0.04)] {
        let f = fit_weibull(&up.peak_amplitudes(), u, WeibullModel::TwoParameter).expect("fit");
        let m = f.median_maximum(n_hour).expect("median");
        let mode = f.most_probable_maximum(n_hour).expect("mode");
        let asymptotic = sigma * (2.0 * n_hour.ln()).sqrt();
        eprintln!(
            "narrow band record, u = {u}: N {n_hour:.1}/h, k {:.3}, KS {:.4}; median max {m:.4} \
             vs {exact:.4} ({:+.2} %), most probable {mode:.4} vs σ√(2 ln N) {asymptotic:.4}",
            f.shape,
            f.ks_distance,
            100.0 * (m / exact - 1.0),
        );
        assert!((f.shape - 2.0).abs() < 0.2, "{f:?}");
        assert!((m / exact - 1.0).abs() < tol, "{m} vs {exact}");
        assert!(mode < m && (mode / asymptotic - 1.0).abs() < 0.04, "{mode}");
    }
}

#[test]
fn twenty_one_hour_maxima_bracket_the_rayleigh_median() {
    // (a) Twenty maxima of N = 300 independent Rayleigh peaks: the closed-form median lies in
    // the order-statistics interval, and so does the Gumbel median.
    let sigma = 0.1;
    let mut rng = RealizationRng::new("paroll-tests:statistics:iid-hours", 0);
    let maxima: Vec<f64> = (0..20)
        .map(|_| {
            (0..300)
                .map(|_| rayleigh(&mut rng, sigma))
                .fold(0.0, f64::max)
        })
        .collect();
    let exact = rayleigh_max_median(sigma, 300.0);
    let e = median_maximum(&maxima, 0.9).expect("20 maxima");
    eprintln!(
        "20 iid maxima of 300: median {:.4}, 90 % interval [{:.4}, {:.4}] (ranks {:?}, coverage \
         {:.4}), Gumbel median {:.4}; closed form {exact:.4}",
        e.median_rad,
        e.ci_lower_rad,
        e.ci_upper_rad,
        e.ci_ranks,
        e.confidence_achieved,
        e.gumbel_median_rad.unwrap_or(f64::NAN)
    );
    assert!(e.warnings.is_empty(), "{:?}", e.warnings);
    assert_eq!(e.ci_ranks, (6, 15));
    assert!(e.ci_lower_rad <= exact && exact <= e.ci_upper_rad, "{e:?}");
    let g = e.gumbel_median_rad.expect("Gumbel");
    assert!(e.ci_lower_rad <= g && g <= e.ci_upper_rad, "{e:?}");
    assert!((g / exact - 1.0).abs() < 0.08, "{g} vs {exact}");

    // (b) Twenty one-hour records of a 20 %-bandwidth narrow-band process (Tz ≈ 12.6 s, ≈ 286
    // cycles an hour): the peaks come in groups (the envelope lasts ≈ 63 s), so the one-hour
    // maximum is below the independent-peak prediction F^N — why App 2 [3.4.2] says "with care"
    // and Sec 1 [3.3.3] takes the median of the realizations' maxima.
    let (omega0, dt) = (0.5, 1.0);
    let mut maxima = Vec::new();
    let mut cycles = 0.0;
    for i in 0..20 {
        let x = narrow_band(
            "paroll-tests:statistics:hour",
            i,
            sigma,
            omega0,
            0.2,
            dt,
            3601,
        );
        maxima.push(record_abs_maximum(&x, dt).expect("valid").abs_max);
        cycles += upcrossing_analysis(&x, dt, Some(0.0))
            .expect("valid")
            .cycles_per_hour()
            .expect("crossings");
    }
    let n_hour = cycles / 20.0;
    let independent = rayleigh_max_median(sigma, n_hour);
    let e = median_maximum(&maxima, 0.9).expect("20 maxima");
    let g = e.gumbel_median_rad.expect("Gumbel");
    eprintln!(
        "20 narrow-band one-hour maxima: median {:.4} in [{:.4}, {:.4}], Gumbel {g:.4}; \
         independent-peak median for N = {n_hour:.0}: {independent:.4}",
        e.median_rad, e.ci_lower_rad, e.ci_upper_rad
    );
    assert!(e.ci_lower_rad <= g && g <= e.ci_upper_rad, "{e:?}");
    assert!(e.ci_upper_rad < independent, "{e:?}");
}

#[test]
fn gumbel_fit_recovers_known_parameters() {
    let (mu, beta, n) = (0.15, 0.02, 1000);
    let mut rng = RealizationRng::new("paroll-tests:statistics:gumbel", 0);
    let x: Vec<f64> = (0..n)
        .map(|_| mu - beta * (-(rng.uniform().max(1e-300)).ln()).ln())
        .collect();
    // Asymptotic standard errors of the MLE: 1.05·β/√n (μ), 0.78·β/√n (β).
    let (se_mu, se_beta) = (
        1.05 * beta / (n as f64).sqrt(),
        0.78 * beta / (n as f64).sqrt(),
    );
    let true_median = mu - beta * std::f64::consts::LN_2.ln();
    for f in [
        fit_gumbel_mle(&x).expect("fit"),
        fit_gumbel_pwm(&x).expect("fit"),
    ] {
        eprintln!(
            "Gumbel {:?}: μ {:.5} ({:+.1} SE), β {:.5} ({:+.1} SE), median {:.5} vs {true_median:.5}, KS {:.4}",
            f.method,
            f.location,
            (f.location - mu) / se_mu,
            f.scale,
            (f.scale - beta) / se_beta,
            f.median(),
            f.ks_distance
        );
        assert!((f.location - mu).abs() < 4.0 * se_mu, "{f:?}");
        assert!((f.scale - beta).abs() < 4.0 * 1.2 * se_beta, "{f:?}");
        assert!((f.median() - true_median).abs() < 4.0 * se_mu, "{f:?}");
        assert!((f.median() - (f.location - f.scale * 2f64.ln().ln())).abs() < 1e-15);
        assert!(kolmogorov_p_value(f.ks_distance, n) > 0.05);
    }
    assert_eq!(
        fit_gumbel_mle(&x).expect("fit").method,
        GumbelMethod::MaximumLikelihood
    );
    // A clearly non-Gumbel sample (uniform) fits far worse.
    let u: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
    let fu = fit_gumbel_mle(&u).expect("fit");
    assert!(fu.ks_distance > 0.04, "{fu:?}");
}

#[test]
fn order_statistics_interval_covers_at_its_exact_level() {
    // True median of the maximum of 50 Rayleigh(1) peaks, the law of the maxima drawn here.
    let exact = rayleigh_max_median(1.0, 50.0);
    for (n, conf) in [(20usize, 0.90), (25, 0.90), (11, 0.80)] {
        let trials = 2000;
        let mut rng = RealizationRng::new("paroll-tests:statistics:coverage", n as u32);
        let mut hit = 0;
        let mut achieved = 0.0;
        for _ in 0..trials {
            let maxima: Vec<f64> = (0..n)
                .map(|_| (0..50).map(|_| rayleigh(&mut rng, 1.0)).fold(0.0, f64::max))
                .collect();
            let e = median_maximum(&maxima, conf).expect("valid");
            achieved = e.confidence_achieved;
            if e.ci_lower_rad <= exact && exact <= e.ci_upper_rad {
                hit += 1;
            }
        }
        let cov = hit as f64 / trials as f64;
        let sd = (achieved * (1.0 - achieved) / trials as f64).sqrt();
        eprintln!("coverage n {n} at {conf}: empirical {cov:.4}, exact {achieved:.4} (±{sd:.4})");
        assert!(achieved >= conf);
        assert!(
            (cov - achieved).abs() < 3.5 * sd,
            "n {n}: {cov} vs {achieved}"
        );
    }
}

#[test]
fn fewer_than_twenty_maxima_are_flagged_and_serialised() {
    let e = median_maximum(&[0.10, 0.12, 0.11, 0.15, 0.09], 0.9).expect("five maxima");
    assert_eq!(e.median_rad, 0.11);
    assert!(
        e.warnings
            .contains(&MaximumWarning::FewerThanRequired { n: 5, required: 20 })
    );
    // [min, max] of 5 covers 1 − 2/32 = 0.9375 ≥ 0.9.
    assert_eq!(e.ci_ranks, (1, 5));
    let e = median_maximum(&[0.10, 0.12, 0.11, 0.15], 0.9).expect("four maxima");
    assert!((e.median_rad - 0.115).abs() < 1e-15);
    assert!(
        e.warnings
            .iter()
            .any(|w| matches!(w, MaximumWarning::IntervalBelowNominal { .. }))
    );
    let json = serde_json::to_value(&e).expect("serialisable");
    for key in [
        "median_rad",
        "ci_lower_rad",
        "ci_upper_rad",
        "gumbel_median_rad",
        "warnings",
    ] {
        assert!(json.get(key).is_some(), "{key} in {json}");
    }
    let back: MaximumEstimate = serde_json::from_value(json).expect("round trip");
    assert_eq!(back, e);
}

#[test]
fn bad_input_is_a_clear_error() {
    let ok = [0.0, 1.0, 0.0, -1.0, 0.0];
    let msg = |e: StatisticsError| e.to_string();
    let e = upcrossing_analysis(&[], 0.1, None).expect_err("empty");
    assert_eq!(e, StatisticsError::Empty { what: "record" });
    assert!(msg(e).contains("record"));
    let e = upcrossing_analysis(&[0.0, f64::NAN, 1.0], 0.1, None).expect_err("NaN");
    assert!(
        matches!(e, StatisticsError::NonFinite { index: 1, .. }),
        "{e}"
    );
    assert!(msg(e).contains("index 1"));
    for dt in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        let e = upcrossing_analysis(&ok, dt, None).expect_err("dt");
        assert!(msg(e).contains("dt_s"));
        assert!(record_abs_maximum(&ok, dt).is_err());
    }
    assert!(upcrossing_analysis(&ok, 0.1, Some(f64::NAN)).is_err());
    assert!(record_abs_maximum(&[], 0.1).is_err());
    assert!(record_abs_maximum(&[f64::INFINITY], 0.1).is_err());
    // A record without two crossings is not an error: no cycles, no period.
    let flat = upcrossing_analysis(&[1.0; 10], 0.1, None).expect("flat record");
    assert_eq!((flat.n_cycles(), flat.zero_upcrossing_period_s), (0, None));
    assert!(flat.maxima_distribution().is_none());

    let e = median_maximum(&[], 0.9).expect_err("no maxima");
    assert!(msg(e).contains("one-hour maxima"));
    let e = median_maximum(&[0.1], 0.9).expect_err("one maximum");
    assert_eq!(
        e,
        StatisticsError::TooFew {
            what: "one-hour maxima",
            got: 1,
            needed: 2
        }
    );
    assert!(median_maximum(&[0.1, f64::NAN], 0.9).is_err());
    assert!(median_maximum(&[0.1, 0.2], 1.5).is_err());
    assert!(fit_gumbel_mle(&[0.1]).is_err());
    assert!(matches!(
        fit_gumbel_mle(&[0.1, 0.1, 0.1]),
        Err(StatisticsError::NoSpread { .. })
    ));
    assert!(fit_weibull(&[0.1, f64::NAN], 0.0, WeibullModel::TwoParameter).is_err());
    let e = fit_weibull(&[0.1, 0.2, 0.3], 0.0, WeibullModel::TwoParameter).expect_err("too few");
    assert!(msg(e).contains("peaks above the threshold"));
}
