//! Monotone piecewise-linear tables y(x) with their exact inverse.
//!
//! Used for the proportional valve flow characteristic (set point → flow fraction at nominal
//! pressure drop) and its inverse in the PLC feed-forward (thesis §7.3 step 5 uses a 4-section
//! curve; the erratum in `docs/model.md` explains why a table with an exact inverse replaces
//! the thesis's discontinuous eqs 8.16-8.19).

use serde::{Deserialize, Serialize};

/// A strictly increasing piecewise-linear function through the points `(x[i], y[i])`.
/// Outside `[x₀, x_last]` the end segments are held constant (saturation).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MonotoneTable {
    x: Vec<f64>,
    y: Vec<f64>,
}

/// Why a table was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TableError {
    /// Fewer than two points.
    #[error("a table needs at least two points, got {0}")]
    TooShort(usize),
    /// x and y differ in length.
    #[error("x has {0} points but y has {1}")]
    Length(usize, usize),
    /// Not strictly increasing.
    #[error("{axis} values must be strictly increasing (point {index})")]
    NotIncreasing {
        /// "x" or "y".
        axis: &'static str,
        /// Index of the offending point.
        index: usize,
    },
    /// NaN or infinite entry.
    #[error("non-finite value at point {0}")]
    NonFinite(usize),
}

impl MonotoneTable {
    /// Builds a table; both axes must be finite and strictly increasing.
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Result<Self, TableError> {
        if x.len() != y.len() {
            return Err(TableError::Length(x.len(), y.len()));
        }
        if x.len() < 2 {
            return Err(TableError::TooShort(x.len()));
        }
        for i in 0..x.len() {
            if !x[i].is_finite() || !y[i].is_finite() {
                return Err(TableError::NonFinite(i));
            }
            if i > 0 && x[i] <= x[i - 1] {
                return Err(TableError::NotIncreasing {
                    axis: "x",
                    index: i,
                });
            }
            if i > 0 && y[i] <= y[i - 1] {
                return Err(TableError::NotIncreasing {
                    axis: "y",
                    index: i,
                });
            }
        }
        Ok(Self { x, y })
    }

    /// Breakpoints on the input axis.
    pub fn xs(&self) -> &[f64] {
        &self.x
    }

    /// Breakpoints on the output axis.
    pub fn ys(&self) -> &[f64] {
        &self.y
    }

    fn interp(xs: &[f64], ys: &[f64], v: f64) -> f64 {
        let n = xs.len();
        if v <= xs[0] {
            return ys[0];
        }
        if v >= xs[n - 1] {
            return ys[n - 1];
        }
        let mut i = 1;
        while xs[i] < v {
            i += 1;
        }
        let t = (v - xs[i - 1]) / (xs[i] - xs[i - 1]);
        ys[i - 1] + t * (ys[i] - ys[i - 1])
    }

    /// y(x), saturated outside the table.
    pub fn eval(&self, x: f64) -> f64 {
        Self::interp(&self.x, &self.y, x)
    }

    /// x(y), the exact inverse (saturated outside the table).
    pub fn inverse(&self, y: f64) -> f64 {
        Self::interp(&self.y, &self.x, y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_round_trips() {
        let t = MonotoneTable::new(vec![0.0, 0.23, 1.0], vec![0.0, 0.072, 1.0]).unwrap();
        for i in 0..=100 {
            let x = i as f64 / 100.0;
            assert!((t.inverse(t.eval(x)) - x).abs() < 1e-12);
        }
        assert_eq!(t.eval(2.0), 1.0);
        assert_eq!(t.eval(-1.0), 0.0);
    }

    #[test]
    fn refuses_bad_tables() {
        assert!(matches!(
            MonotoneTable::new(vec![0.0], vec![0.0]),
            Err(TableError::TooShort(1))
        ));
        assert!(MonotoneTable::new(vec![0.0, 0.0], vec![0.0, 1.0]).is_err());
        assert!(MonotoneTable::new(vec![0.0, 1.0], vec![1.0, 0.5]).is_err());
        assert!(MonotoneTable::new(vec![0.0, f64::NAN], vec![0.0, 1.0]).is_err());
    }
}
