//! Eigenvalues, eigenvectors and participation factors of a real square matrix.
//!
//! The matrix is first balanced (modified Parlett–Reinsch, powers of two, so exactly; nalgebra
//! `balance_parlett_reinsch`), because the plant's states span twenty orders of magnitude in
//! their units (Pa against rad). Eigenvalues come from the real Schur form; each right
//! eigenvector `v` (A v = λ v) and left eigenvector `w` (wᵀ A = λ wᵀ) by two steps of inverse
//! iteration with the shift λ(1 + 1e-10). The participation factor of state k in mode i is
//! `p_ki = w_k v_k / (wᵀ v)` (Pérez-Arriaga, Verghese & Schweppe, *IEEE Trans. PAS* 101(9),
//! 1982; Kundur, *Power System Stability and Control*, 1994, §12.2.4): invariant under the
//! diagonal scaling and the normalisation of the vectors, and Σ_k p_ki = 1.

use nalgebra::{Complex, DMatrix, DVector};

/// Complex number (f64).
pub type C64 = Complex<f64>;

/// Eigen-decomposition of a real matrix.
#[derive(Clone, Debug)]
pub struct EigenSystem {
    /// Eigenvalues.
    pub values: Vec<C64>,
    /// Participation factors |p_ki| per eigenvalue (each sums to ≈ 1 when the modes are
    /// distinct; normalised to sum 1).
    pub participation: Vec<Vec<f64>>,
    /// Right eigenvectors in the original coordinates, unit 2-norm.
    pub right: Vec<DVector<C64>>,
}

/// Relative shift of the inverse iteration [-]: keeps the shifted matrix invertible in floating
/// point while the iteration converges in one or two steps (ratio of the next eigenvalue's
/// distance to the shift's, ≥ 1e6 for eigenvalues 1e-4 apart relative).
const SHIFT: f64 = 1e-10;

/// Balances `a`: returns `(D⁻¹ A D, d)`.
pub fn balance(a: &DMatrix<f64>) -> (DMatrix<f64>, DVector<f64>) {
    let mut b = a.clone();
    let d = nalgebra::linalg::balancing::balance_parlett_reinsch(&mut b);
    (b, d)
}

/// Eigenvalues of a real square matrix (balanced first).
pub fn eigenvalues(a: &DMatrix<f64>) -> Vec<C64> {
    let (b, _) = balance(a);
    schur_values(&b)
}

fn schur_values(b: &DMatrix<f64>) -> Vec<C64> {
    let n = b.nrows();
    if n == 0 {
        return Vec::new();
    }
    match nalgebra::linalg::Schur::try_new(b.clone(), f64::EPSILON, 100_000) {
        Some(s) => s.complex_eigenvalues().iter().copied().collect(),
        None => vec![C64::new(f64::NAN, f64::NAN); n],
    }
}

fn inverse_iteration(a: &DMatrix<C64>, lambda: C64) -> DVector<C64> {
    let n = a.nrows();
    let scale = lambda.norm().max(1e-12);
    let shift = lambda + C64::new(SHIFT * scale, SHIFT * scale);
    let mut m = a.clone();
    for i in 0..n {
        m[(i, i)] -= shift;
    }
    let lu = m.lu();
    // start from a fixed, generic vector (deterministic)
    let mut v = DVector::from_fn(n, |i, _| C64::new(1.0 + (i as f64 * 0.7).sin(), 0.3));
    for _ in 0..3 {
        match lu.solve(&v) {
            Some(y) => {
                let nrm = y.norm();
                if !(nrm.is_finite() && nrm > 0.0) {
                    break;
                }
                v = y / C64::new(nrm, 0.0);
            }
            None => break,
        }
    }
    v
}

/// Eigenvalues, right eigenvectors and participation factors of `a`.
pub fn eigen(a: &DMatrix<f64>) -> EigenSystem {
    let (b, d) = balance(a);
    let values = schur_values(&b);
    let bc: DMatrix<C64> = b.map(|x| C64::new(x, 0.0));
    let bt = bc.transpose();
    let n = a.nrows();
    let mut participation = Vec::with_capacity(n);
    let mut right = Vec::with_capacity(n);
    for &lam in &values {
        let v = inverse_iteration(&bc, lam);
        let w = inverse_iteration(&bt, lam);
        let p: Vec<C64> = (0..n).map(|k| w[k] * v[k]).collect();
        let total: f64 = p.iter().map(|z| z.norm()).sum();
        participation.push(if total > 0.0 && total.is_finite() {
            p.iter().map(|z| z.norm() / total).collect()
        } else {
            vec![0.0; n]
        });
        // back to the original coordinates: x = D x̃
        let mut vo = DVector::from_fn(n, |i, _| v[i] * C64::new(d[i], 0.0));
        let nrm = vo.norm();
        if nrm > 0.0 {
            vo /= C64::new(nrm, 0.0);
        }
        right.push(vo);
    }
    EigenSystem {
        values,
        participation,
        right,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A damped oscillator ẍ + 2ζωẋ + ω²x = 0 next to a first-order lag, badly scaled: the
    /// eigenvalues are −ζω ± iω√(1−ζ²) and −1/τ, and the oscillator's states own its mode.
    #[test]
    fn oscillator_and_lag() {
        let (w, z, tau) = (15.0, 0.05, 0.2);
        let s = 1e7; // the position in µm-ish units against a pressure-like state
        let a = DMatrix::from_row_slice(
            3,
            3,
            &[
                0.0,
                1.0 / s,
                0.0,
                -w * w * s,
                -2.0 * z * w,
                0.0,
                0.0,
                0.0,
                -1.0 / tau,
            ],
        );
        let e = eigen(&a);
        let want = C64::new(-z * w, w * (1.0 - z * z).sqrt());
        let i = (0..3)
            .min_by(|&i, &j| {
                (e.values[i] - want)
                    .norm()
                    .total_cmp(&(e.values[j] - want).norm())
            })
            .unwrap();
        assert!((e.values[i] - want).norm() < 1e-9 * w, "{:?}", e.values);
        let p = &e.participation[i];
        assert!(
            (p[0] - 0.5).abs() < 1e-6 && (p[1] - 0.5).abs() < 1e-6 && p[2] < 1e-9,
            "{p:?}"
        );
        let k = (0..3)
            .find(|&k| (e.values[k].re + 1.0 / tau).abs() < 1e-9)
            .unwrap();
        assert!((e.participation[k][2] - 1.0).abs() < 1e-9);
    }
}
