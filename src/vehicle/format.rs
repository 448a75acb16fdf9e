//! The vehicle file (YAML) and its validation into [`Vehicle`].
//!
//! The file's types mirror the YAML one to one and refuse unknown fields;
//! [`parse`] checks every value's range and every reference, and expands
//! each element definition into one [`Element`] per placement (and its
//! mirror image). Every error names the file, the YAML path and what is
//! allowed, e.g. `class91.yaml: field `elements[2].at[0].bodies[1]`: unknown
//! body `bogie-3`; the bodies and wheelsets are: carbody, bogie-1, ...`.
//! The range of every number (masses, inertias, coordinates, stiffnesses,
//! dampings, clearances, blow-off forces) is in [`crate::ranges::vehicle`].

use super::{
    Axis, BlowOff, Body, DofKind, Element, ElementKind, Engagement, Part, Vehicle, Wheelset,
};
use crate::config::{Checker, ConfigError, parse_yaml};
use crate::ranges::{Range, shown, vehicle as r};
use crate::units::{Dimension, Force, Inertia, Length, Mass, Speed, parse_quantity};
use nalgebra::Vector3;
use serde::{Deserialize, Deserializer};
use std::collections::HashMap;
use std::fmt;

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct VehicleFile {
    /// Short name (non-empty).
    name: String,
    /// One line.
    description: String,
    /// Sources of the numbers.
    #[serde(default)]
    provenance: Vec<String>,
    /// Maximum operating speed (> 0), optional.
    #[serde(default)]
    max_speed: Option<Speed>,
    /// Rigid bodies (may be empty).
    #[serde(default)]
    bodies: Vec<BodySpec>,
    /// At least one wheelset.
    wheelsets: Vec<WheelsetSpec>,
    /// Suspension element definitions.
    #[serde(default)]
    elements: Vec<ElementSpec>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BodySpec {
    name: String,
    mass: Mass,
    inertia: BodyInertia,
    cog: [Length; 3],
    #[serde(default)]
    dofs: Option<Vec<DofKind>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BodyInertia {
    roll: Inertia,
    pitch: Inertia,
    yaw: Inertia,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct WheelsetSpec {
    name: String,
    x: Length,
    mass: Mass,
    inertia: WheelsetInertia,
    wheel_radius: Length,
    contact_half_spacing: Length,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct WheelsetInertia {
    roll: Inertia,
    yaw: Inertia,
    spin: Inertia,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
enum ElementType {
    Spring,
    Damper,
    BumpStop,
    RotationalSpring,
    RotationalDamper,
}

impl ElementType {
    fn name(self) -> &'static str {
        match self {
            ElementType::Spring => "spring",
            ElementType::Damper => "damper",
            ElementType::BumpStop => "bump_stop",
            ElementType::RotationalSpring => "rotational_spring",
            ElementType::RotationalDamper => "rotational_damper",
        }
    }

    fn rotational(self) -> bool {
        matches!(
            self,
            ElementType::RotationalSpring | ElementType::RotationalDamper
        )
    }

    /// The parameter fields this type takes (for messages).
    fn fields(self) -> &'static str {
        match self {
            ElementType::Spring => "stiffness, damping (optional)",
            ElementType::Damper => {
                "damping, blow_off_force and damping_after_blow_off (optional, together)"
            }
            ElementType::BumpStop => "clearance, stiffness, engages (optional)",
            ElementType::RotationalSpring => "stiffness, damping (optional)",
            ElementType::RotationalDamper => "damping",
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ElementSpec {
    name: String,
    #[serde(rename = "type")]
    kind: ElementType,
    axis: Axis,
    #[serde(default)]
    stiffness: Option<RawQuantity>,
    #[serde(default)]
    damping: Option<RawQuantity>,
    #[serde(default)]
    clearance: Option<Length>,
    #[serde(default)]
    engages: Option<Engagement>,
    #[serde(default)]
    blow_off_force: Option<Force>,
    #[serde(default)]
    damping_after_blow_off: Option<RawQuantity>,
    #[serde(default)]
    mirror: bool,
    at: Vec<Placement>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Placement {
    bodies: [String; 2],
    #[serde(default)]
    point: Option<[Length; 3]>,
    #[serde(default)]
    point_second: Option<[Length; 3]>,
}

/// A quantity whose dimension depends on another field (a spring's
/// stiffness is N/m, a rotational spring's N·m/rad): kept as written and
/// parsed once the element type is known.
#[derive(Clone, Debug)]
enum RawQuantity {
    Number(f64),
    Text(String),
}

impl RawQuantity {
    fn parse(&self, dim: Dimension) -> Result<f64, String> {
        match self {
            RawQuantity::Number(v) => Ok(*v),
            RawQuantity::Text(t) => parse_quantity(t, dim).map_err(|e| e.to_string()),
        }
    }
}

impl<'de> Deserialize<'de> for RawQuantity {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = RawQuantity;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number (SI) or a string with a unit")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<RawQuantity, E> {
                if v.is_finite() {
                    Ok(RawQuantity::Number(v))
                } else {
                    Err(E::custom(format!("{v} is not a finite number")))
                }
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<RawQuantity, E> {
                Ok(RawQuantity::Number(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<RawQuantity, E> {
                Ok(RawQuantity::Number(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<RawQuantity, E> {
                Ok(RawQuantity::Text(v.to_string()))
            }
        }
        d.deserialize_any(V)
    }
}

fn point(p: &[Length; 3]) -> Vector3<f64> {
    Vector3::new(p[0].0, p[1].0, p[2].0)
}

/// `value` (SI, `unit`) at `path` must lie in `range` ([`crate::ranges::vehicle`]).
fn in_range(c: &mut Checker, path: &str, range: &Range, value: f64, unit: &str) {
    c.range(path, range, value, &shown(value, unit));
}

/// A damper's damping: above 0 and within its range, with one message
/// either way (the range's text says "> 0 for a damper").
fn damper_damping(c: &mut Checker, path: &str, value: f64, unit: &str) {
    if value > 0.0 {
        in_range(c, path, &r::DAMPING, value, unit);
    } else {
        c.fail(path, r::DAMPING.message(&shown(value, unit)));
    }
}

/// The three coordinates of a point at `path` in their ranges.
fn check_point(c: &mut Checker, path: &str, p: &[Length; 3]) {
    for (k, range) in [&r::X, &r::Y, &r::Z].into_iter().enumerate() {
        in_range(c, &format!("{path}[{k}]"), range, p[k].0, "m");
    }
}

/// Parses and validates a vehicle file.
pub(super) fn parse(text: &str, origin: &str) -> Result<Vehicle, ConfigError> {
    let file: VehicleFile = parse_yaml(text, origin)?;
    validate(file, origin)
}

fn validate(file: VehicleFile, origin: &str) -> Result<Vehicle, ConfigError> {
    let mut c = Checker::new(origin);
    if file.name.trim().is_empty() {
        c.fail("name", "must not be empty");
    }
    if let Some(v) = file.max_speed {
        c.range("max_speed", &r::MAX_SPEED, v.0, &shown(v.0, "m/s"));
    }
    let mut names = PartNames::default();
    let bodies = validate_bodies(&mut c, &mut names, &file.bodies);
    let wheelsets = validate_wheelsets(&mut c, &mut names, &file.wheelsets);
    let elements = place_elements(
        &mut c,
        &names.0,
        &file.bodies,
        &file.wheelsets,
        &file.elements,
    );
    check_unique_placements(&mut c, &file.elements, &elements);

    c.finish()?;
    Ok(Vehicle {
        name: file.name,
        description: file.description,
        origin: origin.to_string(),
        provenance: file.provenance,
        max_speed: file.max_speed.map(|v| v.0),
        bodies,
        wheelsets,
        elements,
    })
}

/// The names of bodies and wheelsets: non-empty and unique across both.
#[derive(Default)]
struct PartNames(HashMap<String, Part>);

impl PartNames {
    fn claim(&mut self, c: &mut Checker, path: &str, name: &str, part: Part) {
        if name.trim().is_empty() {
            c.fail(path, "must not be empty");
        } else if self.0.insert(name.to_string(), part).is_some() {
            c.fail(
                path,
                format!("duplicate name `{name}`: bodies and wheelsets need unique names"),
            );
        }
    }
}

/// The bodies: positive masses and inertias, valid DOF lists.
fn validate_bodies(c: &mut Checker, names: &mut PartNames, specs: &[BodySpec]) -> Vec<Body> {
    let mut bodies = Vec::with_capacity(specs.len());
    for (i, b) in specs.iter().enumerate() {
        let p = format!("bodies[{i}]");
        names.claim(c, &format!("{p}.name"), &b.name, Part::Body(i));
        in_range(c, &format!("{p}.mass"), &r::BODY_MASS, b.mass.0, "kg");
        for (name, v) in [
            ("roll", b.inertia.roll.0),
            ("pitch", b.inertia.pitch.0),
            ("yaw", b.inertia.yaw.0),
        ] {
            in_range(
                c,
                &format!("{p}.inertia.{name}"),
                &r::BODY_INERTIA,
                v,
                "kg m^2",
            );
        }
        check_point(c, &format!("{p}.cog"), &b.cog);
        let dofs = match &b.dofs {
            None => DofKind::ALL.to_vec(),
            Some(list) => {
                if list.is_empty() {
                    c.fail(
                        &format!("{p}.dofs"),
                        "must list at least one of y, z, roll, pitch, yaw (or be left out for all)",
                    );
                }
                let mut sorted = list.clone();
                sorted.sort();
                sorted.dedup();
                if sorted.len() != list.len() {
                    c.fail(&format!("{p}.dofs"), "lists a DOF twice");
                }
                sorted
            }
        };
        bodies.push(Body {
            name: b.name.clone(),
            mass: b.mass.0,
            roll_inertia: b.inertia.roll.0,
            pitch_inertia: b.inertia.pitch.0,
            yaw_inertia: b.inertia.yaw.0,
            cog: point(&b.cog),
            dofs,
        });
    }
    bodies
}

/// The wheelsets: at least one, positive masses and inertias, radius and
/// contact spacing in range.
fn validate_wheelsets(
    c: &mut Checker,
    names: &mut PartNames,
    specs: &[WheelsetSpec],
) -> Vec<Wheelset> {
    if specs.is_empty() {
        c.fail("wheelsets", "a vehicle needs at least one wheelset");
    }
    let mut wheelsets = Vec::with_capacity(specs.len());
    for (i, w) in specs.iter().enumerate() {
        let p = format!("wheelsets[{i}]");
        names.claim(c, &format!("{p}.name"), &w.name, Part::Wheelset(i));
        in_range(c, &format!("{p}.x"), &r::X, w.x.0, "m");
        in_range(c, &format!("{p}.mass"), &r::WHEELSET_MASS, w.mass.0, "kg");
        for (name, v) in [
            ("roll", w.inertia.roll.0),
            ("yaw", w.inertia.yaw.0),
            ("spin", w.inertia.spin.0),
        ] {
            in_range(
                c,
                &format!("{p}.inertia.{name}"),
                &r::WHEELSET_INERTIA,
                v,
                "kg m^2",
            );
        }
        in_range(
            c,
            &format!("{p}.wheel_radius"),
            &r::WHEEL_RADIUS,
            w.wheel_radius.0,
            "m",
        );
        in_range(
            c,
            &format!("{p}.contact_half_spacing"),
            &r::CONTACT_HALF_SPACING,
            w.contact_half_spacing.0,
            "m",
        );
        wheelsets.push(Wheelset {
            name: w.name.clone(),
            x: w.x.0,
            mass: w.mass.0,
            roll_inertia: w.inertia.roll.0,
            yaw_inertia: w.inertia.yaw.0,
            spin_inertia: w.inertia.spin.0,
            wheel_radius: w.wheel_radius.0,
            contact_half_spacing: w.contact_half_spacing.0,
        });
    }
    wheelsets
}

/// The elements: each definition valid and uniquely named, expanded into
/// one element per placement (and its mirror image).
fn place_elements(
    c: &mut Checker,
    names: &HashMap<String, Part>,
    bodies: &[BodySpec],
    wheelsets: &[WheelsetSpec],
    specs: &[ElementSpec],
) -> Vec<Element> {
    let all_names = {
        let mut v: Vec<&str> = bodies.iter().map(|b| b.name.as_str()).collect();
        v.extend(wheelsets.iter().map(|w| w.name.as_str()));
        v.join(", ")
    };

    let mut elements = Vec::new();
    let mut definitions: HashMap<&str, usize> = HashMap::new();
    for (j, spec) in specs.iter().enumerate() {
        let p = format!("elements[{j}]");
        if spec.name.trim().is_empty() {
            c.fail(&format!("{p}.name"), "must not be empty");
        } else if let Some(k) = definitions.insert(&spec.name, j) {
            c.fail(
                &format!("{p}.name"),
                format!(
                    "duplicate element name `{}` (also elements[{k}])",
                    spec.name
                ),
            );
        }
        let Some(kind) = element_kind(c, &p, spec) else {
            continue;
        };
        if spec.at.is_empty() {
            c.fail(
                &format!("{p}.at"),
                "needs at least one placement `- bodies: [first, second]`",
            );
        }
        if spec.mirror && spec.kind.rotational() {
            c.fail(
                &format!("{p}.mirror"),
                "a rotational element acts on a relative rotation and has no mirror image; remove `mirror`",
            );
        }
        for (k, pl) in spec.at.iter().enumerate() {
            let pp = format!("{p}.at[{k}]");
            for (name, pt) in [("point", &pl.point), ("point_second", &pl.point_second)] {
                if let Some(pt) = pt {
                    check_point(c, &format!("{pp}.{name}"), pt);
                }
            }
            let Some((first, second)) = placement_parts(c, &pp, pl, names, &all_names) else {
                continue;
            };
            let at = At {
                pp: &pp,
                spec,
                kind,
                pl,
                first,
                second,
            };
            if spec.kind.rotational() {
                elements.push(place_rotational(c, &p, &at));
            } else {
                elements.extend(place_translational(c, &at));
            }
        }
    }
    elements
}

/// One placement of an element definition, its two parts resolved.
#[derive(Clone, Copy)]
struct At<'a> {
    /// The placement's YAML path (`elements[j].at[k]`).
    pp: &'a str,
    spec: &'a ElementSpec,
    kind: ElementKind,
    pl: &'a Placement,
    first: Part,
    second: Part,
}

/// The two parts a placement at `pp` connects: both known and different.
fn placement_parts(
    c: &mut Checker,
    pp: &str,
    pl: &Placement,
    names: &HashMap<String, Part>,
    all_names: &str,
) -> Option<(Part, Part)> {
    let mut parts = [None, None];
    for (m, name) in pl.bodies.iter().enumerate() {
        match names.get(name.as_str()) {
            Some(part) => parts[m] = Some(*part),
            None => c.fail(
                &format!("{pp}.bodies[{m}]"),
                format!("unknown body `{name}`; the bodies and wheelsets are: {all_names}"),
            ),
        }
    }
    let (Some(first), Some(second)) = (parts[0], parts[1]) else {
        return None;
    };
    if first == second {
        c.fail(
            &format!("{pp}.bodies"),
            format!(
                "an element connects two different bodies; got `{}` twice",
                pl.bodies[0]
            ),
        );
        return None;
    }
    Some((first, second))
}

/// A rotational element: it acts on the relative rotation of its two parts.
fn place_rotational(c: &mut Checker, p: &str, at: &At) -> Element {
    let At {
        pp,
        spec,
        kind,
        pl,
        first,
        second,
    } = *at;
    if pl.point.is_some() || pl.point_second.is_some() {
        c.fail(
            &format!("{pp}.point"),
            "a rotational element acts on the relative rotation of the two bodies: remove `point` and `point_second`",
        );
    }
    if spec.axis == Axis::Y
        && (matches!(first, Part::Wheelset(_)) || matches!(second, Part::Wheelset(_)))
    {
        c.fail(
            &format!("{p}.axis"),
            "a wheelset has no pitch DOF (its rotation about the axle is its spin): a rotational element about y cannot attach to a wheelset",
        );
    }
    Element {
        name: format!("{} ({}/{})", spec.name, pl.bodies[0], pl.bodies[1]),
        definition: spec.name.clone(),
        kind,
        axis: spec.axis,
        first,
        second,
        point_first: Vector3::zeros(),
        point_second: Vector3::zeros(),
    }
}

/// A translational element: it acts along the line joining its two
/// points (mirrored to the other side if asked).
fn place_translational(c: &mut Checker, at: &At) -> Vec<Element> {
    let At {
        pp,
        spec,
        kind,
        pl,
        first,
        second,
    } = *at;
    let mut elements = Vec::new();
    let Some(p1) = pl.point.as_ref().map(point) else {
        c.fail(
            &format!("{pp}.point"),
            format!(
                "a {} needs its attachment point `point: [x, y, z]` (vehicle frame, m) on the first body",
                spec.kind.name()
            ),
        );
        return Vec::new();
    };
    let p2 = pl.point_second.as_ref().map(point).unwrap_or(p1);
    // The element acts along the line joining its two points: they may
    // differ only along the axis, so that a rigid rotation of the
    // whole vehicle strains it not at all.
    let a = spec.axis.unit();
    let offset = (p2 - p1) - a * a.dot(&(p2 - p1));
    if offset.norm() > 1e-9 {
        c.fail(
            &format!("{pp}.point_second"),
            format!(
                "an element along {ax} acts along the line joining its two points, so they may differ only in {ax}; \
                 point is {p1:?} m and point_second {p2:?} m (use one common point, or move point_second along {ax})",
                ax = spec.axis.name(),
                p1 = [p1.x, p1.y, p1.z],
                p2 = [p2.x, p2.y, p2.z],
            ),
        );
        return Vec::new();
    }
    let base = format!("{} ({}/{}", spec.name, pl.bodies[0], pl.bodies[1]);
    let side = |y: f64| if y > 0.0 { "right" } else { "left" };
    if spec.mirror {
        let y_ref = if p1.y != 0.0 { p1.y } else { p2.y };
        if y_ref == 0.0 {
            c.fail(
                &format!("{pp}.point"),
                "`mirror: true` needs a point off the centre line (y ≠ 0); its mirror image would coincide with it",
            );
            return Vec::new();
        }
        let flip = |v: Vector3<f64>| Vector3::new(v.x, -v.y, v.z);
        for (a, b) in [(p1, p2), (flip(p1), flip(p2))] {
            let y = if a.y != 0.0 { a.y } else { b.y };
            elements.push(Element {
                name: format!("{base}, {})", side(y)),
                definition: spec.name.clone(),
                kind,
                axis: spec.axis,
                first,
                second,
                point_first: a,
                point_second: b,
            });
        }
    } else {
        elements.push(Element {
            name: format!("{base})"),
            definition: spec.name.clone(),
            kind,
            axis: spec.axis,
            first,
            second,
            point_first: p1,
            point_second: p2,
        });
    }
    elements
}

/// Placements that repeat a pair and points make duplicate names.
fn check_unique_placements(c: &mut Checker, specs: &[ElementSpec], elements: &[Element]) {
    let mut seen: HashMap<&str, ()> = HashMap::new();
    for e in elements {
        if seen.insert(e.name.as_str(), ()).is_some() {
            let j = specs
                .iter()
                .position(|s| s.name == e.definition)
                .unwrap_or(0);
            c.fail(
                &format!("elements[{j}].at"),
                format!(
                    "`{}` is placed twice between the same bodies; give the second placement its own element name",
                    e.name
                ),
            );
            break;
        }
    }
}

/// A field that this element type does not take.
fn forbid<T>(c: &mut Checker, p: &str, field: &str, value: &Option<T>, t: ElementType) {
    if value.is_some() {
        c.fail(
            &format!("{p}.{field}"),
            format!(
                "a {} has no `{field}`; its fields are: {}",
                t.name(),
                t.fields()
            ),
        );
    }
}

/// A quantity field of `dim`: required or optional; records errors.
fn quantity(
    c: &mut Checker,
    path: &str,
    raw: &Option<RawQuantity>,
    dim: Dimension,
    required: bool,
    t: ElementType,
) -> Option<f64> {
    match raw {
        None => {
            if required {
                c.fail(
                    path,
                    format!(
                        "a {} needs this field; its fields are: {}",
                        t.name(),
                        t.fields()
                    ),
                );
            }
            None
        }
        Some(r) => match r.parse(dim) {
            Ok(v) => Some(v),
            Err(e) => {
                c.fail(path, e);
                None
            }
        },
    }
}

/// The element's kind and parameters, with range checks; `None` on error.
fn element_kind(c: &mut Checker, p: &str, s: &ElementSpec) -> Option<ElementKind> {
    let t = s.kind;
    let stiffness_path = format!("{p}.stiffness");
    let damping_path = format!("{p}.damping");
    match t {
        ElementType::Spring | ElementType::RotationalSpring => {
            forbid(c, p, "clearance", &s.clearance, t);
            forbid(c, p, "engages", &s.engages, t);
            forbid(c, p, "blow_off_force", &s.blow_off_force, t);
            forbid(c, p, "damping_after_blow_off", &s.damping_after_blow_off, t);
            let (ks, cs, ku, cu) = if t == ElementType::Spring {
                (Dimension::Stiffness, Dimension::Damping, "N/m", "Ns/m")
            } else {
                (
                    Dimension::RotationalStiffness,
                    Dimension::RotationalDamping,
                    "Nm/rad",
                    "Nms/rad",
                )
            };
            let k = quantity(c, &stiffness_path, &s.stiffness, ks, true, t)?;
            let d = quantity(c, &damping_path, &s.damping, cs, false, t).unwrap_or(0.0);
            in_range(c, &stiffness_path, &r::STIFFNESS, k, ku);
            in_range(c, &damping_path, &r::DAMPING, d, cu);
            Some(if t == ElementType::Spring {
                ElementKind::Spring {
                    stiffness: k,
                    damping: d,
                }
            } else {
                ElementKind::RotationalSpring {
                    stiffness: k,
                    damping: d,
                }
            })
        }
        ElementType::Damper => {
            forbid(c, p, "stiffness", &s.stiffness, t);
            forbid(c, p, "clearance", &s.clearance, t);
            forbid(c, p, "engages", &s.engages, t);
            let d = quantity(c, &damping_path, &s.damping, Dimension::Damping, true, t)?;
            damper_damping(c, &damping_path, d, "Ns/m");
            let after_path = format!("{p}.damping_after_blow_off");
            let after = quantity(
                c,
                &after_path,
                &s.damping_after_blow_off,
                Dimension::Damping,
                false,
                t,
            );
            let blow_off = match (s.blow_off_force, after) {
                (None, None) => None,
                (Some(f), Some(a)) => {
                    in_range(
                        c,
                        &format!("{p}.blow_off_force"),
                        &r::BLOW_OFF_FORCE,
                        f.0,
                        "N",
                    );
                    in_range(c, &after_path, &r::DAMPING, a, "Ns/m");
                    if a > d {
                        c.fail(
                            &after_path,
                            format!("must be at most `damping` ({d} Ns/m); got {a} Ns/m"),
                        );
                    }
                    Some(BlowOff {
                        force: f.0,
                        damping_after: a,
                    })
                }
                (Some(_), None) => {
                    c.fail(
                        &after_path,
                        "a damper with `blow_off_force` needs `damping_after_blow_off` (0 to `damping`)",
                    );
                    None
                }
                (None, Some(_)) => {
                    c.fail(
                        &format!("{p}.blow_off_force"),
                        "a damper with `damping_after_blow_off` needs `blow_off_force` (> 0 N)",
                    );
                    None
                }
            };
            Some(ElementKind::Damper {
                damping: d,
                blow_off,
            })
        }
        ElementType::BumpStop => {
            forbid(c, p, "damping", &s.damping, t);
            forbid(c, p, "blow_off_force", &s.blow_off_force, t);
            forbid(c, p, "damping_after_blow_off", &s.damping_after_blow_off, t);
            let k = quantity(
                c,
                &stiffness_path,
                &s.stiffness,
                Dimension::Stiffness,
                true,
                t,
            )?;
            in_range(c, &stiffness_path, &r::STIFFNESS, k, "N/m");
            let clearance_path = format!("{p}.clearance");
            let Some(g) = s.clearance else {
                c.fail(
                    &clearance_path,
                    format!(
                        "a bump_stop needs this field; its fields are: {}",
                        t.fields()
                    ),
                );
                return None;
            };
            in_range(c, &clearance_path, &r::CLEARANCE, g.0, "m");
            Some(ElementKind::BumpStop {
                clearance: g.0,
                stiffness: k,
                engages: s.engages.unwrap_or(Engagement::Both),
            })
        }
        ElementType::RotationalDamper => {
            forbid(c, p, "stiffness", &s.stiffness, t);
            forbid(c, p, "clearance", &s.clearance, t);
            forbid(c, p, "engages", &s.engages, t);
            forbid(c, p, "blow_off_force", &s.blow_off_force, t);
            forbid(c, p, "damping_after_blow_off", &s.damping_after_blow_off, t);
            let d = quantity(
                c,
                &damping_path,
                &s.damping,
                Dimension::RotationalDamping,
                true,
                t,
            )?;
            damper_damping(c, &damping_path, d, "Nms/rad");
            Some(ElementKind::RotationalDamper { damping: d })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = "
name: t
description: test
bodies:
  - name: box
    mass: 1000 kg
    inertia: {roll: 100 kg m^2, pitch: 100 kg m^2, yaw: 100 kg m^2}
    cog: [0, 0, -1.0 m]
wheelsets:
  - name: ws
    x: 0 m
    mass: 500 kg
    inertia: {roll: 100 kg m^2, yaw: 100 kg m^2, spin: 10 kg m^2}
    wheel_radius: 0.5 m
    contact_half_spacing: 0.75 m
elements:
  - name: spring
    type: spring
    axis: z
    stiffness: 1 MN/m
    mirror: true
    at:
      - bodies: [box, ws]
        point: [0, 1.0 m, -0.5 m]
";

    fn err(text: &str) -> ConfigError {
        parse(text, "t.yaml").unwrap_err()
    }

    #[test]
    fn minimal_file_expands_mirror() {
        let v = parse(MINIMAL, "t.yaml").unwrap();
        assert_eq!(v.elements.len(), 2);
        assert_eq!(v.elements[0].name, "spring (box/ws, right)");
        assert_eq!(v.elements[1].name, "spring (box/ws, left)");
        assert_eq!(v.elements[1].point_first.y, -1.0);
        assert_eq!(v.elements[0].point_second, v.elements[0].point_first);
        assert_eq!(v.bodies[0].dofs.len(), 5);
    }

    #[test]
    fn unknown_field_names_path_and_allowed_fields() {
        let e = err(&MINIMAL.replace(
            "    mass: 1000 kg\n",
            "    mass: 1000 kg\n    colour: red\n",
        ));
        assert!(e.path.starts_with("bodies[0]"), "{e}");
        assert!(e.message.contains("colour"), "{e}");
        // the allowed fields are listed (config.rs words them)
        assert!(
            e.message.contains("`inertia`") && e.message.contains("`dofs`"),
            "{e}"
        );
    }

    #[test]
    fn negative_mass_is_refused_with_range() {
        let e = err(&MINIMAL.replace("mass: 1000 kg", "mass: -1000 kg"));
        assert_eq!(e.path, "bodies[0].mass");
        assert!(e.message.contains("1 kg to 300 t"), "{e}");
    }

    #[test]
    fn unknown_body_lists_the_known_ones() {
        let e = err(&MINIMAL.replace("[box, ws]", "[bogie, ws]"));
        assert_eq!(e.path, "elements[0].at[0].bodies[0]");
        assert!(e.message.contains("unknown body `bogie`"), "{e}");
        assert!(e.message.contains("box, ws"), "{e}");
    }

    #[test]
    fn wrong_dimension_of_a_type_dependent_field() {
        let e = err(&MINIMAL.replace("stiffness: 1 MN/m", "stiffness: 1 MNm/rad"));
        assert_eq!(e.path, "elements[0].stiffness");
        assert!(e.message.contains("rotational stiffness"), "{e}");
        assert!(e.message.contains("kN/mm"), "{e}");
        // the same unit is right for a rotational spring
        let rot = MINIMAL
            .replace("type: spring", "type: rotational_spring")
            .replace("stiffness: 1 MN/m", "stiffness: 1 MNm/rad")
            .replace("    mirror: true\n", "")
            .replace("        point: [0, 1.0 m, -0.5 m]\n", "");
        let v = parse(&rot, "t.yaml").unwrap();
        assert_eq!(
            v.elements[0].kind,
            ElementKind::RotationalSpring {
                stiffness: 1e6,
                damping: 0.0
            }
        );
    }

    #[test]
    fn fields_that_do_not_belong_to_the_type() {
        let e = err(&MINIMAL.replace(
            "stiffness: 1 MN/m",
            "stiffness: 1 MN/m\n    clearance: 5 mm",
        ));
        assert_eq!(e.path, "elements[0].clearance");
        assert!(e.message.contains("a spring has no `clearance`"), "{e}");
        let e = err(&MINIMAL.replace("type: spring", "type: damper"));
        assert!(
            e.path == "elements[0].stiffness" || e.path == "elements[0].damping",
            "{e}"
        );
    }

    #[test]
    fn structural_mistakes() {
        // the same body twice
        let e = err(&MINIMAL.replace("[box, ws]", "[box, box]"));
        assert_eq!(e.path, "elements[0].at[0].bodies");
        // a translational element without a point
        let e = err(&MINIMAL.replace("        point: [0, 1.0 m, -0.5 m]\n", ""));
        assert_eq!(e.path, "elements[0].at[0].point");
        assert!(e.message.contains("attachment point"), "{e}");
        // mirror of a centre-line point
        let e = err(&MINIMAL.replace("[0, 1.0 m, -0.5 m]", "[0, 0, -0.5 m]"));
        assert!(e.message.contains("mirror"), "{e}");
        // two points that differ across the axis
        let e = err(&MINIMAL.replace(
            "        point: [0, 1.0 m, -0.5 m]\n",
            "        point: [0, 1.0 m, -0.5 m]\n        point_second: [0, 1.1 m, -0.4 m]\n",
        ));
        assert_eq!(e.path, "elements[0].at[0].point_second");
        assert!(e.message.contains("may differ only in z"), "{e}");
        // a pitch element on a wheelset
        let rot = MINIMAL
            .replace("type: spring", "type: rotational_spring")
            .replace("axis: z", "axis: y")
            .replace("stiffness: 1 MN/m", "stiffness: 1 MNm/rad")
            .replace("    mirror: true\n", "")
            .replace("        point: [0, 1.0 m, -0.5 m]\n", "");
        let e = err(&rot);
        assert_eq!(e.path, "elements[0].axis");
        assert!(e.message.contains("no pitch"), "{e}");
        // duplicate names
        let e = err(&MINIMAL.replace("  - name: ws\n", "  - name: box\n"));
        assert_eq!(e.path, "wheelsets[0].name");
        // out-of-range wheel radius
        let e = err(&MINIMAL.replace("wheel_radius: 0.5 m", "wheel_radius: 5 m"));
        assert_eq!(e.path, "wheelsets[0].wheel_radius");
        assert!(e.message.contains("0.1 to 1 m"), "{e}");
        // unknown element type and DOF names come from serde with the allowed values
        let e = err(&MINIMAL.replace("type: spring", "type: coil"));
        assert_eq!(e.path, "elements[0].type");
        assert!(e.message.contains("bump_stop"), "{e}");
        let e = err(&MINIMAL.replace(
            "cog: [0, 0, -1.0 m]",
            "cog: [0, 0, -1.0 m]\n    dofs: [z, heave]",
        ));
        assert!(e.path.starts_with("bodies[0].dofs"), "{e}");
        assert!(e.message.contains("pitch"), "{e}");
    }

    #[test]
    fn damper_blow_off_needs_both_fields_in_range() {
        let base = MINIMAL
            .replace("type: spring", "type: damper")
            .replace("stiffness: 1 MN/m", "damping: 100 kNs/m");
        let v = parse(&base, "t.yaml").unwrap();
        assert!(!v.elements[0].kind.is_nonlinear());
        let e = err(&base.replace(
            "damping: 100 kNs/m",
            "damping: 100 kNs/m\n    blow_off_force: 10 kN",
        ));
        assert_eq!(e.path, "elements[0].damping_after_blow_off");
        let e = err(&base.replace(
            "damping: 100 kNs/m",
            "damping: 100 kNs/m\n    blow_off_force: 10 kN\n    damping_after_blow_off: 200 kNs/m",
        ));
        assert_eq!(e.path, "elements[0].damping_after_blow_off");
        let v = parse(
            &base.replace(
                "damping: 100 kNs/m",
                "damping: 100 kNs/m\n    blow_off_force: 10 kN\n    damping_after_blow_off: 10 kNs/m",
            ),
            "t.yaml",
        )
        .unwrap();
        assert!(v.elements[0].kind.is_nonlinear());
    }
}
