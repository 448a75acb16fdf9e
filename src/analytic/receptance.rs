//! Harmonic point receptance of an infinite rail on periodic discrete
//! supports, semi-analytically (seed §3.1.1, Fig. 3).
//!
//! ## Model
//!
//! - The rail between supports: the **exact** Timoshenko (or
//!   Euler–Bernoulli) dynamic stiffness of
//!   [`crate::analytic::dynamic_stiffness`] (shear, rotary inertia, optional
//!   hysteretic rail loss factor `η`): no discretisation.
//! - Each support, at `x = j·d`: the vertical dynamic stiffness
//!   `K_s(ω) = k_p*(k_b* − ω² m_s)/(k_p* + k_b* − ω² m_s)`, `k* = k + iωc`
//!   (pad in series with the half-sleeper mass on ballast,
//!   [`DiscreteSupport::dynamic_stiffness`]), and optionally a rotational pad
//!   spring `k_r + iωc_r` on the section rotation.
//! - Harmonic force `F e^{iωt}` at position `a ∈ [0, d)` of a bay (`a = 0`:
//!   above a support; `a = d/2`: mid-span). Receptance `α = w/F`, m/N, phase
//!   `arg α` in degrees (−180° … 0° for a passive structure with `e^{iωt}`).
//!
//! ## Method: semi-infinite periodic chains by doubling
//!
//! One cell is one bay (element dynamic stiffness `D`, 2×2 blocks
//! `D_aa, D_ab, D_ba, D_bb` in `(w, ψ)`) with the support `S = diag(K_s, K_r)`
//! at its far end. Joining two identical chains of cells end to end and
//! condensing the shared node (`M = X_bb + X_aa`):
//!
//! ```text
//!   K'_aa = X_aa − X_ab M⁻¹ X_ba      K'_ab = −X_ab M⁻¹ X_ab
//!   K'_bb = X_bb − X_ba M⁻¹ X_ab      K'_ba = −X_ba M⁻¹ X_ba
//! ```
//!
//! After `n` doublings the chain has `2ⁿ` bays; clamped at its far end, its
//! stiffness at the near node is `K_R = K'_aa`. The default `n = 10` models
//! 1024 bays (666 m at 0.65 m) on each side of the load, 2048 bays in all:
//! the waves excited by the load are damped out long before the ends (a
//! test shows the answer does not change when the length doubles). The
//! left chain is the mirror image `T K_R T`, `T = diag(1, −1)` (`ψ` changes
//! sign under `x → −x`).
//!
//! The loaded node: above a support, `K = K_R + T K_R T + S`; inside a bay,
//! the two pieces of the loaded bay (lengths `a`, `d − a`) are condensed
//! onto the loaded node with the supports and chains beyond them. Then
//! `α = (K⁻¹)_ww`. Each frequency costs three element matrices and `n`
//! 2×2 inversions: a 10–2000 Hz sweep in 5 Hz steps takes well under a
//! millisecond.
//!
//! This is the semi-analytical counterpart of the FE track's receptance
//! (issue 3): the same rail, pads, half-sleeper masses and ballast, with the
//! rail continuous and the ends infinitely far. The sleeper's roll and the
//! other rail are not in it (both rails loaded alike).

use super::{
    AnalyticError, BeamSection, BeamTheory, DiscreteSupport, check,
    dynamic_stiffness::{ComplexMatrix4, HarmonicBeam, stiffness_from_transfer},
    linalg::{C2, inv2},
};
use num_complex::Complex64;

/// Options of the receptance solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReceptanceOptions {
    /// Beam theory of the rail (default Timoshenko).
    pub theory: BeamTheory,
    /// Hysteretic loss factor of the rail, in [0, 1) (default 0: Table 3
    /// gives no rail damping).
    pub rail_loss_factor: f64,
    /// Doublings of the semi-infinite chains: `2^doublings` bays on each
    /// side of the load, 1 ≤ doublings ≤ 40 (default 10: 1024 bays).
    pub doublings: u32,
}

impl Default for ReceptanceOptions {
    fn default() -> Self {
        ReceptanceOptions {
            theory: BeamTheory::Timoshenko,
            rail_loss_factor: 0.0,
            doublings: 10,
        }
    }
}

/// One point of a receptance sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReceptancePoint {
    /// Frequency, Hz.
    pub freq_hz: f64,
    /// Complex receptance `w/F`, m/N.
    pub receptance: Complex64,
}

impl ReceptancePoint {
    /// `|α|`, m/N.
    pub fn magnitude(&self) -> f64 {
        self.receptance.norm()
    }

    /// `arg α`, degrees.
    pub fn phase_deg(&self) -> f64 {
        self.receptance.arg().to_degrees()
    }
}

/// An infinite rail on periodic discrete supports, in the frequency domain.
#[derive(Clone, Debug, PartialEq)]
pub struct PeriodicTrack {
    section: BeamSection,
    support: DiscreteSupport,
    options: ReceptanceOptions,
}

fn mirror(k: &C2) -> C2 {
    C2::new(k[(0, 0)], -k[(0, 1)], -k[(1, 0)], k[(1, 1)])
}

struct Blocks {
    aa: C2,
    ab: C2,
    ba: C2,
    bb: C2,
}

fn blocks(d: &ComplexMatrix4) -> Blocks {
    Blocks {
        aa: d.fixed_view::<2, 2>(0, 0).into_owned(),
        ab: d.fixed_view::<2, 2>(0, 2).into_owned(),
        ba: d.fixed_view::<2, 2>(2, 0).into_owned(),
        bb: d.fixed_view::<2, 2>(2, 2).into_owned(),
    }
}

impl PeriodicTrack {
    /// A rail of `section` on supports `support` with `options`.
    pub fn new(
        section: &BeamSection,
        support: &DiscreteSupport,
        options: ReceptanceOptions,
    ) -> Result<Self, AnalyticError> {
        section.validate()?;
        support.validate()?;
        check(
            "rail_loss_factor",
            options.rail_loss_factor,
            (0.0..1.0).contains(&options.rail_loss_factor),
            "rail loss factor, in [0, 1)",
        )?;
        check(
            "doublings",
            options.doublings as f64,
            (1..=40).contains(&options.doublings),
            "doublings of the semi-infinite chains, 1 to 40",
        )?;
        Ok(PeriodicTrack {
            section: *section,
            support: *support,
            options,
        })
    }

    /// The support spacing, m.
    pub fn spacing(&self) -> f64 {
        self.support.spacing
    }

    fn element(&self, length: f64, omega: f64) -> Result<Blocks, AnalyticError> {
        let beam = HarmonicBeam::new(
            &self.section.props(self.options.theory),
            omega,
            self.options.rail_loss_factor,
        );
        Ok(blocks(&stiffness_from_transfer(&beam.transfer(length))?))
    }

    fn support_matrix(&self, omega: f64) -> C2 {
        let z = Complex64::new(0.0, 0.0);
        C2::new(
            self.support.dynamic_stiffness(omega),
            z,
            z,
            self.support.rotational_dynamic_stiffness(omega),
        )
    }

    /// Stiffness at node 0 of the chain of bays to its right (supports at
    /// nodes 1, 2, …, not at node 0), clamped after `2^doublings` bays.
    fn right_chain(&self, bay: &Blocks, s: &C2) -> Result<C2, AnalyticError> {
        let mut x = Blocks {
            aa: bay.aa,
            ab: bay.ab,
            ba: bay.ba,
            bb: bay.bb + s,
        };
        for _ in 0..self.options.doublings {
            let mi = inv2(&(x.bb + x.aa), "receptance: doubling of the support chain")?;
            x = Blocks {
                aa: x.aa - x.ab * mi * x.ba,
                ab: -x.ab * mi * x.ab,
                ba: -x.ba * mi * x.ba,
                bb: x.bb - x.ba * mi * x.ab,
            };
        }
        Ok(x.aa)
    }

    /// The 2×2 dynamic stiffness `(w, ψ)` of the whole track at a point
    /// `position` m from a support (0 ≤ position < spacing), frequency
    /// `freq_hz` (≥ 0).
    pub fn point_stiffness(&self, freq_hz: f64, position: f64) -> Result<C2, AnalyticError> {
        let d = self.support.spacing;
        check(
            "freq_hz",
            freq_hz,
            freq_hz >= 0.0,
            "frequency in Hz, finite and ≥ 0",
        )?;
        check(
            "position",
            position,
            (0.0..d).contains(&position),
            "position in the bay in m, 0 ≤ position < spacing",
        )?;
        let omega = 2.0 * std::f64::consts::PI * freq_hz;
        let bay = self.element(d, omega)?;
        let s = self.support_matrix(omega);
        let kr = self.right_chain(&bay, &s)?;
        let kl = mirror(&kr);
        if position <= 1e-12 * d {
            return Ok(kr + kl + s);
        }
        // left piece: support node 0 (a-end, with its left chain) to the load
        let left = self.element(position, omega)?;
        let n0 = inv2(
            &(left.aa + s + kl),
            "receptance: left support of the loaded bay",
        )?;
        let k_left = left.bb - left.ba * n0 * left.ab;
        // right piece: load to support node 1 (b-end, with its right chain)
        let right = self.element(d - position, omega)?;
        let n1 = inv2(
            &(right.bb + s + kr),
            "receptance: right support of the loaded bay",
        )?;
        let k_right = right.aa - right.ab * n1 * right.ba;
        Ok(k_left + k_right)
    }

    /// The point receptance `w/F` (m/N) at `position` (m from a support) and
    /// `freq_hz`.
    pub fn receptance(&self, freq_hz: f64, position: f64) -> Result<Complex64, AnalyticError> {
        let k = self.point_stiffness(freq_hz, position)?;
        Ok(inv2(&k, "receptance: the loaded node")?[(0, 0)])
    }

    /// The receptance at `position` for frequencies `from, from + step, …`
    /// up to `to` (Hz; 0 ≤ from ≤ to, step > 0).
    pub fn sweep(
        &self,
        position: f64,
        from: f64,
        to: f64,
        step: f64,
    ) -> Result<Vec<ReceptancePoint>, AnalyticError> {
        check("from", from, from >= 0.0, "start frequency in Hz, ≥ 0")?;
        check("to", to, to >= from, "end frequency in Hz, ≥ from")?;
        check("step", step, step > 0.0, "frequency step in Hz, > 0")?;
        let n = ((to - from) / step + 1e-9).floor() as usize;
        (0..=n)
            .map(|i| {
                let f = from + i as f64 * step;
                Ok(ReceptancePoint {
                    freq_hz: f,
                    receptance: self.receptance(f, position)?,
                })
            })
            .collect()
    }
}

/// Frequencies (Hz) of the local maxima of `|α|` in a sweep, each refined
/// by a parabola through the three points around it; in ascending order.
pub fn peak_frequencies(points: &[ReceptancePoint]) -> Vec<f64> {
    let mut peaks = Vec::new();
    for i in 1..points.len().saturating_sub(1) {
        let (a, b, c) = (
            points[i - 1].magnitude(),
            points[i].magnitude(),
            points[i + 1].magnitude(),
        );
        if b > a && b >= c {
            let h = points[i + 1].freq_hz - points[i].freq_hz;
            let denom = a - 2.0 * b + c;
            let shift = if denom.abs() > 0.0 {
                0.5 * (a - c) / denom
            } else {
                0.0
            };
            peaks.push(points[i].freq_hz + shift.clamp(-0.5, 0.5) * h);
        }
    }
    peaks
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytic::{PointLoad, discrete::DiscreteTrack, pinned_pinned, reference};

    fn table3(kb: f64) -> PeriodicTrack {
        PeriodicTrack::new(
            &reference::rail_60e1_vertical(),
            &reference::table3_vertical_support(kb).unwrap(),
            ReceptanceOptions::default(),
        )
        .unwrap()
    }

    #[test]
    fn low_frequency_tends_to_the_static_discrete_compliance() {
        for kb in [30e6, 60e6, 100e6] {
            let track = table3(kb);
            let rail = reference::rail_60e1_vertical();
            let sup = reference::table3_vertical_support(kb).unwrap();
            let stat = DiscreteTrack::new(&rail, BeamTheory::Timoshenko, &sup).unwrap();
            for a in [0.0, 0.325, 0.1] {
                let sol = stat.solve(&[PointLoad::new(a, 1.0)]).unwrap();
                let w_static = sol.response(a).deflection;
                let r0 = track.receptance(0.0, a).unwrap();
                assert!(
                    (r0.re - w_static).abs() < 1e-9 * w_static,
                    "{kb} {a}: {r0} vs {w_static}"
                );
                assert!(r0.im.abs() < 1e-12 * w_static);
                let r = track.receptance(0.5, a).unwrap();
                assert!(
                    (r.norm() - w_static).abs() < 2e-3 * w_static,
                    "{kb} {a}: {r} vs {w_static}"
                );
            }
        }
    }

    #[test]
    fn doubling_the_length_does_not_change_the_answer() {
        let track = table3(60e6);
        let mut opts = ReceptanceOptions::default();
        opts.doublings += 1;
        let longer = PeriodicTrack::new(
            &reference::rail_60e1_vertical(),
            &reference::table3_vertical_support(60e6).unwrap(),
            opts,
        )
        .unwrap();
        for f in [10.0, 55.0, 400.0, 940.0, 1500.0, 2000.0] {
            for a in [0.0, 0.325] {
                let r1 = track.receptance(f, a).unwrap();
                let r2 = longer.receptance(f, a).unwrap();
                assert!((r1 - r2).norm() < 1e-10 * r1.norm(), "{f} {a}");
            }
        }
    }

    #[test]
    fn stiff_massless_supports_peak_at_the_pinned_pinned_frequency() {
        let rail = reference::rail_60e1_vertical();
        let sup = DiscreteSupport {
            pad_k: 1e11,
            pad_c: 0.0,
            sleeper_mass: 0.0,
            ballast_k: 1e11,
            ballast_c: 0.0,
            spacing: 0.65,
            pad_rotational_k: 0.0,
            pad_rotational_c: 0.0,
        };
        for theory in [BeamTheory::Timoshenko, BeamTheory::EulerBernoulli] {
            let f_pp = pinned_pinned::frequency(&rail, theory, 0.65, 1).unwrap();
            let track = PeriodicTrack::new(
                &rail,
                &sup,
                ReceptanceOptions {
                    theory,
                    rail_loss_factor: 0.002,
                    doublings: 16,
                },
            )
            .unwrap();
            let sweep = track.sweep(0.325, f_pp * 0.8, f_pp * 1.2, 0.5).unwrap();
            let peaks = peak_frequencies(&sweep);
            assert!(!peaks.is_empty());
            let best = sweep
                .iter()
                .max_by(|a, b| a.magnitude().total_cmp(&b.magnitude()))
                .unwrap();
            assert!(
                (best.freq_hz / f_pp - 1.0).abs() < 0.01,
                "{theory:?}: {} vs {f_pp}",
                best.freq_hz
            );
        }
    }

    #[test]
    fn receptance_is_symmetric_within_the_bay() {
        let track = table3(60e6);
        for f in [50.0, 700.0, 1900.0] {
            let a = track.receptance(f, 0.1).unwrap();
            let b = track.receptance(f, 0.55).unwrap();
            assert!((a - b).norm() < 1e-10 * a.norm(), "{f}");
            // the loaded-node stiffness is symmetric (reciprocity)
            let k = track.point_stiffness(f, 0.1).unwrap();
            assert!((k[(0, 1)] - k[(1, 0)]).norm() < 1e-9 * k[(0, 0)].norm());
            // and position → 0 joins the above-support value
            let c = track.receptance(f, 1e-7).unwrap();
            let s = track.receptance(f, 0.0).unwrap();
            assert!((c - s).norm() < 1e-5 * s.norm(), "{f}: {c} {s}");
        }
    }

    #[test]
    fn passive_phase_and_magnitude_positive() {
        let track = table3(60e6);
        for p in track.sweep(0.0, 10.0, 2000.0, 5.0).unwrap() {
            assert!(
                p.phase_deg() < 0.0 && p.phase_deg() > -180.0,
                "{} {}",
                p.freq_hz,
                p.phase_deg()
            );
        }
    }

    #[test]
    fn close_supports_tend_to_the_continuous_euler_beam_receptance() {
        // d → 0 with per-length pad, ballast, mass and damping fixed: the
        // receptance tends to that of an infinite Euler beam on a continuous
        // foundation of stiffness K(ω)/d per length,
        //   α = 1 / (8 EI β³),  β⁴ = (K(ω)/d − ρAω²) / (4EI),  Re β > 0, Re(β·i^k)…
        let rail = reference::rail_60e1_vertical();
        let base = reference::table3_vertical_support(60e6).unwrap();
        let d = 0.02;
        let scale = d / base.spacing;
        let sup = DiscreteSupport {
            pad_k: base.pad_k * scale,
            pad_c: base.pad_c * scale,
            sleeper_mass: base.sleeper_mass * scale,
            ballast_k: base.ballast_k * scale,
            ballast_c: base.ballast_c * scale,
            spacing: d,
            pad_rotational_k: 0.0,
            pad_rotational_c: 0.0,
        };
        let track = PeriodicTrack::new(
            &rail,
            &sup,
            ReceptanceOptions {
                theory: BeamTheory::EulerBernoulli,
                rail_loss_factor: 0.0,
                doublings: 14,
            },
        )
        .unwrap();
        let ei = rail.bending_stiffness();
        for f in [20.0, 60.0, 150.0, 400.0, 800.0] {
            let omega = 2.0 * std::f64::consts::PI * f;
            let kf =
                base.dynamic_stiffness(omega) / base.spacing - rail.mass_per_length * omega * omega;
            // the decaying roots of EI r⁴ + kf = 0 are r = β(−1 ± i) with
            // β⁴ = kf/(4EI); choose β with Re(β) > 0 and Re(β(−1+i)) < 0 and Re(β(−1−i)) < 0
            let roots: Vec<Complex64> = (0..4)
                .map(|k| {
                    (kf / (4.0 * ei)).powf(0.25)
                        * Complex64::from_polar(1.0, k as f64 * std::f64::consts::FRAC_PI_2)
                })
                .collect();
            let beta = roots
                .into_iter()
                .find(|b| {
                    (b * Complex64::new(-1.0, 1.0)).re < 0.0
                        && (b * Complex64::new(-1.0, -1.0)).re < 0.0
                })
                .unwrap();
            let alpha = 1.0 / (8.0 * ei * beta * beta * beta);
            let r = track.receptance(f, 0.0).unwrap();
            assert!(
                (r - alpha).norm() < 5e-3 * alpha.norm(),
                "{f}: {r} vs {alpha}"
            );
        }
    }

    #[test]
    fn sweep_covers_the_range() {
        let track = table3(60e6);
        let s = track.sweep(0.325, 10.0, 2000.0, 5.0).unwrap();
        assert_eq!(s.len(), 399);
        assert_eq!(s[0].freq_hz, 10.0);
        assert_eq!(s[398].freq_hz, 2000.0);
        assert!(track.receptance(10.0, 0.65).is_err());
    }
}
