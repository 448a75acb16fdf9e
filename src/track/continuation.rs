//! The track beyond the flexible section: a rail on a continuous
//! (Winkler) foundation equivalent to the discrete supports, statically
//! exact and dynamically with the mass and damping that move with it.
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
//! Three things make it the section's continuation and not merely a
//! spring:
//!
//! - **its foundation is the section's equivalent** ([`section_compliance`]):
//!   the modulus whose infinite beam has the discrete section's mean
//!   compliance under a wheel, not the seats' stiffness smeared over the
//!   spacing (7.6 % stiffer: a step of 0.06 mm in the level under a
//!   wheel at the end);
//! - **the half bay between the end node and the last sleeper** carries
//!   that foundation on the section's own rail elements (a consistent
//!   `∫ N Nᵀ dx`), not as a spring lumped at the end node, which left the
//!   end bay 7 % softer than the section's;
//! - **the end has the continuation's mass and damping** condensed on its
//!   static modes ([`Winkler::mode_integrals`]), and a wheel beyond the end rides
//!   on the continuation's moving mass (`solver::support`), so that a wheel leaving the section's dynamic
//!   track does not ring on a massless, undamped spring.
//!
//! **Laterally and in roll** (the full model) the rails continue in the
//! same way, with the end's mass and damping and, under a wheel beyond
//! the end, the continuation's moving mass (`solver::support`):
//!
//! - laterally the sleepers couple the two rails (they slide on the
//!   ballast but do not yaw), so the continuation is a pair of Winkler
//!   beams ([`LateralPair`]): the rails moving the same way rest on their
//!   pads in series with the lateral ballast, moving opposite ways on
//!   their pads alone, a modulus 5.1 times higher (60E1 on 280 kN/mm
//!   pads and 50 kN/mm lateral ballast); each calibrated to the
//!   section's mean compliance under such a pair of forces. A
//!   rail's end carries `½ (K_s + K_a)`, the two rails' ends are coupled
//!   by `½ (K_s − K_a)`; a wheel beyond an end sees its rail at
//!   `½ (n_s + n_a) · [v ψ_v]_this + ½ (n_s − n_a) · [v ψ_v]_other +
//!   ½ (c_s + c_a) Y + ½ (c_s − c_a) Y_other`, `Y_other` the lateral force
//!   of the other wheel of its wheelset (the wheelsets' mutual influence
//!   beyond the ends is left out: `e^{−βx}(cos βx + sin βx)` is below 1 %
//!   at a bogie's wheelbase); beyond the reach the rails are at their
//!   undeflected line with the infinite pair's compliances;
//! - in roll each rail is a torsion bar on the pads' roll stiffness
//!   ([`Torsion`], calibrated likewise; the sleeper's roll on the ballast
//!   is two orders stiffer and left out): end stiffness `(GJ k_φ)^½`, the
//!   roll beyond the end `e^{−λa} φ_end + (1 − e^{−2λa}) M / (2 (GJ
//!   k_φ)^½)`.
//!
//! Without them (the rails pinned laterally and in roll at the ends and
//! rigid beyond, the previous state) the rail head stepped by about half a
//! millimetre laterally where a curving wheel left the section: the
//! lateral force at the exit was 40.1 kN against the zone's 34.4 kN. Static
//! beyond the end (a massless compliance), the rail's lateral rate under
//! a wheel follows the creep forces within a step (its loop gain through
//! the creepage is tens), which stalls the contact iteration in flange
//! contact over irregularities: the moving mass is what makes it a
//! track. The
//! full method uses the vertical continuation as the vertical method does,
//! with the vehicle's vertical datum at the far track's static depth under
//! it (`q = 0` is the vehicle at rest on the track it starts on).
//!
//! Measured (`tests/it/transitions.rs`), class 91 at 201 km/h on sound
//! 100 kN/mm track, the largest wheel force anywhere in the run against
//! the monitored zone's largest:
//!
//! | | pinned | smeared, massless | vertical continuation | now |
//! |---|---|---|---|---|
//! | vertical, tangent | 2.4 | 1.087 (just beyond the exit) | 1.029 (entry, over the first sleeper) | 1.029 |
//! | full, 1200 m curve, 150 mm cant | 3.0 | 1.10 | 1.019 | 1.035 (entry, over the first sleeper) |
//! | full, lateral wheel force | 3.0 | 1.25 | 1.166 (exit) | 1.000 (in the zone) |
//!
//! The zone's largest wheel force is itself 5–6 % over the static load
//! (the sleeper-passing ripple; 5.2 % vertically and 8.3 % laterally in
//! the curve, over the mean along the zone). The peak pad and ballast forces change by at most 1.0 %
//! from one sleeper to the next in the zone (4.3 % pinned); a load over
//! the first sleeper deflects the rail 0.3 % less than one mid-section
//! (15 % less pinned); a slow load far out on the continuation is at the
//! section's mean level within 0.01 %.

use super::beam::PlanarBeam;
use super::lateral_ends::{LateralPair, Torsion};
use super::model::{RailDof, RailPoint, TrackError, TrackModel, TrackOptions, element_dofs};
use super::params::TrackParams;
use crate::frame::{GRAVITY, Rail};
use crate::sparse::{SpdFactor, Triplets};

/// The rail's bending plane a continuation is in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Plane {
    /// `w`, `ψ_w`: the rail's vertical bending on the pads and ballast.
    Vertical,
    /// `v`, `ψ_v`: the rail's lateral bending on the lateral pads and the
    /// sleepers' lateral ballast resistance.
    Lateral,
}

impl Plane {
    /// The displacement and slope DOFs of the plane.
    pub fn dofs(self) -> [RailDof; 2] {
        match self {
            Plane::Vertical => [RailDof::W, RailDof::PsiW],
            Plane::Lateral => [RailDof::V, RailDof::PsiV],
        }
    }
}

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
    /// The track's mass per length of one rail as a wheel's slow motion
    /// moves it (the rail's, and the sleeper's half moving with the pad and
    /// ballast in series), kg/m ([`Winkler::moving_mass`]).
    pub mass: f64,
    /// The support's damping per length of one rail likewise, N·s/m².
    pub damping: f64,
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

    /// `∫₀^∞ n nᵀ da` of the end's static modes ([`Winkler::shape`]):
    /// `[[3/(4β), 1/(4β²)], [1/(4β²), 1/(8β³)]]`, the consistent mass and
    /// damping of the continuation per unit `m'`, `c'` at its end.
    pub fn mode_integrals(&self) -> [[f64; 2]; 2] {
        let b = self.beta();
        [
            [0.75 / b, 0.25 / (b * b)],
            [0.25 / (b * b), 0.125 / (b * b * b)],
        ]
    }

    /// The mass and damping that move with the rail under a wheel on the
    /// infinite track, `(1.5 m'/β, 1.5 c'/β)` (kg, N·s/m): Rayleigh's
    /// single mode, the static influence line `φ = G(x)/G(0)` as the shape,
    /// `∫ φ² dx = 1.5/β`. They are also the low-frequency expansion of the
    /// point receptance of the beam on a Kelvin foundation of mass `m'` per
    /// length: `1/α(ω) = 8EIλ³`, `λ⁴ = (k + iωc' − ω²m')/4EI`, gives
    /// `1/α ≈ 2k/β + iω (3/2) c'/β − ω² (3/2) m'/β`.
    pub fn moving_mass(&self) -> (f64, f64) {
        let f = 1.5 / self.beta();
        (f * self.mass, f * self.damping)
    }

    /// The clamped beam's deflection at `a` under the continuing track's
    /// own weight: `w_∞ (1 − n₀(a))`.
    pub fn clamped_self_weight(&self, a: f64) -> f64 {
        self.self_weight_deflection * (1.0 - self.shape(a)[0])
    }
}

/// How the rails end at the two ends of the flexible section.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "lowercase")]
pub enum RailEnds {
    /// On the continuing track (a semi-infinite rail on the supports'
    /// equivalent foundation, vertically and, in the full model, laterally
    /// and in roll, [the module docs](self)), so that a wheel crosses the
    /// section's end without a step (the default of a case, in both
    /// modes).
    Elastic,
    /// Pinned (`v = w = φ = 0`; the seed's section 5).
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
    /// The end node's `w` and `ψ_w` DOFs (vertically; laterally `v` and
    /// `ψ_v` of this rail's and then the other rail's end node; in roll
    /// `φ` alone). Unused slots are `None`.
    pub dofs: [Option<usize>; 4],
    /// The rail's deflection per unit of each of `dofs`.
    pub coef: [f64; 4],
    /// `∂coef/∂x`.
    pub slope: [f64; 4],
    /// The clamped continuation's compliance under the wheel, m/N.
    pub compliance: f64,
    /// Laterally, the clamped continuation's compliance under the other
    /// wheel of the wheelset (on the other rail at the same `a`), m/N;
    /// zero vertically and in roll.
    pub cross_compliance: f64,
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
        self.point_beyond(&self.continuation()?, Plane::Vertical, rail, x)
    }

    /// The end node beyond which `x` lies, its distance `a` beyond it and
    /// the outward direction (−1 at the start); `None` on the section.
    pub(super) fn beyond(&self, x: f64) -> Option<(usize, f64, f64)> {
        let (x0, x1) = self.rail_range();
        if x <= x0 {
            Some((0, x0 - x, -1.0))
        } else if x >= x1 {
            Some((self.node_x.len() - 1, x - x1, 1.0))
        } else {
            None
        }
    }

    fn point_beyond(&self, w: &Winkler, plane: Plane, rail: Rail, x: f64) -> Option<EndPoint> {
        let (node, a, outward) = self.beyond(x)?;
        if a > w.reach() {
            return None;
        }
        let d = &self.rail_dofs[node][rail.index()];
        let (n, dn) = (w.shape(a), w.shape_slope(a));
        let (c, dc) = w.clamped_compliance(a);
        let [u, psi] = plane.dofs();
        // θ is the outward slope: −ψ at the start, ψ at the end; and
        // d/dx = outward · d/da.
        Some(EndPoint {
            a,
            at_start: node == 0,
            dofs: [d[u as usize], d[psi as usize], None, None],
            coef: [n[0], outward * n[1], 0.0, 0.0],
            slope: [outward * dn[0], dn[1], 0.0, 0.0],
            compliance: c,
            compliance_slope: outward * dc,
            cross_compliance: 0.0,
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

/// The continuation of the track beyond the section's ends
/// ([`super::continuation`]). Its foundation modulus is the equivalent
/// of the discrete section's: the modulus `k` whose infinite beam has the
/// section's mean compliance under a wheel, `β/(2k) = ḡ`
/// ([`section_compliance`]), `k = ((4EI)^(−¼) / 2ḡ)^(4/3)`. Smearing the
/// pad and ballast in series per rail seat over the spacing instead
/// (`k_seat / s`) gives a rail 7.6 % stiffer than the section's mean (60E1
/// on 100 kN/mm ballast, the rail's level under 107.5 kN and the track's
/// weight: 0.763 mm far out against the section's mean 0.826 mm), because
/// between sleepers the rail bends (and shears) over its discrete supports:
/// a wheel crossing the end then meets a step of 0.06 mm in the level
/// under it, which at 201 km/h rings the class 91's wheelsets at their
/// ~48 Hz bounce on the track. The
/// far-field deflection of the rail under the track's weight is the
/// discrete track's (the rail's weight through pad and ballast, half the
/// sleeper's through the ballast). The mass and damping that move with the
/// rail are those of a slow motion, the sleeper's half moving by
/// `r = kp/(kp + kb)` of the rail: `m' = m_r + r² m_s/2s`,
/// `c' = ((1 − r)² c_p + r² c_b)/s` (Rayleigh, below the sleeper's
/// resonance on pad and ballast).
pub(super) fn continuation(
    params: &TrackParams,
    options: &TrackOptions,
    cb: f64,
    [ei, ei_lateral, gj]: [f64; 3],
    [lateral, roll]: [bool; 2],
) -> Result<(Winkler, Option<LateralPair>, Option<Torsion>), TrackError> {
    let kb = options.ballast_stiffness;
    let kp = params.pad.vertical.stiffness.0;
    let cp = params.pad.vertical.damping.0;
    let s = params.sleeper.spacing.0;
    let rail_weight = params.rail.mass_per_length.0 * GRAVITY * s;
    let sleeper_weight = 0.5 * params.sleeper.mass.0 * GRAVITY;
    let kinds = [true, lateral, lateral, roll];
    let [g, g_sym, g_anti, g_roll] = section_compliance(params, options, kinds)?;
    let g_lateral = [g_sym, g_anti];
    let moving = |kp: f64, kb: f64, cp: f64, cb: f64| {
        let r = kp / (kp + kb);
        (
            params.rail.mass_per_length.0 + r * r * 0.5 * params.sleeper.mass.0 / s,
            ((1.0 - r).powi(2) * cp + r * r * cb) / s,
        )
    };
    let equivalent = |ei: f64, g: f64| ((4.0 * ei).powf(-0.25) / (2.0 * g)).powf(4.0 / 3.0);
    let (mass, damping) = moving(kp, kb, cp, cb);
    let vertical = Winkler {
        ei,
        modulus: equivalent(ei, g),
        spacing: s,
        self_weight_deflection: rail_weight / kp + (rail_weight + sleeper_weight) / kb,
        mass,
        damping,
    };
    let lateral = lateral.then(|| {
        let (pad, ballast) = (&params.pad.lateral, &params.ballast.lateral);
        let mode = |g: f64, (mass, damping): (f64, f64)| Winkler {
            ei: ei_lateral,
            modulus: equivalent(ei_lateral, g),
            spacing: s,
            self_weight_deflection: 0.0,
            mass,
            damping,
        };
        let (kp, cp) = (pad.stiffness.0, pad.damping.0);
        LateralPair {
            symmetric: mode(
                g_lateral[0],
                moving(kp, ballast.stiffness.0, cp, ballast.damping.0),
            ),
            // The sleepers stay: the rail alone on its pads.
            antisymmetric: mode(g_lateral[1], (params.rail.mass_per_length.0, cp / s)),
        }
    });
    // `1/(2 (GJ k_φ)^½) = ḡ_φ`; the sleeper's roll on the ballast is two
    // orders stiffer than the pad's, so only the rail moves.
    let roll = roll.then(|| Torsion {
        gj,
        modulus: 1.0 / (4.0 * gj * g_roll * g_roll),
        inertia: params.rail.roll_inertia_per_length(),
        damping: params.pad.roll.damping.0 / s,
    });
    Ok((vertical, lateral, roll))
}

/// Sleepers of the sound section on which [`section_compliance`] is taken.
const CALIBRATION_SLEEPERS: usize = 24;

/// Positions per bay over which [`section_compliance`] is averaged.
const CALIBRATION_POSITIONS: usize = 16;

/// The section's mean static compliance under a wheelset, vertical,
/// lateral symmetric and antisymmetric (m/N, [`LateralPair`]) and in roll
/// (rad/(N·m)): the displacement of the left rail under a unit force
/// (moment) on each rail (laterally both the same way, then opposite
/// ways), with the rail's
/// local compliance inside its element, averaged over 16 positions evenly
/// spread over the middle bay of a sound, pinned section of 24 sleepers
/// with the section's rail elements and (mean) ballast stiffness. Those
/// not asked for in `kinds` are zero.
pub fn section_compliance(
    params: &TrackParams,
    options: &TrackOptions,
    kinds: [bool; 4],
) -> Result<[f64; 4], TrackError> {
    let sound = TrackOptions {
        sleepers: CALIBRATION_SLEEPERS,
        gaps: Vec::new(),
        ballast_factors: Vec::new(),
        ends: RailEnds::Pinned,
        ..options.clone()
    };
    let m = TrackModel::new(params, &sound)?;
    let mut factor = SpdFactor::new(&m.stiffness, "track stiffness")?;
    let (s, mid) = (m.spacing, m.sleeper_x(CALIBRATION_SLEEPERS / 2));
    let mut sum = [0.0; 4];
    for j in 0..CALIBRATION_POSITIONS {
        let x = mid + (j as f64 + 0.5) / CALIBRATION_POSITIONS as f64 * s;
        let pts = [Rail::Left, Rail::Right].map(|r| m.rail_point(r, x).expect("mid-section"));
        for (k, total) in sum.iter_mut().enumerate().filter(|(k, _)| kinds[*k]) {
            // The displacement (vertical, lateral, roll) of a rail point.
            let pick = |pt: &RailPoint| -> (Vec<(Option<usize>, f64)>, f64) {
                match k {
                    0 => (
                        pt.w_dofs.into_iter().zip(pt.w_shape).collect(),
                        pt.w_local_compliance,
                    ),
                    1 | 2 => (
                        pt.v_dofs.into_iter().zip(pt.v_shape).collect(),
                        pt.v_local_compliance,
                    ),
                    _ => (pt.roll_dofs.into_iter().zip(pt.roll_shape).collect(), 0.0),
                }
            };
            let mut u = vec![0.0; m.n_dof];
            // Kind 2: the right rail's lateral force opposes the left's.
            for (pt, sign) in pts.iter().zip([1.0, if k == 2 { -1.0 } else { 1.0 }]) {
                for (d, n) in pick(pt).0 {
                    if let Some(d) = d {
                        u[d] += sign * n;
                    }
                }
            }
            factor.solve_in_place(&mut u);
            let (shape, local) = pick(&pts[0]);
            let w: f64 = shape.iter().filter_map(|(d, n)| d.map(|d| n * u[d])).sum();
            *total += w + local;
        }
    }
    Ok(sum.map(|v| v / CALIBRATION_POSITIONS as f64))
}

/// Adds the continuing track's stiffness, mass and damping and the load of
/// its weight at the first and last rail node of both rails, in `plane`
/// (the lateral continuation has no weight to carry). `modes` are the
/// continuations of the rails' symmetric and antisymmetric motion (the
/// same one vertically, where the rails are not coupled; laterally the
/// sleepers couple them, [`LateralPair`]): rail `L` and `R` carry
/// `½ (K_s + K_a)` each and `½ (K_s − K_a)` between them. The mass and
/// damping are the continuation's own, condensed on
/// the end's static modes (Rayleigh–Ritz with `n(a)` as the shapes):
/// `M = m' ∫₀^∞ n nᵀ da`, `C = c' ∫₀^∞ n nᵀ da`, with
///
/// ```text
/// ∫ n nᵀ da = | 3/(4β)    1/(4β²) |
///             | 1/(4β²)   1/(8β³) |
/// ```
///
/// so that the end responds to a load at the frequencies of a wheel's
/// bounce as the continuing track does, not as a massless, undamped spring
/// (the static solution is unchanged); the half bay between the end node
/// and the last sleeper carries the continuation's foundation on the
/// section's own elements ([`half_bays`]).
pub(super) fn add_elastic_ends(
    [km, cm, mm]: [&mut Triplets; 3],
    gravity: &mut [f64],
    rail_dofs: &[[[Option<usize>; 5]; 2]],
    (plane, modes, beam): (Plane, [&Winkler; 2], &PlanarBeam),
    rail_mass: f64,
) {
    let [u, psi] = plane.dofs();
    let w_inf = modes[0].self_weight_deflection;
    let last = rail_dofs.len() - 1;
    // ξ runs outward: against x at the first node, along x at the last.
    for (node, outward) in [(0, -1.0), (last, 1.0)] {
        let d = &rail_dofs[node];
        let dofs = [
            d[0][u as usize],
            d[0][psi as usize],
            d[1][u as usize],
            d[1][psi as usize],
        ];
        let block = |f: &dyn Fn(&Winkler) -> [[f64; 2]; 2]| {
            let [s, a] = modes.map(|w| {
                let m = f(w);
                [[m[0][0], outward * m[0][1]], [outward * m[1][0], m[1][1]]]
            });
            pair::<2, 4>(&s, &a)
        };
        let stiff = block(&|w| w.end_stiffness());
        km.add_block(&dofs, &stiff);
        mm.add_block(&dofs, &block(&|w| scaled(&w.mode_integrals(), w.mass)));
        cm.add_block(&dofs, &block(&|w| scaled(&w.mode_integrals(), w.damping)));
        for (dof, row) in dofs.iter().zip(stiff) {
            if let Some(dof) = dof {
                gravity[*dof] += (row[0] + row[2]) * w_inf;
            }
        }
    }
    let shared = (plane, modes, beam);
    half_bays([km, cm, mm], gravity, rail_dofs, shared, rail_mass);
}

/// `q · m`.
fn scaled<const N: usize>(m: &[[f64; N]; N], q: f64) -> [[f64; N]; N] {
    m.map(|row| row.map(|v| q * v))
}

/// The elements of the half bay between an end node and the last sleeper
/// (`spacing / 2` of rail from the end, elements of length `le`, at most
/// `n_el`): each one's index counted from the end and the length of it the
/// half bay covers (outward distance `[e le, e le + span]`).
pub(super) fn half_bay_spans(
    le: f64,
    spacing: f64,
    n_el: usize,
) -> impl Iterator<Item = (usize, f64)> {
    let half = 0.5 * spacing;
    (0..n_el)
        .take_while(move |&e| (e as f64) * le < half - 1e-9 * le)
        .map(move |e| (e, ((e + 1) as f64 * le).min(half) - e as f64 * le))
}

/// The block of two rails `[L, R]` coupled through their symmetric (`s`)
/// and antisymmetric (`a`) modes: `½ (s + a)` on each rail, `½ (s − a)`
/// between them. `M = 2N`.
pub(super) fn pair<const N: usize, const M: usize>(
    s: &[[f64; N]; N],
    a: &[[f64; N]; N],
) -> [[f64; M]; M] {
    debug_assert_eq!(M, 2 * N);
    let mut out = [[0.0; M]; M];
    for i in 0..N {
        for j in 0..N {
            let (own, cross) = (0.5 * (s[i][j] + a[i][j]), 0.5 * (s[i][j] - a[i][j]));
            out[i][j] = own;
            out[N + i][N + j] = own;
            out[i][N + j] = cross;
            out[N + i][j] = cross;
        }
    }
    out
}

/// The continuation's foundation starts at the end node, one bay beyond
/// the last sleeper, whose support reaches only half a bay out: the half
/// bay between carries the continuation's foundation (stiffness `k`, the
/// support's mass `m' − m_r` and damping `c'` per length, per mode as in
/// [`add_elastic_ends`]) on the section's own rail elements (consistent
/// matrices `∫ N Nᵀ dx` by Gauss–Legendre, exact for the cubic shapes),
/// with its weight's load.
fn half_bays(
    [km, cm, mm]: [&mut Triplets; 3],
    gravity: &mut [f64],
    rail_dofs: &[[[Option<usize>; 5]; 2]],
    (plane, modes, beam): (Plane, [&Winkler; 2], &PlanarBeam),
    rail_mass: f64,
) {
    // 4-point Gauss–Legendre on [0, 1].
    const G: [(f64, f64); 4] = [
        (0.069_431_844_202_973_71, 0.173_927_422_568_726_93),
        (0.330_009_478_207_571_9, 0.326_072_577_431_273_07),
        (0.669_990_521_792_428_1, 0.326_072_577_431_273_07),
        (0.930_568_155_797_026_3, 0.173_927_422_568_726_93),
    ];
    let le = beam.length;
    let n_el = rail_dofs.len() - 1;
    let preload = modes[0].modulus * modes[0].self_weight_deflection;
    for (e, span) in half_bay_spans(le, modes[0].spacing, n_el) {
        for at_start in [true, false] {
            let el = if at_start { e } else { n_el - 1 - e };
            let mut nn = [[0.0; 4]; 4];
            let mut n1 = [0.0; 4];
            for (t, wt) in G {
                let dist = e as f64 * le + t * span;
                let xi = if at_start {
                    dist / le - e as f64
                } else {
                    (e + 1) as f64 - dist / le
                };
                let n = beam.shape_w(xi);
                for i in 0..4 {
                    n1[i] += wt * span * n[i];
                    for j in 0..4 {
                        nn[i][j] += wt * span * n[i] * n[j];
                    }
                }
            }
            let [l, r] = [0, 1].map(|r| element_dofs(rail_dofs, el, r, plane));
            let dofs = [l[0], l[1], l[2], l[3], r[0], r[1], r[2], r[3]];
            for (dof, n) in dofs.iter().zip(n1.iter().chain(&n1)) {
                if let Some(dof) = dof {
                    gravity[*dof] += preload * n;
                }
            }
            let block = |f: &dyn Fn(&Winkler) -> f64| {
                let [s, a] = modes.map(|w| scaled(&nn, f(w)));
                pair::<4, 8>(&s, &a)
            };
            km.add_block(&dofs, &block(&|w| w.modulus));
            cm.add_block(&dofs, &block(&|w| w.damping));
            mm.add_block(&dofs, &block(&|w| w.mass - rail_mass));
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
            mass: 60.2,
            damping: 0.0,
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

    /// The end's mode integrals against a quadrature of `n(a) n(a)ᵀ`.
    #[test]
    fn mode_integrals_match_a_quadrature() {
        let w = rail();
        let (n, len) = (400_000, 40.0);
        let h = len / n as f64;
        let mut q = [[0.0; 2]; 2];
        for i in 0..n {
            let s = w.shape((i as f64 + 0.5) * h);
            for r in 0..2 {
                for c in 0..2 {
                    q[r][c] += s[r] * s[c] * h;
                }
            }
        }
        let m = w.mode_integrals();
        for r in 0..2 {
            for c in 0..2 {
                assert!((q[r][c] / m[r][c] - 1.0).abs() < 1e-6, "{q:?} vs {m:?}");
            }
        }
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
