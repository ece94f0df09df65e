//! The slab's constitutive law in the solver's scaling: how compressible it is.
//!
//! Owns the one material parameter the dimensionless problem has besides the geometry:
//! the compressibility `kappa = G/K` (shear over bulk modulus). `kappa = 0` is the
//! incompressible slab of the paper (Eq. 4, `div u = 0`); for `kappa > 0` the mixed form
//! keeps the pressure as an unknown and relaxes the constraint to
//!
//! ```text
//!   div u + p / lambda = 0,     lambda / G = 1/kappa - 2/3 = 2 nu / (1 - 2 nu),
//! ```
//!
//! (`lambda` the first Lamé parameter, `nu` Poisson's ratio), so that
//! `sigma = -p I + grad u + grad u^T = lambda div u I + 2 eps(u)`: linear isotropic
//! elasticity. The mixed form stays uniformly stable as `kappa -> 0` (the pressure block
//! `-(G/lambda) int q p` only adds a negative semi-definite term to the saddle point),
//! and `kappa = 0` adds nothing, so the incompressible operator is reproduced bit for bit.

use crate::error::SolverError;
use serde::{Deserialize, Serialize};

/// Largest accepted compressibility `kappa = G/K` (Poisson ratio about 0.452). Beyond it
/// the slab is not "nearly incompressible" in any sense the fuse relies on: the fold has
/// long gone (it disappears near `kappa ~ 1e-3`).
pub const MAX_COMPRESSIBILITY: f64 = 0.1;

/// The slab's material in the solver's scaling: its compressibility `kappa = G/K`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Slab {
    /// Compressibility `kappa = G/K` (0 = incompressible); `1 - 2 nu = 3 kappa/(3 + kappa)`.
    pub compressibility: f64,
}

impl Slab {
    /// The incompressible slab of the paper (`nu = 1/2`).
    pub const INCOMPRESSIBLE: Slab = Slab {
        compressibility: 0.0,
    };

    /// A slab of compressibility `kappa = G/K`, checked to lie in `[0, 0.1]`.
    pub fn compressible(kappa: f64) -> Result<Self, SolverError> {
        if !(kappa.is_finite() && (0.0..=MAX_COMPRESSIBILITY).contains(&kappa)) {
            return Err(SolverError::InvalidParameter {
                name: "compressibility",
                value: kappa,
                accepted: format!(
                    "G/K in [0, {MAX_COMPRESSIBILITY}] (0 = incompressible; Poisson ratio 0.5 down to {:.4})",
                    min_poisson()
                ),
            });
        }
        Ok(Self {
            compressibility: kappa,
        })
    }

    /// The slab of Poisson ratio `nu` (`kappa = 3(1 - 2 nu)/(2(1 + nu))`), `nu` in
    /// `[0.4516, 0.5]`.
    pub fn from_poisson(nu: f64) -> Result<Self, SolverError> {
        let lo = min_poisson();
        if !(nu.is_finite() && nu <= 0.5 && nu >= lo - 1e-12) {
            return Err(SolverError::InvalidParameter {
                name: "poisson",
                value: nu,
                accepted: format!("a Poisson ratio in [{lo:.4}, 0.5]"),
            });
        }
        Self::compressible(compressibility_of_poisson(nu).clamp(0.0, MAX_COMPRESSIBILITY))
    }

    pub fn is_incompressible(&self) -> bool {
        self.compressibility == 0.0
    }

    /// Poisson's ratio `nu = (3 - 2 kappa)/(2 (3 + kappa))`.
    pub fn poisson(&self) -> f64 {
        poisson_of(self.compressibility)
    }

    /// `G / lambda = kappa / (1 - 2 kappa/3)`, the coefficient of the pressure block of the
    /// mixed form (0 for the incompressible slab).
    pub fn inverse_lame_ratio(&self) -> f64 {
        let k = self.compressibility;
        k / (1.0 - 2.0 * k / 3.0)
    }

    /// `lambda / G` (infinite for the incompressible slab).
    pub fn lame_ratio(&self) -> f64 {
        1.0 / self.inverse_lame_ratio()
    }
}

fn poisson_of(kappa: f64) -> f64 {
    (3.0 - 2.0 * kappa) / (2.0 * (3.0 + kappa))
}

/// `kappa = G/K = 3 (1 - 2 nu)/(2 (1 + nu))` of a Poisson ratio `nu` (unchecked).
pub fn compressibility_of_poisson(nu: f64) -> f64 {
    3.0 * (1.0 - 2.0 * nu) / (2.0 * (1.0 + nu))
}

/// The smallest accepted Poisson ratio, that of [`MAX_COMPRESSIBILITY`] (about 0.4516).
pub fn min_poisson() -> f64 {
    poisson_of(MAX_COMPRESSIBILITY)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn poisson_and_compressibility_are_inverse() {
        for kappa in [0.0, 1e-6, 2e-4, 1e-3, 0.05, 0.1] {
            let s = Slab::compressible(kappa).unwrap();
            let back = Slab::from_poisson(s.poisson()).unwrap();
            assert!((back.compressibility - kappa).abs() <= 1e-12 * (1.0 + kappa));
            // 1 - 2 nu = 3 kappa/(3 + kappa) and lambda/G = 2 nu/(1 - 2 nu).
            let nu = s.poisson();
            assert!((1.0 - 2.0 * nu - 3.0 * kappa / (3.0 + kappa)).abs() < 1e-15);
            if kappa > 0.0 {
                assert!(
                    (s.lame_ratio() - 2.0 * nu / (1.0 - 2.0 * nu)).abs() < 1e-9 * s.lame_ratio()
                );
            }
        }
        assert_eq!(Slab::INCOMPRESSIBLE.inverse_lame_ratio(), 0.0);
    }

    #[test]
    fn out_of_range_is_refused_with_the_range() {
        for bad in [-1e-9, 0.2, f64::NAN, f64::INFINITY] {
            let e = Slab::compressible(bad).unwrap_err();
            assert!(e.to_string().contains("compressibility"), "{e}");
        }
        for bad in [0.51, 0.3, f64::NAN] {
            let e = Slab::from_poisson(bad).unwrap_err();
            assert!(e.to_string().contains("poisson"), "{e}");
        }
    }
}
