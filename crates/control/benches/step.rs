//! One agent-step of the paper's law: `control` (errors, basis, θ̂ᵀψ, ‖θ̂‖, u) + `adapt`.
//!
//! Run: `cargo bench -p synctrack-control --bench step`. Paper sizes: ρ = 4, dim η = 1,
//! n = 10 NN inputs, l = 40 Halton centres, the paper's gains and normalisation.

use std::hint::black_box;
use std::sync::Arc;

use criterion::{Criterion, criterion_group, criterion_main};
use synctrack_control::{
    ControlLaw, Discretisation, LawVariant, Observation, SyncLaw, SyncLawParams,
};
use synctrack_nn::{CentreLayout, RbfNetwork, RbfSpec};

fn paper_nn() -> Arc<RbfNetwork> {
    let nn = RbfSpec {
        inputs: 10,
        nodes: Some(40),
        layout: CentreLayout::halton(),
        width: 2.0,
        offset: Some(vec![5.5, 0.0, 0.0, 0.0, 95.3567, 0.0, 0.0, 0.0, 0.0, 0.0]),
        scale: Some(vec![
            1.0, 1.0, 10.0, 100.0, 1.0, 0.2, 1.0, 10.0, 100.0, 1000.0,
        ]),
    };
    Arc::new(nn.validate().expect("valid"))
}

fn paper_params(discretisation: Discretisation, variant: LawVariant) -> SyncLawParams {
    SyncLawParams {
        lambda: vec![64.0, 48.0, 12.0],
        k: 3.0,
        gamma1: 1.0,
        sigma1: 0.05,
        gamma2: 100.0,
        sigma2: 0.01,
        u_max: 400.0,
        control_direction: -1.0,
        discretisation,
        variant,
    }
}

fn bench_step(c: &mut Criterion) {
    let nn = paper_nn();
    let mut group = c.benchmark_group("sync_law_step");
    for (name, disc, variant) in [
        (
            "paper_euler",
            Discretisation::Euler,
            LawVariant::Synchronised,
        ),
        (
            "paper_exponential",
            Discretisation::Exponential,
            LawVariant::Synchronised,
        ),
        ("no_nn", Discretisation::Euler, LawVariant::NoNn),
    ] {
        let params = paper_params(disc, variant).validate().expect("valid");
        let mut law = SyncLaw::new(&params, Arc::clone(&nn), 1).expect("sizes match");
        let x = [5.4, 0.01, -0.2, 1.5];
        let eta = [95.3];
        let reference = [5.45, 0.0, -0.1, 1.0, 20.0];
        group.bench_function(name, |b| {
            b.iter(|| {
                let obs = Observation {
                    t: 0.0,
                    x: black_box(&x),
                    eta: black_box(&eta),
                    reference: black_box(&reference),
                };
                let out = law.control(&obs);
                law.adapt(black_box(1e-3));
                black_box(out)
            })
        });
    }
    group.bench_function("construct_from_valid_params", |b| {
        let params = paper_params(Discretisation::Euler, LawVariant::Synchronised)
            .validate()
            .expect("valid");
        b.iter(|| black_box(SyncLaw::new(&params, Arc::clone(&nn), 1).expect("sizes match")))
    });
    group.finish();
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
