//! Data and our own timings for the SciPy comparison (`benches/compare/compare.py`).
//!
//! `cargo run --release -p rational-motion-benches --example compare_data -- DIR` writes
//! `DIR/keys.json` (the 2001 rotations of the benchmark motion, scalar first, at key times
//! 0, 1, …, 2000) and `DIR/ours.json` (median wall-clock times of our degree-5 fit of the
//! same positions and of 100 000 pose evaluations into a buffer, single-threaded).

use nalgebra::Isometry3;
use rational_motion::{FitOptions, fit};
use rational_motion_benches::{data, single_threaded};
use std::time::Instant;

const KEYS: usize = 2001;
const SAMPLES_PER_SEGMENT: usize = 100; // 1000 segments · 100 + 1 = 100 001 poses

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let dir = std::path::PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| ".".into()));
    std::fs::create_dir_all(&dir).unwrap();
    let d = data(KEYS);
    let keys: Vec<[f64; 4]> = d
        .rotations()
        .rotations()
        .iter()
        .map(|q| [q.w, q.i, q.j, q.k])
        .collect();
    std::fs::write(dir.join("keys.json"), serde_json::to_string(&keys).unwrap()).unwrap();

    let options = FitOptions::DEFAULT;
    // single-threaded, as SciPy is
    let (fit_times, motion) = single_threaded(|| {
        let mut times = Vec::new();
        let mut motion = None;
        for _ in 0..15 {
            let t = Instant::now();
            motion = Some(fit(&d, &options).unwrap());
            times.push(t.elapsed().as_secs_f64());
        }
        (times, motion.unwrap())
    });
    let mut out = vec![Isometry3::identity(); motion.segment_count() * SAMPLES_PER_SEGMENT + 1];
    let mut sample_times = Vec::new();
    for _ in 0..15 {
        let t = Instant::now();
        motion
            .sample_uniform_into(SAMPLES_PER_SEGMENT, &mut out)
            .unwrap();
        sample_times.push(t.elapsed().as_secs_f64());
    }
    std::hint::black_box(&out);
    let ours = serde_json::json!({
        "keys": KEYS,
        "samples": out.len(),
        "fit_seconds": median(fit_times),
        "sample_seconds": median(sample_times),
    });
    std::fs::write(dir.join("ours.json"), ours.to_string()).unwrap();
    println!("{ours}");
}
