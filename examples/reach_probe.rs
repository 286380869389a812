use pacer::geometry::{PathPoints, Side, SmoothPath};
use pacer::kinematics::{Branch, JointPath, PlanarArm};
use pacer::solver::{Limits, Problem, Reachability, Strategy};
use pacer::study::S_LETTER_JSON;
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let points = PathPoints::from_json_str(S_LETTER_JSON).unwrap();
    let curve = SmoothPath::fit(&points).unwrap();
    let span = curve.course_span();
    let arm = PlanarArm::course_arm();
    let n: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(1000);
    let reps = 4000;
    let limits = Limits::new(vec![1.0; 3], Some(0.0), Some(0.0))
        .and_then(|l| l.with_amax(vec![1.0; 3]))
        .unwrap();
    let path =
        JointPath::smooth(&arm, curve.clone(), span, n, Side::Right, Branch::ElbowUp).unwrap();
    let p = Problem::new(&path, &limits).unwrap();
    println!("rows {} ", p.row_count());
    let (mut bs, mut bv) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..15 {
        let t = Instant::now();
        for _ in 0..reps / 4 {
            black_box(Problem::new(&path, &limits).unwrap());
        }
        bs = bs.min(t.elapsed().as_secs_f64() / (reps / 4) as f64 * 1e6);
        let t = Instant::now();
        for _ in 0..reps / 4 {
            black_box(Reachability.speeds(&p).unwrap());
        }
        bv = bv.min(t.elapsed().as_secs_f64() / (reps / 4) as f64 * 1e6);
    }
    println!(
        "min setup {bs:.1} us  solve {bv:.1} us  total {:.1}",
        bs + bv
    );
    let d = Reachability.speeds(&p).unwrap();
    let dur: f64 = p
        .lambda()
        .windows(2)
        .zip(d.lambda_dot.windows(2))
        .map(|(l, v)| 2.0 * (l[1] - l[0]) / (v[0] + v[1]))
        .sum();
    println!("duration {dur:.12}");
}
