//! The full 3D vehicle on straight and curved track (issue 7) against
//! physics: steady curving balance, symmetry, stability, the contact module
//! used as is, the seed's curved findings.

use voidtrack::analytic::problems::{balance_speed, seed_track, track_options};
use voidtrack::case::{CaseFile, DEFAULT_FRICTION, run_case};
use voidtrack::contact::fastsim::{Creepage, TangentialPatch, fastsim};
use voidtrack::contact::{rail60e1, s1002};
use voidtrack::frame::{GRAVITY, Rail};
use voidtrack::quantity::Quantity;
use voidtrack::solver::curve::{CurveDirection, TrackGeometry};
use voidtrack::solver::full::{ContactModels, FullMethod};
use voidtrack::solver::record::SleeperMaxima;
use voidtrack::solver::vehicle::VehicleModel;
use voidtrack::solver::{FullOptions, Method, RunResult, RunSpec, TrackRef};
use voidtrack::track::{Subsystem, TrackModel, TrackParams};
use voidtrack::vehicle::{Mode, Vehicle};

struct Setup {
    params: TrackParams,
    model: TrackModel,
    vehicle: VehicleModel,
    contact: ContactModels,
}

fn setup() -> Setup {
    let params = seed_track();
    let model = TrackModel::new(&params, &track_options(&params, Subsystem::Full, &[])).unwrap();
    let vehicle = VehicleModel::new(&Vehicle::resolve("class91").unwrap(), Mode::Full).unwrap();
    let contact = ContactModels::on_track(
        &vehicle,
        &s1002::profile(),
        &rail60e1::profile(),
        &params,
        DEFAULT_FRICTION,
    )
    .unwrap();
    Setup {
        params,
        model,
        vehicle,
        contact,
    }
}

/// A run on the rigid track only (it ends before the flexible section):
/// the settled curving state, then `duration` seconds of running.
fn rigid_run(
    s: &Setup,
    geometry: TrackGeometry,
    kmh: f64,
    duration: f64,
    offset: f64,
) -> RunResult {
    let v = kmh / 3.6;
    let start = -60.0 - v * duration;
    let spec = RunSpec {
        output_every: 10,
        ..RunSpec::new(v, 1e-4, start, start + v * duration)
    };
    let options = FullOptions {
        geometry,
        lateral_irregularity: None,
        initial_offset: offset,
    };
    let track = TrackRef::Flexible(&s.model);
    FullMethod::new(track, &s.vehicle, &s.contact, spec, options)
        .unwrap()
        .run()
        .unwrap()
}

fn last(v: &[f64]) -> f64 {
    *v.last().unwrap()
}

#[test]
fn steady_curving_balances_the_uncompensated_acceleration() {
    // On a long curve the rails' lateral forces on the wheels balance the
    // vehicle's mass times the uncompensated acceleration v²/R − gE/G, and
    // the load moves to the high rail as the cant deficiency grows.
    let s = setup();
    let g_rc = 2.0 * s.params.sleeper.rail_seat_half_distance.0;
    let (r, e) = (1200.0, 0.150);
    let mass: f64 = (0..s.vehicle.n_dof())
        .filter(|&k| s.vehicle.dof_kind[k] == voidtrack::vehicle::DofKind::Lateral)
        .map(|k| s.vehicle.mass[(k, k)])
        .sum();
    let v_balance = balance_speed(r, e, g_rc);
    let geo = TrackGeometry::curve(r, e, CurveDirection::Right, g_rc, 0.0, 0.0);
    let high_low = |res: &RunResult| -> (f64, f64) {
        (0..8).fold((0.0, 0.0), |(hi, lo), c| {
            let q = last(&res.history.wheel(Quantity::WheelRailForce)[c]);
            if c % 2 == 0 {
                (hi + q, lo)
            } else {
                (hi, lo + q)
            }
        })
    };
    let mut transfer = Vec::new();
    for v in [v_balance, 160.0 / 3.6, 201.0 / 3.6] {
        let res = rigid_run(&s, geo, v * 3.6, 0.05, 0.0);
        let h = &res.history;
        // Force of the rails on the wheels along +y: −side · Y (Y on the rail, toward its field side).
        let y = h.wheel(Quantity::LateralForce);
        let lateral_on_wheels: f64 = (0..8)
            .map(|c| -Rail::BOTH[c % 2].side() * last(&y[c]))
            .sum();
        let expect = -mass * geo.lateral_acceleration(0.0, v);
        let (high, low) = high_low(&res);
        println!(
            "D = {:.0} mm: lateral {:.2} kN vs m a = {:.2} kN; Q high {:.1} kN, low {:.1} kN",
            geo.cant_deficiency(v) * 1e3,
            lateral_on_wheels * 1e-3,
            expect * 1e-3,
            high * 1e-3,
            low * 1e-3
        );
        // 2 % of m·a, and 0.1 % of the weight where a vanishes.
        assert!(
            (lateral_on_wheels - expect).abs() < 0.02 * expect.abs() + 1e-3 * mass * GRAVITY,
            "{lateral_on_wheels} vs {expect}"
        );
        transfer.push(high - low);
    }
    assert!(
        transfer[1] > transfer[0] && transfer[2] > transfer[1],
        "{transfer:?}"
    );
    // At zero cant deficiency the cant balances the centrifugal acceleration
    // exactly: without the steering (creep) forces of curving, the high and
    // low rails carry the same load. (With friction the steered wheelsets
    // sit 0.5-5.4 mm toward the high rail, the leading ones in two-point
    // contact with 87 kN on the flange at 0.33 rad; S1002 on 60E1 moves the
    // high-rail contacts 11-27 mm toward the gauge corner and the low-rail
    // ones toward the field side, so the high rail's lever arm about the
    // track centre is 1.7-4 % shorter and the same roll balance puts about
    // 4 % more load on it: Σ Q·a with the true contact positions closes to
    // within 3 kNm, against 13.5 kNm with both lever arms at G/2.)
    let mut frictionless = setup();
    frictionless.contact.friction = 0.0;
    let res = rigid_run(&frictionless, geo, v_balance * 3.6, 0.05, 0.0);
    let (high, low) = high_low(&res);
    println!(
        "balance speed without friction: Q high {:.2} kN, low {:.2} kN",
        high * 1e-3,
        low * 1e-3
    );
    assert!((high / low - 1.0).abs() < 0.02, "high {high} low {low}");
}

#[test]
fn straight_track_keeps_the_wheelsets_centred_and_symmetric() {
    let s = setup();
    let res = rigid_run(&s, TrackGeometry::tangent(1.5), 161.0, 0.1, 0.0);
    let h = &res.history;
    let (q, y) = (
        h.wheel(Quantity::WheelRailForce),
        h.wheel(Quantity::LateralForce),
    );
    for w in 0..4 {
        for k in 0..h.time.len() {
            let (l, r) = (q[2 * w][k], q[2 * w + 1][k]);
            assert!((l - r).abs() < 1e-6 * l, "Q left {l} right {r}");
            // Net lateral force on the wheelset: the two rails push equally outward.
            let (yl, yr) = (y[2 * w][k], y[2 * w + 1][k]);
            assert!((yl - yr).abs() < 1e-6 * l, "Y left {yl} right {yr}");
            assert!(h.wheelset_lateral[w][k].abs() < 1e-9);
        }
    }
}

#[test]
fn a_small_lateral_offset_decays_below_the_critical_speed() {
    // 3 mm offset on straight track at 120 km/h, below the critical speed of
    // the class 91 defaults (see `voidtrack hunting`): the wheelsets' lateral
    // motion dies away.
    let s = setup();
    let res = rigid_run(&s, TrackGeometry::tangent(1.5), 120.0, 2.0, 0.003);
    let y = &res.history.wheelset_lateral[0];
    let n = y.len();
    let early = y[..n / 5].iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let late = y[4 * n / 5..].iter().fold(0.0f64, |a, v| a.max(v.abs()));
    println!(
        "lateral amplitude: first 0.4 s {:.3} mm, last 0.4 s {:.4} mm",
        early * 1e3,
        late * 1e3
    );
    assert!(late < 0.05 * early, "{early} -> {late}");
}

#[test]
fn the_loop_uses_the_contact_module_as_is() {
    // The geometry query and the FASTSIM forces in the solver are the
    // contact module's: recomputing them from the recorded contact state
    // gives the same numbers.
    let s = setup();
    let geo = TrackGeometry::curve(800.0, 0.150, CurveDirection::Right, 1.5, 0.0, 0.0);
    let spec = RunSpec {
        monitor: (0.0, 1.0),
        ..RunSpec::new(161.0 / 3.6, 1e-4, -40.0, -39.0)
    };
    let options = FullOptions {
        geometry: geo,
        ..FullOptions::tangent(1.5)
    };
    let sim = FullMethod::new(
        TrackRef::Flexible(&s.model),
        &s.vehicle,
        &s.contact,
        spec,
        options,
    )
    .unwrap();
    for rec in sim.contact_records() {
        let (st, cands) = s.contact.tables[rec.wheelset]
            .query(rec.rail, &rec.wheelset_pose, &rec.rail_pose)
            .unwrap();
        assert_eq!(st, rec.pair_state);
        let cand = if rec.slot == 0 {
            cands.tread
        } else {
            cands.flange
        }
        .unwrap();
        assert_eq!(cand, rec.candidate);
        let approach = (rec.normal / cand.c_h).powf(2.0 / 3.0);
        let (a, b) = cand.semi_axes(approach);
        let tp = TangentialPatch {
            a: a.max(1e-5),
            b: b.max(1e-5),
            normal_load: rec.normal,
            friction: s.contact.friction,
            shear_modulus: s.contact.elastic.shear_modulus(),
            poisson: s.contact.elastic.poisson,
        };
        let f = fastsim(&tp, &Creepage { ..rec.creepage }, &rec.grid);
        assert_eq!(
            (f.fx, f.fy, f.mz),
            (rec.forces.fx, rec.forces.fy, rec.forces.mz)
        );
    }
}

#[test]
fn seed_curved_case_stays_below_nadal_and_voids_raise_track_forces_on_both_rails() {
    // Seed Table 4: R 800 m at 100 mph (cant deficiency 232 mm), 60 kN/mm.
    let case = |voids: &str| {
        CaseFile::from_yaml(&format!("vehicle: class91\nspeed: 100 mph\nradius: 800 m\ncant: 150 mm\n{voids}outputs: {{histories: false}}\n"), "t")
            .unwrap()
    };
    let void = run_case(&case("voids: [{sleeper: 25, gap: 7 mm}]\n"), None).unwrap();
    let nominal = run_case(&case(""), None).unwrap();
    let (fv, fn_) = (&void.result, &nominal.result);
    let y_over_q = |r: &RunResult| r.maxima[Quantity::DerailmentQuotient].value;
    println!(
        "Y/Q void {:.3} nominal {:.3}; D {:.0} mm",
        y_over_q(fv),
        y_over_q(fn_),
        void.summary.cant_deficiency_mm
    );
    assert!(
        y_over_q(fv) < 0.6 && y_over_q(fn_) < 0.6,
        "well below the Nadal limit 1.2"
    );
    for rail in [0usize, 1] {
        let at =
            |r: &RunResult, i: usize| r.sleepers.iter().find(|s| s.index == i).unwrap().clone();
        let rise = |q: fn(&SleeperMaxima, usize) -> f64| {
            (24..=27).map(|i| q(&at(fv, i), rail)).fold(0.0, f64::max)
                / (24..=27).map(|i| q(&at(fn_, i), rail)).fold(0.0, f64::max)
                - 1.0
        };
        let vertical = rise(|s, r| s[Quantity::BallastForce][r]);
        let lateral = rise(|s, r| s[Quantity::LateralBallastForce][r]);
        println!(
            "rail {rail}: ballast +{:.1} %, lateral ballast +{:.1} %",
            vertical * 100.0,
            lateral * 100.0
        );
        assert!(
            vertical > 0.1 && lateral > 0.0,
            "rail {rail}: {vertical} {lateral}"
        );
    }
}

#[test]
fn the_sharpest_seed_curve_runs_through_the_flange_contact_at_the_section_end() {
    // Seed Table 4: R 550 m at 85 mph, 150 mm cant: D = 251 mm, the
    // largest cant deficiency of the study. Where the leading wheelset
    // leaves the flexible section its high-rail wheel runs deep in the flange
    // root (contact angle 0.54 rad), where the contact angle turns fast with
    // the lateral position; the lagged geometry made the Newton iteration
    // alternate (a contraction of −0.87 per iterate) and the step failed at
    // t = 1.263 s. Aitken-relaxed steps take it through.
    let case = CaseFile::from_yaml(
        "vehicle: class91\nspeed: 85 mph\nradius: 550 m\ncant: 150 mm\noutputs: {histories: false}\n",
        "t",
    )
    .unwrap();
    let out = run_case(&case, None).unwrap();
    let d = out.summary.cant_deficiency_mm;
    let y_over_q = out.summary.max.y_over_q.clone().flatten().unwrap();
    let yq = y_over_q.value;
    let s = out.result.stats;
    println!(
        "D {d:.0} mm, Y/Q {yq:.3}; Newton {} iterations in {} steps, at most {}",
        s.newton_iterations, s.steps, s.newton_max
    );
    assert!((d - 251.0).abs() < 1.0, "D = {d}");
    assert!(yq > 0.2 && yq < 1.2, "Y/Q = {yq}");
    assert_eq!(y_over_q.rail, "high");
}

#[test]
fn the_derailment_quotient_is_the_en14363_two_metre_sliding_mean() {
    // EN 14363 takes Y/Q as its sliding mean over 2 m of track. The
    // summary's `y_over_q` must be that mean, recomputed here independently
    // from the raw Y/Q of every step (histories at the time step): for each
    // wheel and step, the mean of the loaded samples over the last 2 m run,
    // at the window's centre, once the wheel has run 2 m, centres in the
    // monitored zone. The raw one-step peak stays as `y_over_q_peak`.
    let case = CaseFile::from_yaml(
        "vehicle: class91\nspeed: 65 mph\nradius: 550 m\ncant: 150 mm\noutputs: {interval: 0.1 ms}\n",
        "t",
    )
    .unwrap();
    let out = run_case(&case, None).unwrap();
    let table = out.wheel_table().unwrap();
    let f = |name: &str| -> Vec<f64> {
        voidtrack::table::f64s(&table, name)
            .unwrap()
            .into_iter()
            .map(|v| v.unwrap())
            .collect()
    };
    let (x, yq, q) = (f("position_m"), f("y_over_q"), f("contact_force_kn"));
    let wheel: Vec<u32> = table
        .column("wheel")
        .unwrap()
        .u32()
        .unwrap()
        .into_no_null_iter()
        .collect();
    let [z0, z1] = out.summary.monitored_zone_m;
    let wheels = *wheel.iter().max().unwrap() as usize + 1;
    let (mut best, mut raw) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for c in 0..wheels {
        let rows: Vec<usize> = (0..x.len()).filter(|&i| wheel[i] as usize == c).collect();
        let x0 = x[rows[0]];
        for (k, &i) in rows.iter().enumerate() {
            if (z0..=z1).contains(&x[i]) && q[i] > 1.0 {
                raw = raw.max(yq[i]);
            }
            let centre = x[i] - 1.0;
            if x[i] - x0 < 2.0 - 1e-9 || !(z0..=z1).contains(&centre) {
                continue;
            }
            let window: Vec<f64> = rows[..=k]
                .iter()
                .filter(|&&j| x[j] > x[i] - 2.0 + 1e-9 && q[j] > 1.0)
                .map(|&j| yq[j])
                .collect();
            if !window.is_empty() {
                best = best.max(window.iter().sum::<f64>() / window.len() as f64);
            }
        }
    }
    let mean = out.summary.max.y_over_q.clone().flatten().unwrap().value;
    let peak = out
        .summary
        .max
        .y_over_q_peak
        .clone()
        .flatten()
        .unwrap()
        .value;
    println!("(Y/Q)2m {mean:.4} (recomputed {best:.4}), raw peak {peak:.4} ({raw:.4})");
    assert!(
        (mean - best).abs() < 1e-9 * best.abs().max(1.0),
        "{mean} vs {best}"
    );
    assert!((peak - raw).abs() < 1e-9, "{peak} vs {raw}");
    assert!(
        mean < peak,
        "the 2 m mean {mean} is below the raw peak {peak}"
    );
    // The Hertz pressure of the same run, on the high rail's flange root
    // on this sharp curve: a small patch, several GPa (tread contact is
    // about 1 GPa at this load).
    let p0 = out
        .summary
        .max
        .contact_pressure_mpa
        .clone()
        .flatten()
        .unwrap();
    assert!((1000.0..5000.0).contains(&p0.value), "p0 {} MPa", p0.value);
    assert_eq!(p0.rail, "high");
}

/// The full method's maxima converge as the time step is halved (the
/// seed's 800 m curve at 100 mph on 60 kN/mm): every maximum within 1 %
/// between 0.1 and 0.05 ms (0.23 % measured). Until the rail's velocity
/// under a wheel was taken as the rate of the same displacement at both
/// ends of a step (its local compliance under the wheel's load included,
/// `newton::fixed`), the compliant part entered the creepages as a
/// velocity of `2 c Q / dt`, and the lateral wheel and pad forces moved by
/// 6–7 % and the wheel force by 9 % when the step was halved.
#[test]
fn full_mode_maxima_converge_under_time_step_refinement() {
    let run = |dt: &str| {
        let text = format!(
            "vehicle: class91\nspeed: 100 mph\nradius: 800 m\ncant: 150 mm\nballast_stiffness: 60 kN/mm\ndt: {dt}\noutputs: {{histories: false}}\n"
        );
        run_case(&CaseFile::from_yaml(&text, "t").unwrap(), None).unwrap()
    };
    let (coarse, fine) = (run("1e-4 s"), run("5e-5 s"));
    let mut worst = (0.0f64, "");
    for q in Quantity::ALL {
        let (Some(a), Some(b)) = (coarse.result.maxima.get(q), fine.result.maxima.get(q)) else {
            continue;
        };
        let d = (b.value / a.value - 1.0).abs();
        if d > worst.0 {
            worst = (d, q.key());
        }
    }
    println!(
        "largest change of a maximum halving dt: {:.3} % ({})",
        100.0 * worst.0,
        worst.1
    );
    assert!(worst.0 < 0.01, "{worst:?}");
}
