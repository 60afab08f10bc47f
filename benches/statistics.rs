//! Statistics benchmarks: the reduction of one realization (a one-hour roll record at 20 Hz,
//! 72 001 samples: up-crossing analysis and absolute maximum), of one combination (20 one-hour
//! maxima: median, interval, Gumbel fit) and the Weibull fits of an hour's peaks.
//!
//! Run: `cargo bench --bench statistics`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use paroll::statistics::{
    WeibullModel, fit_weibull, median_maximum, record_abs_maximum, upcrossing_analysis,
};
use paroll::waves::seed::RealizationRng;
use std::f64::consts::PI;
use std::hint::black_box;

/// A narrow-band roll-like record: 100 cosines around ω = 0.25 rad/s (Tθ ≈ 25 s), σ = 0.1 rad.
fn record(dt: f64, n: usize) -> Vec<f64> {
    let mut rng = RealizationRng::new("paroll-bench:statistics", 0);
    let a = 0.1 * (2.0f64 / 100.0).sqrt();
    let mut x = vec![0.0; n];
    for i in 0..100 {
        let w = 0.25 * (0.9 + 0.2 * (i as f64 + rng.uniform()) / 100.0);
        let phi = 2.0 * PI * rng.uniform();
        for (j, v) in x.iter_mut().enumerate() {
            *v += a * (w * j as f64 * dt + phi).cos();
        }
    }
    x
}

fn bench(c: &mut Criterion) {
    let dt = 0.05;
    let x = record(dt, 72_001);
    let peaks = upcrossing_analysis(&x, dt, None)
        .expect("valid record")
        .peak_amplitudes();
    let maxima: Vec<f64> = (0..20)
        .map(|i| 0.3 + 0.01 * ((i * 7) % 20) as f64)
        .collect();
    let mut g = c.benchmark_group("statistics");
    g.throughput(Throughput::Elements(x.len() as u64));
    g.bench_function("upcrossing_one_hour_20hz", |b| {
        b.iter(|| upcrossing_analysis(black_box(&x), dt, None))
    });
    g.bench_function("abs_maximum_one_hour_20hz", |b| {
        b.iter(|| record_abs_maximum(black_box(&x), dt))
    });
    g.throughput(Throughput::Elements(20));
    g.bench_function("median_maximum_20", |b| {
        b.iter(|| median_maximum(black_box(&maxima), 0.9))
    });
    g.throughput(Throughput::Elements(peaks.len() as u64));
    g.bench_function("weibull_2p_one_hour_peaks", |b| {
        b.iter(|| fit_weibull(black_box(&peaks), 0.0, WeibullModel::TwoParameter))
    });
    g.bench_function("weibull_3p_one_hour_peaks", |b| {
        b.iter(|| fit_weibull(black_box(&peaks), 0.1, WeibullModel::ThreeParameter))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
