//! STL: the cam as a closed solid, tessellated adaptively to a chordal tolerance.
//!
//! # The solid
//!
//! A [`CamBody`] ring from `R_in` to `R_out`, bottom `z = 0`, top `z = base + S(θ)` where `S`
//! is the cam surface (the law offset by the follower tip, `law.surface(tip)`); the same at
//! every radius, so the top face is a ruled surface whose rulings are the radial lines.
//!
//! # The mesh
//!
//! The revolution is cut at angles `θ_i` (every segment end of `S` is one, so corners are
//! exact, except segments shorter than about a micrometre whose chord stays within the
//! tolerance); each angle carries a *line* of vertices: radially across the top and the bottom
//! faces, axially up the bore and the outer wall. Consecutive lines are stitched by a zipper
//! that pairs their vertices by relative position (choosing the fatter triangle where either
//! order would do), so neighbouring lines may have different vertex counts without
//! T-junctions. Every vertex lies on the exact solid; vertices are shared by index (welded by
//! construction, never by comparing floats).
//!
//! # Accuracy (`tol`, the chordal tolerance)
//!
//! The gap between the mesh and the exact solid is bounded as follows (first order in the
//! cell size; the tests measure it on the mesh by sampling every face):
//!
//! - along θ, the chord of `z(θ)` over one step: on a line of the law 0 (z is linear in θ),
//!   on an arc the exact vertical gap of its chord, kept `≤ tol/2` by bisecting the arc; on
//!   a smooth segment of the exact surface (a motion-law piece, offset by the tip) the
//!   proven bound `M Δs²/8` of the chord's vertical gap, `M` a proven bound of `|S''|`
//!   (`c_a |Δh|/Δs² / (1 − ρ/r_min)`, with the certified smallest pitch radius `r_min`),
//!   kept `≤ tol/2` by equal steps;
//! - across a cell: on the top face `F(x, y) = S(atan2(y, x))` has, in the radial/tangential
//!   frame, the Hessian `[[0, −S'/r²], [−S'/r², S''/r²]]` (`S' = dS/dθ`); its twist term
//!   leaves `|S'| Δr Δθ / (4 r)` in a cell of `Δr × r Δθ`. The radial vertices are spaced in
//!   equal steps of `asinh(r / F)` (`F` the steepest `|S'|` beside the line), so a cell is
//!   `Δr ≈ ASPECT · Δθ √(r² + F²)` long: about `ASPECT` times its width on the tilted face,
//!   geometric spacing where the face is flat, uniform where it is steep. The twist error is
//!   then at most `F ASPECT Δθ² √(R_in² + F²) / (4 R_in)`, kept `≤ tol/2` by the step (and
//!   checked band by band against the spacing each line actually got);
//! - around: the walls and the edges of the faces are polygons inscribed in their circles,
//!   with sagitta `R_out (1 − cos(Δθ/2)) ≤ tol`.
//!
//! The top-face gaps are vertical (axial), which bounds the normal distance from above. The
//! volume then differs from the exact `½ (R_out² − R_in²) ∫ (base + S) dθ` by at most
//! `tol` times the area of the faces that carry these errors (see [`volume_tolerance`]);
//! in practice it is several times closer (the inscribed outer wall loses what the inscribed
//! bore gains back in part, and the chords of crests and valleys partly cancel).
//!
//! # Shape of the triangles
//!
//! Neighbouring steps differ by at most a factor 2 and cells are kept near `ASPECT` (1.5) on
//! the faces; up the walls the vertices are spaced in equal steps of `asinh(m t)` (`t` the
//! relative height, `m = F / r` the slope of the top edge), so that cells stay fat both at
//! the bottom and under a steep top edge. With vertices only on radial lines, a triangle that
//! touches the top edge of a wall where the surface is as steep as `β` (at that radius)
//! cannot have all its angles above about `90° − β`: the smallest angle
//! ([`Mesh::min_angle`]) is about half of that under the steepest flank, and 10°–20°
//! elsewhere (8.3° for the paper's cam on a 6 mm bore, where `β = 72°`).

use std::f64::consts::{PI, TAU};
use std::io::Write;

use camdesign::smooth::SmoothSpan;
use camdesign::{Arc, CamLaw, LiftCurve, Segment};

use crate::body::CamBody;
use crate::error::{ExportError, Quantity};
use crate::plane::{arc_angle, chord_gap, overlapping};

/// Most triangles a tessellation may produce.
pub const MAX_TRIANGLES: usize = 20_000_000;

/// Finest chordal tolerance accepted, m (0.1 µm): an STL stores f32 millimetres, whose
/// resolution at a radius of 12 mm is about 1 nm.
pub const MIN_TOLERANCE: f64 = 1e-7;

/// Coarsest angular step, rad, whatever the tolerance (32 steps per revolution).
pub const MAX_STEP: f64 = PI / 16.0;

/// Longest cell across (radially on the faces, axially on the walls), in units of its width
/// along θ.
const ASPECT: f64 = 1.5;

/// Largest ratio between neighbouring angular steps.
const GRADING: f64 = 2.0;

/// A closed triangle mesh with welded vertices (SI: metres).
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    vertices: Vec<[f64; 3]>,
    triangles: Vec<[u32; 3]>,
}

impl Mesh {
    /// The vertices, m.
    pub fn vertices(&self) -> &[[f64; 3]] {
        &self.vertices
    }

    /// The triangles as indices into [`Mesh::vertices`], counter-clockwise seen from outside.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    fn corners(&self, t: &[u32; 3]) -> [[f64; 3]; 3] {
        t.map(|i| self.vertices[i as usize])
    }

    /// Enclosed volume by the divergence theorem, m³ (positive when the faces point outward).
    pub fn volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = self.corners(t);
                dot(a, cross(b, c))
            })
            .sum::<f64>()
            / 6.0
    }

    /// Total surface area, m².
    pub fn area(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = self.corners(t);
                0.5 * norm(cross(sub(b, a), sub(c, a)))
            })
            .sum()
    }

    /// The smallest interior angle of any triangle, rad.
    pub fn min_angle(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| triangle_min_angle(self.corners(t)))
            .fold(f64::INFINITY, f64::min)
    }

    /// Checks that the mesh is a closed, consistently oriented 2-manifold facing outward:
    /// indices in range, no face with a repeated vertex or zero area, every edge used by
    /// exactly two faces in opposite directions, and a positive enclosed volume.
    pub fn validate(&self) -> Result<(), ExportError> {
        let bad = |reason: String| Err(ExportError::BadMesh { reason });
        let nv = self.vertices.len() as u32;
        // the directed edges as packed keys `a << 32 | b`
        let mut keys: Vec<u64> = Vec::with_capacity(3 * self.triangles.len());
        for (f, t) in self.triangles.iter().enumerate() {
            if t.iter().any(|&i| i >= nv) {
                return bad(format!(
                    "face {f} refers to a vertex beyond the {nv} there are"
                ));
            }
            if t[0] == t[1] || t[1] == t[2] || t[2] == t[0] {
                return bad(format!("face {f} repeats a vertex: {t:?}"));
            }
            let [a, b, c] = self.corners(t);
            if !(norm(cross(sub(b, a), sub(c, a))) > 0.0) {
                return bad(format!("face {f} has zero area"));
            }
            for k in 0..3 {
                keys.push((u64::from(t[k]) << 32) | u64::from(t[(k + 1) % 3]));
            }
        }
        // A closed, consistently oriented mesh has no repeated directed edge, and its
        // reversed edges are the same set. Only a mesh that fails takes the slower walk
        // below, which names the face.
        keys.sort_unstable();
        let unique = keys.windows(2).all(|w| w[0] != w[1]);
        let closed = unique && {
            let mut reversed: Vec<u64> = keys.iter().map(|k| k.rotate_left(32)).collect();
            reversed.sort_unstable();
            reversed == keys
        };
        drop(keys);
        if !closed {
            let mut edges: Vec<(u32, u32, usize)> = Vec::with_capacity(3 * self.triangles.len());
            for (f, t) in self.triangles.iter().enumerate() {
                for k in 0..3 {
                    edges.push((t[k], t[(k + 1) % 3], f));
                }
            }
            edges.sort_unstable();
            for w in edges.windows(2) {
                if (w[0].0, w[0].1) == (w[1].0, w[1].1) {
                    return bad(format!(
                        "edge {} → {} is used in the same direction by faces {} and {}",
                        w[0].0, w[0].1, w[0].2, w[1].2
                    ));
                }
            }
            for &(a, b, f) in &edges {
                if edges.binary_search_by(|e| (e.0, e.1).cmp(&(b, a))).is_err() {
                    return bad(format!(
                        "edge {a} → {b} of face {f} has no face on its other side"
                    ));
                }
            }
        }
        let v = self.volume();
        if !(v > 0.0) {
            return bad(format!(
                "the enclosed volume {:.6e} mm³ is not positive: faces point inward",
                v * 1e9
            ));
        }
        Ok(())
    }

    /// Writes the mesh as binary STL (millimetres, f32, facet normals from the f64 geometry)
    /// with the header [`header`] of the title "camforge face cam".
    pub fn write_binary(&self, out: &mut impl Write) -> Result<(), ExportError> {
        self.write_binary_named("camforge face cam", out)
    }

    /// [`Mesh::write_binary`] with `name` (the spec's name) in the 80-byte header.
    pub fn write_binary_named(&self, name: &str, out: &mut impl Write) -> Result<(), ExportError> {
        out.write_all(&self.to_binary_named(name))?;
        Ok(())
    }

    /// The binary STL file as bytes, see [`Mesh::write_binary`].
    pub fn to_binary(&self) -> Vec<u8> {
        self.to_binary_named("camforge face cam")
    }

    /// The binary STL file as bytes with `name` in the header, see [`header`].
    pub fn to_binary_named(&self, name: &str) -> Vec<u8> {
        let to_mm = |p: [f64; 3]| stl_io::Vector::new(p.map(|c| (c * 1e3) as f32));
        let tris = self.triangles.iter().map(|t| {
            let [a, b, c] = self.corners(t);
            let n = cross(sub(b, a), sub(c, a));
            let l = norm(n);
            stl_io::Triangle {
                normal: stl_io::Vector::new(n.map(|x| (x / l) as f32)),
                vertices: [to_mm(a), to_mm(b), to_mm(c)],
            }
        });
        let mut v = Vec::with_capacity(84 + 50 * self.triangles.len());
        stl_io::write_stl(&mut v, tris).expect("writing to a Vec<u8> cannot fail");
        v[..80].copy_from_slice(&header(name));
        v
    }
}

/// The 80-byte header of the binary STL: `"<name>; mm; z=0 bottom, theta=0 +x, ccw from +z"`
/// in printable ASCII, cut to fit and padded with spaces. It never starts with `solid` (which
/// makes some readers take a binary file for ASCII): such a name gets `cam ` before it.
pub fn header(name: &str) -> [u8; 80] {
    const FRAME: &str = "; mm; z=0 bottom, theta=0 +x, ccw from +z";
    let mut name = crate::frame::ascii(name);
    if name.trim_start().to_ascii_lowercase().starts_with("solid") {
        name.insert_str(0, "cam ");
    }
    let room = 80 - FRAME.len();
    if name.len() > room {
        name.truncate(room);
    }
    let mut h = [b' '; 80];
    let text = format!("{name}{FRAME}");
    h[..text.len()].copy_from_slice(text.as_bytes());
    h
}

/// The volume error a tessellation to `tolerance` allows, m³: `tolerance` times the area of
/// the faces whose position it bounds (the top face, projected, and both walls at their
/// highest), plus the error estimate of the exact volume's quadratures
/// ([`CamBody::volume_error`], 0 without offset smooth segments).
pub fn volume_tolerance(surface: &CamLaw, body: &CamBody, tolerance: f64) -> f64 {
    let (ri, ro) = (body.inner_radius, body.outer_radius);
    let top = body.base_height + surface.lift_range().1;
    tolerance * (PI * (ro * ro - ri * ri) + TAU * (ro + ri) * top) + body.volume_error(surface)
}

/// Tessellates the cam `body` whose top face is `base + surface(θ)` to the chordal
/// `tolerance` (m), as described in the [module docs](self).
///
/// Errors: a body that is not a ring, a base too low for the surface
/// ([`ExportError::BaseTooLow`]), a tolerance that is not finite or below
/// [`MIN_TOLERANCE`], or a mesh beyond [`MAX_TRIANGLES`].
pub fn tessellate(surface: &CamLaw, body: &CamBody, tolerance: f64) -> Result<Mesh, ExportError> {
    body.check_surface(surface)?;
    if !(tolerance.is_finite() && tolerance >= MIN_TOLERANCE) {
        return Err(ExportError::InvalidInput {
            name: "tessellation tolerance",
            value: tolerance,
            quantity: Quantity::Length,
            rule: format!(
                "must be a finite length of at least {} mm (STL stores f32 millimetres)",
                camdesign::LawError::format_mm(MIN_TOLERANCE)
            ),
        });
    }
    let (ri, ro) = (body.inner_radius, body.outer_radius);
    let lines = plan(surface, body, tolerance)?;
    let n = lines.len();
    // Vertices, line by line; the corners are shared by the faces and the walls.
    let mut vertices: Vec<[f64; 3]> = Vec::new();
    let mut idx: Vec<LineIndices> = Vec::with_capacity(n);
    for l in &lines {
        let (c, s) = (l.theta.cos(), l.theta.sin());
        let mut push = |r: f64, z: f64| {
            vertices.push([r * c, r * s, z]);
            (vertices.len() - 1) as u32
        };
        let top: Vec<u32> = l.radii.iter().map(|&r| push(r, l.z)).collect();
        let bottom: Vec<u32> = l.bottom.iter().map(|&r| push(r, 0.0)).collect();
        let rel = |radii: &[f64]| radii.iter().map(|&r| (r - ri) / (ro - ri)).collect();
        let mut wall = |up: &[f64], r: f64, first: u32, last: u32| {
            let m = up.len() - 1;
            let mut v = Vec::with_capacity(m + 1);
            v.push(first);
            for &t in &up[1..m] {
                v.push(push(r, l.z * t));
            }
            v.push(last);
            (v, up.to_vec())
        };
        let outer = wall(&l.outer, ro, bottom[bottom.len() - 1], top[top.len() - 1]);
        let inner = wall(&l.inner, ri, bottom[0], top[0]);
        idx.push(LineIndices {
            top: (top, rel(&l.radii)),
            bottom: (bottom, rel(&l.bottom)),
            outer,
            inner,
        });
    }
    // Stitch each line to the next.
    let estimate: usize = lines.iter().map(LinePlan::triangles).sum();
    let mut triangles = Vec::with_capacity(estimate);
    for i in 0..n {
        let (a, b) = (&idx[i], &idx[(i + 1) % n]);
        let mut band = |a: (&[u32], &[f64]), b: (&[u32], &[f64]), face| {
            zip(a, b, face, &vertices, &mut triangles)
        };
        band((&a.top.0, &a.top.1), (&b.top.0, &b.top.1), Face::Top);
        band(
            (&a.bottom.0, &a.bottom.1),
            (&b.bottom.0, &b.bottom.1),
            Face::Bottom,
        );
        band(
            (&a.outer.0, &a.outer.1),
            (&b.outer.0, &b.outer.1),
            Face::Outer,
        );
        band(
            (&a.inner.0, &a.inner.1),
            (&b.inner.0, &b.inner.1),
            Face::Inner,
        );
    }
    Ok(Mesh {
        vertices,
        triangles,
    })
}

/// One line of vertices: its angle, the height of the top face there, the radii of its
/// vertices across the faces, and the number of cells up each wall.
struct LinePlan {
    theta: f64,
    z: f64,
    /// Radii of the vertices across the top face.
    radii: Vec<f64>,
    /// Radii of the vertices across the bottom face.
    bottom: Vec<f64>,
    /// Relative heights (0 to 1) of the vertices up the outer wall.
    outer: Vec<f64>,
    /// Relative heights (0 to 1) of the vertices up the bore.
    inner: Vec<f64>,
}

impl LinePlan {
    /// Triangles of the bands that start at this line (about as many as it has cells).
    fn triangles(&self) -> usize {
        2 * (self.radii.len() + self.bottom.len() + self.outer.len() + self.inner.len() - 4)
    }
}

/// Relative heights of the vertices up a wall of radius `r` and height `z`, on a line beside
/// bands of width `dtheta` under a top edge as steep as `slope = |dz/dθ|`.
///
/// The cells between two lines are parallelograms sheared by `m t` at relative height `t`,
/// `m = slope / r`; a cell `Δz ≈ ASPECT · r Δθ · √(1 + (m t)²)` tall, about `ASPECT` times its
/// slanted side, stays fat at the bottom (a rectangle) and under the edge (a rhombus). Steps
/// of equal `asinh(m t)` give exactly that spacing (uniform when the edge is flat).
fn wall_heights(z: f64, r: f64, slope: f64, dtheta: f64) -> Vec<f64> {
    let m = slope / r;
    let cell = ASPECT * r * dtheta / z; // relative height of a cell where m t = 0
    // never allocate more rows than the whole mesh may hold: the caller's triangle count
    // then refuses the mesh (`MeshTooLarge`) instead of the allocation failing
    let cap = MAX_TRIANGLES / 4;
    if m < 1e-6 {
        let p = ((1.0 / cell).ceil().min(cap as f64) as usize).max(1);
        return (0..=p).map(|j| j as f64 / p as f64).collect();
    }
    let span = m.asinh();
    let p = ((span / (m * cell)).ceil().min(cap as f64) as usize).max(1);
    let mut t: Vec<f64> = (0..=p)
        .map(|j| (span * j as f64 / p as f64).sinh() / m)
        .collect();
    t[p] = 1.0;
    t
}

/// Spacing of the vertices across the faces on one line: steps of `c Δθ` in
/// `u = asinh(r / F)` (`F` the steepest `|dS/dθ|` beside the line), so that a cell is
/// `Δr ≈ c Δθ √(r² + F²)` long radially, about `c` times its width along θ on the tilted top
/// face (`Δθ √(r² + F²)`): geometric spacing where the face is flat, uniform where it is steep.
struct Across {
    f: f64,
    u0: f64,
    du: f64,
    n: usize,
}

impl Across {
    fn new(ri: f64, ro: f64, slope: f64, dtheta: f64) -> Across {
        let f = if slope > 1e-9 * ri { slope } else { 0.0 };
        let u = |r: f64| if f > 0.0 { (r / f).asinh() } else { r.ln() };
        let (u0, u1) = (u(ri), u(ro));
        let n = (((u1 - u0) / (ASPECT * dtheta)).ceil() as usize).max(1);
        Across {
            f,
            u0,
            du: (u1 - u0) / n as f64,
            n,
        }
    }

    /// Radius of vertex `k` (`k = n` is the outer radius, set exactly by the caller).
    fn radius(&self, k: usize) -> f64 {
        let u = self.u0 + self.du * k as f64;
        if self.f > 0.0 {
            self.f * u.sinh()
        } else {
            u.exp()
        }
    }
}

/// Whether `a` and `b` are lines of the same slope (the joint between them is no corner).
fn collinear(a: &Segment, b: &Segment) -> bool {
    match (a, b) {
        (Segment::Line(p), Segment::Line(q)) => (p.slope() - q.slope()).abs() <= 1e-12,
        _ => false,
    }
}

/// Chooses the angles of the vertex lines and the vertices on each.
fn plan(surface: &CamLaw, body: &CamBody, tol: f64) -> Result<Vec<LinePlan>, ExportError> {
    let (ri, ro) = (body.inner_radius, body.outer_radius);
    let steps = Steps::new(surface.pitch_radius(), ri, ro, tol);
    let mut theta = Vec::new();
    // a joint between two lines of one slope is no corner: a run of such lines is planned as
    // the one line it is (a polyline of many collinear corners would otherwise pay a vertex
    // line for each)
    let segments = surface.segments();
    let mut i = 0;
    while i < segments.len() {
        let mut j = i;
        while j + 1 < segments.len() && collinear(&segments[j], &segments[j + 1]) {
            j += 1;
        }
        match (&segments[i], &segments[j]) {
            (Segment::Line(a), Segment::Line(b)) if j > i => {
                let run = camdesign::Line::new(a.s0, a.h0, b.s1, b.h1);
                steps.subdivide(&Segment::Line(run), &mut theta);
            }
            _ => {
                for g in &segments[i..=j] {
                    steps.subdivide(g, &mut theta);
                }
            }
        }
        i = j + 1;
    }
    theta.push(TAU);
    merge_tiny(
        &mut theta,
        surface,
        MIN_FACE.max(0.1 * tol) / ri,
        steps.around,
        steps.half_tol,
    );
    grade(&mut theta);
    let too_many = |lines: usize| ExportError::MeshTooLarge {
        tolerance_mm: tol * 1e3,
        triangles: 8 * lines,
        limit: MAX_TRIANGLES,
    };
    // A band's twist error depends on the radial spacing of both its lines, which each line
    // takes from the steeper of its two bands: split the bands that come out too coarse.
    loop {
        let n = theta.len() - 1;
        if 8 * n > MAX_TRIANGLES {
            return Err(too_many(n));
        }
        let width: Vec<f64> = theta.windows(2).map(|w| w[1] - w[0]).collect();
        let slope: Vec<f64> = theta
            .windows(2)
            .map(|w| band_slope(surface, w[0], w[1]))
            .collect();
        let first_cell: Vec<f64> = (0..n)
            .map(|i| {
                let p = (i + n - 1) % n;
                let a = Across::new(ri, ro, slope[i].max(slope[p]), width[i].min(width[p]));
                (a.radius(1).min(ro) - ri) / ri
            })
            .collect();
        let mut split = vec![false; n];
        let mut any = false;
        for s in 0..n {
            let dr = first_cell[s].max(first_cell[(s + 1) % n]);
            if slope[s] * dr * width[s] / 4.0 > steps.half_tol * (1.0 + 1e-9) {
                split[s] = true;
                any = true;
            }
        }
        if !any {
            let mut lines = Vec::with_capacity(n);
            let mut estimate = 0;
            for i in 0..n {
                let p = (i + n - 1) % n;
                let (dt, f) = (width[i].min(width[p]), slope[i].max(slope[p]));
                let z = body.base_height + surface.h(theta[i]);
                let across = Across::new(ri, ro, f, dt);
                let radii_of = |a: Across| {
                    let mut r: Vec<f64> = (0..a.n).map(|k| a.radius(k)).collect();
                    r[0] = ri;
                    r.push(ro);
                    r
                };
                let radii = radii_of(across);
                // the flat bottom is not tilted: geometric spacing
                let bottom = radii_of(Across::new(ri, ro, 0.0, dt));
                let line = LinePlan {
                    theta: theta[i],
                    z,
                    radii,
                    bottom,
                    outer: wall_heights(z, ro, f, dt),
                    inner: wall_heights(z, ri, f, dt),
                };
                estimate += line.triangles();
                if estimate > MAX_TRIANGLES {
                    return Err(ExportError::MeshTooLarge {
                        tolerance_mm: tol * 1e3,
                        triangles: estimate * n / (i + 1),
                        limit: MAX_TRIANGLES,
                    });
                }
                lines.push(line);
            }
            return Ok(lines);
        }
        let mut next = Vec::with_capacity(theta.len() + n / 4);
        for s in 0..n {
            next.push(theta[s]);
            if split[s] {
                next.push(0.5 * (theta[s] + theta[s + 1]));
            }
        }
        next.push(TAU);
        theta = next;
        grade(&mut theta);
    }
}

/// Steepest `|dS/dθ|` (m/rad) of the surface over the band `[a, b]`: on each segment at an
/// end of the overlap (a line has one slope, and along an arc the slope is monotone); on a
/// smooth segment the exact steepest slope of the overlapping clip.
fn band_slope(surface: &CamLaw, a: f64, b: f64) -> f64 {
    let rp = surface.pitch_radius();
    overlapping(surface, a, b)
        .map(|(g, s0, s1)| match g {
            Segment::Smooth(p) if s1 > s0 => SmoothSpan { s0, s1, ..*p }.steepest_slope(),
            _ => g.dh(s0).abs().max(g.dh(s1).abs()),
        })
        .fold(0.0, f64::max)
        * rp
}

/// Thinnest step kept at the bore where it can be merged away, m (1 µm): an STL face much
/// smaller than this is below the resolution of f32 millimetres.
const MIN_FACE: f64 = 1e-6;

/// Drops a step end closer than `min_step` (rad) to the previous one when the merged step is
/// at most `max_step` and the chord of z over it stays within `half_tol`: a short segment
/// (say a fillet between lines of nearly the same slope, a micrometre long) would otherwise
/// give faces far below the tolerance and the resolution of f32. `theta` runs from 0 to 2π
/// inclusive; both ends stay.
fn merge_tiny(theta: &mut Vec<f64>, surface: &CamLaw, min_step: f64, max_step: f64, half_tol: f64) {
    let n = theta.len();
    let mut out = Vec::with_capacity(n);
    out.push(theta[0]);
    for k in 1..n - 1 {
        let prev = out[out.len() - 1];
        let tiny = theta[k] - prev < min_step || theta[k + 1] - theta[k] < min_step;
        if tiny
            && theta[k + 1] - prev <= max_step
            && chord_gap(surface, prev, theta[k + 1]) <= half_tol
        {
            continue;
        }
        out.push(theta[k]);
    }
    out.push(theta[n - 1]);
    *theta = out;
}

/// The vertices of one line, each run with the relative positions of its vertices:
/// `(r − R_in) / (R_out − R_in)` across the faces, `z / z_top` up the walls.
struct LineIndices {
    top: (Vec<u32>, Vec<f64>),
    bottom: (Vec<u32>, Vec<f64>),
    /// Vertices up the outer wall and their relative heights.
    outer: (Vec<u32>, Vec<f64>),
    /// Vertices up the bore and their relative heights.
    inner: (Vec<u32>, Vec<f64>),
}

#[derive(Clone, Copy, PartialEq)]
enum Face {
    Top,
    Bottom,
    Outer,
    Inner,
}

/// Triangulates the band between the vertex lines `a` (at θ) and `b` (at the next θ), each
/// given with the relative positions of its vertices along the line (0 to 1, outward on the
/// faces, upward on the walls). At each step it either advances on `a`, adding
/// `(a_k, a_{k+1}, b_j)`, or on `b`, adding `(a_k, b_{j+1}, b_j)`. It pairs the vertices by
/// position, which keeps the band balanced; where the two next vertices are within half a
/// step of each other either move is allowed, and the triangle with the larger smallest angle
/// wins (on the walls below a steep top edge the cells are sheared parallelograms, whose long
/// diagonal would make slivers).
///
/// Orientation: on the faces both triangles run counter-clockwise in the `(r, θ)` plane,
/// which the polar map keeps (its Jacobian is `r > 0`), so they face `+z` (top). On the walls
/// the reversed triangles run counter-clockwise in `(θ, z)`, whose normal `∂θ × ∂z` points
/// away from the axis (outer wall). Bottom and bore take the other orientation.
fn zip(
    (a, pa): (&[u32], &[f64]),
    (b, pb): (&[u32], &[f64]),
    face: Face,
    vertices: &[[f64; 3]],
    out: &mut Vec<[u32; 3]>,
) {
    let (na, nb) = (a.len() - 1, b.len() - 1);
    let quality = |t: [u32; 3]| triangle_min_angle(t.map(|i| vertices[i as usize]));
    let (mut k, mut j) = (0, 0);
    while k < na || j < nb {
        let advance_a = if k == na {
            false
        } else if j == nb {
            true
        } else {
            let slack = 0.5 * (pa[k + 1] - pa[k]).max(pb[j + 1] - pb[j]);
            let may_a = pa[k + 1] <= pb[j + 1] + slack;
            let may_b = pb[j + 1] <= pa[k + 1] + slack;
            if may_a && may_b {
                quality([a[k], a[k + 1], b[j]]) >= quality([a[k], b[j + 1], b[j]])
            } else {
                may_a
            }
        };
        let t = if advance_a {
            [a[k], a[k + 1], b[j]]
        } else {
            [a[k], b[j + 1], b[j]]
        };
        out.push(match face {
            Face::Top | Face::Inner => t,
            Face::Bottom | Face::Outer => [t[0], t[2], t[1]],
        });
        if advance_a {
            k += 1;
        } else {
            j += 1;
        }
    }
}

/// The angular step limits of one tessellation.
struct Steps {
    pitch_radius: f64,
    inner_radius: f64,
    /// Half the tolerance: for the chord along θ, and for the twist across a cell.
    half_tol: f64,
    /// Step of the inscribed polygon at the outer radius.
    around: f64,
}

impl Steps {
    fn new(pitch_radius: f64, inner_radius: f64, outer_radius: f64, tol: f64) -> Steps {
        let around = 2.0 * (1.0 - (tol / outer_radius).min(1.0)).acos();
        Steps {
            pitch_radius,
            inner_radius,
            half_tol: 0.5 * tol,
            around: around.min(MAX_STEP),
        }
    }

    /// Largest step where the top face rises at `slope = |dS/dθ|` (m/rad).
    fn limit(&self, slope: f64) -> f64 {
        // twist at the bore, with Δr = ASPECT Δθ √(r² + F²) (see `Across`):
        // F · ASPECT Δθ² √(r² + F²) / (4 r) ≤ tol / 2
        let r = self.inner_radius;
        let twist = if slope > 0.0 {
            (4.0 * self.half_tol * r / (ASPECT * slope * r.hypot(slope))).sqrt()
        } else {
            f64::INFINITY
        };
        self.around.min(twist)
    }

    /// Pushes the start of `g` and its inner step angles (rad) onto `out`.
    fn subdivide(&self, g: &Segment, out: &mut Vec<f64>) {
        let rp = self.pitch_radius;
        match g {
            Segment::Line(l) => {
                let span = l.length() / rp;
                let m = (span / self.limit(rp * l.slope().abs())).ceil().max(1.0) as usize;
                for j in 0..m {
                    out.push((l.s0 + l.length() * j as f64 / m as f64) / rp);
                }
            }
            Segment::Smooth(p) => {
                // The chord of z(θ) over a step of Δs along s is within M Δs²/8 of it
                // vertically (linear interpolation of a function with |Y''| ≤ M, the proven
                // bound of `second_derivative_bounds`, per cell where the offset is tight);
                // and the step keeps the twist limit at the clip's steepest slope (exact).
                let twist = self.limit(rp * p.steepest_slope());
                for (xa, xb, m) in crate::smooth::second_derivative_bounds(p) {
                    let chord = (8.0 * self.half_tol / m).sqrt() / rp;
                    let step = chord.min(twist);
                    let span = (xb - xa) / rp;
                    let n = (span / step).ceil().clamp(1.0, 1e9) as usize;
                    for j in 0..n {
                        out.push((xa + (xb - xa) * j as f64 / n as f64) / rp);
                    }
                }
            }
            Segment::Arc(a) => {
                out.push(a.s0 / rp);
                let (p0, p1) = (arc_angle(a, a.s0), arc_angle(a, a.s1));
                self.bisect(a, p0, p1, 0, out);
            }
        }
    }

    /// Splits the piece of `a` from circle angle `p0` to `p1` until its chord and step pass,
    /// pushing the inner split angles in order of increasing `s`.
    fn bisect(&self, a: &Arc, p0: f64, p1: f64, depth: u32, out: &mut Vec<f64>) {
        let rp = self.pitch_radius;
        let at = |p: f64| (a.cs + a.radius * p.cos(), a.ch + a.radius * p.sin());
        let ((s0, h0), (s1, h1)) = (at(p0), at(p1));
        let pm = 0.5 * (p0 + p1);
        let (sm, hm) = at(pm);
        // the chord is farthest (vertically too) from the arc where the arc is parallel to it
        let gap = (hm - (h0 + (h1 - h0) * (sm - s0) / (s1 - s0))).abs();
        // dh/ds = −cot φ is monotone along an arc: its extreme is at an end
        let slope = rp * (p0.cos() / p0.sin()).abs().max((p1.cos() / p1.sin()).abs());
        let fine = gap <= self.half_tol && (s1 - s0).abs() / rp <= self.limit(slope);
        if fine || depth >= 48 {
            return;
        }
        self.bisect(a, p0, pm, depth + 1, out);
        out.push(sm / rp);
        self.bisect(a, pm, p1, depth + 1, out);
    }
}

/// Halves every step more than [`GRADING`] times a neighbour (cyclically) until none is.
/// `theta` runs from 0 to 2π inclusive.
fn grade(theta: &mut Vec<f64>) {
    loop {
        let n = theta.len() - 1;
        let d = |i: usize| theta[i + 1] - theta[i];
        let mut out = Vec::with_capacity(theta.len() + theta.len() / 4);
        out.push(theta[0]);
        let mut changed = false;
        for i in 0..n {
            let near = d((i + n - 1) % n).min(d((i + 1) % n));
            if d(i) > GRADING * near * (1.0 + 1e-12) {
                out.push(0.5 * (theta[i] + theta[i + 1]));
                changed = true;
            }
            out.push(theta[i + 1]);
        }
        *theta = out;
        if !changed {
            return;
        }
    }
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

fn triangle_min_angle([a, b, c]: [[f64; 3]; 3]) -> f64 {
    let angle = |p: [f64; 3], q: [f64; 3], r: [f64; 3]| {
        let (u, v) = (sub(q, p), sub(r, p));
        norm(cross(u, v)).atan2(dot(u, v))
    };
    angle(a, b, c).min(angle(b, c, a)).min(angle(c, a, b))
}

#[cfg(test)]
mod tests;
