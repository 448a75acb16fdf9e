//! The vertical time-domain solver (issue 5): one run of the class 91 over
//! the 50-sleeper flexible track with the three-void layout at 200 km/h,
//! 8 elements per bay, the default time step (the figure the issue asks for).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use voidtrack::analytic::problems::{BENCH_FULL_CASE, BENCH_VERTICAL_CASE};
use voidtrack::case::{CaseFile, run_case};

fn bench_run(c: &mut Criterion) {
    let case = CaseFile::from_yaml(BENCH_VERTICAL_CASE, "bench").unwrap();
    let mut g = c.benchmark_group("solver");
    g.sample_size(10);
    g.bench_function(
        "class91, 50 sleepers x 8, three voids, 200 km/h, dt 1e-4",
        |b| b.iter(|| black_box(run_case(&case, None).unwrap().result.stats.steps)),
    );
    g.finish();
}

fn bench_full(c: &mut Criterion) {
    // Issue 7: one full 3D run over the 50-sleeper voided track at 200 km/h
    // on a curve, FASTSIM at every wheel (R 1200 m, 150 mm cant: the seed's
    // highest-speed curved case), histories off.
    let case = CaseFile::from_yaml(BENCH_FULL_CASE, "bench").unwrap();
    let mut g = c.benchmark_group("solver-full");
    g.sample_size(10);
    g.bench_function("class91 3D, R 1200 m, 200 km/h, one void, FASTSIM", |b| {
        b.iter(|| black_box(run_case(&case, None).unwrap().result.stats.steps))
    });
    g.finish();
}

criterion_group!(benches, bench_run, bench_full);
criterion_main!(benches);
