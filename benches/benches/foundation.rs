//! The building blocks the solvers spend their time in: 4×4 determinants (fast and
//! double-double) and one vector Gauss–Kronrod integration.

use criterion::{Criterion, criterion_group, criterion_main};
use rational_motion_poly::{Tolerance, integrate_adaptive};
use rational_motion_quat::{Accurate, ColumnMinors, Fast};
use rational_motion_testkit::spec;
use std::hint::black_box;

fn determinants(c: &mut Criterion) {
    let d = spec::three_positions();
    let cols = [
        d.velocities[0],
        d.rotations[0],
        d.rotations[1],
        d.rotations[2],
        d.velocities[1],
        d.velocities[2],
    ];
    c.bench_function("foundation/minors_fast", |b| {
        b.iter(|| ColumnMinors::<6, Fast>::new(black_box(&cols)).det([0, 1, 2, 3]))
    });
    c.bench_function("foundation/minors_accurate", |b| {
        b.iter(|| ColumnMinors::<6, Accurate>::new(black_box(&cols)).det([0, 1, 2, 3]))
    });
}

fn quadrature(c: &mut Criterion) {
    let tol = Tolerance::relative(1e-12);
    c.bench_function("foundation/gauss_kronrod_42", |b| {
        b.iter(|| {
            integrate_adaptive(0.0, 1.0, &tol, |t, out: &mut [f64; 42]| {
                let r = 1.0 + t * t * (0.5 - t);
                for (k, o) in out.iter_mut().enumerate() {
                    *o = (k as f64 * t).cos() / (r * r);
                }
            })
        })
    });
}

criterion_group!(benches, determinants, quadrature);
criterion_main!(benches);
