//! Track data: the YAML track file and its validated form.
//!
//! The seed's Table 3 data live in `scenarios/tracks/ballasted-60e1.yaml`
//! (built-in name `ballasted-60e1`); this module reads such a file, checks
//! every value against its allowed range (errors name the YAML path) and
//! derives what the model needs (shear modulus, density, ballast damping for
//! any stiffness, the characteristic length of seed eq. (1)).

use crate::config::{Checker, ConfigError, parse_yaml};
use crate::ranges::Range;
use crate::units::{
    Area, Damping, Inclination, Length, Mass, MassPerLength, Pressure, Quantity, RotationalDamping,
    RotationalStiffness, SecondMoment, SectionModulus, Stiffness,
};
use serde::{Deserialize, Serialize};

/// The rail cross-section and material.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RailSection {
    /// Name of the section (e.g. 60E1), for reports.
    pub section: String,
    /// Young's modulus, > 0 Pa.
    pub young_modulus: Pressure,
    /// Poisson's ratio, in [0, 0.5).
    pub poisson: f64,
    /// Cross-section area, > 0 m².
    pub area: Area,
    /// Mass per metre, > 0 kg/m.
    pub mass_per_length: MassPerLength,
    /// Second moment of area for vertical bending (about the horizontal axis), > 0 m⁴.
    pub i_vertical_bending: SecondMoment,
    /// Second moment of area for lateral bending (about the vertical axis), > 0 m⁴.
    pub i_lateral_bending: SecondMoment,
    /// Saint-Venant torsion constant, > 0 m⁴.
    pub torsion_constant: SecondMoment,
    /// Timoshenko shear coefficient for vertical bending, in (0, 1].
    pub shear_coefficient_vertical: f64,
    /// Timoshenko shear coefficient for lateral bending, in (0, 1].
    pub shear_coefficient_lateral: f64,
    /// Section modulus at the rail foot for vertical bending, > 0 m³.
    pub foot_section_modulus: SectionModulus,
    /// Section modulus at the foot edge for lateral bending, > 0 m³.
    pub foot_edge_section_modulus: SectionModulus,
    /// Rail inclination (cant of the rail head towards the track centre), for contact.
    pub inclination: Inclination,
    /// Height of the top of the rail head above the neutral axis, > 0 m:
    /// the lever arm of lateral wheel forces about the rail's axis.
    pub head_height: Length,
}

impl RailSection {
    /// Shear modulus `G = E / (2 (1 + ν))`.
    pub fn shear_modulus(&self) -> f64 {
        self.young_modulus.si() / (2.0 * (1.0 + self.poisson))
    }
    /// Density `ρ = m / A`.
    pub fn density(&self) -> f64 {
        self.mass_per_length.si() / self.area.si()
    }
    /// Roll (torsional) mass moment of inertia per metre, `ρ (I_v + I_l)` (kg·m²/m).
    pub fn roll_inertia_per_length(&self) -> f64 {
        self.density() * (self.i_vertical_bending.si() + self.i_lateral_bending.si())
    }
}

/// A linear translational spring and damper.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SpringDamper {
    /// Stiffness, > 0 N/m.
    pub stiffness: Stiffness,
    /// Viscous damping, >= 0 N·s/m.
    pub damping: Damping,
}

/// A linear rotational spring and damper.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RotSpringDamper {
    /// Stiffness, >= 0 N·m/rad.
    pub stiffness: RotationalStiffness,
    /// Viscous damping, >= 0 N·m·s/rad.
    pub damping: RotationalDamping,
}

/// The rail pad and fastening at one rail seat (five spring-dampers between
/// the rail node and the sleeper's rail seat, seed section 3.1.3).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RailPad {
    /// Vertical.
    pub vertical: SpringDamper,
    /// Lateral.
    pub lateral: SpringDamper,
    /// Roll (rotation about the rail axis), relative to the sleeper's roll.
    pub roll: RotSpringDamper,
    /// Rotation of the rail in the vertical plane (bending slope dw/dx).
    pub rotation_vertical_plane: RotSpringDamper,
    /// Rotation of the rail in the horizontal plane (bending slope dv/dx).
    pub rotation_horizontal_plane: RotSpringDamper,
}

/// A sleeper: rigid body in vertical, lateral and roll (seed section 3.1.2).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SleeperData {
    /// Mass, > 0 kg.
    pub mass: Mass,
    /// Roll inertia about the track axis, > 0 kg·m².
    pub roll_inertia: crate::units::Inertia,
    /// Sleeper spacing, in [0.3, 1.5] m.
    pub spacing: Length,
    /// Lateral distance of each rail seat (and ballast element) from the track centre, in [0.5, 1.0] m.
    pub rail_seat_half_distance: Length,
}

/// One vertical ballast class of seed Table 3: stiffness and damping per sleeper end.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BallastClass {
    /// Stiffness per sleeper end, > 0 N/m.
    pub stiffness: Stiffness,
    /// Damping per sleeper end, > 0 N·s/m.
    pub damping: Damping,
}

/// Vertical ballast support.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct VerticalBallast {
    /// The stiffness classes with their damping (at least one).
    pub classes: Vec<BallastClass>,
    /// The stiffness used when none is asked for, > 0 N/m.
    pub default_stiffness: Stiffness,
    /// Damping ratio used for a stiffness that is not one of the classes, in (0, 2].
    pub damping_ratio: f64,
    /// Closure over which the damping of a voided end builds up once its gap
    /// has closed, in [1 µm, 1 mm] (see [`crate::track::model::GapElement`]).
    pub damping_onset: Length,
}

/// Lateral ballast support.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LateralBallast {
    /// Stiffness per sleeper end, > 0 N/m.
    pub stiffness: Stiffness,
    /// Damping per sleeper end, >= 0 N·s/m.
    pub damping: Damping,
    /// Fraction of the lateral stiffness and damping kept by a voided sleeper
    /// end (gap > 0), in [0, 1].
    pub voided_fraction: f64,
}

/// Ballast: two elements per sleeper, one under each rail seat (seed 3.1.4).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BallastData {
    /// Vertical elements.
    pub vertical: VerticalBallast,
    /// Lateral elements.
    pub lateral: LateralBallast,
}

/// Size of the flexible section.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FlexibleSection {
    /// Number of sleepers, in [3, 2000].
    pub sleepers: usize,
    /// Beam elements per sleeper bay, in [1, 32] (1: the seed's discrete option; 8-12: its FE option; finer for convergence studies).
    pub elements_per_bay: usize,
}

/// A track file.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TrackParams {
    /// Short name.
    pub name: String,
    /// One line for reports.
    #[serde(default)]
    pub description: String,
    /// Rail.
    pub rail: RailSection,
    /// Rail pad.
    pub pad: RailPad,
    /// Sleeper.
    pub sleeper: SleeperData,
    /// Ballast.
    pub ballast: BallastData,
    /// Flexible section defaults.
    pub flexible: FlexibleSection,
}

/// Limits on `elements_per_bay`: 1 is the seed's discrete-mass rail and
/// 8-12 its FE rail (seed section 3.1.1); finer meshes, up to 32, are
/// allowed for convergence studies.
pub const ELEMENTS_PER_BAY: (usize, usize) = (1, 32);
/// Limits on the number of sleepers of a flexible section.
pub const SLEEPERS: (usize, usize) = (3, 2000);

/// A numeric field of a track file: its path, range, value (SI) and unit.
type Field = (String, &'static Range, f64, &'static str);

impl TrackParams {
    /// Reads and validates a track file's text; `origin` names it in errors.
    pub fn from_yaml(text: &str, origin: &str) -> Result<TrackParams, ConfigError> {
        let p: TrackParams = parse_yaml(text, origin)?;
        p.validate(origin)?;
        Ok(p)
    }

    /// Checks every value against its documented range ([`crate::ranges::track`]).
    pub fn validate(&self, origin: &str) -> Result<(), ConfigError> {
        let mut c = Checker::new(origin);
        for (path, range, value, unit) in self.ranged_fields() {
            c.range(&path, range, value, &crate::ranges::shown(value, unit));
        }
        // Roll of the rail must be held by something: the pad roll spring.
        c.positive("pad.roll.stiffness", self.pad.roll.stiffness.si(), "Nm/rad");
        if self.ballast.vertical.classes.is_empty() {
            c.fail(
                "ballast.vertical.classes",
                "at least one stiffness class with its damping is needed",
            );
        }
        c.finish()
    }

    /// Every numeric field: its path, range, value (SI) and unit (the
    /// rail's and pad's here, the others from [`TrackParams::support_fields`]).
    fn ranged_fields(&self) -> Vec<Field> {
        use crate::ranges::track as t;
        let mut out = Vec::new();
        let mut f = |p: &str, range: &'static Range, v: f64, unit: &'static str| {
            out.push((p.to_string(), range, v, unit));
        };
        let r = &self.rail;
        f(
            "rail.young_modulus",
            &t::YOUNG_MODULUS,
            r.young_modulus.si(),
            "Pa",
        );
        f("rail.poisson", &t::POISSON, r.poisson, "");
        f("rail.area", &t::RAIL_AREA, r.area.si(), "m^2");
        f(
            "rail.mass_per_length",
            &t::RAIL_MASS,
            r.mass_per_length.si(),
            "kg/m",
        );
        let i = &t::RAIL_SECOND_MOMENT;
        f(
            "rail.i_vertical_bending",
            i,
            r.i_vertical_bending.si(),
            "m^4",
        );
        f("rail.i_lateral_bending", i, r.i_lateral_bending.si(), "m^4");
        f("rail.torsion_constant", i, r.torsion_constant.si(), "m^4");
        let sc = &t::SHEAR_COEFFICIENT;
        f(
            "rail.shear_coefficient_vertical",
            sc,
            r.shear_coefficient_vertical,
            "",
        );
        f(
            "rail.shear_coefficient_lateral",
            sc,
            r.shear_coefficient_lateral,
            "",
        );
        let w = &t::SECTION_MODULUS;
        f(
            "rail.foot_section_modulus",
            w,
            r.foot_section_modulus.si(),
            "m^3",
        );
        f(
            "rail.foot_edge_section_modulus",
            w,
            r.foot_edge_section_modulus.si(),
            "m^3",
        );
        f("rail.head_height", &t::HEAD_HEIGHT, r.head_height.0, "m");
        f(
            "rail.inclination",
            &crate::ranges::INCLINATION,
            r.inclination.0,
            "rad",
        );
        let pad = &self.pad;
        for (name, sd) in [("vertical", &pad.vertical), ("lateral", &pad.lateral)] {
            let (k, d) = (sd.stiffness.si(), sd.damping.si());
            f(
                &format!("pad.{name}.stiffness"),
                &t::PAD_STIFFNESS,
                k,
                "N/m",
            );
            f(&format!("pad.{name}.damping"), &t::PAD_DAMPING, d, "Ns/m");
        }
        for (name, sd) in [
            ("roll", &pad.roll),
            ("rotation_vertical_plane", &pad.rotation_vertical_plane),
            ("rotation_horizontal_plane", &pad.rotation_horizontal_plane),
        ] {
            let (k, d) = (sd.stiffness.si(), sd.damping.si());
            f(
                &format!("pad.{name}.stiffness"),
                &t::PAD_ROTATIONAL_STIFFNESS,
                k,
                "Nm/rad",
            );
            f(
                &format!("pad.{name}.damping"),
                &t::PAD_ROTATIONAL_DAMPING,
                d,
                "Nms/rad",
            );
        }
        out.extend(self.support_fields());
        out
    }

    /// The sleeper's, the ballast's and the flexible section's fields, as
    /// [`TrackParams::ranged_fields`].
    fn support_fields(&self) -> Vec<Field> {
        use crate::ranges::track as t;
        let mut out = Vec::new();
        let mut f = |p: &str, range: &'static Range, v: f64, unit: &'static str| {
            out.push((p.to_string(), range, v, unit));
        };
        let s = &self.sleeper;
        f("sleeper.mass", &t::SLEEPER_MASS, s.mass.si(), "kg");
        f(
            "sleeper.roll_inertia",
            &t::SLEEPER_ROLL_INERTIA,
            s.roll_inertia.si(),
            "kg m^2",
        );
        f("sleeper.spacing", &t::SLEEPER_SPACING, s.spacing.si(), "m");
        let h = s.rail_seat_half_distance.si();
        f(
            "sleeper.rail_seat_half_distance",
            &t::RAIL_SEAT_HALF_DISTANCE,
            h,
            "m",
        );
        let v = &self.ballast.vertical;
        for (i, cl) in v.classes.iter().enumerate() {
            let p = format!("ballast.vertical.classes[{i}]");
            let (k, d) = (cl.stiffness.si(), cl.damping.si());
            f(&format!("{p}.stiffness"), &t::BALLAST_STIFFNESS, k, "N/m");
            f(&format!("{p}.damping"), &t::BALLAST_DAMPING, d, "Ns/m");
        }
        let k = v.default_stiffness.si();
        f(
            "ballast.vertical.default_stiffness",
            &t::BALLAST_STIFFNESS,
            k,
            "N/m",
        );
        f(
            "ballast.vertical.damping_ratio",
            &t::BALLAST_DAMPING_RATIO,
            v.damping_ratio,
            "",
        );
        f(
            "ballast.vertical.damping_onset",
            &t::BALLAST_DAMPING_ONSET,
            v.damping_onset.0,
            "m",
        );
        let l = &self.ballast.lateral;
        f(
            "ballast.lateral.stiffness",
            &t::LATERAL_BALLAST_STIFFNESS,
            l.stiffness.si(),
            "N/m",
        );
        f(
            "ballast.lateral.damping",
            &t::LATERAL_BALLAST_DAMPING,
            l.damping.si(),
            "Ns/m",
        );
        f(
            "ballast.lateral.voided_fraction",
            &t::VOIDED_FRACTION,
            l.voided_fraction,
            "",
        );
        let fl = &self.flexible;
        f("flexible.sleepers", &t::SLEEPERS, fl.sleepers as f64, "");
        let e = fl.elements_per_bay as f64;
        f("flexible.elements_per_bay", &t::ELEMENTS_PER_BAY, e, "");
        out
    }

    /// The vertical ballast damping per sleeper end for stiffness `k`:
    /// the class's damping when `k` is one of the classes (within 0.1 %),
    /// otherwise `c = 2 ζ sqrt(k m)` with the seed's damping ratio ζ and the
    /// mass `m` inferred from the classes (mean of `(c/2ζ)²/k`).
    pub fn ballast_damping(&self, k: f64) -> f64 {
        let v = &self.ballast.vertical;
        if let Some(cl) = v
            .classes
            .iter()
            .find(|cl| (cl.stiffness.si() - k).abs() <= 1e-3 * k)
        {
            return cl.damping.si();
        }
        let zeta = v.damping_ratio;
        let m = v
            .classes
            .iter()
            .map(|cl| (cl.damping.si() / (2.0 * zeta)).powi(2) / cl.stiffness.si())
            .sum::<f64>()
            / v.classes.len() as f64;
        2.0 * zeta * (k * m).sqrt()
    }

    /// Stiffness of pad and ballast in series per rail seat, N/m.
    pub fn support_stiffness(&self, ballast_k: f64) -> f64 {
        let kp = self.pad.vertical.stiffness.si();
        kp * ballast_k / (kp + ballast_k)
    }

    /// The foundation modulus per rail, N/m per m of track: the series
    /// pad-ballast stiffness per rail seat divided by the sleeper spacing.
    pub fn foundation_modulus(&self, ballast_k: f64) -> f64 {
        self.support_stiffness(ballast_k) / self.sleeper.spacing.si()
    }

    /// Characteristic length of seed eq. (1): `L = (4 E I / k)^(1/4)`, with
    /// `I` the vertical-bending second moment and `k` the foundation modulus.
    pub fn characteristic_length(&self, ballast_k: f64) -> f64 {
        (4.0 * self.rail.young_modulus.si() * self.rail.i_vertical_bending.si()
            / self.foundation_modulus(ballast_k))
        .powf(0.25)
    }

    /// Length to discard at each end of the flexible section (seed section
    /// 5): `1.25 π L`, where the rail bending moment has returned to zero.
    pub fn end_zone_length(&self, ballast_k: f64) -> f64 {
        1.25 * std::f64::consts::PI * self.characteristic_length(ballast_k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seed() -> TrackParams {
        let text = include_str!("../../scenarios/tracks/ballasted-60e1.yaml");
        TrackParams::from_yaml(text, "ballasted-60e1.yaml").unwrap()
    }

    #[test]
    fn seed_table_3_loads() {
        let p = seed();
        assert_eq!(p.rail.area.si(), 7670e-6);
        assert!((p.rail.density() - 7849.0).abs() < 1.0);
        assert!((p.rail.shear_modulus() - 210e9 / 2.576).abs() < 1.0);
        // Seed Table 3 classes are returned exactly.
        assert_eq!(p.ballast_damping(60e6), 1.28e5);
        // Between classes: 60 % of critical with m ≈ 190 kg.
        let c45 = p.ballast_damping(45e6);
        assert!(
            (c45 - 1.2 * (45e6f64 * 189.6).sqrt()).abs() / c45 < 0.01,
            "{c45}"
        );
    }

    #[test]
    fn characteristic_length_and_end_zone() {
        let p = seed();
        // k = (200·60/260 kN/mm) / 0.65 m = 71.0 MN/m²; L = (4·210e9·3038e-8/k)^(1/4).
        let k: f64 = 200e6 * 60e6 / 260e6 / 0.65;
        let l = (4.0 * 210e9 * 3038e-8 / k).powf(0.25);
        assert!((p.characteristic_length(60e6) - l).abs() < 1e-12);
        assert!((l - 0.774).abs() < 0.002, "{l}");
        // Seed section 5: the end zone "may range between 3 and 5 m".
        for kb in [30e6, 60e6, 100e6] {
            let e = p.end_zone_length(kb);
            assert!((2.5..5.0).contains(&e), "{kb}: {e}");
        }
    }

    #[test]
    fn bad_values_name_the_path() {
        let text = include_str!("../../scenarios/tracks/ballasted-60e1.yaml")
            .replace("poisson: 0.288", "poisson: 0.7");
        let e = TrackParams::from_yaml(&text, "t.yaml").unwrap_err();
        assert_eq!(e.path, "rail.poisson");
        assert!(e.message.contains("0 to 0.49"), "{e}");
        let text = include_str!("../../scenarios/tracks/ballasted-60e1.yaml")
            .replace("elements_per_bay: 8 ", "elements_per_bay: 40 ");
        let e = TrackParams::from_yaml(&text, "t.yaml").unwrap_err();
        assert_eq!(e.path, "flexible.elements_per_bay");
        let text = include_str!("../../scenarios/tracks/ballasted-60e1.yaml")
            .replace("mass: 308 kg", "mass: 308 mm");
        let e = TrackParams::from_yaml(&text, "t.yaml").unwrap_err();
        assert_eq!(e.path, "sleeper.mass");
        let text = include_str!("../../scenarios/tracks/ballasted-60e1.yaml")
            .replace("  mass: 308 kg", "  mass: 308 kg\n  colour: grey");
        let e = TrackParams::from_yaml(&text, "t.yaml").unwrap_err();
        assert!(e.message.contains("colour"), "{e}");
    }
}
