//! Tests of the DXF drawing.

use super::annotation::mm;
use super::blocks::PAPER_SPACE;
use super::*;
use ::dxf::Handle;
use ::dxf::objects::{Object, ObjectType};
use camdesign::Segment;
use camdesign::{LiftCurve, OscarParams, oscar, polyline};
use std::f64::consts::PI;
use std::io::Cursor;

const RP: f64 = 0.010;
const BODY: CamBody = CamBody {
    inner_radius: 0.006,
    outer_radius: 0.012,
    base_height: 0.004,
};

fn paper(blend: f64, jumps: u32) -> CamLaw {
    oscar(RP, &OscarParams::paper(jumps, blend)).unwrap()
}

fn load(bytes: &[u8]) -> Drawing {
    Drawing::load(&mut Cursor::new(bytes)).unwrap()
}

fn on<'a>(d: &'a Drawing, layer: &'a str) -> impl Iterator<Item = &'a EntityType> {
    d.entities()
        .filter(move |e| e.common.layer == layer)
        .map(|e| &e.specific)
}

/// Points of one entity read back, mm, in order along the curve (growing x), and its
/// length.
fn sample(e: &EntityType, n: usize) -> (Vec<(f64, f64)>, f64) {
    match e {
        EntityType::Line(l) => {
            let pts = (0..=n)
                .map(|j| {
                    let u = j as f64 / n as f64;
                    (
                        l.p1.x + u * (l.p2.x - l.p1.x),
                        l.p1.y + u * (l.p2.y - l.p1.y),
                    )
                })
                .collect();
            (pts, (l.p2.x - l.p1.x).hypot(l.p2.y - l.p1.y))
        }
        EntityType::Arc(a) => {
            let (t0, mut t1) = (a.start_angle.to_radians(), a.end_angle.to_radians());
            while t1 <= t0 {
                t1 += TAU;
            }
            let mut pts: Vec<(f64, f64)> = (0..=n)
                .map(|j| {
                    let t = t0 + (t1 - t0) * j as f64 / n as f64;
                    (
                        a.center.x + a.radius * t.cos(),
                        a.center.y + a.radius * t.sin(),
                    )
                })
                .collect();
            if pts[0].0 > pts[n].0 {
                pts.reverse();
            }
            (pts, a.radius * (t1 - t0))
        }
        other => panic!("unexpected entity {other:?}"),
    }
}

/// Exact length of `law` in the developed plane of `k r_p`, mm (arcs: composite
/// Gauss–Legendre on the circle angle, converged far below the checks).
fn exact_length(law: &CamLaw, k: f64) -> f64 {
    let g = [
        (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
        (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
        (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
        (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
    ];
    let mut sum = 0.0;
    for seg in law.segments() {
        match seg {
            Segment::Smooth(_) => panic!("the fixtures have lines and arcs only"),
            Segment::Line(l) => sum += (k * (l.s1 - l.s0)).hypot(l.h1 - l.h0),
            Segment::Arc(a) => {
                let (lo, hi) = crate::plane::arc_span(a);
                let m = 256;
                for i in 0..m {
                    let (p0, p1) = (
                        lo + (hi - lo) * i as f64 / m as f64,
                        lo + (hi - lo) * (i + 1) as f64 / m as f64,
                    );
                    for (x, w) in g {
                        let phi = 0.5 * (p0 + p1) + 0.5 * (p1 - p0) * x;
                        let speed = (k * phi.sin()).hypot(phi.cos()) * a.radius;
                        sum += 0.5 * (p1 - p0) * w * speed;
                    }
                }
            }
        }
    }
    sum * 1e3
}

/// The layer is one closed chain along `law` scaled by `k`: every entity within `tol` mm
/// of the exact curve, end to end, none shorter than 1e-4 mm, of the exact total length.
fn assert_layer(d: &Drawing, layer: &str, law: &CamLaw, k: f64, tol: f64) -> usize {
    let entities: Vec<&EntityType> = on(d, layer).collect();
    let mut total = 0.0;
    let mut prev: Option<(f64, f64)> = None;
    let mut first: Option<(f64, f64)> = None;
    for e in &entities {
        let (pts, len) = sample(e, 24);
        assert!(len >= 1e-4, "{layer}: an entity of {len} mm");
        total += len;
        for &(x, y) in &pts {
            let dist = crate::plane::distance_to_law(law, k, x * 1e-3, y * 1e-3) * 1e3;
            assert!(dist <= tol, "{layer}: ({x}, {y}) is {dist:e} mm off");
        }
        if let Some(p) = prev {
            let q = pts[0];
            assert!(
                (p.0 - q.0).hypot(p.1 - q.1) < 1e-9,
                "{layer}: gap {p:?} {q:?}"
            );
        }
        first.get_or_insert(pts[0]);
        prev = Some(pts[pts.len() - 1]);
    }
    // closed over one period
    let (a, b) = (first.unwrap(), prev.unwrap());
    let period = k * law.period() * 1e3;
    assert!(
        (b.0 - a.0 - period).abs() < 1e-9 && (b.1 - a.1).abs() < 1e-9,
        "{layer}"
    );
    let exact = exact_length(law, k);
    assert!(
        (total - exact).abs() < 1e-6 * exact,
        "{layer}: {total} vs {exact} mm"
    );
    entities.len()
}

#[test]
fn dxf_round_trip_rebuilds_every_segment() {
    let law = oscar(
        RP,
        &OscarParams {
            jumps: 2,
            stroke: 0.010,
            advance_fraction: 0.085,
            dwell_fraction: 0.03,
            blend: 0.0015,
            rise_law: camdesign::MotionLaw::Line,
            fall_law: camdesign::MotionLaw::Line,
        },
    )
    .unwrap();
    let tip = 0.0005;
    let surface = law.surface(tip).unwrap();
    let mut p = DxfParams::new(0.009, 0.011, BODY, tip);
    p.jumps = Some(2);
    let d = load(&dxf_bytes(&law, &surface, &p).unwrap());
    assert_eq!(d.header.version, AcadVersion::R2000);
    assert_eq!(d.header.default_drawing_units, Units::Millimeters);
    // exact at r_p (12 decimals in the file), fitted within 0.1 µm at r_in and r_out
    assert!(assert_layer(&d, LAYER_PITCH, &law, 1.0, 1e-9) <= law.segments().len());
    assert!(assert_layer(&d, LAYER_SURFACE, &surface, 1.0, 1e-9) <= surface.segments().len());
    assert_layer(&d, LAYER_SURFACE_RIN, &surface, 0.9, 1e-4);
    assert_layer(&d, LAYER_SURFACE_ROUT, &surface, 1.1, 1e-4);
    let kinds = |layer| {
        on(&d, layer)
            .map(|e| match e {
                EntityType::Line(_) => 'L',
                EntityType::Arc(_) => 'A',
                EntityType::Ellipse(_) => 'E',
                EntityType::Circle(_) => 'C',
                EntityType::Text(_) => 'T',
                _ => '?',
            })
            .collect::<String>()
    };
    for layer in [
        LAYER_PITCH,
        LAYER_SURFACE,
        LAYER_SURFACE_RIN,
        LAYER_SURFACE_ROUT,
    ] {
        assert!(
            kinds(layer).contains('A') && !kinds(layer).contains('E'),
            "{layer}"
        );
    }
    assert_eq!(kinds(LAYER_END_VIEW), "CCL");
    assert_eq!(kinds(LAYER_CONTACT), "CCC");
    let radii: Vec<f64> = on(&d, LAYER_END_VIEW)
        .filter_map(|e| match e {
            EntityType::Circle(c) => Some(c.radius),
            _ => None,
        })
        .collect();
    assert_eq!(radii, vec![6.0, 12.0]);
    let text: Vec<String> = on(&d, LAYER_ANNOTATION)
        .filter_map(|e| match e {
            EntityType::Text(t) => Some(t.value.clone()),
            _ => None,
        })
        .collect();
    assert!(
        text.iter().all(|l| l.chars().count() <= MAX_LINE),
        "{text:?}"
    );
    let all = text.join("\n");
    assert!(all.contains("stroke H = 9.594583 mm; jumps k = 2"), "{all}");
    assert!(all.contains("asymmetry d_ret - d_adv = "), "{all}");
    assert!(all.contains("r_in = 9 mm, r_out = 11 mm"), "{all}");
    assert!(all.contains("follower tip radius 0.5 mm"), "{all}");
    assert!(all.contains("units: mm"), "{all}");
    for line in crate::frame::FRAME_LINES {
        assert!(text.iter().any(|t| t == line), "{line}");
    }
    // the text is in colour 7
    let layer = d.layers().find(|l| l.name == LAYER_ANNOTATION).unwrap();
    assert_eq!(layer.color.index(), Some(7));
    // without a jump count (a polyline law) the text gives none
    p.jumps = None;
    let d = load(&dxf_bytes(&law, &surface, &p).unwrap());
    let all: String = on(&d, LAYER_ANNOTATION)
        .filter_map(|e| match e {
            EntityType::Text(t) => Some(t.value.clone() + "\n"),
            _ => None,
        })
        .collect();
    assert!(
        !all.contains("k =") && all.contains("no jump count"),
        "{all}"
    );
}

#[test]
fn dxf_header_is_metric_around_the_drawing() {
    let law = paper(0.00015, 1);
    let surface = law.surface(0.0001).unwrap();
    let p = DxfParams::new(0.009, 0.011, BODY, 0.0001);
    let d = load(&dxf_bytes(&law, &surface, &p).unwrap());
    let h = &d.header;
    for (lo, hi) in [
        (&h.minimum_drawing_limits, &h.maximum_drawing_limits),
        (
            &h.paperspace_minimum_drawing_limits,
            &h.paperspace_maximum_drawing_limits,
        ),
    ] {
        assert!(hi.x - lo.x >= 297.0 && hi.y - lo.y >= 210.0);
        let (elo, ehi) = (&h.minimum_drawing_extents, &h.maximum_drawing_extents);
        assert!(lo.x <= elo.x && lo.y <= elo.y && hi.x >= ehi.x && hi.y >= ehi.y);
    }
    // the developed curves fit in the extents: 2π r_out = 69.1 mm
    assert!(h.maximum_drawing_extents.x >= TAU * 11.0);
    assert_eq!(h.default_text_height, 2.5);
    assert_eq!(h.dimensioning_text_height, 2.5);
    assert!(d.dim_styles().count() > 0);
    for s in d.dim_styles() {
        assert_eq!(
            (s.dimensioning_text_height, s.dimensioning_arrow_size),
            (2.5, 2.5)
        );
    }
}

#[test]
fn dxf_arc_across_the_seam_is_one_entity() {
    // a tip radius puts the valley blend of the surface across θ = 0
    let law = paper(0.0003, 1);
    let surface = law.surface(0.0002).unwrap();
    let segs = surface.segments();
    let (Segment::Arc(first), Segment::Arc(last)) = (segs[0], segs[segs.len() - 1]) else {
        panic!("the surface has an arc across the seam: {segs:?}")
    };
    assert_eq!(first.radius, last.radius);
    let p = DxfParams::new(0.009, 0.011, BODY, 0.0002);
    let d = load(&dxf_bytes(&law, &surface, &p).unwrap());
    let n = assert_layer(&d, LAYER_SURFACE, &surface, 1.0, 1e-9);
    // the pieces of the valley blend (split at the surface's and at the pitch curve's seam)
    // are one entity
    assert_eq!(n, super::curves::seam_joined(&surface).len());
    assert!(
        n < segs.len() - 1,
        "{n} entities of {} segments",
        segs.len()
    );
    let arcs = on(&d, LAYER_SURFACE)
        .filter(|e| {
            matches!(e, EntityType::Arc(a) if (a.radius - first.radius * 1e3).abs() < 1e-12
                    && (a.center.x - last.cs * 1e3).abs() < 1e-9)
        })
        .count();
    assert_eq!(arcs, 1);
}

#[test]
fn dxf_single_arc_law_matches_closed_form() {
    // rise to a crest at θ = π and fall back, one fillet of radius R at the crest
    let (hh, r) = (0.008, 0.004);
    let law = polyline(RP, &[(0.0, 0.0), (PI, hh)], &[0.0, r]).unwrap();
    assert_eq!(
        law.segments()
            .iter()
            .filter(|g| matches!(g, Segment::Arc(_)))
            .count(),
        1
    );
    let alpha = (hh / (PI * RP)).atan();
    let (cs, ch) = (PI * RP * 1e3, (hh - r / alpha.cos()) * 1e3);
    let p = DxfParams::new(0.008, 0.0125, BODY, 0.0);
    let d = load(&dxf_bytes(&law, &law, &p).unwrap());
    let arcs: Vec<&DxfArc> = on(&d, LAYER_PITCH)
        .filter_map(|e| match e {
            EntityType::Arc(a) => Some(a),
            _ => None,
        })
        .collect();
    assert_eq!(arcs.len(), 1);
    let a = arcs[0];
    assert!((a.center.x - cs).abs() < 1e-9 && (a.center.y - ch).abs() < 1e-9);
    assert!((a.radius - r * 1e3).abs() < 1e-12);
    assert!((a.start_angle - (90.0 - alpha.to_degrees())).abs() < 1e-9);
    assert!((a.end_angle - (90.0 + alpha.to_degrees())).abs() < 1e-9);
    // at r_in = 8 mm (k = 0.8) and r_out = 12.5 mm (k = 1.25): arcs on the ellipse of
    // semi-axes k R and R about (k c_s, c_h), within 0.1 µm
    for (layer, k) in [(LAYER_SURFACE_RIN, 0.8), (LAYER_SURFACE_ROUT, 1.25)] {
        let mut count = 0;
        for e in on(&d, layer) {
            let EntityType::Arc(_) = e else { continue };
            count += 1;
            for (x, y) in sample(e, 50).0 {
                // the ellipse's implicit form, to first order a distance
                let (u, v) = ((x - k * cs) / (k * r * 1e3), (y - ch) / (r * 1e3));
                let grad = (2.0 * u / (k * r * 1e3)).hypot(2.0 * v / (r * 1e3));
                let dist = (u * u + v * v - 1.0).abs() / grad;
                assert!(dist <= 1e-4, "{layer}: {dist:e} mm");
            }
        }
        assert!(count > 1, "{layer}");
        assert_layer(&d, layer, &law, k, 1e-4);
    }
}

#[test]
fn dxf_is_reproducible_r2000_in_mm() {
    let law = paper(0.00015, 1);
    let surface = law.surface(0.0001).unwrap();
    let p = DxfParams::new(0.009, 0.011, BODY, 0.0001);
    let a = dxf_bytes(&law, &surface, &p).unwrap();
    let b = dxf_bytes(&law, &surface, &p).unwrap();
    assert_eq!(a, b);
    let text = String::from_utf8(a).unwrap();
    assert!(text.contains("$ACADVER\r\n  1\r\nAC1015\r\n"));
    assert!(text.contains("$INSUNITS\r\n 70\r\n     4\r\n"));
    assert!(text.contains("$TDCREATE\r\n 40\r\n2415021.0\r\n"));
    assert!(text.contains("$TDUUPDATE\r\n 40\r\n2415021.0\r\n"));
    assert!(!text.contains("LWPOLYLINE"));
    // another design gets another fingerprint
    let other = paper(0.0002, 1);
    let c = String::from_utf8(dxf_bytes(&other, &other, &p).unwrap()).unwrap();
    let guid = |t: &str| {
        let i = t.find("$FINGERPRINTGUID").unwrap();
        t[i..i + 70].to_string()
    };
    assert_ne!(guid(&text), guid(&c));
    assert_eq!(guid(&text), guid(&String::from_utf8(b).unwrap()));
}

/// The pairs of an ASCII DXF: (code line, value line) as written.
fn raw_pairs(bytes: &[u8]) -> Vec<(String, String)> {
    let text = std::str::from_utf8(bytes).unwrap();
    let lines: Vec<&str> = text.strip_suffix("\r\n").unwrap().split("\r\n").collect();
    assert!(lines.len().is_multiple_of(2));
    lines
        .chunks(2)
        .map(|c| (c[0].to_string(), c[1].to_string()))
        .collect()
}

#[test]
fn dxf_has_the_blocks_and_dictionaries_of_r13_and_entities_in_model_space() {
    let law = paper(0.00015, 1);
    let surface = law.surface(0.0001).unwrap();
    let p = DxfParams::new(0.009, 0.011, BODY, 0.0001);
    let built = drawing(&law, &surface, &p).unwrap();
    let names: Vec<&str> = built.block_records().map(|r| r.name.as_str()).collect();
    assert_eq!(
        names,
        [MODEL_SPACE, PAPER_SPACE],
        "no copies of the records"
    );
    // read back, too (the crate's reader adds a record per block it reads: not checked)
    for d in [built, load(&dxf_bytes(&law, &surface, &p).unwrap())] {
        let blocks: Vec<(&str, Handle, bool)> = d
            .blocks()
            .map(|b| (b.name.as_str(), b.__owner_handle, b.is_in_paperspace))
            .collect();
        let (model, paper) = (block_record(&d, MODEL_SPACE), block_record(&d, PAPER_SPACE));
        assert_eq!(
            blocks,
            [(MODEL_SPACE, model, false), (PAPER_SPACE, paper, true)]
        );
        assert!(d.blocks().all(|b| b.entities.is_empty()));
        assert!(d.entities().all(|e| e.common.__owner_handle == model));
        let objects: Vec<&Object> = d.objects().collect();
        assert_eq!(objects.len(), 2);
        let (root, group) = (objects[0], objects[1]);
        assert_eq!(root.common.__owner_handle, Handle::empty());
        assert_eq!(group.common.__owner_handle, root.common.handle);
        match (&root.specific, &group.specific) {
            (ObjectType::Dictionary(r), ObjectType::Dictionary(g)) => {
                assert_eq!(r.value_handles.len(), 1);
                assert_eq!(r.value_handles["ACAD_GROUP"], group.common.handle);
                assert!(g.value_handles.is_empty());
            }
            other => panic!("two dictionaries expected: {other:?}"),
        }
    }
}

#[test]
fn dxf_repair_adds_only_handles_owners_counts_and_empty_structure() {
    let law = paper(0.00015, 1);
    let surface = law.surface(0.0001).unwrap();
    let p = DxfParams::new(0.009, 0.011, BODY, 0.0001);
    let mut raw = Vec::new();
    drawing(&law, &surface, &p).unwrap().save(&mut raw).unwrap();
    let fixed = dxf_bytes(&law, &surface, &p).unwrap();
    let (raw, fixed) = (raw_pairs(&raw), raw_pairs(&fixed));
    let hex = |v: &str| u64::from_str_radix(v, 16).unwrap();
    let seed_of = |p: &[(String, String)]| {
        let i = p.iter().position(|(_, v)| v == "$HANDSEED").unwrap();
        hex(&p[i + 1].1)
    };
    let is = |x: &(String, String), code: &str, value: &str| x.0.trim() == code && x.1 == value;
    // the sections: the crate writes no CLASSES section when it has no classes
    let sections = |p: &[(String, String)]| -> Vec<String> {
        p.windows(2)
            .filter(|w| is(&w[0], "0", "SECTION"))
            .map(|w| w[1].1.clone())
            .collect()
    };
    assert_eq!(
        sections(&raw),
        ["HEADER", "TABLES", "BLOCKS", "ENTITIES", "OBJECTS"]
    );
    assert_eq!(
        sections(&fixed),
        [
            "HEADER", "CLASSES", "TABLES", "BLOCKS", "ENTITIES", "OBJECTS"
        ]
    );
    // the tables as the repair leaves them: name, handle, owner, count, entry owners
    let mut tables = Vec::new();
    let mut i = 0;
    while i < fixed.len() {
        if !is(&fixed[i], "0", "TABLE") {
            i += 1;
            continue;
        }
        let head: Vec<&(String, String)> = fixed[i + 1..]
            .iter()
            .take_while(|(c, _)| c.trim() != "0")
            .collect();
        let codes: Vec<&str> = head.iter().map(|(c, _)| c.trim()).collect();
        assert_eq!(codes, ["2", "5", "330", "100", "70"], "the R2000 order");
        let (name, handle) = (head[0].1.clone(), head[1].1.clone());
        assert_eq!(head[2].1, "0");
        let mut owners = Vec::new();
        let mut j = i + 1 + head.len();
        while fixed[j].1 != "ENDTAB" {
            let code = if name == "DIMSTYLE" { "105" } else { "  5" };
            assert_eq!(fixed[j + 1].0, code, "{name}: the entry's handle");
            assert_eq!(fixed[j + 2].0, "330", "{name}: the owner after the handle");
            owners.push(fixed[j + 2].1.clone());
            j += 1 + fixed[j + 1..]
                .iter()
                .position(|(c, _)| c.trim() == "0")
                .unwrap();
        }
        tables.push((
            name,
            handle,
            head[4].1.trim().parse::<usize>().unwrap(),
            owners,
        ));
        i = j;
    }
    let names: Vec<&str> = tables.iter().map(|t| t.0.as_str()).collect();
    assert_eq!(
        names,
        [
            "APPID",
            "BLOCK_RECORD",
            "DIMSTYLE",
            "LTYPE",
            "LAYER",
            "STYLE",
            "UCS",
            "VIEW",
            "VPORT"
        ],
        "the crate's order, UCS and VIEW (empty) in their places"
    );
    let (old_seed, new_seed) = (seed_of(&raw), seed_of(&fixed));
    // nine table heads and two ENDBLKs get fresh handles
    assert_eq!(new_seed, old_seed + 11);
    for (k, (name, handle, count, owners)) in tables.iter().enumerate() {
        // fresh handles from the old $HANDSEED, in file order
        assert_eq!(hex(handle), old_seed + k as u64, "{name}");
        assert_eq!(*count, owners.len(), "{name}");
        assert!(owners.iter().all(|o| o == handle), "{name}: {owners:?}");
    }
    let count = |t: &str| tables.iter().find(|x| x.0 == t).unwrap().2;
    assert_eq!(count("LAYER"), 8); // 0 and the seven of the drawing
    assert_eq!(count("BLOCK_RECORD"), 2);
    assert_eq!(count("DIMSTYLE"), 2);
    assert_eq!((count("UCS"), count("VIEW")), (0, 0));
    // undoing the repair gives the crate's file, pair by pair and byte by byte: first drop
    // what it adds whole, the CLASSES section and the empty UCS and VIEW tables
    let mut kept = Vec::new();
    let mut k = 0;
    while k < fixed.len() {
        let end = match &fixed[k..] {
            [a, b, ..] if is(a, "0", "SECTION") && b.1 == "CLASSES" => "ENDSEC",
            [a, b, ..] if is(a, "0", "TABLE") && (b.1 == "UCS" || b.1 == "VIEW") => "ENDTAB",
            _ => {
                kept.push(fixed[k].clone());
                k += 1;
                continue;
            }
        };
        k += 1 + fixed[k..].iter().position(|x| is(x, "0", end)).unwrap();
    }
    let mut back: Vec<(String, String)> = Vec::new();
    let (mut head, mut in_tables, mut root_owner) = (false, false, false);
    let mut block = String::new();
    for (k, (c, v)) in kept.iter().enumerate() {
        let after = |value: &str| k > 0 && is(&kept[k - 1], "0", value);
        if c.trim() == "0" {
            head = v == "TABLE";
        }
        in_tables |= c.trim() == "2" && v == "TABLES";
        in_tables &= !(c.trim() == "0" && v == "ENDSEC");
        root_owner |= c.trim() == "2" && v == "OBJECTS";
        match c.trim() {
            "330" if in_tables => {}
            "330" if root_owner && v == "0" => root_owner = false,
            "5" if head => {}
            "70" if head => back.push((c.clone(), "     0".to_string())),
            "105" => back.push(("  5".to_string(), v.clone())),
            "5" if hex(v) == new_seed => back.push((c.clone(), format!("{old_seed:X}"))),
            "5" if after("BLOCK") => {
                block = v.clone();
                back.push((c.clone(), v.clone()));
            }
            "5" if after("ENDBLK") => back.push((c.clone(), block.clone())),
            _ => back.push((c.clone(), v.clone())),
        }
    }
    assert_eq!(back, raw);
}

#[test]
fn dxf_counts_jumps_and_rejects_bad_input() {
    for k in 1..=3 {
        assert_eq!(count_falls(&paper(0.0, k)), k as usize);
        assert_eq!(count_falls(&paper(0.0003, k)), k as usize);
    }
    let law = paper(0.0003, 1);
    let other = oscar(
        0.011,
        &OscarParams {
            jumps: 1,
            stroke: 0.01,
            advance_fraction: 0.085,
            dwell_fraction: 0.01,
            blend: 0.0,
            rise_law: camdesign::MotionLaw::Line,
            fall_law: camdesign::MotionLaw::Line,
        },
    )
    .unwrap();
    let p = DxfParams::new(0.009, 0.011, BODY, 0.0);
    assert!(matches!(
        dxf_bytes(&law, &other, &p),
        Err(ExportError::PitchMismatch { .. })
    ));
    let bad = DxfParams::new(0.011, 0.009, BODY, 0.0);
    let e = dxf_bytes(&law, &law, &bad).unwrap_err().to_string();
    assert!(e.contains("outer contact radius"), "{e}");
    assert_eq!(mm(0.009), "9");
    assert_eq!(mm(0.0001234567), "0.123457");
    assert_eq!(mm(-1e-12), "0");
    let _ = law.segments()[0].length();
}
