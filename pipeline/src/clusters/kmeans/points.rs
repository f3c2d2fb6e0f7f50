//! A dense set of points in R^m and the one distance function every algorithm uses.

/// `len()` points of dimension `dim()`, stored row after row.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Points {
    dim: usize,
    data: Vec<f64>,
}

impl Points {
    /// An empty set of points of dimension `dim`.
    pub fn new(dim: usize) -> Self {
        Self {
            dim,
            data: Vec::new(),
        }
    }

    /// Points from rows stored one after another; `data.len()` must be a multiple of `dim`.
    ///
    /// # Panics
    /// When `dim` is zero or does not divide `data.len()` (a programming error, not bad input).
    pub fn from_flat(dim: usize, data: Vec<f64>) -> Self {
        assert!(
            data.len().checked_rem(dim) == Some(0),
            "{} values are not rows of {dim}",
            data.len()
        );
        Self { dim, data }
    }

    /// Appends a point.
    ///
    /// # Panics
    /// When `row.len() != self.dim()`.
    pub fn push(&mut self, row: &[f64]) {
        assert_eq!(row.len(), self.dim, "row of the wrong dimension");
        self.data.extend_from_slice(row);
    }

    /// The dimension m.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.data.len().checked_div(self.dim).unwrap_or(0)
    }

    /// Whether there are no points.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Point `i`.
    pub fn row(&self, i: usize) -> &[f64] {
        &self.data[i * self.dim..(i + 1) * self.dim]
    }

    /// All coordinates, row after row.
    pub fn as_flat(&self) -> &[f64] {
        &self.data
    }
}

/// The squared Euclidean distance, summed in coordinate order (no reordering, so the bits are
/// the same on every call with the same arguments).
#[inline]
pub fn distance_sq(a: &[f64], b: &[f64]) -> f64 {
    let mut sum = 0.0;
    for (x, y) in a.iter().zip(b) {
        let d = x - y;
        sum += d * d;
    }
    sum
}

/// The Euclidean distance; both Lloyd and Elkan compare exactly these values.
#[inline]
pub fn distance(a: &[f64], b: &[f64]) -> f64 {
    distance_sq(a, b).sqrt()
}
