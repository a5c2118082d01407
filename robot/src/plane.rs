//! Vectors of the plane shared by every model of the crate (Y up).

use nalgebra::Vector2;

/// The rotation of `v` by +90 degrees: `(-v.y, v.x)`.
#[inline]
pub fn perp(v: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v.y, v.x)
}
