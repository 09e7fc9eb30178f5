//! Running a validated scenario: the plants and the law it names, through the generic
//! pipeline ([`crate::pipeline::run`]).

use super::Scenario;
use crate::error::SimError;
use crate::observe::Observer;
use crate::output::Summary;
use crate::pipeline::RunOutcome;

impl Scenario {
    /// Run the scenario with the trace recorder and metrics accumulator it defines, plus
    /// `extra` observers (progress). Divergence is not an `Err`: see [`RunOutcome::error`].
    pub fn run(&self, extra: &mut [&mut dyn Observer]) -> Result<RunOutcome, SimError> {
        let laws = self.law.team(self.followers());
        self.plants
            .run(&self.setup, &self.initial_states, laws, extra)
    }

    /// The summary.json contents of `outcome`, a run of this scenario.
    pub fn summary(&self, outcome: &RunOutcome) -> Summary {
        outcome.summary(&self.setup)
    }
}
