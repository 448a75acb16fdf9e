//! The track beyond the flexible section, statically: a rail on a
//! continuous (Winkler) foundation with the static stiffness of the
//! discrete supports.
//!
//! The flexible section ends one bay beyond its first and last sleepers.
//! Pinned there (the seed's choice, section 5), the rail is held at zero
//! while a wheel on the section deflects it by about a millimetre: a wheel
//! runs down a ramp as it enters and up one as it leaves, and the entry and
//! exit transients reach into the monitored zone (275 kN at the exit of the
//! class 91 at 201 km/h). Two things make the transition smooth
//! ([`RailEnds::Elastic`](super::model::RailEnds), the default):
//!
//! 1. **The section's ends rest on the continuing track.** Each rail end
//!    node carries the static stiffness of a semi-infinite beam on a
//!    foundation of modulus `k = k_seat / s` (`k_seat` the pad and ballast
//!    in series per rail seat, `s` the spacing), in its vertical plane.
//!    With `β = (k / 4EI)^¼`, the beam `w = e^{−βξ}(A cos βξ + B sin βξ)`
//!    (`ξ` outward from the end) with end displacement `w₀` and slope
//!    `θ₀ = dw/dξ` stores `U = ½ [w₀ θ₀] K [w₀ θ₀]ᵀ` with
//!
//!    ```text
//!    K = EIβ · | 4β²  2β |      (Hetényi 1946: w₀ = 2βP/k for an end force P
//!              | 2β   2  |       with the end free to rotate)
//!    ```
//!
//!    (`ξ` runs against `x` at the start of the section, so there the
//!    off-diagonal changes sign). The foundation starts at the end node,
//!    one bay beyond the last sleeper, whose support reaches only half a bay
//!    out: the half bay between is a spring `k s / 2` at the end node. The
//!    continuing track's own weight loads the end as `K [w_∞ 0]ᵀ`, `w_∞` the
//!    far-field deflection of the rail under the track's weight, so that
//!    the unloaded track sags (nearly) uniformly.
//! 2. **A wheel beyond the end runs on the continuation.** Within the
//!    continuation's reach ([`Winkler::reach`], where `e^{−βa} = 1e-4`) the
//!    rail under a wheel at distance `a` beyond the end is at
//!
//!    ```text
//!    n(a) · [w₀ θ₀] + c(a) Q + w_∞ (1 − n₀(a)) + Σ_j Q_j,static w_c(a, a_j)
//!    ```
//!
//!    the end's motion carried out by the homogeneous solution
//!    `n(a) = [e^{−βa}(cos βa + sin βa), e^{−βa} sin βa / β]` (which by
//!    reciprocity is also the end load the wheel's force puts on the
//!    section), plus the clamped continuation's own deflection under the
//!    wheel (`c(a) = w_c(a, a)`, from 0 at the end to the infinite beam's
//!    `β/(2k)`), its weight, and the other wheels beyond the same end at
//!    their static loads. The wheel is a channel on the end node's `w`,
//!    `ψ_w` like a wheel on the section, so its force loads the section
//!    and the crossing is continuous (at `a = 0` the level is the end
//!    node's displacement and `c = 0`). Joined to a section that is itself
//!    a Winkler beam this is exact (a test). Beyond the reach the rail is
//!    rigid at the infinite track's static depth under the vehicle,
//!    `w_∞ + Σ_j Q_j G(x_c − x_j)` (one constant per wheel; the vehicle's
//!    wheel spacing is fixed), with the influence line
//!
//!    ```text
//!    G(x) = β / (2k) · e^{−β|x|} (cos β|x| + sin β|x|)
//!    ```
//!
//!    and the infinite track's compliance `β/(2k)` under its own force,
//!    which the continuation reaches there to 1e-4.
//!
//! The continuation is static (massless, undamped), in the vertical plane
//! only: the rails stay pinned laterally and in roll at the section's ends,
//! and beyond them the full method's wheels run on rails that are rigid
//! laterally and in roll (a wheel's lateral force there is taken by the
//! rigid rail, as with pinned ends). The full method uses the vertical
//! continuation as the vertical method does, with the vehicle's vertical
//! datum at the far track's static depth under it (`q = 0` is the vehicle
//! at rest on the track it starts on). Measured in full mode (class 91 on
//! the 1200 m curve with 150 mm cant at 201 km/h, 100 kN/mm): the largest
//! wheel force anywhere falls from 3.0 times the zone's (476 kN at the
//! exit, pinned) to 1.10 times, the largest lateral wheel force from 106
//! to 43 kN (zone 34.5 kN), and the peak pad and ballast forces change by
//! at most 0.2 % from one sleeper to the next in the zone.
//! Measured on sound track (class 91, 100 kN/mm, 201 km/h, the seed-tangent
//! case with the largest transient; `tests/it/transitions.rs`): the largest
//! change of a sleeper's peak pad or ballast force from one sleeper to the
//! next in the monitored zone falls from 4.3 % (pinned) to 1.0 %, and the
//! largest wheel force anywhere in the run from 2.4 to 1.09 times the
//! zone's largest (just beyond the exit, where the wheels leave the
//! section's dynamic track for its static continuation); a load over the
//! first sleeper deflects the rail 2.4 % more than one mid-section (15 %
//! less when pinned). A Guyan-condensed mass of the continuation at its
//! end made the transients no smaller.

use super::model::{RailDof, TrackModel};
use super::params::TrackParams;
use crate::frame::{GRAVITY, Rail};
use crate::sparse::Triplets;

/// The static Winkler continuation of one rail in its vertical plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Winkler {
    /// Bending stiffness `EI`, N·m².
    pub ei: f64,
    /// Foundation modulus `k`, N/m².
    pub modulus: f64,
    /// Far-field deflection of the rail under the track's own weight, m.
    pub self_weight_deflection: f64,
    /// Sleeper spacing, m.
    pub spacing: f64,
}

impl Winkler {
    /// `β = (k / 4EI)^¼`, 1/m.
    pub fn beta(&self) -> f64 {
        (self.modulus / (4.0 * self.ei)).powf(0.25)
    }

    /// The end stiffness `[[K_ww, K_wθ], [K_θw, K_θθ]]` of the semi-infinite
    /// beam, with `θ` the slope along the outward direction.
    pub fn end_stiffness(&self) -> [[f64; 2]; 2] {
        let b = self.beta();
        let c = self.ei * b;
        [[4.0 * c * b * b, 2.0 * c * b], [2.0 * c * b, 2.0 * c]]
    }

    /// Deflection at distance `x` from a unit force on the infinite beam, m/N.
    pub fn influence(&self, x: f64) -> f64 {
        let b = self.beta();
        let bx = b * x.abs();
        b / (2.0 * self.modulus) * (-bx).exp() * (bx.cos() + bx.sin())
    }

    /// How far beyond the section's end a wheel still moves its end by more
    /// than `1e-4` of what it does at the end (`e^{−βa} = 1e-4`), m.
    pub fn reach(&self) -> f64 {
        1e4f64.ln() / self.beta()
    }

    /// The deflection at `a` (outward from the end) of the semi-infinite
    /// beam per unit end displacement and per unit end slope: the
    /// homogeneous solution `n(a) = [e^{−βa}(cos βa + sin βa),
    /// e^{−βa} sin βa / β]`. By reciprocity it is also the end load (force,
    /// moment) that a unit force at `a` puts on the section.
    pub fn shape(&self, a: f64) -> [f64; 2] {
        let b = self.beta();
        let (e, c, s) = ((-b * a).exp(), (b * a).cos(), (b * a).sin());
        [e * (c + s), e * s / b]
    }

    /// `dn/da`.
    pub fn shape_slope(&self, a: f64) -> [f64; 2] {
        let b = self.beta();
        let (e, c, s) = ((-b * a).exp(), (b * a).cos(), (b * a).sin());
        [-2.0 * b * e * s, e * (c - s)]
    }

    /// The deflection at `a` under a unit force at `a0` of the semi-infinite
    /// beam clamped at its end (`w = dw/da = 0` there), m/N:
    /// `G(a − a0) − n(a) · [G(a0), β²/k · e^{−βa0} sin βa0]` (symmetric in
    /// `a`, `a0`). A wheel off the section sees the rail at
    /// `n(a) · [w₀ θ₀] + Σ_j Q_j w_c(a, a_j)`: the end's motion carried out
    /// plus the clamped beam's own deflection; at `a = 0` this is the end
    /// node's displacement, at large `a` the infinite beam's.
    pub fn clamped_influence(&self, a: f64, a0: f64) -> f64 {
        let b = self.beta();
        let n = self.shape(a);
        let t0 = b * b / self.modulus * (-b * a0).exp() * (b * a0).sin();
        self.influence(a - a0) - n[0] * self.influence(a0) - n[1] * t0
    }

    /// The clamped beam's compliance under a force at `a`,
    /// `c(a) = w_c(a, a) = β/(2k) · (1 + e^{−2βa}(cos 2βa − sin 2βa − 2))`,
    /// rising from 0 at the end to the infinite beam's `β/(2k)`, and its
    /// rate `dc/da = 4β²/k · e^{−2βa} sin² βa`.
    pub fn clamped_compliance(&self, a: f64) -> (f64, f64) {
        let (b, k) = (self.beta(), self.modulus);
        let (e, t) = ((-2.0 * b * a).exp(), 2.0 * b * a);
        let c = b / (2.0 * k) * (1.0 + e * (t.cos() - t.sin() - 2.0));
        let rate = 4.0 * b * b / k * e * (b * a).sin().powi(2);
        (c, rate)
    }

    /// The clamped beam's deflection at `a` under the continuing track's
    /// own weight: `w_∞ (1 − n₀(a))`.
    pub fn clamped_self_weight(&self, a: f64) -> f64 {
        self.self_weight_deflection * (1.0 - self.shape(a)[0])
    }
}

/// How the rails end vertically at the two ends of the flexible section.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "lowercase")]
pub enum RailEnds {
    /// On the static stiffness of the continuing track (a semi-infinite rail
    /// on the supports' foundation modulus, [the module docs](self)), so
    /// that a wheel crosses the section's end without a step (the default
    /// of a case, in both modes).
    Elastic,
    /// Pinned (`w = 0`; the seed's section 5).
    Pinned,
}

/// A point beyond an end of the section, on the static continuation
/// ([`TrackModel::end_point`]): the rail there is at
/// `coef · [w, ψ]_end + compliance · Q + self_weight + Σ Q_j w_c(a, a_j)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EndPoint {
    /// Distance beyond the end, m.
    pub a: f64,
    /// Beyond the start (`x < 0`) rather than the end?
    pub at_start: bool,
    /// The end node's `w` and `ψ_w` DOFs.
    pub dofs: [Option<usize>; 2],
    /// The rail's deflection per unit end `w` and `ψ_w`.
    pub coef: [f64; 2],
    /// `∂coef/∂x`.
    pub slope: [f64; 2],
    /// The clamped continuation's compliance under the wheel, m/N.
    pub compliance: f64,
    /// `∂compliance/∂x`, m/N per m.
    pub compliance_slope: f64,
    /// The clamped continuation's deflection under its own weight, m.
    pub self_weight: f64,
}

impl TrackModel {
    /// The static continuation of the track beyond the section's ends
    /// ([`super::continuation`]), or `None` when the rails are pinned there.
    pub fn continuation(&self) -> Option<Winkler> {
        self.continuation
    }

    /// Beyond the continuation's reach, the depth of the rail under each
    /// wheel but for its own force, m (down positive): the static
    /// deflection of the infinite track under its weight and the other
    /// wheels' static loads on the same rail ([`super::continuation`]); the
    /// wheel's own force adds `far_compliance · Q`. Zero when the rails are
    /// pinned (the seed's rigid track at the undeflected level). `wheels`:
    /// the position in the vehicle frame, the rail and the static load (N)
    /// of each wheel.
    pub fn off_section_levels(&self, wheels: &[(f64, Rail, f64)]) -> Vec<f64> {
        let Some(w) = self.continuation() else {
            return vec![0.0; wheels.len()];
        };
        (wheels.iter().enumerate())
            .map(|(c, &(x, rail, _))| {
                let loads = (wheels.iter().enumerate()).filter(|(j, o)| *j != c && o.1 == rail);
                w.self_weight_deflection
                    + loads.map(|(_, o)| o.2 * w.influence(x - o.0)).sum::<f64>()
            })
            .collect()
    }

    /// The infinite track's static compliance under a wheel beyond the
    /// continuation's reach, `β/(2k)` (m/N); `None` with pinned ends (rigid
    /// track).
    pub fn far_compliance(&self) -> Option<f64> {
        self.continuation().map(|w| w.influence(0.0))
    }

    /// A point on `rail` beyond the section's end within the continuation's
    /// reach ([`super::continuation`]): `None` inside the section, beyond
    /// the reach, or when the rails are pinned.
    pub fn end_point(&self, rail: Rail, x: f64) -> Option<EndPoint> {
        let w = self.continuation()?;
        let (x0, x1) = self.rail_range();
        let (node, a, outward) = if x <= x0 {
            (0, x0 - x, -1.0)
        } else if x >= x1 {
            (self.node_x.len() - 1, x - x1, 1.0)
        } else {
            return None;
        };
        if a > w.reach() {
            return None;
        }
        let d = &self.rail_dofs[node][rail.index()];
        let (n, dn) = (w.shape(a), w.shape_slope(a));
        let (c, dc) = w.clamped_compliance(a);
        // θ is the outward slope: −ψ at the start, ψ at the end; and
        // d/dx = outward · d/da.
        Some(EndPoint {
            a,
            at_start: node == 0,
            dofs: [d[RailDof::W as usize], d[RailDof::PsiW as usize]],
            coef: [n[0], outward * n[1]],
            slope: [outward * dn[0], dn[1]],
            compliance: c,
            compliance_slope: outward * dc,
            self_weight: w.clamped_self_weight(a),
        })
    }

    /// The static part of the rail's depth at `ep` (see [`EndPoint`]): the
    /// continuation's deflection under its own weight and under the other
    /// wheels on the same rail beyond the same end, `others` as (x, static
    /// load N), m.
    pub fn end_level(&self, ep: &EndPoint, others: impl Iterator<Item = (f64, f64)>) -> f64 {
        let (Some(w), (x0, x1)) = (self.continuation(), self.rail_range()) else {
            return 0.0;
        };
        let loads: f64 = others
            .map(|(x, q)| {
                let a = if ep.at_start { x0 - x } else { x - x1 };
                if a > 0.0 {
                    q * w.clamped_influence(ep.a, a)
                } else {
                    0.0
                }
            })
            .sum();
        ep.self_weight + loads
    }
}

/// The static continuation of the track beyond the section's ends
/// ([`super::continuation`]): the pad and the ballast (`kb` per sleeper
/// end) in series per rail seat, smeared over the spacing; the far-field
/// deflection of the rail under the rail's weight (through pad and
/// ballast) and half the sleeper's (through the ballast).
pub(super) fn continuation(params: &TrackParams, kb: f64, ei: f64) -> Winkler {
    let kp = params.pad.vertical.stiffness.0;
    let s = params.sleeper.spacing.0;
    let rail_weight = params.rail.mass_per_length.0 * GRAVITY * s;
    let sleeper_weight = 0.5 * params.sleeper.mass.0 * GRAVITY;
    Winkler {
        ei,
        modulus: kp * kb / (kp + kb) / s,
        spacing: s,
        self_weight_deflection: rail_weight / kp + (rail_weight + sleeper_weight) / kb,
    }
}

/// Adds the continuing track's static stiffness and the load of its weight
/// at the first and last rail node of both rails (vertical plane).
pub(super) fn add_elastic_ends(
    km: &mut Triplets,
    gravity: &mut [f64],
    rail_dofs: &[[[Option<usize>; 5]; 2]],
    winkler: &Winkler,
) {
    let k = winkler.end_stiffness();
    let w_inf = winkler.self_weight_deflection;
    let last = rail_dofs.len() - 1;
    // ξ runs outward: against x at the first node, along x at the last.
    for (node, outward) in [(0, -1.0), (last, 1.0)] {
        for r in 0..2 {
            let d = &rail_dofs[node][r];
            let dofs = [d[RailDof::W as usize], d[RailDof::PsiW as usize]];
            // The continuation's foundation starts at the end node, one bay
            // beyond the last sleeper, whose support reaches only half a bay
            // out: the half bay between is a spring at the end node.
            let half_bay = 0.5 * winkler.modulus * winkler.spacing;
            let block = [
                [k[0][0] + half_bay, outward * k[0][1]],
                [outward * k[1][0], k[1][1]],
            ];
            km.add_block(&dofs, &block);
            for (dof, row) in dofs.iter().zip(block) {
                if let Some(dof) = dof {
                    gravity[*dof] += row[0] * w_inf;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rail() -> Winkler {
        // 60E1 (EI = 210 GPa × 30.38e-6 m⁴) on 60 kN/mm at 0.65 m.
        Winkler {
            ei: 210e9 * 30.38e-6,
            modulus: 60e6 / 0.65,
            self_weight_deflection: 0.0,
            spacing: 0.65,
        }
    }

    /// The end stiffness against the semi-infinite beam's closed forms
    /// (Hetényi): an end force `P` with the end free to rotate deflects it
    /// by `2βP/k`; with the end clamped (θ = 0) it is the symmetric half of
    /// the infinite beam under `2P`, `w₀ = 2P·β/(2k) = βP/k`; and the
    /// infinite beam's own influence at the load is `β/(2k)`.
    #[test]
    fn end_stiffness_reproduces_the_semi_infinite_beam() {
        let w = rail();
        let (k, b) = (w.modulus, w.beta());
        let m = w.end_stiffness();
        let p = 1e5;
        // Free rotation: condense θ out.
        let k_free = m[0][0] - m[0][1] * m[1][0] / m[1][1];
        assert!((p / k_free - 2.0 * b * p / k).abs() < 1e-12 * p / k_free);
        // Clamped rotation.
        assert!((p / m[0][0] - b * p / k).abs() < 1e-12 * p / m[0][0]);
        assert!((w.influence(0.0) - b / (2.0 * k)).abs() < 1e-18);
    }

    /// The continuation is exact for a section that is itself a Winkler
    /// beam: joined to the mirror-image end stiffness, a force at any
    /// distance `a` beyond the joint deflects the rail under it by the
    /// infinite beam's `β/(2k)`; a force at `a0` deflects the rail at `a`
    /// by `G(a − a0)`; and the clamped compliance and its rate agree with
    /// `clamped_influence` and a finite difference.
    #[test]
    fn continuation_joined_to_its_mirror_is_the_infinite_beam() {
        let w = rail();
        let k = w.end_stiffness();
        // The section's end stiffness in the continuation's outward
        // coordinates (its own outward slope is the opposite one).
        let kk = [[2.0 * k[0][0], 0.0], [0.0, 2.0 * k[1][1]]];
        let solve = |f: [f64; 2]| [f[0] / kk[0][0], f[1] / kk[1][1]];
        let g0 = w.influence(0.0);
        for a0 in [0.0, 0.2, 0.9, 2.5, 6.0] {
            let u = solve(w.shape(a0));
            for a in [0.0, 0.4, 1.3, 3.0] {
                let n = w.shape(a);
                let total = n[0] * u[0] + n[1] * u[1] + w.clamped_influence(a, a0);
                let want = w.influence(a - a0);
                assert!(
                    (total - want).abs() < 1e-9 * g0,
                    "a {a} a0 {a0}: {total} vs {want}"
                );
                let sym = w.clamped_influence(a0, a) - w.clamped_influence(a, a0);
                assert!(sym.abs() < 1e-12 * g0);
            }
            let (c, rate) = w.clamped_compliance(a0);
            assert!((c - w.clamped_influence(a0, a0)).abs() < 1e-12 * g0);
            let h = 1e-6;
            let fd = (w.clamped_compliance(a0 + h).0 - w.clamped_compliance(a0 - h.min(a0)).0)
                / (h + h.min(a0));
            assert!((rate - fd).abs() < 1e-6 * g0, "{rate} vs {fd}");
            let ns = w.shape_slope(a0);
            let fd0 = (w.shape(a0 + h)[0] - w.shape(a0 - h.min(a0))[0]) / (h + h.min(a0));
            let fd1 = (w.shape(a0 + h)[1] - w.shape(a0 - h.min(a0))[1]) / (h + h.min(a0));
            assert!((ns[0] - fd0).abs() < 1e-5 && (ns[1] - fd1).abs() < 1e-5);
        }
        assert_eq!(w.clamped_compliance(0.0).0, 0.0);
        assert!((w.clamped_compliance(w.reach()).0 / g0 - 1.0).abs() < 1e-6);
    }

    /// The influence line is the infinite beam's: its integral over the line
    /// is `1/k` (a uniform load `q` deflects it by `q/k`), and it crosses
    /// zero at `βx = 3π/4`.
    #[test]
    fn influence_line_integrates_to_the_foundation_compliance() {
        let w = rail();
        let (n, len) = (200_000, 40.0);
        let h = 2.0 * len / n as f64;
        let sum: f64 = (0..n)
            .map(|i| w.influence(-len + (i as f64 + 0.5) * h) * h)
            .sum();
        assert!((sum * w.modulus - 1.0).abs() < 1e-6, "{}", sum * w.modulus);
        let x0 = 0.75 * std::f64::consts::PI / w.beta();
        assert!(w.influence(x0).abs() < 1e-15);
    }
}
