//! A recorded run: the columns of `trace.csv`, held in memory column by column.
//!
//! Contract shared by the runner (which fills it) and `synctrack-report` (which plots it).
//! Add fields freely; do not rename these.

/// The recorded time series of one follower (agent ids are 1-based in files).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AgentSeries {
    /// Output y_i (m for the helicopter).
    pub y: Vec<f64>,
    /// Applied input u_i (mrad for the helicopter).
    pub u: Vec<f64>,
    /// Filtered error s_i.
    pub s: Vec<f64>,
    /// ‖θ̂_i‖.
    pub theta_norm: Vec<f64>,
    /// φ̂_i.
    pub phi_hat: Vec<f64>,
    /// First component of the internal state η_i (rotor speed, rad/s, for the helicopter).
    pub eta: Vec<f64>,
}

/// A recorded run. `t[k]` and `y_d[k]` go with `agents[i].*[k]`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trace {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// Desired trajectory y_d at those times.
    pub y_d: Vec<f64>,
    /// One series per follower, follower i at index i - 1.
    pub agents: Vec<AgentSeries>,
    /// Input saturation limit, if the law has one (for plots), in the input's units.
    pub u_limit: Option<f64>,
    /// The 1-based follower id of each series in `agents`. [`Trace::new`] records every
    /// follower (`1..=N`, so `agents[i - 1]` is follower i); a scenario may record a subset.
    pub agent_ids: Vec<usize>,
}

impl Trace {
    /// An empty trace for `followers` agents.
    pub fn new(followers: usize) -> Self {
        Self::with_agent_ids((1..=followers).collect())
    }
    /// An empty trace for the followers `ids` (1-based).
    pub fn with_agent_ids(ids: Vec<usize>) -> Self {
        Self {
            agents: vec![AgentSeries::default(); ids.len()],
            agent_ids: ids,
            ..Self::default()
        }
    }
    /// Number of recorded rows.
    pub fn len(&self) -> usize {
        self.t.len()
    }
    /// Whether nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
    /// Number of recorded followers.
    pub fn followers(&self) -> usize {
        self.agents.len()
    }
}
