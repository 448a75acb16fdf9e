//! The vertical wheel-rail normal contact laws of the vertical solver.
//!
//! - **Hertz**: `Q = C_H · δ^{3/2}` for a penetration `δ > 0`, zero otherwise
//!   (loss of contact allowed), `C_H` from Hertz theory for the wheel rolling
//!   radius and the rail crown radius ([`crate::contact`]).
//! - **Linear** (the seed's "simplified linear contact"): the tangent of the
//!   Hertz law at the static wheel load, `k = 1.5 C_H^{2/3} Q₀^{1/3}`, so
//!   `Q = max(0, Q₀ + k (δ − δ₀))` with `δ₀ = (Q₀/C_H)^{2/3}`; both laws give
//!   the static load at the static approach.

use serde::{Deserialize, Serialize};

/// Which normal contact law.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum ContactLaw {
    /// Hertz nonlinear spring.
    Hertz,
    /// Linearised Hertz spring at the static load.
    Linear,
}

impl ContactLaw {
    /// The name in case files and summaries (`hertz`, `linear`).
    pub fn name(self) -> &'static str {
        match self {
            ContactLaw::Hertz => "hertz",
            ContactLaw::Linear => "linear",
        }
    }
}

/// A normal contact spring of one wheel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalSpring {
    /// The law.
    pub law: ContactLaw,
    /// Hertz constant, N/m^1.5.
    pub c_h: f64,
    /// Static wheel load, N (for the linear law).
    pub q0: f64,
}

impl NormalSpring {
    /// The static approach `δ₀ = (Q₀ / C_H)^{2/3}`.
    pub fn static_approach(&self) -> f64 {
        (self.q0.max(0.0) / self.c_h).powf(2.0 / 3.0)
    }

    /// The linear stiffness (tangent of Hertz at the static load), N/m.
    pub fn linear_stiffness(&self) -> f64 {
        1.5 * self.c_h.powf(2.0 / 3.0) * self.q0.max(0.0).powf(1.0 / 3.0)
    }

    /// Force (compression positive) and its derivative for penetration `delta`.
    #[inline]
    pub fn force(&self, delta: f64) -> (f64, f64) {
        match self.law {
            ContactLaw::Hertz => {
                if delta > 0.0 {
                    let s = delta.sqrt();
                    (self.c_h * delta * s, 1.5 * self.c_h * s)
                } else {
                    (0.0, 0.0)
                }
            }
            ContactLaw::Linear => {
                let k = self.linear_stiffness();
                let f = self.q0 + k * (delta - self.static_approach());
                if f > 0.0 { (f, k) } else { (0.0, 0.0) }
            }
        }
    }

    /// Potential energy stored at penetration `delta`, J (for energy checks).
    pub fn energy(&self, delta: f64) -> f64 {
        match self.law {
            ContactLaw::Hertz => {
                if delta > 0.0 {
                    0.4 * self.c_h * delta.powf(2.5)
                } else {
                    0.0
                }
            }
            ContactLaw::Linear => {
                let k = self.linear_stiffness();
                let d_off = self.static_approach() - self.q0 / k;
                if delta > d_off {
                    0.5 * k * (delta - d_off).powi(2)
                } else {
                    0.0
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_laws_carry_the_static_load_at_the_static_approach() {
        for law in [ContactLaw::Hertz, ContactLaw::Linear] {
            let s = NormalSpring {
                law,
                c_h: 9.6e10,
                q0: 107.5e3,
            };
            let (f, k) = s.force(s.static_approach());
            assert!((f - 107.5e3).abs() < 1e-6, "{law:?} {f}");
            assert!((k - s.linear_stiffness()).abs() < 1e-3 * k);
            // Derivative by finite difference; energy derivative is the force.
            let d = s.static_approach() * 1.1;
            let h = 1e-9;
            let (f1, k1) = s.force(d);
            let fd = (s.force(d + h).0 - s.force(d - h).0) / (2.0 * h);
            assert!((fd - k1).abs() < 1e-4 * k1);
            let ed = (s.energy(d + h) - s.energy(d - h)) / (2.0 * h);
            assert!((ed - f1).abs() < 1e-4 * f1, "{law:?} {ed} {f1}");
            assert_eq!(s.force(-1e-6).0, 0.0);
        }
    }
}
