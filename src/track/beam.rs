//! Rail beam elements: Timoshenko bending in two planes and Saint-Venant torsion.
//!
//! # Planar Timoshenko element
//!
//! Degrees of freedom `[w₁, ψ₁, w₂, ψ₂]`: the displacement `w` and the
//! cross-section rotation `ψ` at both ends. `ψ` is measured as a *slope*
//! (it equals `dw/dx` when shear deformation vanishes), in the plane of
//! bending; the shear strain is `γ = w' − ψ`. Strain energy
//!
//! ```text
//! U = ½ ∫ EI ψ'² dx + ½ ∫ κGA (w' − ψ)² dx
//! ```
//!
//! The interpolation is the "interdependent interpolation element" of
//! Friedman & Kosmatka (Computers & Structures 47, 1993): cubic `w`,
//! quadratic `ψ`, coupled through the shear parameter
//! `Φ = 12 EI / (κ G A L²)`. These shape functions solve the homogeneous
//! Timoshenko equations exactly, so the stiffness matrix is exact, nodal
//! displacements under nodal and consistently-distributed loads are exact,
//! and the same functions place a wheel between two nodes (seed section 4 a-b;
//! the rotational shape functions carry the element length `L`).
//!
//! ```text
//! K = EI / ((1+Φ) L³) · | 12    6L        −12   6L       |
//!                       | 6L   (4+Φ)L²    −6L  (2−Φ)L²   |
//!                       | −12  −6L         12  −6L       |
//!                       | 6L   (2−Φ)L²    −6L  (4+Φ)L²   |
//! ```
//!
//! The consistent mass `∫ (ρA NᵀN + ρI N_ψᵀN_ψ) dx` is integrated exactly by
//! 4-point Gauss quadrature (the integrands are polynomials of degree ≤ 6).
//!
//! A point force inside an element also deforms the element locally beyond
//! what the nodal interpolation shows (the slope jump `P/κGA` under the load
//! and the clamped-clamped bending). [`PlanarBeam::local_compliance`] gives
//! that extra flexibility exactly (the element split at the load point,
//! clamped at its nodes); the wheel-rail coupling adds it in series with the
//! contact spring so that a wheel does not see a fake stiffness ripple at the
//! element-passing frequency. No interpolation between the nodes can place
//! the slope jump under the load: without this compliance the contact force
//! ripples at v/(element length), by about ±2 % at 32 elements per bay, and
//! falls only as 1/(elements per bay) with refinement.
//!
//! # Torsion element
//!
//! Linear interpolation of the roll angle: `K = GJ/L [1 −1; −1 1]`,
//! `M = ρ I_p L / 6 [2 1; 1 2]` with `I_p` the polar second moment.
//!
//! # Internal forces
//!
//! Bending moment `M = EI ψ'` (positive in hogging for `w` downward) and
//! shear force `V = κGA (w' − ψ)`; [`PlanarBeam::end_moments`] recovers the
//! moment at both ends of an element from its nodal values (and a point
//! load inside it), not from a finite difference of displacements.

use nalgebra::{Matrix2, Matrix4, Vector4};

/// Section and material data of a beam in one bending plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanarBeam {
    /// Bending stiffness `EI`, N·m².
    pub ei: f64,
    /// Shear stiffness `κ G A`, N.
    pub kga: f64,
    /// Mass per length `ρ A`, kg/m.
    pub rho_a: f64,
    /// Rotary inertia per length `ρ I`, kg·m.
    pub rho_i: f64,
    /// Element length, m.
    pub length: f64,
}

const GAUSS4: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
];

impl PlanarBeam {
    /// Shear parameter `Φ = 12 EI / (κGA L²)`.
    pub fn phi(&self) -> f64 {
        12.0 * self.ei / (self.kga * self.length * self.length)
    }

    /// Displacement shape functions at `ξ = x/L ∈ [0, 1]`: `w(ξ) = N · [w₁, ψ₁, w₂, ψ₂]`.
    pub fn shape_w(&self, xi: f64) -> [f64; 4] {
        let (l, p) = (self.length, self.phi());
        let d = 1.0 + p;
        let (x2, x3) = (xi * xi, xi * xi * xi);
        [
            (2.0 * x3 - 3.0 * x2 - p * xi + 1.0 + p) / d,
            l * (x3 - (2.0 + p / 2.0) * x2 + (1.0 + p / 2.0) * xi) / d,
            -(2.0 * x3 - 3.0 * x2 - p * xi) / d,
            l * (x3 - (1.0 - p / 2.0) * x2 - (p / 2.0) * xi) / d,
        ]
    }

    /// Derivative of the displacement shape functions with respect to `x`.
    pub fn shape_w_dx(&self, xi: f64) -> [f64; 4] {
        let (l, p) = (self.length, self.phi());
        let d = 1.0 + p;
        let x2 = xi * xi;
        [
            (6.0 * x2 - 6.0 * xi - p) / (d * l),
            (3.0 * x2 - (4.0 + p) * xi + 1.0 + p / 2.0) / d,
            -(6.0 * x2 - 6.0 * xi - p) / (d * l),
            (3.0 * x2 - (2.0 - p) * xi - p / 2.0) / d,
        ]
    }

    /// Rotation shape functions: `ψ(ξ) = N_ψ · [w₁, ψ₁, w₂, ψ₂]`.
    pub fn shape_psi(&self, xi: f64) -> [f64; 4] {
        let (l, p) = (self.length, self.phi());
        let d = 1.0 + p;
        let x2 = xi * xi;
        [
            6.0 * (x2 - xi) / (d * l),
            (3.0 * x2 - (4.0 + p) * xi + 1.0 + p) / d,
            -6.0 * (x2 - xi) / (d * l),
            (3.0 * x2 - (2.0 - p) * xi) / d,
        ]
    }

    /// Derivative of the rotation shape functions with respect to `x` (curvature).
    pub fn shape_psi_dx(&self, xi: f64) -> [f64; 4] {
        let (l, p) = (self.length, self.phi());
        let d = 1.0 + p;
        [
            6.0 * (2.0 * xi - 1.0) / (d * l * l),
            (6.0 * xi - (4.0 + p)) / (d * l),
            -6.0 * (2.0 * xi - 1.0) / (d * l * l),
            (6.0 * xi - (2.0 - p)) / (d * l),
        ]
    }

    /// The exact element stiffness matrix.
    pub fn stiffness(&self) -> Matrix4<f64> {
        let (l, p) = (self.length, self.phi());
        let f = self.ei / ((1.0 + p) * l * l * l);
        let l2 = l * l;
        Matrix4::new(
            12.0,
            6.0 * l,
            -12.0,
            6.0 * l,
            6.0 * l,
            (4.0 + p) * l2,
            -6.0 * l,
            (2.0 - p) * l2,
            -12.0,
            -6.0 * l,
            12.0,
            -6.0 * l,
            6.0 * l,
            (2.0 - p) * l2,
            -6.0 * l,
            (4.0 + p) * l2,
        ) * f
    }

    /// The consistent mass matrix (translational and rotary inertia).
    pub fn mass(&self) -> Matrix4<f64> {
        let mut m = Matrix4::zeros();
        for (g, w) in GAUSS4 {
            let xi = 0.5 * (g + 1.0);
            let nw = Vector4::from(self.shape_w(xi));
            let np = Vector4::from(self.shape_psi(xi));
            m += (nw * nw.transpose() * self.rho_a + np * np.transpose() * self.rho_i)
                * (0.5 * w * self.length);
        }
        m
    }

    /// Consistent nodal loads `∫ N q dx` of a uniform load `q` (N/m along `+w`).
    pub fn uniform_load(&self, q: f64) -> [f64; 4] {
        let mut f = [0.0; 4];
        for (g, w) in GAUSS4 {
            let n = self.shape_w(0.5 * (g + 1.0));
            for k in 0..4 {
                f[k] += q * n[k] * 0.5 * w * self.length;
            }
        }
        f
    }

    /// The element stiffness computed from the strain energy of the shape
    /// functions (for tests: it must equal [`Self::stiffness`]).
    pub fn stiffness_from_energy(&self) -> Matrix4<f64> {
        let mut k = Matrix4::zeros();
        for (g, w) in GAUSS4 {
            let xi = 0.5 * (g + 1.0);
            let b = Vector4::from(self.shape_psi_dx(xi));
            let dw = Vector4::from(self.shape_w_dx(xi));
            let np = Vector4::from(self.shape_psi(xi));
            let gam = dw - np;
            k += (b * b.transpose() * self.ei + gam * gam.transpose() * self.kga)
                * (0.5 * w * self.length);
        }
        k
    }

    /// Extra flexibility (m/N) at a point force applied at `ξ` inside the
    /// element, beyond the nodal interpolation: the deflection under the
    /// load of the element clamped at both nodes, computed exactly by
    /// splitting it at the load point into two exact Timoshenko elements.
    /// Zero at the nodes.
    pub fn local_compliance(&self, xi: f64) -> f64 {
        if xi <= 1e-9 || xi >= 1.0 - 1e-9 {
            return 0.0;
        }
        let left = PlanarBeam {
            length: xi * self.length,
            ..*self
        }
        .stiffness();
        let right = PlanarBeam {
            length: (1.0 - xi) * self.length,
            ..*self
        }
        .stiffness();
        // The split node is node 2 of `left` and node 1 of `right`.
        let k = Matrix2::new(
            left[(2, 2)] + right[(0, 0)],
            left[(2, 3)] + right[(0, 1)],
            left[(3, 2)] + right[(1, 0)],
            left[(3, 3)] + right[(1, 1)],
        );
        let inv = k
            .try_inverse()
            .expect("a clamped Timoshenko segment is stiff");
        inv[(0, 0)]
    }

    /// Bending moments `M = EI ψ'` at both ends (ξ = 0 and 1) of an element
    /// with nodal values `u = [w₁, ψ₁, w₂, ψ₂]` and, optionally, a point force
    /// `p` (N, along `+w`) at `ξ_p` inside it, from the element's end forces
    /// (`K u − f_eq`) so that the result is exact for the load.
    ///
    /// Sign: the moment acting on the cross-section from the material on its
    /// right, positive when `ψ' > 0` (hogging for `w` downward). The end
    /// forces of the element are `F = K u − N(ξ_p)ᵀ p`; the internal moment is
    /// `M(0) = −F[1]` and `M(L) = F[3]`.
    pub fn end_moments(&self, u: &[f64; 4], point: Option<(f64, f64)>) -> (f64, f64) {
        let mut f = self.stiffness() * Vector4::from(*u);
        if let Some((xi, p)) = point {
            f -= Vector4::from(self.shape_w(xi)) * p;
        }
        (-f[1], f[3])
    }
}

/// Saint-Venant torsion element with linear roll interpolation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorsionBeam {
    /// Torsional stiffness `G J`, N·m².
    pub gj: f64,
    /// Roll inertia per length `ρ I_p`, kg·m.
    pub rho_ip: f64,
    /// Element length, m.
    pub length: f64,
}

impl TorsionBeam {
    /// Stiffness matrix for `[φ₁, φ₂]`.
    pub fn stiffness(&self) -> Matrix2<f64> {
        let k = self.gj / self.length;
        Matrix2::new(k, -k, -k, k)
    }
    /// Consistent mass matrix for `[φ₁, φ₂]`.
    pub fn mass(&self) -> Matrix2<f64> {
        let m = self.rho_ip * self.length / 6.0;
        Matrix2::new(2.0 * m, m, m, 2.0 * m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// 60E1 in vertical bending.
    fn rail(length: f64) -> PlanarBeam {
        let e = 210e9;
        let g = e / (2.0 * 1.288);
        let rho = 60.2 / 7670e-6;
        PlanarBeam {
            ei: e * 3038e-8,
            kga: 0.4 * g * 7670e-6,
            rho_a: 60.2,
            rho_i: rho * 3038e-8,
            length,
        }
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * (a.abs().max(b.abs()).max(1e-300))
    }

    /// A beam of element length `l` and shear parameter `phi` (κGA set from
    /// it, `Φ = 12 EI / (κGA L²)`), bending stiffness `ei`, mass per length
    /// `rho_a` and radius of gyration `r` (`ρI = ρA r²`).
    fn beam_with(l: f64, phi: f64, ei: f64, rho_a: f64, r: f64) -> PlanarBeam {
        PlanarBeam {
            ei,
            kga: 12.0 * ei / (phi * l * l),
            rho_a,
            rho_i: rho_a * r * r,
            length: l,
        }
    }

    prop_compose! {
        /// Elements from 1 cm to 2 m; Φ from 1e-4 (slender, Euler–Bernoulli)
        /// to 1e3 (shear dominated; a 60E1 rail with 12 elements per bay has
        /// Φ ≈ 100); EI from 1e4 to 1e8 N·m²; ρA from 1 to 200 kg/m with a
        /// radius of gyration from 1 to 20 cm.
        fn any_beam()(
            l in 0.01f64..2.0,
            log_phi in -4.0f64..3.0,
            log_ei in 4.0f64..8.0,
            rho_a in 1.0f64..200.0,
            r in 0.01f64..0.2,
        ) -> PlanarBeam {
            beam_with(l, 10f64.powf(log_phi), 10f64.powf(log_ei), rho_a, r)
        }
    }

    /// Rigid translation `w = 1` as nodal values.
    fn translation() -> Vector4<f64> {
        Vector4::new(1.0, 0.0, 1.0, 0.0)
    }

    /// Rigid rotation `w = x`, `ψ = 1` as nodal values (ψ is a slope).
    fn rotation(l: f64) -> Vector4<f64> {
        Vector4::new(0.0, 1.0, l, 1.0)
    }

    fn dot(n: [f64; 4], u: &Vector4<f64>) -> f64 {
        Vector4::from(n).dot(u)
    }

    /// `|Σ n_k u_k − expected|` within `tol` of the sum of the terms' sizes.
    fn interpolates(n: [f64; 4], u: &Vector4<f64>, expected: f64, tol: f64) -> bool {
        let scale: f64 = n.iter().zip(u.iter()).map(|(a, b)| (a * b).abs()).sum();
        (dot(n, u) - expected).abs() <= tol * (scale + expected.abs()).max(1e-300)
    }

    proptest! {
        /// Partition of unity: the displacement shape functions of the two
        /// nodal displacements sum to one and their derivatives to zero; a
        /// translation carries no section rotation (ψ = 0, ψ' = 0).
        #[test]
        fn shape_functions_are_a_partition_of_unity(b in any_beam(), xi in 0.0f64..=1.0) {
            let t = translation();
            prop_assert!(interpolates(b.shape_w(xi), &t, 1.0, 1e-13), "{:?}", b.shape_w(xi));
            prop_assert!(interpolates(b.shape_w_dx(xi), &t, 0.0, 1e-13), "{:?}", b.shape_w_dx(xi));
            prop_assert!(interpolates(b.shape_psi(xi), &t, 0.0, 1e-13), "{:?}", b.shape_psi(xi));
            prop_assert!(
                interpolates(b.shape_psi_dx(xi), &t, 0.0, 1e-13),
                "{:?}",
                b.shape_psi_dx(xi)
            );
        }

        /// The rigid rotation consistent with the element's kinematics
        /// (`w = x`, `ψ = w' = 1`, no shear) is interpolated exactly.
        #[test]
        fn shape_functions_reproduce_a_rigid_rotation(b in any_beam(), xi in 0.0f64..=1.0) {
            let r = rotation(b.length);
            prop_assert!(interpolates(b.shape_w(xi), &r, xi * b.length, 1e-13));
            prop_assert!(interpolates(b.shape_w_dx(xi), &r, 1.0, 1e-13));
            prop_assert!(interpolates(b.shape_psi(xi), &r, 1.0, 1e-13));
            prop_assert!(interpolates(b.shape_psi_dx(xi), &r, 0.0, 1e-13));
        }

        /// Each shape function is 1 at its own nodal value and 0 at the
        /// other three.
        #[test]
        fn shape_functions_take_their_nodal_values(b in any_beam()) {
            let unit = |k: usize| {
                let mut e = [0.0; 4];
                e[k] = 1.0;
                e
            };
            let near = |n: [f64; 4], e: [f64; 4]| n.iter().zip(e).all(|(a, b)| (a - b).abs() < 1e-12);
            prop_assert!(near(b.shape_w(0.0), unit(0)), "{:?}", b.shape_w(0.0));
            prop_assert!(near(b.shape_w(1.0), unit(2)), "{:?}", b.shape_w(1.0));
            prop_assert!(near(b.shape_psi(0.0), unit(1)), "{:?}", b.shape_psi(0.0));
            prop_assert!(near(b.shape_psi(1.0), unit(3)), "{:?}", b.shape_psi(1.0));
        }

        /// The shape functions solve the homogeneous Timoshenko equations:
        /// the shear strain `w' − ψ` is constant along the element and
        /// `κGA (w' − ψ) = −EI ψ''` (the variation of U with respect to ψ).
        #[test]
        fn shape_functions_solve_timoshenko_equations(b in any_beam(), xi in 0.0f64..=1.0) {
            for j in 0..4 {
                let s = |x: f64| b.shape_w_dx(x)[j] - b.shape_psi(x)[j];
                let size = |x: f64| b.shape_w_dx(x)[j].abs() + b.shape_psi(x)[j].abs();
                prop_assert!(
                    (s(xi) - s(0.0)).abs() <= 1e-12 * (size(xi) + size(0.0)),
                    "shear strain of N{j} varies: {} at 0, {} at {xi}", s(0.0), s(xi)
                );
                // ψ is quadratic: ψ'' is the constant slope of ψ'.
                let psi_dd = (b.shape_psi_dx(1.0)[j] - b.shape_psi_dx(0.0)[j]) / b.length;
                prop_assert!(
                    close(b.kga * s(0.0), -b.ei * psi_dd, 1e-9),
                    "N{j}: κGA γ {} vs −EI ψ'' {}", b.kga * s(0.0), -b.ei * psi_dd
                );
            }
        }

        /// The stiffness matrix is symmetric and equals the strain energy
        /// of the shape functions (so it is exact); rigid translation and
        /// rotation carry no strain energy (`K u = 0`).
        #[test]
        fn stiffness_is_symmetric_exact_and_free_of_rigid_body_energy(b in any_beam()) {
            let k = b.stiffness();
            let ke = b.stiffness_from_energy();
            let size = k.abs().max();
            prop_assert!((k - k.transpose()).abs().max() <= 1e-15 * size);
            prop_assert!((ke - ke.transpose()).abs().max() <= 1e-12 * size);
            prop_assert!((k - ke).abs().max() <= 1e-9 * size, "K {k} vs energy {ke}");
            for u in [translation(), rotation(b.length)] {
                let f = k * u;
                prop_assert!(f.norm() <= 1e-12 * size * u.norm(), "K u = {f}");
                prop_assert!((u.transpose() * ke * u)[0].abs() <= 1e-9 * size * u.norm_squared());
            }
        }

        /// The mass matrix is symmetric and positive definite, and gives the
        /// exact kinetic energy of the rigid motions: `tᵀMt = ρA L`,
        /// `tᵀMr = ρA L²/2`, `rᵀMr = ρA L³/3 + ρI L`.
        #[test]
        fn mass_is_symmetric_positive_definite_and_exact_for_rigid_motions(b in any_beam()) {
            let m = b.mass();
            prop_assert!((m - m.transpose()).abs().max() <= 1e-15 * m.abs().max());
            prop_assert!(m.cholesky().is_some(), "not positive definite: {m}");
            let (t, r, l) = (translation(), rotation(b.length), b.length);
            let e = |u: &Vector4<f64>, v: &Vector4<f64>| (u.transpose() * m * v)[0];
            prop_assert!(close(e(&t, &t), b.rho_a * l, 1e-12));
            prop_assert!(close(e(&t, &r), b.rho_a * l * l / 2.0, 1e-12));
            prop_assert!(close(e(&r, &r), b.rho_a * l.powi(3) / 3.0 + b.rho_i * l, 1e-12));
        }

        /// Consistent loads of a uniform load do the exact work of the load
        /// on the rigid motions: `Σ f·t = qL`, `Σ f·r = qL²/2`.
        #[test]
        fn uniform_load_is_consistent(b in any_beam(), q in -1e5f64..1e5) {
            let f = Vector4::from(b.uniform_load(q));
            let l = b.length;
            prop_assert!((f.dot(&translation()) - q * l).abs() <= 1e-12 * (q * l).abs());
            prop_assert!((f.dot(&rotation(l)) - q * l * l / 2.0).abs() <= 1e-12 * (q * l * l).abs());
        }

        /// One element clamped at node 1 with a tip load P: the tip
        /// deflection is exact, `δ = PL³/3EI + PL/κGA`, and the end moments
        /// are `M(0) = PL`, `M(L) = 0`.
        #[test]
        fn cantilever_is_exact(b in any_beam()) {
            let k = b.stiffness();
            let kff = Matrix2::new(k[(2, 2)], k[(2, 3)], k[(3, 2)], k[(3, 3)]);
            let p = 1.0e5;
            let u = kff.try_inverse().unwrap() * nalgebra::Vector2::new(p, 0.0);
            let l = b.length;
            let exact = p * l.powi(3) / (3.0 * b.ei) + p * l / b.kga;
            prop_assert!(close(u[0], exact, 1e-9), "{} vs {exact}", u[0]);
            let (m0, m1) = b.end_moments(&[0.0, 0.0, u[0], u[1]], None);
            prop_assert!(close(m0, p * l, 1e-9), "{m0}");
            prop_assert!(m1.abs() <= 1e-9 * p * l, "{m1}");
        }

        /// A simply supported element (w₁ = w₂ = 0, ψ free) under a point
        /// load anywhere has no moment at its ends once the load inside it
        /// is accounted for.
        #[test]
        fn simply_supported_end_moments_vanish(b in any_beam(), xi_p in 0.0f64..=1.0) {
            let p = 1.0e5;
            let k = b.stiffness();
            let f = Vector4::from(b.shape_w(xi_p)) * p;
            let krr = Matrix2::new(k[(1, 1)], k[(1, 3)], k[(3, 1)], k[(3, 3)]);
            let psi = krr.try_inverse().unwrap() * nalgebra::Vector2::new(f[1], f[3]);
            let (m0, m1) = b.end_moments(&[0.0, psi[0], 0.0, psi[1]], Some((xi_p, p)));
            let l = b.length;
            prop_assert!(m0.abs() <= 1e-9 * p * l && m1.abs() <= 1e-9 * p * l, "{m0} {m1}");
        }

        /// The local compliance of a point load inside the element is zero
        /// at the nodes, positive inside, the same at ξ and 1 − ξ, and at
        /// midspan that of a clamped-clamped Timoshenko beam,
        /// `L³/(192 EI) + L/(4 κGA)` (each half a guided cantilever).
        #[test]
        fn local_compliance_is_symmetric_and_exact_at_midspan(b in any_beam(), xi in 0.01f64..0.99) {
            let l = b.length;
            prop_assert_eq!(b.local_compliance(0.0), 0.0);
            prop_assert_eq!(b.local_compliance(1.0), 0.0);
            let c = b.local_compliance(xi);
            prop_assert!(c > 0.0, "{c}");
            prop_assert!(close(c, b.local_compliance(1.0 - xi), 1e-9));
            let exact = l.powi(3) / (192.0 * b.ei) + l / (4.0 * b.kga);
            prop_assert!(close(b.local_compliance(0.5), exact, 1e-9));
        }

        /// The torsion element: symmetric, a rigid roll carries no energy,
        /// the mass is positive definite and sums to the element's roll inertia.
        #[test]
        fn torsion_element_invariants(
            gj in 1e3f64..1e7,
            rho_ip in 0.01f64..10.0,
            length in 0.01f64..2.0,
        ) {
            let t = TorsionBeam { gj, rho_ip, length };
            let k = t.stiffness();
            prop_assert!(k == k.transpose());
            prop_assert!((k * nalgebra::Vector2::new(1.0, 1.0)).norm() <= 1e-15 * k.abs().max());
            let m = t.mass();
            prop_assert!(m == m.transpose() && m.cholesky().is_some());
            prop_assert!(close(m.sum(), rho_ip * length, 1e-14));
        }
    }

    #[test]
    fn local_compliance_matches_clamped_clamped_beam() {
        // Euler-Bernoulli + shear for a clamped-clamped beam with a load at a
        // from one end (b = L - a): δ = P a³ b³ / (3 EI L³) + P a b / (κGA L)
        // holds exactly for the Timoshenko beam at midspan.
        let b = rail(0.65 / 8.0);
        let l = b.length;
        let (a, bb) = (0.5 * l, 0.5 * l);
        let exact = a.powi(3) * bb.powi(3) / (3.0 * b.ei * l.powi(3)) + a * bb / (b.kga * l);
        assert!(
            close(b.local_compliance(0.5), exact, 1e-9),
            "{} {exact}",
            b.local_compliance(0.5)
        );
        assert_eq!(b.local_compliance(0.0), 0.0);
        // Symmetric about the middle, largest there.
        assert!(close(
            b.local_compliance(0.3),
            b.local_compliance(0.7),
            1e-10
        ));
        assert!(b.local_compliance(0.3) < b.local_compliance(0.5));
        // Dominated by shear for a short element: ξ(1-ξ)L/κGA.
        let shear = 0.3 * 0.7 * l / b.kga;
        assert!(close(b.local_compliance(0.3), shear, 0.02));
    }
}
