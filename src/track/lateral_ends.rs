//! The lateral and roll continuations of the track beyond the flexible
//! section's ends (the full model; [`super::continuation`] is the
//! vertical one and describes the whole): the two rails' lateral bending
//! as a pair of Winkler beams coupled through the sleepers
//! ([`LateralPair`]), and each rail's roll as a torsion bar on its pads
//! ([`Torsion`]).

use super::continuation::{EndPoint, Plane, Winkler, half_bay_spans};
use super::model::{RailDof, TrackModel};
use crate::frame::Rail;
use crate::sparse::Triplets;

/// The lateral continuation of the two rails. Laterally the rails are
/// coupled through the sleepers, which slide on the ballast but do not
/// yaw: when both rails move the same way (the symmetric mode) each rests
/// on its pads in series with the sleepers' lateral ballast resistance;
/// when they move apart (the antisymmetric mode) the sleepers stay and
/// each rests on its pads alone, several times stiffer. Each mode is a
/// Winkler beam; a rail is half the sum of the two, and a force on one
/// rail moves the other by half their difference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LateralPair {
    /// Both rails the same way.
    pub symmetric: Winkler,
    /// The rails opposite ways.
    pub antisymmetric: Winkler,
}

impl LateralPair {
    /// The two modes, symmetric first.
    pub fn modes(&self) -> [&Winkler; 2] {
        [&self.symmetric, &self.antisymmetric]
    }

    /// The farther of the two modes' reaches, m.
    pub fn reach(&self) -> f64 {
        self.symmetric.reach().max(self.antisymmetric.reach())
    }

    /// The clamped continuation's compliance at `a` under a wheel's own
    /// lateral force, and from the other wheel of its wheelset at the same
    /// `a` on the other rail (m/N), with their rates along `a`.
    pub fn clamped_compliances(&self, a: f64) -> [(f64, f64); 2] {
        let (s, ds) = self.symmetric.clamped_compliance(a);
        let (t, dt) = self.antisymmetric.clamped_compliance(a);
        [
            (0.5 * (s + t), 0.5 * (ds + dt)),
            (0.5 * (s - t), 0.5 * (ds - dt)),
        ]
    }

    /// The infinite track's lateral compliances far out: own and across
    /// the wheelset (m/N).
    pub fn far_compliances(&self) -> [f64; 2] {
        let (s, t) = (
            self.symmetric.influence(0.0),
            self.antisymmetric.influence(0.0),
        );
        [0.5 * (s + t), 0.5 * (s - t)]
    }
}

/// The continuation of one rail in roll: a semi-infinite torsion bar
/// (`GJ`) on a rotational foundation (`k_φ` per length, the pads' roll
/// stiffness smeared to the section's equivalent). The roll `φ(a) = φ₀
/// e^{−λa}`, `λ = (k_φ/GJ)^½`, so the end's stiffness is `(GJ k_φ)^½`;
/// the infinite bar's roll under a moment `M` is `M / (2 (GJ k_φ)^½)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Torsion {
    /// Torsional stiffness `GJ`, N·m².
    pub gj: f64,
    /// Rotational foundation modulus `k_φ`, N·m/rad per m.
    pub modulus: f64,
    /// The rail's roll inertia per length, kg·m.
    pub inertia: f64,
    /// The pads' roll damping per length, N·m·s/rad per m.
    pub damping: f64,
}

impl Torsion {
    /// `λ = (k_φ/GJ)^½`, 1/m.
    pub fn lambda(&self) -> f64 {
        (self.modulus / self.gj).sqrt()
    }

    /// The end's roll stiffness `(GJ k_φ)^½`, N·m/rad.
    pub fn end_stiffness(&self) -> f64 {
        (self.gj * self.modulus).sqrt()
    }

    /// The roll at `a` beyond the end per unit end roll, `e^{−λa}` (and by
    /// reciprocity the end moment of a unit moment at `a`).
    pub fn shape(&self, a: f64) -> f64 {
        (-self.lambda() * a).exp()
    }

    /// The roll under a unit moment at `a` of the bar held at its end
    /// (`φ(0) = 0`): `(1 − e^{−2λa}) / (2 (GJ k_φ)^½)`, rad/(N·m).
    pub fn clamped_compliance(&self, a: f64) -> f64 {
        (1.0 - (-2.0 * self.lambda() * a).exp()) / (2.0 * self.end_stiffness())
    }

    /// The infinite bar's compliance under its own moment.
    pub fn far_compliance(&self) -> f64 {
        0.5 / self.end_stiffness()
    }

    /// Where a moment still turns the end by `1e-4` of what it does at the
    /// end, m.
    pub fn reach(&self) -> f64 {
        1e4f64.ln() / self.lambda()
    }

    /// `∫₀^∞ e^{−2λa} da = 1/(2λ)`: the end's inertia and damping per unit
    /// of the bar's.
    pub fn mode_integral(&self) -> f64 {
        0.5 / self.lambda()
    }
}

impl TrackModel {
    /// The lateral continuation beyond the section's ends (the rails'
    /// lateral bending on the lateral pads and ballast), `None` when the
    /// rails are pinned there or the model has no lateral plane.
    pub fn lateral_continuation(&self) -> Option<LateralPair> {
        self.lateral_continuation
    }

    /// The infinite track's static lateral compliances under a wheel's
    /// lateral force beyond the lateral continuation's reach, own and from
    /// the other wheel of the wheelset (m/N, [`LateralPair`]); `None`
    /// without a lateral continuation.
    pub fn far_lateral_compliance(&self) -> Option<[f64; 2]> {
        self.lateral_continuation().map(|p| p.far_compliances())
    }

    /// As [`TrackModel::end_point`] in the lateral plane: the rail's
    /// lateral displacement at `x` beyond an end is
    /// `coef · [v, ψ_v]_end, this rail and the other + compliance · Y +
    /// cross_compliance · Y_other` (the continuation carries no lateral
    /// preload: `self_weight` is zero).
    pub fn lateral_end_point(&self, rail: Rail, x: f64) -> Option<EndPoint> {
        let pair = self.lateral_continuation()?;
        let (node, a, outward) = self.beyond(x)?;
        if a > pair.reach() {
            return None;
        }
        let [u, psi] = Plane::Lateral.dofs();
        let (this, other) = (rail.index(), 1 - rail.index());
        let d = &self.rail_dofs[node];
        let [s, t] = pair.modes();
        let (ns, nt, dns, dnt) = (s.shape(a), t.shape(a), s.shape_slope(a), t.shape_slope(a));
        let half = |x: f64, y: f64, sign: f64| 0.5 * (x + sign * y);
        let [(c, dc), (cc, _)] = pair.clamped_compliances(a);
        Some(EndPoint {
            a,
            at_start: node == 0,
            dofs: [
                d[this][u as usize],
                d[this][psi as usize],
                d[other][u as usize],
                d[other][psi as usize],
            ],
            coef: [
                half(ns[0], nt[0], 1.0),
                outward * half(ns[1], nt[1], 1.0),
                half(ns[0], nt[0], -1.0),
                outward * half(ns[1], nt[1], -1.0),
            ],
            slope: [
                outward * half(dns[0], dnt[0], 1.0),
                half(dns[1], dnt[1], 1.0),
                outward * half(dns[0], dnt[0], -1.0),
                half(dns[1], dnt[1], -1.0),
            ],
            compliance: c,
            compliance_slope: outward * dc,
            cross_compliance: cc,
            self_weight: 0.0,
        })
    }

    /// The roll continuation beyond the section's ends, `None` when the
    /// rails are pinned there or the model is not the full one.
    pub fn roll_continuation(&self) -> Option<Torsion> {
        self.roll_continuation
    }

    /// The infinite rail's roll compliance under a moment beyond the roll
    /// continuation's reach, rad/(N·m); `None` without one.
    pub fn far_roll_compliance(&self) -> Option<f64> {
        self.roll_continuation().map(|t| t.far_compliance())
    }

    /// As [`TrackModel::end_point`] in roll: the rail's roll at `x` beyond
    /// an end is `e^{−λa} φ_end + compliance · M` (one DOF: the second of
    /// `dofs` is `None`).
    pub fn roll_end_point(&self, rail: Rail, x: f64) -> Option<EndPoint> {
        let t = self.roll_continuation()?;
        let (node, a, outward) = self.beyond(x)?;
        if a > t.reach() {
            return None;
        }
        let lambda = t.lambda();
        let dc = lambda * (-2.0 * lambda * a).exp() / t.end_stiffness();
        Some(EndPoint {
            a,
            at_start: node == 0,
            dofs: [
                self.rail_dofs[node][rail.index()][RailDof::Roll as usize],
                None,
                None,
                None,
            ],
            coef: [t.shape(a), 0.0, 0.0, 0.0],
            slope: [-outward * lambda * t.shape(a), 0.0, 0.0, 0.0],
            compliance: t.clamped_compliance(a),
            compliance_slope: outward * dc,
            cross_compliance: 0.0,
            self_weight: 0.0,
        })
    }
}

/// The roll continuation's end stiffness `(GJ k_φ)^½`, inertia and damping
/// (on the end's mode `e^{−λa}`, [`Torsion::mode_integral`]) at the first
/// and last rail node of both rails, and its foundation (stiffness and
/// damping; the rail's own inertia is in its elements) on the half bay
/// between the end node and the last sleeper, consistent `∫ N Nᵀ dx` on
/// the section's linear torsion elements of length `le` (2-point
/// Gauss–Legendre, exact for the products of linear shapes).
pub(super) fn add_roll_ends(
    [km, cm, mm]: [&mut Triplets; 3],
    rail_dofs: &[[[Option<usize>; 5]; 2]],
    t: &Torsion,
    le: f64,
    spacing: f64,
) {
    const G: [f64; 2] = [0.211_324_865_405_187_1, 0.788_675_134_594_812_9];
    let last = rail_dofs.len() - 1;
    let roll = |node: usize, r: usize| rail_dofs[node][r][RailDof::Roll as usize];
    for r in 0..2 {
        for node in [0, last] {
            let d = [roll(node, r)];
            km.add_block(&d, &[[t.end_stiffness()]]);
            mm.add_block(&d, &[[t.inertia * t.mode_integral()]]);
            cm.add_block(&d, &[[t.damping * t.mode_integral()]]);
        }
    }
    for (e, span) in half_bay_spans(le, spacing, last) {
        let mut nn = [[0.0; 2]; 2];
        for g in G {
            // Outward distance from the end node, as a fraction of the element.
            let f = e as f64 + g * span / le;
            // Linear shapes at the node nearer the end and the other one.
            let n = [(e + 1) as f64 - f, f - e as f64];
            for i in 0..2 {
                for j in 0..2 {
                    nn[i][j] += 0.5 * span * n[i] * n[j];
                }
            }
        }
        for r in 0..2 {
            for dofs in [
                [roll(e, r), roll(e + 1, r)],
                [roll(last - e, r), roll(last - e - 1, r)],
            ] {
                km.add_block(&dofs, &nn.map(|row| row.map(|v| t.modulus * v)));
                cm.add_block(&dofs, &nn.map(|row| row.map(|v| t.damping * v)));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::continuation::pair;
    use super::*;

    fn rail() -> Winkler {
        // 60E1 in lateral bending (EI = 210 GPa × 5.12e-6 m⁴) on pads and
        // 50 kN/mm lateral ballast at 0.65 m.
        Winkler {
            ei: 210e9 * 5.12e-6,
            modulus: 42.4e6 / 0.65,
            self_weight_deflection: 0.0,
            spacing: 0.65,
            mass: 200.0,
            damping: 0.0,
        }
    }

    /// The roll continuation joined to its mirror is the infinite torsion
    /// bar on its foundation: a moment at `a0` turns the rail at `a0` by
    /// `1/(2 (GJ k_φ)^½)` (the end turning by `e^{−λa0}` of it through the
    /// doubled end stiffness, plus the clamped bar's own compliance), and
    /// the clamped compliance's rate is the one `roll_end_point` uses.
    #[test]
    fn torsion_continuation_joined_to_its_mirror_is_the_infinite_bar() {
        let t = Torsion {
            gj: 81e9 * 175e-8,
            modulus: 800e3 / 0.65,
            inertia: 0.0,
            damping: 0.0,
        };
        let far = t.far_compliance();
        for a0 in [0.0, 0.1, 0.5, 1.7] {
            let end = t.shape(a0) / (2.0 * t.end_stiffness());
            let total = t.shape(a0) * end + t.clamped_compliance(a0);
            assert!((total / far - 1.0).abs() < 1e-12, "{a0}: {total} vs {far}");
            let h = 1e-6;
            let fd = (t.clamped_compliance(a0 + h) - t.clamped_compliance(a0)) / h;
            let rate = t.lambda() * (-2.0 * t.lambda() * a0).exp() / t.end_stiffness();
            assert!((fd / rate - 1.0).abs() < 1e-4, "{fd} vs {rate}");
        }
        assert!((t.shape(t.reach()) - 1e-4).abs() < 1e-12);
        let integral: f64 = (0..200_000)
            .map(|i| t.shape((i as f64 + 0.5) * 1e-4).powi(2) * 1e-4)
            .sum();
        assert!((integral / t.mode_integral() - 1.0).abs() < 1e-6);
    }

    /// The lateral pair superposes its modes: equal forces on both rails
    /// see the symmetric mode's compliance, opposite ones the
    /// antisymmetric mode's, at every distance and far out.
    #[test]
    fn the_lateral_pair_superposes_its_modes() {
        let (symmetric, antisymmetric) = (
            rail(),
            Winkler {
                modulus: 7.0 * rail().modulus,
                ..rail()
            },
        );
        let pair = LateralPair {
            symmetric,
            antisymmetric,
        };
        for a in [0.0, 0.3, 1.0, 4.0] {
            let [(own, _), (cross, _)] = pair.clamped_compliances(a);
            assert!((own + cross - symmetric.clamped_compliance(a).0).abs() < 1e-20);
            assert!((own - cross - antisymmetric.clamped_compliance(a).0).abs() < 1e-20);
        }
        let [own, cross] = pair.far_compliances();
        assert!((own + cross - symmetric.influence(0.0)).abs() < 1e-20);
        assert!((own - cross - antisymmetric.influence(0.0)).abs() < 1e-20);
        assert_eq!(pair.reach(), symmetric.reach());
        // The coupled end block: ½(K_s + K_a) on each rail, ½(K_s − K_a)
        // between, so that [1, 1] (and [1, −1]) loads each mode alone.
        let (ks, ka) = (symmetric.end_stiffness(), antisymmetric.end_stiffness());
        let b = pair_block(&ks, &ka);
        for i in 0..2 {
            for j in 0..2 {
                assert!((b[i][j] + b[i][2 + j] - ks[i][j]).abs() < 1e-6 * ks[0][0]);
                assert!((b[i][j] - b[i][2 + j] - ka[i][j]).abs() < 1e-6 * ka[0][0]);
            }
        }
    }

    fn pair_block(s: &[[f64; 2]; 2], a: &[[f64; 2]; 2]) -> [[f64; 4]; 4] {
        pair::<2, 4>(s, a)
    }
}
