//! The flexible track model (issue 3) against physics: closed forms,
//! equilibrium, symmetry, convergence, the void law.

use voidtrack::embedded::{Kind, resolve};
use voidtrack::frame::{GRAVITY, Rail};
use voidtrack::track::model::{RailDof, SleeperDof, Subsystem, TrackModel, TrackOptions};
use voidtrack::track::params::TrackParams;
use voidtrack::track::receptance::{
    Direction, Excitation, Position, frequency_grid, peaks, receptance,
};
use voidtrack::track::statics::StaticLoad;

pub fn seed_track() -> TrackParams {
    let src = resolve(Kind::Track, "ballasted-60e1").unwrap();
    TrackParams::from_yaml(&src.text, &src.origin).unwrap()
}

fn both(x: f64, p: f64) -> [StaticLoad; 2] {
    [Rail::Left, Rail::Right].map(|rail| StaticLoad {
        rail,
        x,
        vertical: p,
        lateral: 0.0,
    })
}

/// Continuous Euler-Bernoulli beam on a Winkler foundation (Zimmermann):
/// deflection under a point load, w0 = P β / (2 k), β = (k / 4EI)^(1/4).
fn boef_deflection(p: &TrackParams, kb: f64, load: f64) -> f64 {
    let k = p.foundation_modulus(kb);
    let beta = (k / (4.0 * p.rail.young_modulus.0 * p.rail.i_vertical_bending.0)).powf(0.25);
    load * beta / (2.0 * k)
}

#[test]
fn point_load_matches_beam_on_elastic_foundation() {
    let p = seed_track();
    for kb in [30e6, 60e6, 100e6] {
        let mut o = TrackOptions::defaults(&p);
        o.ballast_stiffness = kb;
        let m = TrackModel::new(&p, &o).unwrap();
        let x = 25.0 * 0.65;
        let sol = m.solve_static(&both(x, 107.5e3), false).unwrap();
        let w = sol.max_rail_deflection();
        let w_boef = boef_deflection(&p, kb, 107.5e3);
        // The discrete supports at 0.65 m (about 0.8 L) make the track a
        // little softer above a sleeper than the smeared foundation.
        let err = w / w_boef - 1.0;
        assert!(
            (0.0..0.06).contains(&err),
            "kb {kb}: FE {w:.4e} BOEF {w_boef:.4e} ({:.2} %)",
            100.0 * err
        );
        // Equilibrium: the ballast carries the loads exactly.
        let total: f64 = sol.sleepers.iter().flat_map(|s| s.ballast_vertical).sum();
        assert!(
            (total - 2.0 * 107.5e3).abs() < 1e-6 * 2.0 * 107.5e3,
            "{total}"
        );
    }
}

#[test]
fn reference_figures_of_the_common_vertical_problem() {
    // Table 3 track, 60 kN/mm ballast, 107.5 kN over a sleeper:
    // rail deflection ≈ 1.02 mm and pad force ≈ 47 kN; track self-weight
    // preload ≈ 1.9 kN per sleeper end.
    let p = seed_track();
    let m = TrackModel::new(&p, &TrackOptions::defaults(&p)).unwrap();
    let x = 25.0 * 0.65;
    let sol = m.solve_static(&both(x, 107.5e3), false).unwrap();
    let w = sol.nodes[m.sleeper_node[25]].deflection[0];
    let pad = sol.sleepers[25].pad_vertical[0];
    assert!((w - 1.02e-3).abs() < 0.02e-3, "deflection {w:.4e}");
    assert!((pad - 47e3).abs() < 1.0e3, "pad force {pad:.1}");
    let g = m.solve_static(&[], true).unwrap();
    let pre = g.sleepers[25].ballast_vertical[0];
    let expect = (308.0 / 2.0 + 60.2 * 0.65) * GRAVITY;
    assert!((pre - expect).abs() < 1e-3 * expect, "{pre} vs {expect}");
    assert!((pre - 1.9e3).abs() < 0.05e3);
}

#[test]
fn static_response_converges_with_elements_per_bay() {
    let p = seed_track();
    let x = 25.0 * 0.65 + 0.2; // between sleepers, off the nodes of coarse meshes
    let mut prev: Option<(f64, f64)> = None;
    let mut diffs = Vec::new();
    for epb in [1, 2, 4, 8, 12] {
        let mut o = TrackOptions::defaults(&p);
        o.elements_per_bay = epb;
        o.subsystem = Subsystem::Vertical;
        let m = TrackModel::new(&p, &o).unwrap();
        let sol = m.solve_static(&both(x, 100e3), false).unwrap();
        let pt = m.rail_point(Rail::Left, x).unwrap();
        let w = pt.w(&sol.u) + pt.w_local_compliance * 100e3;
        let pad = sol.sleepers[25].pad_vertical[0];
        if let Some((w0, p0)) = prev {
            diffs.push(((w - w0).abs() / w, (pad - p0).abs() / pad));
        }
        prev = Some((w, pad));
    }
    // With exact Timoshenko elements and the local compliance under the load,
    // the static response does not depend on the mesh at all.
    for (dw, dp) in &diffs {
        assert!(*dw < 1e-9 && *dp < 1e-9, "{diffs:?}");
    }
}

#[test]
fn voided_sleeper_carries_nothing_and_neighbours_take_its_share() {
    let p = seed_track();
    let mut o = TrackOptions::defaults(&p);
    o.gaps = vec![[0.0; 2]; 50];
    o.gaps[25] = [0.007, 0.007];
    let m = TrackModel::new(&p, &o).unwrap();
    let x = 25.0 * 0.65;
    let sol = m.solve_static(&both(x, 107.5e3), true).unwrap();
    assert_eq!(sol.sleepers[25].ballast_vertical, [0.0, 0.0]);
    let nominal = TrackModel::new(&p, &TrackOptions::defaults(&p))
        .unwrap()
        .solve_static(&both(x, 107.5e3), true)
        .unwrap();
    for i in [24, 26] {
        let (v, n) = (
            sol.sleepers[i].ballast_vertical[0],
            nominal.sleepers[i].ballast_vertical[0],
        );
        assert!(v > 1.3 * n, "sleeper {i}: {v} vs nominal {n}");
    }
    // Symmetric about the load, left = right.
    for d in 1..6 {
        let a = &sol.sleepers[25 - d];
        let b = &sol.sleepers[25 + d];
        assert!(
            (a.ballast_vertical[0] - b.ballast_vertical[0]).abs()
                < 1e-6 * a.ballast_vertical[0].abs().max(1.0)
        );
        assert!(
            (a.ballast_vertical[0] - a.ballast_vertical[1]).abs()
                < 1e-6 * a.ballast_vertical[0].abs().max(1.0)
        );
    }
    // The voided sleeper hangs from the rails: its pads pull (tension) by
    // its own weight.
    let hang = sol.sleepers[25].pad_vertical[0] + sol.sleepers[25].pad_vertical[1];
    assert!(
        (hang + 308.0 * GRAVITY).abs() < 1e-6 * 308.0 * GRAVITY,
        "{hang}"
    );
    // Equilibrium with the weight of the track.
    let total: f64 = sol.sleepers.iter().flat_map(|s| s.ballast_vertical).sum();
    let weight = 2.0 * 107.5e3 + 50.0 * 308.0 * GRAVITY + 2.0 * 60.2 * 51.0 * 0.65 * GRAVITY;
    // The four pinned rail ends take the weight of the rail near them (the
    // order of a metre each); the ballast carries the rest.
    let near_ends = 4.0 * 1.5 * 60.2 * GRAVITY;
    assert!(
        total < weight && total > weight - near_ends,
        "{total} {weight}"
    );
}

#[test]
fn gap_law_converges_for_many_voids_and_closes_small_gaps() {
    let p = seed_track();
    let mut o = TrackOptions::defaults(&p);
    o.gaps = vec![[0.0; 2]; 50];
    // Six consecutive voids of different sizes, some small enough to close.
    for (k, g) in [0.0002, 0.0005, 0.007, 0.001, 0.0003, 0.0001]
        .iter()
        .enumerate()
    {
        o.gaps[22 + k] = [*g, *g * 0.5];
    }
    let m = TrackModel::new(&p, &o).unwrap();
    let sol = m.solve_static(&both(24.0 * 0.65, 107.5e3), true).unwrap();
    assert!(sol.iterations <= 10, "{}", sol.iterations);
    let mut closed = 0;
    for (e, f) in m.gaps.iter().zip(&sol.gap_forces) {
        let z = e.displacement(&sol.u);
        // The law holds at the solution: F = k (z − g)+.
        let expect = e.stiffness * (z - e.gap).max(0.0);
        assert!(
            (f - expect).abs() < 1e-6 * e.stiffness * 1e-3,
            "{f} {expect}"
        );
        assert!(*f >= 0.0);
        if *f > 0.0 {
            closed += 1;
        }
    }
    assert!(
        closed >= 2 && closed < m.gaps.len(),
        "closed {closed} of {}",
        m.gaps.len()
    );
}

#[test]
fn vertical_and_lateral_subsystems_are_decoupled_in_the_full_model() {
    let p = seed_track();
    let mut o = TrackOptions::defaults(&p);
    o.sleepers = 10;
    let m = TrackModel::new(&p, &o).unwrap();
    let mut vertical = vec![false; m.n_dof];
    let mut lateral = vec![false; m.n_dof];
    for node in 0..m.node_x.len() {
        for r in Rail::BOTH {
            for k in [RailDof::W, RailDof::Roll, RailDof::PsiW] {
                if let Some(d) = m.rail_dof(node, r, k) {
                    vertical[d] = true;
                }
            }
            for k in [RailDof::V, RailDof::PsiV] {
                if let Some(d) = m.rail_dof(node, r, k) {
                    lateral[d] = true;
                }
            }
        }
    }
    for i in 0..m.n_sleepers() {
        for k in [SleeperDof::Z, SleeperDof::Roll] {
            vertical[m.sleeper_dof(i, k).unwrap()] = true;
        }
        lateral[m.sleeper_dof(i, SleeperDof::Y).unwrap()] = true;
    }
    assert!((0..m.n_dof).all(|d| vertical[d] != lateral[d]));
    for mat in [&m.stiffness, &m.damping, &m.mass] {
        let r = mat.as_ref();
        let cp = r.symbolic().col_ptr();
        let ri = r.symbolic().row_idx();
        for j in 0..m.n_dof {
            for q in cp[j]..cp[j + 1] {
                assert_eq!(vertical[ri[q]], vertical[j], "coupling ({}, {j})", ri[q]);
            }
        }
    }
    // Symmetric matrices.
    let dense = |mat: &faer::sparse::SparseColMat<usize, f64>| mat.to_dense();
    for mat in [&m.stiffness, &m.damping, &m.mass] {
        let d = dense(mat);
        for i in 0..m.n_dof {
            for j in 0..i {
                assert!((d[(i, j)] - d[(j, i)]).abs() <= 1e-9 * d[(i, i)].abs().max(1.0));
            }
        }
    }
}

#[test]
fn lateral_load_bends_the_rail_laterally_only() {
    let p = seed_track();
    let m = TrackModel::new(&p, &TrackOptions::defaults(&p)).unwrap();
    let x = 25.0 * 0.65;
    let load = StaticLoad {
        rail: Rail::Left,
        x,
        vertical: 0.0,
        lateral: 30e3,
    };
    let sol = m.solve_static(&[load], false).unwrap();
    let node = &sol.nodes[m.sleeper_node[25]];
    assert!(node.lateral[0] > 0.0 && node.deflection[0].abs() < 1e-15);
    assert!(node.foot_edge_stress[0] > 0.0 && node.foot_stress[0].abs() < 1e-6);
    // Lateral equilibrium: the ballast resists the whole lateral force
    // (less what the pinned rail ends take, negligible this far away).
    let lat: f64 = sol.sleepers.iter().flat_map(|s| s.ballast_lateral).sum();
    assert!((lat - 30e3).abs() < 1e-3 * 30e3, "{lat}");
}

/// First bending frequency of a simply supported Timoshenko beam of length
/// `l` (closed form: the lower root of the Timoshenko frequency equation for
/// the wavenumber π/l).
fn pinned_pinned_timoshenko(p: &TrackParams, l: f64) -> f64 {
    let r = &p.rail;
    let (e, i, a) = (r.young_modulus.0, r.i_vertical_bending.0, r.area.0);
    let rho = r.density();
    let kga = r.shear_coefficient_vertical * r.shear_modulus() * a;
    let k = std::f64::consts::PI / l;
    // ρI ρA/κGA ω⁴ − (ρA + ρI k² + ρA EI k²/κGA) ω² + EI k⁴ = 0
    let (ra, ri) = (rho * a, rho * i);
    let c2 = ri * ra / kga;
    let c1 = ra + ri * k * k + ra * e * i * k * k / kga;
    let c0 = e * i * k.powi(4);
    let w2 = (c1 - (c1 * c1 - 4.0 * c2 * c0).sqrt()) / (2.0 * c2);
    w2.sqrt() / (2.0 * std::f64::consts::PI)
}

#[test]
fn midspan_pinned_pinned_peak_matches_closed_form() {
    let p = seed_track();
    let mut o = TrackOptions::defaults(&p);
    o.sleepers = 40;
    let f = frequency_grid(700.0, 1300.0, 2.0);
    let curve = receptance(
        &p,
        &o,
        Direction::Vertical,
        Position::Midspan,
        Excitation::Both,
        &f,
    )
    .unwrap();
    let pk = peaks(&curve);
    let top = pk
        .iter()
        .max_by(|a, b| a.magnitude().total_cmp(&b.magnitude()))
        .expect("a pinned-pinned peak");
    let closed = pinned_pinned_timoshenko(&p, 0.65);
    let err = top.freq_hz / closed - 1.0;
    println!(
        "pinned-pinned: FE {:.1} Hz, closed form {closed:.1} Hz",
        top.freq_hz
    );
    assert!(err.abs() < 0.05, "FE {} Hz vs {closed} Hz", top.freq_hz);
    // Above a sleeper there is an anti-resonance near it instead.
    let above = receptance(
        &p,
        &o,
        Direction::Vertical,
        Position::Sleeper,
        Excitation::Both,
        &f,
    )
    .unwrap();
    let at_pp = |c: &[voidtrack::track::receptance::ReceptancePoint]| {
        c.iter()
            .min_by(|a, b| {
                (a.freq_hz - top.freq_hz)
                    .abs()
                    .total_cmp(&(b.freq_hz - top.freq_hz).abs())
            })
            .unwrap()
            .magnitude()
    };
    assert!(at_pp(&above) < 0.5 * at_pp(&curve));
}

#[test]
fn receptance_tends_to_static_compliance_at_low_frequency() {
    let p = seed_track();
    let mut o = TrackOptions::defaults(&p);
    o.sleepers = 40;
    let curve = receptance(
        &p,
        &o,
        Direction::Vertical,
        Position::Sleeper,
        Excitation::Both,
        &[0.5],
    )
    .unwrap();
    let m = TrackModel::new(&p, &o).unwrap();
    let x = 20.0 * 0.65;
    let sol = m.solve_static(&both(x, 1.0), false).unwrap();
    let w = sol.nodes[m.sleeper_node[20]].deflection[0];
    let r = curve[0].magnitude();
    assert!((r / w - 1.0).abs() < 1e-3, "{r} vs {w}");
    assert!(curve[0].phase_deg().abs() < 1.0);
}

#[test]
fn lighter_damping_separates_the_two_lower_resonances() {
    let mut p = seed_track();
    for c in &mut p.ballast.vertical.classes {
        c.damping.0 *= 0.1;
    }
    p.pad.vertical.damping.0 *= 0.1;
    let mut o = TrackOptions::defaults(&p);
    o.sleepers = 40;
    o.elements_per_bay = 1; // the seed's discrete rail, as in its Fig. 3
    let f = frequency_grid(20.0, 800.0, 2.0);
    let curve = receptance(
        &p,
        &o,
        Direction::Vertical,
        Position::Sleeper,
        Excitation::Both,
        &f,
    )
    .unwrap();
    let pk: Vec<f64> = peaks(&curve).iter().map(|p| p.freq_hz).collect();
    println!("light-damping peaks: {pk:?}");
    // In phase on the ballast (order 100 Hz) and rail on pad (order 400 Hz).
    assert!(pk.iter().any(|f| (50.0..200.0).contains(f)), "{pk:?}");
    assert!(pk.iter().any(|f| (250.0..600.0).contains(f)), "{pk:?}");
}

// ---- The FE track against the independent semi-analytical solutions ----

use voidtrack::analytic::discrete::DiscreteTrack;
use voidtrack::analytic::receptance::{PeriodicTrack, ReceptanceOptions};
use voidtrack::analytic::{BeamTheory, PointLoad, reference};

/// The independent model's support with the FE track's rotational pad spring.
fn support_like_fe(p: &TrackParams, kb: f64) -> voidtrack::analytic::DiscreteSupport {
    let mut s = reference::vertical_support(p, kb);
    s.pad_rotational_k = p.pad.rotation_vertical_plane.stiffness.0;
    s.pad_rotational_c = p.pad.rotation_vertical_plane.damping.0;
    s
}

#[test]
fn static_fe_matches_exact_discrete_support_solution() {
    let p = seed_track();
    for kb in reference::seed_ballast_stiffnesses() {
        let exact = DiscreteTrack::new(
            &reference::rail_vertical(&p),
            BeamTheory::Timoshenko,
            &support_like_fe(&p, kb),
        )
        .unwrap()
        .solve(&[PointLoad::new(0.0, 107.5e3)])
        .unwrap();
        let mut o = TrackOptions::defaults(&p);
        o.ballast_stiffness = kb;
        o.subsystem = Subsystem::Vertical;
        let m = TrackModel::new(&p, &o).unwrap();
        let fe = m.solve_static(&both(25.0 * 0.65, 107.5e3), false).unwrap();
        for d in -3i64..=3 {
            let e = exact.support(d).unwrap();
            let s = &fe.sleepers[(25 + d) as usize];
            let w = fe.nodes[m.sleeper_node[(25 + d) as usize]].deflection[0];
            assert!(
                (w / e.rail_deflection - 1.0).abs() < 2e-3,
                "kb {kb} i{d:+}: w {w} vs {}",
                e.rail_deflection
            );
            if d.abs() <= 2 {
                assert!(
                    (s.pad_vertical[0] / e.pad_force - 1.0).abs() < 2e-3,
                    "kb {kb} i{d:+}: pad {} vs {}",
                    s.pad_vertical[0],
                    e.pad_force
                );
            }
        }
    }
}

#[test]
fn receptance_fe_matches_periodic_support_solution() {
    let p = seed_track();
    let kb = 60e6;
    let mut o = TrackOptions::defaults(&p);
    o.ballast_stiffness = kb;
    let freqs = frequency_grid(10.0, 2000.0, 10.0);
    let exact = PeriodicTrack::new(
        &reference::rail_vertical(&p),
        &support_like_fe(&p, kb),
        ReceptanceOptions::default(),
    )
    .unwrap();
    for (pos, at) in [(Position::Sleeper, 0.0), (Position::Midspan, 0.325)] {
        let fe = receptance(&p, &o, Direction::Vertical, pos, Excitation::Both, &freqs).unwrap();
        let mut worst: (f64, f64) = (0.0, 0.0);
        let mut sum = 0.0;
        for pt in &fe {
            let r = exact.receptance(pt.freq_hz, at).unwrap().norm();
            let err = (pt.magnitude() / r - 1.0).abs();
            sum += err;
            if err > worst.0 {
                worst = (err, pt.freq_hz);
            }
        }
        let mean = sum / fe.len() as f64;
        println!(
            "{pos:?}: mean |error| {:.2} %, worst {:.2} % at {} Hz",
            100.0 * mean,
            100.0 * worst.0,
            worst.1
        );
        assert!(mean < 0.02, "{pos:?}: mean error {mean}");
        assert!(worst.0 < 0.10, "{pos:?}: worst error {worst:?}");
    }
}

#[test]
fn lateral_receptance_fe_matches_periodic_support_solution() {
    let p = seed_track();
    let o = TrackOptions::defaults(&p);
    let lat = &p.ballast.lateral;
    let mut support = reference::table3_lateral_support(lat.stiffness.0, lat.damping.0);
    support.pad_rotational_k = p.pad.rotation_horizontal_plane.stiffness.0;
    support.pad_rotational_c = p.pad.rotation_horizontal_plane.damping.0;
    let exact = PeriodicTrack::new(
        &reference::rail_lateral(&p),
        &support,
        ReceptanceOptions::default(),
    )
    .unwrap();
    let freqs = frequency_grid(10.0, 2000.0, 10.0);
    let fe = receptance(
        &p,
        &o,
        Direction::Lateral,
        Position::Sleeper,
        Excitation::Both,
        &freqs,
    )
    .unwrap();
    let errs: Vec<f64> = fe
        .iter()
        .map(|pt| (pt.magnitude() / exact.receptance(pt.freq_hz, 0.0).unwrap().norm() - 1.0).abs())
        .collect();
    let mean = errs.iter().sum::<f64>() / errs.len() as f64;
    let (iw, worst) = errs
        .iter()
        .copied()
        .enumerate()
        .fold((0, 0.0), |a, (i, e)| if e > a.1 { (i, e) } else { a });
    println!(
        "lateral: mean |error| {:.2} %, worst {:.2} % at {} Hz",
        100.0 * mean,
        100.0 * worst,
        fe[iw].freq_hz
    );
    // The lightly damped lateral pinned-pinned resonance (about 860 Hz above a
    // sleeper) is sharp: a fraction of a per cent of frequency shift there is
    // a larger magnitude error; the peak frequencies must agree closely.
    assert!(mean < 0.02, "mean {mean}");
    let ex: Vec<voidtrack::track::receptance::ReceptancePoint> = fe
        .iter()
        .map(|pt| voidtrack::track::receptance::ReceptancePoint {
            freq_hz: pt.freq_hz,
            value: exact.receptance(pt.freq_hz, 0.0).unwrap(),
        })
        .collect();
    let (pf, pe) = (peaks(&fe), peaks(&ex));
    assert_eq!(pf.len(), pe.len(), "{pf:?} {pe:?}");
    for (a, b) in pf.iter().zip(&pe) {
        assert!(
            (a.freq_hz - b.freq_hz).abs() <= 10.0 + 0.01 * b.freq_hz,
            "peak {} vs {}",
            a.freq_hz,
            b.freq_hz
        );
    }
}
