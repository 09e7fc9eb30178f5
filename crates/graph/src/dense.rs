//! The dense linear algebra behind the spectra: four operations on small square matrices.
//!
//! Matrices are nalgebra's `DMatrix<f64>` everywhere (the type of [`crate::Graph::laplacian_dense`]).
//! The solvers behind them are nalgebra's by default and faer's with the crate's `faer`
//! feature. nalgebra is already built for the plant and the simulator, so the default adds
//! no compile time; faer's solvers are faster for dense matrices of hundreds to thousands of
//! nodes but cost a cold build of the workspace's binaries about 160 s of CPU
//! (docs/performance.md, "A cold start"). The two backends agree to rounding (the graph
//! crate's tests run under both in CI).

use nalgebra::{Complex, DMatrix};

/// Iteration cap of nalgebra's QR-type solvers, per row of the matrix (LAPACK's cap for its
/// Hessenberg QR is 30 per row): a non-converging solve returns `None` instead of looping
/// (faer caps its own iterations).
#[cfg(not(feature = "faer"))]
const ITERATIONS_PER_ROW: usize = 30;

#[cfg(not(feature = "faer"))]
fn cap(a: &DMatrix<f64>) -> usize {
    ITERATIONS_PER_ROW * a.nrows().max(1)
}

/// Every eigenvalue of the general square `a`; `None` when the solver does not converge.
///
/// nalgebra's Schur iteration has no exceptional shifts, so it stalls on matrices whose
/// Hessenberg form keeps the shifts at zero: a directed cycle (a ring of 30 followers) is
/// one. When the first attempt does not converge, the eigenvalues are those of `Qᵀ a Q` for
/// a fixed pseudo-random orthogonal `Q` (the same on every run), which has the same spectrum
/// and a generic Hessenberg form (tested on rings of up to 300 nodes).
pub(crate) fn eigenvalues(a: DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    #[cfg(not(feature = "faer"))]
    {
        let iterations = cap(&a);
        let schur = match a.clone().try_schur(f64::EPSILON, iterations) {
            Some(s) => s,
            None => {
                let q = random_orthogonal(a.nrows());
                (q.transpose() * a * &q).try_schur(f64::EPSILON, iterations)?
            }
        };
        Some(schur.complex_eigenvalues().iter().copied().collect())
    }
    #[cfg(feature = "faer")]
    {
        to_faer(&a).eigenvalues().ok()
    }
}

/// `b ← a⁻¹ b` by LU with partial pivoting. Entries become non-finite when `a` is singular.
pub(crate) fn lu_solve_in_place(a: DMatrix<f64>, b: &mut DMatrix<f64>) {
    #[cfg(not(feature = "faer"))]
    {
        if !a.lu().solve_mut(b) {
            b.fill(f64::NAN);
        }
    }
    #[cfg(feature = "faer")]
    {
        use faer::linalg::solvers::Solve;
        let mut x = to_faer(b);
        to_faer(&a).partial_piv_lu().solve_in_place(x.as_mut());
        *b = DMatrix::from_fn(b.nrows(), b.ncols(), |r, c| x[(r, c)]);
    }
}

/// Smallest eigenvalue of the symmetric `a` (only its lower triangle is read by faer; pass
/// a symmetric matrix); `None` when the solver does not converge.
pub(crate) fn symmetric_min_eigenvalue(a: DMatrix<f64>) -> Option<f64> {
    #[cfg(not(feature = "faer"))]
    {
        let iterations = cap(&a);
        let eig = nalgebra::SymmetricEigen::try_new(a, f64::EPSILON, iterations)?;
        eig.eigenvalues.iter().copied().reduce(f64::min)
    }
    #[cfg(feature = "faer")]
    {
        let eig = to_faer(&a)
            .self_adjoint_eigenvalues(faer::Side::Lower)
            .ok()?;
        eig.first().copied()
    }
}

/// Smallest singular value of the square `a`; `None` when the solver does not converge.
pub(crate) fn min_singular_value(a: DMatrix<f64>) -> Option<f64> {
    #[cfg(not(feature = "faer"))]
    {
        let iterations = cap(&a);
        let svd = nalgebra::SVD::try_new(a, false, false, f64::EPSILON, iterations)?;
        svd.singular_values.iter().copied().reduce(f64::min)
    }
    #[cfg(feature = "faer")]
    {
        to_faer(&a).singular_values().ok()?.last().copied()
    }
}

/// The orthogonal factor of the QR decomposition of an `n × n` matrix of xorshift64 numbers
/// in [−1/2, 1/2) with a fixed seed.
#[cfg(not(feature = "faer"))]
fn random_orthogonal(n: usize) -> DMatrix<f64> {
    let mut x = 0x9E37_79B9_7F4A_7C15_u64;
    let g = DMatrix::<f64>::from_fn(n, n, |_, _| {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    });
    g.qr().q()
}

#[cfg(feature = "faer")]
fn to_faer(a: &DMatrix<f64>) -> faer::Mat<f64> {
    faer::Mat::from_fn(a.nrows(), a.ncols(), |r, c| a[(r, c)])
}

#[cfg(test)]
mod tests {
    use super::*;

    // [[2, 1], [1, 2]]: eigenvalues 1 and 3, singular values the same (symmetric positive
    // definite); the rotation [[0, -1], [1, 0]]: eigenvalues ±i.
    #[test]
    fn closed_forms_of_two_by_two_matrices() {
        let s = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 1.0, 2.0]);
        assert!((symmetric_min_eigenvalue(s.clone()).unwrap() - 1.0).abs() < 1e-15);
        assert!((min_singular_value(s.clone()).unwrap() - 1.0).abs() < 1e-15);
        let mut re: Vec<f64> = eigenvalues(s.clone())
            .unwrap()
            .iter()
            .map(|z| z.re)
            .collect();
        re.sort_by(f64::total_cmp);
        assert!((re[0] - 1.0).abs() < 1e-15 && (re[1] - 3.0).abs() < 1e-15);

        let r = DMatrix::from_row_slice(2, 2, &[0.0, -1.0, 1.0, 0.0]);
        let mut im: Vec<f64> = eigenvalues(r).unwrap().iter().map(|z| z.im).collect();
        im.sort_by(f64::total_cmp);
        assert!((im[0] + 1.0).abs() < 1e-15 && (im[1] - 1.0).abs() < 1e-15);

        // [[2, 1], [1, 2]] x = (3, 3) has x = (1, 1)
        let mut b = DMatrix::from_column_slice(2, 1, &[3.0, 3.0]);
        lu_solve_in_place(s, &mut b);
        assert!((b[0] - 1.0).abs() < 1e-15 && (b[1] - 1.0).abs() < 1e-15);
    }

    /// The directed cycle with weight 1/2 on one edge, `C^m = I/2`: its eigenvalues all have
    /// modulus `2^(−1/m)`. nalgebra's plain Schur iteration does not converge on it from
    /// m = 30 on (the retry is what is tested here; faer converges directly).
    #[test]
    fn directed_cycles_have_eigenvalues_on_their_circle() {
        for m in [2usize, 3, 7, 30, 100, 300] {
            let mut c = DMatrix::<f64>::zeros(m, m);
            c[(0, m - 1)] = 0.5;
            for i in 1..m {
                c[(i, i - 1)] = 1.0;
            }
            let eig = eigenvalues(c).unwrap_or_else(|| panic!("m = {m}: no convergence"));
            assert_eq!(eig.len(), m);
            let r = 2f64.powf(-1.0 / m as f64);
            let worst = eig.iter().map(|z| (z.norm() - r).abs()).fold(0.0, f64::max);
            assert!(worst < 1e-12, "m = {m}: |λ| off its circle by {worst}");
            // the eigenvalues are r times the m-th roots of unity: their sum is the trace, 0
            let sum: Complex<f64> = eig.iter().sum();
            assert!(sum.norm() < 1e-12 * m as f64, "m = {m}: sum {sum}");
        }
    }

    #[test]
    fn singular_solve_is_not_finite() {
        let z = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0]);
        let mut b = DMatrix::from_column_slice(2, 1, &[1.0, 2.0]);
        lu_solve_in_place(z, &mut b);
        assert!(b.iter().any(|v| !v.is_finite()));
    }
}
