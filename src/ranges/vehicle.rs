//! The ranges of the vehicle file's numeric fields (`scenarios/vehicles/`,
//! read by `crate::vehicle`). Coordinates are in the vehicle frame: x
//! forward, y right, z down, origin on the track centre line at rail top
//! under the vehicle's centre.

use super::Range;

/// The vehicle's maximum operating speed.
pub const MAX_SPEED: Range = Range {
    field: "max_speed",
    input: "vehicle",
    min: 1.0,
    max: 150.0,
    text: "1 to 150 m/s (3.6 to 540 km/h)",
    why: "as a case's speed: above zero and below the fastest trains in service",
};

/// The mass of a rigid body (carbody, bogie frame).
pub const BODY_MASS: Range = Range {
    field: "bodies[].mass",
    input: "vehicle",
    min: 1.0,
    max: 3e5,
    text: "1 kg to 300 t",
    why: "a bogie frame is a few tonnes, the heaviest carbodies about 120 t",
};

/// The inertias of a rigid body.
pub const BODY_INERTIA: Range = Range {
    field: "bodies[].inertia.*",
    input: "vehicle",
    min: 1e-2,
    max: 1e8,
    text: "0.01 to 1e8 kg m²",
    why: "a 30 m, 100 t carbody's yaw inertia is about 7.5e6 kg m² (m L²/12); a bogie frame's a few thousand",
};

/// The x coordinates of the vehicle file.
pub const X: Range = Range {
    field: "bodies[].cog[0], wheelsets[].x, elements[].at[].point[0], elements[].at[].point_second[0]",
    input: "vehicle",
    min: -50.0,
    max: 50.0,
    text: "-50 to 50 m",
    why: "the longest vehicles are about 30 m; x is from the vehicle's centre",
};

/// The y coordinates of the vehicle file.
pub const Y: Range = Range {
    field: "bodies[].cog[1], elements[].at[].point[1], elements[].at[].point_second[1]",
    input: "vehicle",
    min: -2.0,
    max: 2.0,
    text: "-2 to 2 m",
    why: "the widest loading gauges are about 3.4 m (±1.7 m)",
};

/// The z coordinates of the vehicle file (down from rail top).
pub const Z: Range = Range {
    field: "bodies[].cog[2], elements[].at[].point[2], elements[].at[].point_second[2]",
    input: "vehicle",
    min: -6.0,
    max: 0.2,
    text: "-6 to 0.2 m (z down: 6 m above rail top to 0.2 m below)",
    why: "the tallest vehicles are about 5 m high; no part of a vehicle is far below rail top",
};

/// The mass of a wheelset.
pub const WHEELSET_MASS: Range = Range {
    field: "wheelsets[].mass",
    input: "vehicle",
    min: 100.0,
    max: 1e4,
    text: "100 kg to 10 t",
    why: "a wheelset is 1 to 3 t, with an axle-hung motor up to about 5 t",
};

/// The inertias of a wheelset.
pub const WHEELSET_INERTIA: Range = Range {
    field: "wheelsets[].inertia.*",
    input: "vehicle",
    min: 1.0,
    max: 1e5,
    text: "1 to 1e5 kg m²",
    why: "a wheelset's roll and yaw inertias are about 1000 to 2000 kg m², its spin inertia 100 to 300",
};

/// The rolling radius of a wheel.
pub const WHEEL_RADIUS: Range = Range {
    field: "wheelsets[].wheel_radius",
    input: "vehicle",
    min: 0.1,
    max: 1.0,
    text: "0.1 to 1 m",
    why: "wheels are 0.6 to 1.25 m in diameter (small-wheeled freight and Talgo cars down to about 0.4 m)",
};

/// Half the lateral distance between a wheelset's nominal contact points.
pub const CONTACT_HALF_SPACING: Range = Range {
    field: "wheelsets[].contact_half_spacing",
    input: "vehicle",
    min: 0.3,
    max: 1.0,
    text: "0.3 to 1 m",
    why: "0.75 m on standard gauge, 0.33 m on 600 mm gauge, 0.86 m on 1676 mm",
};

/// The stiffness of a suspension element.
pub const STIFFNESS: Range = Range {
    field: "elements[].stiffness",
    input: "vehicle",
    min: 1.0,
    max: 1e10,
    text: "1 to 1e10 N/m (N m/rad for a rotational_spring)",
    why: "suspension springs are 0.1 to 30 MN/m, yaw stiffnesses tens of MN m/rad; below 1 it holds nothing, above 1e10 it is stiffer than the wheel-rail contact (about 1e9 N/m)",
};

/// The damping of a suspension element.
pub const DAMPING: Range = Range {
    field: "elements[].damping, elements[].damping_after_blow_off",
    input: "vehicle",
    min: 0.0,
    max: 1e8,
    text: "0 to 1e8 Ns/m (N m s/rad for rotational elements; > 0 for a damper; after blow-off at most the damping)",
    why: "vertical dampers are a few tens of kNs/m, yaw dampers a few hundred; beyond 1e8 a damper is a rigid link at the time steps used",
};

/// The clearance of a bump stop.
pub const CLEARANCE: Range = Range {
    field: "elements[].clearance",
    input: "vehicle",
    min: 0.0,
    max: 0.2,
    text: "0 to 200 mm",
    why: "bump stops engage after a few mm to a few tens of mm",
};

/// The force at which a damper blows off.
pub const BLOW_OFF_FORCE: Range = Range {
    field: "elements[].blow_off_force",
    input: "vehicle",
    min: 1.0,
    max: 1e6,
    text: "1 N to 1 MN",
    why: "dampers blow off at a few kN to a few tens of kN",
};

/// The vehicle file's ranges, in the order of the README's table.
pub const ALL: &[Range] = &[
    MAX_SPEED,
    BODY_MASS,
    BODY_INERTIA,
    X,
    Y,
    Z,
    WHEELSET_MASS,
    WHEELSET_INERTIA,
    WHEEL_RADIUS,
    CONTACT_HALF_SPACING,
    STIFFNESS,
    DAMPING,
    CLEARANCE,
    BLOW_OFF_FORCE,
];
