//! The only place where the physics engine's vectors (glam `DVec2`, re-exported by rapier) and the
//! model's vectors (nalgebra `Vector2<f64>`) meet.

use nalgebra::Vector2;
use rapier2d_f64::math::Vector;

/// rapier (glam) -> nalgebra.
#[inline]
pub fn to_na(v: Vector) -> Vector2<f64> {
    Vector2::new(v.x, v.y)
}

/// nalgebra -> rapier (glam).
#[inline]
pub fn to_rapier(v: Vector2<f64>) -> Vector {
    Vector::new(v.x, v.y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_is_exact() {
        let v = Vector2::new(0.1234567890123, -9.87654321e-7);
        assert_eq!(to_na(to_rapier(v)), v);
    }
}
