//! Assembly of the vehicle's mass, stiffness and damping matrices about
//! static equilibrium, and the nonlinear element forces.
//!
//! Each element's generalised direction `d` (its relative displacement is
//! `e = d·q`) comes from the attachment kinematics in the module docs of
//! [`crate::vehicle`]; linear elements add `k·d dᵀ` and `c·d dᵀ`; the
//! static solution ([`super::statics`]) gives the preloads and the
//! geometric stiffness; nonlinear elements keep `d` and are evaluated by
//! [`VehicleSystem::add_nonlinear`].

use super::statics;
use super::{Axis, DofKind, ElementKind, Mode, Part, Vehicle, VehicleError};
use crate::frame::{GRAVITY, Rail};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use std::fmt;

/// One generalised coordinate.
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleDof {
    /// The body or wheelset it belongs to.
    pub part: Part,
    /// Which motion.
    pub kind: DofKind,
    /// `part.kind`, e.g. `carbody.z`, `wheelset-1.roll`.
    pub name: String,
}

/// A wheelset's place in the system: geometry, mass and DOF indices.
#[derive(Clone, Debug, PartialEq)]
pub struct WheelsetDofs {
    /// The wheelset's name.
    pub name: String,
    /// Longitudinal position in the vehicle frame, m.
    pub x: f64,
    /// Nominal rolling radius, m.
    pub wheel_radius: f64,
    /// Lateral distance of the nominal contact point from the centre line, m.
    pub contact_half_spacing: f64,
    /// Unsprung mass, kg.
    pub mass: f64,
    /// Roll inertia, kg·m².
    pub roll_inertia: f64,
    /// Yaw inertia, kg·m².
    pub yaw_inertia: f64,
    /// Spin inertia (about the axle), kg·m², for gyroscopic terms.
    pub spin_inertia: f64,
    /// Index of the vertical DOF.
    pub z: usize,
    /// Index of the roll DOF.
    pub roll: usize,
    /// Index of the lateral DOF (Full mode only).
    pub y: Option<usize>,
    /// Index of the yaw DOF (Full mode only).
    pub yaw: Option<usize>,
}

/// A suspension element acting in the assembled mode.
#[derive(Clone, Debug, PartialEq)]
pub struct AssembledElement {
    /// The element's name (see [`super::Element::name`]).
    pub name: String,
    /// What it is.
    pub kind: ElementKind,
    /// Its generalised direction `d`, sparse `(dof index, coefficient)`:
    /// the relative displacement (or rotation) is `e = d·q`.
    pub direction: Vec<(usize, f64)>,
    /// Static force (preload) `N`, N or N·m, sign as the element force
    /// (positive resists a positive `e`; compression for a vertical element
    /// with the upper body first). Zero for dampers and bump stops.
    pub static_force: f64,
}

impl AssembledElement {
    /// `d·x` for a full-length vector (a displacement or a velocity).
    pub fn project(&self, x: &DVector<f64>) -> f64 {
        self.direction.iter().map(|&(i, c)| c * x[i]).sum()
    }

    /// The whole element force at `(q, q')`: preload + linear + nonlinear,
    /// sign as [`AssembledElement::static_force`].
    pub fn force(&self, q: &DVector<f64>, qd: &DVector<f64>) -> f64 {
        let e = self.project(q);
        let v = self.project(qd);
        let (f_nl, _, _) = self.kind.nonlinear_force(e, v);
        self.static_force + self.kind.linear_stiffness() * e + self.kind.linear_damping() * v + f_nl
    }

    /// The direction as a dense vector of length `n`.
    pub fn direction_vector(&self, n: usize) -> DVector<f64> {
        let mut d = DVector::zeros(n);
        for &(i, c) in &self.direction {
            d[i] += c;
        }
        d
    }
}

/// A natural mode of the linear system.
#[derive(Clone, Debug, PartialEq)]
pub struct NaturalMode {
    /// Frequency, Hz; negative (−√|λ|/2π) for a statically unstable mode.
    pub frequency_hz: f64,
    /// The DOF with the largest share of the mode's kinetic energy.
    pub dominant_dof: String,
    /// The mode shape over all DOFs (held DOFs zero), unit mass-normalised.
    pub shape: DVector<f64>,
}

/// The vehicle linearised about static equilibrium on rigid, level,
/// straight track. Coordinates `q` are displacements and rotations from
/// that equilibrium at each part's CoG (see the module docs of
/// [`crate::vehicle`] for signs and the equation of motion).
#[derive(Clone, Debug)]
pub struct VehicleSystem {
    /// The vehicle's name.
    pub vehicle: String,
    /// The mode assembled.
    pub mode: Mode,
    /// Number of DOFs.
    pub n_dof: usize,
    /// The DOFs: bodies in file order, then wheelsets.
    pub dofs: Vec<VehicleDof>,
    /// Mass matrix (diagonal), kg and kg·m².
    pub mass: DMatrix<f64>,
    /// Stiffness about equilibrium: elastic + geometric (gravity) stiffness.
    pub stiffness: DMatrix<f64>,
    /// The geometric (preload) part of `stiffness`.
    pub geometric_stiffness: DMatrix<f64>,
    /// Linear damping (dampers' slope at zero velocity).
    pub damping: DMatrix<f64>,
    /// The wheelsets, file order.
    pub wheelsets: Vec<WheelsetDofs>,
    /// Generalised gravity load `G` (`m·g` on each vertical DOF), N.
    pub gravity_load: DVector<f64>,
    /// Static wheel loads on rigid level track, N, per wheelset `[left, right]`,
    /// from the stiffness solve; they sum to the total weight.
    pub static_wheel_loads: Vec<[f64; 2]>,
    /// The generalised force the rails exert at static equilibrium,
    /// `Σ_w b_w Q_w,static` (+ static lateral reactions of an asymmetric
    /// vehicle in Full mode); nonzero only on wheelset DOFs.
    pub static_contact_load: DVector<f64>,
    /// The bodies' settlement from the unloaded (free-length) state to
    /// equilibrium with the wheelsets held, m and rad.
    pub static_settlement: DVector<f64>,
    /// Every element acting in this mode.
    pub elements: Vec<AssembledElement>,
}

/// For each part, the DOF index of each [`DofKind`] (in `DofKind::ALL` order).
pub(super) struct DofMap {
    pub body: Vec<[Option<usize>; 5]>,
    pub wheelset: Vec<[Option<usize>; 5]>,
    pub dofs: Vec<VehicleDof>,
}

impl DofMap {
    fn new(v: &Vehicle, mode: Mode) -> DofMap {
        let mut dofs = Vec::new();
        let mut push = |part: Part, name: &str, kind: DofKind| {
            dofs.push(VehicleDof {
                part,
                kind,
                name: format!("{name}.{}", kind.short()),
            });
            dofs.len() - 1
        };
        let mut body = Vec::with_capacity(v.bodies.len());
        for (i, b) in v.bodies.iter().enumerate() {
            let mut idx = [None; 5];
            for kind in DofKind::ALL {
                if kind.in_mode(mode) && b.dofs.contains(&kind) {
                    idx[kind.index()] = Some(push(Part::Body(i), &b.name, kind));
                }
            }
            body.push(idx);
        }
        let mut wheelset = Vec::with_capacity(v.wheelsets.len());
        for (i, w) in v.wheelsets.iter().enumerate() {
            let mut idx = [None; 5];
            for kind in DofKind::ALL {
                if kind != DofKind::Pitch && kind.in_mode(mode) {
                    idx[kind.index()] = Some(push(Part::Wheelset(i), &w.name, kind));
                }
            }
            wheelset.push(idx);
        }
        DofMap {
            body,
            wheelset,
            dofs,
        }
    }

    fn of(&self, part: Part) -> &[Option<usize>; 5] {
        match part {
            Part::Body(i) => &self.body[i],
            Part::Wheelset(i) => &self.wheelset[i],
        }
    }

    pub fn wheelset_indices(&self) -> Vec<usize> {
        self.wheelset.iter().flatten().flatten().copied().collect()
    }
}

/// Displacement along `axis` of a point at `r` from the CoG of a part with
/// DOF indices `idx`: `(dof, coefficient)` pairs (`u + θ × r`).
fn point_direction(idx: &[Option<usize>; 5], r: Vector3<f64>, axis: Axis) -> Vec<(usize, f64)> {
    use DofKind::*;
    let terms: [(DofKind, f64); 3] = match axis {
        Axis::X => [(Pitch, r.z), (Yaw, -r.y), (Lateral, 0.0)],
        Axis::Y => [(Lateral, 1.0), (Yaw, r.x), (Roll, -r.z)],
        Axis::Z => [(Vertical, 1.0), (Roll, r.y), (Pitch, -r.x)],
    };
    terms
        .iter()
        .filter(|(_, c)| *c != 0.0)
        .filter_map(|&(k, c)| idx[k.index()].map(|i| (i, c)))
        .collect()
}

/// The second-order term of the displacement along `a` of a point at `r`
/// under a rotation vector θ: `a·½θ×(θ×r) = ½ θᵀ H θ`, `H` over (roll, pitch, yaw).
fn rotation_hessian(r: Vector3<f64>, a: Vector3<f64>) -> Matrix3<f64> {
    0.5 * (a * r.transpose() + r * a.transpose()) - a.dot(&r) * Matrix3::identity()
}

fn add_outer(m: &mut DMatrix<f64>, d: &[(usize, f64)], scale: f64) {
    for &(i, ci) in d {
        for &(j, cj) in d {
            m[(i, j)] += scale * ci * cj;
        }
    }
}

/// Assembles `v` in `mode`.
pub(super) fn assemble(v: &Vehicle, mode: Mode) -> Result<VehicleSystem, VehicleError> {
    let map = DofMap::new(v, mode);
    let n = map.dofs.len();
    let model_error = |message: String| VehicleError::Model {
        origin: v.origin.clone(),
        vehicle: v.name.clone(),
        mode,
        message,
    };
    let (mass, gravity_load) = mass_and_gravity(v, &map);
    let Linear {
        elastic,
        damping,
        mut elements,
        geometry,
    } = linear_elements(v, &map, mode);

    // Static equilibrium with the wheelsets held.
    let held = map.wheelset_indices();
    let free: Vec<usize> = (0..n).filter(|i| !held.contains(i)).collect();
    let settlement = statics::settle(&elastic, &gravity_load, &free).map_err(|(dof, lambda)| {
        model_error(format!(
            "with the wheelsets held, `{}` is not restrained by any element (stiffness eigenvalue {lambda:.3e}); \
             add suspension elements that act on it, or leave it out of the body's `dofs`",
            map.dofs[dof].name
        ))
    })?;
    for e in &mut elements {
        e.static_force = e.kind.linear_stiffness() * e.project(&settlement);
    }

    let geometric = geometric_stiffness(&map, &geometry, &elements);
    let stiffness = &elastic + &geometric;
    statics::check_stable(&stiffness, &free).map_err(|(dof, lambda)| {
        model_error(format!(
            "statically unstable: `{}` has a negative stiffness eigenvalue ({lambda:.3e}) once the gravity \
             stiffness of the preloaded springs is included; its centre of gravity stands too high above \
             its springs for their spacing",
            map.dofs[dof].name
        ))
    })?;

    // Reactions at the wheelsets and wheel loads.
    let reaction = &gravity_load - &elastic * &settlement;
    let mut static_contact_load = DVector::zeros(n);
    for &i in &held {
        static_contact_load[i] = reaction[i];
    }
    let (wheelsets, static_wheel_loads) =
        wheelsets_and_loads(v, &map, &reaction).map_err(model_error)?;

    Ok(VehicleSystem {
        vehicle: v.name.clone(),
        mode,
        n_dof: n,
        dofs: map.dofs,
        mass,
        stiffness,
        geometric_stiffness: geometric,
        damping,
        wheelsets,
        gravity_load,
        static_wheel_loads,
        static_contact_load,
        static_settlement: settlement,
        elements,
    })
}

/// The (diagonal) mass matrix and the generalised gravity load.
fn mass_and_gravity(v: &Vehicle, map: &DofMap) -> (DMatrix<f64>, DVector<f64>) {
    let n = map.dofs.len();
    let mut mass = DMatrix::zeros(n, n);
    let mut gravity_load = DVector::zeros(n);
    for (i, dof) in map.dofs.iter().enumerate() {
        let (m, ixx, iyy, izz) = match dof.part {
            Part::Body(b) => {
                let b = &v.bodies[b];
                (b.mass, b.roll_inertia, b.pitch_inertia, b.yaw_inertia)
            }
            Part::Wheelset(w) => {
                let w = &v.wheelsets[w];
                (w.mass, w.roll_inertia, 0.0, w.yaw_inertia)
            }
        };
        mass[(i, i)] = match dof.kind {
            DofKind::Lateral | DofKind::Vertical => m,
            DofKind::Roll => ixx,
            DofKind::Pitch => iyy,
            DofKind::Yaw => izz,
        };
        if dof.kind == DofKind::Vertical {
            gravity_load[i] = m * GRAVITY;
        }
    }
    (mass, gravity_load)
}

/// A translational element's data for the geometric stiffness: its index
/// in the assembled elements, its two parts, their arms from the parts'
/// centres of gravity, and its axis.
type Preloaded = (usize, Part, Part, Vector3<f64>, Vector3<f64>, Axis);

/// The elements acting in `mode`: their directions, the elastic stiffness
/// and the linear damping, and what the geometric stiffness needs.
struct Linear {
    elastic: DMatrix<f64>,
    damping: DMatrix<f64>,
    elements: Vec<AssembledElement>,
    geometry: Vec<Preloaded>,
}

/// Directions, elastic stiffness and damping of the elements.
fn linear_elements(v: &Vehicle, map: &DofMap, mode: Mode) -> Linear {
    let n = map.dofs.len();
    let mut elastic = DMatrix::zeros(n, n);
    let mut damping = DMatrix::zeros(n, n);
    let mut elements = Vec::new();
    let mut geometry = Vec::new();
    for el in v.elements.iter().filter(|e| e.active_in(mode)) {
        let (i1, i2) = (map.of(el.first), map.of(el.second));
        let mut d: Vec<(usize, f64)> = if el.kind.is_rotational() {
            let k = el.axis.rotation().index();
            let mut d = Vec::new();
            if let Some(i) = i1[k] {
                d.push((i, 1.0));
            }
            if let Some(i) = i2[k] {
                d.push((i, -1.0));
            }
            d
        } else {
            let r1 = el.point_first - v.part_cog(el.first);
            let r2 = el.point_second - v.part_cog(el.second);
            let mut d = point_direction(i1, r1, el.axis);
            d.extend(
                point_direction(i2, r2, el.axis)
                    .into_iter()
                    .map(|(i, c)| (i, -c)),
            );
            geometry.push((elements.len(), el.first, el.second, r1, r2, el.axis));
            d
        };
        d.sort_by_key(|&(i, _)| i);
        if d.is_empty() {
            // Both ends lack the DOFs this element acts on (e.g. held by `dofs:`).
            if !el.kind.is_rotational() {
                geometry.pop();
            }
            continue;
        }
        add_outer(&mut elastic, &d, el.kind.linear_stiffness());
        add_outer(&mut damping, &d, el.kind.linear_damping());
        elements.push(AssembledElement {
            name: el.name.clone(),
            kind: el.kind,
            direction: d,
            static_force: 0.0,
        });
    }
    Linear {
        elastic,
        damping,
        elements,
        geometry,
    }
}

/// Geometric stiffness of the preloaded translational springs.
fn geometric_stiffness(
    map: &DofMap,
    geometry: &[Preloaded],
    elements: &[AssembledElement],
) -> DMatrix<f64> {
    let n = map.dofs.len();
    let mut geometric = DMatrix::zeros(n, n);
    for &(k, p1, p2, r1, r2, axis) in geometry {
        let force = elements[k].static_force;
        if force == 0.0 {
            continue;
        }
        let a = axis.unit();
        for (part, r, sign) in [(p1, r1, 1.0), (p2, r2, -1.0)] {
            let h = rotation_hessian(r, a);
            let idx = map.of(part);
            let rot = [DofKind::Roll, DofKind::Pitch, DofKind::Yaw];
            for (ri, ki) in rot.iter().enumerate() {
                for (rj, kj) in rot.iter().enumerate() {
                    if let (Some(i), Some(j)) = (idx[ki.index()], idx[kj.index()]) {
                        geometric[(i, j)] += sign * force * h[(ri, rj)];
                    }
                }
            }
        }
    }
    geometric
}

/// The wheelsets' DOFs and their static wheel loads `[left, right]` from
/// the reactions at equilibrium; an error message when a wheel is unloaded.
fn wheelsets_and_loads(
    v: &Vehicle,
    map: &DofMap,
    reaction: &DVector<f64>,
) -> Result<(Vec<WheelsetDofs>, Vec<[f64; 2]>), String> {
    let mut wheelsets = Vec::with_capacity(v.wheelsets.len());
    let mut static_wheel_loads = Vec::with_capacity(v.wheelsets.len());
    for (w, ws) in v.wheelsets.iter().enumerate() {
        let idx = &map.wheelset[w];
        let z = idx[DofKind::Vertical.index()].expect("wheelsets always carry z");
        let roll = idx[DofKind::Roll.index()].expect("wheelsets always carry roll");
        let h = ws.contact_half_spacing;
        let right = 0.5 * (reaction[z] + reaction[roll] / h);
        let left = 0.5 * (reaction[z] - reaction[roll] / h);
        for (rail, q) in [(Rail::Left, left), (Rail::Right, right)] {
            if q <= 0.0 {
                return Err(format!(
                    "the {rail} wheel of `{}` carries {q:.0} N at standstill: the vehicle tips over; \
                     check the centres of gravity and the spring spacing",
                    ws.name
                ));
            }
        }
        static_wheel_loads.push([left, right]);
        wheelsets.push(WheelsetDofs {
            name: ws.name.clone(),
            x: ws.x,
            wheel_radius: ws.wheel_radius,
            contact_half_spacing: h,
            mass: ws.mass,
            roll_inertia: ws.roll_inertia,
            yaw_inertia: ws.yaw_inertia,
            spin_inertia: ws.spin_inertia,
            z,
            roll,
            y: idx[DofKind::Lateral.index()],
            yaw: idx[DofKind::Yaw.index()],
        });
    }
    Ok((wheelsets, static_wheel_loads))
}

impl VehicleSystem {
    /// Index of the DOF called `name` (`carbody.z`).
    pub fn dof_index(&self, name: &str) -> Option<usize> {
        self.dofs.iter().position(|d| d.name == name)
    }

    /// Indices of all wheelset DOFs.
    pub fn wheelset_dof_indices(&self) -> Vec<usize> {
        self.dofs
            .iter()
            .enumerate()
            .filter(|(_, d)| matches!(d.part, Part::Wheelset(_)))
            .map(|(i, _)| i)
            .collect()
    }

    /// The elastic stiffness (`stiffness − geometric_stiffness`).
    pub fn elastic_stiffness(&self) -> DMatrix<f64> {
        &self.stiffness - &self.geometric_stiffness
    }

    /// `b_w`: the vertical displacement (down) of the nominal contact point
    /// of wheelset `w` on `rail` is `b_w·q = z + s·h·φ` (`s` = −1 left, +1 right).
    pub fn wheel_vertical_direction(&self, w: usize, rail: Rail) -> DVector<f64> {
        let ws = &self.wheelsets[w];
        let mut b = DVector::zeros(self.n_dof);
        b[ws.z] = 1.0;
        b[ws.roll] = rail.side() * ws.contact_half_spacing;
        b
    }

    /// The lateral displacement (to the right) of the nominal contact point
    /// of wheelset `w` on `rail`: `y − r₀·φ` (the contact point lies `r₀`
    /// below the wheelset centre); in Vertical mode only the roll term.
    pub fn wheel_lateral_direction(&self, w: usize, _rail: Rail) -> DVector<f64> {
        let ws = &self.wheelsets[w];
        let mut b = DVector::zeros(self.n_dof);
        if let Some(y) = ws.y {
            b[y] = 1.0;
        }
        b[ws.roll] = -ws.wheel_radius;
        b
    }

    /// Adds the nonlinear element forces at `(q, q')` into `f` (forces on
    /// the vehicle: a bump stop in contact pushes back, `f += −F·d`), and
    /// their tangent matrices into `k_t` and `c_t` as a **stiffness** and a
    /// **damping**: `k_t += −∂f/∂q`, `c_t += −∂f/∂q'` (positive for a stop
    /// in contact; add them to `K` and `C` in a Newton iteration matrix).
    /// The linear parts (`K q`, `C q'`) are not included.
    pub fn add_nonlinear(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        f: &mut DVector<f64>,
        k_t: &mut DMatrix<f64>,
        c_t: &mut DMatrix<f64>,
    ) {
        for el in self.elements.iter().filter(|e| e.kind.is_nonlinear()) {
            let e = el.project(q);
            let v = el.project(qd);
            let (force, df_de, df_dv) = el.kind.nonlinear_force(e, v);
            if force == 0.0 && df_de == 0.0 && df_dv == 0.0 {
                continue;
            }
            for &(i, ci) in &el.direction {
                f[i] -= force * ci;
            }
            if df_de != 0.0 {
                add_outer(k_t, &el.direction, df_de);
            }
            if df_dv != 0.0 {
                add_outer(c_t, &el.direction, df_dv);
            }
        }
    }

    /// Natural modes of the undamped linear system (`stiffness`, including
    /// the geometric part) with the DOFs in `held` fixed, lowest first.
    pub fn natural_modes(&self, held: &[usize]) -> Vec<NaturalMode> {
        statics::natural_modes(&self.mass, &self.stiffness, held)
            .into_iter()
            .map(|(lambda, shape, dominant)| NaturalMode {
                frequency_hz: lambda.signum() * lambda.abs().sqrt() / (2.0 * std::f64::consts::PI),
                dominant_dof: self.dofs[dominant].name.clone(),
                shape,
            })
            .collect()
    }

    /// Readable lines: DOF count, static wheel loads, lowest natural
    /// frequencies with the wheelsets held.
    pub fn summary_lines(&self) -> Vec<String> {
        let mut out = vec![format!(
            "  {} mode: {} DOFs ({} on bodies, {} on wheelsets), {} elements ({} nonlinear)",
            self.mode,
            self.n_dof,
            self.n_dof - self.wheelset_dof_indices().len(),
            self.wheelset_dof_indices().len(),
            self.elements.len(),
            self.elements
                .iter()
                .filter(|e| e.kind.is_nonlinear())
                .count(),
        )];
        let loads: Vec<String> = self
            .wheelsets
            .iter()
            .zip(&self.static_wheel_loads)
            .map(|(w, q)| format!("{} {:.2} | {:.2}", w.name, q[0] / 1e3, q[1] / 1e3))
            .collect();
        let total: f64 = self.static_wheel_loads.iter().map(|q| q[0] + q[1]).sum();
        out.push(format!(
            "    static wheel loads, kN (left | right): {}; total {:.2} kN",
            loads.join(", "),
            total / 1e3
        ));
        let modes = self.natural_modes(&self.wheelset_dof_indices());
        let shown: Vec<String> = modes
            .iter()
            .take(8)
            .map(|m| format!("{:.2} ({})", m.frequency_hz, m.dominant_dof))
            .collect();
        out.push(format!(
            "    lowest natural frequencies with the wheelsets held, Hz: {}",
            shown.join(", ")
        ));
        out
    }
}

impl fmt::Display for VehicleSystem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "vehicle {}", self.vehicle)?;
        for line in self.summary_lines() {
            writeln!(f, "{line}")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_kinematics_follow_the_frame_signs() {
        // all five DOFs present, indices 0..5 = y, z, roll, pitch, yaw
        let idx = [Some(0), Some(1), Some(2), Some(3), Some(4)];
        let r = Vector3::new(2.0, 1.0, 0.5);
        let dir = |axis| {
            let mut d = [0.0; 5];
            for (i, c) in point_direction(&idx, r, axis) {
                d[i] = c;
            }
            d
        };
        // z: a point to the right (r_y > 0) goes down with positive roll;
        // a point in front (r_x > 0) goes up (−z) with positive pitch.
        assert_eq!(dir(Axis::Z), [0.0, 1.0, 1.0, -2.0, 0.0]);
        // y: a point in front moves right with positive yaw; a point below
        // the CoG (r_z > 0) moves left with positive roll.
        assert_eq!(dir(Axis::Y), [1.0, 0.0, -0.5, 0.0, 2.0]);
        // x: a point below the CoG moves forward with positive pitch (front
        // up); a point to the right moves back with positive yaw.
        assert_eq!(dir(Axis::X), [0.0, 0.0, 0.0, 0.5, -1.0]);
    }

    #[test]
    fn rotation_hessian_is_the_second_order_rotation() {
        // compare ½θᵀHθ with the exact rotation of r about θ (Rodrigues),
        // to second order: a·(R − I − [θ]×) r for a small θ.
        let r = Vector3::new(0.7, -1.1, 0.4);
        let a = Vector3::new(0.0, 0.0, 1.0);
        let h = rotation_hessian(r, a);
        let theta = Vector3::new(1e-3, -2e-3, 1.5e-3);
        let angle = theta.norm();
        let k = theta / angle;
        let rot = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(k), angle);
        let exact = a.dot(&(rot * r - r - theta.cross(&r)));
        let second = 0.5 * (theta.transpose() * h * theta)[(0, 0)];
        // the remainder is third order: relative error of the order of |θ|
        assert!(
            (exact - second).abs() < 2.0 * angle * second.abs(),
            "{exact} {second}"
        );
        assert!((h - h.transpose()).norm() == 0.0);
    }
}
