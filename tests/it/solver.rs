//! The time-domain solver (issue 5) against physics: the static solution,
//! energy, symmetry, convergence, an independent moving-load solution, and
//! the seed's qualitative one-void findings.

use voidtrack::analytic::moving_load::MovingLoadBeam;
use voidtrack::analytic::{BeamTheory, reference};
use voidtrack::case::{CaseFile, run_case};
use voidtrack::embedded::{Kind, resolve};
use voidtrack::frame::Rail;
use voidtrack::solver::contact_law::ContactLaw;
use voidtrack::solver::scheme::Newmark;
use voidtrack::solver::vehicle_input::{MovingForce, VehicleDynamics, VehicleInput};
use voidtrack::solver::vertical::{RunResult, RunSpec, Simulation, SolverError, TrackRef};
use voidtrack::track::statics::StaticLoad;
use voidtrack::track::{Subsystem, TrackModel, TrackOptions, TrackParams};
use voidtrack::vehicle::{Mode, Vehicle};

fn seed_track() -> TrackParams {
    let src = resolve(Kind::Track, "ballasted-60e1").unwrap();
    TrackParams::from_yaml(&src.text, &src.origin).unwrap()
}

fn vertical_model(p: &TrackParams, gaps: &[(usize, f64)]) -> TrackModel {
    let mut o = TrackOptions::defaults(p);
    o.subsystem = Subsystem::Vertical;
    o.gaps = vec![[0.0; 2]; o.sleepers];
    for &(i, g) in gaps {
        o.gaps[i] = [g, g];
    }
    TrackModel::new(p, &o).unwrap()
}

fn vehicle(name: &str) -> VehicleDynamics {
    let v = Vehicle::resolve(name).unwrap();
    VehicleDynamics::from_system(v.assemble(Mode::Vertical).unwrap())
}

fn spec(speed: f64, start_x: f64, end_x: f64, n_wheels: usize) -> RunSpec {
    RunSpec {
        speed,
        dt: 1e-4,
        scheme: Newmark::AVERAGE_ACCELERATION,
        contact: ContactLaw::Hertz,
        hertz_constants: vec![9.63e10; n_wheels],
        start_x,
        end_x,
        duration: 0.0,
        monitor: (3.0, 29.0),
        output_every: 1,
        irregularity: None,
        energy: false,
    }
}

fn case(text: &str) -> CaseFile {
    CaseFile::from_yaml(text, "test case").unwrap()
}

#[test]
fn at_zero_speed_nothing_moves() {
    // A vehicle standing on the flexible track in the static equilibrium
    // the solver starts from stays there.
    let out = run_case(
        &case("vehicle: class91\nspeed: 0\nduration: 0.05 s\nstart_position: 16 m\nvoids: [{sleeper: 25, gap: 0.5 mm}]\n"),
        None,
    )
    .unwrap();
    let h = &out.result.history;
    for (c, q) in h.wheel_force.iter().enumerate() {
        let (lo, hi) = q
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(*v), b.max(*v))
            });
        assert!(hi - lo < 1e-6 * hi, "wheel {c}: {lo} .. {hi}");
    }
    for (j, pads) in h.pad.iter().enumerate() {
        for p in pads {
            let (lo, hi) = p
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(*v), b.max(*v))
                });
            assert!(
                hi - lo < 1e-6 * 1e5,
                "sleeper {}: {lo} .. {hi}",
                h.sleepers[j]
            );
        }
    }
}

#[test]
fn quasi_static_run_matches_the_static_solver() {
    // A constant force per rail creeping at 0.5 m/s over sleepers 24-26:
    // the pad forces and the rail deflection under the load follow the
    // static solution at every position (within 1 %, seed issue 5).
    let p = seed_track();
    let m = vertical_model(&p, &[(25, 0.007)]);
    let input = VehicleInput::MovingForces {
        name: "107.5 kN".into(),
        forces: Rail::BOTH
            .iter()
            .map(|&rail| MovingForce {
                x: 0.0,
                rail,
                force: 107.5e3,
            })
            .collect(),
    };
    let mut s = spec(0.5, 15.4, 17.1, 2);
    s.dt = 2e-4;
    s.output_every = 50;
    let r = Simulation::new(TrackRef::Flexible(&m), &input, s.clone())
        .unwrap()
        .run()
        .unwrap();
    let h = &r.history;
    let mut checked = 0;
    for (k, &x) in h.position.iter().enumerate() {
        let loads: Vec<StaticLoad> = Rail::BOTH
            .iter()
            .map(|&rail| StaticLoad {
                rail,
                x,
                vertical: 107.5e3,
                lateral: 0.0,
            })
            .collect();
        let st = m.solve_static(&loads, true).unwrap();
        let pt = m.rail_point(Rail::Left, x).unwrap();
        let w_static = pt.w(&st.u) + pt.w_local_compliance * 107.5e3;
        let w = h.rail_deflection[0][k];
        assert!(
            (w / w_static - 1.0).abs() < 0.01,
            "x {x}: rail {w} vs static {w_static}"
        );
        for (j, &i) in h.sleepers.iter().enumerate() {
            if (23..=27).contains(&i) {
                let dynamic = h.pad[j][0][k];
                let stat = st.sleepers[i].pad_vertical[0];
                assert!(
                    (dynamic - stat).abs() < 0.01 * 107.5e3 * 0.5,
                    "x {x} sleeper {i}: {dynamic} vs {stat}"
                );
            }
        }
        checked += 1;
    }
    assert!(checked > 10);
}

#[test]
fn energy_is_conserved_without_damping() {
    // Damping removed everywhere (pads, ballast, gaps, suspension): the
    // energy of track + vehicle + contact changes only by the work the
    // constant-speed constraint puts in, −∫ Σ Q V (w' + r') dt.
    let mut p = seed_track();
    p.pad.vertical.damping.0 = 0.0;
    p.pad.roll.damping.0 = 0.0;
    p.pad.rotation_vertical_plane.damping.0 = 0.0;
    for c in &mut p.ballast.vertical.classes {
        c.damping.0 = 0.0;
    }
    let mut o = TrackOptions::defaults(&p);
    o.subsystem = Subsystem::Vertical;
    o.gaps = vec![[0.0; 2]; o.sleepers];
    o.gaps[25] = [0.0005, 0.0005]; // a small void that closes under the wheel
    let m = TrackModel::new(&p, &o).unwrap();
    assert!(m.damping.as_ref().val().iter().all(|v| *v == 0.0));
    let mut v = vehicle("single-wheelset");
    v.damping.fill(0.0);
    let input = VehicleInput::Dynamic(v);
    let balance = |dt: f64| {
        let mut s = spec(40.0, 13.0, 19.0, 2);
        s.dt = dt;
        s.energy = true;
        let r = Simulation::new(TrackRef::Flexible(&m), &input, s)
            .unwrap()
            .run()
            .unwrap();
        let e0 = r.energy[0].energy;
        let scale = r.energy.iter().map(|e| e.work_in.abs()).fold(0.0, f64::max);
        let worst = r
            .energy
            .iter()
            .map(|e| (e.energy - e0 - e.work_in).abs())
            .fold(0.0, f64::max);
        (worst, scale)
    };
    let (default, scale) = balance(1e-4);
    let (coarse, _) = balance(2.5e-5);
    let (fine, _) = balance(1.25e-5);
    println!(
        "energy balance: worst error {default:.3e} J (dt 1e-4), {coarse:.3e} J (2.5e-5), {fine:.3e} J (1.25e-5) of {scale:.3e} J exchanged"
    );
    assert!(scale > 1.0, "the run must exchange energy: {scale}");
    // Stated tolerance: 1 % of the energy exchanged at the default step;
    // and the residual vanishes with the step (at least first order: the
    // wheel crossing an element node within a step, where the Timoshenko
    // rail's slope jumps by the element shear strain, costs O(dt) each).
    assert!(
        default < 0.01 * scale,
        "energy error {default} J against {scale} J exchanged"
    );
    assert!(
        fine < 0.6 * coarse,
        "error {coarse} -> {fine} on halving dt"
    );
}

fn run_class91(speed_kmh: f64, gaps: &[(usize, f64)], dt: f64, epb: usize) -> RunResult {
    let p = seed_track();
    let mut o = TrackOptions::defaults(&p);
    o.subsystem = Subsystem::Vertical;
    o.elements_per_bay = epb;
    o.gaps = vec![[0.0; 2]; o.sleepers];
    for &(i, g) in gaps {
        o.gaps[i] = [g, g];
    }
    let m = TrackModel::new(&p, &o).unwrap();
    let v = vehicle("class91");
    let n = v.wheels.len();
    let xmax = v.wheels.iter().map(|w| w.x).fold(f64::MIN, f64::max);
    let xmin = v.wheels.iter().map(|w| w.x).fold(f64::MAX, f64::min);
    let input = VehicleInput::Dynamic(v);
    let (x0, x1) = m.rail_range();
    let end = p.end_zone_length(o.ballast_stiffness);
    let mut s = spec(speed_kmh / 3.6, x0 - 1.0 - xmax, x1 - xmin, n);
    s.dt = dt;
    s.monitor = (x0 + end, x1 - end);
    s.output_every = 1;
    Simulation::new(TrackRef::Flexible(&m), &input, s)
        .unwrap()
        .run()
        .unwrap()
}

#[test]
fn symmetric_vehicle_and_track_give_equal_left_and_right_forces() {
    let r = run_class91(161.0, &[(25, 0.007)], 1e-4, 8);
    let h = &r.history;
    for ws in 0..4 {
        for (l, rr) in h.wheel_force[2 * ws].iter().zip(&h.wheel_force[2 * ws + 1]) {
            assert!(
                (l - rr).abs() < 1e-6 * l.abs().max(1.0),
                "wheelset {ws}: {l} vs {rr}"
            );
        }
    }
    for s in &r.sleepers {
        assert!((s.pad[0] - s.pad[1]).abs() < 1e-6 * s.pad[0].abs().max(1.0));
        assert!((s.ballast[0] - s.ballast[1]).abs() < 1e-6 * s.ballast[0].abs().max(1.0));
    }
}

/// The frequency of the largest peak of the spectrum of `x` sampled at `dt`
/// (mean removed), searched between `f0` and `f1` by a direct DFT.
fn dominant_frequency(x: &[f64], dt: f64, f0: f64, f1: f64) -> f64 {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let mut best = (0.0, f0);
    let mut f = f0;
    while f <= f1 {
        let w = 2.0 * std::f64::consts::PI * f * dt;
        let (mut re, mut im) = (0.0, 0.0);
        for (k, v) in x.iter().enumerate() {
            re += (v - mean) * (w * k as f64).cos();
            im += (v - mean) * (w * k as f64).sin();
        }
        let a = re * re + im * im;
        if a > best.0 {
            best = (a, f);
        }
        f += 0.25;
    }
    best.1
}

#[test]
fn nominal_track_forces_oscillate_at_the_sleeper_passing_frequency() {
    let p = seed_track();
    let m = vertical_model(&p, &[]);
    let v = vehicle("single-wheelset");
    let input = VehicleInput::Dynamic(v);
    let speed = 100.0 / 3.6;
    let mut s = spec(speed, 4.0, 28.0, 2);
    s.dt = 1e-4;
    let r = Simulation::new(TrackRef::Flexible(&m), &input, s)
        .unwrap()
        .run()
        .unwrap();
    let h = &r.history;
    // Skip the first 0.1 s (start on the flexible track's static bowl).
    let k0 = h.time.iter().position(|t| *t > 0.1).unwrap();
    let q = &h.wheel_force[0][k0..];
    let f = dominant_frequency(q, 1e-4, 10.0, 200.0);
    let expect = speed / 0.65;
    println!("dominant contact-force frequency {f:.2} Hz, sleeper passing {expect:.2} Hz");
    assert!((f / expect - 1.0).abs() < 0.02, "{f} vs {expect}");
}

#[test]
fn moving_force_matches_the_steady_state_beam_on_elastic_foundation() {
    // A constant force per rail at 300 km/h: the rail deflection under it,
    // averaged over whole bays, against the independent steady-state
    // solution of a Timoshenko beam on the equivalent continuous damped
    // foundation (the discrete supports make the instantaneous value vary
    // within a bay; its bay average is the continuous value).
    let p = seed_track();
    let m = vertical_model(&p, &[]);
    let input = VehicleInput::MovingForces {
        name: "100 kN".into(),
        forces: Rail::BOTH
            .iter()
            .map(|&rail| MovingForce {
                x: 0.0,
                rail,
                force: 100e3,
            })
            .collect(),
    };
    let speed = 300.0 / 3.6;
    let s = spec(speed, 8.0 - 0.325, 8.0 - 0.325 + 10.0 * 0.65, 2);
    let r = Simulation::new(TrackRef::Flexible(&m), &input, s)
        .unwrap()
        .run()
        .unwrap();
    let w = &r.history.rail_deflection[0];
    let mean_fe = w.iter().sum::<f64>() / w.len() as f64;
    // Continuous foundation: the series pad-ballast stiffness and damping per
    // seat over the spacing (the sleeper mass hardly matters at these speeds).
    let kb = p.ballast.vertical.default_stiffness.0;
    let sup = reference::vertical_support(&p, kb);
    let (kp, kb) = (sup.pad_k, sup.ballast_k);
    // Two spring-dampers in series, to first order in the damping.
    let c_series = (sup.pad_c * kb * kb + sup.ballast_c * kp * kp) / (kp + kb).powi(2);
    let beam = MovingLoadBeam::new(
        &reference::rail_vertical(&p),
        BeamTheory::Timoshenko,
        sup.foundation_modulus(),
        c_series / sup.spacing,
    )
    .unwrap();
    let dynamic = beam.solve(100e3, speed).unwrap().deflection(0.0);
    let still = beam.solve(100e3, 0.1).unwrap().deflection(0.0);
    // The gravity preload of the self-weight sits in the FE deflection too.
    let st = m.solve_static(&[], true).unwrap();
    let pre = st.nodes[m.sleeper_node[15]].deflection[0];
    let fe = mean_fe - pre;
    println!(
        "moving load 300 km/h: FE bay-mean {:.4} mm, continuous {:.4} mm (static {:.4} mm)",
        fe * 1e3,
        dynamic * 1e3,
        still * 1e3
    );
    assert!((fe / dynamic - 1.0).abs() < 0.03, "FE {fe} vs {dynamic}");
}

#[test]
fn convergence_in_dt_and_mesh_at_the_default_settings() {
    // The one-void class 91 case at 200 km/h: halving dt and doubling the
    // elements per bay change the peak forces and stress by less than 1 %.
    let base = run_class91(200.0, &[(25, 0.007)], 1e-4, 8);
    let half_dt = run_class91(200.0, &[(25, 0.007)], 5e-5, 8);
    let fine = run_class91(200.0, &[(25, 0.007)], 1e-4, 16);
    let peaks = |r: &RunResult| {
        let m = &r.maxima;
        [
            m.wheel_rail_force.value,
            m.pad_force.value,
            m.ballast_force.value,
            m.rail_foot_stress.value,
        ]
    };
    let (b, h, f) = (peaks(&base), peaks(&half_dt), peaks(&fine));
    for k in 0..4 {
        println!(
            "peak {k}: dt 1e-4 {:.5e}, dt 5e-5 {:.5e}, 16 per bay {:.5e}",
            b[k], h[k], f[k]
        );
        assert!((h[k] / b[k] - 1.0).abs() < 0.01, "dt: {} vs {}", h[k], b[k]);
        assert!(
            (f[k] / b[k] - 1.0).abs() < 0.01,
            "mesh: {} vs {}",
            f[k],
            b[k]
        );
    }
}

#[test]
fn one_void_case_reproduces_the_seeds_qualitative_findings() {
    // Seed section 7.1/7.2 at 161 km/h and 60 kN/mm: the voided sleeper
    // carries nothing, its neighbours take most of its share, i+1 more than
    // i−1 at speed, and the pad and ballast increases are far larger than
    // the wheel-rail force increase.
    let void = run_case(
        &case("vehicle: class91\nspeed: 161 km/h\nvoids: [{sleeper: 25, gap: 7 mm}]\n"),
        None,
    )
    .unwrap();
    let nominal = run_case(&case("vehicle: class91\nspeed: 161 km/h\n"), None).unwrap();
    let at = |o: &voidtrack::case::CaseOutput, i: usize| {
        o.result
            .sleepers
            .iter()
            .find(|s| s.index == i)
            .unwrap()
            .clone()
    };
    assert_eq!(at(&void, 25).ballast, [0.0, 0.0]);
    let inc = |i: usize| at(&void, i).ballast[0] / at(&nominal, i).ballast[0] - 1.0;
    println!(
        "ballast increase i-2..i+2: {:.3} {:.3} {:.3} {:.3}",
        inc(23),
        inc(24),
        inc(26),
        inc(27)
    );
    assert!(
        inc(26) > inc(24),
        "i+1 {} should exceed i-1 {}",
        inc(26),
        inc(24)
    );
    assert!(inc(24) > 2.0 * inc(23).abs() && inc(26) > 2.0 * inc(27).abs());
    let m = |o: &voidtrack::case::CaseOutput| o.result.maxima;
    let rise = |a: f64, b: f64| a / b - 1.0;
    let wheel = rise(
        m(&void).wheel_rail_force.value,
        m(&nominal).wheel_rail_force.value,
    );
    let pad = rise(m(&void).pad_force.value, m(&nominal).pad_force.value);
    let ballast = rise(
        m(&void).ballast_force.value,
        m(&nominal).ballast_force.value,
    );
    println!(
        "increases: wheel-rail {:.1} %, pad {:.1} %, ballast {:.1} %",
        wheel * 100.0,
        pad * 100.0,
        ballast * 100.0
    );
    assert!(wheel > 0.0 && pad > 2.0 * wheel && ballast > 2.0 * wheel);
}

#[test]
fn a_section_too_short_for_its_monitored_zone_is_an_error_not_an_empty_table() {
    // 3 sleepers: the discarded end zones (1.25·π·L each) overlap, so no
    // sleeper is monitored; the run must refuse rather than write maxima of
    // nothing. The same on a curve, where the margin adds the longest
    // wheelset spacing.
    for (extra, needed) in [("", "12"), ("radius: 1200 m\ncant: 150 mm\n", "")] {
        let case = CaseFile::from_yaml(
            &format!("vehicle: class91\nspeed: 161 km/h\nsleepers: 3\n{extra}"),
            "short.yaml",
        )
        .unwrap();
        let Err(e) = run_case(&case, None) else {
            panic!("a run with no monitored sleeper must fail");
        };
        let e = e.to_string();
        assert!(e.contains("field `sleepers`"), "{e}");
        assert!(e.contains("no sleeper in the monitored zone"), "{e}");
        assert!(e.contains(&format!("give at least {needed}")), "{e}");
    }
    // The smallest section the message asks for runs and has maxima.
    let case = CaseFile::from_yaml(
        "vehicle: class91\nspeed: 161 km/h\nsleepers: 12\noutputs: {histories: false}\n",
        "short.yaml",
    )
    .unwrap();
    let out = run_case(&case, None).unwrap();
    assert!(!out.summary.sleepers.is_empty());
    // A sleeper under a 107.5 kN wheel carries a good part of it.
    let pad = out.summary.max.pad_force_kn.as_ref().unwrap().value;
    assert!(pad > 0.3 * 107.5 && pad < 107.5, "{pad}");
}

#[test]
fn a_numerical_blow_up_stops_the_run_with_time_step_and_cause() {
    let p = seed_track();
    let m = vertical_model(&p, &[]);
    let mut v = vehicle("single-wheelset");
    v.stiffness[(0, 0)] = f64::NAN;
    let input = VehicleInput::Dynamic(v);
    let s = spec(30.0, 5.0, 8.0, 2);
    let err = Simulation::new(TrackRef::Flexible(&m), &input, s)
        .and_then(|sim| sim.run())
        .unwrap_err();
    let text = err.to_string();
    assert!(
        matches!(err, SolverError::BlowUp { .. } | SolverError::Newton { .. }),
        "{text}"
    );
    assert!(text.contains("t = ") && text.contains("step"), "{text}");
}

#[test]
fn moving_track_baseline_has_the_flexible_tracks_static_stiffness() {
    // Seed section 2.2.1: the moving track under each wheelset, tuned to the
    // flexible track's static stiffness under a wheelset.
    let p = seed_track();
    let mut o = TrackOptions::defaults(&p);
    o.subsystem = Subsystem::Vertical;
    let moving = voidtrack::solver::moving_track::MovingTrack::new(&p, &o, 1).unwrap();
    let flex = vertical_model(&p, &[]);
    // Static stiffness under a pair of wheel loads, solved on both models.
    let k_moving = {
        let mut f = vec![0.0; moving.n_dof];
        f[moving.rail_dof(0, Rail::Left)] = 1.0;
        f[moving.rail_dof(0, Rail::Right)] = 1.0;
        voidtrack::sparse::SpdFactor::new(&moving.stiffness, "k")
            .unwrap()
            .solve_in_place(&mut f);
        1.0 / f[moving.rail_dof(0, Rail::Left)]
    };
    let loads: Vec<StaticLoad> = Rail::BOTH
        .iter()
        .map(|&rail| StaticLoad {
            rail,
            x: 16.25,
            vertical: 1.0,
            lateral: 0.0,
        })
        .collect();
    let w = flex.solve_static(&loads, false).unwrap().nodes[flex.sleeper_node[25]].deflection[0];
    assert!(
        (k_moving * w - 1.0).abs() < 1e-9,
        "{k_moving} vs {}",
        1.0 / w
    );
    assert!(moving.n_eff > 1.5 && moving.n_eff < 4.0, "{}", moving.n_eff);
    // A slow run on the moving track keeps the static wheel load.
    let input = VehicleInput::Dynamic(vehicle("single-wheelset"));
    let mut s = spec(1.0, 16.0, 16.3, 2);
    s.dt = 2e-4;
    let rm = Simulation::new(TrackRef::Moving(&moving), &input, s)
        .unwrap()
        .run()
        .unwrap();
    for q in &rm.history.wheel_force[0] {
        assert!((q / 107.5e3 - 1.0).abs() < 1e-3, "{q}");
    }
}

#[test]
fn small_voids_closing_at_speed_converge_at_the_default_step() {
    // A measured site (scenarios/sites/example-site.yaml) at 201 km/h: gaps
    // of 1-3 mm close with a velocity under every axle. A ballast damper that
    // engaged with a jump of c·ż at closure left the implicit step without a
    // solution (Newton cycled between "open" and "closed" for 60
    // iterations at t = 0.508 s); the damping now ramps in over the onset
    // closure, the law is continuous and every step converges in a few
    // iterations.
    let voids = [
        (15, 1.0),
        (18, 2.5),
        (20, 8.5),
        (21, 1.5),
        (23, 7.5),
        (26, 3.0),
        (33, 1.0),
    ]
    .iter()
    .map(|(i, g)| format!("{{sleeper: {i}, gap: {g} mm}}"))
    .collect::<Vec<_>>()
    .join(", ");
    let out = run_case(
        &case(&format!(
            "vehicle: class91\nspeed: 201 km/h\nvoids: [{voids}]\n"
        )),
        None,
    )
    .unwrap();
    let s = out.result.stats;
    println!(
        "Newton: {} iterations in {} steps, at most {} in one step",
        s.newton_iterations, s.steps, s.newton_max
    );
    assert!(
        s.newton_max <= 12,
        "a step needed {} iterations",
        s.newton_max
    );
    // The small gaps close under load: those sleepers carry ballast force,
    // the 7.5 and 8.5 mm voids hang free.
    let ballast = |i: usize| {
        out.result
            .sleepers
            .iter()
            .find(|s| s.index == i)
            .unwrap()
            .ballast[0]
    };
    assert_eq!(ballast(20), 0.0);
    assert_eq!(ballast(23), 0.0);
    for i in [15, 21, 33] {
        assert!(ballast(i) > 10e3, "sleeper {i}: {} N", ballast(i));
    }
}

#[test]
fn every_built_in_case_file_parses_and_validates() {
    let cases: Vec<_> = voidtrack::embedded::BUILT_IN
        .iter()
        .filter(|b| b.kind == Kind::Case)
        .collect();
    assert!(cases.len() >= 7, "{} built-in cases", cases.len());
    for b in cases {
        let c = CaseFile::from_yaml(b.text, b.path).unwrap_or_else(|e| panic!("{}: {e}", b.path));
        c.validate(b.path)
            .unwrap_or_else(|e| panic!("{}: {e}", b.path));
    }
}
