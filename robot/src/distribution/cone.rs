//! Tensions bounded below only: can `T_i >= lo` (no upper bound) give the generalised force `w`
//! through the columns `w_i` of a structure matrix `W` (`f x m`, any `f`)? With `T = lo 1 + s`,
//! `s >= 0`, that is `w - lo sum_i w_i` in the cone of the `w_i`, and a point of the cone of vectors
//! spanning `R^f` lies in the cone of `f` independent ones (Caratheodory): an `f x f` solve per
//! choice of `f` columns. A rigid body (`f = 3`) and a passive chain (`f = 1 .. 4`) use it.

use nalgebra::{DMatrix, DVector};

/// Can tensions `T_i >= lo` give `w = W T`? Every choice of `f` columns, in lexicographic order;
/// a choice whose determinant is below `1e-12` of the product of its columns' norms is skipped.
pub fn held_above(wm: &DMatrix<f64>, w: &DVector<f64>, lo: f64) -> bool {
    let (f, m) = wm.shape();
    let rest = (0..m).fold(w.clone(), |acc, i| acc - lo * wm.column(i));
    let tol = 1e-9 * rest.norm().max(1.0);
    if rest.norm() <= tol {
        return true;
    }
    if f == 0 || f > m || w.len() != f {
        return false;
    }
    let mut pick: Vec<usize> = (0..f).collect();
    loop {
        let a = DMatrix::from_fn(f, f, |r, c| wm[(r, pick[c])]);
        let scale: f64 = pick.iter().map(|&i| wm.column(i).norm()).product();
        if a.determinant().abs() > 1e-12 * scale {
            if let Some(x) = a.lu().solve(&rest) {
                if x.iter().all(|&v| v >= -tol) {
                    return true;
                }
            }
        }
        // the next choice: raise the last index that can be raised, reset the ones after it
        let Some(k) = (0..f).rev().find(|&k| pick[k] < m - f + k) else {
            return false;
        };
        pick[k] += 1;
        for j in k + 1..f {
            pick[j] = pick[j - 1] + 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cone_of_the_plane_axes_holds_the_first_quadrant_only() {
        let wm = DMatrix::from_row_slice(2, 3, &[1.0, 0.0, -1.0, 0.0, 1.0, -1.0]);
        // any force: the three columns span the plane positively
        assert!(held_above(&wm, &DVector::from_column_slice(&[-3.0, 2.0]), 0.0));
        let two = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 1.0]);
        assert!(held_above(&two, &DVector::from_column_slice(&[2.0, 3.0]), 1.0));
        assert!(!held_above(&two, &DVector::from_column_slice(&[2.0, 0.5]), 1.0));
    }
}
