//! The same scenario gives bit-identical results whatever the thread count: each agent's
//! work in a pass reads only the previous broadcasts, noise and loss are pure functions of
//! (seed, agent or link, sample), and reductions run in agent order.

mod common;

use common::*;
use synctrack_sim::RunConfig;
use synctrack_sim::comm::{CommModel, PacketLoss};
use synctrack_sim::noise::MeasurementNoise;

fn run_with_threads(threads: usize, chunk: usize) -> Vec<u64> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let n = 1500;
        let mut topo = random_topology(n, 17);
        topo.set_link_delay(0, 1, 2);
        let comm = CommModel::ideal(topo).with_loss(PacketLoss {
            probability: 0.2,
            seed: 5,
        });
        let mut cfg = RunConfig::new(0.01, 60);
        cfg.noise = Some(MeasurementNoise {
            seed: 8,
            std: vec![1e-3, 1e-2],
        });
        cfg.chunk_size = chunk;
        cfg.parallel_min_agents = 64;
        let (trace, res) = run_recorded(double_integrator_team(n, None), comm, cfg);
        res.unwrap();
        assert_eq!(trace.len(), 61);
        bits(&trace)
    })
}

#[test]
fn traces_are_identical_for_one_two_and_three_threads_and_any_block_size() {
    let one = run_with_threads(1, 256);
    assert!(one == run_with_threads(2, 256), "2 threads differ");
    assert!(one == run_with_threads(3, 256), "3 threads differ");
    assert!(one == run_with_threads(2, 100), "block size 100 differs");
}

/// The bits of (y, u, s) of each of a few followers.
type Bits = Vec<(Vec<u64>, Vec<u64>, Vec<u64>)>;

/// [`Bits`] of the first six followers of a chain of `n` double integrators (one thread), its
/// links delayed by `delay` samples (`None`: no delay, `Some((d, d23))`: every link `d`, the
/// link 2 → 3 `d23`).
fn first_six(n: usize, delay: Option<(u32, u32)>) -> Bits {
    let mut cfg = RunConfig::new(0.01, 40);
    cfg.parallel_min_agents = usize::MAX;
    let mut topo = chain_topology(n);
    if let Some((d, d23)) = delay {
        topo = topo.with_uniform_delay(d);
        assert!(topo.set_link_delay(2, 3, d23));
    }
    let (trace, res) = run_recorded(double_integrator_team(n, None), CommModel::ideal(topo), cfg);
    res.unwrap();
    let head = |s: &Vec<f64>| s.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    trace.agents[..6]
        .iter()
        .map(|a| (head(&a.y), head(&a.u), head(&a.s)))
        .collect()
}

/// Teams of 1024 followers or more prefetch the next agents' state (a cache hint only). On a
/// chain, follower i hears only follower i − 1, so the first six followers of a chain of 1100
/// (which prefetches) must compute exactly what a chain of six (which does not) computes.
#[test]
fn the_prefetching_path_of_large_teams_changes_no_value() {
    let small = first_six(6, None);
    // the run moves: a trace that stayed at its initial state would compare equal trivially
    assert!(small[5].0.first() != small[5].0.last());
    assert!(
        small == first_six(1100, None),
        "the first six followers differ"
    );
}

/// The same with delayed links (every link 3 samples, and one of 7): the large team's
/// prefetch locates those rows in the ring (`Incoming::prefetch_row`), not in the current
/// slot, and still changes no value.
#[test]
fn the_prefetching_path_with_delayed_links_changes_no_value() {
    let small = first_six(6, Some((3, 7)));
    assert!(small[5].0.first() != small[5].0.last());
    // the delays act: the delayed team's sixth follower differs from the undelayed one's
    assert!(small[5].0 != first_six(6, None)[5].0);
    assert!(
        small == first_six(1100, Some((3, 7))),
        "the first six followers differ"
    );
}
