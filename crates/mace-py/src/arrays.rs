//! Grids and cells as numpy arrays, filled in Rust (no per-cell Python work).

use mace_core::TruthGrid;
use mace_core::grid::{Belief, BeliefGrid, Cell, Truth};
use numpy::{PyArray1, PyArray2, PyArray3, PyArrayMethods as _};
use pyo3::prelude::*;

/// The code of a belief cell in arrays: 0 unknown, 1 free, 2 occupied.
pub(crate) fn belief_code(b: Belief) -> u8 {
    b as u8
}

/// The code of a true cell, in the same scheme: 1 free, 2 occupied.
pub(crate) fn truth_code(t: Truth) -> u8 {
    match t {
        Truth::Free => 1,
        Truth::Occupied => 2,
    }
}

/// An H x W uint8 array of `belief` (row 0 the top row).
pub(crate) fn belief<'py>(py: Python<'py>, belief: &BeliefGrid) -> Bound<'py, PyArray2<u8>> {
    let g = belief.geometry();
    let flat: Vec<u8> = belief.cells().iter().map(|&b| belief_code(b)).collect();
    matrix(py, flat, [g.height() as usize, g.width() as usize])
}

/// An H x W uint8 array of `truth` (1 free, 2 occupied).
pub(crate) fn truth<'py>(py: Python<'py>, truth: &TruthGrid) -> Bound<'py, PyArray2<u8>> {
    let g = truth.geometry();
    let flat: Vec<u8> = truth.cells().iter().map(|&t| truth_code(t)).collect();
    matrix(py, flat, [g.height() as usize, g.width() as usize])
}

/// An N x 2 int32 array of cells, `(x, y)` = (column, row) per row.
pub(crate) fn cells<'py>(
    py: Python<'py>,
    cells: impl Iterator<Item = Cell>,
) -> Bound<'py, PyArray2<i32>> {
    let flat: Vec<i32> = cells.flat_map(|c| [c.x, c.y]).collect();
    let n = flat.len() / 2;
    PyArray1::from_vec(py, flat).reshape([n, 2]).expect("two columns")
}

/// An N x N bool array from `linked(a, b)`.
pub(crate) fn square_bool(
    py: Python<'_>,
    n: usize,
    linked: impl Fn(usize, usize) -> bool,
) -> Bound<'_, PyArray2<bool>> {
    matrix(py, (0..n * n).map(|k| linked(k / n, k % n)).collect(), [n, n])
}

/// `flat` as an array of shape `[a, b, c]`.
pub(crate) fn cube<T: numpy::Element>(
    py: Python<'_>,
    flat: Vec<T>,
    shape: [usize; 3],
) -> Bound<'_, PyArray3<T>> {
    PyArray1::from_vec(py, flat).reshape(shape).expect("a * b * c entries")
}

/// `flat` as an array of shape `[a, b]`.
pub(crate) fn matrix<T: numpy::Element>(
    py: Python<'_>,
    flat: Vec<T>,
    shape: [usize; 2],
) -> Bound<'_, PyArray2<T>> {
    PyArray1::from_vec(py, flat).reshape(shape).expect("a * b entries")
}
