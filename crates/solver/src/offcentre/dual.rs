//! Forward-mode derivatives: the one number type the ray equations are written in, so
//! that the same code gives their values (`f64`) and their derivatives in the gap
//! ([`Dual`]), with no second hand-written Jacobian to drift from the equations.

use std::ops::{Add, Div, Mul, Sub};

/// What the ray equations compute with.
pub(crate) trait Num:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Mul<f64, Output = Self>
    + Div<Output = Self>
{
    /// A constant.
    fn c(x: f64) -> Self;
}

impl Num for f64 {
    #[inline]
    fn c(x: f64) -> Self {
        x
    }
}

/// A value `v` with its derivative `d` along one direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Dual {
    pub(crate) v: f64,
    pub(crate) d: f64,
}

impl Num for Dual {
    #[inline]
    fn c(x: f64) -> Self {
        Dual { v: x, d: 0.0 }
    }
}

impl Add for Dual {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Dual {
            v: self.v + o.v,
            d: self.d + o.d,
        }
    }
}

impl Sub for Dual {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Dual {
            v: self.v - o.v,
            d: self.d - o.d,
        }
    }
}

impl Mul for Dual {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Dual {
            v: self.v * o.v,
            d: self.d * o.v + self.v * o.d,
        }
    }
}

impl Mul<f64> for Dual {
    type Output = Self;
    #[inline]
    fn mul(self, o: f64) -> Self {
        Dual {
            v: self.v * o,
            d: self.d * o,
        }
    }
}

impl Div for Dual {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let v = self.v / o.v;
        Dual {
            v,
            d: (self.d - v * o.d) / o.v,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `d/dx (x^3 + 2)/(x - 5)` at `x = 2` is `(3 x^2 (x - 5) - (x^3 + 2))/(x - 5)^2 =
    /// (-36 - 10)/9`.
    #[test]
    fn a_quotient_has_the_quotient_rule_derivative() {
        let x = Dual { v: 2.0, d: 1.0 };
        let y = (x * x * x + Dual::c(2.0)) / (x - Dual::c(5.0));
        assert!((y.v - 10.0 / -3.0).abs() < 1e-15);
        assert!((y.d - (-46.0 / 9.0)).abs() < 1e-14, "{}", y.d);
    }
}
