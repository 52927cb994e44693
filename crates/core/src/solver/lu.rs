//! In-place dense LU factorisation with partial (row) pivoting on preallocated buffers.
//!
//! nalgebra's [`nalgebra::LU`] owns a freshly allocated matrix and permutation, so it cannot
//! be refactored without heap allocation. [`DenseLu`] holds an `n × n` column-major matrix and
//! the pivot rows, refactors in place, and reproduces nalgebra 0.35's `DMatrix::lu()` followed
//! by `LU::solve_mut` **bit for bit**:
//!
//! * pivot: the first row of largest `|a_ri|` in `r ≥ i` (nalgebra's `icamax`: strict `>`),
//!   no pivoting and no elimination for a column whose pivot is exactly zero;
//! * whole-row swaps, the column below the diagonal scaled by `1/pivot` (a multiplication by
//!   the reciprocal, not a division), then every later column updated column by column as
//!   `a_rk += (−a_ik)·l_ri` (nalgebra's `axpy` with `c = b = 1`: `(−a_ik)·l_ri·1 + 1·a_rk`,
//!   the same rounding since the products by 1 are exact and `+` commutes);
//! * solve: the row swaps in elimination order, the unit-lower forward substitution and the
//!   upper back substitution in nalgebra's column-oriented (`axpy`) order, failing on an exactly
//!   zero diagonal of `U` as `solve_mut` does.
//!
//! No fused multiply-add anywhere: Rust does not contract `a * b + c`, neither does nalgebra.
//!
//! **Sparse substitution.** The plant's iteration matrix is sparse (three circuits coupled only
//! through the mechanics; each node touches its neighbours), and so are its factors. After a
//! factorisation the rows of the exactly non-zero entries of each column of `L` and `U` are
//! listed once, and [`DenseLu::solve`] runs its `axpy` updates over those rows only. A skipped
//! update would have added `c·0 = ±0`, which leaves every value unchanged except a `−0` turned
//! into `+0`: the solution is bit-identical to nalgebra's up to the sign of exact zeros.

/// An `n × n` LU factorisation `P·A = L·U` held in preallocated buffers.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DenseLu {
    n: usize,
    /// Column-major: before [`DenseLu::factor`] the matrix `A`, after it `L` (strictly below
    /// the diagonal, unit diagonal implied) and `U` (on and above it), as nalgebra packs them.
    a: Vec<f64>,
    /// `piv[i]`: the row swapped with row `i` at elimination step `i` (`i` itself: no swap).
    piv: Vec<usize>,
    /// Rows of the non-zero entries of column `i` of `L` (below the diagonal) at
    /// `lnz[i·n..i·n + lcnt[i]]`, of `U` (above it) at `unz[i·n..i·n + ucnt[i]]`.
    #[serde(default)]
    lnz: Vec<u32>,
    #[serde(default)]
    lcnt: Vec<u32>,
    #[serde(default)]
    unz: Vec<u32>,
    #[serde(default)]
    ucnt: Vec<u32>,
}

impl DenseLu {
    /// Buffers for an `n × n` matrix (all zero, identity permutation).
    pub fn new(n: usize) -> Self {
        Self {
            n,
            a: vec![0.0; n * n],
            piv: (0..n).collect(),
            lnz: vec![0; n * n],
            lcnt: vec![0; n],
            unz: vec![0; n * n],
            ucnt: vec![0; n],
        }
    }

    /// The dimension `n` [-].
    pub fn dim(&self) -> usize {
        self.n
    }

    /// The `n²` column-major matrix to fill (element `(r, c)` at `r + c·n`) before
    /// [`DenseLu::factor`].
    pub fn matrix_mut(&mut self) -> &mut [f64] {
        &mut self.a
    }

    /// The packed factors after [`DenseLu::factor`] (column-major, same layout as nalgebra's
    /// `LU` keeps them: `L` strictly below the diagonal, `U` on and above it).
    pub fn factors(&self) -> &[f64] {
        &self.a
    }

    /// The pivot rows: `pivots()[i]` was swapped with row `i` at elimination step `i`.
    pub fn pivots(&self) -> &[usize] {
        &self.piv
    }

    /// Factorises the matrix currently held (see [`DenseLu::matrix_mut`]) in place, exactly as
    /// nalgebra 0.35's `LU::new`. Never allocates. A singular matrix is factorised all the same
    /// (a zero pivot is skipped); [`DenseLu::solve`] then reports it.
    pub fn factor(&mut self) {
        let n = self.n;
        let a = &mut self.a[..n * n];
        for i in 0..n {
            // icamax over rows i.. of column i: the first largest |value|
            let col = &a[i * n..(i + 1) * n];
            let mut piv = i;
            let mut max = col[i].abs();
            for (r, v) in col.iter().enumerate().skip(i + 1) {
                let v = v.abs();
                if v > max {
                    max = v;
                    piv = r;
                }
            }
            let diag = col[piv];
            if diag == 0.0 {
                // no non-zero entry in this column: nalgebra neither swaps nor eliminates
                self.piv[i] = i;
                continue;
            }
            self.piv[i] = piv;
            if piv != i {
                // whole-row swap (columns ..i here, column i and the rest during elimination,
                // which touch different elements, so the order does not matter)
                for c in 0..=i {
                    a.swap(i + c * n, piv + c * n);
                }
            }
            let inv_diag = 1.0 / diag;
            let (left, right) = a.split_at_mut((i + 1) * n);
            let coeffs = &mut left[i * n + i + 1..];
            for l in coeffs.iter_mut() {
                *l *= inv_diag;
            }
            let coeffs = &*coeffs;
            for col in right.chunks_exact_mut(n) {
                if piv != i {
                    col.swap(i, piv);
                }
                let p = -col[i];
                for (y, l) in col[i + 1..].iter_mut().zip(coeffs) {
                    *y += p * l;
                }
            }
        }
        self.index_nonzeros();
    }

    /// Lists the rows of the non-zero entries of each column of `L` and `U` (module docs).
    /// Sizes the lists after deserialisation of a state without them (allocating once).
    fn index_nonzeros(&mut self) {
        let n = self.n;
        if self.lnz.len() != n * n || self.lcnt.len() != n {
            self.lnz = vec![0; n * n];
            self.unz = vec![0; n * n];
            self.lcnt = vec![0; n];
            self.ucnt = vec![0; n];
        }
        for i in 0..n {
            let col = &self.a[i * n..(i + 1) * n];
            let (mut nl, mut nu) = (0, 0);
            for (r, &v) in col.iter().enumerate() {
                if v != 0.0 {
                    if r > i {
                        self.lnz[i * n + nl] = r as u32;
                        nl += 1;
                    } else if r < i {
                        self.unz[i * n + nu] = r as u32;
                        nu += 1;
                    }
                }
            }
            self.lcnt[i] = nl as u32;
            self.ucnt[i] = nu as u32;
        }
    }

    /// Solves `A·x = b` in place with the factors (nalgebra's `LU::solve_mut`). Returns `false`
    /// when `U` has an exactly zero diagonal element (singular matrix); `b` is then partly
    /// overwritten, as by nalgebra. Never allocates.
    ///
    /// # Panics
    /// If `b.len() != n`.
    pub fn solve(&self, b: &mut [f64]) -> bool {
        let n = self.n;
        assert_eq!(b.len(), n, "LU solve matrix dimension mismatch.");
        if n == 0 {
            return true;
        }
        let a = &self.a[..n * n];
        for (i, &p) in self.piv.iter().enumerate() {
            if p != i {
                b.swap(i, p);
            }
        }
        if self.lcnt.len() != n {
            // factors restored without their index (an old snapshot): the dense substitution
            return solve_dense(a, n, b);
        }
        // unit lower triangle (nalgebra divides by the unit diagonal: exact, omitted), over
        // the non-zero entries of each column
        for i in 0..n - 1 {
            let c = -b[i];
            let col = &a[i * n..(i + 1) * n];
            for &r in &self.lnz[i * n..i * n + self.lcnt[i] as usize] {
                let r = r as usize;
                b[r] += c * col[r];
            }
        }
        // upper triangle, backwards
        for i in (0..n).rev() {
            let diag = a[i + i * n];
            if diag == 0.0 {
                return false;
            }
            let coeff = b[i] / diag;
            b[i] = coeff;
            let c = -coeff;
            let col = &a[i * n..(i + 1) * n];
            for &r in &self.unz[i * n..i * n + self.ucnt[i] as usize] {
                let r = r as usize;
                b[r] += c * col[r];
            }
        }
        true
    }
}

/// The dense substitution of nalgebra's `LU::solve_mut` (rows already permuted).
fn solve_dense(a: &[f64], n: usize, b: &mut [f64]) -> bool {
    for i in 0..n - 1 {
        let c = -b[i];
        let (_, below) = b.split_at_mut(i + 1);
        for (y, l) in below.iter_mut().zip(&a[i * n + i + 1..(i + 1) * n]) {
            *y += c * l;
        }
    }
    for i in (0..n).rev() {
        let diag = a[i + i * n];
        if diag == 0.0 {
            return false;
        }
        let coeff = b[i] / diag;
        b[i] = coeff;
        let c = -coeff;
        for (y, u) in b[..i].iter_mut().zip(&a[i * n..i * n + i]) {
            *y += c * u;
        }
    }
    true
}
