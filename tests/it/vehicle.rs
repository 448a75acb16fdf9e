//! The vehicle model against physics: conservation of weight, symmetry,
//! closed-form frequencies, rigid-body modes, the seed's Table 1 stiffnesses
//! recovered from the assembled class 91, independent static solutions of
//! statically (in)determinate vehicles, element laws, and error messages.

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use voidtrack::frame::{GRAVITY, Rail};
use voidtrack::vehicle::{DofKind, ElementKind, Mode, Part, Vehicle, VehicleError, VehicleSystem};

const SHIPPED: [&str; 3] = ["class91", "manchester-coach", "single-wheelset"];

fn class91(mode: Mode) -> (Vehicle, VehicleSystem) {
    let v = Vehicle::resolve("class91").unwrap();
    let s = v.assemble(mode).unwrap();
    (v, s)
}

fn idx(s: &VehicleSystem, name: &str) -> usize {
    s.dof_index(name).unwrap_or_else(|| panic!("no DOF {name}"))
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-30)
}

/// The frequency of DOF `name` alone (every other DOF held), Hz.
fn single_dof_frequency(s: &VehicleSystem, name: &str) -> f64 {
    let i = idx(s, name);
    let held: Vec<usize> = (0..s.n_dof).filter(|&j| j != i).collect();
    let modes = s.natural_modes(&held);
    assert_eq!(modes.len(), 1);
    modes[0].frequency_hz
}

fn hz(k: f64, m: f64) -> f64 {
    (k / m).sqrt() / (2.0 * std::f64::consts::PI)
}

fn assert_symmetric(m: &DMatrix<f64>, what: &str) {
    let scale = m.amax().max(1e-30);
    let asym = (m - m.transpose()).amax();
    assert!(
        asym <= 1e-12 * scale,
        "{what}: asymmetry {asym:e} of {scale:e}"
    );
}

#[test]
fn shipped_vehicles_assemble_in_both_modes_with_symmetric_matrices() {
    for name in SHIPPED {
        let v = Vehicle::resolve(name).unwrap();
        for mode in Mode::BOTH {
            let s = v.assemble(mode).unwrap();
            let what = format!("{name} {mode}");
            assert_symmetric(&s.mass, &format!("{what} M"));
            assert_symmetric(&s.stiffness, &format!("{what} K"));
            assert_symmetric(&s.geometric_stiffness, &format!("{what} K_g"));
            assert_symmetric(&s.damping, &format!("{what} C"));
            // M diagonal and positive; C positive semi-definite
            for i in 0..s.n_dof {
                assert!(s.mass[(i, i)] > 0.0);
                for j in 0..s.n_dof {
                    if i != j {
                        assert_eq!(s.mass[(i, j)], 0.0);
                    }
                }
            }
            let c = SymmetricEigen::new(s.damping.clone()).eigenvalues;
            assert!(c.min() > -1e-9 * c.max(), "{what}: C not PSD");
            // the mode's DOF set
            let body_dofs = if mode == Mode::Vertical { 3 } else { 5 };
            let ws_dofs = if mode == Mode::Vertical { 2 } else { 4 };
            let expected: usize = v
                .bodies
                .iter()
                .map(|b| {
                    b.dofs
                        .iter()
                        .filter(|k| k.in_mode(mode))
                        .count()
                        .min(body_dofs)
                })
                .sum::<usize>()
                + ws_dofs * v.wheelsets.len();
            assert_eq!(s.n_dof, expected, "{what}");
            assert_eq!(s.dofs.len(), s.n_dof);
        }
    }
    let (_, v) = class91(Mode::Vertical);
    let (_, f) = class91(Mode::Full);
    assert_eq!((v.n_dof, f.n_dof), (17, 31));
}

#[test]
fn static_wheel_loads_sum_to_the_weight_and_left_equals_right() {
    for name in SHIPPED {
        let v = Vehicle::resolve(name).unwrap();
        for mode in Mode::BOTH {
            let s = v.assemble(mode).unwrap();
            let total: f64 = s.static_wheel_loads.iter().map(|q| q[0] + q[1]).sum();
            assert!(
                close(total, v.total_weight(), 1e-12),
                "{name} {mode}: {total} vs {}",
                v.total_weight()
            );
            for q in &s.static_wheel_loads {
                assert!(close(q[0], q[1], 1e-9), "{name} {mode}: {q:?}");
            }
        }
    }
    // class 91: four equal axle loads of 215 kN (seed Table 1); the carbody
    // mass 67 066 kg is rounded from 67 065.7 kg, hence 1e-5.
    let (_, s) = class91(Mode::Vertical);
    for q in &s.static_wheel_loads {
        assert!(close(q[0] + q[1], 215e3, 1e-5), "{q:?}");
    }
}

#[test]
fn single_wheelset_benchmark_arithmetic_and_two_independent_rails() {
    let v = Vehicle::resolve("single-wheelset").unwrap();
    let s = v.assemble(Mode::Vertical).unwrap();
    // (2900 + 19 020)·9.81/2 = 107 517.6 N, the 107.5 kN of issue 5
    let expected = (2900.0 + 19020.0) * GRAVITY / 2.0;
    assert!(close(expected, 107.5e3, 2e-4));
    assert_eq!(s.static_wheel_loads.len(), 1);
    for q in s.static_wheel_loads[0] {
        assert!(close(q, expected, 1e-12), "{q} vs {expected}");
    }
    // primary 5.2 MN/m and 20 kNs/m in total
    let z = idx(&s, "sprung-mass.z");
    let zw = idx(&s, "wheelset.z");
    assert!(close(s.stiffness[(z, z)], 5.2e6, 1e-12));
    assert!(close(-s.stiffness[(z, zw)], 5.2e6, 1e-12));
    assert!(close(s.damping[(z, z)], 20e3, 1e-12));
    // bounce on the primary with the wheelset held: sqrt(k/m)
    let f = hz(5.2e6, 19020.0);
    let modes = s.natural_modes(&s.wheelset_dof_indices());
    assert_eq!(modes.len(), 2);
    for m in &modes {
        // roll has the same frequency: each side is a 9510 kg mass on 2.6 MN/m
        assert!(close(m.frequency_hz, f, 1e-9), "{} vs {f}", m.frequency_hz);
    }
    // In per-rail coordinates (z ∓ h·φ) M, K and C have no left-right terms.
    let h = 0.75;
    let (r, rw) = (idx(&s, "sprung-mass.roll"), idx(&s, "wheelset.roll"));
    // columns: sprung left, sprung right, wheel left, wheel right -> q
    let mut t = DMatrix::zeros(s.n_dof, 4);
    for (col, (zi, ri)) in [(z, r), (z, r), (zw, rw), (zw, rw)].iter().enumerate() {
        let side = if col % 2 == 0 { -1.0 } else { 1.0 };
        t[(*zi, col)] = 0.5;
        t[(*ri, col)] = side * 0.5 / h;
    }
    for (mat, what) in [(&s.mass, "M"), (&s.stiffness, "K"), (&s.damping, "C")] {
        let m = t.transpose() * mat * &t;
        for (a, b) in [(0, 1), (0, 3), (1, 2), (2, 3)] {
            assert!(
                m[(a, b)].abs() <= 1e-9 * m.amax(),
                "{what}: left-right coupling {}",
                m[(a, b)]
            );
        }
    }
}

#[test]
fn class91_recovers_seed_table_1_stiffnesses() {
    let (v, s) = class91(Mode::Full);
    let k = s.elastic_stiffness();
    for (w, ws) in s.wheelsets.iter().enumerate() {
        let yaw = ws.yaw.unwrap();
        // primary yaw stiffness per axle, 22 MNm/rad
        assert!(
            close(k[(yaw, yaw)], 22e6, 1e-12),
            "{}: {}",
            ws.name,
            k[(yaw, yaw)]
        );
        // primary vertical stiffness per axle, 5.2 MN/m
        assert!(close(k[(ws.z, ws.z)], 5.2e6, 1e-12), "{}", ws.name);
        // a yaw of the bogie carrying its wheelsets rigidly strains no primary element
        let bogie = if w < 2 { "bogie-1" } else { "bogie-2" };
        let b = v.bodies.iter().find(|b| b.name == bogie).unwrap();
        let mut q = DVector::zeros(s.n_dof);
        let psi = 1e-3;
        q[idx(&s, &format!("{bogie}.yaw"))] = psi;
        q[idx(&s, &format!("{bogie}.y"))] = psi * b.cog.x;
        for other in &s.wheelsets[(w / 2) * 2..(w / 2) * 2 + 2] {
            q[other.yaw.unwrap()] = psi;
            q[other.y.unwrap()] = psi * other.x;
        }
        for e in s.elements.iter().filter(|e| e.name.starts_with("primary")) {
            if e.name.contains(&format!("/{})", ws.name))
                || e.name.contains(&format!("/{},", ws.name))
            {
                assert!(e.project(&q).abs() < 1e-15, "{}", e.name);
            }
        }
    }
    // secondary vertical stiffness per bogie, 2.3 MN/m: the carbody–bogie coupling
    for bogie in ["bogie-1", "bogie-2"] {
        let kc = k[(idx(&s, "carbody.z"), idx(&s, &format!("{bogie}.z")))];
        assert!(close(-kc, 2.3e6, 1e-12), "{bogie}: {kc}");
    }
}

#[test]
fn carbody_and_bogie_frequencies_match_closed_forms() {
    let (v, s) = class91(Mode::Vertical);
    let body = |n: &str| v.bodies.iter().find(|b| b.name == n).unwrap().clone();
    let (c, b) = (body("carbody"), body("bogie-1"));
    let w_c = c.mass * GRAVITY;
    // Carbody on the secondary (bogies held): 2 bogies × 2.3 MN/m at ±5.25 m,
    // springs at ±1.0 m, their top seats h = 0.4 m below the CoG, so the
    // gravity stiffness is −W·h in pitch and roll.
    let h = -1.2 - c.cog.z;
    assert!(close(h, 0.4, 1e-12));
    let k_bounce = 2.0 * 2.3e6;
    let k_pitch = 2.0 * 2.3e6 * 5.25 * 5.25 - w_c * h;
    let k_roll = 4.0 * 1.15e6 * 1.0 * 1.0 - w_c * h;
    // Bogie between primary and secondary (carbody and wheelsets held):
    // bounce 4 × 2.6 + 2.3 MN/m; pitch 4 × 2.6 MN/m × 1.675² less the
    // gravity stiffness of the carbody's load on the two flexicoil seats,
    // 0.25 m above the frame's CoG (each carries W_c/4); the primary seats
    // are at the frame's CoG height and add none.
    let n_s = w_c / 4.0;
    let above = -0.85 - b.cog.z; // −0.25
    let k_b_bounce = 4.0 * 2.6e6 + 2.3e6;
    let k_b_pitch = 4.0 * 2.6e6 * 1.675 * 1.675 + 2.0 * n_s * above;
    let k_b_roll = 4.0 * 2.6e6 * 1.0 + 2.0 * 1.15e6 * 1.0 + 2.0 * n_s * above;
    for (dof, k, inertia) in [
        ("carbody.z", k_bounce, c.mass),
        ("carbody.pitch", k_pitch, c.pitch_inertia),
        ("carbody.roll", k_roll, c.roll_inertia),
        ("bogie-1.z", k_b_bounce, b.mass),
        ("bogie-1.pitch", k_b_pitch, b.pitch_inertia),
        ("bogie-1.roll", k_b_roll, b.roll_inertia),
    ] {
        let f = single_dof_frequency(&s, dof);
        assert!(
            close(f, hz(k, inertia), 1e-12),
            "{dof}: {f} vs {}",
            hz(k, inertia)
        );
    }
    // and the gravity stiffness is the part that the elastic matrix lacks
    let i = idx(&s, "carbody.pitch");
    assert!(close(s.geometric_stiffness[(i, i)], -w_c * h, 1e-12));
}

#[test]
fn carbody_bounce_on_primary_and_secondary_in_series() {
    // With the wheelsets held and the bogies free, the carbody's lowest
    // bounce mode approaches the series stiffness of secondary and primary
    // when the bogies are light: compare the 2-DOF closed form of a carbody
    // on k_s over a bogie pair on k_p.
    let (_, s) = class91(Mode::Vertical);
    let modes = s.natural_modes(&s.wheelset_dof_indices());
    let bounce = modes
        .iter()
        .find(|m| m.dominant_dof == "carbody.z")
        .unwrap();
    // 2-DOF chain: carbody m1 on ks = 4.6 MN/m over bogies m2 = 9000 kg on kp = 20.8 MN/m
    let (m1, m2, ks, kp): (f64, f64, f64, f64) = (67066.0, 9000.0, 4.6e6, 20.8e6);
    let a = m1 * m2;
    let b = -(m1 * (ks + kp) + m2 * ks);
    let c = ks * kp;
    let w2 = (-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
    let f = w2.sqrt() / (2.0 * std::f64::consts::PI);
    assert!(
        close(bounce.frequency_hz, f, 1e-9),
        "{} vs {f}",
        bounce.frequency_hz
    );
}

/// The rigid-body motions of the whole vehicle (wheelsets free) that the
/// DOFs can represent: bounce, pitch and roll (Vertical); lateral, bounce,
/// roll and yaw (Full: a rigid pitch needs longitudinal translations,
/// which the model does not have, so a carbody pitch with counter-pitching
/// bogies stands in for it); plus, in Vertical mode, each bogie pitching
/// with its wheelsets.
fn rigid_motions(v: &Vehicle, s: &VehicleSystem) -> Vec<(DVector<f64>, bool)> {
    let cog = |p: Part| v.part_cog(p);
    let mut out = Vec::new();
    let mut extra = Vec::new();
    let mut motion = |f: &dyn Fn(DofKind, nalgebra::Vector3<f64>) -> f64| {
        let mut q = DVector::zeros(s.n_dof);
        for (i, d) in s.dofs.iter().enumerate() {
            q[i] = f(d.kind, cog(d.part));
        }
        out.push((q, true));
    };
    // translations
    motion(&|k, _| if k == DofKind::Vertical { 1.0 } else { 0.0 });
    if s.mode == Mode::Full {
        motion(&|k, _| if k == DofKind::Lateral { 1.0 } else { 0.0 });
    }
    // roll about the x axis: u = φ x̂ × c = (0, −φ c_z, φ c_y)
    motion(&|k, c| match k {
        DofKind::Roll => 1.0,
        DofKind::Lateral => -c.z,
        DofKind::Vertical => c.y,
        _ => 0.0,
    });
    if s.mode == Mode::Vertical {
        // pitch about the y axis: u_z = −θ c_x (u_x = θ c_z is not a DOF and no x element acts)
        motion(&|k, c| match k {
            DofKind::Pitch => 1.0,
            DofKind::Vertical => -c.x,
            _ => 0.0,
        });
        // Each bogie pitching with its two wheelsets about its own centre:
        // the lumped secondary sits at the bogie centre (no pitch arm) and
        // the primary moves rigidly, so with the wheelsets off the track
        // nothing restrains it. (In Full mode the secondary shear springs,
        // 0.4 m above the frame's CoG, do.)
        for (b, body) in v
            .bodies
            .iter()
            .enumerate()
            .filter(|(_, b)| b.name.starts_with("bogie"))
        {
            let xb = body.cog.x;
            let mut q = DVector::zeros(s.n_dof);
            for (i, d) in s.dofs.iter().enumerate() {
                let mine = match d.part {
                    Part::Body(j) => j == b,
                    Part::Wheelset(w) => (v.wheelsets[w].x - xb).abs() < 2.0,
                };
                if mine {
                    q[i] = match d.kind {
                        DofKind::Pitch => 1.0,
                        DofKind::Vertical => -(cog(d.part).x - xb),
                        _ => 0.0,
                    };
                }
            }
            extra.push((q, true));
        }
    } else {
        // The model's stand-in for a rigid pitch (which needs longitudinal
        // translations): the carbody pitches about its CoG and each bogie
        // counter-pitches so that the point where the secondary shear
        // springs act (height P_z) does not move longitudinally on either
        // body: θ_b = θ_c (P_z − c_z)/(P_z − b_z); the wheelsets follow their
        // bogie; the primary horizontal springs act at the frames' CoG height.
        let carbody = &v.bodies[0];
        let shear = v
            .elements
            .iter()
            .find(|e| e.definition == "secondary longitudinal")
            .unwrap();
        let pz = shear.point_first.z;
        let mut q = DVector::zeros(s.n_dof);
        q[s.dof_index("carbody.pitch").unwrap()] = 1.0;
        for body in v.bodies.iter().filter(|b| b.name.starts_with("bogie")) {
            let zb = -(body.cog.x - carbody.cog.x);
            let theta_b = (pz - carbody.cog.z) / (pz - body.cog.z);
            q[s.dof_index(&format!("{}.z", body.name)).unwrap()] = zb;
            q[s.dof_index(&format!("{}.pitch", body.name)).unwrap()] = theta_b;
            for w in v
                .wheelsets
                .iter()
                .filter(|w| (w.x - body.cog.x).abs() < 2.0)
            {
                q[s.dof_index(&format!("{}.z", w.name)).unwrap()] =
                    zb - theta_b * (w.x - body.cog.x);
            }
        }
        extra.push((q, false));
        // yaw about the z axis: u = ψ ẑ × c = (−ψ c_y, ψ c_x, 0)
        motion(&|k, c| match k {
            DofKind::Yaw => 1.0,
            DofKind::Lateral => c.x,
            _ => 0.0,
        });
    }
    out.extend(extra);
    out
}

#[test]
fn rigid_body_modes_with_the_wheelsets_free() {
    for name in ["class91", "manchester-coach"] {
        let v = Vehicle::resolve(name).unwrap();
        // Vertical: bounce, pitch, roll + one bogie pitch per bogie;
        // Full: lateral, bounce, roll, yaw + the pitch stand-in
        for (mode, expected) in [(Mode::Vertical, 5), (Mode::Full, 5)] {
            let s = v.assemble(mode).unwrap();
            let k = s.elastic_stiffness();
            // each rigid motion strains no element
            let motions = rigid_motions(&v, &s);
            assert_eq!(motions.len(), expected);
            for (q, rigid) in &motions {
                // not a trivially zero vector
                assert!(q.amax() >= 1.0);
                let r = &k * q;
                assert!(
                    r.amax() <= 1e-9 * k.amax(),
                    "{name} {mode}: K·q = {}",
                    r.amax()
                );
                if *rigid {
                    // a true rigid motion works no damper either
                    let dr = &s.damping * q;
                    assert!(dr.amax() <= 1e-9 * s.damping.amax());
                }
            }
            // they are independent ...
            let basis =
                DMatrix::from_columns(&motions.iter().map(|(q, _)| q.clone()).collect::<Vec<_>>());
            let sv = basis.singular_values();
            assert!(
                sv.min() > 1e-6 * sv.max(),
                "{name} {mode}: dependent rigid motions"
            );
            // ... and there are no other zero-frequency modes
            let m_inv_sqrt = DMatrix::from_diagonal(&s.mass.diagonal().map(|m| 1.0 / m.sqrt()));
            let a = &m_inv_sqrt * &k * &m_inv_sqrt;
            let eig = SymmetricEigen::new(0.5 * (&a + a.transpose())).eigenvalues;
            let zero = eig.iter().filter(|&&l| l.abs() < 1e-8 * eig.amax()).count();
            assert_eq!(zero, expected, "{name} {mode}: eigenvalues {eig:?}");
        }
    }
}

#[test]
fn vertical_mode_is_full_mode_without_the_horizontal_elements() {
    for name in SHIPPED {
        let v = Vehicle::resolve(name).unwrap();
        let vert = v.assemble(Mode::Vertical).unwrap();
        let mut only_vertical = v.clone();
        only_vertical
            .elements
            .retain(|e| e.active_in(Mode::Vertical));
        let Ok(full) = only_vertical.assemble(Mode::Full) else {
            // without lateral elements the bodies' lateral DOFs are free in Full mode
            continue;
        };
        let rows: Vec<usize> = vert
            .dofs
            .iter()
            .map(|d| full.dof_index(&d.name).unwrap())
            .collect();
        let sub = |m: &DMatrix<f64>| m.select_rows(&rows).select_columns(&rows);
        assert_eq!(sub(&full.mass), vert.mass);
        assert!((sub(&full.stiffness) - &vert.stiffness).amax() <= 1e-9 * vert.stiffness.amax());
        assert!((sub(&full.damping) - &vert.damping).amax() <= 1e-9 * vert.damping.amax().max(1.0));
        let full_loads = v.assemble(Mode::Full).unwrap().static_wheel_loads;
        for (a, b) in full_loads.iter().zip(&vert.static_wheel_loads) {
            assert!(close(a[0], b[0], 1e-9) && close(a[1], b[1], 1e-9));
        }
    }
}

#[test]
fn standstill_is_an_equilibrium() {
    // G − Σ N_e d_e − static_contact_load = 0 on every DOF (bodies: the
    // static solve; wheelsets: the reactions), and the contact load is
    // Σ_w b_w Q_w for these laterally symmetric vehicles.
    for name in SHIPPED {
        let v = Vehicle::resolve(name).unwrap();
        for mode in Mode::BOTH {
            let s = v.assemble(mode).unwrap();
            let mut r = s.gravity_load.clone() - &s.static_contact_load;
            for e in &s.elements {
                r -= e.static_force * e.direction_vector(s.n_dof);
            }
            assert!(
                r.amax() <= 1e-9 * s.gravity_load.amax(),
                "{name} {mode}: {}",
                r.amax()
            );
            let mut from_wheels = DVector::zeros(s.n_dof);
            for (w, q) in s.static_wheel_loads.iter().enumerate() {
                from_wheels += s.wheel_vertical_direction(w, Rail::Left) * q[0];
                from_wheels += s.wheel_vertical_direction(w, Rail::Right) * q[1];
            }
            assert!((from_wheels - &s.static_contact_load).amax() <= 1e-9 * s.gravity_load.amax());
            // and nothing nonlinear acts at rest
            let z = DVector::zeros(s.n_dof);
            let mut f = DVector::zeros(s.n_dof);
            let mut kt = DMatrix::zeros(s.n_dof, s.n_dof);
            let mut ct = DMatrix::zeros(s.n_dof, s.n_dof);
            s.add_nonlinear(&z, &z, &mut f, &mut kt, &mut ct);
            assert_eq!(f.amax(), 0.0);
            assert_eq!(kt.amax() + ct.amax(), 0.0);
        }
    }
}

/// A rigid frame directly on wheelsets (no bogies): the wheelset list and the
/// spring stiffness per side of each, the CoG position.
fn frame_on_wheelsets(axles: &[(f64, f64)], cog: [f64; 3]) -> String {
    let mut y = format!(
        "name: frame\ndescription: rigid frame on wheelsets\nbodies:\n  - name: frame\n    mass: 20000 kg\n    \
         inertia: {{roll: 2e4 kg m^2, pitch: 2e5 kg m^2, yaw: 2e5 kg m^2}}\n    cog: [{} m, {} m, {} m]\nwheelsets:\n",
        cog[0], cog[1], cog[2]
    );
    for (i, (x, _)) in axles.iter().enumerate() {
        y += &format!(
            "  - {{name: ws{i}, x: {x} m, mass: 1500 kg, inertia: {{roll: 800 kg m^2, yaw: 800 kg m^2, spin: 100 kg m^2}}, \
             wheel_radius: 0.45 m, contact_half_spacing: 0.75 m}}\n"
        );
    }
    y += "elements:\n";
    for (i, (x, k)) in axles.iter().enumerate() {
        y += &format!(
            "  - {{name: spring{i}, type: spring, axis: z, stiffness: {k} N/m, mirror: true, \
             at: [{{bodies: [frame, ws{i}], point: [{x} m, 1.0 m, -0.8 m], point_second: [{x} m, 1.0 m, -0.45 m]}}]}}\n"
        );
    }
    y
}

#[test]
fn statically_determinate_two_axle_vehicle_obeys_the_lever_rule() {
    // CoG 1.2 m ahead of centre and 0.1 m to the right, axles at ±4 m
    let (xc, yc) = (1.2, 0.1);
    let v = Vehicle::from_yaml(
        &frame_on_wheelsets(&[(4.0, 1e6), (-4.0, 2e6)], [xc, yc, -1.5]),
        "t",
    )
    .unwrap();
    let s = v.assemble(Mode::Vertical).unwrap();
    let w = 20000.0 * GRAVITY;
    let m_w = 1500.0 * GRAVITY;
    // axle loads by the lever rule, independent of the stiffness
    let front = w * (xc + 4.0) / 8.0 + m_w;
    let rear = w * (4.0 - xc) / 8.0 + m_w;
    let axle = |i: usize| s.static_wheel_loads[i][0] + s.static_wheel_loads[i][1];
    assert!(close(axle(0), front, 1e-12), "{} vs {front}", axle(0));
    assert!(close(axle(1), rear, 1e-12));
    // the lateral offset: four supports, three equations: the spring forces'
    // side difference follows the stiffness (rigid frame, uniform roll φ):
    // F_R − F_L = 2 k_i b φ with φ = W y_c / (2 b² Σk), and the wheelset
    // turns it into wheel loads: h (Q_R − Q_L) = b (F_R − F_L).
    let (b, h, sum_k) = (1.0, 0.75, 3e6);
    let phi = w * yc / (2.0 * b * b * sum_k);
    for (i, k) in [(0, 1e6), (1, 2e6)] {
        let df = 2.0 * k * b * phi;
        let dq = s.static_wheel_loads[i][1] - s.static_wheel_loads[i][0];
        assert!(
            close(dq, b * df / h, 1e-12),
            "axle {i}: {dq} vs {}",
            b * df / h
        );
    }
}

#[test]
fn statically_indeterminate_loads_follow_the_stiffness() {
    // three axles under one rigid frame with different springs: the axle
    // loads follow from compatibility (the frame stays straight):
    // δ(x) = z0 − θ x, Σ K δ = W, Σ K δ x = W x_c (K = 2 k per axle).
    let axles = [(4.0, 2e6), (0.0, 3e6), (-4.0, 1.5e6)];
    let xc = 0.7;
    let v = Vehicle::from_yaml(&frame_on_wheelsets(&axles, [xc, 0.0, -1.5]), "t").unwrap();
    let s = v.assemble(Mode::Vertical).unwrap();
    let w = 20000.0 * GRAVITY;
    let (mut s0, mut s1, mut s2) = (0.0, 0.0, 0.0);
    for &(x, k) in &axles {
        let kk = 2.0 * k;
        s0 += kk;
        s1 += kk * x;
        s2 += kk * x * x;
    }
    // [s0 −s1; s1 −s2] [z0; θ] = [W; W x_c]
    let det = -s0 * s2 + s1 * s1;
    let z0 = (w * -s2 - (-s1) * w * xc) / det;
    let theta = (s0 * w * xc - s1 * w) / det;
    for (i, &(x, k)) in axles.iter().enumerate() {
        let load = 2.0 * k * (z0 - theta * x) + 1500.0 * GRAVITY;
        let got = s.static_wheel_loads[i][0] + s.static_wheel_loads[i][1];
        assert!(close(got, load, 1e-10), "axle {i}: {got} vs {load}");
    }
    // a different stiffness split changes the loads: indeterminate indeed
    let v2 = Vehicle::from_yaml(
        &frame_on_wheelsets(&[(4.0, 2e6), (0.0, 1e6), (-4.0, 1.5e6)], [xc, 0.0, -1.5]),
        "t",
    )
    .unwrap();
    let s2 = v2.assemble(Mode::Vertical).unwrap();
    assert!((s2.static_wheel_loads[1][0] - s.static_wheel_loads[1][0]).abs() > 1e3);
}

#[test]
fn gravity_stiffness_of_standing_and_hanging_bodies() {
    // a 10 t body on two vertical springs 2 k at ±b; its CoG h below the
    // seats (hanging, a pendulum) or above them (standing): roll stiffness
    // 2 k b² ± W h.
    let yaml = |seat_z: f64| {
        format!(
            "name: p\ndescription: pendulum\nbodies:\n  - name: body\n    mass: 10000 kg\n    \
             inertia: {{roll: 5000 kg m^2, pitch: 5000 kg m^2, yaw: 5000 kg m^2}}\n    cog: [0 m, 0 m, -1.5 m]\n    dofs: [z, roll]\n\
             wheelsets:\n  - {{name: ws, x: 0 m, mass: 1000 kg, inertia: {{roll: 500 kg m^2, yaw: 500 kg m^2, spin: 50 kg m^2}}, \
             wheel_radius: 0.5 m, contact_half_spacing: 0.75 m}}\n\
             elements:\n  - {{name: s, type: spring, axis: z, stiffness: 1 MN/m, mirror: true, \
             at: [{{bodies: [body, ws], point: [0 m, 0.8 m, {seat_z} m], point_second: [0 m, 0.8 m, -0.5 m]}}]}}\n"
        )
    };
    let w = 10000.0 * GRAVITY;
    for (seat_z, sign) in [(-2.0, 1.0), (-1.0, -1.0)] {
        let v = Vehicle::from_yaml(&yaml(seat_z), "t").unwrap();
        let s = v.assemble(Mode::Vertical).unwrap();
        let h = (seat_z - (-1.5f64)).abs();
        let k = 2.0 * 1e6 * 0.8 * 0.8 + sign * w * h;
        assert!(close(
            single_dof_frequency(&s, "body.roll"),
            hz(k, 5000.0),
            1e-12
        ));
    }
    // a CoG 30 m above rail is outside the documented range
    let e = Vehicle::from_yaml(
        &yaml(-1.5).replace("cog: [0 m, 0 m, -1.5 m]", "cog: [0 m, 0 m, -30 m]"),
        "t",
    )
    .unwrap_err();
    assert!(e.to_string().contains("bodies[0].cog[2]"), "{e}");
    // a body standing too high on soft springs is refused with the reason:
    // 2·0.1 MN/m·(0.8 m)² = 0.128 MN m/rad against w·h = 98.1 kN × 4.5 m
    let v = Vehicle::from_yaml(
        &yaml(-1.5)
            .replace("cog: [0 m, 0 m, -1.5 m]", "cog: [0 m, 0 m, -6 m]")
            .replace("stiffness: 1 MN/m", "stiffness: 0.1 MN/m"),
        "t",
    )
    .unwrap();
    let e = v.assemble(Mode::Vertical).unwrap_err();
    assert!(matches!(e, VehicleError::Model { .. }), "{e}");
    assert!(
        e.to_string().contains("body.roll") && e.to_string().contains("unstable"),
        "{e}"
    );
}

#[test]
fn bump_stop_force_law_and_tangent() {
    let (_, s) = class91(Mode::Full);
    let y = idx(&s, "carbody.y");
    let stops: Vec<_> = s
        .elements
        .iter()
        .filter(|e| e.name.starts_with("secondary lateral bump stop"))
        .collect();
    assert_eq!(stops.len(), 2);
    let n = s.n_dof;
    let eval = |dy: f64| {
        let mut q = DVector::zeros(n);
        q[y] = dy;
        let qd = DVector::zeros(n);
        let mut f = DVector::zeros(n);
        let mut kt = DMatrix::zeros(n, n);
        let mut ct = DMatrix::zeros(n, n);
        s.add_nonlinear(&q, &qd, &mut f, &mut kt, &mut ct);
        (f, kt)
    };
    // inside the 40 mm clearance: nothing
    let (f, kt) = eval(0.039);
    assert_eq!(f.amax(), 0.0);
    assert_eq!(kt.amax(), 0.0);
    // beyond it, both stops (2.5 MN/m each) push the carbody back
    for dy in [0.05, -0.06] {
        let (f, kt) = eval(dy);
        let expected = -2.0 * 2.5e6 * (dy - 0.04f64.copysign(dy));
        assert!(close(f[y], expected, 1e-12), "{} vs {expected}", f[y]);
        assert!(close(kt[(y, y)], 2.0 * 2.5e6, 1e-12));
        // the tangent is −∂f/∂q (central differences over all DOFs)
        let eps = 1e-6;
        for j in 0..n {
            let mut qp = DVector::zeros(n);
            qp[y] = dy;
            let mut qm = qp.clone();
            qp[j] += eps;
            qm[j] -= eps;
            let mut fp = DVector::zeros(n);
            let mut fm = DVector::zeros(n);
            let (mut k1, mut c1) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
            let z = DVector::zeros(n);
            s.add_nonlinear(&qp, &z, &mut fp, &mut k1, &mut c1);
            s.add_nonlinear(&qm, &z, &mut fm, &mut k1, &mut c1);
            let col = -(fp - fm) / (2.0 * eps);
            for i in 0..n {
                assert!(
                    (col[i] - kt[(i, j)]).abs() <= 1e-6 * kt.amax(),
                    "k_t[{i},{j}]"
                );
            }
        }
    }
    // the vertical stops act in compression only (carbody down onto the bogie)
    let z = idx(&s, "carbody.z");
    let mut q = DVector::zeros(n);
    let mut f = DVector::zeros(n);
    let (mut kt, mut ct) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
    q[z] = -0.05; // up: extension
    s.add_nonlinear(&q, &DVector::zeros(n), &mut f, &mut kt, &mut ct);
    assert_eq!(f[z], 0.0);
    q[z] = 0.05; // down: four stops, 10 MN/m each, 10 mm beyond the clearance
    s.add_nonlinear(&q, &DVector::zeros(n), &mut f, &mut kt, &mut ct);
    assert!(close(f[z], -4.0 * 10e6 * 0.01, 1e-12), "{}", f[z]);
}

#[test]
fn yaw_damper_blow_off_law() {
    let (_, s) = class91(Mode::Full);
    let n = s.n_dof;
    let yaw = idx(&s, "carbody.yaw");
    let e = s
        .elements
        .iter()
        .find(|e| e.name == "yaw damper (carbody/bogie-1, right)")
        .unwrap();
    let ElementKind::Damper {
        damping,
        blow_off: Some(b),
    } = e.kind
    else {
        panic!("{:?}", e.kind)
    };
    // a carbody yaw rate gives the damper (at y = 1.35 m) a speed 1.35 ψ'
    let speed = |v: f64| {
        let mut qd = DVector::zeros(n);
        qd[yaw] = -v / 1.35;
        assert!(close(e.project(&qd), v, 1e-12));
        qd
    };
    let z = DVector::zeros(n);
    // below the blow-off speed F_b/c = 0.048 m/s: linear
    let qd = speed(0.03);
    assert!(close(e.force(&z, &qd), damping * 0.03, 1e-12));
    // beyond it: F_b + c₂ (v − F_b/c), and C q' + (−f_nl) give the same force
    let qd = speed(0.1);
    let expected = b.force + b.damping_after * (0.1 - b.force / damping);
    assert!(
        close(e.force(&z, &qd), expected, 1e-12),
        "{} vs {expected}",
        e.force(&z, &qd)
    );
    let (f_nl, _, df_dv) = e.kind.nonlinear_force(0.0, 0.1);
    assert!(close(damping * 0.1 + f_nl, expected, 1e-12));
    assert!(close(damping + df_dv, b.damping_after, 1e-12));
    let (f_nl, _, _) = e.kind.nonlinear_force(0.0, -0.1);
    assert!(close(-damping * 0.1 + f_nl, -expected, 1e-12));
}

#[test]
fn class91_roll_per_lateral_acceleration_is_as_its_file_states() {
    // class91.yaml justifies having no anti-roll bar by the quasi-static
    // carbody roll: 12.9 mrad per m/s² with the wheelsets held.
    let (_, s) = class91(Mode::Full);
    let held = s.wheelset_dof_indices();
    let free: Vec<usize> = (0..s.n_dof).filter(|i| !held.contains(i)).collect();
    let mut f = DVector::zeros(s.n_dof);
    for (i, d) in s.dofs.iter().enumerate() {
        if d.kind == DofKind::Lateral {
            f[i] = s.mass[(i, i)];
        }
    }
    let kb = s.stiffness.select_rows(&free).select_columns(&free);
    let u = kb.cholesky().unwrap().solve(&f.select_rows(&free));
    let roll = u[free
        .iter()
        .position(|&i| i == idx(&s, "carbody.roll"))
        .unwrap()];
    assert!((roll * 1e3 - 12.9).abs() < 0.05, "{} mrad", roll * 1e3);
}

#[test]
fn bad_files_are_refused_with_their_yaml_path() {
    let text = voidtrack::embedded::built_in(voidtrack::embedded::Kind::Vehicle, "class91")
        .unwrap()
        .text;
    let bad = |from: &str, to: &str| {
        assert!(text.contains(from), "{from}");
        match Vehicle::from_yaml(&text.replacen(from, to, 1), "c.yaml").unwrap_err() {
            VehicleError::Config(e) => e,
            e => panic!("{e}"),
        }
    };
    let e = bad("    mass: 67066 kg", "    mass: 67066 kg\n    colour: blue");
    assert_eq!(e.file, "c.yaml");
    assert!(
        e.path.starts_with("bodies[0]") && e.message.contains("colour"),
        "{e}"
    );
    let e = bad("mass: 4500 kg", "mass: -4500 kg");
    assert_eq!(e.path, "bodies[1].mass");
    assert!(e.message.contains("1 kg to 300 t"), "{e}");
    let e = bad("[bogie-1, wheelset-2]", "[bogie-3, wheelset-2]");
    assert_eq!(e.path, "elements[0].at[1].bodies[0]");
    assert!(e.message.contains("unknown body `bogie-3`"), "{e}");
    assert!(
        e.message.contains("carbody, bogie-1, bogie-2, wheelset-1"),
        "{e}"
    );
    let e = bad("stiffness: 2.6 MN/m", "stiffness: 2.6 kNs/m");
    assert_eq!(e.path, "elements[0].stiffness");
    assert!(
        e.message.contains("damping") && e.message.contains("stiffness"),
        "{e}"
    );
    let e = bad("clearance: 40 mm", "clearance: -40 mm");
    assert!(
        e.path.ends_with(".clearance") && e.message.contains("0 to 200 mm"),
        "{e}"
    );
    // the whole message names file, path and what is allowed
    assert!(e.to_string().starts_with("c.yaml: field `elements["), "{e}");

    // a model error: a body with no lateral restraint cannot run in Full mode
    let v = Vehicle::from_yaml(
        &frame_on_wheelsets(&[(4.0, 1e6), (-4.0, 1e6)], [0.0, 0.0, -1.5]),
        "t.yaml",
    )
    .unwrap();
    assert!(v.assemble(Mode::Vertical).is_ok());
    let e = v.assemble(Mode::Full).unwrap_err().to_string();
    assert!(
        e.contains("t.yaml") && e.contains("full mode") && e.contains("frame.y"),
        "{e}"
    );
    assert!(e.contains("not restrained"), "{e}");
    // ... and the summary says so instead of failing
    assert!(
        v.summary()
            .iter()
            .any(|l| l.contains("full mode: not available"))
    );
}

/// Line numbers (1-based) of value lines with a digit but no comment naming
/// where the number comes from.
fn unlabelled_lines(text: &str) -> Vec<usize> {
    const TAGS: [&str; 6] = [
        "seed",
        "derived",
        "assumption",
        "issue 5",
        "Iwnicki 1998",
        "recalled",
    ];
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let t = line.trim_start().trim_start_matches("- ");
        if t.starts_with('#') || t.starts_with('"') || t.is_empty() {
            continue;
        }
        let (code, comment) = t.split_once('#').unwrap_or((t, ""));
        let Some((key, value)) = code.split_once(':') else {
            continue;
        };
        if ["name", "description"].contains(&key.trim()) {
            continue;
        }
        if value.chars().any(|c| c.is_ascii_digit())
            && !TAGS.iter().any(|tag| comment.contains(tag))
        {
            out.push(n + 1);
        }
    }
    out
}

#[test]
fn every_number_in_the_shipped_files_is_labelled() {
    // the check itself
    assert_eq!(
        unlabelled_lines("name: a1\nmass: 5 kg  # seed Table 1\nx: 3 m\ny: 2 m # a guess\n"),
        vec![3, 4]
    );
    for b in voidtrack::embedded::BUILT_IN
        .iter()
        .filter(|b| b.kind == voidtrack::embedded::Kind::Vehicle)
    {
        let bad = unlabelled_lines(b.text);
        assert!(
            bad.is_empty(),
            "{}: unlabelled numbers on lines {bad:?}",
            b.path
        );
    }
}

#[test]
fn summary_names_bodies_dofs_and_loads() {
    let v = Vehicle::resolve("class91").unwrap();
    let text = v.to_string();
    for needle in [
        "carbody 67066 kg",
        "bogie-1 4500 kg",
        "vertical mode: 17 DOFs",
        "full mode: 31 DOFs",
        "wheelset-1 107.50 | 107.50",
        "total 860.00 kN",
    ] {
        assert!(text.contains(needle), "{needle} not in\n{text}");
    }
}
