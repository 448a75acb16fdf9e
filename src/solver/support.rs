//! The moving mass of the track under a wheel beyond the flexible section.
//!
//! Beyond an end of the section a wheel runs on the continuation of the
//! track ([`crate::track::continuation`]): the end's motion carried out,
//! plus the clamped continuation's own deflection under the wheel,
//! `c(a) Q`, with `c` rising from 0 at the end to the infinite track's
//! `g₀ = β/2k` beyond the continuation's reach. Static, that deflection
//! has no mass and no damping, and a wheel that leaves the section's
//! dynamic track for it rings on the bare stiffness: on sound 100 kN/mm
//! track at 201 km/h the class 91's wheel force overshoots the zone's
//! largest by 8.7 % just beyond the exit and keeps ringing at ~48 Hz (the
//! unsprung mass on the contact and track springs) for the rest of the
//! run.
//!
//! Here that deflection is a single-degree-of-freedom oscillator under
//! each wheel, moving with it:
//!
//! ```text
//! M(a) ü + C(a) u̇ + u / c(a) = Q,   M = φ M∞,  C = φ C∞,  φ = c(a)/g₀
//! ```
//!
//! with `M∞ = 1.5 m'/β`, `C∞ = 1.5 c'/β` the mass and damping that move
//! with the rail under a wheel on the infinite track (Rayleigh's mode,
//! [`Winkler::moving_mass`]). Its static deflection is the continuation's
//! `c(a) Q` (at rest, and in the static solve, nothing changes); beyond the
//! reach its receptance is the infinite track's to second order in the
//! frequency; towards the end its frequency rises as `φ⁻¹` and it follows
//! the load quasi-statically, so that at the end (`c = 0`) it is at rest
//! where the section takes over. Integrated with the methods' Newmark
//! scheme it condenses onto the wheel's channel as a series compliance
//! and a predicted displacement:
//!
//! ```text
//! u₁ = u* + g Q,   g = c / (1 + c (a0 M + a1 C)),
//! u* = g [M (a0 u + a2 u̇ + a3 ü) + C (a1 u + a4 u̇ + a5 ü)]
//! ```
//!
//! In the full model the lateral and roll continuations carry an
//! oscillator each under every wheel beyond an end, in the same way
//! ([`MovingSupport::lateral`], [`MovingSupport::roll`]); the share of a
//! wheel's lateral displacement that the other wheel of its wheelset
//! causes (through the sleepers) is quasi-static.
//!
//! The scaling `φ` of the mass towards the end is an assumption (the part
//! of the continuation's mass that the end's motion carries is not
//! modelled: the end's stiffness is static); it is chosen so that the
//! oscillator is the infinite track's beyond the reach and vanishes where
//! the section's rail takes the wheel.

use super::scheme::Coefficients;
use crate::track::continuation::Winkler;
use crate::track::lateral_ends::{LateralPair, Torsion};

/// The far-field oscillator of the continuation: its mass, damping and
/// static compliance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct MovingSupport {
    mass: f64,
    damping: f64,
    g0: f64,
}

/// The state of the oscillator under one wheel.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct SupportState {
    /// Displacement (down), m.
    u: f64,
    v: f64,
    a: f64,
}

/// One step's condensation of the oscillator under a wheel: its series
/// compliance and predicted displacement, and its static compliance.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Condensed {
    /// `g`, m/N.
    pub(crate) compliance: f64,
    /// `u*`, m.
    pub(crate) predicted: f64,
}

impl MovingSupport {
    /// The oscillator of the continuation `w`.
    pub(crate) fn of(w: &Winkler) -> MovingSupport {
        let (mass, damping) = w.moving_mass();
        MovingSupport {
            mass,
            damping,
            g0: w.influence(0.0),
        }
    }

    /// The lateral oscillator under a wheel beyond the section's end on the
    /// rails' lateral continuation: the wheel's own compliance is the
    /// mean of the two modes' (`½ (c_s + c_a)`), and so, as an assumption,
    /// are its mass and damping (each mode's Rayleigh mass and damping,
    /// averaged). The other wheel's share (`½ (c_s − c_a)` of its force) is
    /// quasi-static.
    pub(crate) fn lateral(p: &LateralPair) -> MovingSupport {
        let [s, a] = p.modes().map(|w| w.moving_mass());
        MovingSupport {
            mass: 0.5 * (s.0 + a.0),
            damping: 0.5 * (s.1 + a.1),
            g0: p.far_compliances()[0],
        }
    }

    /// The roll oscillator: the rail's roll inertia and the pads' roll
    /// damping over the infinite bar's mode `e^{−λ|x|}` (`∫ φ² dx = 1/λ`).
    pub(crate) fn roll(t: &Torsion) -> MovingSupport {
        let l = t.lambda();
        MovingSupport {
            mass: t.inertia / l,
            damping: t.damping / l,
            g0: t.far_compliance(),
        }
    }

    /// The condensation for a wheel whose static compliance is `c` (the
    /// clamped continuation's `c(a)`, or `g₀` beyond the reach), from the
    /// state at the start of the step (the static scheme gives `g = c`,
    /// `u* = 0`).
    pub(crate) fn condense(&self, c: f64, s: &SupportState, k: &Coefficients) -> Condensed {
        let phi = c / self.g0;
        let (m, d) = (phi * self.mass, phi * self.damping);
        let g = c / (1.0 + c * (k.a0 * m + k.a1 * d));
        let r =
            m * (k.a0 * s.u + k.a2 * s.v + k.a3 * s.a) + d * (k.a1 * s.u + k.a4 * s.v + k.a5 * s.a);
        Condensed {
            compliance: g,
            predicted: g * r,
        }
    }
}

impl SupportState {
    /// Its displacement, velocity and acceleration.
    pub(crate) fn kinematics(&self) -> (f64, f64, f64) {
        (self.u, self.v, self.a)
    }

    /// The state at the end of the step under force `q` (N).
    pub(crate) fn advanced(&self, cond: &Condensed, q: f64, k: &Coefficients) -> SupportState {
        let u = cond.predicted + cond.compliance * q;
        SupportState {
            u,
            v: k.velocity(u, self.u, self.v, self.a),
            a: k.acceleration(u, self.u, self.v, self.a),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::scheme::Newmark;

    fn winkler() -> Winkler {
        // 60E1 on 100 kN/mm ballast and 200 kN/mm pads at 0.65 m.
        let (kp, kb, s) = (200e6, 100e6, 0.65);
        let r = kp / (kp + kb);
        Winkler {
            ei: 210e9 * 30.38e-6,
            modulus: kp * kb / (kp + kb) / s,
            self_weight_deflection: 0.0,
            spacing: s,
            mass: 60.2 + r * r * 154.0 / s,
            damping: ((1.0 - r).powi(2) * 98e3 + r * r * 1.65e5) / s,
        }
    }

    /// The far-field oscillator's receptance against the exact point
    /// receptance of the infinite beam on a Kelvin foundation with mass,
    /// `α = 1/(8EIλ³)`, `λ⁴ = (k + iωc' − ω²m')/4EI`: its static value
    /// exact, the error second order in the frequency (measured: 6.0e-4 at
    /// 10 Hz, 2.5e-3 at 20 Hz), 1.1 % at 40 Hz and 3 % at 60 Hz (the band
    /// of a wheel's bounce on the track, ~48 Hz).
    #[test]
    fn far_oscillator_has_the_infinite_tracks_receptance_at_low_frequency() {
        let w = winkler();
        let ms = MovingSupport::of(&w);
        type C = (f64, f64);
        let root = |z: C, p: f64| {
            let (r, t) = ((z.0 * z.0 + z.1 * z.1).sqrt(), z.1.atan2(z.0));
            (r.powf(p) * (t * p).cos(), r.powf(p) * (t * p).sin())
        };
        let mut errors = Vec::new();
        for f in [0.0, 10.0, 20.0, 40.0, 60.0] {
            let om = 2.0 * std::f64::consts::PI * f;
            let l4 = (
                (w.modulus - om * om * w.mass) / (4.0 * w.ei),
                om * w.damping / (4.0 * w.ei),
            );
            let l3 = root(l4, 0.75);
            let exact = (8.0 * w.ei * l3.0, 8.0 * w.ei * l3.1);
            let osc = (1.0 / ms.g0 - om * om * ms.mass, om * ms.damping);
            let d = (exact.0 - osc.0, exact.1 - osc.1);
            let rel =
                (d.0 * d.0 + d.1 * d.1).sqrt() / (exact.0 * exact.0 + exact.1 * exact.1).sqrt();
            println!("{f} Hz: exact {exact:?}, oscillator {osc:?}, {rel:.2e}");
            errors.push(rel);
        }
        assert!(errors[0] < 1e-12, "{errors:?}");
        let order = (errors[2] / errors[1]).log2();
        assert!((order - 2.0).abs() < 0.2, "order {order}: {errors:?}");
        assert!(errors[3] < 0.015 && errors[4] < 0.04, "{errors:?}");
    }

    /// The roll oscillator against the exact point receptance of the
    /// infinite torsion bar on its pads, `1/α = 2 (GJ (k_φ + iωc − ω²I))^½`:
    /// static value exact, error second order in the frequency. And the
    /// lateral one has the two modes' mean compliance far out.
    #[test]
    fn roll_oscillator_has_the_infinite_bars_receptance_at_low_frequency() {
        let t = Torsion {
            gj: 81e9 * 175e-8,
            modulus: 800e3 / 0.65,
            inertia: 0.67,
            damping: 392.0 / 0.65,
        };
        let ms = MovingSupport::roll(&t);
        let mut errors = Vec::new();
        for f in [0.0, 20.0, 40.0] {
            let om = 2.0 * std::f64::consts::PI * f;
            let z = (t.modulus - om * om * t.inertia, om * t.damping);
            let (r, th) = ((z.0 * z.0 + z.1 * z.1).sqrt(), z.1.atan2(z.0));
            let sq = (r.sqrt() * (0.5 * th).cos(), r.sqrt() * (0.5 * th).sin());
            let exact = (2.0 * t.gj.sqrt() * sq.0, 2.0 * t.gj.sqrt() * sq.1);
            let osc = (1.0 / ms.g0 - om * om * ms.mass, om * ms.damping);
            let d = (exact.0 - osc.0, exact.1 - osc.1);
            errors.push((d.0 * d.0 + d.1 * d.1).sqrt() / exact.0.hypot(exact.1));
        }
        assert!(errors[0] < 1e-12, "{errors:?}");
        let order = (errors[2] / errors[1]).log2();
        assert!((order - 2.0).abs() < 0.2, "order {order}: {errors:?}");
        let pair = LateralPair {
            symmetric: winkler(),
            antisymmetric: Winkler {
                modulus: 7.0 * winkler().modulus,
                ..winkler()
            },
        };
        let lat = MovingSupport::lateral(&pair);
        let g = 0.5 * (pair.symmetric.influence(0.0) + pair.antisymmetric.influence(0.0));
        assert!((lat.g0 - g).abs() < 1e-12 * g);
        let m = 0.5 * (pair.symmetric.moving_mass().0 + pair.antisymmetric.moving_mass().0);
        assert!((lat.mass - m).abs() < 1e-9 * m);
    }

    /// Condensed and advanced, the oscillator is Newmark's: under a step
    /// force it oscillates about `c Q` with its natural frequency and
    /// decays with its damping ratio (against the closed form), and the
    /// static scheme gives the static deflection at once.
    #[test]
    fn condensed_oscillator_is_newmarks() {
        let w = winkler();
        let ms = MovingSupport::of(&w);
        let (c, q) = (0.5 * ms.g0, 1e5);
        let st = SupportState::default();
        let stat = ms.condense(c, &st, &Coefficients::statics());
        assert_eq!(stat.predicted, 0.0);
        assert!((stat.compliance - c).abs() < 1e-20);
        let dt = 1e-5;
        let k = Newmark::AVERAGE_ACCELERATION.coefficients(dt);
        let (m, d, kk) = (0.5 * ms.mass, 0.5 * ms.damping, 1.0 / c);
        let wn = (kk / m).sqrt();
        let zeta = d / (2.0 * (kk * m).sqrt());
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        // Started with its consistent acceleration `Q/M`.
        let mut s = SupportState { a: q / m, ..st };
        let mut worst = 0.0f64;
        for i in 1..=2000 {
            let cond = ms.condense(c, &s, &k);
            s = s.advanced(&cond, q, &k);
            let t = i as f64 * dt;
            let exact = c
                * q
                * (1.0
                    - (-zeta * wn * t).exp() * ((wd * t).cos() + zeta * wn / wd * (wd * t).sin()));
            worst = worst.max((s.u - exact).abs() / (c * q));
        }
        println!(
            "f_n {:.1} Hz, zeta {zeta:.3}, worst {worst:.2e}",
            wn / std::f64::consts::TAU
        );
        assert!(worst < 1e-3, "{worst}");
    }
}
