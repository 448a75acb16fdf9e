//! Contact geometry of a wheel on its rail, tables for the time-step loop,
//! and the rigid-wheelset tables (rolling-radius difference, conicity).
//!
//! # Per wheel–rail pair (the flexible-track query)
//!
//! Everything is in the pair frame of [`super`] (η toward the field side,
//! z down). The rail profile is inclined (1 in 40 by default: rotated by −α
//! about its reference point, the crown of the upright rail) and placed so
//! that its gauge point, `gauge_depth` (14 mm) below the top of the
//! inclined rail, lies at G/2 from the track centre. The wheel's reference
//! point is its taping-line point; it sits `L = B/2 + t` from the track
//! centre (B back-to-back, t inner face to taping line, 1360/2 + 70 =
//! 750 mm), and at its **nominal height** the centred wheel just touches
//! its rail.
//!
//! A pair state is the wheel reference point's position relative to the
//! rail reference point, from nominal, and the relative roll:
//!
//! - `lateral` Δη (m): positive moves the wheel toward the field side, which
//!   brings its flange toward the rail's gauge face;
//! - `roll` θ (rad): the wheel profile turned about its reference point,
//!   positive turning its field side down (θ = side · φ_track).
//!
//! For each state the vertical gap between the two profiles,
//! `d(η_w) = z_rail(η) − z_wheel(η_w)` at the wheel point η_w (η its
//! position over the rail), is searched for local minima; there can be a
//! tread candidate and a flange candidate (classified by the wheel lateral
//! coordinate of the minimum: a flange candidate lies inward of the point
//! where the wheel's own slope angle first exceeds
//! [`GeometryConfig::flange_split_angle`]). Each candidate is refined by
//! Newton's method on the smooth profile curves to the point of common
//! tangent and carries: the gap g (at nominal height), the lateral
//! positions on wheel and rail profile, the rolling radius `r0 + z_w`, the
//! contact angle γ = −atan(dz_rail/dη), the rail and wheel lateral
//! curvatures (convex positive), the principal relative curvatures
//! `A = cos γ / (2r)` (rolling direction; the rail is straight) and
//! `B = (κ_rail + κ_wheel)/2` (lateral), and the Hertz shape for them.
//!
//! Normal approach of a candidate when the wheel reference point is `v`
//! below its nominal height relative to the rail reference point (z down):
//! `δ = (v − g) cos γ` if `v > g` (see [`ContactCandidate::approach`]).
//!
//! [`PairTable`] holds these over a grid of Δη × θ and interpolates
//! bilinearly (a candidate present at only some corners is interpolated from
//! those, and is absent when they carry less than half the weight).
//!
//! # Rigid wheelset
//!
//! For the wheelset tables ([`WheelsetGeometry::rigid_row`]) the rails are
//! rigid and at nominal position; for a lateral shift y of the wheelset (the
//! track frame's y, positive to the right) its roll φ and vertical
//! displacement z follow from both wheels touching their rails. The rolling
//! radius difference is `Δr = r_right − r_left` (positive for y > 0), and
//! the equivalent conicity at amplitude Â the harmonic linearisation
//! (EN 15302's linear-regression form of it)
//! `λ = (1/(2πÂ)) ∫₀^{2π} Δr(Â sin τ) sin τ dτ`.

use super::hertz::{Elastic, HertzShape};
use super::profile::{CurvePoint, Profile, ProfileCurve, ProfileKind};
use super::{ContactError, check_range};
use crate::frame::Rail;

/// Where the track puts the rails.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackLayout {
    /// Track gauge between the gauge points, m; allowed 1.0 to 1.7.
    pub gauge: f64,
    /// Rail inclination toward the track centre, rad; allowed 0 to 0.1
    /// (1 in 40 is atan(1/40)).
    pub inclination: f64,
    /// Depth of the gauge point below the top of the rail, m; allowed 5 to 25 mm.
    pub gauge_depth: f64,
}

impl Default for TrackLayout {
    /// Standard gauge 1435 mm, 1 in 40, gauge measured 14 mm below the top.
    fn default() -> Self {
        TrackLayout {
            gauge: 1.435,
            inclination: (1.0f64 / 40.0).atan(),
            gauge_depth: 0.014,
        }
    }
}

/// Where the wheelset puts the wheels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelsetLayout {
    /// Distance between the inner faces of the wheels, m; allowed 1.0 to 1.6.
    pub back_to_back: f64,
    /// Distance from a wheel's inner face to its taping line, m; allowed 0.03 to 0.1.
    pub taping_line_offset: f64,
    /// Rolling radius at the taping line, m; allowed 0.2 to 0.7.
    pub nominal_radius: f64,
}

impl Default for WheelsetLayout {
    /// Back-to-back 1360 mm, taping line 70 mm from the inner face
    /// (EN 13715), radius 0.46 m (the Manchester benchmark wheel).
    fn default() -> Self {
        WheelsetLayout {
            back_to_back: 1.360,
            taping_line_offset: super::profile::s1002::TAPING_LINE_FROM_BACK,
            nominal_radius: 0.46,
        }
    }
}

impl WheelsetLayout {
    /// The lateral distance of each taping-line point from the wheelset
    /// centre, `B/2 + t`, m.
    pub fn taping_half_spacing(&self) -> f64 {
        0.5 * self.back_to_back + self.taping_line_offset
    }
}

/// Everything the contact geometry needs besides the two profiles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeometryConfig {
    /// The track.
    pub track: TrackLayout,
    /// The wheelset.
    pub wheelset: WheelsetLayout,
    /// Wheel and rail steel (for the Hertz constants stored per candidate).
    pub elastic: Elastic,
    /// A contact on the wheel inward of the point where the wheel's own
    /// slope angle first exceeds this is a flange contact, rad; allowed 0.05 to 1.
    /// assumption: 0.2 rad (11.5°) puts the S1002 boundary between its tread
    /// and its flange root, where new profiles jump from one to the other.
    pub flange_split_angle: f64,
    /// Resampling spacing of both profiles, m; allowed 1 µm to 0.1 mm.
    pub spacing: f64,
}

impl Default for GeometryConfig {
    fn default() -> Self {
        GeometryConfig {
            track: TrackLayout::default(),
            wheelset: WheelsetLayout::default(),
            elastic: Elastic::default(),
            flange_split_angle: 0.2,
            spacing: 2e-5,
        }
    }
}

impl GeometryConfig {
    /// Checks every allowed range.
    pub fn validate(&self) -> Result<(), ContactError> {
        check_range(
            "gauge",
            self.track.gauge,
            1.0,
            1.7,
            "the gauge must be between 1000 mm and 1700 mm",
        )?;
        check_range(
            "inclination",
            self.track.inclination,
            0.0,
            0.1,
            "the rail inclination must be between 0 and 0.1 rad (1 in 10)",
        )?;
        check_range(
            "gauge depth",
            self.track.gauge_depth,
            0.005,
            0.025,
            "the gauge point depth must be between 5 mm and 25 mm",
        )?;
        check_range(
            "back-to-back",
            self.wheelset.back_to_back,
            1.0,
            1.6,
            "the back-to-back distance must be between 1000 mm and 1600 mm",
        )?;
        check_range(
            "taping line offset",
            self.wheelset.taping_line_offset,
            0.03,
            0.1,
            "the taping line must be between 30 mm and 100 mm from the inner face",
        )?;
        check_range(
            "wheel radius",
            self.wheelset.nominal_radius,
            0.2,
            0.7,
            "the nominal wheel radius must be between 0.2 m and 0.7 m",
        )?;
        check_range(
            "flange split angle",
            self.flange_split_angle,
            0.05,
            1.0,
            "the flange split angle must be between 0.05 and 1 rad",
        )?;
        check_range(
            "spacing",
            self.spacing,
            1e-6,
            1e-4,
            "the resampling spacing must be between 0.001 mm and 0.1 mm",
        )?;
        self.elastic.validate()
    }
}

/// Tread or flange.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slot {
    /// On the tread (outward of the split point).
    Tread,
    /// On the flange or flange root.
    Flange,
}

impl Slot {
    /// "tread" or "flange".
    pub fn name(self) -> &'static str {
        match self {
            Slot::Tread => "tread",
            Slot::Flange => "flange",
        }
    }
}

/// One contact candidate of a wheel on its rail (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactCandidate {
    /// Tread or flange.
    pub slot: Slot,
    /// Vertical gap between the profiles at nominal height, m (negative: overlap).
    pub gap: f64,
    /// Lateral position on the wheel profile (η_w, wheel frame), m.
    pub wheel_lateral: f64,
    /// Lateral position on the inclined rail profile, relative to the rail reference point, m.
    pub rail_lateral: f64,
    /// Rolling radius `r0 + z_w`, m.
    pub rolling_radius: f64,
    /// Contact angle γ, rad (positive: the normal leans toward the track centre).
    pub contact_angle: f64,
    /// Lateral curvature of the rail at the point, 1/m (convex positive).
    pub rail_curvature: f64,
    /// Lateral curvature of the wheel at the point, 1/m (convex positive).
    pub wheel_curvature: f64,
    /// Relative curvature in the rolling direction, A = cos γ/(2r), 1/m.
    pub curvature_a: f64,
    /// Lateral relative curvature, B = (κ_rail + κ_wheel)/2, 1/m.
    pub curvature_b: f64,
    /// Hertz constant C_H for (A, B), N/m^1.5.
    pub c_h: f64,
    /// Semi-axis a (rolling direction) per √δ, m^0.5.
    pub a_per_sqrt_approach: f64,
    /// Semi-axis b (lateral) per √δ, m^0.5.
    pub b_per_sqrt_approach: f64,
    /// Whether B was raised for Hertz (a nearly conformal, flat or concave
    /// contact; see [`HertzShape::new_clamped`]).
    pub hertz_clamped: bool,
}

impl ContactCandidate {
    /// Normal approach δ (m) when the wheel reference point is `vertical`
    /// (m, z down) below its nominal height relative to the rail reference
    /// point: `(vertical − gap) cos γ`, or 0 when not in contact.
    #[inline]
    pub fn approach(&self, vertical: f64) -> f64 {
        ((vertical - self.gap) * self.contact_angle.cos()).max(0.0)
    }

    /// Hertz normal force `C_H δ^1.5` (N) at that vertical position.
    #[inline]
    pub fn normal_force(&self, vertical: f64) -> f64 {
        let d = self.approach(vertical);
        self.c_h * d * d.sqrt()
    }

    /// The Hertz semi-axes (a, b), m, at normal approach δ.
    #[inline]
    pub fn semi_axes(&self, approach: f64) -> (f64, f64) {
        let s = approach.max(0.0).sqrt();
        (self.a_per_sqrt_approach * s, self.b_per_sqrt_approach * s)
    }
}

/// The (up to two) contact candidates of a wheel on its rail.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairContacts {
    /// The tread candidate.
    pub tread: Option<ContactCandidate>,
    /// The flange candidate.
    pub flange: Option<ContactCandidate>,
}

impl PairContacts {
    /// The candidates present, tread first.
    pub fn iter(&self) -> impl Iterator<Item = &ContactCandidate> {
        self.tread.iter().chain(self.flange.iter())
    }

    /// The candidate with the smallest gap (the one a rigid wheel rests on).
    pub fn closest(&self) -> Option<&ContactCandidate> {
        self.iter().min_by(|a, b| a.gap.total_cmp(&b.gap))
    }

    /// The other candidate (the second contact), if any.
    pub fn second(&self) -> Option<&ContactCandidate> {
        let c = self.closest()?;
        self.iter().find(|o| o.slot != c.slot)
    }
}

/// One wheel on its rail: profiles resampled, nominal placement, the search.
#[derive(Clone, Debug)]
pub struct PairGeometry {
    wheel: ProfileCurve,
    rail: ProfileCurve,
    wheel_name: String,
    rail_name: String,
    config: GeometryConfig,
    /// η of the wheel reference point over the rail reference point, nominal, m.
    nominal_lateral: f64,
    /// z of the wheel reference point at nominal height, m.
    nominal_vertical: f64,
    /// Wheel η below which a contact is a flange contact, m.
    split: f64,
    /// η of the gauge point relative to the rail reference point, m.
    gauge_point: f64,
    /// Search stride in wheel nodes.
    stride: usize,
}

impl PairGeometry {
    /// Sets up `wheel` on `rail` (both in the pair frame; the rail upright,
    /// it is inclined here by `config.track.inclination`).
    pub fn new(
        wheel: &Profile,
        rail: &Profile,
        config: &GeometryConfig,
    ) -> Result<PairGeometry, ContactError> {
        config.validate()?;
        if wheel.kind != ProfileKind::Wheel || rail.kind != ProfileKind::Rail {
            return Err(ContactError::NoContact {
                wheel: wheel.name.clone(),
                rail: rail.name.clone(),
                why: "the first profile must be a wheel and the second a rail".to_string(),
            });
        }
        let wheel_curve = ProfileCurve::new(wheel, config.spacing)?;
        let rail_curve =
            ProfileCurve::new(&rail.rotated(-config.track.inclination), config.spacing)?;
        let gauge_point = gauge_point(&rail_curve, config.track.gauge_depth).ok_or_else(|| ContactError::NoContact {
            wheel: wheel.name.clone(),
            rail: rail.name.clone(),
            why: format!(
                "the rail profile does not reach {} mm below its top on the gauge side, so it cannot be placed at the gauge",
                config.track.gauge_depth * 1e3
            ),
        })?;
        let rail_reference = 0.5 * config.track.gauge - gauge_point;
        let nominal_lateral = config.wheelset.taping_half_spacing() - rail_reference;
        let split = flange_split(&wheel_curve, config.flange_split_angle);
        let stride = ((1e-4 / config.spacing).round() as usize).max(1);
        let mut pair = PairGeometry {
            wheel: wheel_curve,
            rail: rail_curve,
            wheel_name: wheel.name.clone(),
            rail_name: rail.name.clone(),
            config: *config,
            nominal_lateral,
            nominal_vertical: 0.0,
            split,
            gauge_point,
            stride,
        };
        let at_zero = pair.contacts(0.0, 0.0);
        let g0 = at_zero.closest().map(|c| c.gap).ok_or_else(|| ContactError::NoContact {
            wheel: wheel.name.clone(),
            rail: rail.name.clone(),
            why: "the centred wheel does not stand over the rail head (check gauge, back-to-back and the profiles' lateral origins)".to_string(),
        })?;
        pair.nominal_vertical = g0;
        Ok(pair)
    }

    /// The configuration.
    pub fn config(&self) -> &GeometryConfig {
        &self.config
    }

    /// The wheel and rail profile names.
    pub fn names(&self) -> (&str, &str) {
        (&self.wheel_name, &self.rail_name)
    }

    /// The nominal lateral position of the wheel reference point over the
    /// rail reference point (pair frame), m.
    pub fn nominal_lateral(&self) -> f64 {
        self.nominal_lateral
    }

    /// The lateral distance of the rail reference point from the track centre, m.
    pub fn rail_reference_offset(&self) -> f64 {
        0.5 * self.config.track.gauge - self.gauge_point
    }

    /// The wheel lateral coordinate that separates tread from flange, m.
    pub fn flange_split(&self) -> f64 {
        self.split
    }

    /// The inclined rail's curve (pair frame, origin at the rail reference point).
    pub fn rail_curve(&self) -> &ProfileCurve {
        &self.rail
    }

    /// The wheel's curve (wheel frame).
    pub fn wheel_curve(&self) -> &ProfileCurve {
        &self.wheel
    }

    /// The contact candidates at relative lateral position `lateral` (Δη, m)
    /// and relative roll `roll` (θ, rad), by direct search (tens of µs; the
    /// time-step loop uses a [`PairTable`]).
    pub fn contacts(&self, lateral: f64, roll: f64) -> PairContacts {
        let (s, c) = roll.sin_cos();
        let ref_e = self.nominal_lateral + lateral;
        let ref_z = self.nominal_vertical;
        let w = &self.wheel;
        let r = &self.rail;
        let gap_at = |k: usize| -> f64 {
            let zw = w.node_z(k);
            if zw.is_nan() {
                return f64::INFINITY;
            }
            let ew = w.node_lateral(k);
            let e = ref_e + ew * c - zw * s;
            let zr = r.z_at(e);
            if zr.is_nan() {
                return f64::INFINITY;
            }
            zr - (ref_z + ew * s + zw * c)
        };
        let n = w.len();
        let st = self.stride;
        let ks: Vec<usize> = (0..n).step_by(st).collect();
        let d: Vec<f64> = ks.iter().map(|&k| gap_at(k)).collect();
        let mut best: [Option<(usize, f64)>; 2] = [None, None];
        for i in 0..d.len() {
            let di = d[i];
            if !di.is_finite() {
                continue;
            }
            let left = if i > 0 { d[i - 1] } else { f64::INFINITY };
            let right = if i + 1 < d.len() {
                d[i + 1]
            } else {
                f64::INFINITY
            };
            if di <= left && di < right {
                let slot = if w.node_lateral(ks[i]) < self.split {
                    1
                } else {
                    0
                };
                if best[slot].is_none_or(|(_, g)| di < g) {
                    best[slot] = Some((i, di));
                }
            }
        }
        let mut out = PairContacts::default();
        for (slot_idx, b) in best.iter().enumerate() {
            let Some((i, _)) = *b else { continue };
            let lo = ks[i.saturating_sub(1)];
            let hi = ks[(i + 1).min(ks.len() - 1)];
            let slot = if slot_idx == 0 {
                Slot::Tread
            } else {
                Slot::Flange
            };
            if let Some(cand) = self.refine(ks[i], lo, hi, ref_e, ref_z, s, c, slot) {
                match slot {
                    Slot::Tread => out.tread = Some(cand),
                    Slot::Flange => out.flange = Some(cand),
                }
            }
        }
        out
    }

    /// Gap and its first two derivatives with respect to the wheel lateral
    /// coordinate u, plus the local geometry.
    #[allow(clippy::too_many_arguments)]
    fn gap_derivatives(
        &self,
        u: f64,
        ref_e: f64,
        ref_z: f64,
        s: f64,
        c: f64,
    ) -> Option<(f64, f64, f64, CurvePoint, CurvePoint, f64)> {
        let wp = self.wheel.at(u)?;
        let e = ref_e + u * c - wp.z * s;
        let rp = self.rail.at(e)?;
        let zw2 = wp.curvature * (1.0 + wp.slope * wp.slope).powf(1.5);
        let zr2 = rp.curvature * (1.0 + rp.slope * rp.slope).powf(1.5);
        let de = c - wp.slope * s;
        let dzt = s + wp.slope * c;
        let f = rp.z - (ref_z + u * s + wp.z * c);
        let f1 = rp.slope * de - dzt;
        let f2 = zr2 * de * de + rp.slope * (-zw2 * s) - zw2 * c;
        Some((f, f1, f2, wp, rp, e))
    }

    #[allow(clippy::too_many_arguments)]
    fn refine(
        &self,
        k: usize,
        lo: usize,
        hi: usize,
        ref_e: f64,
        ref_z: f64,
        s: f64,
        c: f64,
        slot: Slot,
    ) -> Option<ContactCandidate> {
        let mut a = self.wheel.node_lateral(lo);
        let mut b = self.wheel.node_lateral(hi);
        let mut u = self.wheel.node_lateral(k);
        // Safeguarded Newton on f'(u) = 0 inside [a, b].
        for _ in 0..40 {
            let (_, f1, f2, ..) = self.gap_derivatives(u, ref_e, ref_z, s, c)?;
            if f1 > 0.0 {
                b = u;
            } else {
                a = u;
            }
            let mut next = if f2 > 0.0 { u - f1 / f2 } else { f64::NAN };
            if !(next > a && next < b) {
                next = 0.5 * (a + b);
            }
            let step = (next - u).abs();
            u = next;
            if step < 1e-11 || (b - a) < 1e-11 {
                break;
            }
        }
        let (f, _, _, wp, rp, e) = self.gap_derivatives(u, ref_e, ref_z, s, c)?;
        let radius = self.config.wheelset.nominal_radius + wp.z;
        let gamma = -rp.slope.atan();
        let kappa_rail = rp.curvature;
        let kappa_wheel = -wp.curvature;
        let curv_a = gamma.cos() / (2.0 * radius);
        let curv_b = 0.5 * (kappa_rail + kappa_wheel);
        let (shape, clamped) = HertzShape::new_clamped(curv_a, curv_b, &self.config.elastic)?;
        Some(ContactCandidate {
            slot,
            gap: f,
            wheel_lateral: u,
            rail_lateral: e,
            rolling_radius: radius,
            contact_angle: gamma,
            rail_curvature: kappa_rail,
            wheel_curvature: kappa_wheel,
            curvature_a: curv_a,
            curvature_b: curv_b,
            c_h: shape.c_h,
            a_per_sqrt_approach: shape.a_per_sqrt_approach,
            b_per_sqrt_approach: shape.b_per_sqrt_approach,
            hertz_clamped: clamped,
        })
    }

    /// The semi-Hertzian (Kik–Piotrowski) patch of candidate `slot` at pair
    /// state (`lateral`, `roll`) for normal approach `approach` (m), with
    /// `strips` strips across it (see [`super::semi_hertz`]). The normal
    /// separation is the vertical gap between the profiles relative to the
    /// candidate's, times cos γ; the contact-plane coordinate is the rail
    /// lateral offset divided by cos γ; the radius along x is the wheel's
    /// normal-section radius r / cos γ (as in A = cos γ / (2r)).
    pub fn semi_hertz(
        &self,
        lateral: f64,
        roll: f64,
        slot: Slot,
        approach: f64,
        strips: usize,
    ) -> Result<super::semi_hertz::SemiHertzPatch, ContactError> {
        let contacts = self.contacts(lateral, roll);
        let cand = match slot {
            Slot::Tread => contacts.tread,
            Slot::Flange => contacts.flange,
        }
        .ok_or_else(|| ContactError::NoContact {
            wheel: self.wheel_name.clone(),
            rail: self.rail_name.clone(),
            why: format!("no {} contact candidate at this position", slot.name()),
        })?;
        let (s, c) = roll.sin_cos();
        let ref_e = self.nominal_lateral + lateral;
        let ref_z = self.nominal_vertical;
        let cg = cand.contact_angle.cos();
        let geometry = |y: f64| -> Option<(f64, f64)> {
            let target = cand.rail_lateral + y * cg;
            let mut u = cand.wheel_lateral + y * cg;
            for _ in 0..30 {
                let wp = self.wheel.at(u)?;
                let e = ref_e + u * c - wp.z * s;
                let du = (target - e) / (c - wp.slope * s);
                u += du;
                if du.abs() < 1e-13 {
                    break;
                }
            }
            let (f, _, _, wp, _, _) = self.gap_derivatives(u, ref_e, ref_z, s, c)?;
            // The wheel's normal section along x has radius r / cos γ (Meusnier).
            Some((
                (f - cand.gap) * cg,
                (self.config.wheelset.nominal_radius + wp.z) / cg,
            ))
        };
        super::semi_hertz::kik_piotrowski(
            geometry,
            approach,
            0.025,
            strips,
            &self.config.elastic,
            super::semi_hertz::VIRTUAL_PENETRATION_RATIO,
        )
    }

    /// Precomputes the candidates over `options`' grid.
    pub fn table(&self, options: &TableOptions) -> Result<PairTable, ContactError> {
        options.validate()?;
        let nlat = ((options.lateral_max - options.lateral_min) / options.lateral_step).round()
            as usize
            + 1;
        let nroll = options.roll_nodes;
        let droll = if nroll > 1 {
            2.0 * options.roll_max / (nroll - 1) as f64
        } else {
            0.0
        };
        let roll0 = if nroll > 1 { -options.roll_max } else { 0.0 };
        let mut data = vec![0.0f64; nlat * nroll * 2 * STRIDE];
        for j in 0..nroll {
            let roll = roll0 + j as f64 * droll;
            for i in 0..nlat {
                let lat = options.lateral_min + i as f64 * options.lateral_step;
                let cs = self.contacts(lat, roll);
                for (slot, cand) in [(0usize, cs.tread), (1usize, cs.flange)] {
                    let base = ((j * nlat + i) * 2 + slot) * STRIDE;
                    if let Some(c) = cand {
                        data[base..base + STRIDE].copy_from_slice(&pack(&c));
                    }
                }
            }
        }
        Ok(PairTable {
            lat0: options.lateral_min,
            dlat: options.lateral_step,
            nlat,
            roll0,
            droll,
            nroll,
            data,
        })
    }
}

/// The gauge point: the innermost point of the rail `depth` below its top.
fn gauge_point(rail: &ProfileCurve, depth: f64) -> Option<f64> {
    let top = (0..rail.len())
        .map(|k| rail.node_z(k))
        .filter(|z| !z.is_nan())
        .fold(f64::INFINITY, f64::min);
    let target = top + depth;
    let mut prev: Option<(f64, f64)> = None;
    for k in 0..rail.len() {
        let z = rail.node_z(k);
        if z.is_nan() {
            prev = None;
            continue;
        }
        let e = rail.node_lateral(k);
        if z <= target {
            let (pe, pz) = prev?;
            return Some(pe + (e - pe) * (pz - target) / (pz - z));
        }
        prev = Some((e, z));
    }
    None
}

/// The wheel lateral coordinate inward of which contacts count as flange
/// contacts: the first point from the taping line toward the flange where
/// the wheel's own slope angle exceeds `angle`.
fn flange_split(wheel: &ProfileCurve, angle: f64) -> f64 {
    let (lo, _) = wheel.lateral_range();
    let mut k = ((0.0 - lo) / wheel.spacing()).round() as usize;
    loop {
        if let Some(p) = wheel.node(k) {
            if -p.slope.atan() > angle {
                return wheel.node_lateral(k);
            }
        }
        if k == 0 {
            return lo;
        }
        k -= 1;
    }
}

/// Numbers per candidate in a table node: present flag + the fields of [`pack`].
const STRIDE: usize = 14;

fn pack(c: &ContactCandidate) -> [f64; STRIDE] {
    [
        1.0,
        c.gap,
        c.wheel_lateral,
        c.rail_lateral,
        c.rolling_radius,
        c.contact_angle,
        c.rail_curvature,
        c.wheel_curvature,
        c.curvature_a,
        c.curvature_b,
        c.c_h,
        c.a_per_sqrt_approach,
        c.b_per_sqrt_approach,
        if c.hertz_clamped { 1.0 } else { 0.0 },
    ]
}

fn unpack(v: &[f64; STRIDE], slot: Slot) -> ContactCandidate {
    ContactCandidate {
        slot,
        gap: v[1],
        wheel_lateral: v[2],
        rail_lateral: v[3],
        rolling_radius: v[4],
        contact_angle: v[5],
        rail_curvature: v[6],
        wheel_curvature: v[7],
        curvature_a: v[8],
        curvature_b: v[9],
        c_h: v[10],
        a_per_sqrt_approach: v[11],
        b_per_sqrt_approach: v[12],
        hertz_clamped: v[13] >= 0.5,
    }
}

/// The grid of a [`PairTable`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TableOptions {
    /// Lowest relative lateral position Δη, m; allowed −50 mm to 0.
    pub lateral_min: f64,
    /// Highest relative lateral position Δη, m; allowed 0 to 50 mm.
    pub lateral_max: f64,
    /// Lateral step, m; allowed 0.01 mm to 1 mm.
    pub lateral_step: f64,
    /// Largest relative roll |θ|, rad; allowed 0 to 0.1.
    pub roll_max: f64,
    /// Number of roll nodes from −roll_max to +roll_max (1 = no roll); allowed 1 to 101.
    pub roll_nodes: usize,
}

impl Default for TableOptions {
    /// Δη from −20 mm to +20 mm every 0.1 mm; θ from −20 mrad to +20 mrad every 5 mrad.
    fn default() -> Self {
        TableOptions {
            lateral_min: -0.020,
            lateral_max: 0.020,
            lateral_step: 1e-4,
            roll_max: 0.020,
            roll_nodes: 9,
        }
    }
}

impl TableOptions {
    /// Checks every allowed range.
    pub fn validate(&self) -> Result<(), ContactError> {
        check_range(
            "lateral min",
            self.lateral_min,
            -0.05,
            0.0,
            "the table's lowest lateral position must be between −50 mm and 0",
        )?;
        check_range(
            "lateral max",
            self.lateral_max,
            0.0,
            0.05,
            "the table's highest lateral position must be between 0 and 50 mm",
        )?;
        check_range(
            "lateral step",
            self.lateral_step,
            1e-5,
            1e-3,
            "the table's lateral step must be between 0.01 mm and 1 mm",
        )?;
        check_range(
            "roll max",
            self.roll_max,
            0.0,
            0.1,
            "the table's roll range must be between 0 and 0.1 rad",
        )?;
        check_range(
            "roll nodes",
            self.roll_nodes as f64,
            1.0,
            101.0,
            "the number of roll nodes must be between 1 and 101",
        )?;
        if self.roll_nodes > 1 && self.roll_max <= 0.0 {
            return Err(ContactError::Parameter {
                name: "roll max",
                value: self.roll_max,
                allowed: "with more than one roll node the roll range must be > 0",
            });
        }
        Ok(())
    }
}

/// Precomputed contact candidates of one pair over Δη × θ (bilinear).
#[derive(Clone, Debug, PartialEq)]
pub struct PairTable {
    lat0: f64,
    dlat: f64,
    nlat: usize,
    roll0: f64,
    droll: f64,
    nroll: usize,
    /// [(roll j · nlat + lat i) · 2 + slot] · STRIDE.
    data: Vec<f64>,
}

impl PairTable {
    /// The lateral range (Δη min, max), m.
    pub fn lateral_range(&self) -> (f64, f64) {
        (self.lat0, self.lat0 + (self.nlat - 1) as f64 * self.dlat)
    }

    /// The roll range (θ min, max), rad.
    pub fn roll_range(&self) -> (f64, f64) {
        (
            self.roll0,
            self.roll0 + (self.nroll.max(1) - 1) as f64 * self.droll,
        )
    }

    /// The candidates at relative lateral position `lateral` (Δη, m) and
    /// relative roll `roll` (θ, rad), interpolated bilinearly.
    #[inline]
    pub fn query(&self, lateral: f64, roll: f64) -> Result<PairContacts, ContactError> {
        let x = (lateral - self.lat0) / self.dlat;
        let xmax = (self.nlat - 1) as f64;
        if !(x >= -1e-9 && x <= xmax + 1e-9) {
            let (min, max) = self.lateral_range();
            return Err(ContactError::OutOfTable {
                what: "relative lateral position",
                value: lateral,
                min,
                max,
            });
        }
        let x = x.clamp(0.0, xmax);
        let i = (x as usize).min(self.nlat.saturating_sub(2));
        let tx = x - i as f64;
        let (j, ty) = if self.nroll > 1 {
            let y = (roll - self.roll0) / self.droll;
            let ymax = (self.nroll - 1) as f64;
            if !(y >= -1e-9 && y <= ymax + 1e-9) {
                let (min, max) = self.roll_range();
                return Err(ContactError::OutOfTable {
                    what: "relative roll",
                    value: roll,
                    min,
                    max,
                });
            }
            let y = y.clamp(0.0, ymax);
            let j = (y as usize).min(self.nroll - 2);
            (j, y - j as f64)
        } else {
            (0, 0.0)
        };
        let (i1, j1) = ((i + 1).min(self.nlat - 1), (j + 1).min(self.nroll - 1));
        let corners = [
            (i, j, (1.0 - tx) * (1.0 - ty)),
            (i1, j, tx * (1.0 - ty)),
            (i, j1, (1.0 - tx) * ty),
            (i1, j1, tx * ty),
        ];
        let mut out = PairContacts::default();
        for slot in 0..2 {
            let mut acc = [0.0f64; STRIDE];
            let mut wsum = 0.0;
            for &(ci, cj, w) in &corners {
                if w == 0.0 {
                    continue;
                }
                let base = ((cj * self.nlat + ci) * 2 + slot) * STRIDE;
                let v = &self.data[base..base + STRIDE];
                if v[0] > 0.5 {
                    wsum += w;
                    for k in 1..STRIDE {
                        acc[k] += w * v[k];
                    }
                }
            }
            if wsum >= 0.5 {
                let inv = 1.0 / wsum;
                for a in acc.iter_mut().skip(1) {
                    *a *= inv;
                }
                let s = if slot == 0 { Slot::Tread } else { Slot::Flange };
                let cand = unpack(&acc, s);
                if slot == 0 {
                    out.tread = Some(cand);
                } else {
                    out.flange = Some(cand);
                }
            }
        }
        Ok(out)
    }
}

/// Displacement of a wheelset's axle centre from its nominal position, in
/// the track frame ([`crate::frame`]): lateral y (right +), vertical z (down
/// +), roll φ (right side down +). Small rotations.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelsetPose {
    /// Lateral displacement y, m.
    pub lateral: f64,
    /// Vertical displacement z, m.
    pub vertical: f64,
    /// Roll φ, rad.
    pub roll: f64,
}

/// Displacement of a rail's reference point (the top of its head on the
/// centre line) from nominal, in the track frame, and the rail's roll.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RailPose {
    /// Lateral displacement, m (right +).
    pub lateral: f64,
    /// Vertical displacement, m (down +).
    pub vertical: f64,
    /// Roll, rad (right side down +).
    pub roll: f64,
}

/// The pair state of one wheel on its rail (inputs to [`PairTable::query`]
/// and [`ContactCandidate::approach`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairState {
    /// Relative lateral position Δη, m (pair frame).
    pub lateral: f64,
    /// Relative roll θ, rad (pair frame).
    pub roll: f64,
    /// Vertical displacement v of the wheel reference point relative to the
    /// rail reference point, from nominal, m (down +).
    pub vertical: f64,
}

/// A rigid wheelset on rigid rails at one lateral shift.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelsetRow {
    /// Lateral shift y of the wheelset, m (track frame, right +).
    pub shift: f64,
    /// Roll φ of the wheelset, rad (track frame, right side down +).
    pub roll: f64,
    /// Vertical displacement of the axle centre, m (down +; negative = rises).
    pub vertical: f64,
    /// Left wheel's candidates at this position (gaps relative to the
    /// wheel's actual height: the closest is 0).
    pub left: PairContacts,
    /// Right wheel's candidates, likewise.
    pub right: PairContacts,
}

impl WheelsetRow {
    /// The candidates of `rail`'s wheel.
    pub fn side(&self, rail: Rail) -> &PairContacts {
        match rail {
            Rail::Left => &self.left,
            Rail::Right => &self.right,
        }
    }

    /// Rolling radius difference `r_right − r_left` of the contacts the
    /// wheels rest on, m.
    pub fn rolling_radius_difference(&self) -> Option<f64> {
        Some(self.right.closest()?.rolling_radius - self.left.closest()?.rolling_radius)
    }
}

/// A wheelset on a pair of rails: the two wheel–rail pairs.
#[derive(Clone, Debug)]
pub struct WheelsetGeometry {
    left: PairGeometry,
    right: PairGeometry,
}

impl WheelsetGeometry {
    /// A wheelset with `wheel` on both sides and `rail` (upright) for both
    /// rails: the two pairs are the same in their pair frames.
    pub fn symmetric(
        wheel: &Profile,
        rail: &Profile,
        config: &GeometryConfig,
    ) -> Result<WheelsetGeometry, ContactError> {
        let pair = PairGeometry::new(wheel, rail, config)?;
        Ok(WheelsetGeometry {
            left: pair.clone(),
            right: pair,
        })
    }

    /// A wheelset from two pairs (different profiles on the two sides).
    pub fn from_pairs(left: PairGeometry, right: PairGeometry) -> WheelsetGeometry {
        WheelsetGeometry { left, right }
    }

    /// The pair of `rail`.
    pub fn pair(&self, rail: Rail) -> &PairGeometry {
        match rail {
            Rail::Left => &self.left,
            Rail::Right => &self.right,
        }
    }

    /// The pair state of `rail`'s wheel for a wheelset pose and that rail's
    /// pose (track frame; small rotations; the wheel reference point moves
    /// with the axle: `Δy = y − r0 sin φ + side·L(cos φ − 1)`,
    /// `Δz = z + side·L sin φ + r0 (cos φ − 1)`).
    pub fn pair_state(
        &self,
        rail: Rail,
        wheelset: &WheelsetPose,
        rail_pose: &RailPose,
    ) -> PairState {
        let cfg = self.pair(rail).config();
        let side = rail.side();
        let l = cfg.wheelset.taping_half_spacing();
        let r0 = cfg.wheelset.nominal_radius;
        let (s, c) = wheelset.roll.sin_cos();
        let dy = wheelset.lateral - r0 * s + side * l * (c - 1.0);
        let dz = wheelset.vertical + side * l * s + r0 * (c - 1.0);
        PairState {
            lateral: side * (dy - rail_pose.lateral),
            roll: side * (wheelset.roll - rail_pose.roll),
            vertical: dz - rail_pose.vertical,
        }
    }

    /// The rigid wheelset on rigid rails at lateral shift `shift` (m): the
    /// roll and vertical displacement at which both wheels touch.
    pub fn rigid_row(&self, shift: f64) -> Result<WheelsetRow, ContactError> {
        let l = self.right.config().wheelset.taping_half_spacing();
        let r0 = self.right.config().wheelset.nominal_radius;
        let mut pose = WheelsetPose {
            lateral: shift,
            vertical: 0.0,
            roll: 0.0,
        };
        for _ in 0..200 {
            let mut gaps = [0.0; 2];
            for rail in Rail::BOTH {
                let st = self.pair_state(rail, &pose, &RailPose::default());
                let c = self.pair(rail).contacts(st.lateral, st.roll);
                gaps[rail.index()] =
                    c.closest()
                        .map(|k| k.gap)
                        .ok_or_else(|| ContactError::NoContact {
                            wheel: self.pair(rail).wheel_name.clone(),
                            rail: self.pair(rail).rail_name.clone(),
                            why: format!(
                                "no contact on the {rail} rail at a wheelset shift of {:.3} mm",
                                shift * 1e3
                            ),
                        })?;
            }
            let sin_roll = ((gaps[1] - gaps[0]) / (2.0 * l)).clamp(-0.5, 0.5);
            let roll = sin_roll.asin();
            let vertical = 0.5 * (gaps[0] + gaps[1]) - r0 * (roll.cos() - 1.0);
            let change = (roll - pose.roll).abs() * l + (vertical - pose.vertical).abs();
            // Relaxed update: the lateral coupling through r0·φ can be strong at the flange.
            pose.roll += 0.7 * (roll - pose.roll);
            pose.vertical += 0.7 * (vertical - pose.vertical);
            if change < 1e-12 {
                break;
            }
        }
        // Report the gaps relative to the wheels' final heights.
        let mut sides = [PairContacts::default(); 2];
        for rail in Rail::BOTH {
            let st = self.pair_state(rail, &pose, &RailPose::default());
            let mut c = self.pair(rail).contacts(st.lateral, st.roll);
            for k in [&mut c.tread, &mut c.flange].into_iter().flatten() {
                k.gap -= st.vertical;
            }
            sides[rail.index()] = c;
        }
        Ok(WheelsetRow {
            shift,
            roll: pose.roll,
            vertical: pose.vertical,
            left: sides[0],
            right: sides[1],
        })
    }

    /// Rigid rows at every shift from `from` to `to` (m) in steps of `step` (m).
    pub fn rigid_table(
        &self,
        from: f64,
        to: f64,
        step: f64,
    ) -> Result<Vec<WheelsetRow>, ContactError> {
        check_range(
            "shift step",
            step,
            1e-6,
            0.01,
            "the shift step must be between 0.001 mm and 10 mm",
        )?;
        check_range(
            "shift from",
            from,
            -0.05,
            0.05,
            "shifts must be between −50 mm and 50 mm",
        )?;
        check_range(
            "shift to",
            to,
            from,
            0.05,
            "the last shift must be at least the first and at most 50 mm",
        )?;
        let n = ((to - from) / step + 1e-9).floor() as usize + 1;
        (0..n)
            .map(|i| self.rigid_row(from + i as f64 * step))
            .collect()
    }
}

impl WheelsetGeometry {
    /// Both wheels' candidates for a wheelset pose and the two rails' poses,
    /// by direct search (see [`PairGeometry::contacts`]).
    pub fn contacts(&self, wheelset: &WheelsetPose, rails: &[RailPose; 2]) -> [PairContacts; 2] {
        Rail::BOTH.map(|rail| {
            let st = self.pair_state(rail, wheelset, &rails[rail.index()]);
            self.pair(rail).contacts(st.lateral, st.roll)
        })
    }

    /// The two pair tables (one is built and copied when both sides use the
    /// same profiles, as [`WheelsetGeometry::symmetric`] does).
    pub fn tables(&self, options: &TableOptions) -> Result<WheelsetTables, ContactError> {
        let right = self.right.table(options)?;
        let same = self.left.wheel == self.right.wheel
            && self.left.rail == self.right.rail
            && self.left.config == self.right.config;
        let left = if same {
            right.clone()
        } else {
            self.left.table(options)?
        };
        Ok(WheelsetTables {
            geometry: self.clone(),
            left,
            right,
        })
    }
}

/// A wheelset's two pair tables with the kinematics that feed them: what the
/// time-step loop holds per wheelset.
#[derive(Clone, Debug)]
pub struct WheelsetTables {
    geometry: WheelsetGeometry,
    left: PairTable,
    right: PairTable,
}

impl WheelsetTables {
    /// The table of `rail`.
    pub fn table(&self, rail: Rail) -> &PairTable {
        match rail {
            Rail::Left => &self.left,
            Rail::Right => &self.right,
        }
    }

    /// The pair state and candidates of `rail`'s wheel for a wheelset pose
    /// and that rail's pose (track frame).
    #[inline]
    pub fn query(
        &self,
        rail: Rail,
        wheelset: &WheelsetPose,
        rail_pose: &RailPose,
    ) -> Result<(PairState, PairContacts), ContactError> {
        let st = self.geometry.pair_state(rail, wheelset, rail_pose);
        Ok((st, self.table(rail).query(st.lateral, st.roll)?))
    }
}

/// Equivalent conicity at amplitude `amplitude` (m) from rigid rows sorted
/// by shift (harmonic linearisation of Δr, see the module docs).
pub fn equivalent_conicity(rows: &[WheelsetRow], amplitude: f64) -> Result<f64, ContactError> {
    check_range(
        "amplitude",
        amplitude,
        1e-5,
        0.05,
        "the conicity amplitude must be between 0.01 mm and 50 mm",
    )?;
    let pts: Vec<(f64, f64)> = rows
        .iter()
        .filter_map(|r| r.rolling_radius_difference().map(|d| (r.shift, d)))
        .collect();
    if pts.len() < 2 {
        return Err(ContactError::Parameter {
            name: "rows",
            value: pts.len() as f64,
            allowed: "at least two wheelset rows are needed",
        });
    }
    let (lo, hi) = (pts[0].0, pts[pts.len() - 1].0);
    if -amplitude < lo - 1e-12 || amplitude > hi + 1e-12 {
        return Err(ContactError::OutOfTable {
            what: "conicity amplitude",
            value: amplitude,
            min: lo.abs().min(hi),
            max: hi.min(lo.abs()),
        });
    }
    let dr = |y: f64| -> f64 {
        let k = pts.partition_point(|p| p.0 < y).clamp(1, pts.len() - 1);
        let (a, b) = (pts[k - 1], pts[k]);
        if b.0 > a.0 {
            a.1 + (b.1 - a.1) * (y - a.0) / (b.0 - a.0)
        } else {
            a.1
        }
    };
    let n = 2048;
    let mut sum = 0.0;
    for i in 0..n {
        let tau = 2.0 * std::f64::consts::PI * (i as f64 + 0.5) / n as f64;
        sum += dr(amplitude * tau.sin()) * tau.sin();
    }
    let integral = sum * 2.0 * std::f64::consts::PI / n as f64;
    Ok(integral / (2.0 * std::f64::consts::PI * amplitude))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::profile::ProfilePoint;
    use crate::contact::{rail60e1, s1002};

    /// A wheel profile z(η) from a function returning (z, slope, graph curvature), over −60…60 mm.
    fn wheel_from(f: impl Fn(f64) -> (f64, f64, f64)) -> Profile {
        let pts = (0..=12000)
            .map(|i| {
                let e = -0.060 + 1e-5 * i as f64;
                let (z, s, k) = f(e);
                ProfilePoint {
                    lateral: e,
                    vertical: z,
                    tangent_angle: s.atan(),
                    curvature: k,
                }
            })
            .collect();
        Profile::from_oriented("test wheel", ProfileKind::Wheel, pts)
    }

    fn upright() -> GeometryConfig {
        GeometryConfig {
            track: TrackLayout {
                inclination: 0.0,
                ..TrackLayout::default()
            },
            ..GeometryConfig::default()
        }
    }

    /// A concave circular wheel (radius Rw) on the 60E1 crown (R = 300 mm):
    /// the closed form of two internally tangent circles gives the contact
    /// angle, both contact points, the gap and the curvatures, with roll.
    #[test]
    fn circle_in_circle_closed_form() {
        let rw = 0.5;
        let r = rail60e1::CROWN_RADIUS;
        let wheel = wheel_from(|e| {
            let root = (rw * rw - e * e).sqrt();
            (rw - root, e / root, 1.0 / rw)
        });
        let cfg = upright();
        let pair = PairGeometry::new(&wheel, &rail60e1::profile(), &cfg).unwrap();
        let e0 = pair.nominal_lateral();
        let r0 = cfg.wheelset.nominal_radius;
        let z_nominal = r - rw + ((rw - r).powi(2) - e0 * e0).sqrt();
        let mut checked = 0;
        for &lat in &[-0.002, 0.0, 0.002, 0.004, 0.006, 0.008] {
            for &roll in &[-0.004, 0.0, 0.003] {
                let delta: f64 = e0 + lat - rw * f64::sin(roll);
                if delta.abs() > 0.0065 {
                    continue;
                }
                let h = ((rw - r).powi(2) - delta * delta).sqrt();
                let c = pair.contacts(lat, roll);
                let t = c.tread.expect("one tread contact");
                assert!(c.flange.is_none());
                let gamma = (delta / (rw - r)).asin();
                let eta_w = rw * (-delta * roll.cos() - h * roll.sin()) / (rw - r);
                let gap = r - rw * roll.cos() + h - z_nominal;
                let radius = r0 + rw - (rw * rw - eta_w * eta_w).sqrt();
                assert!(
                    (t.contact_angle - gamma).abs() < 1e-6,
                    "γ {} vs {gamma}",
                    t.contact_angle
                );
                assert!(
                    (t.rail_lateral + r * delta / (rw - r)).abs() < 2e-6,
                    "rail point"
                );
                assert!(
                    (t.wheel_lateral - eta_w).abs() < 2e-6,
                    "wheel point {} vs {eta_w}",
                    t.wheel_lateral
                );
                assert!((t.gap - gap).abs() < 1e-8, "gap {} vs {gap}", t.gap);
                assert!((t.rolling_radius - radius).abs() < 1e-8);
                assert!(
                    (t.rail_curvature - 1.0 / r).abs() < 1e-3
                        && (t.wheel_curvature + 1.0 / rw).abs() < 1e-3
                );
                assert!((t.curvature_a - gamma.cos() / (2.0 * radius)).abs() < 1e-6);
                assert!((t.curvature_b - 0.5 * (1.0 / r - 1.0 / rw)).abs() < 1e-3);
                checked += 1;
            }
        }
        assert!(checked >= 10);
    }

    /// A conical wheelset (conicity λ) on upright 60E1 rails: the contact
    /// lies on the crown (radius R) where its slope matches the wheel's. To
    /// first order in the shift y the wheelset rolls by
    /// `φ = −λ y / (L − λ r0 + u0)` and
    /// `Δr = 2 λ y (1 + λ (r0 + R + z0) / (L − λ r0 + u0))`: the roll moves
    /// the wheels' reference points sideways by −r0 φ and the contact points
    /// along the crowns by R φ (u0, z0: the contact point on the wheel at
    /// nominal). The equivalent conicity likewise.
    #[test]
    fn cone_wheelset_conicity() {
        let lambda = 0.02;
        let wheel = wheel_from(|e| (-lambda * e, -lambda, 0.0));
        let cfg = upright();
        let ws = WheelsetGeometry::symmetric(&wheel, &rail60e1::profile(), &cfg).unwrap();
        let pair = ws.pair(Rail::Right);
        let rail_point = -rail60e1::CROWN_RADIUS * lambda / (1.0 + lambda * lambda).sqrt();
        let c0 = pair.contacts(0.0, 0.0).tread.unwrap();
        assert!((c0.rail_lateral - rail_point).abs() < 1e-6);
        let u0 = c0.wheel_lateral;
        let z0 = -lambda * u0;
        let l = cfg.wheelset.taping_half_spacing();
        let r0 = cfg.wheelset.nominal_radius;
        let big_r = rail60e1::CROWN_RADIUS;
        let expected = lambda * (1.0 + lambda * (r0 + big_r + z0) / (l - lambda * r0 + u0));
        let row = ws.rigid_row(1e-4).unwrap();
        let phi = -lambda * 1e-4 / (l - lambda * r0 + u0);
        assert!(
            (row.roll - phi).abs() < 1e-4 * phi.abs(),
            "φ {} vs {phi}",
            row.roll
        );
        let dr = row.rolling_radius_difference().unwrap();
        assert!(
            (dr / 2e-4 - expected).abs() < 1e-4 * expected,
            "Δr/2y {} vs {expected}",
            dr / 2e-4
        );
        let rows = ws.rigid_table(-0.003, 0.003, 1e-4).unwrap();
        let lam = equivalent_conicity(&rows, 0.002).unwrap();
        assert!(
            (lam - expected).abs() < 2e-3 * expected,
            "λ {lam} vs {expected}"
        );
        // Both wheels touch, nothing else does.
        for r in &rows {
            for side in [&r.left, &r.right] {
                assert!(side.closest().unwrap().gap.abs() < 1e-9);
            }
        }
    }

    /// S1002 on 60E1: the rigid wheelset is mirror-symmetric (Δr and roll
    /// odd in the shift, the vertical even), and flange contact starts near
    /// the nominal flangeway clearance (G − B − 2·32.5 mm)/2 = 5 mm.
    #[test]
    fn s1002_wheelset_symmetry_and_flange_contact() {
        let ws = WheelsetGeometry::symmetric(
            &s1002::profile(),
            &rail60e1::profile(),
            &GeometryConfig::default(),
        )
        .unwrap();
        for y in [0.0013, 0.0037, 0.0062, 0.0091] {
            let p = ws.rigid_row(y).unwrap();
            let m = ws.rigid_row(-y).unwrap();
            let (dp, dm) = (
                p.rolling_radius_difference().unwrap(),
                m.rolling_radius_difference().unwrap(),
            );
            assert!((dp + dm).abs() < 1e-9, "Δr {dp} {dm}");
            assert!((p.roll + m.roll).abs() < 1e-9 && (p.vertical - m.vertical).abs() < 1e-9);
            assert!(dp > 0.0 && p.roll < 0.0);
        }
        let rows = ws.rigid_table(0.0, 0.008, 1e-4).unwrap();
        let onset = rows
            .iter()
            .find(|r| r.right.closest().unwrap().slot == Slot::Flange)
            .map(|r| r.shift)
            .unwrap();
        assert!(
            (onset - 0.005).abs() < 0.5e-3,
            "flange contact from {} mm",
            onset * 1e3
        );
    }

    /// The table reproduces the direct search at its nodes and interpolates
    /// between them; out-of-range queries are errors.
    #[test]
    fn table_matches_direct_search() {
        let pair = PairGeometry::new(
            &s1002::profile(),
            &rail60e1::profile(),
            &GeometryConfig::default(),
        )
        .unwrap();
        let opts = TableOptions {
            lateral_min: -0.004,
            lateral_max: 0.012,
            lateral_step: 2e-4,
            roll_max: 0.01,
            roll_nodes: 5,
        };
        let table = pair.table(&opts).unwrap();
        for (i, j) in [(20, 2), (30, 3), (73, 0), (0, 4)] {
            let (lat, roll) = (-0.004 + 2e-4 * i as f64, -0.01 + 0.005 * j as f64);
            let t = table.query(lat, roll).unwrap();
            let d = pair.contacts(lat, roll);
            for (a, b) in [(t.tread, d.tread), (t.flange, d.flange)] {
                assert_eq!(a.is_some(), b.is_some(), "at node ({lat}, {roll})");
                if let (Some(a), Some(b)) = (a, b) {
                    let (pa, pb) = (pack(&a), pack(&b));
                    for k in 0..STRIDE {
                        assert!(
                            (pa[k] - pb[k]).abs() <= 1e-9 * pb[k].abs().max(1e-3),
                            "field {k} at node ({lat}, {roll})"
                        );
                    }
                }
            }
        }
        // Between nodes, in the flange-contact range where the gap is smooth.
        for &(lat, roll) in &[(0.0091, 0.0013), (0.0103, -0.0061), (0.0117, 0.0049)] {
            let t = table.query(lat, roll).unwrap().flange.unwrap();
            let d = pair.contacts(lat, roll).flange.unwrap();
            assert!((t.gap - d.gap).abs() < 2e-6, "gap {} vs {}", t.gap, d.gap);
            assert!((t.contact_angle - d.contact_angle).abs() < 5e-3);
            assert!((t.rolling_radius - d.rolling_radius).abs() < 5e-5);
        }
        assert!(table.query(0.013, 0.0).is_err());
        assert!(table.query(0.0, 0.02).is_err());
    }

    /// The wheelset tables give each wheel its own pair's candidates, and the
    /// rigid rows' gaps close: at the rigid row's pose both wheels touch.
    #[test]
    fn wheelset_tables_query() {
        let ws = WheelsetGeometry::symmetric(
            &s1002::profile(),
            &rail60e1::profile(),
            &GeometryConfig::default(),
        )
        .unwrap();
        let tables = ws.tables(&TableOptions::default()).unwrap();
        let row = ws.rigid_row(0.0032).unwrap();
        let pose = WheelsetPose {
            lateral: row.shift,
            vertical: row.vertical,
            roll: row.roll,
        };
        for rail in Rail::BOTH {
            let (st, c) = tables.query(rail, &pose, &RailPose::default()).unwrap();
            let closest = c.closest().unwrap();
            // Touching to within the table's interpolation error.
            assert!(
                (closest.gap - st.vertical).abs() < 2e-6,
                "{rail}: gap {} vs v {}",
                closest.gap,
                st.vertical
            );
            let direct = ws.contacts(&pose, &[RailPose::default(); 2])[rail.index()]
                .closest()
                .unwrap()
                .gap;
            assert!((direct - st.vertical).abs() < 1e-9);
        }
    }

    /// The pair state of each wheel follows the axle's motion with the
    /// mirrored pair frame.
    #[test]
    fn pair_state_kinematics() {
        let ws = WheelsetGeometry::symmetric(
            &s1002::profile(),
            &rail60e1::profile(),
            &GeometryConfig::default(),
        )
        .unwrap();
        let l = 0.75;
        let r0 = 0.46;
        let pose = WheelsetPose {
            lateral: 0.003,
            vertical: 0.001,
            roll: 0.0,
        };
        let rr = ws.pair_state(Rail::Right, &pose, &RailPose::default());
        let ll = ws.pair_state(Rail::Left, &pose, &RailPose::default());
        assert!((rr.lateral - 0.003).abs() < 1e-15 && (ll.lateral + 0.003).abs() < 1e-15);
        assert!((rr.vertical - 0.001).abs() < 1e-15 && (ll.vertical - 0.001).abs() < 1e-15);
        // Gauge widening: the right rail moving right by 2 mm is the right wheel moving 2 mm inward.
        let wide = ws.pair_state(
            Rail::Right,
            &WheelsetPose::default(),
            &RailPose {
                lateral: 0.002,
                ..RailPose::default()
            },
        );
        assert!((wide.lateral + 0.002).abs() < 1e-15);
        let phi = 0.004;
        let roll = WheelsetPose {
            roll: phi,
            ..WheelsetPose::default()
        };
        let rr = ws.pair_state(Rail::Right, &roll, &RailPose::default());
        let ll = ws.pair_state(Rail::Left, &roll, &RailPose::default());
        assert!((rr.roll - phi).abs() < 1e-15 && (ll.roll + phi).abs() < 1e-15);
        assert!((rr.vertical - (l * phi.sin() + r0 * (phi.cos() - 1.0))).abs() < 1e-15);
        assert!((ll.vertical - (-l * phi.sin() + r0 * (phi.cos() - 1.0))).abs() < 1e-15);
        assert!((rr.lateral - (-r0 * phi.sin() + l * (phi.cos() - 1.0))).abs() < 1e-15);
        assert!((ll.lateral - (r0 * phi.sin() + l * (phi.cos() - 1.0))).abs() < 1e-15);
    }

    /// An independent brute-force search on the generated polylines (linear
    /// interpolation of the rail, every wheel point) gives the same smallest
    /// gap as the curve search with Newton refinement.
    #[test]
    fn brute_force_smallest_gap() {
        let cfg = GeometryConfig::default();
        let wheel = s1002::profile_sampled(0.002);
        let rail = rail60e1::profile_sampled(2e-6).rotated(-cfg.track.inclination);
        let pair = PairGeometry::new(&s1002::profile(), &rail60e1::profile(), &cfg).unwrap();
        let rail_pts = rail.xy();
        let rail_z = |e: f64| -> Option<f64> {
            let k = rail_pts.partition_point(|p| p[0] < e);
            if k == 0 || k >= rail_pts.len() {
                return None;
            }
            let (a, b) = (rail_pts[k - 1], rail_pts[k]);
            Some(a[1] + (b[1] - a[1]) * (e - a[0]) / (b[0] - a[0]))
        };
        for &(lat, roll) in &[
            (0.0, 0.0),
            (0.0035, 0.0),
            (0.0055, 0.004),
            (0.009, -0.006),
            (-0.006, 0.01),
        ] {
            let (s, c) = f64::sin_cos(roll);
            let ref_e = pair.nominal_lateral() + lat;
            let ref_z = pair.nominal_vertical;
            let brute = wheel
                .points
                .iter()
                .filter_map(|p| {
                    let e = ref_e + p.lateral * c - p.vertical * s;
                    let z = ref_z + p.lateral * s + p.vertical * c;
                    rail_z(e).map(|zr| zr - z)
                })
                .fold(f64::INFINITY, f64::min);
            let found = pair.contacts(lat, roll).closest().unwrap().gap;
            assert!(
                (found - brute).abs() < 3e-7,
                "({lat}, {roll}): {found} vs brute force {brute}"
            );
        }
    }
}
#[cfg(test)]
mod semi_hertz_tests {
    use super::*;
    use crate::contact::{rail60e1, s1002};

    /// Where the S1002 tread on 60E1 is convex enough for Hertz (Δη = 3 mm,
    /// B ≈ 3.2/m), the semi-Hertzian load at the same approach is within
    /// 10 % of Hertz's C_H δ^1.5 and the patch length within 12 %; the patch
    /// is wider than Hertz's (its curvature falls across the patch, and the
    /// Kik–Piotrowski ellipse has the axis ratio √(B/A)). Measured at
    /// δ = 0.1 mm: 86.8 vs 81.5 kN (tread, Δη 3 mm), 69.7 vs 71.4 kN
    /// (flange, Δη 9 mm); in the nearly conformal centred position (Δη 0,
    /// B ≈ 0.38/m) 155.8 vs 139.3 kN with a 25 mm wide patch.
    #[test]
    fn semi_hertz_agrees_with_hertz_on_a_convex_tread() {
        let pair = PairGeometry::new(
            &s1002::profile(),
            &rail60e1::profile(),
            &GeometryConfig::default(),
        )
        .unwrap();
        let cand = pair.contacts(0.003, 0.0).tread.unwrap();
        assert!(cand.curvature_b > 2.0 && !cand.hertz_clamped);
        let delta = 1e-4;
        let hertz = cand.c_h * delta * delta.sqrt();
        let p = pair
            .semi_hertz(0.003, 0.0, Slot::Tread, delta, 200)
            .unwrap();
        assert!(
            (p.normal_load - hertz).abs() < 0.10 * hertz,
            "semi-Hertz {} vs Hertz {hertz}",
            p.normal_load
        );
        let (a, b) = p.equivalent_ellipse();
        let (ha, hb) = cand.semi_axes(delta);
        assert!((a - ha).abs() < 0.12 * ha, "a {a} vs Hertz {ha}");
        assert!(b > hb, "b {b} vs Hertz {hb}");
        // The flange contact (Δη = 9 mm, γ ≈ 61°, a sharp corner on a
        // convex flank): Hertz holds and the loads agree within 10 %.
        let flange = pair.contacts(0.009, 0.0).flange.unwrap();
        let p = pair
            .semi_hertz(0.009, 0.0, Slot::Flange, delta, 200)
            .unwrap();
        let hertz = flange.c_h * delta * delta.sqrt();
        assert!(
            (p.normal_load - hertz).abs() < 0.10 * hertz,
            "flange: semi-Hertz {} vs Hertz {hertz}",
            p.normal_load
        );
    }
}
