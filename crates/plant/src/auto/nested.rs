//! Lie derivatives by nested first-order dual numbers.
//!
//! A chain of vector fields `d_1, …, d_m` (each the drift f or the input field g) is applied
//! by lifting the state one dual level per field: `x_1 = x + ε_1 d_1(x)`,
//! `x_k = x_{k-1} + ε_k d_k(x_{k-1})`, where `d_k` is evaluated at the lifted `x_{k-1}` and
//! so carries the derivatives with respect to the earlier ε. The coefficient of
//! `ε_{i_1} ⋯ ε_{i_r}` (with `i_1 < ⋯ < i_r`) in `h(x_m)` is exactly
//! `L_{d_{i_1}} ⋯ L_{d_{i_r}} h(x)`: setting the other ε to zero removes their lifts.
//! Everything is exact to rounding; the cost grows as 3^m per multiplication, so the depth
//! is capped at [`MAX_DEPTH`].

use num_dual::{Dual, DualNum};

use super::ControlAffineSystem;

/// Deepest nesting supported: relative degrees up to this value.
pub const MAX_DEPTH: usize = 8;

/// Which vector field a chain step follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Field {
    /// The drift f.
    Drift,
    /// The input field g.
    Input,
}

/// A nesting level: `f64` (depth 0) up to `Dual` nested [`MAX_DEPTH`] times.
pub(crate) trait Level: DualNum<Primitive = f64> + Copy {
    /// Number of nested dual levels.
    const DEPTH: usize;
    /// The next level up (the deepest level maps to itself and is never lifted).
    type Up: Level;
    /// `re + ε eps` one level up.
    fn lift(re: Self, eps: Self) -> Self::Up;
    /// Coefficient of the product of the ε whose bits are set in `mask` (bit k-1 is the
    /// ε added at depth k).
    fn coeff(&self, mask: u32) -> f64;
}

impl Level for f64 {
    const DEPTH: usize = 0;
    type Up = Dual<f64>;
    #[inline]
    fn lift(re: Self, eps: Self) -> Self::Up {
        Dual::new(re, eps)
    }
    #[inline]
    fn coeff(&self, _mask: u32) -> f64 {
        *self
    }
}

macro_rules! level {
    ($name:ident = Dual<$inner:ty>, $depth:expr, up $up:ty, $lift:expr) => {
        pub(crate) type $name = Dual<$inner>;
        impl Level for $name {
            const DEPTH: usize = $depth;
            type Up = $up;
            #[inline]
            fn lift(re: Self, eps: Self) -> Self::Up {
                let lift: fn(Self, Self) -> Self::Up = $lift;
                lift(re, eps)
            }
            #[inline]
            fn coeff(&self, mask: u32) -> f64 {
                let bit = 1u32 << ($depth - 1);
                if mask & bit != 0 {
                    self.eps.coeff(mask & !bit)
                } else {
                    self.re.coeff(mask)
                }
            }
        }
    };
}

level!(D1 = Dual<f64>, 1, up D2, Dual::new);
level!(D2 = Dual<D1>, 2, up D3, Dual::new);
level!(D3 = Dual<D2>, 3, up D4, Dual::new);
level!(D4 = Dual<D3>, 4, up D5, Dual::new);
level!(D5 = Dual<D4>, 5, up D6, Dual::new);
level!(D6 = Dual<D5>, 6, up D7, Dual::new);
level!(D7 = Dual<D6>, 7, up D8, Dual::new);
// The deepest level is never lifted: `descend` stops first.
level!(D8 = Dual<D7>, 8, up D8, |re, _eps| re);

/// Apply the chain `dirs` to `x` (at nesting level `T`) and write the coefficients selected
/// by `masks` of the output h into `out`. Allocation-free: buffers are `[T; CAP]` on the
/// stack. If the chain would exceed [`MAX_DEPTH`], `out` is filled with NaN (callers check
/// the depth first).
#[inline]
pub(crate) fn descend<S, T, const CAP: usize>(
    sys: &S,
    n: usize,
    x: &[T; CAP],
    dirs: &[Field],
    masks: &[u32],
    out: &mut [f64],
) where
    S: ControlAffineSystem + ?Sized,
    T: Level,
{
    match dirs.split_first() {
        None => {
            let y = sys.output(&x[..n]);
            for (o, &m) in out.iter_mut().zip(masks) {
                *o = y.coeff(m);
            }
        }
        Some((&field, rest)) => {
            if T::DEPTH >= MAX_DEPTH {
                out.fill(f64::NAN);
                return;
            }
            let mut d = [T::from(0.0); CAP];
            match field {
                Field::Drift => sys.drift(&x[..n], &mut d[..n]),
                Field::Input => sys.input_field(&x[..n], &mut d[..n]),
            }
            let mut up = [<T::Up as From<f64>>::from(0.0); CAP];
            for i in 0..n {
                up[i] = T::lift(x[i], d[i]);
            }
            descend::<S, T::Up, CAP>(sys, n, &up, rest, masks, out);
        }
    }
}

/// Mask selecting the last `j` of `m` chain steps: the coefficient is `L_{d_{m-j+1}} ⋯
/// L_{d_m} h`.
#[inline]
pub(crate) const fn last_bits(j: usize, m: usize) -> u32 {
    ((1u32 << j) - 1) << (m - j)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mask_selects_the_last_steps_of_the_chain() {
        assert_eq!(last_bits(0, 4), 0);
        assert_eq!(last_bits(1, 4), 0b1000);
        assert_eq!(last_bits(3, 4), 0b1110);
        assert_eq!(last_bits(4, 4), 0b1111);
    }

    #[test]
    fn nested_coefficients_are_mixed_partials() {
        // p(e1, e2) = (3 + e1 + e2)^2 = 9 + 6 e1 + 6 e2 + 2 e1 e2.
        let x: D2 = Dual::new(Dual::new(3.0, 1.0), Dual::new(1.0, 0.0));
        let p = x * x;
        assert_eq!(p.coeff(0b00), 9.0);
        assert_eq!(p.coeff(0b01), 6.0);
        assert_eq!(p.coeff(0b10), 6.0);
        assert_eq!(p.coeff(0b11), 2.0);
    }
}
