//! Passing frequencies and the local compliance of a beam element under a
//! point load: small closed forms the time-domain solver uses.
//!
//! ## Passing frequencies
//!
//! A wheel at speed `v` passes sleepers at `f_s = v / d` (the sleeper-
//! passing frequency, at which pad forces and the contact force oscillate on
//! nominal track, issue 5) and, on a rail of `n` elements per bay, element
//! nodes at `f_e = n v / d`.
//!
//! ## Local compliance under a point load
//!
//! A load at fraction `ξ` of an element of length `ℓ` (`a = ξℓ`,
//! `b = (1 − ξ)ℓ`) deflects the beam under it, beyond what the element's
//! nodal interpolation shows, by the deflection of the same element
//! **clamped at both nodes** (the exact solution is the interpolated field of
//! the nodal values plus this fixed-end field). Closed forms:
//!
//! ```text
//!   shear part   c_s = ξ(1 − ξ) ℓ / κGA          (a shear beam between fixed points)
//!   bending part c_b = ξ³(1 − ξ)³ ℓ³ / (3 EI)     (clamped–clamped Euler beam, a³b³/(3EIℓ³))
//! ```
//!
//! The exact Timoshenko value [`local_compliance`] condenses two exact
//! static Timoshenko elements (lengths `a`, `b`, `Φ = 12EI/κGA·len²`) onto the
//! load point:
//!
//! ```text
//!   K₀₀ = 12EI [1/((1+Φa)a³) + 1/((1+Φb)b³)]
//!   K₀₁ = 6EI [1/((1+Φb)b²) − 1/((1+Φa)a²)]
//!   K₁₁ = EI [(4+Φa)/((1+Φa)a) + (4+Φb)/((1+Φb)b)]
//!   c   = K₁₁ / (K₀₀K₁₁ − K₀₁²)
//! ```
//!
//! It equals `c_s + c_b` at mid-element and tends to `c_s` for short
//! elements (`Φ ≫ 1`, the rail's case: `Φ ≈ 48` for 0.65 m / 8) and to `c_b`
//! for long ones. The slope of the Timoshenko rail jumps by `P/κGA` under the
//! load, which no cubic interpolation between nodes reproduces: without
//! `c(ξ)` in series with the contact spring, a wheel sees the rail stiffen
//! and soften at the element-passing frequency.
//!
//! ## Ripple estimate
//!
//! [`element_passing_ripple`]: if neither wheel nor rail can follow at
//! `f_e` (high frequency), the contact deflection changes by `P·c(ξ)` and
//! the contact force by `k_c P c(ξ)`: a relative peak-to-peak ripple
//! `≈ k_c · c(½)` with `k_c = (3/2) C_H^{2/3} P^{1/3}` the linearised Hertz
//! stiffness ([`hertz_linear_stiffness`]). An estimate, an upper bound when
//! the rail's local receptance is negligible; it falls as `1/n` for short
//! elements.

use super::{AnalyticError, BeamSection, BeamTheory, check};

/// Sleeper-passing frequency `v / d`, Hz, for `speed` (m/s) and `spacing` (m).
pub fn sleeper_passing_frequency(speed: f64, spacing: f64) -> f64 {
    speed / spacing
}

/// Element-passing frequency `n v / d`, Hz.
pub fn element_passing_frequency(speed: f64, spacing: f64, elements_per_bay: usize) -> f64 {
    elements_per_bay as f64 * speed / spacing
}

/// Shear part of the local compliance, `ξ(1 − ξ) ℓ / κGA`, m/N.
pub fn local_shear_compliance(xi: f64, element_length: f64, shear_stiffness: f64) -> f64 {
    xi * (1.0 - xi) * element_length / shear_stiffness
}

/// Bending part of the local compliance (clamped–clamped Euler beam),
/// `ξ³(1 − ξ)³ ℓ³ / (3 EI)`, m/N.
pub fn local_bending_compliance(xi: f64, element_length: f64, bending_stiffness: f64) -> f64 {
    (xi * (1.0 - xi)).powi(3) * element_length.powi(3) / (3.0 * bending_stiffness)
}

/// The exact local compliance (m/N) of an element of `element_length` (m)
/// clamped at both nodes, under a load at fraction `xi` ∈ [0, 1]
/// (closed form of the module docs; 0 at the nodes).
pub fn local_compliance(
    section: &BeamSection,
    theory: BeamTheory,
    xi: f64,
    element_length: f64,
) -> Result<f64, AnalyticError> {
    section.validate()?;
    check(
        "xi",
        xi,
        (0.0..=1.0).contains(&xi),
        "fraction of the element, in [0, 1]",
    )?;
    check(
        "element_length",
        element_length,
        element_length > 0.0,
        "element length in m, finite and > 0",
    )?;
    if xi == 0.0 || xi == 1.0 {
        return Ok(0.0);
    }
    let p = section.props(theory);
    let ei = p.ei;
    let a = xi * element_length;
    let b = (1.0 - xi) * element_length;
    let phi = |l: f64| 12.0 * ei * p.shear_flexibility / (l * l);
    let (pa, pb) = (phi(a), phi(b));
    let k00 = 12.0 * ei * (1.0 / ((1.0 + pa) * a.powi(3)) + 1.0 / ((1.0 + pb) * b.powi(3)));
    let k01 = 6.0 * ei * (1.0 / ((1.0 + pb) * b * b) - 1.0 / ((1.0 + pa) * a * a));
    let k11 = ei * ((4.0 + pa) / ((1.0 + pa) * a) + (4.0 + pb) / ((1.0 + pb) * b));
    Ok(k11 / (k00 * k11 - k01 * k01))
}

/// Linearised Hertz contact stiffness `dF/dδ = (3/2) C_H^{2/3} F^{1/3}`, N/m,
/// for Hertz constant `hertz_constant` (N/m^1.5) at load `load` (N).
pub fn hertz_linear_stiffness(hertz_constant: f64, load: f64) -> f64 {
    1.5 * hertz_constant.powf(2.0 / 3.0) * load.powf(1.0 / 3.0)
}

/// Estimated relative peak-to-peak contact-force ripple at the
/// element-passing frequency when the local compliance is left out:
/// `k_c · c(½)` (module docs), for contact stiffness `contact_stiffness`
/// (N/m) and elements of `element_length` (m).
pub fn element_passing_ripple(
    contact_stiffness: f64,
    section: &BeamSection,
    element_length: f64,
) -> Result<f64, AnalyticError> {
    check(
        "contact_stiffness",
        contact_stiffness,
        contact_stiffness > 0.0,
        "contact stiffness in N/m, finite and > 0",
    )?;
    Ok(contact_stiffness * local_compliance(section, BeamTheory::Timoshenko, 0.5, element_length)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytic::reference;

    #[test]
    fn passing_frequencies() {
        // 161 km/h over 0.65 m sleepers: 68.8 Hz; 8 elements per bay: 550 Hz
        let v = 161.0 / 3.6;
        assert!((sleeper_passing_frequency(v, 0.65) - 68.80).abs() < 0.01);
        assert!((element_passing_frequency(v, 0.65, 8) - 550.4).abs() < 0.1);
    }

    #[test]
    fn exact_local_compliance_and_its_limits() {
        let rail = reference::rail_60e1_vertical();
        let ei = rail.bending_stiffness();
        let kga = rail.shear_stiffness();
        // mid-element: exactly the sum (symmetry: two guided cantilevers)
        for l in [0.02, 0.08, 0.65, 3.0] {
            let c = local_compliance(&rail, BeamTheory::Timoshenko, 0.5, l).unwrap();
            let sum = local_shear_compliance(0.5, l, kga) + local_bending_compliance(0.5, l, ei);
            assert!((c - sum).abs() < 1e-12 * sum, "{l}: {c} vs {sum}");
        }
        // Euler: the textbook clamped–clamped a³b³/(3EIL³) at any ξ
        for xi in [0.1, 0.3, 0.77] {
            let l = 0.65;
            let c = local_compliance(&rail, BeamTheory::EulerBernoulli, xi, l).unwrap();
            let (a, b) = (xi * l, (1.0 - xi) * l);
            let textbook = a.powi(3) * b.powi(3) / (3.0 * ei * l.powi(3));
            assert!((c - textbook).abs() < 1e-12 * textbook, "{xi}");
        }
        // short elements (Φ ≫ 1): the shear part is the whole story
        for xi in [0.1, 0.3, 0.5] {
            let l = 0.65 / 32.0;
            let c = local_compliance(&rail, BeamTheory::Timoshenko, xi, l).unwrap();
            let cs = local_shear_compliance(xi, l, kga);
            assert!((c / cs - 1.0).abs() < 2e-3, "{xi}: {c} vs {cs}");
        }
        assert_eq!(
            local_compliance(&rail, BeamTheory::Timoshenko, 0.0, 0.1).unwrap(),
            0.0
        );
        assert!(local_compliance(&rail, BeamTheory::Timoshenko, 1.5, 0.1).is_err());
    }

    #[test]
    fn ripple_falls_as_one_over_elements_per_bay() {
        let rail = reference::rail_60e1_vertical();
        let kc = hertz_linear_stiffness(9.6e10, 107.5e3);
        // (3/2)(9.6e10)^{2/3}(107.5e3)^{1/3} ≈ 1.50e9 N/m
        assert!((kc - 1.496e9).abs() < 0.01e9, "{kc}");
        let r32 = element_passing_ripple(kc, &rail, 0.65 / 32.0).unwrap();
        let r64 = element_passing_ripple(kc, &rail, 0.65 / 64.0).unwrap();
        assert!((r64 / r32 - 0.5).abs() < 0.01);
        // of the order of ±2 % at 32 elements per bay (without the compliance)
        assert!(r32 > 0.01 && r32 < 0.08, "{r32}");
    }
}
