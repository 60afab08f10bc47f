//! Weibull law of the cycle peaks above a threshold and the N-cycle maximum it implies (NR 667
//! App 2 [3.4.2]: "a Weibull may be fitted to extrapolate, with care"; App 2 \[4\]).
//!
//! ## Model
//! Of the n peaks of a record (cycle maxima above the mean, [`super::UpcrossingAnalysis`]), the
//! nᵤ above a threshold u are fitted; the fraction above is pᵤ = nᵤ/n. Above u the peak law is
//!
//!   1 − F(x) = pᵤ · exp(−[((x − γ)/α)^k − ((u − γ)/α)^k]),   x ≥ u,
//!
//! a Weibull of shape k, scale α and location γ, left-truncated at u (for u at or below γ, the
//! plain Weibull). [`WeibullModel::TwoParameter`] fixes γ = 0 (a Rayleigh law is k = 2,
//! α = √2·σ); [`WeibullModel::ThreeParameter`] fits γ ∈ [u − 4·(x_max − u), u] too. Only the peaks
//! above u enter the likelihood, which is the conditional one of a truncated law:
//!
//!   ℓ = nᵤ·ln k − nᵤ·k·ln α + (k − 1)·Σ ln(xᵢ − γ) − Σ [((xᵢ − γ)/α)^k − ((u − γ)/α)^k],
//!
//! maximised in α in closed form (α^k = Σ[(xᵢ − γ)^k − (u − γ)^k]/nᵤ), then in k (and γ) by a
//! grid and golden-section search. The fit quality is the Kolmogorov–Smirnov distance of the
//! peaks above u to the fitted conditional law.
//!
//! ## N-cycle maximum
//! With N independent peaks (N = 3600 s / Tz for one hour), P(max < x) = F(x)^N. The median
//! maximum solves F(x)^N = ½, i.e. 1 − F(x) = 1 − 2^(−1/N); the most probable maximum is the mode
//! of N·F^(N−1)·f, where, with z = ((x − γ)/α)^k, z·[(N − 1)(1 − F)/F − 1] + (k − 1)/k = 0.
//! "With care": the fit is extrapolated beyond the data, and F^N assumes independent peaks while
//! the peaks of a narrow-band record come in groups (one envelope lasts ≈ 2π/Δω). The peak law
//! itself is right (for a 20 %-bandwidth Gaussian process the cycle maxima pass a KS test against
//! Rayleigh and the Weibull fit gives k ≈ 2), but the one-hour maximum is lower than F^N says:
//! in `tests/statistics.rs`, 20 one-hour records of such a process (≈ 286 cycles an hour) have a
//! median maximum of 3.05σ, with the whole 90 % interval below the independent-peak 3.47σ. Roll
//! near resonance is narrower-band still. These values are therefore an estimate to compare with
//! the realizations' direct median ([`super::median_maximum`]), not to replace it.

use super::{StatisticsError, check_values, kolmogorov_p_value, ks_distance, sorted};
use serde::{Deserialize, Serialize};

/// Which Weibull law is fitted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum WeibullModel {
    /// Shape and scale, location γ = 0 (needs a threshold u ≥ 0).
    TwoParameter,
    /// Shape, scale and location γ (γ ≤ u).
    ThreeParameter,
}

/// A Weibull law fitted to the peaks above a threshold (values in the unit of the peaks).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WeibullFit {
    /// Which law.
    pub model: WeibullModel,
    /// Shape k (2 for Rayleigh peaks of a narrow-band Gaussian process).
    pub shape: f64,
    /// Scale α, peak unit.
    pub scale: f64,
    /// Location γ, peak unit (0 for [`WeibullModel::TwoParameter`]).
    pub location: f64,
    /// Threshold u: only peaks above it were fitted, peak unit.
    pub threshold: f64,
    /// All peaks given.
    pub n_peaks: usize,
    /// Peaks above the threshold (fitted).
    pub n_above: usize,
    /// Fraction of the peaks above the threshold, pᵤ = n_above / n_peaks.
    pub fraction_above: f64,
    /// Maximised conditional log-likelihood.
    pub log_likelihood: f64,
    /// Kolmogorov–Smirnov distance of the peaks above u to the fitted conditional law.
    pub ks_distance: f64,
    /// Asymptotic Kolmogorov p-value of that distance with n_above values (nominal: the
    /// parameters were fitted and successive peaks are correlated, see
    /// [`super::kolmogorov_p_value`]).
    pub ks_p_value: f64,
}

/// Peaks above the threshold needed for a fit.
const MIN_ABOVE: usize = 5;

/// z = ((x − γ)/α)^k.
fn zk(x: f64, gamma: f64, alpha: f64, k: f64) -> f64 {
    ((x - gamma).max(0.0) / alpha).powf(k)
}

impl WeibullFit {
    /// Probability 1 − F(x) that a peak exceeds x, for x ≥ threshold (the model is fitted only
    /// there; below it the formula is extrapolated and capped at 1).
    pub fn exceedance(&self, x: f64) -> f64 {
        let zu = zk(self.threshold, self.location, self.scale, self.shape);
        let z = zk(x, self.location, self.scale, self.shape);
        (self.fraction_above * (-(z - zu)).exp()).min(1.0)
    }

    /// Peak distribution F(x) = 1 − [`WeibullFit::exceedance`], for x ≥ threshold.
    pub fn cdf(&self, x: f64) -> f64 {
        1.0 - self.exceedance(x)
    }

    /// Distribution of a peak given that it exceeds the threshold, F(x | x > u).
    pub fn conditional_cdf(&self, x: f64) -> f64 {
        1.0 - self.exceedance(x) / self.fraction_above
    }

    /// The peak x exceeded with probability `q` (0 < q ≤ pᵤ), i.e. 1 − F(x) = q.
    fn exceedance_quantile(&self, q: f64) -> Result<f64, StatisticsError> {
        if !(q > 0.0 && q <= self.fraction_above) {
            return Err(StatisticsError::OutsideModel(format!(
                "peak exceeded with probability {q:.3e} lies below the threshold {} \
                 (only a fraction {:.3e} of the peaks is modelled): lower the threshold",
                self.threshold, self.fraction_above
            )));
        }
        let zu = zk(self.threshold, self.location, self.scale, self.shape);
        let z = zu + (self.fraction_above / q).ln();
        Ok(self.location + self.scale * z.powf(1.0 / self.shape))
    }

    /// The maximum x of `n_cycles` independent peaks with P(max < x) = F(x)^N = `p`.
    ///
    /// Errors: N < 1 or p not in (0, 1) (OutOfRange), or the quantile below the threshold
    /// (OutsideModel).
    pub fn maximum_quantile(&self, n_cycles: f64, p: f64) -> Result<f64, StatisticsError> {
        check_n_cycles(n_cycles)?;
        if !(p > 0.0 && p < 1.0) {
            return Err(StatisticsError::OutOfRange {
                name: "p",
                value: p,
                allowed: "a probability strictly between 0 and 1",
            });
        }
        // 1 − p^(1/N), accurate for large N.
        let q = -(p.ln() / n_cycles).exp_m1();
        self.exceedance_quantile(q)
    }

    /// Median of the maximum of `n_cycles` peaks: F(x)^N = 0.5 (for one hour, N = 3600 s / Tz).
    pub fn median_maximum(&self, n_cycles: f64) -> Result<f64, StatisticsError> {
        self.maximum_quantile(n_cycles, 0.5)
    }

    /// Most probable maximum (mode of the density N·F^(N−1)·f) of `n_cycles` peaks.
    ///
    /// Errors: N < 1, or the mode at or below the threshold (OutsideModel).
    pub fn most_probable_maximum(&self, n_cycles: f64) -> Result<f64, StatisticsError> {
        check_n_cycles(n_cycles)?;
        let (k, n) = (self.shape, n_cycles);
        let zu = zk(self.threshold, self.location, self.scale, k);
        let h = |z: f64| {
            let s = self.fraction_above * (-(z - zu)).exp();
            z * ((n - 1.0) * s / (1.0 - s) - 1.0) + (k - 1.0) / k
        };
        // At z = zᵤ (or just above 0 without truncation) h > 0 unless the mode is below u.
        let mut lo = zu.max(1e-300);
        if h(lo).is_nan() || h(lo) <= 0.0 {
            return Err(StatisticsError::OutsideModel(format!(
                "most probable maximum of {n} peaks at or below the threshold {}",
                self.threshold
            )));
        }
        let mut hi = lo + 1.0;
        let mut i = 0;
        while h(hi) > 0.0 && i < 200 {
            hi = lo + 2.0 * (hi - lo);
            i += 1;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if h(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo <= 1e-13 * hi {
                break;
            }
        }
        let z = 0.5 * (lo + hi);
        Ok(self.location + self.scale * z.powf(1.0 / k))
    }
}

fn check_n_cycles(n_cycles: f64) -> Result<(), StatisticsError> {
    if n_cycles.is_finite() && n_cycles >= 1.0 {
        Ok(())
    } else {
        Err(StatisticsError::OutOfRange {
            name: "n_cycles",
            value: n_cycles,
            allowed: "a finite number of cycles ≥ 1",
        })
    }
}

/// Golden-section maximisation of `f` on [a, b] (a unimodal bracket), returns (x, f(x)).
fn golden_max(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64, iters: usize) -> (f64, f64) {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..iters {
        if fc >= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = f(d);
        }
    }
    if fc >= fd { (c, fc) } else { (d, fd) }
}

/// Grid search of `f` on [a, b] with `n` points, then golden section in the best cell.
fn grid_golden_max(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize, iters: usize) -> (f64, f64) {
    let h = (b - a) / (n - 1) as f64;
    let mut best = (a, f64::NEG_INFINITY);
    for i in 0..n {
        let x = a + h * i as f64;
        let v = f(x);
        if v > best.1 {
            best = (x, v);
        }
    }
    let (lo, hi) = ((best.0 - h).max(a), (best.0 + h).min(b));
    let g = golden_max(&f, lo, hi, iters);
    if g.1 >= best.1 { g } else { best }
}

/// For a fixed location γ: the (ln k, α, ℓ) maximising the conditional likelihood of the
/// exceedances `x` (all > u > γ or u ≤ γ < x) truncated at u.
fn profile_in_shape(x: &[f64], u: f64, gamma: f64) -> (f64, f64, f64) {
    let n = x.len() as f64;
    // Scale the excesses by their largest so that y^k stays finite for large k.
    let s = x.iter().map(|v| v - gamma).fold(0.0, f64::max);
    let y: Vec<f64> = x.iter().map(|v| (v - gamma) / s).collect();
    let c = ((u - gamma) / s).max(0.0);
    let sum_ln_y: f64 = y.iter().map(|v| v.ln()).sum();
    let sk = |k: f64| -> f64 {
        let ck = c.powf(k);
        y.iter().map(|v| v.powf(k) - ck).sum::<f64>()
    };
    // ℓ(k) = n ln k − n ln(S(k)/n) + (k − 1) Σ ln y − n − n ln s.
    let ll = |lnk: f64| -> f64 {
        let k = lnk.exp();
        let sv = sk(k);
        if sv.is_nan() || sv <= 0.0 {
            return f64::NEG_INFINITY;
        }
        n * k.ln() - n * (sv / n).ln() + (k - 1.0) * sum_ln_y - n - n * s.ln()
    };
    let (lnk, l) = grid_golden_max(ll, 0.1f64.ln(), 50f64.ln(), 40, 60);
    let k = lnk.exp();
    let alpha = s * (sk(k) / n).powf(1.0 / k);
    (k, alpha, l)
}

/// Fits a Weibull law to the `peaks` above `threshold` by maximum likelihood (NR 667 App 2
/// [3.4.2]); see the module documentation for the truncated model. `peaks` are all the peaks of
/// the record(s) (e.g. [`super::UpcrossingAnalysis::peak_amplitudes`]): their number sets the
/// fraction above the threshold.
///
/// Errors: empty or non-finite peaks, a non-finite threshold, a negative threshold for the
/// two-parameter law, fewer than 5 peaks above the threshold, no spread among them.
pub fn fit_weibull(
    peaks: &[f64],
    threshold: f64,
    model: WeibullModel,
) -> Result<WeibullFit, StatisticsError> {
    check_values("peaks", peaks)?;
    if !threshold.is_finite() || (model == WeibullModel::TwoParameter && threshold < 0.0) {
        return Err(StatisticsError::OutOfRange {
            name: "threshold",
            value: threshold,
            allowed: "finite, and ≥ 0 for the two-parameter (γ = 0) law",
        });
    }
    let above = sorted(
        &peaks
            .iter()
            .copied()
            .filter(|&v| v > threshold)
            .collect::<Vec<_>>(),
    );
    if above.len() < MIN_ABOVE {
        return Err(StatisticsError::TooFew {
            what: "peaks above the threshold",
            got: above.len(),
            needed: MIN_ABOVE,
        });
    }
    let (x_min, x_max) = (above[0], above[above.len() - 1]);
    if x_max == x_min {
        return Err(StatisticsError::NoSpread {
            what: "peaks above the threshold",
            value: x_min,
        });
    }
    let (gamma, (k, alpha, ll)) = match model {
        WeibullModel::TwoParameter => (0.0, profile_in_shape(&above, threshold, 0.0)),
        WeibullModel::ThreeParameter => {
            let lo = threshold - 4.0 * (x_max - threshold);
            // γ = u is allowed (exceedances strictly above u).
            let hi = threshold; // < x_min: every fitted peak lies strictly above u
            let (g, _) =
                grid_golden_max(|g| profile_in_shape(&above, threshold, g).2, lo, hi, 24, 40);
            (g, profile_in_shape(&above, threshold, g))
        }
    };
    let mut fit = WeibullFit {
        model,
        shape: k,
        scale: alpha,
        location: gamma,
        threshold,
        n_peaks: peaks.len(),
        n_above: above.len(),
        fraction_above: above.len() as f64 / peaks.len() as f64,
        log_likelihood: ll,
        ks_distance: f64::NAN,
        ks_p_value: f64::NAN,
    };
    fit.ks_distance = ks_distance(&above, |v| fit.conditional_cdf(v));
    fit.ks_p_value = kolmogorov_p_value(fit.ks_distance, above.len());
    Ok(fit)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Weibull quantiles at plotting positions i/(n+1).
    fn weibull_grid(n: usize, k: f64, alpha: f64, gamma: f64) -> Vec<f64> {
        (1..=n)
            .map(|i| gamma + alpha * (-(1.0 - i as f64 / (n as f64 + 1.0)).ln()).powf(1.0 / k))
            .collect()
    }

    #[test]
    fn recovers_the_law_of_a_quantile_grid() {
        let x = weibull_grid(2000, 1.7, 0.3, 0.0);
        let f = fit_weibull(&x, 0.0, WeibullModel::TwoParameter).expect("fit");
        assert!((f.shape - 1.7).abs() < 0.03, "{f:?}");
        assert!((f.scale - 0.3).abs() < 0.005, "{f:?}");
        assert!(f.ks_distance < 0.01, "{f:?}");
        // Truncated at the median of the peaks: same law, half the peaks.
        let u = 0.3 * std::f64::consts::LN_2.powf(1.0 / 1.7);
        let f = fit_weibull(&x, u, WeibullModel::TwoParameter).expect("fit");
        assert!((f.fraction_above - 0.5).abs() < 1e-3);
        assert!((f.shape - 1.7).abs() < 0.05, "{f:?}");
        assert!((f.scale - 0.3).abs() < 0.01, "{f:?}");
        // Three parameters on a shifted law.
        let x = weibull_grid(2000, 2.0, 1.0, 0.5);
        let f = fit_weibull(&x, 0.5, WeibullModel::ThreeParameter).expect("fit");
        assert!((f.location - 0.5).abs() < 0.05, "{f:?}");
        assert!((f.shape - 2.0).abs() < 0.15, "{f:?}");
    }

    #[test]
    fn quantiles_invert_the_law() {
        let x = weibull_grid(500, 2.0, 1.0, 0.0);
        let f = fit_weibull(&x, 0.5, WeibullModel::TwoParameter).expect("fit");
        let m = f.median_maximum(100.0).expect("above threshold");
        assert!((f.cdf(m).powf(100.0) - 0.5).abs() < 1e-9);
        let mode = f.most_probable_maximum(100.0).expect("above threshold");
        assert!(mode < m && mode > 0.8 * m, "{mode} {m}");
        // One cycle: the median peak is below a threshold at the 90 % quantile.
        let f = fit_weibull(&x, 1.5, WeibullModel::TwoParameter).expect("fit");
        assert!(matches!(
            f.median_maximum(1.0),
            Err(StatisticsError::OutsideModel(_))
        ));
        assert!(f.median_maximum(0.5).is_err());
        assert!(f.maximum_quantile(10.0, 1.0).is_err());
    }

    #[test]
    fn input_errors() {
        assert!(fit_weibull(&[], 0.0, WeibullModel::TwoParameter).is_err());
        assert!(fit_weibull(&[1.0, 2.0], 0.0, WeibullModel::TwoParameter).is_err());
        assert!(fit_weibull(&[1.0; 10], 0.0, WeibullModel::TwoParameter).is_err());
        assert!(fit_weibull(&[1.0, 2.0, 3.0, 4.0, 5.0], -1.0, WeibullModel::TwoParameter).is_err());
        assert!(
            fit_weibull(
                &[1.0, 2.0, 3.0, 4.0, 5.0],
                f64::NAN,
                WeibullModel::ThreeParameter
            )
            .is_err()
        );
    }
}
