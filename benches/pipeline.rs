//! The velocity pipeline on the S-letter path: smooth-path evaluation at N uniform λ, 3R IK,
//! q′ (and q″) in closed form, and the ratio bound — everything `ratio` needs, per sample.
//!
//! Run: `cargo bench --bench pipeline`. Throughput is reported in samples per second.

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, Throughput};
use pacer::geometry::{PathPoints, Side, SmoothPath};
use pacer::kinematics::{Branch, JointPath, PlanarArm};
use pacer::solver::sample_coefficients;
use pacer::study::S_LETTER_JSON;
use std::hint::black_box;

fn pipeline(c: &mut Criterion) {
    let points = PathPoints::from_json_str(S_LETTER_JSON).expect("shipped data");
    let curve = SmoothPath::fit(&points).expect("fit");
    let span = curve.course_span();
    let arm = PlanarArm::course_arm();
    let vmax = [1.0; 3];
    let mut group = c.benchmark_group("pipeline");
    for n in [1_000usize, 10_000, 100_000] {
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::new("smooth+ik+dq+ratio", n), &n, |b, &n| {
            b.iter_batched(
                || curve.clone(),
                |curve| {
                    let path =
                        JointPath::smooth(&arm, curve, span, n, Side::Right, Branch::ElbowUp)
                            .expect("reachable");
                    black_box(sample_coefficients(&path, &vmax))
                },
                BatchSize::SmallInput,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, pipeline);
criterion_main!(benches);
