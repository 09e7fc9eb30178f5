//! The paper's adaptive NN law (13)–(14) for one agent, and its baselines.

use std::sync::Arc;

use synctrack_nn::Approximator;

use crate::{
    ControlError, ControlLaw, ControlOutput, Discretisation, LawVariant, Observation,
    ReferenceMode, ValidSyncLawParams,
};

/// One agent's adaptive synchronized-tracking law (Cui, Ge, Ren, (4)–(6), (13), (14)).
///
/// Per sample, with `x` the agent's output derivatives, `η` its internal state and
/// `r = (y_r, …, y_r^(ρ))` the reference ([`ControlLaw::reference_mode`]):
///
/// 1. errors `z̄ = x − (y_r, …, y_r^(ρ−1))`, `s = [Λᵀ 1] z̄`;
/// 2. NN input `Z = (x, η, z̄, y_r^(ρ))` (length `2ρ + dim η + 1`, raw: the approximator's own
///    normalisation scales it) and basis `ψ = ψ(Z)`;
/// 3. `u = sat(−sign(g) (θ̂ᵀψ + k s + φ̂ s / 2))`, `sat` clipping to `±u_max`;
/// 4. after `u` ([`ControlLaw::adapt`]): `θ̂ += T γ2 (ψ s − σ2 θ̂)`,
///    `φ̂ += T γ1 (s²/2 − σ1 φ̂)` (or their exact exponential form, [`Discretisation`]).
///
/// The approximator is shared (`Arc`) by all agents; θ̂, φ̂ and the scratch buffers ψ, Z are
/// the agent's own, allocated once in [`SyncLaw::new`]. `control` and `adapt` allocate nothing.
///
/// The [`LawVariant::NoNn`] baseline keeps no weights and never evaluates the basis;
/// [`LawVariant::FullInformation`] asks the runner for the leader's signals instead of the
/// neighbours'.
pub struct SyncLaw<A: Approximator + ?Sized> {
    nn: Arc<A>,
    /// The constants, the same for every agent of a team: one shared copy, so that a large
    /// team streams only each agent's own state (docs/performance.md, goal 3).
    gains: Arc<Gains>,
    /// θ̂ (`l`), then Z (`2ρ + dim η + 1`), then ψ (`l`), in one allocation: θ̂ and Z, what
    /// every sample reads and writes, are adjacent.
    buf: Box<[f64]>,
    /// `l`, the number of weights (0 for `no_nn`).
    l: usize,
    phi_hat: f64,
    s: f64,
    /// ‖θ̂‖ at the last `control` call (before adaptation), a diagnostic.
    theta_norm: f64,
    /// `(T, a2, b2, a1, b1)` of [`Self::step_coefficients`] for the last period seen: for the
    /// exponential discretisation `(T, e^{−γ2σ2T}, (1 − e^{−γ2σ2T})/σ2, e^{−γ1σ1T},
    /// (1 − e^{−γ1σ1T})/σ1)`, for Euler `(T, 1 − Tγ2σ2, Tγ2, 1 − Tγ1σ1, Tγ1)`.
    exp_cache: [f64; 5],
}

/// The law's constants (validated parameters and sizes).
#[derive(Debug)]
struct Gains {
    lambda: Box<[f64]>,
    k: f64,
    gamma1: f64,
    sigma1: f64,
    gamma2: f64,
    sigma2: f64,
    u_max: f64,
    direction: f64,
    discretisation: Discretisation,
    variant: LawVariant,
    rho: usize,
    internal_dim: usize,
    /// Which copy of [`SyncLaw::prepare_sized`] compiled for fixed sizes this law runs:
    /// the index of `(ρ, dim η)` in [`PREPARE_SIZES`], chosen once here instead of at
    /// every sample; `None` for other sizes (the general copy).
    prepare_copy: Option<u8>,
}

/// The `(ρ, dim η)` that [`SyncLaw::prepare`] runs a copy compiled for.
const PREPARE_SIZES: [(usize, usize); 8] = [
    (1, 0),
    (1, 1),
    (2, 0),
    (2, 1),
    (3, 0),
    (3, 1),
    (4, 0),
    (4, 1),
];

impl<A: Approximator + ?Sized> SyncLaw<A> {
    /// Build one agent's law from validated parameters, the shared approximator and the
    /// dimension of the agent's internal state η. Checks that the approximator takes
    /// `2ρ + internal_dim + 1` inputs. θ̂(0) = 0, φ̂(0) = 0 (the paper's initial conditions;
    /// change them with [`ControlLaw::set_adaptive_state`]). For [`LawVariant::NoNn`] the
    /// approximator is kept but never evaluated, its size is not checked and θ̂ is empty.
    ///
    /// Cost: a handful of small allocations (Λ, θ̂, ψ, Z); clone a built law to make more.
    pub fn new(
        params: &ValidSyncLawParams,
        nn: Arc<A>,
        internal_dim: usize,
    ) -> Result<Self, ControlError> {
        let p = params.get();
        let rho = params.relative_degree();
        let n = 2 * rho + internal_dim + 1;
        let uses_nn = p.variant != LawVariant::NoNn;
        if uses_nn && nn.input_dim() != n {
            return Err(ControlError::DimensionMismatch {
                what: "approximator input_dim (2ρ + dim η + 1)",
                expected: n,
                got: nn.input_dim(),
            });
        }
        let l = if uses_nn { nn.num_basis() } else { 0 };
        Ok(Self {
            nn,
            gains: Arc::new(Gains {
                lambda: p.lambda.clone().into_boxed_slice(),
                k: p.k,
                gamma1: p.gamma1,
                sigma1: p.sigma1,
                gamma2: p.gamma2,
                sigma2: p.sigma2,
                u_max: p.u_max,
                direction: p.control_direction,
                discretisation: p.discretisation,
                variant: p.variant,
                rho,
                internal_dim,
                prepare_copy: PREPARE_SIZES
                    .iter()
                    .position(|&sizes| sizes == (rho, internal_dim))
                    .map(|i| i as u8),
            }),
            buf: vec![0.0; 2 * l + n].into_boxed_slice(),
            l,
            phi_hat: 0.0,
            s: 0.0,
            theta_norm: 0.0,
            exp_cache: [f64::NAN; 5],
        })
    }

    /// Which law this is.
    pub fn variant(&self) -> LawVariant {
        self.gains.variant
    }
    /// The shared approximator.
    pub fn approximator(&self) -> &Arc<A> {
        &self.nn
    }
    /// The basis ψ(Z) of the last [`ControlLaw::control`] call (empty for `no_nn`). Not kept
    /// by [`ControlLaw::control_and_adapt`], the runner's call, which uses ψ inside its pass
    /// only ([`Approximator::basis_dot_update`]); wrap the law to see ψ at every sample.
    pub fn psi(&self) -> &[f64] {
        &self.buf[self.buf.len() - self.l..]
    }
    /// The NN input Z = (x, η, z̄, y_r^(ρ)) of the last call (z̄ is the middle block).
    pub fn nn_input(&self) -> &[f64] {
        &self.buf[self.l..self.buf.len() - self.l]
    }
    /// The filtered error s of the last call.
    pub fn last_s(&self) -> f64 {
        self.s
    }

    /// Steps 1–2 of a sample: Z into its buffer, and s. The usual small sizes (ρ ≤ 4,
    /// dim η ≤ 1) run a copy compiled for them ([`Self::prepare_sized`]): the same operations
    /// in the same order, without most of the loop set-up of unknown lengths (about 35
    /// instructions per agent-step of the paper scenario, docs/performance.md). The copy is
    /// chosen when the law is built (`Gains::prepare_copy`) instead of from ρ and dim η at
    /// every sample (6 instructions per agent-step of the paper scenario). The observation's
    /// lengths are still tested: with them known, the copy loses its bounds checks (without
    /// the test the paper scenario took 17 instructions per agent-step more).
    #[inline(always)]
    fn prepare(&mut self, obs: &Observation<'_>) -> f64 {
        macro_rules! fixed {
            ($($i:literal)*) => {
                match self.gains.prepare_copy {
                    $(Some($i)
                        if obs.x.len() == PREPARE_SIZES[$i].0
                            && obs.eta.len() == PREPARE_SIZES[$i].1
                            && obs.reference.len() > PREPARE_SIZES[$i].0 =>
                    {
                        let (rho, m) = PREPARE_SIZES[$i];
                        self.prepare_sized(obs, rho, m)
                    })*
                    _ => self.prepare_any(*obs),
                }
            };
        }
        fixed!(0 1 2 3 4 5 6 7)
    }

    /// [`Self::prepare`] for any sizes, out of line. The observation comes by value, copied
    /// on this path only: taken by reference, it had to be built in memory before the
    /// choice of copy, at every sample (3 instructions per agent-step of the paper scenario).
    #[inline(never)]
    fn prepare_any(&mut self, obs: Observation<'_>) -> f64 {
        let (rho, m) = (self.gains.rho, self.gains.internal_dim);
        self.prepare_sized(&obs, rho, m)
    }

    /// [`Self::prepare`]'s work for `ρ = rho`, `dim η = m`. Inlined with constant sizes (after
    /// the length checks of [`Self::prepare`]), its loops compile to straight-line code.
    #[inline(always)]
    fn prepare_sized(&mut self, obs: &Observation<'_>, rho: usize, m: usize) -> f64 {
        let gains = &*self.gains;
        debug_assert_eq!(obs.x.len(), rho, "x must have ρ entries");
        debug_assert_eq!(obs.eta.len(), m, "η has the wrong dimension");
        debug_assert_eq!(
            obs.reference.len(),
            rho + 1,
            "reference must have ρ + 1 entries"
        );
        // Z = (x, η, z̄, y_r^(ρ)); zip never indexes out of bounds.
        let (_, z, _) = split(&mut self.buf, self.l);
        let (zx, rest) = z.split_at_mut(rho);
        let (zeta, rest) = rest.split_at_mut(m);
        let (zbar, zref) = rest.split_at_mut(rho);
        for (d, &v) in zx.iter_mut().zip(obs.x) {
            *d = v;
        }
        for (d, &v) in zeta.iter_mut().zip(obs.eta) {
            *d = v;
        }
        for ((d, &x), &r) in zbar.iter_mut().zip(obs.x).zip(obs.reference) {
            *d = x - r;
        }
        zref[0] = obs.reference.get(rho).copied().unwrap_or(f64::NAN);
        // s = λ_1 z̄_1 + … + λ_(ρ−1) z̄_(ρ−1) + z̄_ρ
        gains
            .lambda
            .iter()
            .zip(zbar.iter())
            .map(|(l, z)| l * z)
            .sum::<f64>()
            + zbar[rho - 1]
    }

    /// Step 3 from s and the basis reductions: the saturated input.
    #[inline(always)]
    fn finish(&mut self, s: f64, nn_term: f64, theta_norm2: f64) -> ControlOutput {
        let v = nn_term + self.gains.k * s + 0.5 * self.phi_hat * s;
        let u_raw = -self.gains.direction * v;
        let u = u_raw.clamp(-self.gains.u_max, self.gains.u_max);
        self.s = s;
        self.theta_norm = theta_norm2.sqrt();
        ControlOutput {
            u,
            s,
            saturated: u_raw.abs() > self.gains.u_max,
        }
    }

    /// Leakage factors and input gains `(a2, b2, a1, b1)`: θ̂ ← a2 θ̂ + b2 ψ s,
    /// φ̂ ← a1 φ̂ + b1 s²/2.
    #[inline]
    fn step_coefficients(&mut self, dt: f64) -> (f64, f64, f64, f64) {
        // Formed once per sample period (the runner's is fixed), then read back.
        if self.exp_cache[0] != dt {
            let g = &*self.gains;
            self.exp_cache = match g.discretisation {
                Discretisation::Euler => [
                    dt,
                    1.0 - dt * g.gamma2 * g.sigma2,
                    dt * g.gamma2,
                    1.0 - dt * g.gamma1 * g.sigma1,
                    dt * g.gamma1,
                ],
                Discretisation::Exponential => {
                    // 1 − e^{−x} = −expm1(−x), accurate for small x.
                    let x2 = g.gamma2 * g.sigma2 * dt;
                    let x1 = g.gamma1 * g.sigma1 * dt;
                    [
                        dt,
                        (-x2).exp(),
                        -(-x2).exp_m1() / g.sigma2,
                        (-x1).exp(),
                        -(-x1).exp_m1() / g.sigma1,
                    ]
                }
            };
        }
        let c = self.exp_cache;
        (c[1], c[2], c[3], c[4])
    }
}

impl<A: Approximator + ?Sized> ControlLaw for SyncLaw<A> {
    fn relative_degree(&self) -> usize {
        self.gains.rho
    }

    /// θ̂ and Z, the part of the buffer the next sample reads first (ψ is written before it
    /// is read).
    #[inline]
    fn prefetch(&self) {
        synctrack_nn::prefetch(&self.buf[..self.buf.len() - self.l]);
    }

    fn control(&mut self, obs: &Observation<'_>) -> ControlOutput {
        let s = self.prepare(obs);
        let (nn_term, theta_norm2) = if self.l == 0 {
            (0.0, 0.0)
        } else {
            let (nn, (theta, z, psi)) = (&self.nn, split(&mut self.buf, self.l));
            nn.basis_dot(theta, z, psi)
        };
        self.finish(s, nn_term, theta_norm2)
    }

    fn adapt(&mut self, dt: f64) {
        let (a2, b2, a1, b1) = self.step_coefficients(dt);
        let s = self.s;
        let (theta, _, psi) = split(&mut self.buf, self.l);
        synctrack_nn::update_weights(theta, psi, a2, b2 * s);
        self.phi_hat = a1 * self.phi_hat + b1 * (0.5 * s * s);
    }

    /// `control`, `diagnostics` and `adapt` with θ̂ updated in the basis pass
    /// ([`Approximator::basis_dot_update`]): one pass over θ̂ instead of two, the same
    /// numbers bit for bit (tested), and ψ not kept ([`SyncLaw::psi`]). Always inlined into
    /// the runner's step, where LLVM otherwise kept it a call (its frame set-up and argument
    /// moves: about 10 instructions per agent-step, docs/performance.md).
    #[inline(always)]
    fn control_and_adapt(
        &mut self,
        obs: &Observation<'_>,
        dt: f64,
        diagnostics: &mut [f64],
    ) -> ControlOutput {
        let s = self.prepare(obs);
        let (a2, b2, a1, b1) = self.step_coefficients(dt);
        let (nn_term, theta_norm2) = if self.l == 0 {
            (0.0, 0.0)
        } else {
            let (nn, (theta, z, psi)) = (&self.nn, split(&mut self.buf, self.l));
            nn.basis_dot_update(theta, z, psi, a2, b2 * s)
        };
        let out = self.finish(s, nn_term, theta_norm2);
        self.diagnostics(diagnostics);
        self.phi_hat = a1 * self.phi_hat + b1 * (0.5 * s * s);
        out
    }

    fn reference_mode(&self) -> ReferenceMode {
        match self.gains.variant {
            LawVariant::FullInformation => ReferenceMode::Leader,
            LawVariant::Synchronised | LawVariant::NoNn => ReferenceMode::Neighbours,
        }
    }

    fn internal_dim(&self) -> Option<usize> {
        Some(self.gains.internal_dim)
    }

    fn input_limit(&self) -> Option<f64> {
        self.gains.u_max.is_finite().then_some(self.gains.u_max)
    }

    fn diagnostic_names(&self) -> Vec<String> {
        DIAGNOSTICS.iter().map(|n| n.to_string()).collect()
    }

    #[inline]
    fn diagnostics(&self, out: &mut [f64]) {
        if let [theta, phi, ..] = out {
            *theta = self.theta_norm;
            *phi = self.phi_hat;
        }
    }

    fn adaptive_state(&self) -> Vec<f64> {
        let mut v = self.theta().to_vec();
        v.push(self.phi_hat);
        v
    }

    fn set_adaptive_state(&mut self, state: &[f64]) -> Result<(), ControlError> {
        match state.split_last() {
            Some((&phi_hat, theta)) => self.set_weights(theta, phi_hat),
            None => Err(ControlError::DimensionMismatch {
                what: "adaptive state (θ̂ then φ̂)",
                expected: self.l + 1,
                got: 0,
            }),
        }
    }
}

/// The paper law's diagnostics: ‖θ̂_i‖ and φ̂_i, before the sample's adaptation.
pub const DIAGNOSTICS: [&str; 2] = ["theta_norm", "phi_hat"];

impl<A: Approximator + ?Sized> SyncLaw<A> {
    /// Current NN weights θ̂ (empty for `no_nn`).
    pub fn theta(&self) -> &[f64] {
        &self.buf[..self.l]
    }

    /// Current bound estimate φ̂.
    pub fn phi_hat(&self) -> f64 {
        self.phi_hat
    }

    /// Overwrite θ̂ and φ̂ (initial conditions, checkpoints, tests). `theta.len()` must equal
    /// `self.theta().len()`; every value finite.
    pub fn set_weights(&mut self, theta: &[f64], phi_hat: f64) -> Result<(), ControlError> {
        if theta.len() != self.l {
            return Err(ControlError::DimensionMismatch {
                what: "theta",
                expected: self.l,
                got: theta.len(),
            });
        }
        if let Some(k) = theta.iter().position(|v| !v.is_finite()) {
            return Err(ControlError::invalid(
                "theta",
                format!("entry {k} is not finite"),
            ));
        }
        if !phi_hat.is_finite() {
            return Err(ControlError::invalid(
                "phi_hat",
                format!("must be finite, got {phi_hat}"),
            ));
        }
        self.buf[..self.l].copy_from_slice(theta);
        self.phi_hat = phi_hat;
        Ok(())
    }
}

impl<A: Approximator + ?Sized> Clone for SyncLaw<A> {
    /// A copy with the same shared approximator and a copy of the adaptive state.
    fn clone(&self) -> Self {
        Self {
            nn: Arc::clone(&self.nn),
            gains: Arc::clone(&self.gains),
            buf: self.buf.clone(),
            ..*self
        }
    }
}

impl<A: Approximator + ?Sized> std::fmt::Debug for SyncLaw<A> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SyncLaw")
            .field("variant", &self.gains.variant)
            .field("rho", &self.gains.rho)
            .field("internal_dim", &self.gains.internal_dim)
            .field("lambda", &self.gains.lambda)
            .field("k", &self.gains.k)
            .field("gammas", &(self.gains.gamma1, self.gains.gamma2))
            .field("sigmas", &(self.gains.sigma1, self.gains.sigma2))
            .field("u_max", &self.gains.u_max)
            .field("control_direction", &self.gains.direction)
            .field("discretisation", &self.gains.discretisation)
            .field("theta_len", &self.l)
            .field("phi_hat", &self.phi_hat)
            .finish_non_exhaustive()
    }
}

/// θ̂, Z and ψ of a law's buffer (`l` weights), borrowed apart.
#[inline(always)]
fn split(buf: &mut [f64], l: usize) -> (&mut [f64], &mut [f64], &mut [f64]) {
    let (theta, rest) = buf.split_at_mut(l);
    let (z, psi) = rest.split_at_mut(rest.len() - l);
    (theta, z, psi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SyncLawParams;

    /// ψ = 0: only the input Z and s matter here.
    struct Zero(usize);
    impl Approximator for Zero {
        fn input_dim(&self) -> usize {
            self.0
        }
        fn num_basis(&self) -> usize {
            1
        }
        fn basis(&self, _z: &[f64], psi: &mut [f64]) {
            psi[0] = 0.0;
        }
    }

    /// The sizes compiled for (`prepare_sized` with constant sizes) and one that is not
    /// (ρ = 5, dim η = 2) give, bit for bit, what the call for any size (`prepare_any`) gives,
    /// on values whose sums round (so a mixed-up size or order would show).
    #[test]
    fn fixed_size_prepare_matches_the_general_one_bit_for_bit() {
        // Λ from (p + 1)^(ρ−1), Hurwitz for every ρ.
        let binomial = |r: usize| -> Vec<f64> {
            let mut c = vec![1.0];
            for _ in 1..r {
                let mut next = vec![1.0; c.len() + 1];
                for j in 1..c.len() {
                    next[j] = c[j - 1] + c[j];
                }
                c = next;
            }
            c[..c.len() - 1].iter().map(|v| v * 1.1).collect()
        };
        for (rho, m) in PREPARE_SIZES.into_iter().chain([(5, 2)]) {
            let p = SyncLawParams {
                lambda: binomial(rho),
                k: 1.0,
                gamma1: 1.0,
                sigma1: 0.1,
                gamma2: 1.0,
                sigma2: 0.1,
                u_max: f64::INFINITY,
                control_direction: 1.0,
                discretisation: Default::default(),
                variant: Default::default(),
            };
            let valid = p.validate().unwrap();
            let nn = Arc::new(Zero(2 * rho + m + 1));
            let mut a = SyncLaw::new(&valid, Arc::clone(&nn), m).unwrap();
            // the copy compiled for these sizes, chosen when the law is built; none for 5, 2
            let chosen = a.gains.prepare_copy.map(|i| PREPARE_SIZES[usize::from(i)]);
            assert_eq!(chosen, (rho < 5).then_some((rho, m)));
            let mut b = a.clone();
            let v = |i: usize| 0.1 + (i as f64) * std::f64::consts::PI / 7.0;
            let x: Vec<f64> = (0..rho).map(v).collect();
            let eta: Vec<f64> = (0..m).map(|i| v(i + 10)).collect();
            let reference: Vec<f64> = (0..=rho).map(|i| v(i + 20).sqrt()).collect();
            let obs = Observation {
                t: 0.0,
                x: &x,
                eta: &eta,
                reference: &reference,
            };
            let (sa, sb) = (a.prepare(&obs), b.prepare_any(obs));
            assert_eq!(sa.to_bits(), sb.to_bits(), "ρ = {rho}, m = {m}: s");
            let bits = |z: &[f64]| z.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!(
                bits(a.nn_input()),
                bits(b.nn_input()),
                "ρ = {rho}, m = {m}: Z"
            );
            assert!(sa.is_finite() && sa != 0.0);
        }
    }
}
