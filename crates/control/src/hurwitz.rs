//! Routh–Hurwitz test for the filtered-error polynomial `p^(ρ−1) + λ_(ρ−1) p^(ρ−2) + … + λ_1`.

/// Whether the monic polynomial `p^m + λ_m p^(m−1) + … + λ_2 p + λ_1` (with `m = lambda.len()`,
/// `lambda[j]` the coefficient of `p^j`) has every root in the open left half-plane.
///
/// This is the polynomial of the paper's (6)–(7): `s = λ_1 z̄_1 + … + λ_(ρ−1) z̄_(ρ−1) + z̄_ρ`
/// makes `z̄_1 → 0` whenever `s → 0` exactly when it is Hurwitz. The paper scenario's
/// `Λ = (64, 48, 12)` is `p³ + 12p² + 48p + 64 = (p + 4)³`.
///
/// Method: the Routh array. The polynomial is Hurwitz if and only if every entry of the
/// array's first column is positive; a zero entry (a root on the imaginary axis, or a
/// degenerate array) counts as *not* Hurwitz. Any non-finite coefficient is rejected. For
/// `m = 0` (relative degree 1, `s = z̄_1`) the answer is `true`.
///
/// ```
/// use synctrack_control::is_hurwitz;
/// assert!(is_hurwitz(&[64.0, 48.0, 12.0])); // (p + 4)³
/// assert!(!is_hurwitz(&[10.0, 1.0, 1.0])); // p³ + p² + p + 10: 1·1 < 10
/// assert!(!is_hurwitz(&[1.0, 1.0, 1.0])); // (p + 1)(p² + 1): roots ±j
/// ```
pub fn is_hurwitz(lambda: &[f64]) -> bool {
    routh_first_column(lambda).is_some_and(|col| col.iter().all(|&c| c > 0.0))
}

/// First column of the Routh array of the monic polynomial (leading 1 first), or `None` for a
/// non-finite coefficient or a zero pivot (the array cannot be continued: not Hurwitz).
pub(crate) fn routh_first_column(lambda: &[f64]) -> Option<Vec<f64>> {
    if lambda.iter().any(|c| !c.is_finite()) {
        return None;
    }
    let m = lambda.len();
    // Coefficients from the highest power down: a[0] = 1 (p^m), a[i] = coefficient of p^(m−i).
    let a: Vec<f64> = std::iter::once(1.0)
        .chain(lambda.iter().rev().copied())
        .collect();
    let width = m / 2 + 1;
    let mut prev: Vec<f64> = (0..width)
        .map(|j| a.get(2 * j).copied().unwrap_or(0.0))
        .collect();
    let mut cur: Vec<f64> = (0..width)
        .map(|j| a.get(2 * j + 1).copied().unwrap_or(0.0))
        .collect();
    let mut column = vec![prev[0]];
    for _ in 0..m {
        let pivot = cur[0];
        column.push(pivot);
        if pivot <= 0.0 || !pivot.is_finite() {
            // Either a sign change (not Hurwitz) or a zero pivot (imaginary-axis roots).
            return if pivot == 0.0 || !pivot.is_finite() {
                None
            } else {
                Some(column)
            };
        }
        let next: Vec<f64> = (0..width)
            .map(|j| {
                let p1 = prev.get(j + 1).copied().unwrap_or(0.0);
                let c1 = cur.get(j + 1).copied().unwrap_or(0.0);
                (pivot * p1 - prev[0] * c1) / pivot
            })
            .collect();
        prev = std::mem::replace(&mut cur, next);
    }
    Some(column)
}
