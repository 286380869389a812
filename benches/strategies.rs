//! Strategies on the S-letter path with velocity and acceleration limits, rest-to-rest:
//! `Problem` set-up plus each strategy's solve (the re-check is not timed), N ∈ {100, 1000,
//! 10000}.
//!
//! A second group, `lp-per-sample-threads`, runs `lp-per-sample` at N = 1000 on rayon pools
//! of one and of two threads: how its per-sample LPs scale on the cores.
//!
//! A third, `reachability-parts`, times `reachability`'s set-up and its passes apart at
//! N = 1000.
//!
//! A fourth and a fifth, `barrier-min-time-scaling` and `socp-min-time-scaling`, run
//! `barrier-min-time` and `socp-min-time` at N = 3000, 30 000 and 100 000: how their cost
//! grows with N.
//!
//! Run: `cargo bench --bench strategies`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use pacer::geometry::{PathPoints, Side, SmoothPath};
use pacer::kinematics::{Branch, JointPath, PlanarArm};
use pacer::solver::{Limits, Problem, StrategyKind};
use pacer::study::S_LETTER_JSON;
use std::hint::black_box;

/// The S path traced elbow-up at N samples, and the limits: ±1 rad/s, ±1 rad/s², rest-to-rest.
fn s_path(n: usize) -> (JointPath, Limits) {
    let points = PathPoints::from_json_str(S_LETTER_JSON).expect("shipped data");
    let curve = SmoothPath::fit(&points).expect("fit");
    let span = curve.course_span();
    let arm = PlanarArm::course_arm();
    let path =
        JointPath::smooth(&arm, curve, span, n, Side::Right, Branch::ElbowUp).expect("reachable");
    let limits = Limits::new(vec![1.0; 3], Some(0.0), Some(0.0))
        .and_then(|l| l.with_amax(vec![1.0; 3]))
        .expect("limits");
    (path, limits)
}

fn strategies(c: &mut Criterion) {
    let mut group = c.benchmark_group("strategies");
    group.sample_size(10);
    for n in [100usize, 1000, 10_000] {
        let (path, limits) = s_path(n);
        for kind in [
            StrategyKind::Reachability,
            StrategyKind::LpWhole,
            StrategyKind::SocpMinTime,
            StrategyKind::BarrierMinTime,
            StrategyKind::LpPerSample,
        ] {
            if n == 10_000 && kind == StrategyKind::LpWhole {
                continue;
            }
            let strategy = kind.build();
            group.bench_with_input(BenchmarkId::new(kind.name(), n), &n, |b, _| {
                b.iter(|| {
                    let problem = Problem::new(&path, &limits).expect("problem");
                    black_box(strategy.speeds(&problem).expect("solved"))
                })
            });
        }
    }
    group.finish();
}

fn lp_per_sample_threads(c: &mut Criterion) {
    let n = 1000;
    let (path, limits) = s_path(n);
    let strategy = StrategyKind::LpPerSample.build();
    let mut group = c.benchmark_group("lp-per-sample-threads");
    group.sample_size(10);
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("thread pool");
        group.bench_with_input(
            BenchmarkId::new(n.to_string(), threads),
            &threads,
            |b, _| {
                b.iter(|| {
                    pool.install(|| {
                        let problem = Problem::new(&path, &limits).expect("problem");
                        black_box(strategy.speeds(&problem).expect("solved"))
                    })
                })
            },
        );
    }
    group.finish();
}

/// `reachability` at N = 1000 in its two parts: posing the `Problem` alone, and the backward
/// and forward passes alone on a problem posed once.
fn reachability_parts(c: &mut Criterion) {
    let (path, limits) = s_path(1000);
    let strategy = StrategyKind::Reachability.build();
    let mut group = c.benchmark_group("reachability-parts");
    group.sample_size(20);
    group.bench_function("set-up/1000", |b| {
        b.iter(|| black_box(Problem::new(&path, &limits).expect("problem")))
    });
    let problem = Problem::new(&path, &limits).expect("problem");
    group.bench_function("passes/1000", |b| {
        b.iter(|| black_box(strategy.speeds(&problem).expect("solved")))
    });
    group.finish();
}

/// `barrier-min-time` and `socp-min-time` on finer grids than the first group's, set-up
/// included, each in a group of its own (`barrier-min-time-scaling`,
/// `socp-min-time-scaling`).
fn min_time_scaling(c: &mut Criterion) {
    for kind in [StrategyKind::BarrierMinTime, StrategyKind::SocpMinTime] {
        let strategy = kind.build();
        let mut group = c.benchmark_group(format!("{}-scaling", kind.name()));
        group.sample_size(10);
        for n in [3000usize, 30_000, 100_000] {
            let (path, limits) = s_path(n);
            group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
                b.iter(|| {
                    let problem = Problem::new(&path, &limits).expect("problem");
                    black_box(strategy.speeds(&problem).expect("solved"))
                })
            });
        }
        group.finish();
    }
}

criterion_group!(
    benches,
    strategies,
    lp_per_sample_threads,
    reachability_parts,
    min_time_scaling
);
criterion_main!(benches);
