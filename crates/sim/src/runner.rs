//! The runner: N agents (plant + law each) on a communication model, driven by a reference.
//!
//! Order of operations at sample `t_k = k·T` (paper-scenario.md):
//! 1. every follower has measured `x_i = (y, …, y^(ρ−1))` (plus seeded noise) and `η_i`, and
//!    broadcasts `(x_i, b(x_i) + g(x_i) u_i(t_{k−1}))` with `u(t_{−1}) = 0` (or, with
//!    [`HighestDerivative::FiniteDifference`], the difference quotient of its last two
//!    broadcasts of `y^(ρ−1)` in place of the model value); the leader
//!    broadcasts `(x_d, y_d^(ρ))`, `y_d^(ρ)` being the filter's right-hand side at `t_k`;
//! 2. each follower forms `y_ir^(m) = Σ_j a_ij y_j^(m)`, `m = 0..ρ`, through the
//!    communication model;
//! 3. each law computes `u_i` ([`ControlLaw::control`]; a law that asks for the model,
//!    [`ControlLaw::uses_model`], gets its own `b(x_i)`, `g(x_i)` through
//!    [`ControlLaw::control_with_model`] instead);
//! 4. observers see the sample (values after `u`, before adaptation);
//! 5. each law adapts ([`ControlLaw::adapt`]);
//! 6. plants (with `u_i` held, plus `d_i(t)` at the stage times) and the leader's filter are
//!    integrated to `t_{k+1}`, and the followers measure again (step 1 of the next sample).
//!
//! Steps 2, 3, 5, 6 of one agent touch only that agent's state and the previous broadcasts,
//! so they run as one pass over blocks of agents, in parallel (rayon) above a size threshold.
//! The broadcasts live in a ring of `max_delay + 2` slots; the pass of sample k reads slots
//! `≤ k` and writes slot `k + 1`, so the borrow splits cleanly and the result does not depend
//! on the thread count. Samples run from k = 0 to k = K inclusive (`t_K` is the horizon);
//! the last sample computes and records `u` but does not integrate.

use rayon::prelude::*;
use synctrack_control::{ControlLaw, ModelValues, Observation, ReferenceMode};
use synctrack_plant::rk4::{RhsLanes, rk4_advance_lanes};
use synctrack_plant::{LANES, Lanes, Plant, V4, all_finite_lanes};

use crate::comm::{CommModel, Incoming, RingView};
use crate::error::{Divergence, SimError};
use crate::integrate::{Integrator, Rhs, Scratch};
use crate::noise::MeasurementNoise;
use crate::observe::{BlockOutputs, Observer, Sample};
use crate::reference::Reference;

/// An additive input-channel disturbance `d_i(t)` (the plant sees `u_i + d_i(t)`).
pub trait InputDisturbance: Send + Sync {
    /// `d` for follower `agent` (0-based) at time `t`.
    fn value(&self, agent: usize, t: f64) -> f64;
}

/// No disturbance (compiles to nothing).
#[derive(Debug, Clone, Copy, Default)]
pub struct NoDisturbance;

impl InputDisturbance for NoDisturbance {
    #[inline(always)]
    fn value(&self, _agent: usize, _t: f64) -> f64 {
        0.0
    }
}

/// What a follower broadcasts as its highest derivative `y_i^(ρ)` (the last entry of its row).
///
/// The paper's law needs the neighbours' `y_j^(ρ)` in `y_ir^(ρ)`. The paper does not say how a
/// helicopter would know it: `Model` computes it from the plant's normal form, which the law
/// treats as unknown, so it is an idealisation; `FiniteDifference` estimates it from the
/// agent's own successive broadcasts of `y^(ρ−1)`. The leader always broadcasts its exact
/// `y_d^(ρ)` (the reference filter is known).
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Default,
    serde::Serialize,
    serde::Deserialize,
    schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum HighestDerivative {
    /// `b(x_i) + g(x_i) u_i(t_{k−1})` from the plant model (the paper's idealisation).
    #[default]
    Model,
    /// `(y_i^(ρ−1)(t_k) − y_i^(ρ−1)(t_{k−1})) / T`, from the broadcast (measured, noisy)
    /// values; 0 at t_0, where there is no previous broadcast. Lags the model value by about
    /// T/2 and divides measurement noise by T.
    FiniteDifference,
}

/// Validated run settings.
#[derive(Debug, Clone, PartialEq)]
pub struct RunConfig {
    /// Sample period T (s), > 0.
    pub sample_period: f64,
    /// Index K of the last sample (`t_K = K·T` is the horizon).
    pub last_sample: u64,
    /// Integration over one period.
    pub integrator: Integrator,
    /// Seeded measurement noise on `x_i`, if any.
    pub noise: Option<MeasurementNoise>,
    /// Agents per parallel block.
    pub chunk_size: usize,
    /// Below this many followers everything runs on the calling thread.
    pub parallel_min_agents: usize,
    /// How each follower's broadcast `y_i^(ρ)` is obtained.
    pub highest_derivative: HighestDerivative,
}

impl RunConfig {
    /// Paper-like defaults: RK4 with one substep, no noise, blocks of 256 agents, parallel
    /// from 1024 followers. (Which reference the followers get is the laws' choice,
    /// [`ControlLaw::reference_mode`].)
    pub fn new(sample_period: f64, last_sample: u64) -> Self {
        Self {
            sample_period,
            last_sample,
            integrator: Integrator::default(),
            noise: None,
            chunk_size: 256,
            parallel_min_agents: 1024,
            highest_derivative: HighestDerivative::Model,
        }
    }
}

/// The followers: one plant, one law and one initial state each.
#[derive(Debug, Clone)]
pub struct Team<P, L> {
    /// Plants (each may carry its own perturbed parameters).
    pub plants: Vec<P>,
    /// Control laws.
    pub laws: Vec<L>,
    /// Initial physical states.
    pub initial_states: Vec<Vec<f64>>,
}

/// Counts of a finished (or stopped) run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunStats {
    /// Samples at which inputs were computed.
    pub control_steps: u64,
    /// Agent-periods integrated.
    pub agent_steps: u64,
    /// Time of the last sample computed (s).
    pub t_final: f64,
}

struct Block<L> {
    start: usize,
    len: usize,
    laws: Vec<L>,
    x: Vec<f64>,
    held: Vec<Vec<f64>>,
    scratch: Scratch,
    yr: Vec<f64>,
    /// The states of the agents being stepped (one, or a lane group), as they were at t_k
    /// (to explain a failure).
    prev: Vec<f64>,
    /// For each agent `j`, how many consecutive agents from `j` have plants that share lanes
    /// with its own (at most [`LANES`]; 1 for a plant without lanes): the plants' part of
    /// [`lane_group`], which does not change during a run. Filled at the block's first step.
    shares: Vec<u8>,
    failure: Option<(usize, String)>,
}

/// Plant `i` with its input held at `u` plus the disturbance.
struct Driven<'a, P, D> {
    plant: &'a P,
    dist: &'a D,
    agent: usize,
    u: f64,
}

impl<P: Plant, D: InputDisturbance> Rhs for Driven<'_, P, D> {
    #[inline(always)]
    fn eval(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.plant
            .rhs(x, self.u + self.dist.value(self.agent, t), dx);
    }
}

struct Dims {
    followers: usize,
    n: usize,
    rho: usize,
    ne: usize,
    rl: usize,
    /// Number of the law's diagnostics.
    nd: usize,
}

/// A run that stopped early: the counts so far and why. The observers keep what they saw.
#[derive(Debug)]
pub struct Stopped {
    /// Counts up to the stop.
    pub stats: RunStats,
    /// Why (divergence, integrator failure).
    pub error: SimError,
}

impl std::fmt::Display for Stopped {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.error.fmt(f)
    }
}

impl std::error::Error for Stopped {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&self.error)
    }
}

/// The multi-agent runner, generic over the plant, the law and the disturbance (the hot
/// path is monomorphised; only the reference and the observers are `dyn`, once per sample).
pub struct Runner<P, L, D = NoDisturbance> {
    plants: Vec<P>,
    blocks: Vec<Block<L>>,
    outs: Vec<BlockOutputs>,
    chunk: usize,
    reference: Box<dyn Reference>,
    ref_state: Vec<f64>,
    ref_scratch: Scratch,
    comm: CommModel,
    dist: D,
    cfg: RunConfig,
    ring: Vec<f64>,
    depth: usize,
    dims: Dims,
    source: ReferenceMode,
    /// The laws ask for the model ([`ControlLaw::uses_model`]).
    uses_model: bool,
    diagnostic_names: Vec<String>,
    stats: RunStats,
}

impl<P: Plant, L: ControlLaw, D: InputDisturbance> Runner<P, L, D> {
    /// Assemble a run. Checks that plants, laws, initial states, graph, reference and noise
    /// agree in size, that every law is built for the plants' relative degree and (if it says)
    /// internal dimension, and that all laws ask for the same reference
    /// ([`ControlLaw::reference_mode`]), publish the same diagnostics and agree on whether
    /// they need the model ([`ControlLaw::uses_model`]).
    pub fn new(
        team: Team<P, L>,
        reference: Box<dyn Reference>,
        reference_state: Vec<f64>,
        comm: CommModel,
        dist: D,
        cfg: RunConfig,
    ) -> Result<Self, SimError> {
        let (followers, n, rho, ne) = check_team(&team, &comm)?;
        let (source, diagnostic_names, uses_model) = law_contract(&team.laws)?;
        let nd = diagnostic_names.len();
        check_config(&cfg, reference.as_ref(), &reference_state, rho)?;
        let chunk = if followers < cfg.parallel_min_agents {
            followers
        } else {
            cfg.chunk_size
        };
        let rl = rho + 1;
        let plants = team.plants;
        let (blocks, outs) = build_blocks(
            team.laws,
            &team.initial_states,
            &comm,
            chunk,
            (n, rl, ne, nd),
        );
        let depth = comm.max_delay() as usize + 2;
        let ring = vec![0.0; depth * (followers + 1) * rl];
        let ref_scratch = Scratch::new(reference_state.len());
        Ok(Self {
            plants,
            blocks,
            outs,
            chunk,
            reference,
            ref_state: reference_state,
            ref_scratch,
            comm,
            dist,
            cfg,
            ring,
            depth,
            dims: Dims {
                followers,
                n,
                rho,
                ne,
                rl,
                nd,
            },
            source,
            uses_model,
            diagnostic_names,
            stats: RunStats {
                control_steps: 0,
                agent_steps: 0,
                t_final: 0.0,
            },
        })
    }

    /// Number of followers.
    pub fn followers(&self) -> usize {
        self.dims.followers
    }

    /// The settings.
    pub fn config(&self) -> &RunConfig {
        &self.cfg
    }

    /// Which reference the followers get (the laws' [`ControlLaw::reference_mode`]).
    pub fn reference_mode(&self) -> ReferenceMode {
        self.source
    }

    /// Names of the laws' diagnostics, as observers see them.
    pub fn diagnostic_names(&self) -> &[String] {
        &self.diagnostic_names
    }

    fn slot_len(&self) -> usize {
        (self.dims.followers + 1) * self.dims.rl
    }

    fn write_leader(&mut self, k: u64) {
        let t = k as f64 * self.cfg.sample_period;
        let off = (k % self.depth as u64) as usize * self.slot_len();
        let rl = self.dims.rl;
        self.reference
            .output(t, &self.ref_state, &mut self.ring[off..off + rl]);
    }

    /// Measure every follower at t_0 (u(t_{−1}) = 0) into ring slot 0.
    fn measure_initial(&mut self) -> Option<Divergence> {
        let Dims { n, rho, ne, rl, .. } = self.dims;
        for (b, o) in self.blocks.iter().zip(self.outs.iter_mut()) {
            for j in 0..b.len {
                let gi = b.start + j;
                let x = &b.x[j * n..(j + 1) * n];
                let row = &mut self.ring[(gi + 1) * rl..(gi + 2) * rl];
                o.y[0][j] = measure(
                    &self.plants[gi],
                    x,
                    0.0,
                    rho,
                    row,
                    &mut o.eta[0][j * ne..(j + 1) * ne],
                );
                if let Some(noise) = &self.cfg.noise {
                    noise.apply(gi, 0, &mut row[..rho]);
                }
                if self.cfg.highest_derivative == HighestDerivative::FiniteDifference {
                    row[rho] = 0.0;
                }
                if let Some(reason) = check(&self.plants[gi], x, row) {
                    return Some(Divergence {
                        t: 0.0,
                        k: 0,
                        agent: gi + 1,
                        reason,
                    });
                }
            }
        }
        None
    }

    /// Run to the horizon, calling every observer once per sample, and return the counts.
    /// On divergence the error names the time and agent, with the counts so far; the
    /// observers keep what they saw up to the last good sample. A runner runs once: `run`
    /// consumes it.
    pub fn run(mut self, observers: &mut [&mut dyn Observer]) -> Result<RunStats, Stopped> {
        match self.run_loop(observers) {
            Ok(()) => Ok(self.stats),
            Err(error) => Err(Stopped {
                stats: self.stats,
                error,
            }),
        }
    }

    fn run_loop(&mut self, observers: &mut [&mut dyn Observer]) -> Result<(), SimError> {
        let dt = self.cfg.sample_period;
        if let Some(d) = self.measure_initial() {
            return Err(SimError::Diverged(d));
        }
        self.write_leader(0);
        let mut phase = 0;
        let mut leader = vec![0.0; self.dims.rl];
        for k in 0..=self.cfg.last_sample {
            let phases = self.comm.phases();
            while phase + 1 < phases.len() && phases[phase + 1].start <= k {
                phase += 1;
            }
            let t = k as f64 * dt;
            let last = k == self.cfg.last_sample;
            self.pass(k, t, phase, last);
            let off = (k % self.depth as u64) as usize * self.slot_len();
            leader.copy_from_slice(&self.ring[off..off + self.dims.rl]);
            self.stats.control_steps += 1;
            self.stats.t_final = t;
            let sample = Sample {
                k,
                t,
                leader: &leader,
                phase,
                diagnostic_names: &self.diagnostic_names,
                blocks: &self.outs,
                chunk: self.chunk,
                followers: self.dims.followers,
            };
            for o in observers.iter_mut() {
                o.observe(&sample);
            }
            if observers.iter().any(|o| o.stop_requested()) {
                return Err(SimError::Interrupted { t, k });
            }
            if last {
                break;
            }
            self.stats.agent_steps += self.dims.followers as u64;
            if let Some((agent, reason)) = self.blocks.iter().find_map(|b| b.failure.clone()) {
                let k1 = k + 1;
                return Err(SimError::Diverged(Divergence {
                    t: k1 as f64 * dt,
                    k: k1,
                    agent: agent + 1,
                    reason,
                }));
            }
            self.reference
                .advance(
                    &self.cfg.integrator,
                    t,
                    dt,
                    &mut self.ref_state,
                    &mut self.ref_scratch,
                )
                .map_err(|reason| SimError::Integrator {
                    t,
                    agent: 0,
                    reason,
                })?;
            self.write_leader(k + 1);
        }
        Ok(())
    }

    fn pass(&mut self, k: u64, t: f64, phase: usize, last: bool) {
        let slot_len = self.slot_len();
        let w = ((k + 1) % self.depth as u64) as usize;
        let (before, rest) = self.ring.split_at_mut(w * slot_len);
        let (write, after) = rest.split_at_mut(slot_len);
        let view = RingView {
            before,
            after,
            write_slot: w,
            depth: self.depth,
            slot_len,
            row_len: self.dims.rl,
        };
        let incoming = Incoming {
            model: &self.comm,
            phase,
            topo: &self.comm.phases()[phase].topology,
            k,
            now: view.slot(k),
            ring: view,
        };
        let ctx = Ctx {
            incoming,
            plants: &self.plants,
            source: self.source,
            uses_model: self.uses_model,
            dist: &self.dist,
            cfg: &self.cfg,
            phase,
            k,
            t,
            last,
            dims: &self.dims,
            prefetch: self.plants.len() >= PREFETCH_MIN_FOLLOWERS,
            avx2: has_avx2_fma(),
            lanes: !FORCE_PORTABLE.load(std::sync::atomic::Ordering::Relaxed),
        };
        let rows = &mut write[self.dims.rl..];
        let parallel = self.blocks.len() > 1;
        let stride = self.chunk * self.dims.rl;
        if parallel {
            self.blocks
                .par_iter_mut()
                .zip(self.outs.par_iter_mut())
                .zip(rows.par_chunks_mut(stride))
                .for_each(|((b, o), w)| step_block_dispatch(&ctx, b, o, w));
        } else {
            for ((b, o), w) in self
                .blocks
                .iter_mut()
                .zip(self.outs.iter_mut())
                .zip(rows.chunks_mut(stride))
            {
                step_block_dispatch(&ctx, b, o, w);
            }
        }
    }
}

struct Ctx<'a, P, D> {
    /// The broadcasts this pass reads (the ring, and its slot of sample k).
    incoming: Incoming<'a>,
    plants: &'a [P],
    source: ReferenceMode,
    uses_model: bool,
    dist: &'a D,
    cfg: &'a RunConfig,
    phase: usize,
    k: u64,
    t: f64,
    last: bool,
    dims: &'a Dims,
    /// Whether `step_block` prefetches the next agent's state ([`PREFETCH_MIN_FOLLOWERS`]).
    prefetch: bool,
    /// Whether this CPU has AVX2 and FMA ([`step_block_dispatch`]).
    avx2: bool,
    /// Whether agents whose plants share lanes are integrated in lane groups ([`lane_group`]).
    lanes: bool,
}

/// Set by [`force_portable_step`].
static FORCE_PORTABLE: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Make every run of this process take the plain path of the step (`true`): the portable
/// copy even on a CPU with AVX2 and FMA, and every agent integrated alone, never in lane
/// groups ([`Plant::rhs_lanes`]). `false` lets the runner choose again. For the test that
/// every path gives the same bits; nothing else needs it.
#[doc(hidden)]
pub fn force_portable_step(on: bool) {
    FORCE_PORTABLE.store(on, std::sync::atomic::Ordering::Relaxed);
}

/// Whether the CPU running this has AVX2 and FMA (cached by the standard library), and the
/// AVX2 copy of the step is not switched off ([`force_portable_step`]).
fn has_avx2_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("fma")
            && !FORCE_PORTABLE.load(std::sync::atomic::Ordering::Relaxed)
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// [`step_block`], compiled a second time for AVX2 and FMA and chosen at run time: the
/// plant's integration and everything else inlined into the step then use the three-operand
/// VEX encoding (fewer register copies). Rust never contracts `a * b + c` into a fused
/// multiply-add, and `f64::mul_add` rounds once either way, so both copies give the same
/// bits (the paper trace is byte-identical with and without AVX2, tested by running both).
#[inline]
fn step_block_dispatch<P: Plant, L: ControlLaw, D: InputDisturbance>(
    ctx: &Ctx<'_, P, D>,
    b: &mut Block<L>,
    o: &mut BlockOutputs,
    wrows: &mut [f64],
) {
    #[cfg(target_arch = "x86_64")]
    if ctx.avx2 {
        // SAFETY: `ctx.avx2` is set from `has_avx2_fma()`, the run-time detection of both
        // instruction sets on this CPU.
        #[allow(unsafe_code)]
        unsafe {
            step_block_avx2(ctx, b, o, wrows)
        };
        return;
    }
    step_block(ctx, b, o, wrows);
}

/// [`step_block`] compiled with AVX2 and FMA enabled.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn step_block_avx2<P: Plant, L: ControlLaw, D: InputDisturbance>(
    ctx: &Ctx<'_, P, D>,
    b: &mut Block<L>,
    o: &mut BlockOutputs,
    wrows: &mut [f64],
) {
    step_block(ctx, b, o, wrows);
}

/// Teams of at least this many followers prefetch the next agent's law state and neighbour
/// rows while an agent computes. Smaller teams' state (about 1 KB per agent for the paper's
/// law) stays in the L2 cache, where the hint would only cost instructions; larger ones
/// stream it from L3 or memory every sample (docs/performance.md).
const PREFETCH_MIN_FOLLOWERS: usize = 1024;

/// Measure plant `x` with last input `u_prev` into a broadcast row; returns y.
#[inline(always)]
fn measure<P: Plant>(
    plant: &P,
    x: &[f64],
    u_prev: f64,
    rho: usize,
    row: &mut [f64],
    eta: &mut [f64],
) -> f64 {
    let (b, g) = plant.output_derivatives_and_normal_form(x, &mut row[..rho]);
    row[rho] = b + g * u_prev;
    plant.internal_state(x, eta);
    row[0]
}

/// The plant's envelope (non-finite entries included), then the broadcast row's finiteness.
/// The test is inlined into the step; the message is built out of line, only on a failure.
#[inline(always)]
fn check<P: Plant>(plant: &P, x: &[f64], row: &[f64]) -> Option<String> {
    match plant.envelope_violation(x) {
        None if synctrack_plant::all_finite(row) => None,
        v => check_report(v, row),
    }
}

/// The message of a failed [`check`]: the envelope violation, or the first non-finite entry
/// of the broadcast row.
#[cold]
#[inline(never)]
fn check_report(
    violation: Option<synctrack_plant::EnvelopeViolation>,
    row: &[f64],
) -> Option<String> {
    if let Some(v) = violation {
        return Some(v.to_string());
    }
    row.iter()
        .position(|v| !v.is_finite())
        .map(|m| format!("output derivative y^({m}) is {}", row[m]))
}

/// Whether this pass integrates agents in lane groups at all: RK4 with states of at most 8
/// entries, not the last sample, lanes not switched off ([`force_portable_step`]).
#[inline(always)]
fn lanes_on<P: Plant, D>(ctx: &Ctx<'_, P, D>) -> bool {
    matches!(ctx.cfg.integrator, Integrator::Rk4 { .. })
        && ctx.dims.n <= 8
        && !ctx.last
        && ctx.lanes
}

/// How many consecutive agents from `j` (of the `len` from `start`) have plants that share
/// lanes with agent `j`'s: up to [`LANES`], 1 when its plant has no lanes.
fn plant_group<P: Plant>(plants: &[P], start: usize, j: usize, len: usize) -> u8 {
    let first = &plants[start + j];
    if !first.has_lanes() {
        return 1;
    }
    let mut g = 1;
    while g < LANES && j + g < len && first.shares_lanes_with(&plants[start + j + g]) {
        g += 1;
    }
    g as u8
}

/// How many consecutive agents from `j` the step integrates together in the lanes of
/// [`Plant::rhs_lanes`]: up to [`LANES`] whose plants share lanes with agent `j`'s
/// ([`plant_group`], kept in [`Block::shares`]), when [`lanes_on`]; 1 (alone) otherwise.
#[inline(always)]
fn lane_group(shares: &[u8], on: bool, j: usize) -> usize {
    if on { usize::from(shares[j]) } else { 1 }
}

#[inline(always)]
fn step_block<P: Plant, L: ControlLaw, D: InputDisturbance>(
    ctx: &Ctx<'_, P, D>,
    b: &mut Block<L>,
    o: &mut BlockOutputs,
    wrows: &mut [f64],
) {
    if b.shares.len() != b.len {
        b.shares = (0..b.len)
            .map(|j| plant_group(ctx.plants, b.start, j, b.len))
            .collect();
    }
    let on = lanes_on(ctx);
    let mut j = 0;
    while j < b.len {
        let g = lane_group(&b.shares, on, j);
        for i in j..j + g {
            control_agent(ctx, b, o, i);
        }
        if !ctx.last {
            // A lane group is measured in lanes, and its check may pass there for all of it.
            let (measured, checked) = if g == 1 {
                integrate_agent(ctx, b, o, j);
                (false, false)
            } else {
                (true, integrate_lanes(ctx, b, o, wrows, j, g))
            };
            if !checked {
                for i in j..j + g {
                    measure_and_check(ctx, b, o, wrows, i, i - j, measured);
                }
            }
        }
        j += g;
    }
}

/// Agent `j` of the block: its reference from the broadcasts, then the law's control,
/// diagnostics and (but at the last sample) adaptation, into `o`.
#[inline(always)]
fn control_agent<P: Plant, L: ControlLaw, D: InputDisturbance>(
    ctx: &Ctx<'_, P, D>,
    b: &mut Block<L>,
    o: &mut BlockOutputs,
    j: usize,
) {
    // The sizes read where they are used: destructured into locals here, LLVM kept them
    // across the law's code by spilling them to the stack at every agent.
    let d = ctx.dims;
    let parity = (ctx.k % 2) as usize;
    let eta_cur = &o.eta[parity];
    let gi = b.start + j;
    // Agent j + 2's law state and neighbour rows start loading while this one
    // computes (docs/performance.md, "prefetch").
    if ctx.prefetch && j + 2 < b.len {
        b.laws[j + 2].prefetch();
        if ctx.source == ReferenceMode::Neighbours {
            ctx.incoming.prefetch_rows(gi + 2);
        }
    }
    match ctx.source {
        ReferenceMode::Neighbours => {
            ctx.incoming
                .gather(gi, b.start, &mut b.held[ctx.phase], &mut b.yr);
        }
        ReferenceMode::Leader => b.yr.copy_from_slice(&ctx.incoming.now[..d.rl]),
    }
    let row = &ctx.incoming.now[(gi + 1) * d.rl..][..d.rl];
    let obs = Observation {
        t: ctx.t,
        x: &row[..d.rho],
        eta: &eta_cur[j * d.ne..(j + 1) * d.ne],
        reference: &b.yr,
    };
    let diag = &mut o.diag[j * d.nd..(j + 1) * d.nd];
    let law = &mut b.laws[j];
    // control, diagnostics (before adaptation), adapt; the last sample does not adapt.
    let out = if ctx.uses_model {
        // The oracle normal form at the state of t_k (x is advanced only below).
        let (bm, gm) = ctx.plants[gi].normal_form(&b.x[j * d.n..(j + 1) * d.n]);
        let out = law.control_with_model(&obs, ModelValues { b: bm, g: gm });
        law.diagnostics(diag);
        if !ctx.last {
            law.adapt(ctx.cfg.sample_period);
        }
        out
    } else if ctx.last {
        let out = law.control(&obs);
        law.diagnostics(diag);
        out
    } else {
        law.control_and_adapt(&obs, ctx.cfg.sample_period, diag)
    };
    o.u[j] = out.u;
    o.s[j] = out.s;
    o.saturated[j] = out.saturated;
}

/// Plant `j` of the block driven by its input `o.u[j]` (with the disturbance).
#[inline(always)]
fn driven<'a, P, L, D>(
    ctx: &Ctx<'a, P, D>,
    b: &Block<L>,
    o: &BlockOutputs,
    j: usize,
) -> Driven<'a, P, D> {
    let gi = b.start + j;
    Driven {
        plant: &ctx.plants[gi],
        dist: ctx.dist,
        agent: gi,
        u: o.u[j],
    }
}

/// Agent `j`'s state over the sample period, alone.
#[inline(always)]
fn integrate_agent<P: Plant, L: ControlLaw, D: InputDisturbance>(
    ctx: &Ctx<'_, P, D>,
    b: &mut Block<L>,
    o: &BlockOutputs,
    j: usize,
) {
    let n = ctx.dims.n;
    // Kept so that a blow-up inside the step can be explained (`staged_violation`).
    copy_small(&mut b.prev[..n], &b.x[j * n..(j + 1) * n]);
    let sys = driven(ctx, b, o, j);
    let x = &mut b.x[j * n..(j + 1) * n];
    if let Err(e) =
        ctx.cfg
            .integrator
            .advance(&sys, ctx.t, ctx.cfg.sample_period, x, &mut b.scratch)
    {
        b.failure
            .get_or_insert((b.start + j, format!("integrator: {e}")));
    }
}

/// The `g ≥ 2` agents from `j`, whose plants share lanes ([`lane_group`]), over the sample
/// period together: their states transposed into lanes, RK4 in lanes
/// ([`rk4_advance_lanes`]), transposed back. Unused lanes repeat agent `j` and are dropped.
/// Each agent gets the bits [`integrate_agent`] would give it (tested). The group is also
/// measured in lanes; `true` when it is also checked there: every new state inside the
/// envelope ([`Plant::envelope_holds_lanes`]) and every broadcast value finite, with neither
/// measurement noise nor finite differences to change the rows afterwards. Then
/// [`measure_and_check`] has nothing left to do for its agents; on `false` it runs for each.
#[inline(always)]
fn integrate_lanes<P: Plant, L: ControlLaw, D: InputDisturbance>(
    ctx: &Ctx<'_, P, D>,
    b: &mut Block<L>,
    o: &mut BlockOutputs,
    wrows: &mut [f64],
    j: usize,
    g: usize,
) -> bool {
    macro_rules! fixed {
        ($($n:literal)*) => {
            match ctx.dims.n {
                $($n => integrate_lanes_n::<P, L, D, $n>(ctx, b, o, wrows, j, g),)*
                _ => unreachable!("lane_group takes states of at most 8 entries"),
            }
        };
    }
    fixed!(1 2 3 4 5 6 7 8)
}

/// [`integrate_lanes`] for states of `N` entries.
#[inline(always)]
fn integrate_lanes_n<P: Plant, L: ControlLaw, D: InputDisturbance, const N: usize>(
    ctx: &Ctx<'_, P, D>,
    b: &mut Block<L>,
    o: &mut BlockOutputs,
    wrows: &mut [f64],
    j: usize,
    g: usize,
) -> bool {
    let Integrator::Rk4 { substeps } = ctx.cfg.integrator else {
        unreachable!("lane_group takes RK4 only")
    };
    let states = &mut b.x[j * N..(j + g) * N];
    let mut x = [[0.0; LANES]; N];
    let mut u = [0.0; LANES];
    let mut agents = [b.start + j; LANES];
    for (l, (prev, s)) in b
        .prev
        .chunks_exact_mut(N)
        .zip(states.chunks_exact(N))
        .enumerate()
    {
        let s: &[f64; N] = s.try_into().unwrap();
        // Kept so that a blow-up inside the step can be explained (`staged_violation`).
        *<&mut [f64; N]>::try_from(prev).unwrap() = *s;
        for (row, &v) in x.iter_mut().zip(s) {
            row[l] = v;
        }
        u[l] = o.u[j + l];
        agents[l] = b.start + j + l;
    }
    // Unused lanes repeat the group's first agent.
    for l in g..LANES {
        for row in x.iter_mut() {
            row[l] = row[0];
        }
        u[l] = u[0];
    }
    let sys = DrivenLanes {
        plant: &ctx.plants[b.start + j],
        dist: ctx.dist,
        agents,
        u,
    };
    rk4_advance_lanes(&sys, ctx.t, ctx.cfg.sample_period, substeps, &mut x);
    for (l, s) in states.chunks_exact_mut(N).enumerate() {
        for (v, row) in s.iter_mut().zip(&x) {
            *v = row[l];
        }
    }
    // The measurement in lanes too, while the states are transposed: [`measure`]'s values.
    let Dims { rho, ne, rl, .. } = *ctx.dims;
    let mut outs = [[0.0; LANES]; N];
    let (bs, gs) = sys
        .plant
        .output_derivatives_and_normal_form_lanes(&x, &mut outs[..rho]);
    // y^(ρ) = b + g·u in lanes, kept in memory as four contiguous values: LLVM's SLP
    // vectoriser starts from contiguous stores, and with only the scattered per-row stores
    // below it left the whole normal form (b, g) scalar, lane by lane (67 instructions per
    // agent-step more, docs/performance.md). The values are the same either way.
    let mut top = (V4::new(bs) + V4::new(gs) * V4::new(u)).to_array();
    std::hint::black_box(&mut top);
    let (y_next, eta_next) = (next_half(&mut o.y, ctx.k), next_half(&mut o.eta, ctx.k));
    for (l, s) in states.chunks_exact(N).enumerate() {
        let i = j + l;
        let row = &mut wrows[i * rl..(i + 1) * rl];
        for (r, lanes) in row[..rho].iter_mut().zip(&outs) {
            *r = lanes[l];
        }
        row[rho] = top[l];
        sys.plant
            .internal_state(s, &mut eta_next[i * ne..(i + 1) * ne]);
        y_next[i] = row[0];
    }
    // [`check`] for the whole group (unused lanes repeat its first agent).
    ctx.cfg.noise.is_none()
        && ctx.cfg.highest_derivative == HighestDerivative::Model
        && sys.plant.envelope_holds_lanes(&x)
        && all_finite_lanes(&outs[..rho])
        && synctrack_plant::all_finite(&top)
}

/// The half of a double buffer (`BlockOutputs::y`, `BlockOutputs::eta`) that the pass at
/// sample `k` writes: the one it does not read.
#[inline(always)]
fn next_half(pair: &mut [Vec<f64>; 2], k: u64) -> &mut [f64] {
    &mut pair[1 - (k % 2) as usize]
}

/// Agent `j`'s new state measured into its broadcast row (unless `measured`: its lane group
/// did that), then checked. `slot` is where its state before the step sits in `b.prev` (its
/// place in its lane group).
#[inline(always)]
fn measure_and_check<P: Plant, L: ControlLaw, D: InputDisturbance>(
    ctx: &Ctx<'_, P, D>,
    b: &mut Block<L>,
    o: &mut BlockOutputs,
    wrows: &mut [f64],
    j: usize,
    slot: usize,
    measured: bool,
) {
    let Dims { n, rho, ne, rl, .. } = *ctx.dims;
    let (y_next, eta_next) = (next_half(&mut o.y, ctx.k), next_half(&mut o.eta, ctx.k));
    let gi = b.start + j;
    let row = &ctx.incoming.now[(gi + 1) * rl..][..rl];
    let plant = &ctx.plants[gi];
    let x = &b.x[j * n..(j + 1) * n];
    let wrow = &mut wrows[j * rl..(j + 1) * rl];
    if !measured {
        y_next[j] = measure(
            plant,
            x,
            o.u[j],
            rho,
            wrow,
            &mut eta_next[j * ne..(j + 1) * ne],
        );
    }
    if let Some(noise) = &ctx.cfg.noise {
        noise.apply(gi, ctx.k + 1, &mut wrow[..rho]);
    }
    if ctx.cfg.highest_derivative == HighestDerivative::FiniteDifference {
        wrow[rho] = (wrow[rho - 1] - row[rho - 1]) / ctx.cfg.sample_period;
    }
    if b.failure.is_none()
        && let Some(reason) = check(plant, x, wrow)
    {
        // A state that is no longer finite names no cause; the stage that left the
        // envelope first does.
        let blown_up = x.iter().chain(wrow.iter()).any(|v| !v.is_finite());
        let reason = match ctx.cfg.integrator {
            Integrator::Rk4 { substeps } if blown_up => {
                let dt = ctx.cfg.sample_period;
                let sys = driven(ctx, b, o, j);
                let prev = &b.prev[slot * n..(slot + 1) * n];
                staged_violation(&sys, prev, ctx.t, dt, substeps).unwrap_or(reason)
            }
            _ => reason,
        };
        b.failure = Some((gi, reason));
    }
}

/// [`Driven`] for the [`LANES`] agents of a lane group.
struct DrivenLanes<'a, P, D> {
    plant: &'a P,
    dist: &'a D,
    agents: [usize; LANES],
    u: Lanes,
}

impl<P: Plant, D: InputDisturbance> RhsLanes for DrivenLanes<'_, P, D> {
    #[inline(always)]
    fn eval_lanes(&self, t: f64, x: &[Lanes], dx: &mut [Lanes]) {
        let mut v = self.u;
        for (v, &agent) in v.iter_mut().zip(&self.agents) {
            *v += self.dist.value(agent, t);
        }
        self.plant.rhs_lanes(x, &v, dx);
    }
}

/// `dst.copy_from_slice(src)` without a call into libc's `memcpy` for the few values of a
/// plant state: 4 to 8 values are two overlapping four-value moves (the `memcpy` call cost
/// about 44 instructions per agent-step, callgrind, docs/performance.md).
#[inline(always)]
fn copy_small(dst: &mut [f64], src: &[f64]) {
    let n = src.len();
    assert_eq!(dst.len(), n, "copy_small: lengths differ");
    if (4..=8).contains(&n) {
        let head: &[f64; 4] = src[..4].try_into().expect("n >= 4");
        let tail: &[f64; 4] = src[n - 4..].try_into().expect("n >= 4");
        let (head, tail) = (*head, *tail);
        dst[..4].copy_from_slice(&head);
        dst[n - 4..].copy_from_slice(&tail);
    } else {
        dst.copy_from_slice(src);
    }
}

/// Why the RK4 step from `x0` at `t0` failed, when the cause lies inside the step: the first
/// stage state (the argument of a right-hand-side evaluation) that is outside the plant's
/// envelope. A step whose stages leave the envelope usually ends in overflow or NaN, which
/// names no cause; this names the state that left first. `None` when every stage state is
/// inside (the end state alone is out). Cold path: runs only on a failure, and allocates.
fn staged_violation<P: Plant, D: InputDisturbance>(
    sys: &Driven<'_, P, D>,
    x0: &[f64],
    t0: f64,
    dt: f64,
    substeps: u32,
) -> Option<String> {
    let n = x0.len();
    let h = dt / f64::from(substeps);
    let (mut x, mut k, mut acc, mut stage) = (x0.to_vec(), vec![0.0; n], vec![0.0; n], x0.to_vec());
    for j in 0..substeps {
        let t = t0 + f64::from(j) * h;
        acc.iter_mut().for_each(|a| *a = 0.0);
        for (s, (c, w)) in [(0.0, 1.0), (0.5, 2.0), (0.5, 2.0), (1.0, 1.0)]
            .into_iter()
            .enumerate()
        {
            if s == 0 {
                stage.copy_from_slice(&x);
            } else {
                for m in 0..n {
                    stage[m] = x[m] + c * h * k[m];
                }
            }
            if let Some(v) = sys.plant.envelope_violation(&stage) {
                return Some(format!(
                    "{v} (inside the integration step from t = {t0} s: RK4 stage {} of substep {}, at t = {} s)",
                    s + 1,
                    j + 1,
                    t + c * h
                ));
            }
            sys.eval(t + c * h, &stage, &mut k);
            for m in 0..n {
                acc[m] += w * k[m];
            }
        }
        for m in 0..n {
            x[m] += h / 6.0 * acc[m];
        }
    }
    None
}

/// Sizes agree: `(followers, n, ρ, dim η)` of a team whose plants, laws, initial states and
/// graph fit together.
fn check_team<P: Plant, L: ControlLaw>(
    team: &Team<P, L>,
    comm: &CommModel,
) -> Result<(usize, usize, usize, usize), SimError> {
    let followers = team.plants.len();
    let bad = |m: String| Err(SimError::Setup(m));
    if followers == 0 {
        return bad("no followers".into());
    }
    if team.laws.len() != followers
        || team.initial_states.len() != followers
        || comm.followers() != followers
    {
        return bad(format!(
            "{} plants, {} laws, {} initial states, {} followers in the graph",
            followers,
            team.laws.len(),
            team.initial_states.len(),
            comm.followers()
        ));
    }
    let p0 = &team.plants[0];
    let (n, rho, ne) = (p0.state_dim(), p0.relative_degree(), p0.internal_dim());
    for (i, (p, l)) in team.plants.iter().zip(&team.laws).enumerate() {
        let id = i + 1;
        if (p.state_dim(), p.relative_degree(), p.internal_dim()) != (n, rho, ne) {
            return bad(format!("plant {id} has other dimensions than plant 1"));
        }
        let len = team.initial_states[i].len();
        if len != n {
            return bad(format!("initial state {id} has {len} entries, not {n}"));
        }
        if l.relative_degree() != rho {
            return bad(format!(
                "law {id} is for relative degree {}, plant has {rho}",
                l.relative_degree()
            ));
        }
        if let Some(d) = l.internal_dim()
            && d != ne
        {
            return bad(format!(
                "law {id} expects an internal state of dimension {d}, the plant has {ne}"
            ));
        }
    }
    Ok((followers, n, rho, ne))
}

/// The reference fits the plants' relative degree, the noise has one deviation per
/// derivative, the period and block size are positive.
fn check_config(
    cfg: &RunConfig,
    reference: &dyn Reference,
    reference_state: &[f64],
    rho: usize,
) -> Result<(), SimError> {
    let bad = |m: &str| Err(SimError::Setup(m.into()));
    if reference.order() != rho || reference.state_dim() != reference_state.len() {
        return bad("reference order or state length does not match");
    }
    if cfg.noise.as_ref().is_some_and(|n| n.std.len() != rho) {
        return bad("measurement noise needs one standard deviation per derivative");
    }
    if cfg.sample_period.is_nan() || cfg.sample_period <= 0.0 || cfg.chunk_size == 0 {
        return bad("sample period and chunk size must be positive");
    }
    Ok(())
}

/// Contiguous blocks of `chunk` agents with their state, laws, hold buffers and outputs;
/// `dims = (n, ρ + 1, dim η, number of diagnostics)`.
fn build_blocks<L>(
    laws: Vec<L>,
    initial_states: &[Vec<f64>],
    comm: &CommModel,
    chunk: usize,
    (n, rl, ne, nd): (usize, usize, usize, usize),
) -> (Vec<Block<L>>, Vec<BlockOutputs>) {
    let followers = initial_states.len();
    let (mut blocks, mut outs) = (Vec::new(), Vec::new());
    let mut laws = laws.into_iter();
    for start in (0..followers).step_by(chunk) {
        let len = chunk.min(followers - start);
        let x = initial_states[start..start + len].concat();
        let held = comm
            .phases()
            .iter()
            .map(|p| {
                let o = p.topology.offsets();
                vec![0.0; (o[start + len] - o[start]) * rl]
            })
            .collect();
        blocks.push(Block {
            start,
            len,
            laws: laws.by_ref().take(len).collect(),
            x,
            held,
            scratch: Scratch::new(n),
            yr: vec![0.0; rl],
            prev: vec![0.0; LANES * n],
            shares: Vec::new(),
            failure: None,
        });
        outs.push(BlockOutputs::new(start, len, ne, nd));
    }
    (blocks, outs)
}

/// The reference every law asks for, the diagnostics they publish and whether they ask for the
/// model; an error when two laws of the team disagree on any.
fn law_contract<L: ControlLaw>(laws: &[L]) -> Result<(ReferenceMode, Vec<String>, bool), SimError> {
    let first = &laws[0];
    let (mode, names) = (first.reference_mode(), first.diagnostic_names());
    let model = first.uses_model();
    for (i, l) in laws.iter().enumerate().skip(1) {
        if l.reference_mode() != mode {
            return Err(SimError::Setup(format!(
                "law {} asks for the {:?} reference, law 1 for {mode:?}: a team needs one",
                i + 1,
                l.reference_mode()
            )));
        }
        if l.diagnostic_names() != names {
            return Err(SimError::Setup(format!(
                "law {} publishes other diagnostics than law 1",
                i + 1
            )));
        }
        if l.uses_model() != model {
            return Err(SimError::Setup(format!(
                "law {} {} the plant's model and law 1 {}: a team needs one answer",
                i + 1,
                if model {
                    "does not ask for"
                } else {
                    "asks for"
                },
                if model { "does" } else { "does not" }
            )));
        }
    }
    check_diagnostic_names(&names)?;
    Ok((mode, names, model))
}

/// Diagnostic names become trace.csv column stems (`NAME_i`) and summary keys (`max_NAME`):
/// lower-case identifiers, distinct, and none of the runner's own columns.
fn check_diagnostic_names(names: &[String]) -> Result<(), SimError> {
    for (k, n) in names.iter().enumerate() {
        let ident = n.starts_with(|c: char| c.is_ascii_lowercase())
            && n.chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
        let reserved = ["t", "y_d", "y", "u", "s"].contains(&n.as_str())
            || n.strip_prefix("eta")
                .is_some_and(|d| d.is_empty() || d.chars().all(|c| c.is_ascii_digit()));
        if !ident || reserved || names[..k].contains(n) {
            return Err(SimError::Setup(format!(
                "the law's diagnostic `{n}` must be a distinct lower-case identifier \
                 ([a-z][a-z0-9_]*) other than t, y_d, y, u, s and eta…"
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::copy_small;

    /// Every length, including the overlapping-move lengths 4 to 8, copies exactly.
    #[test]
    fn copy_small_copies_every_length() {
        for n in 0..12 {
            let src: Vec<f64> = (0..n).map(|i| i as f64 + 0.5).collect();
            let mut dst = vec![f64::NAN; n];
            copy_small(&mut dst, &src);
            assert_eq!(dst, src, "n = {n}");
        }
    }
}
