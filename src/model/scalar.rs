//! The scalar type every model function is generic over.
//!
//! The model is written once and evaluated on `f64` (simulation) and on dual numbers from
//! `num-dual` (exact derivatives, linearisation). Comparisons (`<`, `>`) on a dual number compare
//! its real part, so the branches of a non-smooth law select the same piece for both.

use nalgebra::RealField;

/// A real scalar: `f64`, or a dual number such as `num_dual::Dual64` or `DualSVec64<N>`.
pub trait Scalar: RealField + Copy {}

impl<T: RealField + Copy> Scalar for T {}

/// Converts an `f64` constant into the scalar type (a dual number with zero derivative part).
#[inline(always)]
pub fn c<T: Scalar>(x: f64) -> T {
    nalgebra::convert(x)
}

/// The real part of a scalar: the value itself for `f64`, the `re` field of a dual number.
#[inline(always)]
pub fn re<T: Scalar>(x: T) -> f64 {
    x.to_subset_unchecked()
}

/// Unit step u(a) of eq. (2.17): 0 for a ≤ 0, 1 for a > 0 (as a scalar with zero derivative).
#[inline(always)]
pub fn unit_step<T: Scalar>(a: T) -> T {
    if a > T::zero() {
        T::one()
    } else {
        T::zero()
    }
}

/// Sign with sign(0) = 0, derivative zero.
#[inline(always)]
pub fn sign<T: Scalar>(a: T) -> T {
    if a > T::zero() {
        T::one()
    } else if a < T::zero() {
        -T::one()
    } else {
        T::zero()
    }
}
