//! The communication model: who hears whom, with which weight, how late, and how reliably.
//!
//! At sample `k` follower `i` forms `y_ir^(m) = Σ_j a_ij ỹ_j^(m)` for `m = 0..ρ`, where
//! `a_ij` is the row-normalised weight of the active topology and `ỹ_j` is what it received
//! from neighbour `j` over that link:
//! - ideal (the paper): `ỹ_j(k) = y_j(k)`, the broadcast of the same sample;
//! - delay `d` samples on the link: `ỹ_j(k) = y_j(max(k − d, 0))`;
//! - packet loss with probability `p`: each packet is lost independently (a pure function of
//!   the seed, the link and `k`); a lost packet leaves the last received value in place
//!   (hold-last-value). The first sample of a topology is always delivered, so there is a
//!   value to hold;
//! - switching: a schedule of topologies, each active from its start sample on.
//!
//! Neighbour lists are CSR (compressed sparse rows) of in-edges sorted by source, so the sum
//! runs in a fixed order and costs O(in-degree).

use crate::noise::{Stream, uniform};

/// Row-normalised in-neighbour lists of the followers, with a delay per link.
#[derive(Debug, Clone)]
pub struct Topology {
    followers: usize,
    /// In-edges of follower `i` (0-based) are `offsets[i]..offsets[i + 1]`.
    offsets: Vec<usize>,
    /// Source node of each edge: 0 is the leader, `j ≥ 1` follower j.
    sources: Vec<u32>,
    /// `a_ij`, each row summing to 1.
    weights: Vec<f64>,
    /// Delay of each edge, in samples.
    delays: Vec<u32>,
    /// Whether a delay was ever set on a link (false: every entry of `delays` is 0, and the
    /// runner reads every row from the current slot without looking at `delays`).
    delayed: bool,
}

/// Equal when the links, weights and delays are: `delayed` is a cache of the delays.
impl PartialEq for Topology {
    fn eq(&self, o: &Self) -> bool {
        self.followers == o.followers
            && self.offsets == o.offsets
            && self.sources == o.sources
            && self.weights == o.weights
            && self.delays == o.delays
    }
}

impl Topology {
    /// Build from edges `(from, to, weight)` over nodes `0..=followers` (node 0 the leader),
    /// through the graph crate's validation and row normalisation ([`Topology::from_graph`]).
    /// Errors: no followers, nodes out of range, an edge into 0, a self-loop, a duplicate, a
    /// weight that is not positive and finite. A follower without in-edges gets an empty row
    /// (it hears no one; Theorem 1's hypothesis then fails, which the caller checks).
    pub fn from_edges(
        followers: usize,
        edges: &[(usize, usize, f64)],
    ) -> Result<Self, synctrack_graph::GraphError> {
        let edges = edges
            .iter()
            .map(|&(from, to, weight)| synctrack_graph::Edge { from, to, weight });
        Ok(Self::from_graph(&synctrack_graph::Graph::new(
            followers, edges,
        )?))
    }

    /// The row-normalised in-neighbour lists of a validated graph (its CSR, rows 1..=N).
    pub fn from_graph(graph: &synctrack_graph::Graph) -> Self {
        let nb = graph.neighbours();
        let followers = graph.followers();
        let ptr = nb.row_ptr();
        let base = ptr[1];
        let offsets: Vec<usize> = ptr[1..=followers + 1].iter().map(|p| p - base).collect();
        let sources = nb.cols()[base..].iter().map(|&j| j as u32).collect();
        let weights = nb.weights()[base..].to_vec();
        let delays = vec![0; offsets[followers]];
        Self {
            followers,
            offsets,
            sources,
            weights,
            delays,
            delayed: false,
        }
    }

    /// Every link delayed by `d` samples.
    pub fn with_uniform_delay(mut self, d: u32) -> Self {
        self.delays.iter_mut().for_each(|x| *x = d);
        self.delayed |= d != 0;
        self
    }

    /// Set the delay of the link `from → to` (if present); returns whether it exists (false
    /// for a `to` that is not a follower).
    pub fn set_link_delay(&mut self, from: usize, to: usize, d: u32) -> bool {
        if to == 0 || to > self.followers {
            return false;
        }
        let range = self.offsets[to - 1]..self.offsets[to];
        for e in range {
            if self.sources[e] as usize == from {
                self.delays[e] = d;
                self.delayed |= d != 0;
                return true;
            }
        }
        false
    }

    /// Number of followers.
    pub fn followers(&self) -> usize {
        self.followers
    }
    /// Number of links.
    pub fn links(&self) -> usize {
        self.sources.len()
    }
    /// Largest link delay (samples).
    pub fn max_delay(&self) -> u32 {
        self.delays.iter().copied().max().unwrap_or(0)
    }
    /// CSR offsets (`followers + 1` entries).
    pub fn offsets(&self) -> &[usize] {
        &self.offsets
    }
    /// In-neighbours of follower `i` (0-based) as `(source node, a_ij, delay)`.
    pub fn in_links(&self, i: usize) -> impl Iterator<Item = (usize, f64, u32)> + '_ {
        let r = self.offsets[i]..self.offsets[i + 1];
        r.map(move |e| (self.sources[e] as usize, self.weights[e], self.delays[e]))
    }
}

/// One interval of a switching schedule.
#[derive(Debug, Clone, PartialEq)]
pub struct Phase {
    /// First sample at which this topology is active.
    pub start: u64,
    /// The topology.
    pub topology: Topology,
}

/// Seeded packet loss with hold-last-value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PacketLoss {
    /// Probability that a packet is lost, in `[0, 1)`.
    pub probability: f64,
    /// Seed of the loss draws.
    pub seed: u64,
}

/// A validated communication model: at least one phase, the first starting at sample 0,
/// starts strictly increasing, every phase over the same followers.
#[derive(Debug, Clone, PartialEq)]
pub struct CommModel {
    phases: Vec<Phase>,
    loss: Option<PacketLoss>,
}

impl CommModel {
    /// The paper's model: one topology, no delay, no loss.
    pub fn ideal(topology: Topology) -> Self {
        Self {
            phases: vec![Phase { start: 0, topology }],
            loss: None,
        }
    }

    /// A switching schedule. Errors name the offending phase.
    pub fn switching(phases: Vec<Phase>, loss: Option<PacketLoss>) -> Result<Self, String> {
        let first = phases
            .first()
            .ok_or("a schedule needs at least one topology")?;
        if first.start != 0 {
            return Err("the first topology must start at sample 0".into());
        }
        for (p, w) in phases.windows(2).enumerate() {
            if w[1].start <= w[0].start {
                return Err(format!("phase {} does not start after phase {p}", p + 1));
            }
            if w[1].topology.followers != w[0].topology.followers {
                return Err(format!(
                    "phase {} has a different number of followers",
                    p + 1
                ));
            }
        }
        if let Some(l) = loss
            && !(0.0..1.0).contains(&l.probability)
        {
            return Err(format!(
                "loss probability {} is not in [0, 1)",
                l.probability
            ));
        }
        Ok(Self { phases, loss })
    }

    /// With packet loss.
    pub fn with_loss(mut self, loss: PacketLoss) -> Self {
        self.loss = Some(loss);
        self
    }

    /// The phases in order.
    pub fn phases(&self) -> &[Phase] {
        &self.phases
    }
    /// Packet loss, if any.
    pub fn loss(&self) -> Option<PacketLoss> {
        self.loss
    }
    /// Number of followers.
    pub fn followers(&self) -> usize {
        self.phases[0].topology.followers
    }
    /// Largest delay over all phases (samples).
    pub fn max_delay(&self) -> u32 {
        self.phases
            .iter()
            .map(|p| p.topology.max_delay())
            .max()
            .unwrap_or(0)
    }
    /// Index of the phase active at sample `k`.
    pub fn phase_at(&self, k: u64) -> usize {
        self.phases.partition_point(|p| p.start <= k) - 1
    }
}

/// Read access to the broadcast history: a ring of `depth` slots, each holding one row of
/// `row_len = ρ + 1` values per node (leader first). The slot being written in the current
/// pass is excluded, so the split borrow is safe.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RingView<'a> {
    pub before: &'a [f64],
    pub after: &'a [f64],
    pub write_slot: usize,
    pub depth: usize,
    pub slot_len: usize,
    pub row_len: usize,
}

impl<'a> RingView<'a> {
    /// The whole stored slot of sample `k` (`slot_len` values: every node's row).
    #[inline]
    pub fn slot(&self, k: u64) -> &'a [f64] {
        let slot = (k % self.depth as u64) as usize;
        if slot < self.write_slot {
            &self.before[slot * self.slot_len..][..self.slot_len]
        } else {
            debug_assert!(slot > self.write_slot);
            &self.after[(slot - self.write_slot - 1) * self.slot_len..][..self.slot_len]
        }
    }
    /// The broadcast row of `node` at sample `k` (which must be a stored, readable sample).
    #[inline]
    pub fn row(&self, k: u64, node: usize) -> &'a [f64] {
        let slot = (k % self.depth as u64) as usize;
        let off = node * self.row_len;
        if slot < self.write_slot {
            &self.before[slot * self.slot_len + off..][..self.row_len]
        } else {
            debug_assert!(slot > self.write_slot);
            &self.after[(slot - self.write_slot - 1) * self.slot_len + off..][..self.row_len]
        }
    }
}

/// What a pass at sample `k` reads of the broadcasts: the communication model under phase
/// `phase`, the ring, and `now`, the ring's slot of sample `k` (`ring.slot(k)`, located once
/// per pass), from which every link without delay reads.
#[derive(Clone, Copy)]
pub(crate) struct Incoming<'a> {
    pub model: &'a CommModel,
    pub phase: usize,
    /// `model`'s topology under `phase`, located once per pass.
    pub topo: &'a Topology,
    pub k: u64,
    pub ring: RingView<'a>,
    pub now: &'a [f64],
}

impl<'a> Incoming<'a> {
    /// The row that link `e` delivers: from `now` when the link has no delay, the common
    /// case, without locating the slot again.
    #[inline(always)]
    fn source_row(&self, topo: &Topology, e: usize) -> &'a [f64] {
        self.row_from(topo.sources[e] as usize, topo.delays[e])
    }

    /// The row that node `src` broadcast `d` samples ago (`now`'s row for `d = 0`).
    #[inline(always)]
    fn row_from(&self, src: usize, d: u32) -> &'a [f64] {
        let rl = self.ring.row_len;
        match d {
            0 => &self.now[src * rl..][..rl],
            d => self.ring.row(self.k.saturating_sub(u64::from(d)), src),
        }
    }

    /// Ask the cache for the broadcast rows that [`Incoming::gather`] will read for
    /// follower `i` (a hint; no value changes). The runner calls it two agents ahead: on a
    /// large team the rows of a random graph's neighbours are scattered over the ring and
    /// would otherwise miss the cache one after the other.
    ///
    /// A row of a link without delay, of up to eight values (the usual case), is asked for by
    /// its first and last value's addresses, found by arithmetic from `now`
    /// ([`synctrack_nn::prefetch_addr`]: a hint, so no bounds check is needed); such a row
    /// spans at most two cache lines. A topology none of whose links was ever delayed skips
    /// the delays altogether, as `gather` does. Delayed links and longer rows go through
    /// [`Incoming::prefetch_row`].
    /// It stays out of line: inlined, it saved 10 more at N = 10⁴, but its code in the
    /// runner's step cost the paper's six agents, which never prefetch, 7 per agent-step.
    /// Asking for several agents' rows in one call saves its set-up, but the burst of
    /// prefetches then stalls the step (docs/performance.md).
    #[inline(never)]
    pub fn prefetch_rows(&self, i: usize) {
        let topo = self.topo;
        let range = topo.offsets[i]..topo.offsets[i + 1];
        let rl = self.ring.row_len;
        if rl <= 8 && !topo.delayed {
            // A leaf: the other case is a call of its own, so this one saves and restores no
            // registers.
            for &src in &topo.sources[range] {
                self.prefetch_short_row(src as usize);
            }
        } else {
            self.prefetch_rows_delayed(topo, range);
        }
    }

    /// [`Incoming::prefetch_rows`] for a topology with delayed links or rows of more than
    /// eight values.
    #[inline(never)]
    fn prefetch_rows_delayed(&self, topo: &Topology, range: std::ops::Range<usize>) {
        let short = self.ring.row_len <= 8;
        let (sources, delays) = (&topo.sources[range.clone()], &topo.delays[range]);
        for (&src, &d) in sources.iter().zip(delays) {
            if d == 0 && short {
                self.prefetch_short_row(src as usize);
            } else {
                self.prefetch_row(src as usize, d);
            }
        }
    }

    /// The row of `src` in `now`, of at most eight values, asked for by its first and last
    /// value's addresses: it spans at most two cache lines.
    #[inline(always)]
    fn prefetch_short_row(&self, src: usize) {
        let rl = self.ring.row_len;
        let first = self.now.as_ptr().wrapping_add(src * rl);
        synctrack_nn::prefetch_addr(first);
        synctrack_nn::prefetch_addr(first.wrapping_add(rl.saturating_sub(1)));
    }

    /// [`Incoming::prefetch_rows`] for one row of a delayed link or of more than eight
    /// values: located as [`Incoming::gather`] locates it, every cache line asked for.
    #[inline(never)]
    fn prefetch_row(&self, src: usize, d: u32) {
        synctrack_nn::prefetch(self.row_from(src, d));
    }

    /// `out = Σ_j a_ij ỹ_j` for follower `i`. `held` is the hold-last-value buffer for the
    /// phase of the block of followers from `first` (links × row_len, from `first`'s first
    /// link), used only with packet loss: only then is follower `i`'s part of it located
    /// (40 instructions per agent-step fewer for the paper scenario, with the registers this
    /// freed in the step, docs/performance.md).
    #[inline(always)]
    pub fn gather(&self, i: usize, first: usize, held: &mut [f64], out: &mut [f64]) {
        let topo = self.topo;
        let range = topo.offsets[i]..topo.offsets[i + 1];
        let rl = self.ring.row_len;
        if self.model.loss.is_none() && out.len() == rl {
            // Rows of up to 8 values (ρ ≤ 7) run a copy compiled for their length: the same
            // sums in the same order, without the loop set-up of an unknown length.
            macro_rules! fixed {
                ($($n:literal)*) => {
                    match rl {
                        $($n => {
                            let out: &mut [f64; $n] = out.try_into().expect("length checked");
                            return self.gather_fixed::<$n>(topo, range, out);
                        })*
                        _ => {}
                    }
                };
            }
            fixed!(1 2 3 4 5 6 7 8);
        }
        self.gather_general(i, first, held, out);
    }

    /// [`Incoming::gather`] for packet loss and for rows of more than 8 values.
    #[inline(never)]
    fn gather_general(&self, i: usize, first: usize, held: &mut [f64], out: &mut [f64]) {
        let (k, phase) = (self.k, self.phase);
        let p = &self.model.phases[phase];
        let topo = &p.topology;
        let range = topo.offsets[i]..topo.offsets[i + 1];
        let rl = self.ring.row_len;
        out.iter_mut().for_each(|v| *v = 0.0);
        match self.model.loss {
            None => {
                for e in range {
                    let src = self.source_row(topo, e);
                    let a = topo.weights[e];
                    for (o, y) in out.iter_mut().zip(src) {
                        *o += a * y;
                    }
                }
            }
            Some(loss) => {
                let base = topo.offsets[first];
                for e in range {
                    let hold = &mut held[(e - base) * rl..][..rl];
                    let link_key = ((phase as u64) << 40) | e as u64;
                    let delivered = k == p.start
                        || uniform(loss.seed, Stream::PacketLoss, link_key, k, 0)
                            >= loss.probability;
                    if delivered {
                        let src = self.ring.row(
                            k.saturating_sub(u64::from(topo.delays[e])),
                            topo.sources[e] as usize,
                        );
                        hold.copy_from_slice(src);
                    }
                    let a = topo.weights[e];
                    for (o, y) in out.iter_mut().zip(hold.iter()) {
                        *o += a * y;
                    }
                }
            }
        }
    }
}

impl Incoming<'_> {
    /// [`Incoming::gather`] without packet loss for rows of `N` values.
    #[inline(always)]
    fn gather_fixed<const N: usize>(
        &self,
        topo: &Topology,
        range: std::ops::Range<usize>,
        out: &mut [f64; N],
    ) {
        let mut acc = [0.0; N];
        if !topo.delayed {
            // Every row from the current slot: the same sums in the same order, without
            // looking at the delays (with the same shortcut in `prefetch_rows`: 1,530 → 1,476
            // instructions per agent-step at N = 100, mean in-degree 3, 1,660 → 1,594 at
            // N = 10⁴; docs/performance.md).
            let rows = self.now.as_chunks::<N>().0;
            for (&src, &a) in topo.sources[range.clone()].iter().zip(&topo.weights[range]) {
                let src = &rows[src as usize];
                for (o, y) in acc.iter_mut().zip(src) {
                    *o += a * y;
                }
            }
            *out = acc;
            return;
        }
        for e in range {
            let src: &[f64; N] = self.source_row(topo, e).try_into().expect("rows of N");
            let a = topo.weights[e];
            for (o, y) in acc.iter_mut().zip(src) {
                *o += a * y;
            }
        }
        *out = acc;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's graph: 0→1, 1→2, 0→3, 2→3, 3→4, 4→5, 5→6, 1→6.
    fn paper() -> Topology {
        let e = [
            (0, 1),
            (1, 2),
            (0, 3),
            (2, 3),
            (3, 4),
            (4, 5),
            (5, 6),
            (1, 6),
        ];
        Topology::from_edges(6, &e.map(|(a, b)| (a, b, 1.0))).unwrap()
    }

    /// Without loss, rows of every length (those compiled for, 1 to 8, and longer ones) sum
    /// to `Σ_j a_ij y_j` in source order, bit for bit.
    #[test]
    fn gather_sums_the_weighted_rows_for_every_row_length() {
        // Links that were never delayed take the path that ignores the delays; a link delayed
        // and set back to 0 sends the whole topology down the per-link path. Both sum the same.
        let mut reset = paper();
        assert!(reset.set_link_delay(0, 1, 2) && reset.set_link_delay(0, 1, 0));
        assert!(reset.delayed && !paper().delayed && reset == paper());
        for model in [CommModel::ideal(paper()), CommModel::ideal(reset)] {
            gather_sums_for_every_row_length(&model);
        }
    }

    fn gather_sums_for_every_row_length(model: &CommModel) {
        let topo = &model.phases()[0].topology;
        for rl in 1..=10 {
            let now: Vec<f64> = (0..7 * rl).map(|v| (v as f64 * 0.37).sin() / 3.0).collect();
            let view = RingView {
                before: &[],
                after: &[],
                write_slot: 0,
                depth: 1,
                slot_len: 7 * rl,
                row_len: rl,
            };
            let incoming = Incoming {
                model,
                phase: 0,
                topo,
                k: 0,
                ring: view,
                now: &now,
            };
            for i in 0..6 {
                let mut out = vec![f64::NAN; rl];
                incoming.gather(i, 0, &mut [], &mut out);
                let mut want = vec![0.0; rl];
                for (src, a, _) in topo.in_links(i) {
                    for m in 0..rl {
                        want[m] += a * now[src * rl + m];
                    }
                }
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&out), bits(&want), "row length {rl}, follower {i}");
            }
        }
    }

    #[test]
    fn rows_are_normalised_and_sorted_by_source() {
        let t = paper();
        let row3: Vec<_> = t.in_links(2).collect();
        assert_eq!(row3, vec![(0, 0.5, 0), (2, 0.5, 0)]);
        let row6: Vec<_> = t.in_links(5).collect();
        assert_eq!(row6, vec![(1, 0.5, 0), (5, 0.5, 0)]);
        for i in 0..6 {
            let s: f64 = t.in_links(i).map(|(_, a, _)| a).sum();
            assert_eq!(s, 1.0);
        }
    }

    #[test]
    fn the_graph_crate_csr_gives_the_same_lists() {
        let g = synctrack_graph::Graph::from_json_str(
            r#"{"followers": 6, "edges": [
            {"from": 0, "to": 1}, {"from": 1, "to": 2}, {"from": 0, "to": 3}, {"from": 2, "to": 3},
            {"from": 3, "to": 4}, {"from": 4, "to": 5}, {"from": 5, "to": 6}, {"from": 1, "to": 6}]}"#,
        )
        .unwrap();
        assert_eq!(Topology::from_graph(&g), paper());
    }

    #[test]
    fn weights_divide_by_the_row_sum() {
        let t = Topology::from_edges(2, &[(0, 1, 1.0), (0, 2, 1.0), (1, 2, 3.0)]).unwrap();
        let row: Vec<_> = t.in_links(1).collect();
        assert_eq!(row, vec![(0, 0.25, 0), (1, 0.75, 0)]);
    }

    #[test]
    fn bad_edges_and_delays_on_missing_links_are_errors_not_panics() {
        // Out of range, into the leader, self-loop, non-positive weight.
        for edges in [
            vec![(0, 3, 1.0)],
            vec![(1, 0, 1.0)],
            vec![(1, 1, 1.0)],
            vec![(0, 1, 0.0)],
        ] {
            assert!(Topology::from_edges(2, &edges).is_err(), "{edges:?}");
        }
        // A follower without in-edges gets an empty row, not a division by zero.
        let t = Topology::from_edges(2, &[(0, 1, 2.0)]).unwrap();
        assert_eq!(t.in_links(1).count(), 0);
        assert_eq!(t.in_links(0).collect::<Vec<_>>(), vec![(0, 1.0, 0)]);
        let mut t = t;
        assert!(!t.set_link_delay(0, 0, 3) && !t.set_link_delay(0, 9, 3));
        assert!(!t.set_link_delay(1, 2, 3) && t.set_link_delay(0, 1, 3));
        assert_eq!(t.max_delay(), 3);
    }

    #[test]
    fn phase_lookup_picks_the_last_phase_started() {
        let phases = vec![
            Phase {
                start: 0,
                topology: paper(),
            },
            Phase {
                start: 100,
                topology: paper(),
            },
            Phase {
                start: 250,
                topology: paper(),
            },
        ];
        let m = CommModel::switching(phases, None).unwrap();
        assert_eq!(
            [0, 99, 100, 249, 250, 10_000].map(|k| m.phase_at(k)),
            [0, 0, 1, 1, 2, 2]
        );
    }

    #[test]
    fn schedules_that_do_not_start_at_zero_or_go_backwards_are_rejected() {
        let late = vec![Phase {
            start: 5,
            topology: paper(),
        }];
        assert!(CommModel::switching(late, None).is_err());
        let back = vec![
            Phase {
                start: 0,
                topology: paper(),
            },
            Phase {
                start: 0,
                topology: paper(),
            },
        ];
        assert!(
            CommModel::switching(back, None)
                .unwrap_err()
                .contains("phase 1")
        );
    }
}
