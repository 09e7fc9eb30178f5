//! Per-evaluation cost of the X-Cell 50 normal form: the hand-written analytic formulas
//! against the automatic (nested dual number) path, on the same 64 seeded states.
//!
//! `cargo bench -p synctrack-plant --bench normal_form`. Each iteration evaluates all 64
//! states; criterion's "thrpt" line is evaluations per second.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use synctrack_plant::{AutoNormalForm, Plant, XCell50, XCell50Equations};

fn states() -> Vec<[f64; 5]> {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    (0..64)
        .map(|_| {
            [
                rng.random_range(0.0..20.0),
                rng.random_range(-3.0..3.0),
                rng.random_range(80.0..110.0),
                rng.random_range(0.02..0.44),
                rng.random_range(-1.0..1.0),
            ]
        })
        .collect()
}

/// Time `normal_form`, `output_derivatives` and `rhs` of one plant, monomorphised (as the
/// runner calls them).
fn bench_plant<P: Plant>(c: &mut Criterion, name: &str, p: &P, xs: &[[f64; 5]]) {
    let n = xs.len() as u64;
    let mut group = c.benchmark_group("normal_form");
    group.throughput(Throughput::Elements(n));
    group.bench_function(name, |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for x in xs {
                let (bx, gx) = p.normal_form(black_box(x));
                acc += bx + gx;
            }
            acc
        })
    });
    group.finish();

    let mut group = c.benchmark_group("output_derivatives");
    group.throughput(Throughput::Elements(n));
    group.bench_function(name, |b| {
        let mut out = [0.0; 4];
        b.iter(|| {
            let mut acc = 0.0;
            for x in xs {
                p.output_derivatives(black_box(x), &mut out);
                acc += out[3];
            }
            acc
        })
    });
    group.finish();

    let mut group = c.benchmark_group("rhs");
    group.throughput(Throughput::Elements(n));
    group.bench_function(name, |b| {
        let mut dx = [0.0; 5];
        b.iter(|| {
            let mut acc = 0.0;
            for x in xs {
                p.rhs(black_box(x), 75.0, &mut dx);
                acc += dx[4];
            }
            acc
        })
    });
    group.finish();
}

fn bench(c: &mut Criterion) {
    let heli = XCell50::nominal().expect("nominal table is valid");
    let auto: AutoNormalForm<XCell50Equations, 5> =
        AutoNormalForm::new(XCell50Equations(heli.clone()), &heli.trim().state)
            .expect("relative degree 4 at trim");
    let auto8: AutoNormalForm<XCell50Equations> =
        AutoNormalForm::new(XCell50Equations(heli.clone()), &heli.trim().state)
            .expect("relative degree 4 at trim");
    let xs = states();
    bench_plant(c, "analytic", &heli, &xs);
    bench_plant(c, "auto", &auto, &xs);
    bench_plant(c, "auto_cap8", &auto8, &xs);
}

criterion_group!(benches, bench);
criterion_main!(benches);
