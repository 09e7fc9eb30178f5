//! The metrics accumulator: the numbers of `summary.json`, over every follower and every
//! control sample (a run's pipeline passes `every = 1`; the record decimation is for
//! trace.csv only), accumulated in agent order so the result does not depend on the thread
//! count.

use serde::Serialize;

use crate::observe::{BlockOutputs, Decimation, Observer, Sample};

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
            // The law's usual one to four diagnostics run a copy of the loop compiled for
            // their number (the same operations): the dispatch is made once per block, not
            // once per agent (docs/performance.md).
            let k = b.diag_dim;
            any_sat |= match k {
                2 if self.diag_max.len() == 2 => self.block::<2>(b, first, parity, y_d, counts),
                1 if self.diag_max.len() == 1 => self.block::<1>(b, first, parity, y_d, counts),
                3 if self.diag_max.len() == 3 => self.block::<3>(b, first, parity, y_d, counts),
                4 if self.diag_max.len() == 4 => self.block::<4>(b, first, parity, y_d, counts),
                _ => self.block::<0>(b, first, parity, y_d, counts),
            };
            first += b.len;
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

impl MetricsAccumulator {
    /// One block's agents of a kept sample into the accumulators; whether any saturated.
    /// `K` is the number of diagnostics when the block and the accumulator agree on it (1 to
    /// 4); `K = 0` takes any number (the maxima over the shorter of the two, [`max_into`]).
    ///
    /// Each accumulator takes the block's agents in their order, one accumulator after the
    /// other, in locals written back once per block: the same operations on each as one
    /// loop over the agents that updates all of them, so the same values, without the
    /// reloads of the accumulators that such a loop's stores through `self` force (12
    /// instructions per agent-step of the paper scenario, docs/performance.md).
    #[inline(always)]
    fn block<const K: usize>(
        &mut self,
        b: &BlockOutputs,
        first: usize,
        parity: usize,
        y_d: f64,
        counts: bool,
    ) -> bool {
        let n = b.len;
        let (y, u, sat) = (&b.y[parity][..n], &b.u[..n], &b.saturated[..n]);
        let (eta, ne) = (&b.eta[parity], b.eta_dim);
        let (diag, nd) = (&b.diag, b.diag_dim);
        if counts {
            let max_err = &mut self.max_err[first..first + n];
            let sum_sq = &mut self.sum_sq[first..first + n];
            let mut max_u = self.max_u_after;
            for (((&yj, &uj), me), sq) in y.iter().zip(u).zip(max_err).zip(sum_sq) {
                let e = yj - y_d;
                *me = max_acc(*me, e.abs());
                *sq += e * e;
                max_u = max_acc(max_u, uj.abs());
            }
            self.max_u_after = max_u;
        }
        self.max_u = u.iter().fold(self.max_u, |m, &uj| max_acc(m, uj.abs()));
        if K == 0 {
            for j in 0..n {
                max_into(&mut self.diag_max, &diag[j * nd..(j + 1) * nd]);
            }
        } else {
            let mut m: [f64; K] = self.diag_max[..].try_into().unwrap();
            for v in diag[..n * K].chunks_exact(K) {
                for i in 0..K {
                    m[i] = max_acc(m[i], v[i]);
                }
            }
            self.diag_max.copy_from_slice(&m);
        }
        // η₁ of each agent; a plant without an internal state gives NaN (as
        // `AgentSample::eta1`), which leaves both accumulators as they are.
        if ne > 0 {
            let (mut lo, mut hi) = (self.eta_min, self.eta_max);
            for &eta1 in eta[..n * ne].iter().step_by(ne) {
                lo = min_acc(lo, eta1);
                hi = max_acc(hi, eta1);
            }
            (self.eta_min, self.eta_max) = (lo, hi);
        }
        let saturated = sat.iter().filter(|&&s| s).count() as u64;
        self.sat += saturated;
        if counts {
            self.sat_after += saturated;
        }
        saturated > 0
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

/// `m[i] = m[i].max(v[i])` over the shorter of the two: the maxima of
/// [`MetricsAccumulator::block`]'s general copy (`K = 0`). The usual one to four diagnostics
/// never come here: that dispatch is made once per block.
#[inline(always)]
fn max_into(m: &mut [f64], v: &[f64]) {
    for (a, &b) in m.iter_mut().zip(v) {
        *a = max_acc(*a, b);
    }
}

#[cfg(test)]
mod tests {
    use super::{MetricsAccumulator, max_acc, max_into, min_acc};
    use crate::observe::{BlockOutputs, Observer, Sample};

    /// Every copy of the per-block loop (one to four diagnostics, and any other number, also
    /// when the law names fewer diagnostics than the blocks carry) gives the maxima, extremes
    /// and counts of a direct fold over the samples with `f64::max` and `f64::min`.
    #[test]
    fn the_per_block_copies_match_a_direct_fold() {
        for (nd, names) in [
            (0, 0),
            (1, 1),
            (2, 2),
            (3, 3),
            (4, 4),
            (5, 5),
            (3, 2),
            (2, 3),
        ] {
            let names: Vec<String> = (0..names).map(|i| format!("d{i}")).collect();
            let lens = [3, 2];
            let mut acc = MetricsAccumulator::new(5, 1, 0.02, names.clone());
            let mut blocks: Vec<BlockOutputs> = lens
                .iter()
                .scan(0, |start, &len| {
                    let b = BlockOutputs::new(*start, len, 1, nd);
                    *start += len;
                    Some(b)
                })
                .collect();
            let v = |k: usize, i: usize, m: usize| ((k * 31 + i * 7 + m * 3) as f64 * 0.61).sin();
            let (mut diag_max, mut u_max) = (vec![f64::NEG_INFINITY; names.len().min(nd)], 0.0f64);
            let (mut eta_min, mut eta_max, mut sat) = (f64::INFINITY, f64::NEG_INFINITY, 0u64);
            for k in 0..6u64 {
                let parity = (k % 2) as usize;
                for b in blocks.iter_mut() {
                    for j in 0..b.len {
                        let i = b.start + j;
                        let kk = k as usize;
                        b.y[parity][j] = v(kk, i, 0);
                        b.u[j] = 3.0 * v(kk, i, 1);
                        b.eta[parity][j] = v(kk, i, 2);
                        b.saturated[j] = v(kk, i, 3) > 0.5;
                        for m in 0..nd {
                            b.diag[j * nd + m] = 2.0 * v(kk, i, 4 + m);
                        }
                        u_max = u_max.max(b.u[j].abs());
                        eta_min = eta_min.min(b.eta[parity][j]);
                        eta_max = eta_max.max(b.eta[parity][j]);
                        sat += u64::from(b.saturated[j]);
                        for (m, d) in diag_max.iter_mut().enumerate() {
                            *d = d.max(b.diag[j * nd + m]);
                        }
                    }
                }
                let leader = [0.1 * k as f64];
                acc.observe(&Sample {
                    k,
                    t: 0.01 * k as f64,
                    leader: &leader,
                    phase: 0,
                    diagnostic_names: &names,
                    blocks: &blocks,
                    chunk: 3,
                    followers: 5,
                });
            }
            let m = acc.metrics();
            let got: Vec<f64> = m.adaptation.maxima.iter().map(|&(_, x)| x).collect();
            assert_eq!(
                got[..diag_max.len()],
                diag_max[..],
                "nd = {nd}, names {names:?}"
            );
            // A diagnostic the blocks do not carry keeps its start.
            assert!(
                got[diag_max.len()..]
                    .iter()
                    .all(|&x| x == f64::NEG_INFINITY)
            );
            assert_eq!(m.control.max_abs_u, u_max, "nd = {nd}");
            assert_eq!((m.internal.min, m.internal.max), (eta_min, eta_max));
            assert_eq!(m.control.saturated_fraction, sat as f64 / 30.0);
            assert!(sat > 0 && sat < 30, "the data saturate some agents only");
        }
    }

    /// The tracking errors, the inputs' maxima and the saturation counts after `after`, and
    /// η₁'s range for plants with 0, 1 and 2 internal states, against direct folds over the
    /// samples and agents (`f64::max`, `f64::min`, sums in agent order per follower).
    #[test]
    fn tracking_saturation_and_eta_match_a_direct_fold() {
        for ne in [0, 1, 2] {
            let (n, after) = (5, 0.02);
            let mut acc = MetricsAccumulator::new(n, 1, after, vec!["d".into()]);
            let mut blocks = vec![
                BlockOutputs::new(0, 3, ne, 1),
                BlockOutputs::new(3, 2, ne, 1),
            ];
            let v = |k: usize, i: usize, m: usize| ((k * 17 + i * 5 + m * 11) as f64 * 0.73).sin();
            let (mut max_err, mut sum_sq) = (vec![0.0f64; n], vec![0.0f64; n]);
            let (mut u_max, mut u_max_after) = (0.0f64, 0.0f64);
            let (mut eta_min, mut eta_max) = (f64::INFINITY, f64::NEG_INFINITY);
            let (mut sat, mut sat_after, mut counted) = (0u64, 0u64, 0u64);
            let mut first_sat = None;
            for k in 0..7u64 {
                let (parity, kk, t) = ((k % 2) as usize, k as usize, 0.01 * k as f64);
                let y_d = 0.3 * v(kk, 9, 9);
                let counts = t >= after;
                counted += u64::from(counts);
                for b in blocks.iter_mut() {
                    for j in 0..b.len {
                        let i = b.start + j;
                        b.y[parity][j] = v(kk, i, 0);
                        b.u[j] = 3.0 * v(kk, i, 1);
                        // η₂ (ne = 2) spans a wider range than η₁: only η₁ must count.
                        for m in 0..ne {
                            b.eta[parity][j * ne + m] = (1 + 9 * m) as f64 * v(kk, i, 2 + m);
                        }
                        b.saturated[j] = v(kk, i, 5) > 0.4;
                        b.diag[j] = v(kk, i, 6);
                        let e = b.y[parity][j] - y_d;
                        if counts {
                            max_err[i] = max_err[i].max(e.abs());
                            sum_sq[i] += e * e;
                            u_max_after = u_max_after.max(b.u[j].abs());
                            sat_after += u64::from(b.saturated[j]);
                        }
                        u_max = u_max.max(b.u[j].abs());
                        if ne > 0 {
                            eta_min = eta_min.min(b.eta[parity][j * ne]);
                            eta_max = eta_max.max(b.eta[parity][j * ne]);
                        }
                        if b.saturated[j] {
                            sat += 1;
                            first_sat.get_or_insert(t);
                        }
                    }
                }
                let leader = [y_d];
                let names = ["d".to_string()];
                acc.observe(&Sample {
                    k,
                    t,
                    leader: &leader,
                    phase: 0,
                    diagnostic_names: &names,
                    blocks: &blocks,
                    chunk: 3,
                    followers: n,
                });
            }
            let m = acc.metrics();
            assert_eq!(m.tracking.samples, counted);
            for i in 0..n {
                let a = &m.tracking.per_agent[i];
                assert_eq!(a.max_abs_error, max_err[i], "ne = {ne}, agent {i}");
                assert_eq!(
                    a.rms_error,
                    (sum_sq[i] / counted as f64).sqrt(),
                    "ne = {ne}"
                );
            }
            assert_eq!(m.control.max_abs_u, u_max);
            assert_eq!(m.control.max_abs_u_after, u_max_after);
            assert!(
                u_max_after < u_max,
                "the first samples hold the largest input"
            );
            assert_eq!(m.control.saturated_fraction, sat as f64 / (7 * n) as f64);
            let pairs_after = (counted * n as u64) as f64;
            assert_eq!(
                m.control.saturated_fraction_after,
                sat_after as f64 / pairs_after
            );
            assert!(
                sat_after > 0 && sat_after < sat,
                "some saturation before and after"
            );
            assert_eq!(m.control.first_saturated_t, first_sat);
            assert_eq!(
                (m.internal.min, m.internal.max),
                (eta_min, eta_max),
                "ne = {ne}"
            );
            assert_eq!(ne == 0, eta_min == f64::INFINITY, "no η, no range");
        }
    }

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
