//! The ranges of the track file's numeric fields (`scenarios/tracks/`,
//! read by `crate::track::TrackParams`). The rail inclination's range is
//! [`super::INCLINATION`].

use super::Range;

/// The rail steel's Young's modulus.
pub const YOUNG_MODULUS: Range = Range {
    field: "rail.young_modulus",
    input: "track",
    min: 1e11,
    max: 3e11,
    text: "100 to 300 GPa",
    why: "rail steel is 205 to 210 GPa",
};

/// The rail steel's Poisson ratio.
pub const POISSON: Range = Range {
    field: "rail.poisson",
    input: "track",
    min: 0.0,
    max: 0.49,
    text: "0 to 0.49",
    why: "a solid's Poisson ratio is below 0.5; steel's is 0.28 to 0.30",
};

/// The rail's cross-section area.
pub const RAIL_AREA: Range = Range {
    field: "rail.area",
    input: "track",
    min: 1e-3,
    max: 2e-2,
    text: "1000 to 20000 mm²",
    why: "rails of 30 to 75 kg/m are 3800 to 9500 mm²; grooved tram rails up to about 14000",
};

/// The rail's mass per length.
pub const RAIL_MASS: Range = Range {
    field: "rail.mass_per_length",
    input: "track",
    min: 10.0,
    max: 150.0,
    text: "10 to 150 kg/m",
    why: "rails weigh 30 to 75 kg/m",
};

/// The rail's second moments of area and torsion constant.
pub const RAIL_SECOND_MOMENT: Range = Range {
    field: "rail.i_vertical_bending, rail.i_lateral_bending, rail.torsion_constant",
    input: "track",
    min: 1e-8,
    max: 1e-4,
    text: "1 to 10000 cm⁴",
    why: "60E1: 3038, 512 and 175 cm⁴; a 75 kg/m rail about 4500 cm⁴ vertically",
};

/// The rail's shear coefficients (Timoshenko).
pub const SHEAR_COEFFICIENT: Range = Range {
    field: "rail.shear_coefficient_*",
    input: "track",
    min: 1e-3,
    max: 1.0,
    text: "0.001 to 1",
    why: "the shear area over the area: about 0.4 vertically and 0.5 laterally for a rail",
};

/// The rail's section moduli.
pub const SECTION_MODULUS: Range = Range {
    field: "rail.foot_section_modulus, rail.foot_edge_section_modulus",
    input: "track",
    min: 1e-6,
    max: 5e-3,
    text: "1 to 5000 cm³",
    why: "60E1: 375 cm³ at the foot for vertical bending, 68 cm³ at the foot edge for lateral bending",
};

/// The height of the rail top over the rail's neutral axis.
pub const HEAD_HEIGHT: Range = Range {
    field: "rail.head_height",
    input: "track",
    min: 0.01,
    max: 0.3,
    text: "10 to 300 mm",
    why: "rails are 100 to 200 mm high (60E1: 91 mm from the neutral axis to the top)",
};

/// The rail pad's translational stiffnesses.
pub const PAD_STIFFNESS: Range = Range {
    field: "pad.vertical.stiffness, pad.lateral.stiffness",
    input: "track",
    min: 1e6,
    max: 1e10,
    text: "1 to 10000 kN/mm",
    why: "soft pads are 20 to 60 kN/mm, stiff ones 500 to 1000 kN/mm",
};

/// The rail pad's translational dampings.
pub const PAD_DAMPING: Range = Range {
    field: "pad.vertical.damping, pad.lateral.damping",
    input: "track",
    min: 0.0,
    max: 1e7,
    text: "0 to 10000 kNs/m",
    why: "measured pad dampings are tens to a few hundred kNs/m",
};

/// The rail pad's rotational stiffnesses.
pub const PAD_ROTATIONAL_STIFFNESS: Range = Range {
    field: "pad.roll.stiffness, pad.rotation_*.stiffness",
    input: "track",
    min: 0.0,
    max: 1e9,
    text: "0 to 1e6 kN m/rad (the roll stiffness above 0)",
    why: "a fastening's rotational stiffness is a few hundred kN m/rad; the roll spring holds the rail upright",
};

/// The rail pad's rotational dampings.
pub const PAD_ROTATIONAL_DAMPING: Range = Range {
    field: "pad.roll.damping, pad.rotation_*.damping",
    input: "track",
    min: 0.0,
    max: 1e6,
    text: "0 to 1e6 N m s/rad",
    why: "the seed's are 110 to 392 N m s/rad",
};

/// The sleeper's mass.
pub const SLEEPER_MASS: Range = Range {
    field: "sleeper.mass",
    input: "track",
    min: 10.0,
    max: 1000.0,
    text: "10 to 1000 kg",
    why: "timber sleepers are 70 to 100 kg, concrete ones 200 to 400 kg",
};

/// The sleeper's roll inertia.
pub const SLEEPER_ROLL_INERTIA: Range = Range {
    field: "sleeper.roll_inertia",
    input: "track",
    min: 1.0,
    max: 1000.0,
    text: "1 to 1000 kg m²",
    why: "a 2.6 m, 300 kg concrete sleeper is about 170 kg m² (m L²/12); the seed's 127.7",
};

/// The sleeper spacing.
pub const SLEEPER_SPACING: Range = Range {
    field: "sleeper.spacing",
    input: "track, check/layouts --spacing",
    min: 0.3,
    max: 1.5,
    text: "0.3 to 1.5 m",
    why: "main-line sleepers are 0.6 to 0.75 m apart",
};

/// Half the distance between a sleeper's rail seats.
pub const RAIL_SEAT_HALF_DISTANCE: Range = Range {
    field: "sleeper.rail_seat_half_distance",
    input: "track",
    min: 0.5,
    max: 1.0,
    text: "0.5 to 1 m",
    why: "half the rail-centre distance: 0.75 m on standard gauge",
};

/// The vertical ballast stiffness classes and default.
pub const BALLAST_STIFFNESS: Range = Range {
    field: "ballast.vertical.classes[].stiffness, ballast.vertical.default_stiffness",
    input: "track",
    min: super::BALLAST_STIFFNESS.min,
    max: super::BALLAST_STIFFNESS.max,
    text: super::BALLAST_STIFFNESS.text,
    why: "as a case's ballast_stiffness",
};

/// The vertical ballast damping of a stiffness class.
pub const BALLAST_DAMPING: Range = Range {
    field: "ballast.vertical.classes[].damping",
    input: "track",
    min: 1e3,
    max: 1e7,
    text: "1 to 10000 kNs/m",
    why: "the seed's classes are 91 to 165 kNs/m per sleeper end",
};

/// The seed's damping ratio of the ballast between classes.
pub const BALLAST_DAMPING_RATIO: Range = Range {
    field: "ballast.vertical.damping_ratio",
    input: "track",
    min: 1e-3,
    max: 2.0,
    text: "0.001 to 2",
    why: "the seed's classes give about 0.6",
};

/// The gap over which a closing void's damping builds up.
pub const BALLAST_DAMPING_ONSET: Range = Range {
    field: "ballast.vertical.damping_onset",
    input: "track",
    min: 1e-6,
    max: 1e-3,
    text: "0.001 to 1 mm",
    why: "a smooth onset of contact damping, short against the gaps of a void (mm)",
};

/// The lateral ballast stiffness per sleeper end.
pub const LATERAL_BALLAST_STIFFNESS: Range = Range {
    field: "ballast.lateral.stiffness",
    input: "track",
    min: 1e5,
    max: 1e9,
    text: "0.1 to 1000 kN/mm",
    why: "single-sleeper push tests give tens of kN/mm per sleeper end",
};

/// The lateral ballast damping per sleeper end.
pub const LATERAL_BALLAST_DAMPING: Range = Range {
    field: "ballast.lateral.damping",
    input: "track",
    min: 0.0,
    max: 1e7,
    text: "0 to 10000 kNs/m",
    why: "the seed's is 40 kNs/m",
};

/// The share of its lateral stiffness a voided sleeper end keeps.
pub const VOIDED_FRACTION: Range = Range {
    field: "ballast.lateral.voided_fraction",
    input: "track",
    min: 0.0,
    max: 1.0,
    text: "0 to 1",
    why: "a fraction: a voided end keeps its crib and shoulder resistance (0.38 in the shipped track)",
};

/// The track's default number of sleepers of the flexible section.
pub const SLEEPERS: Range = Range {
    field: "flexible.sleepers",
    input: "track",
    min: 3.0,
    max: 2000.0,
    text: "3 to 2000",
    why: "the track model needs 3; a case's own `sleepers` (5 to 2000) sets the monitored zone; 2000 is 1.3 km",
};

/// The track's default number of rail elements per sleeper bay.
pub const ELEMENTS_PER_BAY: Range = Range {
    field: "flexible.elements_per_bay",
    input: "track",
    min: super::ELEMENTS_PER_BAY.min,
    max: super::ELEMENTS_PER_BAY.max,
    text: super::ELEMENTS_PER_BAY.text,
    why: "as a case's elements_per_bay",
};

/// The track file's ranges, in the order of the README's table.
pub const ALL: &[Range] = &[
    YOUNG_MODULUS,
    POISSON,
    RAIL_AREA,
    RAIL_MASS,
    RAIL_SECOND_MOMENT,
    SHEAR_COEFFICIENT,
    SECTION_MODULUS,
    HEAD_HEIGHT,
    super::INCLINATION,
    PAD_STIFFNESS,
    PAD_DAMPING,
    PAD_ROTATIONAL_STIFFNESS,
    PAD_ROTATIONAL_DAMPING,
    SLEEPER_MASS,
    SLEEPER_ROLL_INERTIA,
    SLEEPER_SPACING,
    RAIL_SEAT_HALF_DISTANCE,
    BALLAST_STIFFNESS,
    BALLAST_DAMPING,
    BALLAST_DAMPING_RATIO,
    BALLAST_DAMPING_ONSET,
    LATERAL_BALLAST_STIFFNESS,
    LATERAL_BALLAST_DAMPING,
    VOIDED_FRACTION,
    SLEEPERS,
    ELEMENTS_PER_BAY,
];
