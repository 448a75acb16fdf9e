//! Sleeper standards: every cell of the seed's Table 2 and of 49 CFR 213.109
//! at the limit and one past it, property tests of the checker and the
//! generator against an independent brute-force reading of the rules, bad
//! input, and the `check` / `layouts` commands.

use proptest::prelude::*;
use std::collections::BTreeSet;
use std::path::Path;
use voidtrack::standards::rules::Rule;
use voidtrack::standards::{
    Context, GenerateError, GenerateRequest, Layout, LayoutFile, Radius, RuleKind, Selector, Site,
    Sleeper, Standard, StandardError, generate,
};
use voidtrack::units::{Length, Speed};

use super::cli::voidtrack;

fn nr() -> Standard {
    Standard::resolve("network-rail").unwrap()
}

fn fra() -> Standard {
    Standard::resolve("fra-213-109").unwrap()
}

fn kinds(s: &Standard, layout: &Layout, ctx: &Context) -> BTreeSet<RuleKind> {
    s.check(layout, ctx).unwrap().kinds()
}

fn set(k: &[RuleKind]) -> BTreeSet<RuleKind> {
    k.iter().copied().collect()
}

fn uniform(s: &Standard, pattern: &str) -> Layout {
    s.layout_from_pattern(pattern, Length(0.65), None).unwrap()
}

/// `voids` ineffective sleepers in runs of `run`, runs separated by `sound`
/// sound sleepers, with 5 sound sleepers before and after.
fn packed(voids: usize, run: usize, sound: usize) -> String {
    let mut p = "S".repeat(5);
    let mut placed = 0;
    while placed < voids {
        if placed > 0 {
            p.push_str(&"S".repeat(sound));
        }
        let k = run.min(voids - placed);
        p.push_str(&"V".repeat(k));
        placed += k;
    }
    p.push_str(&"S".repeat(5));
    p
}

fn pad(core: &str) -> String {
    format!("SSSSS{core}SSSSS")
}

// ---------------------------------------------------------------------------
// Table 2, cell by cell (the numbers typed here from the seed, not read from
// the file under test).

/// (band, line speeds in the band to test, in length, consecutive for
/// radius > 800 m and tangent, consecutive for radius <= 800 m)
const TABLE_2: [(&str, [f64; 3], usize, usize, usize); 3] = [
    ("up to 60 mph", [5.0, 30.0, 60.0], 6, 2, 1),
    ("65-100 mph", [60.5, 65.0, 100.0], 3, 1, 1),
    ("105-125 mph", [100.5, 105.0, 125.0], 1, 1, 1),
];
const SEPARATION: usize = 2;
const OPEN: [Radius; 3] = [
    Radius::Tangent,
    Radius::Curve(Length(1200.0)),
    Radius::Curve(Length(800.5)),
];
const TIGHT: [Radius; 3] = [
    Radius::Curve(Length(800.0)),
    Radius::Curve(Length(550.0)),
    Radius::Curve(Length(100.0)),
];

#[test]
fn table_2_every_cell_at_the_limit_and_one_past() {
    use RuleKind::*;
    let s = nr();
    let mut cells = 0;
    for (band, speeds, in_length, c_open, c_tight) in TABLE_2 {
        for (radii, c) in [(OPEN, c_open), (TIGHT, c_tight)] {
            for radius in radii {
                for mph in speeds {
                    let ctx = Context::line_speed(Speed::from_mph(mph), radius);
                    let here = format!("{band}, {mph} mph, {radius}");
                    let v = s.check(&uniform(&s, "SSS"), &ctx).unwrap();
                    assert_eq!(v.speed_band, band, "{here}");
                    let k = |p: &str| kinds(&s, &uniform(&s, p), &ctx);

                    // In length: N packed as tightly as allowed passes, N + 1 fails it alone.
                    assert_eq!(k(&packed(in_length, c, SEPARATION)), set(&[]), "{here}");
                    assert_eq!(
                        k(&packed(in_length + 1, c, SEPARATION)),
                        set(&[InLength]),
                        "{here}"
                    );
                    // The length is 60 ft = 18.288 m: a void 28 spacings
                    // (18.2 m) after the first of N is in its window, 29
                    // spacings (18.85 m) is not. (An 18 m window would not
                    // count the first.)
                    let mut flags = vec![false; 40];
                    let block = packed(in_length, c, SEPARATION);
                    for (i, ch) in block[5..block.len() - 5].chars().enumerate() {
                        flags[i] = ch == 'V';
                    }
                    let mut near = flags.clone();
                    near[28] = true;
                    let mut far = flags.clone();
                    far[29] = true;
                    let lay =
                        |f: &[bool]| Layout::from_flags(f, Length(0.65), Length(0.007)).unwrap();
                    assert_eq!(kinds(&s, &lay(&near), &ctx), set(&[InLength]), "{here}");
                    assert_eq!(kinds(&s, &lay(&far), &ctx), set(&[]), "{here}");
                    // The window is closed: sleeper 28 moved to exactly 60 ft
                    // from sleeper 0 is in its window; 1 mm further it is not.
                    for (x, expect) in [(18.288, set(&[InLength])), (18.289, set(&[]))] {
                        let mut sleepers = lay(&near).sleepers().to_vec();
                        sleepers[28].position = Length(x);
                        let l = Layout::new(sleepers, "measured").unwrap();
                        assert_eq!(kinds(&s, &l, &ctx), expect, "{here}, void at {x} m");
                    }

                    // Consecutive: a run of c passes, c + 1 fails (and also
                    // breaks in length where c + 1 > N).
                    assert_eq!(k(&pad(&"V".repeat(c))), set(&[]), "{here}");
                    let expect = if c < in_length {
                        set(&[Consecutive])
                    } else {
                        set(&[InLength, Consecutive])
                    };
                    assert_eq!(k(&pad(&"V".repeat(c + 1))), expect, "{here}");

                    // Separation: V S S V passes it, V S V breaks it (both
                    // also break in length where N = 1); runs of c likewise.
                    for run in 1..=c {
                        let r = "V".repeat(run);
                        let ok = k(&pad(&format!("{r}SS{r}")));
                        assert!(!ok.contains(&Separation), "{here}: {ok:?}");
                        assert_eq!(ok.is_empty(), 2 * run <= in_length, "{here}: {ok:?}");
                        let bad = k(&pad(&format!("{r}S{r}")));
                        let expect = if 2 * run <= in_length {
                            set(&[Separation])
                        } else {
                            set(&[InLength, Separation])
                        };
                        assert_eq!(bad, expect, "{here}");
                    }
                    cells += 1;
                }
            }
        }
    }
    assert_eq!(cells, 3 * 2 * 3 * 3);
    // Above the last band: an error, not a pass.
    let e = s
        .check(
            &uniform(&s, "SSS"),
            &Context::line_speed(Speed::from_mph(125.5), Radius::Tangent),
        )
        .unwrap_err();
    assert!(
        e.to_string().contains("outside the standard's range"),
        "{e}"
    );
}

#[test]
fn table_2_violations_say_where() {
    let s = nr();
    let ctx = Context::line_speed(Speed::from_mph(90.0), Radius::Tangent);
    let v = s.check(&uniform(&s, "SSSVSVSS"), &ctx).unwrap();
    assert_eq!(v.violations.len(), 1);
    let x = &v.violations[0];
    assert_eq!(x.rule, RuleKind::Separation);
    assert_eq!(x.sleepers, vec![3, 5]);
    assert!(x.message.contains("sleeper 3 (1.95 m)"), "{}", x.message);
    assert!(x.message.contains("sleeper 5 (3.25 m)"), "{}", x.message);
}

// ---------------------------------------------------------------------------
// 49 CFR 213.109(b)(4), cell by cell.

/// (class, minimum for tangent and curves <= 2 deg, for turnouts and curves > 2 deg)
const FRA_TABLE: [(u32, usize, usize); 5] =
    [(1, 5, 6), (2, 8, 9), (3, 8, 10), (4, 12, 14), (5, 12, 14)];
/// 49 CFR 213.9(a) freight speed of each class, mph.
const FRA_FREIGHT_MPH: [f64; 5] = [10.0, 25.0, 40.0, 60.0, 80.0];
const W39FT: f64 = 39.0 * 0.3048;

fn fra_sites() -> [(Site, bool); 6] {
    let plain = |r| (Site::plain(r), false);
    [
        plain(Radius::Tangent),
        plain(Radius::curve_m(2000.0)),
        plain(Radius::curve_m(873.5)),               // 1.9994 deg
        (Site::plain(Radius::curve_m(873.0)), true), // 2.0005 deg
        (Site::plain(Radius::curve_m(500.0)), true),
        (
            Site {
                radius: Radius::Tangent,
                turnout: true,
            },
            true,
        ),
    ]
}

#[test]
fn fra_table_every_cell_at_the_limit_and_one_past() {
    let s = fra();
    for (k, (class, low, high)) in FRA_TABLE.into_iter().enumerate() {
        for (site, sharp) in fra_sites() {
            let min = if sharp { high } else { low };
            let here = format!("class {class}, {site:?}");
            for selector in [
                Selector::TrackClass(class),
                Selector::LineSpeed(Speed::from_mph(FRA_FREIGHT_MPH[k])),
            ] {
                let ctx = Context { selector, site };
                // (a) a layout exactly one segment long (20 ties over 39 ft):
                // the only window holds every tie.
                let one = |sound: usize| {
                    let p = format!("{}{}", "S".repeat(sound), "V".repeat(20 - sound));
                    s.layout_from_pattern(&p, Length(W39FT / 19.0), None)
                        .unwrap()
                };
                assert!(s.check(&one(min), &ctx).unwrap().compliant, "{here}");
                let v = s.check(&one(min - 1), &ctx).unwrap();
                assert_eq!(v.kinds(), set(&[RuleKind::MinEffective]), "{here}");
                assert_eq!(
                    (v.violations[0].found, v.violations[0].limit),
                    (min as u32 - 1, min as u32)
                );
                // (b) 60 ties at 0.65 m: a window starting just past a tie
                // holds 18 ties (18 x 0.65 = 11.70 <= 11.89 m), so a block of
                // 18 - min defective ties leaves exactly min.
                let block = |d: usize| {
                    uniform(
                        &s,
                        &format!("{}{}{}", "S".repeat(20), "V".repeat(d), "S".repeat(40 - d)),
                    )
                };
                assert!(s.check(&block(18 - min), &ctx).unwrap().compliant, "{here}");
                assert_eq!(
                    kinds(&s, &block(19 - min), &ctx),
                    set(&[RuleKind::MinEffective]),
                    "{here}"
                );
            }
        }
    }
    let e = s
        .check(
            &uniform(&s, &"S".repeat(30)),
            &Context::line_speed(Speed::from_mph(80.5), Radius::Tangent),
        )
        .unwrap_err();
    assert!(
        e.to_string().contains("outside the standard's range"),
        "{e}"
    );
    let e = s
        .check(
            &uniform(&s, &"S".repeat(30)),
            &Context::track_class(6, Radius::Tangent),
        )
        .unwrap_err();
    assert!(e.to_string().contains("1, 2, 3, 4, 5"), "{e}");
}

#[test]
fn fra_segments_slide_the_conservative_reading() {
    // Class 1 tangent, min 5: 14 defective ties at sleepers 12..=25 straddle
    // the boundary of fixed 39 ft segments counted from sleeper 0 ([0, W]
    // holds 7 of them, [W, 2W] the other 7: 12 and 11 effective), but the
    // window just past sleeper 11 holds 12..=29 with only 4 effective.
    let s = fra();
    let p = format!("{}{}{}", "S".repeat(12), "V".repeat(14), "S".repeat(34));
    let l = uniform(&s, &p);
    let v = s
        .check(&l, &Context::track_class(1, Radius::Tangent))
        .unwrap();
    assert_eq!(v.kinds(), set(&[RuleKind::MinEffective]));
    assert_eq!(v.violations.len(), 1);
    assert_eq!(v.violations[0].found, 4);
    assert_eq!(v.violations[0].sleepers, (12..=25).collect::<Vec<_>>());
    let fixed = |lo: f64, hi: f64| {
        (0..60)
            .filter(|&i| {
                let x = i as f64 * 0.65;
                x >= lo && x <= hi && !(12..=25).contains(&i)
            })
            .count()
    };
    assert!(fixed(0.0, W39FT) >= 5 && fixed(W39FT, 2.0 * W39FT) >= 5);
}

// ---------------------------------------------------------------------------
// An independent reading of the rules, by brute force, for the properties.

fn tol(w: f64) -> f64 {
    1e-9 * w.max(1.0)
}

/// The violated rule kinds by the definitions in the issue, evaluated
/// directly: every window that starts at an ineffective sleeper (in length),
/// run lengths, neighbouring runs, and every window start between events
/// (min effective: the count only changes where a sleeper enters or leaves).
fn reference(rules: &[Rule], p: &[f64], v: &[bool]) -> BTreeSet<RuleKind> {
    let n = p.len();
    let mut out = BTreeSet::new();
    for rule in rules {
        let broken = match rule {
            Rule::InLength(r) => {
                let w = r.window.0 + tol(r.window.0);
                (0..n).filter(|&i| v[i]).any(|i| {
                    (0..n)
                        .filter(|&k| v[k] && p[k] >= p[i] && p[k] - p[i] <= w)
                        .count()
                        > r.max as usize
                })
            }
            Rule::Consecutive(r) => {
                (0..n).any(|i| (i..n).take_while(|&k| v[k]).count() > r.max as usize)
            }
            Rule::Separation(r) => {
                let ineffective: Vec<usize> = (0..n).filter(|&i| v[i]).collect();
                ineffective.windows(2).any(|w| {
                    let sound = w[1] - w[0] - 1;
                    sound >= 1 && sound < r.min_sound as usize
                })
            }
            Rule::MinEffective(r) => {
                let w = r.window.0;
                let t = tol(w);
                let (x0, xl) = (p[0], p[n - 1]);
                let mut events: Vec<f64> = p.iter().flat_map(|&x| [x, x - w]).collect();
                events.push(x0);
                events.push(xl - w);
                events.retain(|&x| x >= x0 - t && x <= xl - w + t);
                events.sort_by(f64::total_cmp);
                let mut starts = events.clone();
                for e in events.windows(2) {
                    starts.push(0.5 * (e[0] + e[1]));
                }
                starts.iter().any(|&x| {
                    // Closed window [x, x + w]; a start within tolerance of a
                    // sleeper is that sleeper's own window.
                    (0..n)
                        .filter(|&k| !v[k] && p[k] >= x - t && p[k] <= x + w + t)
                        .count()
                        < r.min as usize
                })
            }
        };
        if broken {
            out.insert(rule.kind());
        }
    }
    out
}

fn reference_check(s: &Standard, layout: &Layout, ctx: &Context) -> BTreeSet<RuleKind> {
    let cell = s.select(ctx.selector, ctx.site).unwrap();
    reference(
        &cell.rule_set.rules,
        &layout.positions(),
        &layout.ineffective(s.ineffective.void_gap),
    )
}

#[test]
fn reference_agrees_on_the_hand_examples() {
    // The reference itself against the examples.
    let s = nr();
    let ctx = Context::line_speed(Speed::from_mph(90.0), Radius::Tangent);
    assert_eq!(
        reference_check(&s, &uniform(&s, "SVSVS"), &ctx),
        set(&[RuleKind::Separation])
    );
    assert_eq!(reference_check(&s, &uniform(&s, "SVSSVS"), &ctx), set(&[]));
    assert_eq!(
        reference_check(&s, &uniform(&s, "SVVS"), &ctx),
        set(&[RuleKind::Consecutive])
    );
}

/// A random context of one of the two standards (0: NR, 1: FRA).
fn context_strategy() -> impl Strategy<Value = (usize, Context)> {
    let radii = prop_oneof![
        Just(Radius::Tangent),
        Just(Radius::curve_m(1200.0)),
        Just(Radius::curve_m(800.0)),
        Just(Radius::curve_m(873.0)),
        Just(Radius::curve_m(550.0)),
    ];
    (0usize..2, 1u32..=5, 0usize..3, radii, any::<bool>()).prop_map(
        |(which, class, band, radius, turnout)| {
            if which == 0 {
                let mph = [45.0, 80.0, 125.0][band];
                (0, Context::line_speed(Speed::from_mph(mph), radius))
            } else {
                (
                    1,
                    Context {
                        selector: Selector::TrackClass(class),
                        site: Site { radius, turnout },
                    },
                )
            }
        },
    )
}

/// A measured layout of 20..70 sleepers: spacing 0.60..0.70 m with
/// centimetre jitter, gaps among 0, 3, 6.99, 7 and 12 mm, some marked.
fn layout_strategy() -> impl Strategy<Value = Layout> {
    (20usize..70, 60u32..70, 0.0f64..0.5).prop_flat_map(|(n, cm, density)| {
        proptest::collection::vec((0u32..3, 0.0f64..1.0, 0usize..5, 0.0f64..1.0), n).prop_map(
            move |cells| {
                let mut x = 0.0;
                let sleepers = cells
                    .iter()
                    .map(|&(jitter, u, g, m)| {
                        let s = Sleeper {
                            position: Length(x),
                            gap: Length(if u < density {
                                [0.0, 0.003, 0.00699, 0.007, 0.012][g]
                            } else {
                                0.0
                            }),
                            marked_ineffective: u < density && m < 0.2,
                        };
                        x += (cm + jitter) as f64 / 100.0;
                        s
                    })
                    .collect();
                Layout::new(sleepers, "generated").unwrap()
            },
        )
    })
}

fn standards() -> [Standard; 2] {
    [nr(), fra()]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn checker_agrees_with_the_reference((which, ctx) in context_strategy(), layout in layout_strategy()) {
        let s = &standards()[which];
        let got = s.check(&layout, &ctx);
        prop_assume!(got.is_ok()); // NR has no turnout band
        prop_assert_eq!(got.unwrap().kinds(), reference_check(s, &layout, &ctx));
    }

    #[test]
    fn adding_a_void_never_cures((which, ctx) in context_strategy(), layout in layout_strategy(), pick in 0.0f64..1.0) {
        let s = &standards()[which];
        let Ok(before) = s.check(&layout, &ctx) else { return Ok(()); };
        prop_assume!(!before.compliant);
        let sound: Vec<usize> = layout.ineffective(s.ineffective.void_gap)
            .iter().enumerate().filter(|(_, v)| !**v).map(|(i, _)| i).collect();
        prop_assume!(!sound.is_empty());
        let i = sound[((pick * sound.len() as f64) as usize).min(sound.len() - 1)];
        let after = s.check(&layout.with_void(i, s.ineffective.void_gap), &ctx).unwrap();
        prop_assert!(!after.compliant, "voiding sleeper {} cured {:?}", i, before.violations);
    }

    #[test]
    fn max_compliant_speed_agrees_with_check((which, ctx) in context_strategy(), layout in layout_strategy()) {
        let s = &standards()[which];
        let Ok(max) = s.max_compliant_speed(&layout, ctx.site) else { return Ok(()); };
        for band in &s.speed_bands {
            for v in [band.up_to, Speed(0.5 * (band.above.0 + band.up_to.0))] {
                let c = Context { selector: Selector::LineSpeed(v), site: ctx.site };
                let ok = s.check(&layout, &c).unwrap().compliant;
                match max {
                    Some(m) if band.up_to == m => prop_assert!(ok, "fails in its own max band {}", band.name),
                    Some(m) if band.up_to.0 > m.0 => prop_assert!(!ok, "complies faster than max, {}", band.name),
                    None => prop_assert!(!ok, "complies although max is none, {}", band.name),
                    // Both shipped standards get stricter with speed: slower bands comply too.
                    Some(_) => prop_assert!(ok, "fails in slower band {}", band.name),
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn generated_compliant_layouts_pass((which, ctx) in context_strategy(), n in 30usize..90, seed in any::<u64>()) {
        let s = &standards()[which];
        prop_assume!(s.select(ctx.selector, ctx.site).is_ok());
        let mut req = GenerateRequest::new(ctx, n);
        req.seed = seed;
        let out = generate(s, &req).unwrap();
        prop_assert!(!out.is_empty());
        prop_assert_eq!(&out[0].name, "fullest");
        for g in &out {
            prop_assert_eq!(g.layout.len(), n);
            prop_assert_eq!(g.violates, None);
            prop_assert!(reference_check(s, &g.layout, &ctx).is_empty(), "{} {}", g.name, g.layout.pattern(s.ineffective.void_gap));
        }
    }

    #[test]
    fn generated_violating_layouts_fail_exactly_the_named_rule((which, ctx) in context_strategy(), n in 30usize..90, seed in any::<u64>()) {
        let s = &standards()[which];
        let Ok(cell) = s.select(ctx.selector, ctx.site) else { return Ok(()); };
        let kinds: Vec<RuleKind> = cell.rule_set.rules.iter().map(|r| r.kind()).collect();
        for kind in kinds {
            let mut req = GenerateRequest::new(ctx, n);
            req.seed = seed;
            req.count = 4;
            req.violate = Some(kind);
            // Only Table 2's 105-125 mph column cannot break a rule alone:
            // with one ineffective sleeper per 60 ft, a run of two or two
            // runs one sleeper apart also break in_length.
            let isolable = !(cell.speed_band.name == "105-125 mph"
                && matches!(kind, RuleKind::Consecutive | RuleKind::Separation));
            match generate(s, &req) {
                Ok(out) => {
                    prop_assert!(isolable, "{} {:?}", cell.speed_band.name, kind);
                    for g in &out {
                        prop_assert_eq!(g.violates, Some(kind));
                        prop_assert_eq!(reference_check(s, &g.layout, &ctx), set(&[kind]), "{}", g.name);
                        let v = s.check(&g.layout, &ctx).unwrap();
                        prop_assert!(v.violations.iter().all(|x| x.margin() == 1), "{:?}", v.violations);
                    }
                }
                Err(GenerateError::CannotIsolate { .. }) => prop_assert!(!isolable, "{:?}", kind),
                Err(e) => prop_assert!(false, "{}", e),
            }
        }
    }
}

// ---------------------------------------------------------------------------
// Bad input: a clear error naming what and where, never a panic.

const GOOD: &str = include_str!("../../standards/network-rail-ineffective-sleepers.yaml");

#[test]
fn bad_standard_files() {
    let err = |text: &str| Standard::parse(text, "bad.yaml").unwrap_err().to_string();
    let e = err("name: [network-rail\n");
    assert!(e.starts_with("bad.yaml"), "{e}");
    let e = err(&GOOD.replace("consecutive: {max: 2}", "consecutive: {max: 2, per: 60 ft}"));
    assert!(
        e.contains("per") && e.contains("rule_sets[0].rules[1]"),
        "{e}"
    );
    let e = err(&GOOD.replace("name: network-rail", "name: network-rail\nowner: NR"));
    assert!(e.contains("unknown field `owner`"), "{e}");
    let e = err(&GOOD.replace(
        "max: 6, window: &length 60 ft",
        "max: 6, window: &length -60 ft",
    ));
    assert!(
        e.contains("rule_sets[0].rules[0].in_length.window") && e.contains("0.1 to 1000 m"),
        "{e}"
    );
    let e = err(&GOOD.replace("{max: 3, window: *length}", "{max: three, window: *length}"));
    assert!(e.contains("rule_sets[2].rules[0]"), "{e}");
    let e = err(&GOOD.replace("up_to: 125 mph", "up_to: 125 kN"));
    assert!(
        e.contains("speed_bands[2].up_to") && e.contains("force"),
        "{e}"
    );
    let e = err(&GOOD.replace("void_gap: 7 mm", "void_gap: -7 mm"));
    assert!(
        e.contains("ineffective.void_gap") && e.contains("0.1 to 50 mm"),
        "{e}"
    );
}

#[test]
fn bad_layouts_and_contexts() {
    let s = nr();
    let e = Layout::from_csv("sleeper,position_m,gap_mm\n0,0,0\n1,0.65,-3\n", "site.csv")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("site.csv: line 3, column 3 (`gap_mm`)") && e.contains("negative"),
        "{e}"
    );
    let e = Layout::from_csv("sleeper,position_m,gap_mm\n", "site.csv")
        .unwrap_err()
        .to_string();
    assert!(e.contains("empty"), "{e}");
    let e = s
        .layout_from_pattern("", Length(0.65), None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("empty"), "{e}");
    let l = uniform(&s, "SSVSS");
    for mph in [130.0, 0.0, -10.0] {
        let e = s
            .check(
                &l,
                &Context::line_speed(Speed::from_mph(mph), Radius::Tangent),
            )
            .unwrap_err();
        assert!(
            matches!(
                e,
                StandardError::SpeedOutOfRange { .. } | StandardError::SpeedNotPositive { .. }
            ),
            "{e}"
        );
    }
    let e = s
        .check(&l, &Context::track_class(3, Radius::Tangent))
        .unwrap_err();
    assert!(e.to_string().contains("line speed"), "{e}");
    let e = s
        .check(
            &l,
            &Context {
                selector: Selector::LineSpeed(Speed::from_mph(50.0)),
                site: Site {
                    radius: Radius::Tangent,
                    turnout: true,
                },
            },
        )
        .unwrap_err();
    assert!(e.to_string().contains("turnouts"), "{e}");
    // FRA needs a layout at least one 39 ft segment long.
    let f = fra();
    let e = f
        .check(
            &uniform(&f, "SSSSS"),
            &Context::track_class(1, Radius::Tangent),
        )
        .unwrap_err();
    assert!(e.to_string().contains("11.887 m segment"), "{e}");
}

// ---------------------------------------------------------------------------
// The commands.

/// Runs `voidtrack` in `dir` with `line` split at whitespace (quantities
/// are written without spaces: `90mph`).
fn run(dir: &Path, line: &str) -> (Option<i32>, String, String) {
    run_args(dir, &line.split_whitespace().collect::<Vec<_>>())
}

fn run_args(dir: &Path, args: &[&str]) -> (Option<i32>, String, String) {
    let out = voidtrack().current_dir(dir).args(args).output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn json(out: &str) -> serde_json::Value {
    serde_json::from_str(out).unwrap_or_else(|e| panic!("{e}: {out}"))
}

fn keys(v: &serde_json::Value) -> BTreeSet<&str> {
    v.as_object().unwrap().keys().map(|k| k.as_str()).collect()
}

#[test]
fn check_exit_codes_and_readable_verdict() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let nr = "check --standard network-rail --radius 1200m";
    let (code, out, _) = run(d, &format!("{nr} --layout SSVSSVSS --line-speed 90mph"));
    assert_eq!(code, Some(0), "{out}");
    assert!(
        out.contains("COMPLIANT") && out.contains("65-100 mph"),
        "{out}"
    );
    assert!(
        out.contains("max compliant line speed here: 100 mph"),
        "{out}"
    );
    let (code, out, _) = run(d, &format!("{nr} --layout SSVSVSS --line-speed 145km/h"));
    assert_eq!(code, Some(1), "{out}");
    assert!(out.contains("NOT COMPLIANT"), "{out}");
    assert!(
        out.contains("separation: ineffective sleeper 2 (1.30 m) and sleeper 4 (2.60 m)"),
        "{out}"
    );
    for (extra, needle) in [
        (
            "--layout SSVSS --line-speed 130mph",
            "outside the standard's range",
        ),
        ("--layout SSXSS --line-speed 90mph", "not a layout string"),
        ("--layout SSVSS --line-speed 90kN", "force"),
        ("--layout SSVSS --track-class 3", "line speed"),
    ] {
        let (code, _, err) = run(d, &format!("{nr} {extra}"));
        assert_eq!(code, Some(2), "{extra}");
        assert!(err.contains(needle), "{extra}: {err}");
    }
    let (code, _, err) = run_args(
        d,
        &[
            "check",
            "--standard",
            "network-rail",
            "--radius",
            "tangent",
            "--line-speed",
            "90mph",
            "--layout",
            "",
        ],
    );
    assert_eq!(code, Some(2));
    assert!(err.contains("empty"), "{err}");
    let (code, _, err) = run(
        d,
        "check --standard network-rail --radius=-800m --layout S --line-speed 90mph",
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("must be 100 m to 100 km") && err.contains("magnitude"),
        "{err}"
    );
}

#[test]
fn check_json_fields() {
    let dir = tempfile::tempdir().unwrap();
    let nr = "check --standard network-rail --line-speed 50mph --radius tangent --json --layout";
    let (code, out, _) = run(dir.path(), &format!("{nr} SSVVVSS"));
    assert_eq!(code, Some(1));
    let j = json(&out);
    assert_eq!(
        keys(&j),
        [
            "standard",
            "compliant",
            "violations",
            "max_compliant_speed_mph"
        ]
        .into()
    );
    assert_eq!(j["standard"], "network-rail");
    assert_eq!(j["compliant"], false);
    assert_eq!(j["max_compliant_speed_mph"], serde_json::Value::Null);
    let v = &j["violations"][0];
    assert_eq!(keys(v), ["rule", "sleepers", "message"].into());
    assert_eq!(v["rule"], "consecutive");
    assert_eq!(v["sleepers"], serde_json::json!([2, 3, 4]));
    let (code, out, _) = run(dir.path(), &format!("{nr} SSVVSS"));
    assert_eq!(code, Some(0));
    let j = json(&out);
    assert_eq!(j["compliant"], true);
    assert_eq!(j["violations"], serde_json::json!([]));
    assert_eq!(j["max_compliant_speed_mph"], 60);
}

#[test]
fn check_csv_layout_and_fra_class() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // 20 ties over 39 ft, 6 of them hanging 8 mm, 2 marked: 12 effective.
    let mut csv = String::from("sleeper,position_m,gap_mm,status\n");
    for i in 0..20 {
        let (gap, status) = match i {
            3..=8 => (8.0, ""),
            12 | 13 => (0.0, "ineffective"),
            _ => (0.0, "sound"),
        };
        csv.push_str(&format!(
            "{i},{:.4},{gap},{status}\n",
            i as f64 * W39FT / 19.0
        ));
    }
    std::fs::write(d.join("site.csv"), &csv).unwrap();
    let fra =
        "check --standard fra-213-109 --layout site.csv --track-class 4 --radius tangent --json";
    let (code, out, err) = run(d, fra);
    assert_eq!(code, Some(0), "{out}{err}");
    assert_eq!(json(&out)["max_compliant_speed_mph"], 80);
    // In a turnout class 4 needs 14; class 3 needs 10 (12 effective: complies).
    let (code, out, _) = run(d, &format!("{fra} --turnout"));
    assert_eq!(code, Some(1), "{out}");
    let j = json(&out);
    assert_eq!(j["violations"][0]["rule"], "min_effective");
    assert_eq!(
        j["violations"][0]["sleepers"],
        serde_json::json!([3, 4, 5, 6, 7, 8, 12, 13])
    );
    assert_eq!(j["max_compliant_speed_mph"], 40);
    // --spacing makes no sense for a measured layout.
    let (code, _, err) = run(d, &format!("{fra} --spacing 0.6m"));
    assert_eq!(code, Some(2));
    assert!(err.contains("--spacing"), "{err}");
    // A bad row: file, line and column named.
    std::fs::write(
        d.join("bad.csv"),
        "sleeper,position_m,gap_mm\n0,0,0\n1,0.65,-1\n",
    )
    .unwrap();
    let (code, _, err) = run(d, &fra.replace("site.csv", "bad.csv"));
    assert_eq!(code, Some(2));
    assert!(
        err.contains("bad.csv: line 3, column 3 (`gap_mm`)"),
        "{err}"
    );
    // Too short for one 39 ft segment.
    let (code, _, err) = run(d, &fra.replace("site.csv", "SSSVSSS"));
    assert_eq!(code, Some(2));
    assert!(err.contains("segment"), "{err}");
}

#[test]
fn check_bad_standard_files() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("broken.yaml"), "name: [x\n").unwrap();
    std::fs::write(
        d.join("extra.yaml"),
        GOOD.replace("title:", "colour: red\ntitle:"),
    )
    .unwrap();
    for (file, needle) in [
        ("broken.yaml", "broken.yaml"),
        ("extra.yaml", "unknown field `colour`"),
        ("missing.yaml", "built-in: network-rail, fra-213-109"),
    ] {
        let line =
            format!("check --standard {file} --layout SVS --line-speed 50mph --radius tangent");
        let (code, _, err) = run(d, &line);
        assert_eq!(code, Some(2), "{file}");
        assert!(err.contains(needle), "{file}: {err}");
    }
}

#[test]
fn layouts_writes_verified_deterministic_yaml() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let cmd = "layouts --standard network-rail --line-speed 60mph --radius tangent --sleepers 40 --count 6";
    let (code, out, err) = run(d, &format!("{cmd} --seed 7 --out a.yaml"));
    assert_eq!(code, Some(0), "{out}{err}");
    assert!(out.contains("written to a.yaml"), "{out}");
    run(d, &format!("{cmd} --seed 7 --out b.yaml"));
    run(d, &format!("{cmd} --seed 8 --out c.yaml"));
    let read = |f: &str| std::fs::read_to_string(d.join(f)).unwrap();
    assert_eq!(read("a.yaml"), read("b.yaml"), "same seed, same file");
    assert_ne!(read("a.yaml"), read("c.yaml"));
    let file = LayoutFile::parse(&read("a.yaml"), "a.yaml").unwrap();
    assert_eq!(file.standard, "network-rail");
    assert_eq!(file.context.speed_band, "up to 60 mph");
    assert_eq!(file.context.line_speed_mph, Some(60.0));
    assert_eq!(file.layouts.len(), 6);
    let names: Vec<&str> = file.layouts.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(
        &names[..3],
        &["fullest", "seed-one-void", "seed-three-void"]
    );
    assert_eq!(
        file.layouts[2].layout,
        format!("{}VSSVSSV{}", "S".repeat(16), "S".repeat(17))
    );
    let s = nr();
    let ctx = Context::line_speed(Speed::from_mph(60.0), Radius::Tangent);
    for i in 0..file.layouts.len() {
        assert_eq!(file.layouts[i].violates, None);
        let l = file.layout(i).unwrap();
        assert!(
            s.check(&l, &ctx).unwrap().compliant,
            "{}",
            file.layouts[i].name
        );
    }
}

#[test]
fn layouts_violate_one_rule_or_say_why_not() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let line = "layouts --standard network-rail --line-speed 90mph --radius 600m --sleepers 30 \
                --violate in_length --count 3 --out v.yaml";
    let (code, out, err) = run(d, line);
    assert_eq!(code, Some(0), "{out}{err}");
    let text = std::fs::read_to_string(d.join("v.yaml")).unwrap();
    let file = LayoutFile::parse(&text, "v.yaml").unwrap();
    assert_eq!(file.context.violate, Some(RuleKind::InLength));
    assert_eq!(file.layouts.len(), 3);
    let s = nr();
    let ctx = Context::line_speed(Speed::from_mph(90.0), Radius::curve_m(600.0));
    for (i, r) in file.layouts.iter().enumerate() {
        assert_eq!(r.violates, Some(RuleKind::InLength));
        let l = file.layout(i).unwrap();
        assert_eq!(kinds(&s, &l, &ctx), set(&[RuleKind::InLength]));
    }
    for (line, needle) in [
        (
            "--standard network-rail --line-speed 125mph --radius tangent --violate consecutive",
            "cannot be broken alone",
        ),
        (
            "--standard fra-213-109 --track-class 2 --radius tangent --violate separation",
            "no `separation` rule",
        ),
        (
            "--standard network-rail --line-speed 90mph --radius tangent --violate too_many",
            "in_length, consecutive",
        ),
        (
            "--standard network-rail --line-speed 126mph --radius tangent",
            "outside the standard's range",
        ),
    ] {
        let (code, _, err) = run(d, &format!("layouts {line} --sleepers 40 --out w.yaml"));
        assert_eq!(code, Some(2), "{line}");
        assert!(err.contains(needle), "{line}: {err}");
        assert!(!d.join("w.yaml").exists(), "{line}");
    }
}
