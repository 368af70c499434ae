//! Full fits of 2001 positions (1000 segments) of the seeded helical motion (with its
//! derivative data, and pose-only) and of a random walk of rotations, one pose evaluation,
//! and batch sampling of 100 000 poses into a buffer.
//!
//! `motion/fit_*` run single-threaded (inside a one-thread rayon pool when the `parallel`
//! feature is on); `motion/fit_*_parallel/1000` use every core.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use nalgebra::Isometry3;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use rational_motion::{Coupling, FitOptions, HermiteData, Method, fit};
use rational_motion_benches::{data, pose_only_data, random_walk, single_threaded};
use std::hint::black_box;

fn fits(c: &mut Criterion) {
    let d = data(2001);
    let mut g = c.benchmark_group("motion");
    g.sample_size(30);
    let cases = [
        ("fit_natural", Method::Natural),
        ("fit_deg5_local", Method::Degree5(Coupling::Local)),
        ("fit_deg5_coupled", Method::Degree5(Coupling::Coupled)),
        ("fit_deg6_local", Method::Degree6(Coupling::Local)),
    ];
    for (name, method) in cases {
        let options = FitOptions::DEFAULT.with_method(method);
        g.bench_with_input(BenchmarkId::new(name, 1000), &options, |b, o| {
            single_threaded(|| b.iter(|| fit(black_box(&d), o).unwrap()))
        });
        #[cfg(feature = "parallel")]
        g.bench_with_input(
            BenchmarkId::new(format!("{name}_parallel"), 1000),
            &options,
            |b, o| b.iter(|| fit(black_box(&d), o).unwrap()),
        );
    }
    // pose-only: estimated velocities and the closed form where they are trustworthy (the
    // helical motion: every segment), and the SciPy users' random walk (mostly chosen)
    // a recorded log of 20 000 timed poses (300 Hz, noise, rounding, holds, late frames):
    // validation and the key layout's fit, as a user calls them (against SciPy's CubicSpline
    // + RotationSpline build on the same keys: benches/compare)
    let log = rational_motion_benches::recorded_log();
    g.bench_function(BenchmarkId::new("fit_log", log.len()), |b| {
        single_threaded(|| {
            b.iter(|| {
                fit(
                    &HermiteData::new(black_box(&log)).unwrap(),
                    &FitOptions::DEFAULT,
                )
                .unwrap()
            })
        })
    });
    let pose_only = pose_only_data(2001);
    let walk = HermiteData::new(&random_walk(2001, 0)).unwrap();
    for (name, data) in [("fit_pose_only", &pose_only), ("fit_pose_only_walk", &walk)] {
        g.bench_with_input(BenchmarkId::new(name, 1000), data, |b, d| {
            single_threaded(|| b.iter(|| fit(black_box(d), &FitOptions::DEFAULT).unwrap()))
        });
    }
    g.finish();
    // the cost per key of the same random walk from 10³ to 10⁶ keys (throughput in keys):
    // the key layout is linear in the keys (tridiagonal splines, one pass per segment), so
    // the time per key should stay flat; the data are built outside the timing
    let mut g = c.benchmark_group("motion/fit_pose_only_walk_per_key");
    g.sample_size(10);
    for keys in [1_000, 10_000, 100_000, 1_000_000] {
        let walk = HermiteData::new(&random_walk(keys, 0)).unwrap();
        g.throughput(criterion::Throughput::Elements(keys as u64));
        g.bench_with_input(BenchmarkId::from_parameter(keys), &walk, |b, d| {
            single_threaded(|| b.iter(|| fit(black_box(d), &FitOptions::DEFAULT).unwrap()))
        });
    }
    g.finish();
}

fn evaluation(c: &mut Criterion) {
    let m = fit(&data(2001), &FitOptions::DEFAULT).unwrap();
    let mut rng = StdRng::seed_from_u64(7);
    let us: Vec<f64> = (0..1024).map(|_| rng.random_range(0.0..1000.0)).collect();
    let mut i = 0;
    c.bench_function("motion/pose", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            m.pose(black_box(us[i])).unwrap()
        })
    });
    // the same motion with key times (τ = 0.01 ℓ²: unevenly spaced), one pose at a time
    let timed = rational_motion_benches::timed_poses(2001);
    let mt = fit(&HermiteData::new(&timed).unwrap(), &FitOptions::DEFAULT).unwrap();
    let (a, b) = mt.time_range().unwrap();
    let taus: Vec<f64> = (0..1024).map(|_| rng.random_range(a..b)).collect();
    c.bench_function("motion/pose_at_time", |bench| {
        bench.iter(|| {
            i = (i + 1) & 1023;
            mt.at_time(black_box(taus[i])).unwrap()
        })
    });
    // `pose` on that motion (2000 segments, twice `motion/pose`'s: its cache misses are
    // `pose_at_time`'s too), at the parameters of those times: what the time map adds
    let us: Vec<f64> = taus
        .iter()
        .map(|t| mt.parameter_at_time(*t).unwrap().0)
        .collect();
    c.bench_function("motion/pose_timed_motion", |bench| {
        bench.iter(|| {
            i = (i + 1) & 1023;
            mt.pose(black_box(us[i])).unwrap()
        })
    });
    let mut g = c.benchmark_group("motion");
    let k = 100; // 100 poses per segment: 100 001 poses
    let mut out = vec![Isometry3::identity(); m.segment_count() * k + 1];
    g.bench_function(BenchmarkId::new("sample", 100_000), |b| {
        b.iter(|| m.sample_uniform_into(k, black_box(&mut out)).unwrap())
    });
    // the batch at the same 100 001 parameters (four poses of a segment side by side, with
    // the vector instructions chosen at run time), beside the scalar path: `pose` one by one
    let us: Vec<f64> = m.uniform_parameters(k).collect();
    g.throughput(criterion::Throughput::Elements(us.len() as u64));
    g.bench_function(BenchmarkId::new("poses_into", us.len()), |b| {
        b.iter(|| m.poses_into(black_box(&us), &mut out).unwrap())
    });
    g.bench_function(BenchmarkId::new("poses_scalar", us.len()), |b| {
        b.iter(|| {
            for (u, o) in black_box(&us).iter().zip(out.iter_mut()) {
                *o = m.pose(*u).unwrap();
            }
        })
    });
    // batch evaluation at 100 001 increasing times (a log's samples, a camera's frames): the
    // piece search starts at the previous time's piece, two poses a step
    let times: Vec<f64> = (0..out.len())
        .map(|j| a + (b - a) * j as f64 / (out.len() - 1) as f64)
        .collect();
    g.throughput(criterion::Throughput::Elements(times.len() as u64));
    g.bench_function(
        BenchmarkId::new("poses_at_times_into", times.len()),
        |bench| bench.iter(|| mt.poses_at_times_into(black_box(&times), &mut out).unwrap()),
    );
    g.finish();
}

criterion_group!(benches, fits, evaluation);
criterion_main!(benches);
