//! Static infinite beam on equally spaced elastic point supports, solved
//! exactly: the reference for "1.02 mm rail deflection, 47 kN pad force".
//!
//! Supports (rail seats) at `x_j = j·d` for every integer `j`, each a
//! vertical spring `k_s = k_p k_b / (k_p + k_b)` (pad and ballast in series,
//! [`DiscreteSupport::static_stiffness`]) and optionally a rotational spring
//! `k_r` on the section rotation. Point loads anywhere.
//!
//! ## Method 1: direct stiffness with exact elements ([`DiscreteTrack`])
//!
//! Nodes at every support and every load; between nodes the beam carries no
//! load, so the static Timoshenko element
//! ([`crate::analytic::dynamic_stiffness::static_stiffness`], `Φ = 12EI/κGA ℓ²`)
//! is exact, and so is the field inside an element:
//!
//! ```text
//!   Q = Q₀,  M = M₀ − Q₀ ξ,  ψ = ψ₀ + (M₀ξ − Q₀ξ²/2)/EI,
//!   w = w₀ + ψ₀ ξ + (M₀ξ²/2 − Q₀ξ³/6)/EI + Q₀ ξ/κGA
//! ```
//!
//! The infinite beam is truncated `margin_bays` beyond the outermost loads
//! with free ends; the error of the truncation decays as
//! `e^{−margin·d/L}` (`L` the characteristic length, seed eq. 1): the default
//! margin, `max(40, 30 L/d)` bays, puts it below 1e-12, and doubling it changes
//! nothing (a test). The block-tridiagonal system (2×2 blocks) is solved by
//! block elimination, `O(nodes)`.
//!
//! ## Method 2: Fourier–Bloch series ([`bloch_support_deflections`])
//!
//! Independent of method 1, for one load `P` over support 0 and no
//! rotational springs: the infinite free beam's flexibility between support
//! points, sampled by Poisson summation of its wavenumber flexibility
//! `H(ξ) = 1/(EI ξ⁴) + 1/(κGA ξ²)`, is, in the Bloch wavenumber `q`
//! (`z = q/2`),
//!
//! ```text
//!   Ĉ(q) = (1/d) Σ_m H((q + 2πm)/d)
//!        = d³ (2cos²z + 1) / (48 EI sin⁴z) + d / (4 κGA sin²z)
//!   (Σ_m (z+πm)⁻² = csc²z,  Σ_m (z+πm)⁻⁴ = (2csc²z cot²z + csc⁴z)/3)
//!
//!   ŵ(q) = P / (1/Ĉ(q) + k_s),      w_n = (1/2π) ∫_{−π}^{π} ŵ(q) cos(nq) dq
//! ```
//!
//! `w_n` is the rail deflection over support `n`; the support (pad) force is
//! `k_s w_n`. The integrand is smooth and periodic, so the trapezoidal rule
//! converges exponentially.

use super::{
    AnalyticError, BeamProps, BeamResponse, BeamSection, BeamTheory, DiscreteSupport, PointLoad,
    characteristic_length, check, dynamic_stiffness::static_stiffness_props,
    linalg::solve_block_tridiagonal,
};
use nalgebra::{Matrix2, Vector2, Vector4};

/// An infinite rail on equally spaced elastic supports, statics.
#[derive(Clone, Debug, PartialEq)]
pub struct DiscreteTrack {
    props: BeamProps,
    support: DiscreteSupport,
    margin_bays: usize,
}

/// The static state at one support (rail seat).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SupportResult {
    /// Support index `j` (position `j·d`).
    pub index: i64,
    /// Position `j·d`, m.
    pub position: f64,
    /// Rail deflection over the support, m (down positive).
    pub rail_deflection: f64,
    /// Pad force = ballast force (statics), N, compression positive.
    pub pad_force: f64,
    /// Moment carried by the rotational pad spring, N·m (`k_r ψ`).
    pub pad_moment: f64,
    /// Sleeper displacement `pad_force / k_b`, m (down positive).
    pub sleeper_displacement: f64,
}

/// The solution of [`DiscreteTrack::solve`].
#[derive(Clone, Debug, PartialEq)]
pub struct DiscreteSolution {
    props: BeamProps,
    /// Node positions (supports and loads), ascending, m.
    xs: Vec<f64>,
    /// Nodal `(w, ψ)`.
    u: Vec<Vector2<f64>>,
    /// Every support of the modelled stretch, ascending.
    pub supports: Vec<SupportResult>,
}

impl DiscreteTrack {
    /// A rail of `section` (`theory`) on supports `support`; the rotational
    /// pad spring is used if `support.pad_rotational_k > 0`.
    pub fn new(
        section: &BeamSection,
        theory: BeamTheory,
        support: &DiscreteSupport,
    ) -> Result<Self, AnalyticError> {
        section.validate()?;
        support.validate()?;
        let l = characteristic_length(section.bending_stiffness(), support.foundation_modulus());
        let margin_bays = (30.0 * l / support.spacing).ceil().max(40.0) as usize;
        Ok(DiscreteTrack {
            props: section.props(theory),
            support: *support,
            margin_bays,
        })
    }

    /// Sets the number of bays modelled beyond the outermost loads on each
    /// side (≥ 2; the default is `max(40, 30 L/d)`).
    pub fn with_margin_bays(mut self, margin_bays: usize) -> Result<Self, AnalyticError> {
        check(
            "margin_bays",
            margin_bays as f64,
            margin_bays >= 2,
            "bays beyond the outermost loads, ≥ 2",
        )?;
        self.margin_bays = margin_bays;
        Ok(self)
    }

    /// The bays modelled beyond the outermost loads on each side.
    pub fn margin_bays(&self) -> usize {
        self.margin_bays
    }

    /// Solves for `loads` (at least one; positions finite).
    pub fn solve(&self, loads: &[PointLoad]) -> Result<DiscreteSolution, AnalyticError> {
        if loads.is_empty() {
            return Err(AnalyticError::InvalidParameter {
                name: "loads",
                value: 0.0,
                allowed: "at least one point load",
            });
        }
        for l in loads {
            check("load position", l.position, true, "finite position in m")?;
            check("load force", l.force, true, "finite force in N")?;
        }
        let d = self.support.spacing;
        let lo = loads
            .iter()
            .map(|l| l.position)
            .fold(f64::INFINITY, f64::min);
        let hi = loads
            .iter()
            .map(|l| l.position)
            .fold(f64::NEG_INFINITY, f64::max);
        let m = self.margin_bays as i64;
        let j_lo = (lo / d).floor() as i64 - m;
        let j_hi = (hi / d).ceil() as i64 + m;
        let tol = 1e-9 * d;

        // nodes: supports and loads, merged when within tol
        let mut xs: Vec<f64> = (j_lo..=j_hi).map(|j| j as f64 * d).collect();
        for l in loads {
            if !xs.iter().any(|x| (x - l.position).abs() <= tol) {
                xs.push(l.position);
            }
        }
        xs.sort_by(f64::total_cmp);
        let n = xs.len();
        let mut diag = vec![Matrix2::zeros(); n];
        let mut lower = vec![Matrix2::zeros(); n];
        let mut upper = vec![Matrix2::zeros(); n];
        let mut rhs = vec![Vector2::zeros(); n];
        for i in 0..n - 1 {
            let ke = static_stiffness_props(&self.props, xs[i + 1] - xs[i]);
            diag[i] += ke.fixed_view::<2, 2>(0, 0);
            diag[i + 1] += ke.fixed_view::<2, 2>(2, 2);
            upper[i] = ke.fixed_view::<2, 2>(0, 2).into_owned();
            lower[i + 1] = ke.fixed_view::<2, 2>(2, 0).into_owned();
        }
        let ks = self.support.static_stiffness();
        let kr = self.support.pad_rotational_k;
        let is_support = |x: f64| ((x / d).round() * d - x).abs() <= tol;
        for i in 0..n {
            if is_support(xs[i]) {
                diag[i][(0, 0)] += ks;
                diag[i][(1, 1)] += kr;
            }
        }
        for l in loads {
            let i = xs
                .iter()
                .position(|x| (x - l.position).abs() <= tol)
                .expect("every load has a node");
            rhs[i][0] += l.force;
        }
        let u = solve_block_tridiagonal(&diag, &lower, &upper, &rhs)?;
        let supports = xs
            .iter()
            .zip(&u)
            .filter(|(x, _)| is_support(**x))
            .map(|(&x, ui)| {
                let pad_force = ks * ui[0];
                SupportResult {
                    index: (x / d).round() as i64,
                    position: x,
                    rail_deflection: ui[0],
                    pad_force,
                    pad_moment: kr * ui[1],
                    sleeper_displacement: pad_force / self.support.ballast_k,
                }
            })
            .collect();
        Ok(DiscreteSolution {
            props: self.props,
            xs,
            u,
            supports,
        })
    }
}

impl DiscreteSolution {
    /// The support with index `j`, if modelled.
    pub fn support(&self, index: i64) -> Option<&SupportResult> {
        self.supports.iter().find(|s| s.index == index)
    }

    /// The exact rail response at `x` (m). At a load the shear force is the
    /// value just to the right. Outside the modelled stretch (more than
    /// `margin_bays` beyond the loads, where the infinite beam's response is
    /// below 1e-12 of the peak by default) the response is zero.
    pub fn response(&self, x: f64) -> BeamResponse {
        let n = self.xs.len();
        if !(x >= self.xs[0] && x <= self.xs[n - 1]) {
            return BeamResponse::default();
        }
        let i = match self.xs.partition_point(|&xi| xi <= x) {
            0 => 0,
            p => (p - 1).min(n - 2),
        };
        let l = self.xs[i + 1] - self.xs[i];
        let ke = static_stiffness_props(&self.props, l);
        let ue = Vector4::new(
            self.u[i][0],
            self.u[i][1],
            self.u[i + 1][0],
            self.u[i + 1][1],
        );
        let f = ke * ue;
        // internal forces just right of the element's first node
        let q0 = -f[0];
        let m0 = -f[1];
        let xi = x - self.xs[i];
        let ei = self.props.ei;
        let m_int = m0 - q0 * xi;
        let psi = self.u[i][1] + (m0 * xi - q0 * xi * xi / 2.0) / ei;
        let w = self.u[i][0]
            + self.u[i][1] * xi
            + (m0 * xi * xi / 2.0 - q0 * xi.powi(3) / 6.0) / ei
            + q0 * xi * self.props.shear_flexibility;
        BeamResponse {
            deflection: w,
            rotation: psi,
            moment: -m_int,
            shear_force: q0,
        }
    }

    /// The response at each of `xs`, as `(x, response)`.
    pub fn profile(&self, xs: &[f64]) -> Vec<(f64, BeamResponse)> {
        xs.iter().map(|&x| (x, self.response(x))).collect()
    }

    /// The largest rail deflection at the nodes (supports and loads), m.
    pub fn max_node_deflection(&self) -> f64 {
        self.u
            .iter()
            .map(|u| u[0])
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

/// Rail deflections `w_0 … w_{count−1}` (m) over supports `0 … count−1` of
/// an infinite rail on vertical point supports (no rotational springs)
/// under a single force `force` (N) over support 0, by the Fourier–Bloch
/// series of the module docs (independent of [`DiscreteTrack`]).
pub fn bloch_support_deflections(
    section: &BeamSection,
    theory: BeamTheory,
    support: &DiscreteSupport,
    force: f64,
    count: usize,
) -> Result<Vec<f64>, AnalyticError> {
    section.validate()?;
    support.validate()?;
    let p = section.props(theory);
    let d = support.spacing;
    let ks = support.static_stiffness();
    const N: usize = 2048;
    let w_hat: Vec<f64> = (0..N)
        .map(|j| {
            let q = 2.0 * std::f64::consts::PI * j as f64 / N as f64;
            let (s, c) = (q / 2.0).sin_cos();
            let s2 = s * s;
            let inv_c = s2 * s2
                / (d.powi(3) * (2.0 * c * c + 1.0) / (48.0 * p.ei)
                    + d * p.shear_flexibility * s2 / 4.0);
            force / (inv_c + ks)
        })
        .collect();
    Ok((0..count)
        .map(|n| {
            w_hat
                .iter()
                .enumerate()
                .map(|(j, w)| w * (2.0 * std::f64::consts::PI * (n * j) as f64 / N as f64).cos())
                .sum::<f64>()
                / N as f64
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytic::{reference, winkler::WinklerBeam};

    fn table3(ballast: f64) -> (BeamSection, DiscreteSupport) {
        (
            reference::rail_60e1_vertical(),
            reference::table3_vertical_support(ballast).unwrap(),
        )
    }

    #[test]
    fn direct_solve_matches_the_bloch_series() {
        for theory in [BeamTheory::Timoshenko, BeamTheory::EulerBernoulli] {
            for kb in [30e6, 60e6, 100e6] {
                let (rail, sup) = table3(kb);
                let sol = DiscreteTrack::new(&rail, theory, &sup)
                    .unwrap()
                    .solve(&[PointLoad::new(0.0, 107.5e3)])
                    .unwrap();
                let bloch = bloch_support_deflections(&rail, theory, &sup, 107.5e3, 6).unwrap();
                for (n, wb) in bloch.iter().enumerate() {
                    let w = sol.support(n as i64).unwrap().rail_deflection;
                    assert!(
                        (w - wb).abs() < 1e-9 * bloch[0],
                        "{theory:?} {kb} n={n}: {w} vs {wb}"
                    );
                    let wm = sol.support(-(n as i64)).unwrap().rail_deflection;
                    assert!((w - wm).abs() < 1e-12 * bloch[0], "symmetry");
                }
            }
        }
    }

    #[test]
    fn support_forces_balance_the_loads() {
        let (rail, sup) = table3(60e6);
        let loads = [PointLoad::new(0.2, 107.5e3), PointLoad::new(2.5, 90e3)];
        let sol = DiscreteTrack::new(&rail, BeamTheory::Timoshenko, &sup)
            .unwrap()
            .solve(&loads)
            .unwrap();
        let total: f64 = sol.supports.iter().map(|s| s.pad_force).sum();
        assert!((total - 197.5e3).abs() < 1e-6 * 197.5e3, "{total}");
        // and the moment about x = 0
        let moment: f64 = sol.supports.iter().map(|s| s.pad_force * s.position).sum();
        let expect = 0.2 * 107.5e3 + 2.5 * 90e3;
        assert!((moment - expect).abs() < 1e-6 * expect, "{moment}");
    }

    #[test]
    fn truncation_is_negligible_and_superposition_holds() {
        let (rail, sup) = table3(60e6);
        let t = DiscreteTrack::new(&rail, BeamTheory::Timoshenko, &sup).unwrap();
        let m = t.margin_bays();
        let t2 = t.clone().with_margin_bays(2 * m).unwrap();
        let loads = [PointLoad::new(0.325, 107.5e3)];
        let a = t.solve(&loads).unwrap();
        let b = t2.solve(&loads).unwrap();
        for x in [0.0, 0.325, 0.65, 2.0] {
            let (ra, rb) = (a.response(x), b.response(x));
            assert!((ra.deflection - rb.deflection).abs() < 1e-12 * 1e-3);
            assert!((ra.moment - rb.moment).abs() < 1e-12 * 1e4);
        }
        // two loads = sum of the single-load solutions
        let l1 = PointLoad::new(0.1, 50e3);
        let l2 = PointLoad::new(3.3, 70e3);
        let both = t.solve(&[l1, l2]).unwrap();
        let s1 = t.solve(&[l1]).unwrap();
        let s2 = t.solve(&[l2]).unwrap();
        for x in [-1.0, 0.1, 1.7, 3.3, 4.0] {
            let sum = s1.response(x).deflection + s2.response(x).deflection;
            assert!(
                (both.response(x).deflection - sum).abs() < 1e-9 * 1e-3,
                "{x}"
            );
        }
    }

    #[test]
    fn field_inside_elements_is_continuous_and_consistent() {
        let (rail, sup) = table3(60e6);
        let sol = DiscreteTrack::new(&rail, BeamTheory::Timoshenko, &sup)
            .unwrap()
            .solve(&[PointLoad::new(0.2, 107.5e3)])
            .unwrap();
        let h = 1e-9;
        for x in [0.0, 0.2, 0.65, 1.3] {
            let l = sol.response(x - h);
            let r = sol.response(x + h);
            assert!((l.deflection - r.deflection).abs() < 1e-11, "w at {x}");
            assert!((l.rotation - r.rotation).abs() < 1e-10, "ψ at {x}");
            assert!((l.moment - r.moment).abs() < 1e-3, "M at {x}");
        }
        // shear jumps by the load under it, and by the pad force over a support
        let jump = sol.response(0.2 + h).shear_force - sol.response(0.2 - h).shear_force;
        assert!((jump + 107.5e3).abs() < 1.0, "{jump}");
        let f0 = sol.support(0).unwrap().pad_force;
        let jump0 = sol.response(h).shear_force - sol.response(-h).shear_force;
        assert!((jump0 - f0).abs() < 1.0, "{jump0} vs {f0}");
        // V = dM/dx inside a bay
        let x = 0.45;
        let dm = (sol.response(x + 1e-4).moment - sol.response(x - 1e-4).moment) / 2e-4;
        assert!((dm - sol.response(x).shear_force).abs() < 1e-3 * dm.abs());
    }

    #[test]
    fn close_supports_tend_to_the_continuous_winkler_beam() {
        // spacing → 0 with the foundation modulus k = k_s/d held fixed.
        let (rail, sup) = table3(60e6);
        let k = sup.foundation_modulus();
        for theory in [BeamTheory::EulerBernoulli, BeamTheory::Timoshenko] {
            let cont = WinklerBeam::new(&rail, theory, k).unwrap();
            let w_cont = cont.deflection_under_load(107.5e3);
            let mut errs = Vec::new();
            for d in [0.65, 0.325, 0.1625] {
                let mut s = sup;
                s.spacing = d;
                let ks = k * d;
                // pad and ballast in series giving k_s: scale both
                s.pad_k = sup.pad_k * ks / sup.static_stiffness();
                s.ballast_k = sup.ballast_k * ks / sup.static_stiffness();
                let sol = DiscreteTrack::new(&rail, theory, &s)
                    .unwrap()
                    .solve(&[PointLoad::new(0.0, 107.5e3)])
                    .unwrap();
                errs.push((sol.response(0.0).deflection - w_cont).abs() / w_cont);
            }
            assert!(errs[2] < 2e-3, "{theory:?} {errs:?}");
            // the discreteness error falls ~ d⁴... at least 4× per halving
            assert!(
                errs[1] < errs[0] / 4.0 && errs[2] < errs[1] / 4.0,
                "{errs:?}"
            );
        }
    }

    #[test]
    fn table3_reference_numbers() {
        // Table 3 track, 60 kN/mm ballast, 107.5 kN: rail deflection over a sleeper ≈ 1.02 mm, pad force ≈ 47 kN
        let (rail, sup) = table3(60e6);
        let sol = DiscreteTrack::new(&rail, BeamTheory::Timoshenko, &sup)
            .unwrap()
            .solve(&[PointLoad::new(0.0, 107.5e3)])
            .unwrap();
        let s0 = sol.support(0).unwrap();
        assert!(
            (s0.rail_deflection - 1.02e-3).abs() < 0.01e-3,
            "{}",
            s0.rail_deflection
        );
        assert!((s0.pad_force - 47e3).abs() < 0.6e3, "{}", s0.pad_force);
        // the classical (Euler) continuous BOEF gives less, 0.978 mm; the
        // continuous Timoshenko BOEF more, 1.039 mm (shear under the load is
        // not relieved by a support right beneath it)
        let k = sup.foundation_modulus();
        let euler = WinklerBeam::new(&rail, BeamTheory::EulerBernoulli, k).unwrap();
        let w_e = euler.deflection_under_load(107.5e3);
        assert!(
            w_e < s0.rail_deflection && (w_e - 0.978e-3).abs() < 0.001e-3,
            "{w_e}"
        );
        let timo = WinklerBeam::new(&rail, BeamTheory::Timoshenko, k).unwrap();
        let w_t = timo.deflection_under_load(107.5e3);
        assert!(
            w_t > s0.rail_deflection && (w_t - 1.039e-3).abs() < 0.001e-3,
            "{w_t}"
        );
    }

    #[test]
    fn rotational_pad_springs_stiffen_the_track() {
        let (rail, mut sup) = table3(60e6);
        let free = DiscreteTrack::new(&rail, BeamTheory::Timoshenko, &sup)
            .unwrap()
            .solve(&[PointLoad::new(0.325, 1e5)])
            .unwrap();
        sup.pad_rotational_k = 1e6;
        let held = DiscreteTrack::new(&rail, BeamTheory::Timoshenko, &sup)
            .unwrap()
            .solve(&[PointLoad::new(0.325, 1e5)])
            .unwrap();
        assert!(held.response(0.325).deflection < free.response(0.325).deflection);
        // symmetric about mid-span: supports 0 and 1 carry equal forces,
        // opposite pad moments
        let (a, b) = (held.support(0).unwrap(), held.support(1).unwrap());
        assert!((a.pad_force - b.pad_force).abs() < 1e-9 * a.pad_force);
        assert!((a.pad_moment + b.pad_moment).abs() < 1e-9 * a.pad_moment.abs());
    }
}
