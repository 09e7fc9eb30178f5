//! Classical fourth-order Runge–Kutta with a fixed number of equal substeps: the one RK4 of
//! the workspace. The runner integrates every plant with it (through `synctrack-sim`'s
//! `Integrator`), and tests and examples that step a plant by hand use it too.
//!
//! It is the hot path: the runner calls it once per agent per sample, so it is generic (and
//! monomorphised over the system) and allocation-free, with its work buffers in a
//! [`Scratch`] sized once. Substep times are computed from their index (`t0 + j·h`), never by
//! accumulation.
//!
//! ```
//! use synctrack_plant::rk4::{Held, Scratch, rk4_advance};
//! use synctrack_plant::ChainOfIntegrators;
//!
//! // y'' = 1 from rest: RK4 is exact for this polynomial flow, y(2) = 2.
//! let plant = ChainOfIntegrators::constant(2, 0.0, 1.0).unwrap();
//! let mut x = [0.0, 0.0];
//! rk4_advance(&Held::new(&plant, 1.0), 0.0, 2.0, 4, &mut x, &mut Scratch::new(2));
//! assert!((x[0] - 2.0).abs() < 1e-14 && (x[1] - 2.0).abs() < 1e-14);
//! ```

use crate::plant::{LANES, Lanes, Plant};

/// A first-order system `dx/dt = f(t, x)` of fixed dimension.
pub trait Rhs {
    /// Evaluate `dx = f(t, x)`; `x.len() == dx.len()`.
    fn eval(&self, t: f64, x: &[f64], dx: &mut [f64]);
}

/// A plant with its input held at `u` (no disturbance): `ẋ = f(x) + g(x) u`.
#[derive(Debug, Clone, Copy)]
pub struct Held<'a, P: ?Sized> {
    plant: &'a P,
    u: f64,
}

impl<'a, P: Plant + ?Sized> Held<'a, P> {
    /// `plant` with input `u` held.
    pub fn new(plant: &'a P, u: f64) -> Self {
        Self { plant, u }
    }
}

impl<P: Plant + ?Sized> Rhs for Held<'_, P> {
    #[inline(always)]
    fn eval(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        self.plant.rhs(x, self.u, dx);
    }
}

/// [`LANES`] first-order systems of the same dimension at once: entry `i` of system `lane` is
/// `x[i][lane]` ([`Plant::rhs_lanes`]).
pub trait RhsLanes {
    /// Evaluate `dx = f(t, x)` in every lane; `x.len() == dx.len()`.
    fn eval_lanes(&self, t: f64, x: &[Lanes], dx: &mut [Lanes]);
}

/// One classical RK4 step of size `h` from `t` for [`LANES`] systems of `N` entries, in place:
/// the operations of [`rk4_step`] in the same order, lane by lane, so each lane gets the bits
/// [`rk4_step`] gives it alone when `eval_lanes` gives the bits of `eval` (tested for the
/// X-Cell 50).
#[inline(always)]
pub fn rk4_step_lanes<S: RhsLanes + ?Sized, const N: usize>(
    sys: &S,
    t: f64,
    h: f64,
    x: &mut [Lanes; N],
) {
    let zero = [[0.0; LANES]; N];
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) = (zero, zero, zero, zero, zero);
    let half = 0.5 * h;
    let stage = |tmp: &mut [Lanes; N], k: &[Lanes; N], c: f64| {
        for j in 0..N {
            for l in 0..LANES {
                tmp[j][l] = x[j][l] + c * k[j][l];
            }
        }
    };
    sys.eval_lanes(t, x, &mut k1);
    stage(&mut tmp, &k1, half);
    sys.eval_lanes(t + half, &tmp, &mut k2);
    stage(&mut tmp, &k2, half);
    sys.eval_lanes(t + half, &tmp, &mut k3);
    stage(&mut tmp, &k3, h);
    sys.eval_lanes(t + h, &tmp, &mut k4);
    let sixth = h / 6.0;
    for j in 0..N {
        for l in 0..LANES {
            x[j][l] += sixth * (k1[j][l] + 2.0 * (k2[j][l] + k3[j][l]) + k4[j][l]);
        }
    }
}

/// `substeps` steps of [`rk4_step_lanes`] covering `[t0, t0 + dt]`, with the substep times of
/// [`rk4_advance`].
#[inline(always)]
pub fn rk4_advance_lanes<S: RhsLanes + ?Sized, const N: usize>(
    sys: &S,
    t0: f64,
    dt: f64,
    substeps: u32,
    x: &mut [Lanes; N],
) {
    let h = dt / f64::from(substeps);
    for j in 0..substeps {
        rk4_step_lanes(sys, t0 + f64::from(j) * h, h, x);
    }
}

/// Work buffers for one integration, sized once for a state dimension.
#[derive(Debug, Clone)]
pub struct Scratch {
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    tmp: Vec<f64>,
}

impl Scratch {
    /// Buffers for states of dimension `dim`.
    pub fn new(dim: usize) -> Self {
        Self {
            k1: vec![0.0; dim],
            k2: vec![0.0; dim],
            k3: vec![0.0; dim],
            k4: vec![0.0; dim],
            tmp: vec![0.0; dim],
        }
    }
}

/// One classical RK4 step of size `h` from `t`, in place.
///
/// States of up to 8 entries run a copy compiled for their length, with the stages on the
/// stack: the loops unroll and lose their bounds checks (the X-Cell 50's 5 states: about 150
/// instructions less per step, docs/performance.md). Same operations in the same order, so
/// the same bits as the general loop (tested).
#[inline(always)]
pub fn rk4_step<S: Rhs + ?Sized>(sys: &S, t: f64, h: f64, x: &mut [f64], w: &mut Scratch) {
    macro_rules! fixed {
        ($($n:literal)*) => {
            match x.len() {
                $($n => rk4_step_fixed::<S, $n>(sys, t, h, x.try_into().unwrap()),)*
                _ => rk4_step_general(sys, t, h, x, w),
            }
        };
    }
    fixed!(1 2 3 4 5 6 7 8)
}

/// [`rk4_step`] for states of `N` entries.
#[inline(always)]
fn rk4_step_fixed<S: Rhs + ?Sized, const N: usize>(sys: &S, t: f64, h: f64, x: &mut [f64; N]) {
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) =
        ([0.0; N], [0.0; N], [0.0; N], [0.0; N], [0.0; N]);
    let half = 0.5 * h;
    sys.eval(t, x, &mut k1);
    for j in 0..N {
        tmp[j] = x[j] + half * k1[j];
    }
    sys.eval(t + half, &tmp, &mut k2);
    for j in 0..N {
        tmp[j] = x[j] + half * k2[j];
    }
    sys.eval(t + half, &tmp, &mut k3);
    for j in 0..N {
        tmp[j] = x[j] + h * k3[j];
    }
    sys.eval(t + h, &tmp, &mut k4);
    let sixth = h / 6.0;
    for j in 0..N {
        x[j] += sixth * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
    }
}

/// [`rk4_step`] for any state length, with the stages in `w`.
#[inline]
pub fn rk4_step_general<S: Rhs + ?Sized>(sys: &S, t: f64, h: f64, x: &mut [f64], w: &mut Scratch) {
    let n = x.len();
    let (k1, k2, k3, k4, tmp) = (
        &mut w.k1[..n],
        &mut w.k2[..n],
        &mut w.k3[..n],
        &mut w.k4[..n],
        &mut w.tmp[..n],
    );
    let half = 0.5 * h;
    sys.eval(t, x, k1);
    for j in 0..n {
        tmp[j] = x[j] + half * k1[j];
    }
    sys.eval(t + half, tmp, k2);
    for j in 0..n {
        tmp[j] = x[j] + half * k2[j];
    }
    sys.eval(t + half, tmp, k3);
    for j in 0..n {
        tmp[j] = x[j] + h * k3[j];
    }
    sys.eval(t + h, tmp, k4);
    let sixth = h / 6.0;
    for j in 0..n {
        x[j] += sixth * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
    }
}

/// `substeps` RK4 steps covering `[t0, t0 + dt]`, in place.
#[inline(always)]
pub fn rk4_advance<S: Rhs + ?Sized>(
    sys: &S,
    t0: f64,
    dt: f64,
    substeps: u32,
    x: &mut [f64],
    w: &mut Scratch,
) {
    let h = dt / f64::from(substeps);
    for j in 0..substeps {
        rk4_step(sys, t0 + f64::from(j) * h, h, x, w);
    }
}
