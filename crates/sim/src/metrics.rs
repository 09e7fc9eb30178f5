//! The metrics accumulator: the numbers of `summary.json`, over every follower and every
//! control sample (a run's pipeline passes `every = 1`; the record decimation is for
//! trace.csv only), accumulated in agent order so the result does not depend on the thread
//! count.

use serde::Serialize;

use crate::observe::{Decimation, Observer, Sample};

/// Tracking error of one follower.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AgentTracking {
    /// Follower id (1-based).
    pub agent: usize,
    /// max |y_i − y_d| over the samples with t ≥ after.
    pub max_abs_error: f64,
    /// RMS of y_i − y_d over the same samples.
    pub rms_error: f64,
}

/// Tracking errors (`summary.tracking`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Tracking {
    /// Errors count from this time on (s).
    pub after: f64,
    /// Number of sample instants that counted.
    pub samples: u64,
    /// Largest per-agent maximum.
    pub max_abs_error: f64,
    /// RMS over all agents and samples that counted.
    pub rms_error: f64,
    /// Per follower, in order.
    pub per_agent: Vec<AgentTracking>,
}

/// Input statistics (`summary.control`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ControlStats {
    /// max |u_i| over all samples and agents.
    pub max_abs_u: f64,
    /// max |u_i| over the samples with t ≥ after (0 when none counted).
    pub max_abs_u_after: f64,
    /// Fraction of (sample, agent) pairs at which u was saturated.
    pub saturated_fraction: f64,
    /// The same fraction over samples with t ≥ after only.
    pub saturated_fraction_after: f64,
    /// First sample time at which some input was saturated (null if never).
    pub first_saturated_t: Option<f64>,
    /// Last sample time at which some input was saturated (null if never).
    pub last_saturated_t: Option<f64>,
}

/// The law's diagnostics (`summary.adaptation`): for each name its largest value over all
/// samples and agents, serialised as `{"max_NAME": value, …}` in the law's order
/// (the paper's law: `max_theta_norm`, `max_phi_hat`). Null when nothing was recorded.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AdaptationStats {
    /// `(name, max)` per diagnostic.
    pub maxima: Vec<(String, f64)>,
}

impl AdaptationStats {
    /// The largest value of diagnostic `name`, if the law has it.
    pub fn max(&self, name: &str) -> Option<f64> {
        self.maxima.iter().find(|(n, _)| n == name).map(|&(_, v)| v)
    }
}

impl Serialize for AdaptationStats {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = ser.serialize_map(Some(self.maxima.len()))?;
        for (name, v) in &self.maxima {
            map.serialize_entry(&format!("max_{name}"), v)?;
        }
        map.end()
    }
}

/// Internal-state range (`summary.internal`), first component of η (null for a plant
/// without internal state).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InternalStats {
    /// Smallest η_i,1.
    pub min: f64,
    /// Largest η_i,1.
    pub max: f64,
}

/// All metrics of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    /// Tracking errors.
    pub tracking: Tracking,
    /// Inputs.
    pub control: ControlStats,
    /// Adaptive parameters.
    pub adaptation: AdaptationStats,
    /// Internal dynamics.
    pub internal: InternalStats,
}

/// Accumulates [`Metrics`] as an observer.
#[derive(Debug, Clone)]
pub struct MetricsAccumulator {
    every: Decimation,
    after: f64,
    max_err: Vec<f64>,
    sum_sq: Vec<f64>,
    counted: u64,
    pairs: u64,
    sat: u64,
    pairs_after: u64,
    sat_after: u64,
    first_sat: Option<f64>,
    last_sat: Option<f64>,
    max_u: f64,
    max_u_after: f64,
    diag_names: Vec<String>,
    diag_max: Vec<f64>,
    eta_min: f64,
    eta_max: f64,
}

impl MetricsAccumulator {
    /// Metrics over `followers` agents at every `every`-th sample; errors from `after` on;
    /// maxima of the law's diagnostics `diagnostic_names`.
    pub fn new(followers: usize, every: u64, after: f64, diagnostic_names: Vec<String>) -> Self {
        Self {
            every: Decimation::new(every),
            after,
            max_err: vec![0.0; followers],
            sum_sq: vec![0.0; followers],
            counted: 0,
            pairs: 0,
            sat: 0,
            pairs_after: 0,
            sat_after: 0,
            first_sat: None,
            last_sat: None,
            max_u: 0.0,
            max_u_after: 0.0,
            diag_max: vec![f64::NEG_INFINITY; diagnostic_names.len()],
            diag_names: diagnostic_names,
            eta_min: f64::INFINITY,
            eta_max: f64::NEG_INFINITY,
        }
    }

    /// The metrics so far.
    pub fn metrics(&self) -> Metrics {
        let n = self.max_err.len();
        let per_agent: Vec<AgentTracking> = (0..n)
            .map(|i| AgentTracking {
                agent: i + 1,
                max_abs_error: self.max_or_none(self.max_err[i]),
                rms_error: rms(self.sum_sq[i], self.counted),
            })
            .collect();
        let total_sq: f64 = self.sum_sq.iter().sum();
        let frac = |a: u64, b: u64| if b == 0 { 0.0 } else { a as f64 / b as f64 };
        Metrics {
            tracking: Tracking {
                after: self.after,
                samples: self.counted,
                max_abs_error: self.max_or_none(self.max_err.iter().copied().fold(0.0, f64::max)),
                rms_error: rms(total_sq, self.counted * n as u64),
                per_agent,
            },
            control: ControlStats {
                max_abs_u: self.max_u,
                max_abs_u_after: self.max_u_after,
                saturated_fraction: frac(self.sat, self.pairs),
                saturated_fraction_after: frac(self.sat_after, self.pairs_after),
                first_saturated_t: self.first_sat,
                last_saturated_t: self.last_sat,
            },
            adaptation: AdaptationStats {
                maxima: self
                    .diag_names
                    .iter()
                    .cloned()
                    .zip(self.diag_max.iter().copied())
                    .collect(),
            },
            internal: InternalStats {
                min: self.eta_min,
                max: self.eta_max,
            },
        }
    }
}

impl MetricsAccumulator {
    /// A largest error over no samples is not 0 (which would read as perfect tracking) but
    /// NaN, written as `null` like the rms.
    fn max_or_none(&self, max: f64) -> f64 {
        if self.counted == 0 { f64::NAN } else { max }
    }
}

fn rms(sum_sq: f64, count: u64) -> f64 {
    if count == 0 {
        f64::NAN
    } else {
        (sum_sq / count as f64).sqrt()
    }
}

impl Observer for MetricsAccumulator {
    fn observe(&mut self, s: &Sample<'_>) {
        if !self.every.keeps(s.k) {
            return;
        }
        let y_d = s.y_d();
        let counts = s.t >= self.after;
        let mut any_sat = false;
        // Straight over each block's arrays (what `s.agents()` yields, agent by agent, without
        // building the per-agent views): about half the instructions per agent-step.
        let parity = (s.k % 2) as usize;
        let mut first = 0;
        for b in s.blocks {
            let n = b.len;
            let (y, u, sat) = (&b.y[parity][..n], &b.u[..n], &b.saturated[..n]);
            let (eta, ne) = (&b.eta[parity], b.eta_dim);
            let (diag, nd) = (&b.diag, b.diag_dim);
            let max_err = &mut self.max_err[first..first + n];
            let sum_sq = &mut self.sum_sq[first..first + n];
            for j in 0..n {
                let ua = u[j].abs();
                if counts {
                    let e = y[j] - y_d;
                    max_err[j] = max_acc(max_err[j], e.abs());
                    sum_sq[j] += e * e;
                    self.max_u_after = max_acc(self.max_u_after, ua);
                }
                self.max_u = max_acc(self.max_u, ua);
                max_into(&mut self.diag_max, &diag[j * nd..(j + 1) * nd]);
                // η₁, NaN for a plant without an internal state (as `AgentSample::eta1`).
                let eta1 = if ne == 0 { f64::NAN } else { eta[j * ne] };
                self.eta_min = min_acc(self.eta_min, eta1);
                self.eta_max = max_acc(self.eta_max, eta1);
                if sat[j] {
                    any_sat = true;
                    self.sat += 1;
                    if counts {
                        self.sat_after += 1;
                    }
                }
            }
            first += n;
        }
        let n = s.followers() as u64;
        self.pairs += n;
        if counts {
            self.counted += 1;
            self.pairs_after += n;
        }
        if any_sat {
            self.first_sat.get_or_insert(s.t);
            self.last_sat = Some(s.t);
        }
    }
}

/// `acc.max(x)` for an accumulator that is never NaN (every one here starts at 0 or ±∞ and
/// only ever takes a non-NaN `x`): a NaN `x` leaves `acc`, as `f64::max` does, and so does an
/// `x` equal to `acc` (as the x86-64 lowering of `f64::max` does). One `maxsd` where
/// `f64::max`, which must also turn a NaN `acc` into `x`, takes seven SSE2 instructions (about
/// 35 instructions per agent-step of the paper scenario, docs/performance.md).
#[inline(always)]
fn max_acc(acc: f64, x: f64) -> f64 {
    if x > acc { x } else { acc }
}

/// [`max_acc`] for a minimum.
#[inline(always)]
fn min_acc(acc: f64, x: f64) -> f64 {
    if x < acc { x } else { acc }
}

/// `m[i] = m[i].max(v[i])` over the shorter of the two, compiled for the usual one to four
/// diagnostics of a law (the paper law has two): without the loop set-up of an unknown length,
/// about 30 instructions per agent-step less (callgrind, docs/performance.md).
#[inline(always)]
fn max_into(m: &mut [f64], v: &[f64]) {
    #[inline(always)]
    fn fixed<const K: usize>(m: &mut [f64], v: &[f64]) -> bool {
        match (<&mut [f64; K]>::try_from(m), <&[f64; K]>::try_from(v)) {
            (Ok(m), Ok(v)) => {
                for i in 0..K {
                    m[i] = max_acc(m[i], v[i]);
                }
                true
            }
            _ => false,
        }
    }
    let done = fixed::<2>(&mut *m, v)
        || fixed::<1>(&mut *m, v)
        || fixed::<3>(&mut *m, v)
        || fixed::<4>(&mut *m, v);
    if !done {
        for (a, &b) in m.iter_mut().zip(v) {
            *a = max_acc(*a, b);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{max_acc, max_into, min_acc};

    /// For every accumulator that is not NaN, `max_acc` and `min_acc` are `f64::max` and
    /// `f64::min` (as values: a zero's sign is unspecified for those), NaN samples included.
    #[test]
    fn accumulators_are_f64_max_and_min_ignoring_nan_samples() {
        let vals = [
            f64::NEG_INFINITY,
            -3.5,
            -0.0,
            0.0,
            1e-310,
            2.0,
            f64::INFINITY,
            f64::NAN,
        ];
        for &acc in vals.iter().filter(|v| !v.is_nan()) {
            for &x in &vals {
                let (mx, mn) = (max_acc(acc, x), min_acc(acc, x));
                assert!(!mx.is_nan() && !mn.is_nan(), "acc {acc}, x {x}");
                assert_eq!(mx, acc.max(x), "max, acc {acc}, x {x}");
                assert_eq!(mn, acc.min(x), "min, acc {acc}, x {x}");
                if x.is_nan() {
                    assert_eq!((mx.to_bits(), mn.to_bits()), (acc.to_bits(), acc.to_bits()));
                }
            }
        }
    }

    /// Every length, equal or not (the shorter one counts), and NaN entries (ignored by
    /// `f64::max`), give what the plain loop gives.
    #[test]
    fn max_into_matches_the_plain_loop() {
        for lm in 0..6 {
            for lv in 0..6 {
                let m0: Vec<f64> = (0..lm).map(|i| i as f64 - 2.0).collect();
                let v: Vec<f64> = (0..lv)
                    .map(|i| if i == 1 { f64::NAN } else { 2.5 - i as f64 })
                    .collect();
                let mut want = m0.clone();
                for (a, &b) in want.iter_mut().zip(&v) {
                    *a = a.max(b);
                }
                let mut got = m0.clone();
                max_into(&mut got, &v);
                let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&got), bits(&want), "lengths {lm}, {lv}");
            }
        }
    }
}
