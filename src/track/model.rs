//! Assembly of the flexible track section (seed section 3, Fig. 2).
//!
//! # Geometry
//!
//! Sleeper `i` (0-based) stands at `x = i·s` (`s` the spacing). The rails run
//! one bay beyond the first and last sleepers, from `x = −s` to `x = N·s`,
//! and end there: pinned in roll (rotations free; seed section 5), and
//! vertically and laterally either resting on the stiffness of the
//! continuing track ([`RailEnds::Elastic`], the default, see
//! [`super::continuation`]) or pinned as in the seed
//! ([`RailEnds::Pinned`]), so every sleeper is under a free rail node.
//! Each bay holds `elements_per_bay` rail elements; node `j` is at
//! `x = −s + j·s/epb`, and sleeper `i` is under node `(i+1)·epb`.
//!
//! # Degrees of freedom (signs as [`crate::frame`]: y right, z down)
//!
//! Per rail node and rail: lateral `v`, vertical `w`, roll `φ`, bending
//! rotation in the vertical plane `ψ_w` (≈ dw/dx) and in the horizontal plane
//! `ψ_v` (≈ dv/dx). Per sleeper: lateral `y`, vertical `z`, roll `φ_s`. The
//! DOFs are numbered station by station along the track (left rail, right
//! rail, then the sleeper under the station), so the matrices are narrowly
//! banded.
//!
//! With the pads and ballast acting at the rail nodes and the sleeper axis
//! (as in the seed's FTSM, section 3.1.3: "to restrain the five degrees of
//! freedom of the rail beam interface nodes"), the linear model splits
//! exactly into a **vertical** subsystem (`w, φ, ψ_w`; `z, φ_s`) and a
//! **lateral** one (`v, ψ_v`; `y`). [`Subsystem`] assembles either one or the
//! full model; a test checks that the full model has no coupling terms
//! between the two sets.
//!
//! # Elements
//!
//! - rails: [`super::beam::PlanarBeam`] in both planes, [`super::beam::TorsionBeam`] in roll;
//! - rail pad at every rail seat, between the rail node and the sleeper's rail
//!   seat at `y = ±a`: vertical (rail `w` against `z + side·a·φ_s`), lateral
//!   (`v` against `y`), roll (`φ` against `φ_s`), and the two rotations
//!   (`ψ_w`, `ψ_v` against the sleeper, which does not pitch or yaw);
//! - sleeper: rigid, mass in `y` and `z`, roll inertia in `φ_s`;
//! - ballast: two elements per sleeper at `y = ±a`, vertical on
//!   `z + side·a·φ_s`, lateral on `y`.
//!
//! # Voids (seed section 6.2, Fig. 8)
//!
//! A sleeper end with a gap `g > 0` has no vertical ballast element in the
//! linear matrices; it is a [`GapElement`] whose force is
//! `F = k·(z_end − g) + c·ż_end` while `z_end > g` and zero otherwise (never
//! tension; `z_end` measured from the position of the unloaded, weightless
//! track). Its lateral ballast element keeps `ballast.lateral.voided_fraction`
//! of its stiffness and damping. Sleeper ends with `g = 0` are the seed's
//! linear spring-dampers.

use super::beam::{PlanarBeam, TorsionBeam};
pub use super::continuation::RailEnds;
use super::continuation::{Plane, Winkler, add_elastic_ends, continuation};
use super::lateral_ends::{LateralPair, Torsion, add_roll_ends};
use super::params::{ELEMENTS_PER_BAY, SLEEPERS, TrackParams};
use super::supports::Supports;
use crate::frame::{GRAVITY, Rail};
use crate::sparse::{SparseError, Triplets};
use faer::sparse::SparseColMat;

/// Which part of the track model to assemble.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Subsystem {
    /// Vertical: rail `w`, `φ`, `ψ_w`; sleeper `z`, `φ_s`.
    Vertical,
    /// Lateral: rail `v`, `ψ_v`; sleeper `y`.
    Lateral,
    /// Everything.
    Full,
}

/// Rail DOF kinds, in their order within a rail node.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RailDof {
    /// Lateral displacement `v` (+y).
    V = 0,
    /// Vertical displacement `w` (+z, down).
    W = 1,
    /// Roll `φ` about x.
    Roll = 2,
    /// Bending rotation in the vertical plane (slope of `w`).
    PsiW = 3,
    /// Bending rotation in the horizontal plane (slope of `v`).
    PsiV = 4,
}

/// Sleeper DOF kinds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SleeperDof {
    /// Lateral `y`.
    Y = 0,
    /// Vertical `z` (down).
    Z = 1,
    /// Roll `φ_s`.
    Roll = 2,
}

impl Subsystem {
    fn has_rail(self, d: RailDof) -> bool {
        match self {
            Subsystem::Full => true,
            Subsystem::Vertical => matches!(d, RailDof::W | RailDof::Roll | RailDof::PsiW),
            Subsystem::Lateral => matches!(d, RailDof::V | RailDof::PsiV),
        }
    }
    fn has_sleeper(self, d: SleeperDof) -> bool {
        match self {
            Subsystem::Full => true,
            Subsystem::Vertical => matches!(d, SleeperDof::Z | SleeperDof::Roll),
            Subsystem::Lateral => matches!(d, SleeperDof::Y),
        }
    }
}

/// What to assemble: size, refinement, support and voids.
#[derive(Clone, Debug, PartialEq)]
pub struct TrackOptions {
    /// Number of sleepers (default: the track file's).
    pub sleepers: usize,
    /// Rail elements per bay, 1..=12.
    pub elements_per_bay: usize,
    /// Vertical ballast stiffness per sleeper end, N/m.
    pub ballast_stiffness: f64,
    /// Void gap per sleeper end, m, `[left, right]`; missing sleepers are sound.
    pub gaps: Vec<[f64; 2]>,
    /// Which subsystem.
    pub subsystem: Subsystem,
    /// How the rails end vertically at the section's ends.
    pub ends: RailEnds,
    /// Factor on the vertical ballast stiffness per sleeper end, `[left,
    /// right]` (support variability); missing sleepers have 1. The
    /// ballast damping stays the mean stiffness's.
    pub ballast_factors: Vec<[f64; 2]>,
}

impl TrackOptions {
    /// The track file's defaults: its sleepers, elements per bay and default
    /// ballast stiffness, no voids, the full model, pinned ends (the seed's;
    /// a vertical case asks for elastic ones, [`RailEnds`]).
    pub fn defaults(p: &TrackParams) -> Self {
        TrackOptions {
            sleepers: p.flexible.sleepers,
            elements_per_bay: p.flexible.elements_per_bay,
            ballast_stiffness: p.ballast.vertical.default_stiffness.0,
            gaps: Vec::new(),
            subsystem: Subsystem::Full,
            ends: RailEnds::Pinned,
            ballast_factors: Vec::new(),
        }
    }

    /// The vertical ballast stiffness under end `rail` of sleeper `i`, N/m:
    /// the stiffness times the end's factor.
    pub fn ballast_stiffness_at(&self, i: usize, rail: usize) -> f64 {
        self.ballast_stiffness * self.ballast_factors.get(i).map_or(1.0, |f| f[rail])
    }
}

/// A problem with the requested model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrackError {
    /// An option is out of its range.
    #[error("{what} must be {allowed}; got {got}")]
    Option {
        /// The option.
        what: &'static str,
        /// What is allowed.
        allowed: String,
        /// What was given.
        got: String,
    },
    /// A load or a void is off the flexible section.
    #[error("{0}")]
    Placement(String),
    /// A factorisation failed.
    #[error(transparent)]
    Sparse(#[from] SparseError),
    /// The gap iteration did not converge.
    #[error(
        "the void gap law did not converge after {iterations} iterations (residual {residual:.3e} N)"
    )]
    GapIteration {
        /// Iterations done.
        iterations: usize,
        /// Largest force residual.
        residual: f64,
    },
}

/// A voided sleeper end: the nonlinear vertical ballast element.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GapElement {
    /// Sleeper index.
    pub sleeper: usize,
    /// Which end.
    pub rail: Rail,
    /// Gap, m (> 0).
    pub gap: f64,
    /// Ballast stiffness once closed, N/m.
    pub stiffness: f64,
    /// Ballast damping once fully closed, N·s/m.
    pub damping: f64,
    /// Closure over which the damping builds up, m (> 0).
    pub damping_onset: f64,
    /// The sleeper's vertical DOF.
    pub z: usize,
    /// The sleeper's roll DOF (absent in a lateral-only model, where gaps do not appear).
    pub roll: Option<usize>,
    /// Lever arm of the end on the roll DOF: `side·a`.
    pub arm: f64,
}

impl GapElement {
    /// Vertical displacement of the sleeper end (down positive).
    #[inline]
    pub fn displacement(&self, u: &[f64]) -> f64 {
        u[self.z] + self.roll.map_or(0.0, |r| self.arm * u[r])
    }
    /// The element's force (compression positive) for end displacement `z`
    /// and velocity `zd`: with the closure `d = z − g`,
    /// `F = max(0, k d + c ż min(1, d/d_c))` while `d > 0`, else 0; never
    /// tension. The damping ramps in over the onset closure `d_c` so that the
    /// force is continuous in `z` (a plain Kelvin–Voigt element jumps by
    /// `c ż` when the gap closes with a velocity, and the implicit step
    /// then has no solution).
    #[inline]
    pub fn force(&self, z: f64, zd: f64) -> f64 {
        self.law(z, zd, 0.0).0
    }

    /// The force and its derivative `dF/dz` when the velocity follows the
    /// displacement as `dż/dz = a1` (the time scheme's velocity factor).
    #[inline]
    pub fn law(&self, z: f64, zd: f64, a1: f64) -> (f64, f64) {
        let d = z - self.gap;
        if d <= 0.0 {
            return (0.0, 0.0);
        }
        let (r, dr) = if d < self.damping_onset {
            (d / self.damping_onset, 1.0 / self.damping_onset)
        } else {
            (1.0, 0.0)
        };
        let f = self.stiffness * d + self.damping * zd * r;
        if f <= 0.0 {
            return (0.0, 0.0);
        }
        (f, self.stiffness + self.damping * (a1 * r + zd * dr))
    }
}

/// Where a point on a rail is in the mesh, and how its displacement follows
/// from the nodes (seed section 4 a-b: cubic shape functions).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RailPoint {
    /// Element index (0-based from `x = −s`).
    pub element: usize,
    /// Position in the element, `ξ ∈ [0, 1)`.
    pub xi: f64,
    /// Vertical DOFs `[w₁, ψ_w₁, w₂, ψ_w₂]` (None: fixed or not assembled).
    pub w_dofs: [Option<usize>; 4],
    /// Vertical shape functions at ξ.
    pub w_shape: [f64; 4],
    /// Extra vertical flexibility of the rail under a point force at ξ, m/N.
    pub w_local_compliance: f64,
    /// Lateral DOFs `[v₁, ψ_v₁, v₂, ψ_v₂]`.
    pub v_dofs: [Option<usize>; 4],
    /// Lateral shape functions at ξ.
    pub v_shape: [f64; 4],
    /// Extra lateral flexibility under a point force at ξ, m/N.
    pub v_local_compliance: f64,
    /// Roll DOFs `[φ₁, φ₂]`.
    pub roll_dofs: [Option<usize>; 2],
    /// Linear roll interpolation `[1 − ξ, ξ]`.
    pub roll_shape: [f64; 2],
}

impl RailPoint {
    /// Interpolated vertical displacement from the nodal vector `u`.
    pub fn w(&self, u: &[f64]) -> f64 {
        interp(&self.w_dofs, &self.w_shape, u)
    }
    /// Interpolated lateral displacement.
    pub fn v(&self, u: &[f64]) -> f64 {
        interp(&self.v_dofs, &self.v_shape, u)
    }
    /// Interpolated roll.
    pub fn roll(&self, u: &[f64]) -> f64 {
        interp(&self.roll_dofs, &self.roll_shape, u)
    }
}

fn interp<const N: usize>(dofs: &[Option<usize>; N], n: &[f64; N], u: &[f64]) -> f64 {
    dofs.iter()
        .zip(n)
        .filter_map(|(d, s)| d.map(|d| u[d] * s))
        .sum()
}

/// The element matrices, the same for every rail element.
#[derive(Clone, Debug, PartialEq)]
pub struct ElementMatrices {
    /// Vertical-plane stiffness `[w₁, ψ₁, w₂, ψ₂]`.
    pub k_vertical: [[f64; 4]; 4],
    /// Vertical-plane mass.
    pub m_vertical: [[f64; 4]; 4],
    /// Horizontal-plane stiffness `[v₁, ψ₁, v₂, ψ₂]`.
    pub k_lateral: [[f64; 4]; 4],
    /// Horizontal-plane mass.
    pub m_lateral: [[f64; 4]; 4],
    /// Torsion stiffness `[φ₁, φ₂]`.
    pub k_torsion: [[f64; 2]; 2],
    /// Torsion mass.
    pub m_torsion: [[f64; 2]; 2],
    /// Consistent nodal loads of the rail's self-weight on a vertical element.
    pub gravity_load: [f64; 4],
}

/// The assembled flexible track section.
#[derive(Debug)]
pub struct TrackModel {
    /// The track data.
    pub params: TrackParams,
    /// The options it was assembled with.
    pub options: TrackOptions,
    /// Sleeper spacing, m.
    pub spacing: f64,
    /// Rail-seat half distance `a`, m.
    pub seat: f64,
    /// Rail node positions, m.
    pub node_x: Vec<f64>,
    /// Rail DOFs per node: `[left, right][RailDof as usize]`.
    pub rail_dofs: Vec<[[Option<usize>; 5]; 2]>,
    /// Sleeper DOFs `[SleeperDof as usize]`.
    pub sleeper_dofs: Vec<[Option<usize>; 3]>,
    /// Node under which each sleeper stands.
    pub sleeper_node: Vec<usize>,
    /// Number of DOFs.
    pub n_dof: usize,
    /// Mass matrix.
    pub mass: SparseColMat<usize, f64>,
    /// Damping matrix of the linear elements.
    pub damping: SparseColMat<usize, f64>,
    /// Stiffness matrix of the linear elements.
    pub stiffness: SparseColMat<usize, f64>,
    /// Gravity load vector (track self-weight), N.
    pub gravity: Vec<f64>,
    /// The voided sleeper ends.
    pub gaps: Vec<GapElement>,
    /// Vertical-plane rail element.
    pub vertical_beam: PlanarBeam,
    /// Horizontal-plane rail element.
    pub lateral_beam: PlanarBeam,
    /// Torsion element.
    pub torsion_beam: TorsionBeam,
    /// The element matrices.
    pub elements: ElementMatrices,
    /// Vertical ballast damping per sleeper end for the chosen stiffness, N·s/m.
    pub ballast_damping: f64,
    /// The static continuation beyond the section's ends, `None` when the
    /// rails are pinned there ([`super::continuation`]).
    pub continuation: Option<Winkler>,
    /// Its lateral counterpart, `None` also when the model has no lateral
    /// plane (the vertical subsystem).
    pub lateral_continuation: Option<LateralPair>,
    /// The continuation in roll, with the lateral one (the full model).
    pub roll_continuation: Option<Torsion>,
}

impl TrackModel {
    /// Assembles the model. Errors when an option is out of range.
    pub fn new(params: &TrackParams, options: &TrackOptions) -> Result<TrackModel, TrackError> {
        check_options(options)?;
        let n = options.sleepers;
        let epb = options.elements_per_bay;
        let kb = options.ballast_stiffness;
        let s = params.sleeper.spacing.0;
        let a = params.sleeper.rail_seat_half_distance.0;
        let le = s / epb as f64;
        let n_nodes = (n + 1) * epb + 1;
        let node_x: Vec<f64> = (0..n_nodes).map(|j| -s + j as f64 * le).collect();
        let sleeper_node: Vec<usize> = (0..n).map(|i| (i + 1) * epb).collect();
        let (rail_dofs, sleeper_dofs, n_dof) = number_dofs(n, epb, options);
        let (vertical_beam, lateral_beam, torsion_beam) = rail_beams(params, le);

        let mut km = Triplets::new(n_dof);
        let mut cm = Triplets::new(n_dof);
        let mut mm = Triplets::new(n_dof);
        let mut gravity = vec![0.0; n_dof];
        let elements = ElementMatrices::of(params, &vertical_beam, &lateral_beam, &torsion_beam);
        add_rails(&mut km, &mut mm, &mut gravity, &rail_dofs, &elements);
        let cb = params.ballast_damping(kb);
        let supports = Supports {
            rail_dofs: &rail_dofs,
            sleeper_dofs: &sleeper_dofs,
            sleeper_node: &sleeper_node,
            seat: a,
            ballast_damping: cb,
        };
        let gaps = supports.add(params, options, [&mut km, &mut cm, &mut mm], &mut gravity);
        let (winkler, lateral_winkler, torsion) = match options.ends {
            RailEnds::Elastic => {
                let stiff = [vertical_beam.ei, lateral_beam.ei, torsion_beam.gj];
                let (v, l, t) = continuation(params, options, cb, stiff, planes(options))?;
                (Some(v), l, t)
            }
            RailEnds::Pinned => (None, None, None),
        };
        let bending = [
            (
                Plane::Vertical,
                winkler.as_ref().map(|w| [w, w]),
                &vertical_beam,
            ),
            (
                Plane::Lateral,
                lateral_winkler.as_ref().map(|p| p.modes()),
                &lateral_beam,
            ),
        ];
        for (plane, modes, beam) in bending {
            if let Some(modes) = modes {
                add_elastic_ends(
                    [&mut km, &mut cm, &mut mm],
                    &mut gravity,
                    &rail_dofs,
                    (plane, modes, beam),
                    params.rail.mass_per_length.0,
                );
            }
        }
        if let Some(t) = &torsion {
            add_roll_ends([&mut km, &mut cm, &mut mm], &rail_dofs, t, le, s);
        }

        Ok(TrackModel {
            params: params.clone(),
            options: options.clone(),
            spacing: s,
            seat: a,
            node_x,
            rail_dofs,
            sleeper_dofs,
            sleeper_node,
            n_dof,
            mass: mm.build("mass")?,
            damping: cm.build("damping")?,
            stiffness: km.build("stiffness")?,
            gravity,
            gaps,
            vertical_beam,
            lateral_beam,
            torsion_beam,
            elements,
            ballast_damping: cb,
            continuation: winkler,
            lateral_continuation: lateral_winkler,
            roll_continuation: torsion,
        })
    }

    /// Number of sleepers.
    pub fn n_sleepers(&self) -> usize {
        self.sleeper_node.len()
    }

    /// Element length, m.
    pub fn element_length(&self) -> f64 {
        self.vertical_beam.length
    }

    /// Position of sleeper `i`, m.
    pub fn sleeper_x(&self, i: usize) -> f64 {
        i as f64 * self.spacing
    }

    /// The x-range of the flexible rail (pinned at both ends), m.
    pub fn rail_range(&self) -> (f64, f64) {
        (self.node_x[0], *self.node_x.last().expect("nodes"))
    }

    /// The DOF of `kind` of `rail` at node `node`, if assembled and free.
    pub fn rail_dof(&self, node: usize, rail: Rail, kind: RailDof) -> Option<usize> {
        self.rail_dofs[node][rail.index()][kind as usize]
    }

    /// The DOF of `kind` of sleeper `i`, if assembled.
    pub fn sleeper_dof(&self, i: usize, kind: SleeperDof) -> Option<usize> {
        self.sleeper_dofs[i][kind as usize]
    }

    /// Locates `x` on `rail`. `None` when `x` is outside the flexible rail.
    pub fn rail_point(&self, rail: Rail, x: f64) -> Option<RailPoint> {
        let (x0, x1) = self.rail_range();
        if !(x >= x0 && x <= x1) {
            return None;
        }
        let le = self.element_length();
        let n_el = self.node_x.len() - 1;
        let mut e = ((x - x0) / le).floor() as usize;
        if e >= n_el {
            e = n_el - 1;
        }
        let xi = ((x - self.node_x[e]) / le).clamp(0.0, 1.0);
        let r = rail.index();
        let (d1, d2) = (&self.rail_dofs[e][r], &self.rail_dofs[e + 1][r]);
        let pick = |a: RailDof, b: RailDof| {
            [
                d1[a as usize],
                d1[b as usize],
                d2[a as usize],
                d2[b as usize],
            ]
        };
        Some(RailPoint {
            element: e,
            xi,
            w_dofs: pick(RailDof::W, RailDof::PsiW),
            w_shape: self.vertical_beam.shape_w(xi),
            w_local_compliance: self.vertical_beam.local_compliance(xi),
            v_dofs: pick(RailDof::V, RailDof::PsiV),
            v_shape: self.lateral_beam.shape_w(xi),
            v_local_compliance: self.lateral_beam.local_compliance(xi),
            roll_dofs: [d1[RailDof::Roll as usize], d2[RailDof::Roll as usize]],
            roll_shape: [1.0 - xi, xi],
        })
    }

    /// Adds a vertical force `p` (N, downward positive) on `rail` at `x` to
    /// the load vector `f`, through the element's shape functions.
    pub fn add_vertical_load(
        &self,
        f: &mut [f64],
        rail: Rail,
        x: f64,
        p: f64,
    ) -> Result<(), TrackError> {
        let pt = self.rail_point(rail, x).ok_or_else(|| self.off_rail(x))?;
        scatter(f, &pt.w_dofs, &pt.w_shape, p);
        Ok(())
    }

    /// Adds a lateral force `p` (N, +y to the right) on `rail` at `x`.
    pub fn add_lateral_load(
        &self,
        f: &mut [f64],
        rail: Rail,
        x: f64,
        p: f64,
    ) -> Result<(), TrackError> {
        let pt = self.rail_point(rail, x).ok_or_else(|| self.off_rail(x))?;
        scatter(f, &pt.v_dofs, &pt.v_shape, p);
        Ok(())
    }

    fn off_rail(&self, x: f64) -> TrackError {
        let (x0, x1) = self.rail_range();
        TrackError::Placement(format!(
            "a load at x = {x:.3} m is off the flexible rail, which runs from {x0:.3} m to {x1:.3} m \
             (sleeper 0 at x = 0, spacing {:.3} m)",
            self.spacing
        ))
    }
}

/// The options' ranges: the number of sleepers, the elements per bay, the
/// ballast stiffness and the void gaps.
fn check_options(options: &TrackOptions) -> Result<(), TrackError> {
    let n = options.sleepers;
    if !(SLEEPERS.0..=SLEEPERS.1).contains(&n) {
        return Err(TrackError::Option {
            what: "the number of sleepers",
            allowed: format!("between {} and {}", SLEEPERS.0, SLEEPERS.1),
            got: n.to_string(),
        });
    }
    let epb = options.elements_per_bay;
    if !(ELEMENTS_PER_BAY.0..=ELEMENTS_PER_BAY.1).contains(&epb) {
        return Err(TrackError::Option {
            what: "elements_per_bay",
            allowed: format!(
                "between {} (the seed's discrete rail; 8-12 is its FE rail) and {}",
                ELEMENTS_PER_BAY.0, ELEMENTS_PER_BAY.1
            ),
            got: epb.to_string(),
        });
    }
    let kb = options.ballast_stiffness;
    if !(kb.is_finite() && kb > 0.0) {
        return Err(TrackError::Option {
            what: "the ballast stiffness",
            allowed: "> 0 N/m".into(),
            got: format!("{kb} N/m"),
        });
    }
    if options.gaps.len() > n {
        return Err(TrackError::Placement(format!(
            "the void layout has {} sleepers but the flexible section has {n}",
            options.gaps.len()
        )));
    }
    if options.ballast_factors.len() > n
        || options
            .ballast_factors
            .iter()
            .flatten()
            .any(|f| !(f.is_finite() && *f > 0.0))
    {
        return Err(TrackError::Option {
            what: "the ballast stiffness factors",
            allowed: format!("at most {n} sleepers, each factor > 0"),
            got: format!("{} sleepers", options.ballast_factors.len()),
        });
    }
    for (i, g) in options.gaps.iter().enumerate() {
        for (r, v) in g.iter().enumerate() {
            if !(v.is_finite() && *v >= 0.0 && *v < 0.1) {
                return Err(TrackError::Placement(format!(
                    "sleeper {i} {} end: the void gap must be between 0 and 100 mm; got {:.3} mm",
                    Rail::BOTH[r],
                    v * 1e3
                )));
            }
        }
    }

    Ok(())
}

/// Which continuations beyond the ends the subsystem has besides the
/// vertical one: the lateral (with a lateral plane) and the roll (with
/// the lateral plane and roll, the full model; the vertical model's roll
/// carries no moment and stays pinned at the ends).
fn planes(options: &TrackOptions) -> [bool; 2] {
    let sub = options.subsystem;
    let lateral = sub.has_rail(RailDof::V);
    [lateral, lateral && sub.has_rail(RailDof::Roll)]
}

/// The rail and sleeper degrees of freedom, numbered station by station
/// (the rails' ends pinned in v, w and roll when the ends are pinned, and
/// in roll when there is no roll continuation), and their count.
#[allow(clippy::type_complexity)]
fn number_dofs(
    n: usize,
    epb: usize,
    options: &TrackOptions,
) -> (Vec<[[Option<usize>; 5]; 2]>, Vec<[Option<usize>; 3]>, usize) {
    let sub = options.subsystem;
    let pinned_ends = options.ends == RailEnds::Pinned;
    let n_nodes = (n + 1) * epb + 1;
    // Number the DOFs station by station.
    let mut next = 0usize;
    let mut take = |present: bool| {
        if present {
            next += 1;
            Some(next - 1)
        } else {
            None
        }
    };
    let mut rail_dofs = vec![[[None; 5]; 2]; n_nodes];
    let mut sleeper_dofs = vec![[None; 3]; n];
    let kinds = [
        RailDof::V,
        RailDof::W,
        RailDof::Roll,
        RailDof::PsiW,
        RailDof::PsiV,
    ];
    let skinds = [SleeperDof::Y, SleeperDof::Z, SleeperDof::Roll];
    for j in 0..n_nodes {
        let end = j == 0 || j == n_nodes - 1;
        for r in 0..2 {
            for k in kinds {
                let pinned = end
                    && match k {
                        RailDof::V | RailDof::W => pinned_ends,
                        RailDof::Roll => pinned_ends || !planes(options)[1],
                        RailDof::PsiW | RailDof::PsiV => false,
                    };
                rail_dofs[j][r][k as usize] = take(sub.has_rail(k) && !pinned);
            }
        }
        if j >= epb && (j - epb) % epb == 0 && (j - epb) / epb < n {
            let i = (j - epb) / epb;
            for k in skinds {
                sleeper_dofs[i][k as usize] = take(sub.has_sleeper(k));
            }
        }
    }
    let n_dof = next;

    (rail_dofs, sleeper_dofs, n_dof)
}

/// The rail's vertical, lateral and torsion elements of length `le`.
fn rail_beams(params: &TrackParams, le: f64) -> (PlanarBeam, PlanarBeam, TorsionBeam) {
    let rail = &params.rail;
    let g_mod = rail.shear_modulus();
    let rho = rail.density();
    let vertical_beam = PlanarBeam {
        ei: rail.young_modulus.0 * rail.i_vertical_bending.0,
        kga: rail.shear_coefficient_vertical * g_mod * rail.area.0,
        rho_a: rail.mass_per_length.0,
        rho_i: rho * rail.i_vertical_bending.0,
        length: le,
    };
    let lateral_beam = PlanarBeam {
        ei: rail.young_modulus.0 * rail.i_lateral_bending.0,
        kga: rail.shear_coefficient_lateral * g_mod * rail.area.0,
        rho_a: rail.mass_per_length.0,
        rho_i: rho * rail.i_lateral_bending.0,
        length: le,
    };
    let torsion_beam = TorsionBeam {
        gj: g_mod * rail.torsion_constant.0,
        rho_ip: rail.roll_inertia_per_length(),
        length: le,
    };

    (vertical_beam, lateral_beam, torsion_beam)
}

impl ElementMatrices {
    fn of(
        params: &TrackParams,
        vertical_beam: &PlanarBeam,
        lateral_beam: &PlanarBeam,
        torsion_beam: &TorsionBeam,
    ) -> ElementMatrices {
        let rail = &params.rail;
        ElementMatrices {
            k_vertical: to_arr4(&vertical_beam.stiffness()),
            m_vertical: to_arr4(&vertical_beam.mass()),
            k_lateral: to_arr4(&lateral_beam.stiffness()),
            m_lateral: to_arr4(&lateral_beam.mass()),
            k_torsion: to_arr2(&torsion_beam.stiffness()),
            m_torsion: to_arr2(&torsion_beam.mass()),
            // Consistent gravity load of the rail's weight on a vertical element.
            gravity_load: vertical_beam.uniform_load(rail.mass_per_length.0 * GRAVITY),
        }
    }
}

/// Adds the rail elements (vertical, lateral, torsion; both rails) and the
/// consistent gravity load of the rail's weight.
fn add_rails(
    km: &mut Triplets,
    mm: &mut Triplets,
    gravity: &mut [f64],
    rail_dofs: &[[[Option<usize>; 5]; 2]],
    elements: &ElementMatrices,
) {
    let n_nodes = rail_dofs.len();
    let (kv, mv, kl, ml, kt, mt) = (
        &elements.k_vertical,
        &elements.m_vertical,
        &elements.k_lateral,
        &elements.m_lateral,
        &elements.k_torsion,
        &elements.m_torsion,
    );
    let grav_e = elements.gravity_load;
    for e in 0..n_nodes - 1 {
        for r in 0..2 {
            let (d1, d2) = (&rail_dofs[e][r], &rail_dofs[e + 1][r]);
            let wd = element_dofs(rail_dofs, e, r, Plane::Vertical);
            km.add_block(&wd, kv);
            mm.add_block(&wd, mv);
            for (d, f) in wd.iter().zip(grav_e) {
                if let Some(d) = d {
                    gravity[*d] += f;
                }
            }
            let vd = element_dofs(rail_dofs, e, r, Plane::Lateral);
            km.add_block(&vd, kl);
            mm.add_block(&vd, ml);
            let td = [d1[RailDof::Roll as usize], d2[RailDof::Roll as usize]];
            km.add_block(&td, kt);
            mm.add_block(&td, mt);
        }
    }
}

fn to_arr4(m: &nalgebra::Matrix4<f64>) -> [[f64; 4]; 4] {
    let mut a = [[0.0; 4]; 4];
    for (i, row) in a.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = m[(i, j)];
        }
    }
    a
}

fn to_arr2(m: &nalgebra::Matrix2<f64>) -> [[f64; 2]; 2] {
    [[m[(0, 0)], m[(0, 1)]], [m[(1, 0)], m[(1, 1)]]]
}

/// The DOFs of rail element `e` of rail `r` in `plane`: `[w₁, ψ_w₁, w₂,
/// ψ_w₂]` (vertical) or `[v₁, ψ_v₁, v₂, ψ_v₂]` (lateral).
pub(super) fn element_dofs(
    rail_dofs: &[[[Option<usize>; 5]; 2]],
    e: usize,
    r: usize,
    plane: Plane,
) -> [Option<usize>; 4] {
    let (d1, d2) = (&rail_dofs[e][r], &rail_dofs[e + 1][r]);
    let [u, psi] = plane.dofs();
    [
        d1[u as usize],
        d1[psi as usize],
        d2[u as usize],
        d2[psi as usize],
    ]
}

pub(super) fn add_diag(t: &mut Triplets, d: Option<usize>, v: f64) {
    if let Some(d) = d {
        t.add(d, d, v);
    }
}

/// Adds `k · b bᵀ` on `dofs` (a spring acting on the relative displacement `b · u`).
pub(super) fn add_spring<const N: usize>(
    t: &mut Triplets,
    dofs: &[Option<usize>; N],
    b: &[f64; N],
    k: f64,
) {
    let mut blk = [[0.0; N]; N];
    for i in 0..N {
        for j in 0..N {
            blk[i][j] = k * b[i] * b[j];
        }
    }
    t.add_block(dofs, &blk);
}

/// Adds the force `p` distributed by the shape functions to the load vector.
fn scatter(f: &mut [f64], dofs: &[Option<usize>], shape: &[f64], p: f64) {
    for (d, n) in dofs.iter().zip(shape) {
        if let Some(d) = d {
            f[*d] += p * n;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn element() -> GapElement {
        GapElement {
            sleeper: 0,
            rail: Rail::Left,
            gap: 2e-3,
            stiffness: 6e7,
            damping: 1.28e5,
            damping_onset: 5e-5,
            z: 0,
            roll: None,
            arm: 0.0,
        }
    }

    #[test]
    fn the_gap_law_is_continuous_where_the_gap_closes_and_where_the_damping_is_full() {
        let e = element();
        let zd = 0.12; // closing at 0.12 m/s
        // At closure: no jump of c·ż (that is 15.4 kN here).
        assert_eq!(e.force(e.gap, zd), 0.0);
        assert!(e.force(e.gap + 1e-9, zd) < 10.0);
        // At the end of the onset: the full Kelvin–Voigt force on both sides.
        let d = e.damping_onset;
        let full = e.stiffness * d + e.damping * zd;
        for z in [e.gap + d * (1.0 - 1e-9), e.gap + d * (1.0 + 1e-9)] {
            assert!((e.force(z, zd) - full).abs() < 1e-5 * full);
        }
        // Never tension: separating fast gives zero.
        assert_eq!(e.force(e.gap + 2.0 * d, -1.0), 0.0);
    }

    #[test]
    fn the_gap_law_derivative_matches_finite_differences() {
        let e = element();
        let a1 = 2e4; // Newmark γ/(β dt) at dt = 0.1 ms
        // ż follows z as ż = a1 (z − z0) + b.
        let (z0, b) = (e.gap, 0.05);
        let f = |z: f64| e.law(z, a1 * (z - z0) + b, a1).0;
        for d in [1e-5, 3e-5, 1e-4, 1e-3] {
            let z = e.gap + d;
            let h = 1e-9;
            let fd = (f(z + h) - f(z - h)) / (2.0 * h);
            let (_, df) = e.law(z, a1 * (z - z0) + b, a1);
            assert!((df - fd).abs() < 1e-5 * fd.abs(), "d = {d}: {df} vs {fd}");
        }
    }
}
