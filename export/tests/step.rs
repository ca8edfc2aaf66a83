//! The STEP export re-read by an independent parser (ruststep): one closed shell, the fit
//! within its tolerance of the exact surface, the volume of the written B-rep against the exact.

mod common;

use std::collections::HashMap;
use std::f64::consts::{PI, TAU};

use camdesign::{CamLaw, OscarParams, oscar, polyline};
use export::step::{self, CamSolid, DEFAULT_FIT_TOLERANCE, StepError};
use export::{CamBody, ExportError};
use ruststep::ast::{EntityInstance, Name, Parameter};

/// The body of `examples/oscar-k1.toml` (`[cam_body]`).
const K1_BODY: CamBody = CamBody {
    inner_radius: 0.006,
    outer_radius: 0.012,
    base_height: 0.004,
};

/// The body of `tests/specs/filleted-polyline.toml`.
const POLY_BODY: CamBody = CamBody {
    inner_radius: 0.006,
    outer_radius: 0.012,
    base_height: 0.003,
};

/// `examples/oscar-k1.toml`'s `[law]`: the paper's cam, r_p = 10 mm, sharp corners, no tip.
fn k1_sharp() -> CamLaw {
    oscar(0.010, &OscarParams::paper(1, 0.0)).unwrap()
}

/// The same with the 0.15 mm blends of its `[limits] min_blend_mm` (what `design` makes).
fn k1_blended() -> CamLaw {
    oscar(0.010, &OscarParams::paper(1, 0.00015)).unwrap()
}

/// `tests/specs/filleted-polyline.toml`: the cam surface under its 0.3 mm tip.
fn filleted_surface() -> CamLaw {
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
    law.surface(0.0003).unwrap()
}

/// The entities of a STEP file by id: (name, parameters) of the simple ones.
struct File {
    entities: HashMap<u64, (String, Vec<Parameter>)>,
    header: String,
}

fn params_of(p: &Parameter) -> Vec<Parameter> {
    match p {
        Parameter::List(v) => v.clone(),
        other => vec![other.clone()],
    }
}

impl File {
    fn parse(text: &str) -> File {
        let ex = ruststep::parser::parse(text).expect("ruststep parses the file");
        let mut entities = HashMap::new();
        for sec in &ex.data {
            for e in &sec.entities {
                if let EntityInstance::Simple { id, record } = e {
                    entities.insert(*id, (record.name.clone(), params_of(&record.parameter)));
                }
            }
        }
        let header = format!("{:?}", ex.header);
        File { entities, header }
    }

    fn get(&self, id: u64) -> (&str, &[Parameter]) {
        let (n, p) = &self.entities[&id];
        (n.as_str(), p.as_slice())
    }

    fn of_kind(&self, kind: &str) -> Vec<u64> {
        let mut v: Vec<u64> = self
            .entities
            .iter()
            .filter(|(_, (n, _))| n == kind)
            .map(|(&id, _)| id)
            .collect();
        v.sort();
        v
    }

    fn point(&self, id: u64) -> [f64; 3] {
        let (n, p) = self.get(id);
        assert_eq!(n, "CARTESIAN_POINT");
        let c: Vec<f64> = list(&p[1]).iter().map(real).collect();
        [c[0], c[1], c[2]]
    }

    fn vertex(&self, id: u64) -> [f64; 3] {
        let (n, p) = self.get(id);
        assert_eq!(n, "VERTEX_POINT");
        self.point(reference(&p[1]))
    }
}

fn reference(p: &Parameter) -> u64 {
    match p {
        Parameter::Ref(Name::Entity(id)) => *id,
        other => panic!("not a reference: {other:?}"),
    }
}

fn real(p: &Parameter) -> f64 {
    match p {
        Parameter::Real(x) => *x,
        Parameter::Integer(i) => *i as f64,
        other => panic!("not a number: {other:?}"),
    }
}

fn int(p: &Parameter) -> usize {
    match p {
        Parameter::Integer(i) => *i as usize,
        other => panic!("not an integer: {other:?}"),
    }
}

fn logical(p: &Parameter) -> bool {
    match p {
        Parameter::Enumeration(e) if e == "T" => true,
        Parameter::Enumeration(e) if e == "F" => false,
        other => panic!("not a logical: {other:?}"),
    }
}

fn list(p: &Parameter) -> &[Parameter] {
    match p {
        Parameter::List(v) => v,
        other => panic!("not a list: {other:?}"),
    }
}

/// Full knot vector from multiplicities and distinct knots.
fn knot_vector(mults: &Parameter, knots: &Parameter) -> Vec<f64> {
    list(mults)
        .iter()
        .zip(list(knots))
        .flat_map(|(m, k)| std::iter::repeat_n(real(k), int(m)))
        .collect()
}

/// de Boor: the B-spline of `degree` on the full knot vector `t` with control points `c`, at x.
fn de_boor(degree: usize, t: &[f64], c: &[[f64; 3]], x: f64) -> [f64; 3] {
    let p = degree;
    let mut k = p;
    while k + 1 < c.len() && t[k + 1] <= x {
        k += 1;
    }
    let mut d: Vec<[f64; 3]> = (0..=p).map(|j| c[j + k - p]).collect();
    for r in 1..=p {
        for j in (r..=p).rev() {
            let i = j + k - p;
            let alpha = (x - t[i]) / (t[i + 1 + p - r] - t[i]);
            let prev = d[j - 1];
            d[j] = [0, 1, 2].map(|q| (1.0 - alpha) * prev[q] + alpha * d[j][q]);
        }
    }
    d[p]
}

/// Control points of the derivative of a B-spline (degree − 1, knots without the ends).
fn derivative(degree: usize, t: &[f64], c: &[[f64; 3]]) -> Vec<[f64; 3]> {
    (0..c.len() - 1)
        .map(|i| {
            let f = degree as f64 / (t[i + degree + 1] - t[i + 1]);
            [0, 1, 2].map(|q| f * (c[i + 1][q] - c[i][q]))
        })
        .collect()
}

/// Gauss–Legendre nodes and weights on [−1, 1] by Newton's method on P_n.
fn gauss(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 0.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                x -= p1 / dp;
            }
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

/// A top face read back: its two control rows (mm), v-degree and knot vector.
struct Ruled {
    rows: [Vec<[f64; 3]>; 2],
    degree: usize,
    knots: Vec<f64>,
    same_sense: bool,
}

impl Ruled {
    fn at(&self, u: f64, v: f64) -> [f64; 3] {
        let a = de_boor(self.degree, &self.knots, &self.rows[0], v);
        let b = de_boor(self.degree, &self.knots, &self.rows[1], v);
        [0, 1, 2].map(|q| (1.0 - u) * a[q] + u * b[q])
    }
}

/// What the checks of one file found.
struct Checked {
    faces: usize,
    volume_mm3: f64,
    ruled: Vec<Ruled>,
}

/// Re-reads `text` and checks it is one closed, consistently oriented shell whose geometry
/// meets its vertices; returns the faces' count, the enclosed volume and the top faces.
fn check_file(text: &str) -> Checked {
    let f = File::parse(text);
    assert!(f.header.contains("AUTOMOTIVE_DESIGN"), "{}", f.header);
    let breps = f.of_kind("MANIFOLD_SOLID_BREP");
    assert_eq!(breps.len(), 1, "one solid");
    let (_, p) = f.get(breps[0]);
    let (kind, shell) = f.get(reference(&p[1]));
    assert_eq!(kind, "CLOSED_SHELL");
    let faces: Vec<u64> = list(&shell[1]).iter().map(reference).collect();
    assert_eq!(
        faces.len(),
        f.of_kind("ADVANCED_FACE").len(),
        "every face in the shell"
    );

    // edge → uses (face, traversed forward)
    let mut uses: HashMap<u64, Vec<(u64, bool)>> = HashMap::new();
    let mut volume = 0.0;
    let mut ruled = Vec::new();
    for &face in &faces {
        let (kind, fp) = f.get(face);
        assert_eq!(kind, "ADVANCED_FACE");
        let same_sense = logical(&fp[3]);
        let mut face_vertices = Vec::new();
        for b in list(&fp[1]).iter().map(reference) {
            let (kind, bp) = f.get(b);
            assert!(kind == "FACE_OUTER_BOUND" || kind == "FACE_BOUND", "{kind}");
            let bound_sense = logical(&bp[2]);
            let (kind, lp) = f.get(reference(&bp[1]));
            assert_eq!(kind, "EDGE_LOOP");
            let mut chain = Vec::new();
            for oe in list(&lp[1]).iter().map(reference) {
                let (kind, op) = f.get(oe);
                assert_eq!(kind, "ORIENTED_EDGE");
                let edge = reference(&op[3]);
                let fwd = logical(&op[4]) == bound_sense;
                let (kind, ep) = f.get(edge);
                assert_eq!(kind, "EDGE_CURVE");
                assert!(logical(&ep[4]), "edges follow their curves");
                let (a, b) = (reference(&ep[1]), reference(&ep[2]));
                chain.push(if fwd { (a, b) } else { (b, a) });
                uses.entry(edge).or_default().push((face, fwd));
            }
            for k in 0..chain.len() {
                assert_eq!(
                    chain[k].1,
                    chain[(k + 1) % chain.len()].0,
                    "loop of face #{face} is closed"
                );
            }
            face_vertices.extend(chain.iter().map(|c| f.vertex(c.0)));
        }
        let (kind, sp) = f.get(reference(&fp[2]));
        match kind {
            "PLANE" | "CYLINDRICAL_SURFACE" => {
                let (_, ap) = f.get(reference(&sp[1]));
                let origin = f.point(reference(&ap[1]));
                let (_, dp) = f.get(reference(&ap[2]));
                let axis: Vec<f64> = list(&dp[1]).iter().map(real).collect();
                assert_eq!((origin, axis.as_slice()), ([0.0; 3], &[0.0, 0.0, 1.0][..]));
                if kind == "PLANE" {
                    // z = 0: nothing to the volume; every vertex on it
                    assert!(face_vertices.iter().all(|v| v[2] == 0.0));
                } else {
                    // a vertical wall: n_z = 0; every vertex on it
                    let r = real(&sp[2]);
                    for v in &face_vertices {
                        assert!(
                            (v[0].hypot(v[1]) - r).abs() < 1e-12 * r,
                            "{v:?} off r = {r}"
                        );
                    }
                }
            }
            "B_SPLINE_SURFACE_WITH_KNOTS" => {
                assert_eq!((int(&sp[1]), int(&sp[2])), (1, 5), "ruled, quintic along θ");
                let rows: Vec<Vec<[f64; 3]>> = list(&sp[3])
                    .iter()
                    .map(|row| list(row).iter().map(|p| f.point(reference(p))).collect())
                    .collect();
                assert_eq!(rows.len(), 2);
                assert_eq!(knot_vector(&sp[8], &sp[10]), vec![0.0, 0.0, 1.0, 1.0]);
                let knots = knot_vector(&sp[9], &sp[11]);
                let face = Ruled {
                    rows: [rows[0].clone(), rows[1].clone()],
                    degree: 5,
                    knots,
                    same_sense,
                };
                // the boundary is the parameter rectangle: its corners are the face's vertices
                let (v0, v1) = (face.knots[0], *face.knots.last().unwrap());
                for corner in [
                    face.at(0.0, v0),
                    face.at(1.0, v0),
                    face.at(0.0, v1),
                    face.at(1.0, v1),
                ] {
                    assert!(face_vertices.contains(&corner), "{corner:?} is a vertex");
                }
                volume += top_volume(&face);
                ruled.push(face);
            }
            other => panic!("unexpected surface {other}"),
        }
    }
    for (edge, u) in &uses {
        assert_eq!(u.len(), 2, "edge #{edge} is used by two faces: {u:?}");
        assert!(u[0].0 != u[1].0 && u[0].1 != u[1].1, "edge #{edge}: {u:?}");
        check_edge_geometry(&f, *edge);
    }
    assert_eq!(uses.len(), f.of_kind("EDGE_CURVE").len(), "no stray edge");
    Checked {
        faces: faces.len(),
        volume_mm3: volume,
        ruled,
    }
}

/// `∫∫ z (σ_u × σ_v)_z du dv` of a top face, mm³ (Gauss–Legendre, exact for the polynomials).
fn top_volume(face: &Ruled) -> f64 {
    let g = gauss(10);
    let d: Vec<Vec<[f64; 3]>> = face
        .rows
        .iter()
        .map(|r| derivative(face.degree, &face.knots, r))
        .collect();
    let dk = &face.knots[1..face.knots.len() - 1];
    let mut sum = 0.0;
    for w in face.knots.windows(2).filter(|w| w[1] > w[0]) {
        let (mid, half) = (0.5 * (w[0] + w[1]), 0.5 * (w[1] - w[0]));
        for &(x, wv) in &g {
            let v = mid + half * x;
            for &(y, wu) in &g[..] {
                let u = 0.5 * (1.0 + y);
                let a = de_boor(face.degree, &face.knots, &face.rows[0], v);
                let b = de_boor(face.degree, &face.knots, &face.rows[1], v);
                let da = de_boor(face.degree - 1, dk, &d[0], v);
                let db = de_boor(face.degree - 1, dk, &d[1], v);
                let p = [0, 1, 2].map(|q| (1.0 - u) * a[q] + u * b[q]);
                let su = [0, 1, 2].map(|q| b[q] - a[q]);
                let sv = [0, 1, 2].map(|q| (1.0 - u) * da[q] + u * db[q]);
                let nz = su[0] * sv[1] - su[1] * sv[0];
                sum += wv * half * 0.5 * wu * p[2] * nz;
            }
        }
    }
    if face.same_sense { sum } else { -sum }
}

/// The vertices of an edge lie on its curve.
fn check_edge_geometry(f: &File, edge: u64) {
    let (_, ep) = f.get(edge);
    let (a, b) = (f.vertex(reference(&ep[1])), f.vertex(reference(&ep[2])));
    let (kind, cp) = f.get(reference(&ep[3]));
    match kind {
        "LINE" => {
            let o = f.point(reference(&cp[1]));
            let (_, vp) = f.get(reference(&cp[2]));
            let (_, dp) = f.get(reference(&vp[1]));
            let d: Vec<f64> = list(&dp[1]).iter().map(real).collect();
            for p in [a, b] {
                let w = [p[0] - o[0], p[1] - o[1], p[2] - o[2]];
                let c = [
                    w[1] * d[2] - w[2] * d[1],
                    w[2] * d[0] - w[0] * d[2],
                    w[0] * d[1] - w[1] * d[0],
                ];
                assert!(c.iter().all(|x| x.abs() < 1e-12), "{p:?} off the line");
            }
        }
        "CIRCLE" => {
            let r = real(&cp[2]);
            for p in [a, b] {
                assert!(
                    (p[0].hypot(p[1]) - r).abs() < 1e-12 * r && p[2] == 0.0,
                    "{p:?}"
                );
            }
        }
        "B_SPLINE_CURVE_WITH_KNOTS" => {
            let pts: Vec<[f64; 3]> = list(&cp[2]).iter().map(|p| f.point(reference(p))).collect();
            assert_eq!((pts[0], *pts.last().unwrap()), (a, b));
        }
        other => panic!("unexpected curve {other}"),
    }
}

/// Largest distance (m) of the written top faces from the exact surface, over a dense grid:
/// at each point the axial gap to `base + surface(θ)` and the radial gap to the radius it
/// should be at.
fn fit_deviation(checked: &Checked, surface: &CamLaw, body: &CamBody) -> f64 {
    let (ri, ro) = (body.inner_radius * 1e3, body.outer_radius * 1e3);
    let mut worst: f64 = 0.0;
    for face in &checked.ruled {
        let distinct: Vec<f64> = {
            let mut k = face.knots.clone();
            k.dedup();
            k
        };
        for w in distinct.windows(2) {
            for i in 0..=97 {
                let v = w[0] + (w[1] - w[0]) * i as f64 / 97.0;
                for u in [0.0, 0.37, 1.0] {
                    let p = face.at(u, v);
                    let theta = p[1].atan2(p[0]).rem_euclid(TAU);
                    let r = p[0].hypot(p[1]);
                    let dz = p[2] - (body.base_height + surface.h(theta)) * 1e3;
                    let dr = r - (ri + u * (ro - ri));
                    worst = worst.max(dz.hypot(dr));
                }
            }
        }
    }
    worst * 1e-3
}

/// Writes `text` as `target/tmp/step/<file>.step`, and its exact volume in mm³ as
/// `<file>.volume`, for the hand check in FreeCAD (docs/export.md).
fn keep(file: &str, text: &str, exact_m3: f64) {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("step");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join(format!("{file}.step")), text).unwrap();
    std::fs::write(
        dir.join(format!("{file}.volume")),
        format!("{:.9}\n", exact_m3 * 1e9),
    )
    .unwrap();
}

fn check_law(name: &str, surface: &CamLaw, body: &CamBody) -> (usize, f64) {
    let text = step::step_string(surface, body, name).unwrap();
    let file: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
        .collect();
    keep(&file, &text, body.exact_volume(surface));
    let checked = check_file(&text);
    let solid = CamSolid::new(surface, body, DEFAULT_FIT_TOLERANCE).unwrap();
    assert_eq!(checked.faces, 3 * solid.top_faces().len() + 1);
    assert_eq!(checked.ruled.len(), solid.top_faces().len());
    let dev = fit_deviation(&checked, surface, body);
    assert!(dev <= DEFAULT_FIT_TOLERANCE, "{name}: fit {dev:e} m");
    assert!(solid.fit_error() <= DEFAULT_FIT_TOLERANCE);
    let exact = body.exact_volume(surface);
    let read = checked.volume_mm3 * 1e-9;
    // the top face is within the fit tolerance of the exact one, axially, over the annulus
    let allowed =
        PI * (body.outer_radius.powi(2) - body.inner_radius.powi(2)) * DEFAULT_FIT_TOLERANCE;
    assert!(
        (read - exact).abs() <= allowed,
        "{name}: {read:e} vs exact {exact:e}"
    );
    assert!((read - exact).abs() <= 2e-5 * exact);
    assert!(
        (solid.volume() - read).abs() <= 1e-12 * exact,
        "{} vs {read}",
        solid.volume()
    );
    (text.len(), (read - exact).abs() / exact)
}

#[test]
fn step_oscar_k1_is_one_closed_shell_of_the_exact_volume() {
    let (bytes, rel) = check_law("OSCAR single-jump cam", &k1_sharp(), &K1_BODY);
    assert!(bytes < 5_000_000, "{bytes} bytes");
    assert!(rel < 1e-6, "{rel}");
    let (bytes, _) = check_law(
        "OSCAR single-jump cam, 0.15 mm blends",
        &k1_blended(),
        &K1_BODY,
    );
    assert!(bytes < 5_000_000, "{bytes} bytes");
}

#[test]
fn step_filleted_polyline_follows_the_cam_surface() {
    let surface = filleted_surface();
    check_law("filleted polyline", &surface, &POLY_BODY);
    // the top face is the surface (offset by the tip), not the pitch curve: at the valley
    // the pitch curve is 0.3 mm higher
    let text = step::step_string(&surface, &POLY_BODY, "filleted polyline").unwrap();
    let checked = check_file(&text);
    let lowest = checked
        .ruled
        .iter()
        .flat_map(|f| f.rows.iter().flatten())
        .map(|p| p[2])
        .fold(f64::INFINITY, f64::min);
    assert!((lowest - (3.0 - 0.3)).abs() < 1e-3, "{lowest}");
}

#[test]
fn step_more_laws_close_and_keep_their_volume() {
    for (jumps, blend, tip) in [(2, 0.0003, 0.0), (3, 0.0002, 0.0001), (1, 0.0003, 0.0002)] {
        let law = oscar(0.010, &OscarParams::paper(jumps, blend)).unwrap();
        let surface = law.surface(tip).unwrap();
        check_law(&format!("k = {jumps}"), &surface, &K1_BODY);
    }
    // a flat cam: one segment, cut in two
    let flat = CamLaw::new(
        0.01,
        vec![camdesign::Segment::Line(camdesign::Line::new(
            0.0,
            0.002,
            TAU * 0.01,
            0.002,
        ))],
    )
    .unwrap();
    check_law("flat", &flat, &K1_BODY);
}

#[test]
fn step_names_and_frame_are_in_the_file() {
    let text = step::step_string(&k1_sharp(), &K1_BODY, "cam 'θ'").unwrap();
    assert!(
        text.contains("PRODUCT('cam ''\\X2\\03B8\\X0\\'''"),
        "{}",
        &text[..2000]
    );
    for line in export::frame::FRAME_LINES {
        // in the file description and in the product's description
        assert_eq!(text.matches(line).count(), 2, "{line}");
    }
    assert!(text.contains("theta = 0 along +x; theta counter-clockwise seen from +z"));
    assert!(text.contains("in use the cam turns clockwise seen from +z"));
    assert!(text.contains("SI_UNIT(.MILLI.,.METRE.)"));
    // reproducible
    assert_eq!(
        text,
        step::step_string(&k1_sharp(), &K1_BODY, "cam 'θ'").unwrap()
    );
}

#[test]
fn step_refuses_bad_input_with_reasons() {
    let low = CamBody {
        base_height: 0.0002,
        ..POLY_BODY
    };
    let e = step::step_string(&filleted_surface(), &low, "x").unwrap_err();
    assert!(
        matches!(e, StepError::Body(ExportError::BaseTooLow { .. })),
        "{e}"
    );
    let e = CamSolid::new(&k1_sharp(), &K1_BODY, 1e-3).unwrap_err();
    assert!(e.to_string().contains("STEP fit tolerance = 1 mm"), "{e}");
    assert!(CamSolid::new(&k1_sharp(), &K1_BODY, f64::NAN).is_err());
}

#[test]
fn step_of_smooth_laws_closes_and_follows_the_exact_surface() {
    use camdesign::smooth::MotionLaw;
    for (name, law) in [
        (
            "cycloidal",
            common::dwell_rise_dwell_fall(MotionLaw::Cycloidal, MotionLaw::Cycloidal),
        ),
        (
            "modified sine across the seam",
            common::fall_across_the_seam(MotionLaw::Cycloidal, MotionLaw::ModifiedSine),
        ),
    ] {
        for tip in [0.0, 0.0005] {
            let surface = law.surface(tip).unwrap();
            // measured against the exact surface (`surface.h` evaluates the exact offset)
            check_law(&format!("{name}, tip {tip}"), &surface, &POLY_BODY);
            let solid = CamSolid::new(&surface, &POLY_BODY, DEFAULT_FIT_TOLERANCE).unwrap();
            let arcs = solid.arc_deviation().unwrap();
            assert!(
                arcs > 0.0 && arcs <= 0.5 * DEFAULT_FIT_TOLERANCE,
                "{arcs:e}"
            );
        }
    }
}
