//! Running a validated scenario: the only place that names the concrete plant and law.

use std::time::Instant;

use synctrack_control::{ControlLaw, ReferenceMode, SyncLaw};
use synctrack_nn::RbfNetwork;
use synctrack_plant::{Disturbance, XCell50};

use super::Scenario;
use crate::error::{Divergence, SimError};
use crate::metrics::{Metrics, MetricsAccumulator};
use crate::observe::{Observer, TraceRecorder};
use crate::output::{Performance, Summary};
use crate::runner::{
    InputDisturbance, NoDisturbance, ReferenceSource, RunConfig, RunStats, Runner, Team,
};
use crate::trace::Trace;

/// Each follower's own [`Disturbance`].
struct PerAgent(Vec<Disturbance>);

impl InputDisturbance for PerAgent {
    #[inline]
    fn value(&self, agent: usize, t: f64) -> f64 {
        self.0[agent].value(t)
    }
}

/// What a run produced. A diverged run still has its trace and metrics up to the last good
/// sample, and `error` says where it stopped.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    /// The recorded samples.
    pub trace: Trace,
    /// Statistics over all followers at the recorded instants.
    pub metrics: Metrics,
    /// Counts.
    pub stats: RunStats,
    /// Set when the run stopped early.
    pub error: Option<Divergence>,
    /// Wall-clock time of the simulation loop (s).
    pub wall_s: f64,
}

impl RunOutcome {
    /// The summary.json contents.
    pub fn summary(&self, scenario: &Scenario) -> Summary {
        let perf = Performance {
            wall_s: self.wall_s,
            control_steps: self.stats.control_steps,
            agent_steps: self.stats.agent_steps,
            agent_steps_per_s: if self.wall_s > 0.0 {
                self.stats.agent_steps as f64 / self.wall_s
            } else {
                0.0
            },
            threads: rayon::current_num_threads(),
        };
        Summary::new(
            &scenario.spec.name,
            scenario.spec.seed,
            scenario.followers,
            scenario.sample_period,
            self.stats.t_final,
            self.metrics.clone(),
            self.error.as_ref(),
            scenario.topology.clone(),
            scenario
                .warnings
                .iter()
                .cloned()
                .chain(self.run_warnings())
                .collect(),
            perf,
        )
    }

    /// Warnings about the run itself, for `summary.json` and stderr. A run that stays inside
    /// the flight envelope is not stopped, but one whose inputs sit on their limits much of
    /// the time after `metrics.after` has most likely lost tracking (a sample rate too slow
    /// for the gains, see `docs/studies.md`), and says so.
    pub fn run_warnings(&self) -> Vec<String> {
        let frac = self.metrics.control.saturated_fraction_after;
        if self.error.is_none() && frac > SATURATION_WARNING {
            vec![format!(
                "inputs on their limits in {:.1} % of the samples after t = {} s: the loop has \
                 probably lost tracking (max error {:.3e} m)",
                100.0 * frac,
                self.metrics.tracking.after,
                self.metrics.tracking.max_abs_error
            )]
        } else {
            Vec::new()
        }
    }
}

/// Fraction of saturated input samples after `metrics.after` above which a completed run
/// carries a warning. The paper scenario has 0; its 850 Hz variant, which no longer tracks,
/// has 0.16.
pub const SATURATION_WARNING: f64 = 0.1;

impl Scenario {
    /// The run settings this scenario implies.
    pub fn run_config(&self, source: ReferenceSource) -> RunConfig {
        let mut cfg = RunConfig::new(self.sample_period, self.last_sample);
        cfg.integrator = self.integrator;
        cfg.reference_source = source;
        cfg.noise = self.noise.clone();
        cfg
    }

    /// The followers' laws (fresh adaptive state).
    pub fn laws(&self) -> Vec<SyncLaw<RbfNetwork>> {
        let ne = self
            .plants
            .first()
            .map_or(0, synctrack_plant::Plant::internal_dim);
        // Validation already built one law with these arguments, so this cannot fail.
        (0..self.followers)
            .filter_map(|_| SyncLaw::new(&self.law, self.nn.clone(), ne).ok())
            .collect()
    }

    /// Run the scenario with the trace recorder and metrics accumulator it defines, plus
    /// `extra` observers (progress). Divergence is not an `Err`: see [`RunOutcome::error`].
    pub fn run(&self, extra: &mut [&mut dyn Observer]) -> Result<RunOutcome, SimError> {
        let laws = self.laws();
        let source = match laws.first().map(ControlLaw::reference_mode) {
            Some(ReferenceMode::Leader) => ReferenceSource::Leader,
            _ => ReferenceSource::Neighbours,
        };
        let u_limit = laws.first().and_then(ControlLaw::input_limit);
        let team = Team {
            plants: self.plants.clone(),
            laws,
            initial_states: self.initial_states.clone(),
        };
        let mut recorder = TraceRecorder::new(self.record_every, self.record_agents.clone());
        recorder.set_u_limit(u_limit);
        let mut metrics =
            MetricsAccumulator::new(self.followers, self.record_every, self.metrics_after);
        let cfg = self.run_config(source);
        let started = Instant::now();
        let result = match &self.disturbances {
            None => self.run_with(team, NoDisturbance, cfg, &mut recorder, &mut metrics, extra),
            Some(d) => self.run_with(
                team,
                PerAgent(d.clone()),
                cfg,
                &mut recorder,
                &mut metrics,
                extra,
            ),
        };
        let wall_s = started.elapsed().as_secs_f64();
        let (stats, error) = match result {
            Ok(stats) => (stats, None),
            Err((stats, SimError::Diverged(d))) => (stats, Some(d)),
            Err((stats, SimError::Integrator { t, agent, reason })) => {
                let k = (t / self.sample_period).round() as u64;
                (
                    stats,
                    Some(Divergence {
                        t,
                        k,
                        agent,
                        reason: format!("integrator failed: {reason}"),
                    }),
                )
            }
            Err((_, e)) => return Err(e),
        };
        Ok(RunOutcome {
            trace: recorder.into_trace(),
            metrics: metrics.metrics(),
            stats,
            error,
            wall_s,
        })
    }

    fn run_with<D: InputDisturbance>(
        &self,
        team: Team<XCell50, SyncLaw<RbfNetwork>>,
        dist: D,
        cfg: RunConfig,
        recorder: &mut TraceRecorder,
        metrics: &mut MetricsAccumulator,
        extra: &mut [&mut dyn Observer],
    ) -> Result<RunStats, (RunStats, SimError)> {
        let reference = Box::new(self.reference.clone());
        let mut runner = Runner::new(
            team,
            reference,
            self.reference_state.clone(),
            self.comm.clone(),
            dist,
            cfg,
        )
        .map_err(|e| {
            (
                RunStats {
                    control_steps: 0,
                    agent_steps: 0,
                    t_final: 0.0,
                },
                e,
            )
        })?;
        let mut observers: Vec<&mut dyn Observer> = vec![recorder, metrics];
        for o in extra.iter_mut() {
            observers.push(&mut **o);
        }
        runner.run(&mut observers).map_err(|e| (runner.stats(), e))
    }
}
