//! The virtual leader: a generator of the desired trajectory `y_d` and its derivatives.
//!
//! The paper's leader is the 4th-order filter
//! `y_d^(ρ) = gain·h_ref(t) − Σ_{m<ρ} a_m y_d^(m)` (transfer function
//! `gain / (s^ρ + a_{ρ−1} s^{ρ−1} + … + a_0)`), driven by `h_ref(t) = offset + amplitude·sin(ω t + phase)`.
//! Its state is `x_d = (y_d, …, y_d^(ρ−1))`; the leader broadcasts `x_d` and the filter's
//! right-hand side `y_d^(ρ)` at the sample instant.

use std::sync::OnceLock;

use crate::integrate::{Integrator, Rhs, Scratch, rk4_step};

/// A desired-trajectory generator. The runner owns its state vector and integrates it over
/// each period with the same integrator as the plants (so a generator is an ODE
/// `z' = f(t, z)`; an analytic trajectory has `state_dim() == 0`).
///
/// ```
/// use synctrack_sim::reference::Reference;
/// /// y_d = sin t, given in closed form: no state.
/// struct Sine;
/// impl Reference for Sine {
///     fn order(&self) -> usize { 2 }
///     fn state_dim(&self) -> usize { 0 }
///     fn rhs(&self, _t: f64, _z: &[f64], _dz: &mut [f64]) {}
///     fn output(&self, t: f64, _z: &[f64], out: &mut [f64]) {
///         out[0] = t.sin();
///         out[1] = t.cos();
///         out[2] = -t.sin();
///     }
/// }
/// let mut row = [0.0; 3];
/// Sine.output(0.0, &[], &mut row);
/// assert_eq!(row, [0.0, 1.0, 0.0]);
/// ```
pub trait Reference: Send + Sync {
    /// The number ρ of derivatives the followers need (`output` writes ρ + 1 values).
    fn order(&self) -> usize;
    /// Dimension of the generator's own state.
    fn state_dim(&self) -> usize;
    /// Right-hand side of the generator's state equation.
    fn rhs(&self, t: f64, z: &[f64], dz: &mut [f64]);
    /// The broadcast row `(y_d, y_d', …, y_d^(ρ))` at time `t` and state `z`.
    fn output(&self, t: f64, z: &[f64], out: &mut [f64]);
    /// The generator's state `z` advanced from `t` over one sample period `dt` by
    /// `integrator` (`scratch` sized for [`Reference::state_dim`]). The default integrates
    /// [`Reference::rhs`], compiled for the implementing type (its `rhs` called directly,
    /// not through the trait object the runner holds). An override must give the same
    /// values; [`FilterReference`]'s does, for order 4 (RK4 written out).
    fn advance(
        &self,
        integrator: &Integrator,
        t: f64,
        dt: f64,
        z: &mut [f64],
        scratch: &mut Scratch,
    ) -> Result<(), String> {
        integrator.advance(&ReferenceRhs(self), t, dt, z, scratch)
    }
}

/// Adapter so a reference can be integrated like any other system.
pub(crate) struct ReferenceRhs<'a, R: ?Sized = dyn Reference>(pub &'a R);

impl<R: Reference + ?Sized> Rhs for ReferenceRhs<'_, R> {
    #[inline(always)]
    fn eval(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.0.rhs(t, x, dx);
    }
}

/// The filter's input `h_ref(t) = offset + amplitude·sin(frequency·t + phase)`.
#[derive(
    Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema,
)]
#[serde(deny_unknown_fields)]
pub struct Sinusoid {
    /// Constant part.
    pub offset: f64,
    /// Amplitude of the sine (a negative amplitude flips the sine; default 0).
    #[serde(default)]
    pub amplitude: f64,
    /// Angular frequency (rad/s, default 0).
    #[serde(default)]
    pub frequency: f64,
    /// Phase (rad, default 0).
    #[serde(default)]
    pub phase: f64,
}

impl Sinusoid {
    /// The constant `offset` (amplitude, frequency and phase 0).
    pub fn constant(offset: f64) -> Self {
        Self {
            offset,
            amplitude: 0.0,
            frequency: 0.0,
            phase: 0.0,
        }
    }

    /// Value at `t`. The sine is [`synctrack_plant::trig::sin_reduced`]: within 1.1·10⁻¹⁶
    /// of libm's for arguments `frequency·t + phase` below 2¹⁷ rad (the paper's reach 40 rad;
    /// libm's own beyond), at about half its cost, without the thread-local memo of libm's
    /// values this replaced (docs/performance.md).
    #[inline]
    pub fn at(&self, t: f64) -> f64 {
        self.offset
            + self.amplitude * synctrack_plant::trig::sin_reduced(self.frequency * t + self.phase)
    }
}

/// The all-pole filter `gain / (s^ρ + a_{ρ−1} s^{ρ−1} + … + a_0)` driven by a [`Sinusoid`],
/// in companion (controllable canonical) form with state `(y_d, …, y_d^(ρ−1))`.
#[derive(Debug, Clone)]
pub struct FilterReference {
    /// `a_0, …, a_{ρ−1}` (lowest order first).
    a: Vec<f64>,
    gain: f64,
    input: Sinusoid,
    /// RK4's step as the affine map it is, for the first sample period it was asked for
    /// ([`Rk4Map`]); only a cache of what `a`, `gain` and that period give.
    rk4: OnceLock<Rk4Map>,
}

/// Equal filters: the same coefficients, gain and input (the cached RK4 map aside).
impl PartialEq for FilterReference {
    fn eq(&self, other: &Self) -> bool {
        self.a == other.a && self.gain == other.gain && self.input == other.input
    }
}

/// One RK4 step of the companion form over `dt`, which is linear in the state and in the
/// three input values RK4 reads (at `t`, `t + dt/2` and `t + dt`): the increment is
/// `Δx = D x + w₀ h(t) + w₁ h(t + dt/2) + w₂ h(t + dt)`. `D` and the `w` are the workspace's
/// RK4 step ([`rk4_step`]) run on the unit vectors and unit inputs, so the map is RK4 exactly
/// in exact arithmetic; in floating point the two round differently, by about 10⁻¹⁵ of the
/// state per step (tested). A step is then ρ² + 3ρ multiply-adds instead of four right-hand
/// sides and their combinations. Filters of order up to [`MAP_MAX_ORDER`] take it.
#[derive(Debug, Clone)]
struct Rk4Map {
    /// The sample period it is for.
    dt: f64,
    /// `D`, row-major, ρ × ρ.
    d: Vec<f64>,
    /// `w₀`, `w₁`, `w₂`, one after the other (3ρ).
    w: Vec<f64>,
}

/// The highest filter order [`Rk4Map`] is formed for: its step keeps the old state on the
/// stack, in an array of the order's length.
const MAP_MAX_ORDER: usize = 8;

/// The companion form of `a` and `gain` at `base + y`, with the input's values given at
/// RK4's stage times from 0 over `h` (`hs`: at the start, the middle, the end): what
/// [`Rk4Map`] probes. RK4 from `y = 0` then gives the increment from `base` itself, without
/// the cancellation of stepping from `base` and subtracting it; its stages form `base + c·k`
/// as a step from `base` does, so the increment has the same bits.
struct Probe<'a> {
    a: &'a [f64],
    gain: f64,
    hs: [f64; 3],
    h: f64,
    base: &'a [f64],
}

impl Rhs for Probe<'_> {
    fn eval(&self, t: f64, y: &[f64], dz: &mut [f64]) {
        // RK4's stage times from 0 are exactly 0, h/2 and h
        let hr = if t < 0.25 * self.h {
            self.hs[0]
        } else if t < 0.75 * self.h {
            self.hs[1]
        } else {
            self.hs[2]
        };
        let r = self.a.len();
        let mut z = [0.0; MAP_MAX_ORDER];
        for ((zi, &yi), &bi) in z.iter_mut().zip(y).zip(self.base) {
            *zi = bi + yi;
        }
        dz[..r - 1].copy_from_slice(&z[1..r]);
        dz[r - 1] = companion_top(self.gain, hr, self.a.iter().zip(&z[..r]));
    }
}

impl Rk4Map {
    fn new(a: &[f64], gain: f64, dt: f64) -> Self {
        let r = a.len();
        let mut scratch = Scratch::new(r);
        // The workspace's RK4 step from `base` with the inputs `hs`, as an increment.
        let mut increment = |base: &[f64], hs: [f64; 3], out: &mut [f64]| {
            out.fill(0.0);
            let probe = Probe {
                a,
                gain,
                hs,
                h: dt,
                base,
            };
            rk4_step(&probe, 0.0, dt, out, &mut scratch);
        };
        let (mut d, mut w) = (vec![0.0; r * r], vec![0.0; 3 * r]);
        let (mut unit, mut inc) = (vec![0.0; r], vec![0.0; r]);
        for j in 0..r {
            unit.fill(0.0);
            unit[j] = 1.0;
            increment(&unit, [0.0; 3], &mut inc);
            for (i, &v) in inc.iter().enumerate() {
                d[i * r + j] = v;
            }
        }
        unit.fill(0.0);
        for (m, wm) in w.chunks_exact_mut(r).enumerate() {
            let mut hs = [0.0; 3];
            hs[m] = 1.0;
            increment(&unit, hs, wm);
        }
        Self { dt, d, w }
    }

    /// `x ← x + Δx` for the input values `hs` (at `t`, `t + dt/2`, `t + dt`); `x` has at
    /// most [`MAP_MAX_ORDER`] entries.
    #[inline(always)]
    fn step(&self, hs: [f64; 3], x: &mut [f64]) {
        macro_rules! fixed {
            ($($n:literal)*) => {
                match x.len() {
                    $($n => self.step_n::<$n>(hs, x.try_into().unwrap()),)*
                    _ => unreachable!("the map is formed for orders up to MAP_MAX_ORDER"),
                }
            };
        }
        fixed!(1 2 3 4 5 6 7 8)
    }

    /// [`Rk4Map::step`] for order `N`: `Δx_i = (w₀ᵢ h₀ + w₁ᵢ h₁ + w₂ᵢ h₂) + Σ_j D_ij x_j`, over
    /// arrays of the order's length.
    #[inline(always)]
    fn step_n<const N: usize>(&self, hs: [f64; 3], x: &mut [f64; N]) {
        let (d, w): (&[[f64; N]; N], &[[f64; N]; 3]) = (
            self.d.as_chunks::<N>().0.try_into().unwrap(),
            self.w.as_chunks::<N>().0.try_into().unwrap(),
        );
        let old = *x;
        for i in 0..N {
            let mut acc = w[0][i] * hs[0] + w[1][i] * hs[1] + w[2][i] * hs[2];
            for j in 0..N {
                acc += d[i][j] * old[j];
            }
            x[i] += acc;
        }
    }
}

impl FilterReference {
    /// A filter from its denominator written highest power first, monic:
    /// `[1, a_{ρ−1}, …, a_0]`. Errors (the reason, for the caller to attach to its field):
    /// fewer than two entries, a leading entry other than 1, a non-finite value, a
    /// polynomial that is not Hurwitz (an unstable leader), a non-finite gain or input.
    pub fn new(denominator: &[f64], gain: f64, input: Sinusoid) -> Result<Self, String> {
        if denominator.len() < 2
            || denominator[0] != 1.0
            || denominator.iter().any(|v| !v.is_finite())
        {
            return Err("must be monic, finite, highest power first, of length ρ + 1 ≥ 2".into());
        }
        let a: Vec<f64> = denominator[1..].iter().rev().copied().collect();
        if !synctrack_control::is_hurwitz(&a) {
            return Err("is not Hurwitz: the leader's filter is unstable".into());
        }
        let Sinusoid {
            offset,
            amplitude,
            frequency,
            phase,
        } = input;
        if [gain, offset, amplitude, frequency, phase]
            .iter()
            .any(|v| !v.is_finite())
        {
            return Err(
                "the gain and the input's offset, amplitude, frequency and phase must be finite"
                    .into(),
            );
        }
        Ok(Self {
            a,
            gain,
            input,
            rk4: OnceLock::new(),
        })
    }

    /// The driving input.
    pub fn input(&self) -> &Sinusoid {
        &self.input
    }

    /// Steady-state gain `gain / a_0` (1 for the paper's filter).
    pub fn dc_gain(&self) -> f64 {
        self.gain / self.a[0]
    }

    #[inline(always)]
    fn highest(&self, t: f64, z: &[f64]) -> f64 {
        companion_top(self.gain, self.input.at(t), self.a.iter().zip(z))
    }
}

/// The companion form's last derivative `gain·h − Σ_m a_m z_m` for the input value `h`,
/// summed from m = 0 up over the pairs `(a_m, z_m)`: the one sum of
/// [`FilterReference::highest`] and of its order-4 RK4. It takes the pairs as an iterator
/// so that the RK4's, over arrays, keeps its length known (over slices, 2.5 instructions per
/// agent-step of the paper scenario more).
#[inline(always)]
fn companion_top<'a>(gain: f64, h: f64, terms: impl Iterator<Item = (&'a f64, &'a f64)>) -> f64 {
    let mut acc = gain * h;
    for (am, zm) in terms {
        acc -= am * zm;
    }
    acc
}

impl Reference for FilterReference {
    fn order(&self) -> usize {
        self.a.len()
    }
    fn state_dim(&self) -> usize {
        self.a.len()
    }
    // The paper's fourth-order filter takes fixed-size arrays ([`FilterReference::highest4`]:
    // no `memcpy` call, no loop set-up, the same operations in the same order; about 20
    // instructions per agent-step of the paper scenario, docs/performance.md), any other
    // order slices.
    fn rhs(&self, t: f64, z: &[f64], dz: &mut [f64]) {
        if let (Ok(z4), Ok(dz4)) = (
            <&[f64; 4]>::try_from(z),
            <&mut [f64; 4]>::try_from(&mut *dz),
        ) && let Some(top) = self.highest4(t, z4)
        {
            *dz4 = [z4[1], z4[2], z4[3], top];
            return;
        }
        let r = self.a.len();
        dz[..r - 1].copy_from_slice(&z[1..r]);
        dz[r - 1] = self.highest(t, z);
    }
    /// RK4 with one step per sample period takes the step as the affine map it is
    /// (`Rk4Map`, formed at the first call): the three input values, then ρ² + 3ρ
    /// multiply-adds. It is RK4 in exact arithmetic and within about 10⁻¹⁵ of the state per
    /// step of the stages' own rounding (tested). Other integrators, several substeps, orders
    /// above 8, or a period other than the first one asked for take the default.
    fn advance(
        &self,
        integrator: &Integrator,
        t: f64,
        dt: f64,
        z: &mut [f64],
        scratch: &mut Scratch,
    ) -> Result<(), String> {
        if let Integrator::Rk4 { substeps: 1 } = *integrator
            && z.len() == self.a.len()
            && z.len() <= MAP_MAX_ORDER
        {
            let map = self.rk4.get_or_init(|| Rk4Map::new(&self.a, self.gain, dt));
            if map.dt.to_bits() == dt.to_bits() {
                let hs = [
                    self.input.at(t),
                    self.input.at(t + 0.5 * dt),
                    self.input.at(t + dt),
                ];
                map.step(hs, z);
                return Ok(());
            }
        }
        integrator.advance(&ReferenceRhs(self), t, dt, z, scratch)
    }
    fn output(&self, t: f64, z: &[f64], out: &mut [f64]) {
        if let (Ok(z4), Ok(out5)) = (
            <&[f64; 4]>::try_from(z),
            <&mut [f64; 5]>::try_from(&mut *out),
        ) && let Some(top) = self.highest4(t, z4)
        {
            *out5 = [z4[0], z4[1], z4[2], z4[3], top];
            return;
        }
        let r = self.a.len();
        out[..r].copy_from_slice(&z[..r]);
        out[r] = self.highest(t, z);
    }
}

impl FilterReference {
    /// [`FilterReference::highest`] for a filter of order 4 (`None` for another order),
    /// inlined with the length known.
    #[inline(always)]
    fn highest4(&self, t: f64, z: &[f64; 4]) -> Option<f64> {
        (self.a.len() == 4).then(|| self.highest(t, z))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::Integrator;
    use crate::integrate::{Scratch, rk4_advance};

    const PAPER_DEN: [f64; 5] = [1.0, 12.6, 64.19, 154.35, 150.056];

    fn paper(amplitude: f64) -> FilterReference {
        let input = Sinusoid {
            offset: 5.5,
            amplitude,
            frequency: 1.0,
            phase: 0.0,
        };
        FilterReference::new(&PAPER_DEN, 150.056, input).unwrap()
    }

    fn simulate(f: &FilterReference, z: &mut [f64], t_end: f64, dt: f64) {
        let steps = (t_end / dt).round() as u64;
        let mut w = Scratch::new(z.len());
        for k in 0..steps {
            rk4_advance(&ReferenceRhs(f), k as f64 * dt, dt, 1, z, &mut w);
        }
    }

    /// `advance` against integrating `rhs` through the trait object, as the runner did before
    /// it called `advance`: with RK4 and one step per period (the affine map, [`Rk4Map`])
    /// within 10⁻¹⁴ of each entry's scale after 300 steps of orders 3, 4 and 5 (7·10⁻¹⁶ seen;
    /// the input at the wrong stage time fails it by 4·10⁻⁴); with three substeps and
    /// Dormand–Prince (the default) the same bits; for a second period, after the map was
    /// formed for the first, the default's bits too; and above order 8, where no map is
    /// formed, the default's bits with RK4 as well.
    #[test]
    fn advance_matches_integrating_rhs_through_the_trait_object() {
        let input = Sinusoid {
            offset: 5.5,
            amplitude: 0.7,
            frequency: 1.1,
            phase: 0.3,
        };
        let dens: [&[f64]; 3] = [
            &[1.0, 6.0, 11.0, 6.0],
            &PAPER_DEN,
            &[1.0, 15.0, 85.0, 225.0, 274.0, 120.0],
        ];
        let integrators = [
            Integrator::Rk4 { substeps: 1 },
            Integrator::Rk4 { substeps: 3 },
            Integrator::DormandPrince {
                rtol: 1e-9,
                atol: 1e-12,
            },
        ];
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        for den in dens {
            let r = den.len() - 1;
            for integrator in integrators {
                let f = FilterReference::new(den, 2.5, input).unwrap();
                let (mut a, mut b) = (vec![0.0; r], vec![0.0; r]);
                let (mut wa, mut wb) = (Scratch::new(r), Scratch::new(r));
                let mut scale = vec![0.0f64; r];
                let mut worst = 0.0f64;
                let dt = 0.01;
                for k in 0..300 {
                    let t = k as f64 * dt;
                    f.advance(&integrator, t, dt, &mut a, &mut wa).unwrap();
                    integrator
                        .advance(&ReferenceRhs(&f as &dyn Reference), t, dt, &mut b, &mut wb)
                        .unwrap();
                    if integrator == (Integrator::Rk4 { substeps: 1 }) {
                        for i in 0..r {
                            scale[i] = scale[i].max(b[i].abs());
                            worst = worst.max((a[i] - b[i]).abs() / scale[i].max(1e-300));
                        }
                    } else {
                        assert_eq!(bits(&a), bits(&b), "order {r}, {integrator:?}, k = {k}");
                    }
                }
                assert!(worst <= 1e-14, "order {r}: {worst:e} of the scale");
                assert!(a[0] > 0.05, "the state has moved from 0: {a:?}");
                // Another period than the one the map was formed for: the default, bit for bit.
                let dt2 = 0.004;
                for k in 0..50 {
                    let t = 3.0 + k as f64 * dt2;
                    let mut c = a.clone();
                    f.advance(&integrator, t, dt2, &mut a, &mut wa).unwrap();
                    integrator
                        .advance(&ReferenceRhs(&f as &dyn Reference), t, dt2, &mut c, &mut wb)
                        .unwrap();
                    assert_eq!(bits(&a), bits(&c), "order {r}, {integrator:?}, dt = {dt2}");
                }
            }
        }
        // Above order 8 no map is formed: RK4 with one substep is the default, bit for bit
        // ((s + 1)⁹, Hurwitz).
        let den9 = [1.0, 9.0, 36.0, 84.0, 126.0, 126.0, 84.0, 36.0, 9.0, 1.0];
        let f = FilterReference::new(&den9, 1.0, input).unwrap();
        let rk4 = Integrator::Rk4 { substeps: 1 };
        let (mut a, mut b) = (vec![0.0; 9], vec![0.0; 9]);
        let (mut wa, mut wb) = (Scratch::new(9), Scratch::new(9));
        for k in 0..100 {
            let t = k as f64 * 0.01;
            f.advance(&rk4, t, 0.01, &mut a, &mut wa).unwrap();
            rk4.advance(
                &ReferenceRhs(&f as &dyn Reference),
                t,
                0.01,
                &mut b,
                &mut wb,
            )
            .unwrap();
            assert_eq!(bits(&a), bits(&b), "order 9, k = {k}");
        }
        assert!(a[8].abs() > 0.1, "the state has moved from 0: {a:?}");
    }

    /// `rhs` and `output` are the companion form written out, bit for bit, for the paper's
    /// order 4 (the fixed-size path) and for orders 2, 3 and 5 (the slices).
    #[test]
    fn rhs_and_output_are_the_companion_form_for_every_order() {
        let input = Sinusoid {
            offset: 5.5,
            amplitude: -0.5,
            frequency: 1.3,
            phase: 0.2,
        };
        let dens: [&[f64]; 4] = [
            &[1.0, 3.0, 2.0],
            &[1.0, 6.0, 11.0, 6.0],
            &PAPER_DEN,
            &[1.0, 15.0, 85.0, 225.0, 274.0, 120.0],
        ];
        for den in dens {
            let f = FilterReference::new(den, 2.5, input).unwrap();
            let r = den.len() - 1;
            for k in 0..50 {
                let t = 0.37 * k as f64;
                let z: Vec<f64> = (0..r)
                    .map(|m| ((k * 7 + m * 3) as f64).sin() * 4.0)
                    .collect();
                // y_d^(ρ) = gain·h(t) − Σ a_m z_m, a_m = den[r − m], summed from m = 0 up.
                let mut top = 2.5 * (5.5 - 0.5 * (1.3 * t + 0.2).sin());
                for m in 0..r {
                    top -= den[r - m] * z[m];
                }
                let mut dz = vec![0.0; r];
                f.rhs(t, &z, &mut dz);
                let mut want: Vec<f64> = z[1..].to_vec();
                want.push(top);
                assert_eq!(bits(&dz), bits(&want), "rhs, order {r}, t = {t}");
                let mut row = vec![0.0; r + 1];
                f.output(t, &z, &mut row);
                let mut want = z.clone();
                want.push(top);
                assert_eq!(bits(&row), bits(&want), "output, order {r}, t = {t}");
            }
        }
    }

    fn bits(v: &[f64]) -> Vec<u64> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    #[test]
    fn constant_input_is_tracked_with_unit_dc_gain() {
        // gain = a_0 = 150.056: the DC gain is 1, so y_d → h_ref for constant h_ref.
        let f = paper(0.0);
        assert!((f.dc_gain() - 1.0).abs() < 1e-15);
        let mut z = [0.0; 4];
        simulate(&f, &mut z, 20.0, 1e-3);
        assert!((z[0] - 5.5).abs() < 1e-6, "y_d = {}", z[0]);
        assert!(z[1].abs() < 1e-6 && z[2].abs() < 1e-5 && z[3].abs() < 1e-4);
    }

    #[test]
    fn starting_at_the_equilibrium_stays_there() {
        // x_d(0) = (5.5, 0, 0, 0) is the equilibrium for h_ref ≡ 5.5: the right-hand side is 0.
        let f = paper(0.0);
        let mut row = [1.0; 5];
        f.output(0.0, &[5.5, 0.0, 0.0, 0.0], &mut row);
        assert_eq!(row, [5.5, 0.0, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn sine_response_matches_the_frequency_response_in_steady_state() {
        // Steady state for h = 5.5 − 0.5 sin t: y = 5.5 − 0.5 |H(j)| sin(t + arg H(j)),
        // H(s) = 150.056 / (s⁴ + 12.6 s³ + 64.19 s² + 154.35 s + 150.056), evaluated by hand
        // as complex arithmetic at s = j (s² = −1, s³ = −j, s⁴ = 1).
        let f = paper(-0.5);
        let (re, im): (f64, f64) = (1.0 - 64.19 + 150.056, -12.6 + 154.35);
        let mag = 150.056 / (re * re + im * im).sqrt();
        let arg = -(im / re).atan();
        let mut z = [5.5, 0.0, 0.0, 0.0];
        let t_end = 30.0;
        simulate(&f, &mut z, t_end, 1e-3);
        let expect = 5.5 - 0.5 * mag * (t_end + arg).sin();
        assert!((z[0] - expect).abs() < 1e-6, "{} vs {}", z[0], expect);
    }

    #[test]
    fn poles_of_the_paper_filter_are_stable() {
        // The companion form's characteristic polynomial is the denominator; its roots have
        // negative real parts (Routh–Hurwitz for a quartic s⁴ + b s³ + c s² + d s + e:
        // all coefficients > 0, bc > d, bcd > d² + b²e).
        let [_, b, c, d, e] = PAPER_DEN;
        assert!(b > 0.0 && c > 0.0 && d > 0.0 && e > 0.0);
        assert!(b * c > d);
        assert!(b * c * d > d * d + b * b * e);
        // And the companion form implements exactly that polynomial: for z = e_m the highest
        // derivative is −a_m.
        let f = FilterReference::new(&PAPER_DEN, 0.0, Sinusoid::constant(0.0)).unwrap();
        for (m, expect) in [150.056, 154.35, 64.19, 12.6].into_iter().enumerate() {
            let mut z = [0.0; 4];
            z[m] = 1.0;
            let mut row = [0.0; 5];
            f.output(0.0, &z, &mut row);
            assert_eq!(row[4], -expect);
        }
    }

    #[test]
    fn bad_filters_are_errors_not_panics() {
        let c = Sinusoid::constant(1.0);
        for den in [&[][..], &[1.0][..], &[2.0, 1.0][..], &[1.0, f64::NAN][..]] {
            let e = FilterReference::new(den, 1.0, c).unwrap_err();
            assert!(e.contains("monic"), "{den:?}: {e}");
        }
        // s² − s + 1 has roots in the right half-plane.
        let e = FilterReference::new(&[1.0, -1.0, 1.0], 1.0, c).unwrap_err();
        assert!(e.contains("Hurwitz"), "{e}");
        let e = FilterReference::new(&[1.0, 1.0], f64::INFINITY, c).unwrap_err();
        assert!(e.contains("finite"), "{e}");
        assert!(FilterReference::new(&[1.0, 1.0], 1.0, c).is_ok());
    }
}
