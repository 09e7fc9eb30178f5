//! Cost of the Theorem 1 certificate.
//!
//! - `structural/*`: 20,000 followers, mean in-degree 3. The giant cycle block is over the
//!   dense limit, so this is the exact O(N + E) part (reachability, chained dominance,
//!   components) plus the parse of the file, which `graph check` also pays.
//! - `chain/20000`: acyclic, so the block fields (ρ(A), ‖L⁻¹‖∞) are computed at this size.
//! - `dense/*`: the full certificate of a random digraph with N + 1 = n nodes, to choose the
//!   dense limit.
//!
//! Run: `cargo bench -p synctrack-graph --bench certificate`.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use synctrack_graph::{CertifyOptions, Graph, certify, generate};

fn structural(c: &mut Criterion) {
    let g = generate::random_digraph(20_000, 3.0, None, 1).unwrap();
    let text = serde_json::to_string(&g.to_spec()).unwrap();
    let opts = CertifyOptions::default();
    let mut group = c.benchmark_group("structural");
    group.sample_size(20);
    group.bench_function("certify_20000", |b| {
        b.iter(|| certify(black_box(&g), &opts))
    });
    group.bench_function("parse_and_certify_20000", |b| {
        b.iter(|| certify(&Graph::from_json_str(black_box(&text)).unwrap(), &opts))
    });
    group.finish();
    let chain = generate::chain(20_000).unwrap();
    c.bench_function("chain/20000", |b| {
        b.iter(|| certify(black_box(&chain), &opts))
    });
}

fn dense(c: &mut Criterion) {
    let mut group = c.benchmark_group("dense");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500));
    for n in [250usize, 500, 1000] {
        let g = generate::random_digraph(n - 1, 3.0, None, 2).unwrap();
        let opts = CertifyOptions { dense_limit: n };
        group.bench_function(format!("certify_n{n}"), |b| {
            b.iter(|| certify(black_box(&g), &opts))
        });
    }
    group.finish();
}

criterion_group!(benches, structural, dense);
criterion_main!(benches);
