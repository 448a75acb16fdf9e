//! Pinned–pinned frequency: the bending modes of one bay of rail between
//! two supports held as simple supports.
//!
//! A simply supported Timoshenko beam of length `L` has the exact modes
//! `w = W sin(qx)`, `ψ = Ψ cos(qx)`, `q = nπ/L` (they satisfy `w = 0` and
//! `M = EIψ' = 0` at both ends). Substituted into the beam equations
//! ([`crate::analytic`]):
//!
//! ```text
//!   (κGA q² − ρA Ω²)(EI q² + κGA − ρI Ω²) − (κGA q)² = 0
//!   ⇔  ρA ρI Ω⁴ − [ρA (EI q² + κGA) + ρI κGA q²] Ω² + κGA EI q⁴ = 0
//! ```
//!
//! The lower root is the bending mode (Timoshenko 1921); the upper one the
//! shear (thickness-shear) mode above the cut-off `sqrt(κGA/ρI)`.
//! Euler–Bernoulli: `Ω = q² sqrt(EI/ρA)`.
//!
//! On track, the pinned–pinned resonance is the rail vibrating with a
//! wavelength of two bays, its nodes at the supports (~940 Hz for
//! 60E1 at 0.65 m with `κ = 0.4`; seed §3.1.1 quotes 1100–1200 Hz for its
//! FE rail). The 60E1 numbers: Euler 1210 Hz, Timoshenko 940 Hz (tests).

use super::{AnalyticError, BeamSection, BeamTheory, check};

/// The `mode`-th (1, 2, ...) bending natural frequency, Hz, of a simply
/// supported beam of `section` and `length` (m).
pub fn frequency(
    section: &BeamSection,
    theory: BeamTheory,
    length: f64,
    mode: u32,
) -> Result<f64, AnalyticError> {
    section.validate()?;
    check(
        "length",
        length,
        length > 0.0,
        "bay length in m, finite and > 0",
    )?;
    check(
        "mass_per_length",
        section.mass_per_length,
        section.mass_per_length > 0.0,
        "mass per length in kg/m, > 0 for a natural frequency",
    )?;
    if mode == 0 {
        return Err(AnalyticError::InvalidParameter {
            name: "mode",
            value: 0.0,
            allowed: "mode number 1, 2, 3, ...",
        });
    }
    let q = mode as f64 * std::f64::consts::PI / length;
    let p = section.props(theory);
    let omega2 = match theory {
        BeamTheory::EulerBernoulli => p.ei * q.powi(4) / p.rho_a,
        BeamTheory::Timoshenko => {
            let kga = 1.0 / p.shear_flexibility;
            let a = p.rho_a * p.rho_i;
            let b = p.rho_a * (p.ei * q * q + kga) + p.rho_i * kga * q * q;
            let c = kga * p.ei * q.powi(4);
            // lower root without cancellation: Ω² = 2c / (b + sqrt(b² − 4ac))
            2.0 * c / (b + (b * b - 4.0 * a * c).sqrt())
        }
    };
    Ok(omega2.sqrt() / (2.0 * std::f64::consts::PI))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytic::reference;

    #[test]
    fn table3_pinned_pinned_frequencies() {
        let rail = reference::rail_60e1_vertical();
        let t = frequency(&rail, BeamTheory::Timoshenko, 0.65, 1).unwrap();
        let e = frequency(&rail, BeamTheory::EulerBernoulli, 0.65, 1).unwrap();
        // by hand: q = π/0.65, Ω² = EI q⁴/ρA = 5.783e7 → 1210.3 Hz
        assert!((e - 1210.3).abs() < 0.5, "{e}");
        // The pinned–pinned peak of 60E1 at 0.65 m, κ = 0.4: about 940 Hz
        assert!((t - 940.0).abs() < 10.0, "{t}");
        assert!(t < e);
    }

    #[test]
    fn timoshenko_tends_to_euler_for_slender_beams() {
        // shear and rotary inertia matter as (r/L)²: a bay 10× longer gives
        // almost the Euler value.
        let rail = reference::rail_60e1_vertical();
        let t = frequency(&rail, BeamTheory::Timoshenko, 6.5, 1).unwrap();
        let e = frequency(&rail, BeamTheory::EulerBernoulli, 6.5, 1).unwrap();
        assert!((t / e - 1.0).abs() < 0.005, "{t} {e}");
        // Rayleigh–Timoshenko first-order correction:
        // Ω_T/Ω_E ≈ 1 − ½ q² (I/A)(1 + E/κG)
        let q = std::f64::consts::PI / 6.5;
        let r2 = rail.second_moment / rail.area;
        let approx = 1.0
            - 0.5 * q * q * r2 * (1.0 + rail.young / (rail.shear_coefficient * rail.shear_modulus));
        assert!((t / e - approx).abs() < 1e-4, "{} vs {approx}", t / e);
    }

    #[test]
    fn zero_mode_is_refused() {
        let rail = reference::rail_60e1_vertical();
        assert!(frequency(&rail, BeamTheory::Timoshenko, 0.65, 0).is_err());
    }
}
