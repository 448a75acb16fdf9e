//! Forces and stresses recovered from a track displacement state.
//!
//! Per sleeper: the pad force per rail (vertical, compression positive;
//! lateral, positive when the rail is pushed to the right relative to the
//! sleeper), the ballast force per sleeper end (vertical, compression
//! positive, with the gap law for voided ends; lateral, positive when the
//! sleeper moves right), and the sleeper's displacement (down positive).
//!
//! Per rail node: deflection, bending moments from the elements' end forces
//! (`K_e u_e + M_e a_e − f_e`, exact for the loads inside the element, not a
//! finite difference of displacements) and the bending stresses
//! `σ = M / W` at the rail foot (vertical bending, tension positive) and at
//! the foot edge (lateral bending, magnitude), seed section 7.2.3.
//!
//! Where a pad's rotational spring puts a concentrated moment on a node, the
//! moment differs on the two sides of the node; the side with the larger
//! magnitude is reported.
//!
//! Along a stretch of rail ([`TrackModel::rail_stress_peaks`]): the largest
//! stresses over its nodes and under the point forces on it. Under a wheel
//! the moment peaks inside the element, where a node does not see it: by
//! the element's equilibrium, `M(ξ)` is the straight line between the end
//! moments less the simply supported element's moment under its loads.

use super::model::{RailDof, RailPoint, SleeperDof, TrackModel};
use crate::frame::Rail;

/// A point force on a rail for the recovery of moments inside elements.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointForce {
    /// Which rail.
    pub rail: Rail,
    /// Where it acts.
    pub point: RailPoint,
    /// Vertical force, N (down positive).
    pub vertical: f64,
    /// Lateral force, N (+y).
    pub lateral: f64,
}

/// Forces at one sleeper.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct SleeperForces {
    /// Sleeper index.
    pub index: usize,
    /// Position, m.
    pub x: f64,
    /// Vertical displacement of the sleeper centre, m (down positive).
    pub displacement: f64,
    /// Vertical displacement of each end `[left, right]`, m.
    pub end_displacement: [f64; 2],
    /// Lateral displacement, m.
    pub lateral_displacement: f64,
    /// Vertical pad force per rail `[left, right]`, N, compression positive.
    pub pad_vertical: [f64; 2],
    /// Lateral pad force per rail, N (force of the rail on the pad, +y).
    pub pad_lateral: [f64; 2],
    /// Vertical ballast force per end, N, compression positive.
    pub ballast_vertical: [f64; 2],
    /// Lateral ballast force per end, N (force of the sleeper on the ballast, +y).
    pub ballast_lateral: [f64; 2],
}

/// The largest rail stress along a stretch of rail, and where.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StressPeak {
    /// The stress, Pa (foot: tension positive; foot edge: magnitude).
    pub value: f64,
    /// Where along the track, m.
    pub x: f64,
}

/// Moments and stresses at one rail node.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct RailNodeForces {
    /// Node index.
    pub node: usize,
    /// Position, m.
    pub x: f64,
    /// Vertical deflection per rail, m (down positive).
    pub deflection: [f64; 2],
    /// Lateral displacement per rail, m.
    pub lateral: [f64; 2],
    /// Vertical-plane bending moment per rail, N·m (`EI ψ'`: sagging negative).
    pub moment_vertical: [f64; 2],
    /// Horizontal-plane bending moment per rail, N·m.
    pub moment_lateral: [f64; 2],
    /// Bending stress at the rail foot per rail, Pa (tension positive).
    pub foot_stress: [f64; 2],
    /// Lateral bending stress at the foot edge per rail, Pa (magnitude).
    pub foot_edge_stress: [f64; 2],
}

#[inline]
fn at(u: &[f64], d: Option<usize>) -> f64 {
    d.map_or(0.0, |d| u[d])
}

impl TrackModel {
    /// Forces at sleeper `i` for displacements `u` and velocities `v`
    /// (`None`: static, springs only).
    pub fn sleeper_forces(&self, i: usize, u: &[f64], v: Option<&[f64]>) -> SleeperForces {
        let p = &self.params;
        let sd = |k: SleeperDof| self.sleeper_dof(i, k);
        let node = self.sleeper_node[i];
        let (sy, sz, sr) = (sd(SleeperDof::Y), sd(SleeperDof::Z), sd(SleeperDof::Roll));
        let vel = |d: Option<usize>| v.map_or(0.0, |v| at(v, d));
        let cb = self.ballast_damping;
        let lat = &p.ballast.lateral;
        let gaps = self.options.gaps.get(i).copied().unwrap_or([0.0, 0.0]);
        let mut out = SleeperForces {
            index: i,
            x: self.sleeper_x(i),
            displacement: at(u, sz),
            lateral_displacement: at(u, sy),
            ..Default::default()
        };
        for rail in Rail::BOTH {
            let r = rail.index();
            let arm = rail.side() * self.seat;
            let z_end = at(u, sz) + arm * at(u, sr);
            let zd_end = vel(sz) + arm * vel(sr);
            out.end_displacement[r] = z_end;
            let w = at(u, self.rail_dof(node, rail, RailDof::W));
            let wd = vel(self.rail_dof(node, rail, RailDof::W));
            out.pad_vertical[r] =
                p.pad.vertical.stiffness.0 * (w - z_end) + p.pad.vertical.damping.0 * (wd - zd_end);
            let vr = at(u, self.rail_dof(node, rail, RailDof::V));
            let vrd = vel(self.rail_dof(node, rail, RailDof::V));
            out.pad_lateral[r] = p.pad.lateral.stiffness.0 * (vr - at(u, sy))
                + p.pad.lateral.damping.0 * (vrd - vel(sy));
            let g = gaps[r];
            let kb = self.options.ballast_stiffness_at(i, r);
            out.ballast_vertical[r] = if g > 0.0 {
                if z_end > g {
                    (kb * (z_end - g) + cb * zd_end).max(0.0)
                } else {
                    0.0
                }
            } else {
                kb * z_end + cb * zd_end
            };
            let f = if g > 0.0 { lat.voided_fraction } else { 1.0 };
            out.ballast_lateral[r] = f * (lat.stiffness.0 * at(u, sy) + lat.damping.0 * vel(sy));
        }
        out
    }

    /// Moments and stresses at rail node `node` for displacements `u`,
    /// accelerations `acc` (`None`: static), with the rail's self-weight
    /// included when `gravity`, and the point forces `loads` acting on the rails.
    pub fn rail_node_forces(
        &self,
        node: usize,
        u: &[f64],
        acc: Option<&[f64]>,
        gravity: bool,
        loads: &[PointForce],
    ) -> RailNodeForces {
        let rail = &self.params.rail;
        let mut out = RailNodeForces {
            node,
            x: self.node_x[node],
            ..Default::default()
        };
        for r in Rail::BOTH {
            let ri = r.index();
            out.deflection[ri] = at(u, self.rail_dof(node, r, RailDof::W));
            out.lateral[ri] = at(u, self.rail_dof(node, r, RailDof::V));
            let mv = self.node_moment(node, r, true, u, acc, gravity, loads);
            let ml = self.node_moment(node, r, false, u, acc, gravity, loads);
            out.moment_vertical[ri] = mv;
            out.moment_lateral[ri] = ml;
            // Sagging (ψ' < 0 for w down, M < 0) puts the foot in tension.
            out.foot_stress[ri] = -mv / rail.foot_section_modulus.0;
            out.foot_edge_stress[ri] = ml.abs() / rail.foot_edge_section_modulus.0;
        }
        out
    }

    /// Vertical bending stress at the rail foot (Pa, tension positive) of
    /// `rail` at `node`: the lean form of [`Self::rail_node_forces`] for the
    /// time-step loop (the self-weight always included).
    pub fn foot_stress(
        &self,
        node: usize,
        rail: Rail,
        u: &[f64],
        acc: Option<&[f64]>,
        loads: &[PointForce],
    ) -> f64 {
        -self.node_moment(node, rail, true, u, acc, true, loads)
            / self.params.rail.foot_section_modulus.0
    }

    /// Lateral bending stress magnitude at the foot edge (Pa) of `rail` at `node`.
    pub fn foot_edge_stress(
        &self,
        node: usize,
        rail: Rail,
        u: &[f64],
        acc: Option<&[f64]>,
        loads: &[PointForce],
    ) -> f64 {
        self.node_moment(node, rail, false, u, acc, false, loads)
            .abs()
            / self.params.rail.foot_edge_section_modulus.0
    }

    /// The bending moment at `node` of `rail` in the vertical (`vertical`)
    /// or horizontal plane, from the end forces of the elements on both
    /// sides; the side with the larger magnitude.
    #[allow(clippy::too_many_arguments)]
    fn node_moment(
        &self,
        node: usize,
        r: Rail,
        vertical: bool,
        u: &[f64],
        acc: Option<&[f64]>,
        gravity: bool,
        loads: &[PointForce],
    ) -> f64 {
        // Element to the left (node is its end 2) and to the right (end 1).
        let left = node
            .checked_sub(1)
            .and_then(|e| self.element_end_moments(e, r, vertical, u, acc, gravity, loads));
        let right = self.element_end_moments(node, r, vertical, u, acc, gravity, loads);
        larger_side(left.map(|m| m[1]), right.map(|m| m[0])).unwrap_or(0.0)
    }

    /// The bending moments `[M(0), M(L)]` at both ends of element `e` of
    /// rail `r` in the vertical (`vertical`) or horizontal plane, from its
    /// end forces `K_e u_e + M_e a_e − f_e` (`f_e`: the self-weight when
    /// `gravity`, and the point forces `loads` inside it); `None` when the
    /// element does not exist or none of its DOFs is assembled.
    #[allow(clippy::too_many_arguments)]
    fn element_end_moments(
        &self,
        e: usize,
        r: Rail,
        vertical: bool,
        u: &[f64],
        acc: Option<&[f64]>,
        gravity: bool,
        loads: &[PointForce],
    ) -> Option<[f64; 2]> {
        if e + 1 >= self.node_x.len() {
            return None;
        }
        let el = &self.elements;
        let (kd, kr, k, m, beam) = if vertical {
            (
                RailDof::W,
                RailDof::PsiW,
                &el.k_vertical,
                &el.m_vertical,
                &self.vertical_beam,
            )
        } else {
            (
                RailDof::V,
                RailDof::PsiV,
                &el.k_lateral,
                &el.m_lateral,
                &self.lateral_beam,
            )
        };
        let dofs = [
            self.rail_dof(e, r, kd),
            self.rail_dof(e, r, kr),
            self.rail_dof(e + 1, r, kd),
            self.rail_dof(e + 1, r, kr),
        ];
        if dofs.iter().all(|d| d.is_none()) {
            return None;
        }
        let mut out = [0.0; 2];
        for (end, row) in [(0usize, 1usize), (1, 3)] {
            let mut f = 0.0;
            for c in 0..4 {
                f += k[row][c] * at(u, dofs[c]);
                if let Some(a) = acc {
                    f += m[row][c] * at(a, dofs[c]);
                }
            }
            if vertical && gravity {
                f -= el.gravity_load[row];
            }
            for l in loads.iter().filter(|l| l.rail == r && l.point.element == e) {
                let p = if vertical { l.vertical } else { l.lateral };
                if p != 0.0 {
                    f -= beam.shape_w(l.point.xi)[row] * p;
                }
            }
            out[end] = if end == 0 { -f } else { f };
        }
        Some(out)
    }

    /// The bending moment at `ξ` inside element `e` of rail `r` whose end
    /// moments are `ends`: by the element's equilibrium, the straight line
    /// between the end moments less the simply supported element's moment
    /// under its loads: `M(ξ) = M(0)(1 − ξ) + M(L) ξ − Σ p_k L G(ξ, ξ_k)`,
    /// `G(ξ, a) = ξ (1 − a)` for `ξ ≤ a`, `a (1 − ξ)` beyond (a force along
    /// `+w` or `+v` sags the element), and `− q L² ξ (1 − ξ) / 2` of the
    /// self-weight `q` when `gravity`. The element's own inertia is left
    /// out (its distributed moment is below 1 N·m on a rail element of
    /// 10 cm at 100 m/s²).
    #[allow(clippy::too_many_arguments)]
    fn moment_inside(
        &self,
        e: usize,
        xi: f64,
        r: Rail,
        vertical: bool,
        ends: [f64; 2],
        gravity: bool,
        loads: &[PointForce],
    ) -> f64 {
        let beam = if vertical {
            &self.vertical_beam
        } else {
            &self.lateral_beam
        };
        let len = beam.length;
        let mut m = ends[0] * (1.0 - xi) + ends[1] * xi;
        for l in loads.iter().filter(|l| l.rail == r && l.point.element == e) {
            let p = if vertical { l.vertical } else { l.lateral };
            let a = l.point.xi;
            let g = if xi <= a {
                xi * (1.0 - a)
            } else {
                a * (1.0 - xi)
            };
            m -= p * len * g;
        }
        if vertical && gravity {
            // The consistent end load of a uniform q is q L / 2.
            let q = 2.0 * self.elements.gravity_load[0] / len;
            m -= 0.5 * q * len * len * xi * (1.0 - xi);
        }
        m
    }

    /// The rail nodes within `zone` (m): the first and last, if any.
    pub fn nodes_within(&self, zone: (f64, f64)) -> Option<(usize, usize)> {
        let first = self.node_x.iter().position(|&x| x >= zone.0)?;
        let last = self.node_x.iter().rposition(|&x| x <= zone.1)?;
        (first <= last).then_some((first, last))
    }

    /// The bay at `x`: bay `i` runs from sleeper `i` to sleeper `i + 1`
    /// (a point above sleeper `i` is in bay `i`; clamped to the section).
    pub fn bay_at(&self, x: f64) -> usize {
        let b = (x / self.spacing + 1e-9).floor().max(0.0) as usize;
        b.min(self.n_sleepers().saturating_sub(2))
    }

    /// The sleeper nearest to `x`.
    pub fn sleeper_nearest(&self, x: f64) -> usize {
        let i = (x / self.spacing).round().max(0.0) as usize;
        i.min(self.n_sleepers().saturating_sub(1))
    }

    /// The largest rail stresses of rail `r` along the rail nodes `nodes`
    /// (first and last, from [`Self::nodes_within`]) and under the point
    /// forces `loads` on it within `zone`: `[foot, foot edge]` as
    /// [`Self::foot_stress`] and [`Self::foot_edge_stress`] take them at a
    /// node, each when asked for (`which`). At a node the moment is the
    /// larger side's as there; under a force inside an element it follows
    /// from the element's equilibrium (module docs), the peak a node between
    /// two sleepers misses by up to `V·L/2`. Allocates nothing.
    #[allow(clippy::too_many_arguments)]
    pub fn rail_stress_peaks(
        &self,
        r: Rail,
        nodes: (usize, usize),
        zone: (f64, f64),
        u: &[f64],
        acc: Option<&[f64]>,
        loads: &[PointForce],
        which: [bool; 2],
    ) -> [Option<StressPeak>; 2] {
        let rail = &self.params.rail;
        let mut out = [None; 2];
        for (k, vertical) in [(0usize, true), (1, false)] {
            if !which[k] {
                continue;
            }
            let stress = |m: f64| {
                if vertical {
                    -m / rail.foot_section_modulus.0
                } else {
                    m.abs() / rail.foot_edge_section_modulus.0
                }
            };
            let mut best: Option<StressPeak> = None;
            let mut offer = |value: f64, x: f64| {
                if best.is_none_or(|b| value > b.value) {
                    best = Some(StressPeak { value, x });
                }
            };
            let gravity = vertical;
            let moments =
                |e: usize| self.element_end_moments(e, r, vertical, u, acc, gravity, loads);
            let in_element = |e: usize, ends: [f64; 2], offer: &mut dyn FnMut(f64, f64)| {
                for l in loads.iter().filter(|l| l.rail == r && l.point.element == e) {
                    let x = self.node_x[e] + l.point.xi * (self.node_x[e + 1] - self.node_x[e]);
                    if x >= zone.0 && x <= zone.1 {
                        let m =
                            self.moment_inside(e, l.point.xi, r, vertical, ends, gravity, loads);
                        offer(stress(m), x);
                    }
                }
            };
            let mut left = nodes.0.checked_sub(1).and_then(moments);
            if let Some(ends) = left {
                in_element(nodes.0 - 1, ends, &mut offer);
            }
            for node in nodes.0..=nodes.1 {
                let right = moments(node);
                if let Some(m) = larger_side(left.map(|m| m[1]), right.map(|m| m[0])) {
                    offer(stress(m), self.node_x[node]);
                }
                if let Some(ends) = right {
                    in_element(node, ends, &mut offer);
                }
                left = right;
            }
            out[k] = best;
        }
        out
    }
}

/// The moment of the side with the larger magnitude (the left one on a
/// tie), if any.
fn larger_side(left: Option<f64>, right: Option<f64>) -> Option<f64> {
    match (left, right) {
        (Some(a), Some(b)) if b.abs() > a.abs() => Some(b),
        (Some(a), _) => Some(a),
        (None, b) => b,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::model::{Subsystem, TrackOptions};
    use crate::track::params::TrackParams;
    use crate::track::statics::StaticLoad;

    fn model() -> TrackModel {
        let b = crate::embedded::built_in(crate::embedded::Kind::Track, "ballasted-60e1").unwrap();
        let p = TrackParams::from_yaml(b.text, b.path).unwrap();
        let mut o = TrackOptions::defaults(&p);
        o.subsystem = Subsystem::Full;
        TrackModel::new(&p, &o).unwrap()
    }

    #[test]
    fn the_peak_under_a_force_inside_an_element_is_the_moment_line_extended_from_both_sides() {
        // A vertical and a lateral force at ξ = 0.3 of an element in mid-bay:
        // the moment is linear in the unloaded elements on either side, so
        // extended to the force from the left and from the right it gives the
        // moment under the force; the peak along the rail is there, above
        // the larger of the two nodes of its element.
        let m = model();
        let j = m.sleeper_node[25] + 2;
        let len = m.node_x[j + 1] - m.node_x[j];
        let x = m.node_x[j] + 0.3 * len;
        let loads = [StaticLoad {
            rail: Rail::Left,
            x,
            vertical: 107.5e3,
            lateral: 40e3,
        }];
        let st = m.solve_static(&loads, true).unwrap();
        let forces = [PointForce {
            rail: Rail::Left,
            point: m.rail_point(Rail::Left, x).unwrap(),
            vertical: 107.5e3,
            lateral: 40e3,
        }];
        let peaks = m.rail_stress_peaks(
            Rail::Left,
            (j - 1, j + 2),
            (0.0, 40.0),
            &st.u,
            None,
            &forces,
            [true, true],
        );
        let rail = &m.params.rail;
        for (k, vertical) in [(0, true), (1, false)] {
            let node = |n: usize| {
                let f = &st.nodes[n];
                if vertical {
                    f.moment_vertical[0]
                } else {
                    f.moment_lateral[0]
                }
            };
            let from_left = node(j) + (node(j) - node(j - 1)) * 0.3;
            let from_right = node(j + 1) + (node(j + 1) - node(j + 2)) * 0.7;
            let scale = from_left.abs();
            assert!(
                (from_left - from_right).abs() < 1e-3 * scale,
                "{from_left} vs {from_right}"
            );
            let expected = if vertical {
                -from_left / rail.foot_section_modulus.0
            } else {
                from_left.abs() / rail.foot_edge_section_modulus.0
            };
            let p = peaks[k].unwrap();
            assert!(
                (p.value / expected - 1.0).abs() < 1e-3,
                "vertical {vertical}: {} vs {expected}",
                p.value
            );
            assert!((p.x - x).abs() < 1e-12);
            let at_nodes = if vertical {
                st.nodes[j].foot_stress[0].max(st.nodes[j + 1].foot_stress[0])
            } else {
                st.nodes[j].foot_edge_stress[0].max(st.nodes[j + 1].foot_edge_stress[0])
            };
            assert!(p.value > at_nodes * 1.01, "{} vs {at_nodes}", p.value);
        }
        assert_eq!(m.bay_at(x), 25);
        assert_eq!(m.bay_at(m.node_x[m.sleeper_node[25]]), 25);
        assert_eq!(m.sleeper_nearest(x), 25);
    }
}
