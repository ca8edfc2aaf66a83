//! `machining.nc` re-read by a small RS-274 interpreter written here (words, modal groups,
//! comments): the cut stays within its tolerance of the exact offset path at r_p, the
//! approach and retract stay clear of the part, the feed is what was asked, the header says
//! units, tool, datum and frame; and the STL header holds the name and "mm".

mod common;

use std::f64::consts::TAU;

use camdesign::{Bend, CamLaw, LiftCurve, OscarParams, Segment, oscar, polyline};
use export::gcode::{self, GcodeParams};
use export::toolpath::{self, Table};

/// One motion the interpreter executed: from and to (A deg, Z mm), its mode and feed.
#[derive(Debug, Clone, Copy)]
struct Move {
    from: (f64, f64),
    to: (f64, f64),
    rapid: bool,
    inverse_time: bool,
    feed: f64,
}

/// What the interpreter saw.
struct Run {
    moves: Vec<Move>,
    comments: Vec<String>,
    metric: bool,
    absolute: bool,
    ended: bool,
}

/// Interprets the program: `%` lines, `(…)` comments, words `<letter><number>`; modal group
/// 1 (G0, G1), units (G20/G21), distance mode (G90/G91), feed mode (G93/G94); `F` modal in
/// G94 and required on every G1 in G93; `M30` ends it.
fn interpret(text: &str) -> Run {
    let mut run = Run {
        moves: Vec::new(),
        comments: Vec::new(),
        metric: false,
        absolute: false,
        ended: false,
    };
    let (mut a, mut z) = (f64::NAN, f64::NAN);
    let mut motion: Option<u32> = None;
    let mut inverse_time = false;
    let mut feed = f64::NAN;
    for (n, raw) in text.lines().enumerate() {
        assert!(raw.is_ascii(), "line {n}: not ASCII");
        let mut line = String::new();
        let mut rest = raw;
        while let Some(i) = rest.find('(') {
            line.push_str(&rest[..i]);
            let j = rest[i..].find(')').expect("closed comment") + i;
            let c = &rest[i + 1..j];
            assert!(!c.contains('('), "line {n}: nested comment");
            run.comments.push(c.to_string());
            rest = &rest[j + 1..];
        }
        line.push_str(rest);
        let line = line.trim();
        if line.is_empty() || line == "%" {
            continue;
        }
        assert!(!run.ended, "line {n}: after the end");
        let mut words: Vec<(char, f64)> = Vec::new();
        let chars: Vec<char> = line.chars().filter(|c| !c.is_whitespace()).collect();
        let mut i = 0;
        while i < chars.len() {
            let letter = chars[i].to_ascii_uppercase();
            assert!(letter.is_ascii_alphabetic(), "line {n}: {line}");
            let mut j = i + 1;
            while j < chars.len() && (chars[j].is_ascii_digit() || "+-.".contains(chars[j])) {
                j += 1;
            }
            let v: f64 = chars[i + 1..j].iter().collect::<String>().parse().unwrap();
            words.push((letter, v));
            i = j;
        }
        let (mut na, mut nz, mut f) = (None, None, None);
        for &(l, v) in &words {
            match (l, v as u32) {
                ('G', 0) | ('G', 1) => motion = Some(v as u32),
                ('G', 20) => run.metric = false,
                ('G', 21) => run.metric = true,
                ('G', 90) => run.absolute = true,
                ('G', 91) => run.absolute = false,
                ('G', 93) => inverse_time = true,
                ('G', 94) => inverse_time = false,
                ('M', 30) | ('M', 2) => run.ended = true,
                ('A', _) => na = Some(v),
                ('Z', _) => nz = Some(v),
                ('F', _) => f = Some(v),
                other => panic!("line {n}: word {other:?} not expected"),
            }
        }
        if let Some(v) = f {
            feed = v;
        }
        if na.is_none() && nz.is_none() {
            continue;
        }
        assert!(
            run.metric && run.absolute,
            "line {n}: motion before G21 G90"
        );
        let m = motion.expect("a motion mode");
        if m == 1 {
            if inverse_time {
                assert!(f.is_some(), "line {n}: G93 needs F on every move");
            }
            assert!(feed.is_finite() && feed > 0.0, "line {n}: no feed");
        }
        let to = (na.unwrap_or(a), nz.unwrap_or(z));
        run.moves.push(Move {
            from: (a, z),
            to,
            rapid: m == 0,
            inverse_time,
            feed,
        });
        (a, z) = to;
    }
    run
}

/// Exact distance from `(x, y)` to one segment of the pitch plane (written here again).
fn distance(g: &Segment, x: f64, y: f64) -> f64 {
    match g {
        // the exact smooth segments of a smooth law's path, sampled densely (`common`)
        Segment::Smooth(_) => common::distance_to_segment(g, 1.0, x, y),
        Segment::Line(l) => {
            let (dx, dy) = (l.s1 - l.s0, l.h1 - l.h0);
            let t = (((x - l.s0) * dx + (y - l.h0) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
            (x - l.s0 - t * dx).hypot(y - l.h0 - t * dy)
        }
        Segment::Arc(a) => {
            let on_arc = |px: f64, py: f64| {
                // the point of the circle towards (px, py) lies on the arc when its abscissa is
                // in the span and on the arc's side of the centre
                let up = py >= a.ch;
                let side = if a.bend == Bend::Convex { up } else { !up };
                side && px >= a.s0 && px <= a.s1
            };
            let r = (x - a.cs).hypot(y - a.ch);
            let (px, py) = (
                a.cs + a.radius * (x - a.cs) / r,
                a.ch + a.radius * (y - a.ch) / r,
            );
            let ends = [(a.s0, g.h_start()), (a.s1, g.h_end())];
            let to_ends = ends
                .iter()
                .map(|e| (x - e.0).hypot(y - e.1))
                .fold(f64::MAX, f64::min);
            if on_arc(px, py) {
                (r - a.radius).abs().min(to_ends)
            } else {
                to_ends
            }
        }
    }
}

fn distance_to_path(path: &CamLaw, x: f64, y: f64) -> f64 {
    let p = path.period();
    let mut best = f64::MAX;
    for g in path.segments() {
        for w in [-p, 0.0, p] {
            let g = g.shifted(w);
            // a segment whose span along x is already farther than the best cannot be nearer
            let gap = (g.start() - x).max(x - g.end()).max(0.0);
            if gap < best {
                best = best.min(distance(&g, x, y));
            }
        }
    }
    best
}

/// Checks a program for `table` and returns its cutting moves.
fn check(table: &Table, params: &GcodeParams) -> Vec<Move> {
    check_against(table, params, table.path())
}

/// Checks a program for `table` against the exact tool path `exact` and returns its cutting
/// moves.
fn check_against(table: &Table, params: &GcodeParams, exact: &CamLaw) -> Vec<Move> {
    let text = gcode::program(table, params).unwrap();
    let run = interpret(&text);
    assert!(run.ended);
    let rp = table.path().pitch_radius();
    let base = params.base_height * 1e3;
    let cuts: Vec<Move> = run
        .moves
        .iter()
        .copied()
        .filter(|m| m.inverse_time)
        .collect();
    assert!(cuts.iter().all(|m| !m.rapid));
    // from A0 to A360, A never going back
    assert_eq!(cuts[0].from.0, 0.0);
    assert_eq!(cuts.last().unwrap().to.0, 360.0);
    assert!(cuts.iter().all(|m| m.to.0 >= m.from.0));
    // the Z datum: the bottom face; at A0 the tool centre is at base + path
    assert!((cuts[0].from.1 - (base + table.path().h(0.0) * 1e3)).abs() < 1e-5);
    // every chord within the tolerance of the exact path, and the path within the
    // tolerance of the chords (sampled densely, both ways)
    let to_plane = |(a, z): (f64, f64)| (a.to_radians() * rp, (z - base) * 1e-3);
    let tol = table.tolerance();
    let mut worst: f64 = 0.0;
    for m in &cuts {
        let (p, q) = (to_plane(m.from), to_plane(m.to));
        for j in 0..=32 {
            let u = j as f64 / 32.0;
            let (x, y) = (p.0 + u * (q.0 - p.0), p.1 + u * (q.1 - p.1));
            worst = worst.max(distance_to_path(exact, x, y));
        }
        // time at the feed along the chord at r_p: F = feed / length
        let len = (q.0 - p.0).hypot(q.1 - p.1) * 1e3;
        let minutes = 1.0 / m.feed;
        let want = len / (params.feed * 60e3);
        assert!(
            (minutes - want).abs() <= 1e-4 * want + 1e-9,
            "{minutes} vs {want}"
        );
    }
    assert!(worst <= tol, "chords off the path by {worst:e} m > {tol:e}");
    let chords: Vec<((f64, f64), (f64, f64))> = cuts
        .iter()
        .map(|m| (to_plane(m.from), to_plane(m.to)))
        .collect();
    let mut back: f64 = 0.0;
    let n = 20_000;
    let mut k = 0;
    for i in 0..=n {
        let th = (TAU * i as f64 / n as f64).min(TAU - 1e-15);
        let (x, y) = (th * rp, exact.h(th));
        while k + 1 < chords.len() && chords[k].1.0 < x {
            k += 1;
        }
        let d = chords[k.saturating_sub(1)..(k + 2).min(chords.len())]
            .iter()
            .map(|&(p, q)| {
                let (dx, dy) = (q.0 - p.0, q.1 - p.1);
                let t = (((x - p.0) * dx + (y - p.1) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
                (x - p.0 - t * dx).hypot(y - p.1 - t * dy)
            })
            .fold(f64::MAX, f64::min);
        back = back.max(d);
    }
    assert!(back <= tol, "path off the chords by {back:e} m");
    // approach and retract: rapids only at or above the safe height but the one straight down
    // at A0 to 1 mm above the start, and the feed move down to the start
    let top = table
        .rows()
        .iter()
        .map(|r| r.axial)
        .fold(f64::MIN, f64::max)
        * 1e3
        + base;
    let safe = top + params.clearance * 1e3;
    let before: Vec<&Move> = run.moves.iter().take_while(|m| !m.inverse_time).collect();
    assert!(before.len() >= 3, "{before:?}");
    for m in &before {
        let vertical = m.from.0 == m.to.0 || m.from.0.is_nan();
        // the first move, from where the machine stands, only goes up to the safe height
        let high = (m.from.1 >= safe - 1e-5 || m.from.1.is_nan()) && m.to.1 >= safe - 1e-5;
        assert!(
            !m.from.1.is_nan() || (m.to.0.is_nan() && high),
            "first move {m:?}"
        );
        assert!(high || (vertical && m.to.0 == 0.0), "unsafe approach {m:?}");
        if !m.rapid {
            assert!(m.from.1 > m.to.1 && m.to.1 < cuts[0].from.1 + 1e-9, "{m:?}");
        }
    }
    let after = run.moves.last().unwrap();
    assert!(!after.inverse_time && after.to.0 == after.from.0 && after.to.1 >= safe - 1e-5);
    // the header
    let header = run.comments.join("\n");
    for want in [
        "units: mm",
        "spark gap",
        "Z = 0 at the bottom face",
        "theta = 0 along +x; theta counter-clockwise seen from +z",
        "turns clockwise seen from +z",
        "G93 inverse time",
    ] {
        assert!(header.contains(want), "no {want:?} in\n{header}");
    }
    assert!(header.contains(&params.name), "{header}");
    cuts
}

fn params(name: &str, base: f64) -> GcodeParams {
    GcodeParams::new(name, base, 0.000125, 0.00002)
}

#[test]
fn gcode_of_oscar_k1_stays_within_the_tolerance() {
    // examples/oscar-k1.toml: sharp corners, no tip, the 0.145 mm wire offset
    let law = oscar(0.010, &OscarParams::paper(1, 0.0)).unwrap();
    let surface = law.surface(0.0).unwrap();
    for tol in [1e-6, 1e-5] {
        let table = toolpath::machining_table(&surface, 0.000145, tol, 10f64.to_radians()).unwrap();
        let cuts = check(&table, &params("OSCAR single-jump cam", 0.004));
        // the rows are the moves: machining.csv holds the same points
        assert_eq!(cuts.len(), table.rows().len() - 1);
    }
}

#[test]
fn gcode_spacing_adapts_to_the_arcs() {
    // the filleted polyline of tests/specs with its 0.3 mm tip
    let d = f64::to_radians;
    let law = polyline(
        0.010,
        &[
            (0.0, 0.0),
            (d(290.0), 0.008),
            (d(315.0), 0.004),
            (d(330.0), 0.0),
        ],
        &[0.002, 0.0008, 0.0015, 0.001],
    )
    .unwrap();
    let surface = law.surface(0.0003).unwrap();
    let table = toolpath::machining_table(&surface, 0.000145, 1e-6, 10f64.to_radians()).unwrap();
    let cuts = check(&table, &params("filleted polyline, tip 0.3 mm", 0.003));
    // the moves per degree on the arcs far exceed those on the lines
    let rp = 0.010;
    let (mut arc_moves, mut arc_deg, mut line_moves, mut line_deg) = (0, 0.0, 0, 0.0);
    for m in &cuts {
        let mid = 0.5 * (m.from.0 + m.to.0).to_radians() * rp;
        let g = table
            .path()
            .segments()
            .iter()
            .find(|g| g.start() <= mid && mid <= g.end());
        match g {
            Some(Segment::Arc(_)) => {
                (arc_moves, arc_deg) = (arc_moves + 1, arc_deg + m.to.0 - m.from.0)
            }
            _ => (line_moves, line_deg) = (line_moves + 1, line_deg + m.to.0 - m.from.0),
        }
    }
    let (arc_density, line_density) = (arc_moves as f64 / arc_deg, line_moves as f64 / line_deg);
    assert!(
        arc_density > 20.0 * line_density,
        "{arc_density} vs {line_density} moves per degree"
    );
}

#[test]
fn gcode_refuses_bad_parameters() {
    let law = oscar(0.010, &OscarParams::paper(1, 0.0003)).unwrap();
    let table = toolpath::machining_table(&law, 0.000145, 1e-6, 0.1).unwrap();
    let mut p = params("x", 0.004);
    p.feed = 0.0;
    assert!(gcode::program(&table, &p).is_err());
    let mut p = params("x", 0.004);
    p.spark_gap = 0.0;
    assert!(
        gcode::program(&table, &p)
            .unwrap_err()
            .to_string()
            .contains("tool radius")
    );
    let mut p = params("x", f64::NAN);
    p.base_height = f64::NAN;
    assert!(gcode::program(&table, &p).is_err());
    // a name with parentheses cannot break a comment
    let text = gcode::program(&table, &params("cam (θ)", 0.004)).unwrap();
    assert!(text.contains("(camforge machining program: cam [theta])"));
}

#[test]
fn stl_header_names_the_cam_and_its_unit() {
    let h = export::stl::header("OSCAR single-jump cam");
    let s = std::str::from_utf8(&h).unwrap();
    assert!(
        s.starts_with("OSCAR single-jump cam; mm; z=0 bottom"),
        "{s}"
    );
    let long = export::stl::header(&"solid ".repeat(30));
    assert!(!long.starts_with(b"solid") && long.len() == 80);
}

#[test]
fn gcode_of_smooth_laws_stays_within_the_tolerance_of_the_exact_path() {
    use camdesign::smooth::MotionLaw;
    for law in [
        common::dwell_rise_dwell_fall(MotionLaw::Cycloidal, MotionLaw::Cycloidal),
        common::dwell_rise_dwell_fall(MotionLaw::ModifiedSine, MotionLaw::ModifiedSine),
        common::fall_across_the_seam(MotionLaw::ModifiedSine, MotionLaw::Cycloidal),
    ] {
        let surface = law.surface(0.0005).unwrap();
        // the exact tool path of the exact surface (camdesign's exact offset of the pieces)
        let exact = surface.offset_up(0.000145).unwrap();
        for tol in [1e-6, 1e-5] {
            let table =
                toolpath::machining_table(&surface, 0.000145, tol, 10f64.to_radians()).unwrap();
            assert!(table.fit_deviation().is_some());
            let cuts = check_against(&table, &params("smooth law", 0.003), &exact);
            assert_eq!(cuts.len(), table.rows().len() - 1);
        }
    }
}
