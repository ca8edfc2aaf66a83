//! The ISO 10303-21 text of a [`CamSolid`]: AP214 product structure, mm units, the B-rep.

use std::fmt::Write;

use super::CamSolid;

/// Entities written in order, numbered from 1.
struct Data {
    text: String,
    next: u64,
}

impl Data {
    fn add(&mut self, entity: impl AsRef<str>) -> u64 {
        let id = self.next;
        self.next += 1;
        let _ = writeln!(self.text, "#{id}={};", entity.as_ref());
        id
    }

    fn point(&mut self, p: [f64; 3]) -> u64 {
        self.add(format!(
            "CARTESIAN_POINT('',({},{},{}))",
            real(p[0] * 1e3),
            real(p[1] * 1e3),
            real(p[2] * 1e3)
        ))
    }

    fn direction(&mut self, d: [f64; 3]) -> u64 {
        self.add(format!(
            "DIRECTION('',({},{},{}))",
            real(d[0]),
            real(d[1]),
            real(d[2])
        ))
    }

    /// A `LINE` through `p` (m) along the unit direction `d`, parameter in mm.
    fn line(&mut self, p: u64, d: [f64; 3]) -> u64 {
        let dir = self.direction(d);
        let v = self.add(format!("VECTOR('',#{dir},1.)"));
        self.add(format!("LINE('',#{p},#{v})"))
    }

    fn edge(&mut self, from: u64, to: u64, curve: u64) -> u64 {
        self.add(format!("EDGE_CURVE('',#{from},#{to},#{curve},.T.)"))
    }

    /// An `EDGE_LOOP` of `(edge, same direction)`.
    fn edge_loop(&mut self, edges: &[(u64, bool)]) -> u64 {
        let oriented: Vec<String> = edges
            .iter()
            .map(|&(e, fwd)| {
                format!(
                    "#{}",
                    self.add(format!("ORIENTED_EDGE('',*,*,#{e},{})", logical(fwd)))
                )
            })
            .collect();
        self.add(format!("EDGE_LOOP('',({}))", oriented.join(",")))
    }

    /// An `ADVANCED_FACE` with an outer loop and optional holes.
    fn face(
        &mut self,
        outer: &[(u64, bool)],
        holes: &[&[(u64, bool)]],
        surface: u64,
        same: bool,
    ) -> u64 {
        let l = self.edge_loop(outer);
        let mut bounds = vec![self.add(format!("FACE_OUTER_BOUND('',#{l},.T.)"))];
        for h in holes {
            let l = self.edge_loop(h);
            bounds.push(self.add(format!("FACE_BOUND('',#{l},.T.)")));
        }
        self.add(format!(
            "ADVANCED_FACE('',({}),#{surface},{})",
            refs(&bounds),
            logical(same)
        ))
    }
}

/// A STEP real: shortest round-trip decimal, with the point the syntax requires.
fn real(v: f64) -> String {
    // noise below 1e-12 mm (cos 90° and the like) is written as 0
    let v = if v.abs() < 1e-12 { 0.0 } else { v };
    let mut s = format!("{v}");
    if !s.contains('.') {
        s.push('.');
    }
    s
}

fn logical(b: bool) -> &'static str {
    if b { ".T." } else { ".F." }
}

fn refs(ids: &[u64]) -> String {
    ids.iter()
        .map(|i| format!("#{i}"))
        .collect::<Vec<_>>()
        .join(",")
}

fn list<T: ToString>(v: impl IntoIterator<Item = T>) -> String {
    v.into_iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(",")
}

/// A STEP string literal: quotes doubled, backslashes doubled, other than printable ASCII as
/// `\X2\` UTF-16 hex.
fn string(s: &str) -> String {
    let mut out = String::from("'");
    for c in s.chars() {
        match c {
            '\'' => out.push_str("''"),
            '\\' => out.push_str("\\\\"),
            ' '..='~' => out.push(c),
            _ => {
                out.push_str("\\X2\\");
                let mut buf = [0u16; 2];
                for u in c.encode_utf16(&mut buf) {
                    let _ = write!(out, "{u:04X}");
                }
                out.push_str("\\X0\\");
            }
        }
    }
    out.push('\'');
    out
}

/// The whole file.
pub(crate) fn write(solid: &CamSolid, name: &str) -> String {
    let body = solid.body;
    let (ri, ro) = (body.inner_radius, body.outer_radius);
    let mut d = Data {
        text: String::new(),
        next: 1,
    };
    // units and the representation context
    let mm = d.add("(LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.MILLI.,.METRE.))");
    let rad = d.add("(NAMED_UNIT(*) PLANE_ANGLE_UNIT() SI_UNIT($,.RADIAN.))");
    let sr = d.add("(NAMED_UNIT(*) SI_UNIT($,.STERADIAN.) SOLID_ANGLE_UNIT())");
    let unc = d.add(format!(
        "UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-07),#{mm},'distance_accuracy_value','confusion accuracy')"
    ));
    let ctx = d.add(format!(
        "(GEOMETRIC_REPRESENTATION_CONTEXT(3) GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#{unc})) GLOBAL_UNIT_ASSIGNED_CONTEXT((#{mm},#{rad},#{sr})) REPRESENTATION_CONTEXT('cam','3D'))"
    ));
    // the frame
    let origin = d.point([0.0; 3]);
    let z = d.direction([0.0, 0.0, 1.0]);
    let x = d.direction([1.0, 0.0, 0.0]);
    let axis = d.add(format!("AXIS2_PLACEMENT_3D('',#{origin},#{z},#{x})"));
    let plane = d.add(format!("PLANE('',#{axis})"));
    let cyl_in = d.add(format!(
        "CYLINDRICAL_SURFACE('',#{axis},{})",
        real(ri * 1e3)
    ));
    let cyl_out = d.add(format!(
        "CYLINDRICAL_SURFACE('',#{axis},{})",
        real(ro * 1e3)
    ));
    let circ_in = d.add(format!("CIRCLE('',#{axis},{})", real(ri * 1e3)));
    let circ_out = d.add(format!("CIRCLE('',#{axis},{})", real(ro * 1e3)));

    let n = solid.joints.len();
    // vertices: top inner / outer, bottom inner / outer, at every joint
    let vp = |d: &mut Data, p: [f64; 3]| {
        let pt = d.point(p);
        (pt, d.add(format!("VERTEX_POINT('',#{pt})")))
    };
    let mut top_in = Vec::with_capacity(n);
    let mut top_out = Vec::with_capacity(n);
    let mut bot_in = Vec::with_capacity(n);
    let mut bot_out = Vec::with_capacity(n);
    for j in &solid.joints {
        let [c, s, zt] = j.point;
        top_in.push(vp(&mut d, [ri * c, ri * s, zt]));
        top_out.push(vp(&mut d, [ro * c, ro * s, zt]));
        bot_in.push(vp(&mut d, [ri * c, ri * s, 0.0]));
        bot_out.push(vp(&mut d, [ro * c, ro * s, 0.0]));
    }
    // edges at each joint: radial on top, vertical on both walls
    let mut radial = Vec::with_capacity(n);
    let mut up_in = Vec::with_capacity(n);
    let mut up_out = Vec::with_capacity(n);
    for (j, jt) in solid.joints.iter().enumerate() {
        let [c, s, _] = jt.point;
        let l = d.line(top_in[j].0, [c, s, 0.0]);
        radial.push(d.edge(top_in[j].1, top_out[j].1, l));
        let l = d.line(bot_in[j].0, [0.0, 0.0, 1.0]);
        up_in.push(d.edge(bot_in[j].1, top_in[j].1, l));
        let l = d.line(bot_out[j].0, [0.0, 0.0, 1.0]);
        up_out.push(d.edge(bot_out[j].1, top_out[j].1, l));
    }
    let mut faces = Vec::with_capacity(3 * n + 1);
    let mut arcs_in = Vec::with_capacity(n);
    let mut arcs_out = Vec::with_capacity(n);
    for (j, f) in solid.faces.iter().enumerate() {
        let k = (j + 1) % n;
        let fit = &f.fit;
        let mults = list(fit.multiplicities());
        let knots = list(fit.breaks().iter().map(|&t| real(t)));
        // the control rows at R_in and R_out, their ends the vertices' points
        let row = |d: &mut Data, r: f64, a: u64, b: u64| -> Vec<u64> {
            let pts = fit.control_points(r);
            let m = pts.len();
            pts.into_iter()
                .enumerate()
                .map(|(i, p)| match i {
                    0 => a,
                    _ if i + 1 == m => b,
                    _ => d.point(p),
                })
                .collect()
        };
        let row_in = row(&mut d, ri, top_in[j].0, top_in[k].0);
        let row_out = row(&mut d, ro, top_out[j].0, top_out[k].0);
        let curve = |d: &mut Data, pts: &[u64]| {
            d.add(format!(
                "B_SPLINE_CURVE_WITH_KNOTS('',5,({}),.UNSPECIFIED.,.F.,.F.,({mults}),({knots}),.UNSPECIFIED.)",
                refs(pts)
            ))
        };
        let c_in = curve(&mut d, &row_in);
        let c_out = curve(&mut d, &row_out);
        let e_in = d.edge(top_in[j].1, top_in[k].1, c_in);
        let e_out = d.edge(top_out[j].1, top_out[k].1, c_out);
        let surf = d.add(format!(
            "B_SPLINE_SURFACE_WITH_KNOTS('',1,5,(({}),({})),.RULED_SURF.,.F.,.F.,.F.,(2,2),({mults}),(0.,1.),({knots}),.UNSPECIFIED.)",
            refs(&row_in),
            refs(&row_out)
        ));
        // top: normal σ_u × σ_θ = e_r × e_θ = +z, loop counter-clockwise seen from above
        faces.push(d.face(
            &[
                (e_out, true),
                (radial[k], false),
                (e_in, false),
                (radial[j], true),
            ],
            &[],
            surf,
            true,
        ));
        let a_in = d.edge(bot_in[j].1, bot_in[k].1, circ_in);
        let a_out = d.edge(bot_out[j].1, bot_out[k].1, circ_out);
        // outer wall, seen from outside: along the bottom with θ, up, back along the top, down
        faces.push(d.face(
            &[
                (a_out, true),
                (up_out[k], true),
                (e_out, false),
                (up_out[j], false),
            ],
            &[],
            cyl_out,
            true,
        ));
        // bore, seen from the axis: along the bottom against θ, up, along the top, down
        faces.push(d.face(
            &[
                (a_in, false),
                (up_in[j], true),
                (e_in, true),
                (up_in[k], false),
            ],
            &[],
            cyl_in,
            false,
        ));
        arcs_in.push(a_in);
        arcs_out.push(a_out);
    }
    // bottom, seen from below: the outer circle against θ, the bore with θ (a hole)
    let outer: Vec<(u64, bool)> = arcs_out.iter().rev().map(|&e| (e, false)).collect();
    let hole: Vec<(u64, bool)> = arcs_in.iter().map(|&e| (e, true)).collect();
    faces.push(d.face(&outer, &[&hole], plane, false));
    let shell = d.add(format!("CLOSED_SHELL('',({}))", refs(&faces)));
    let brep = d.add(format!("MANIFOLD_SOLID_BREP({},#{shell})", string(name)));
    let rep = d.add(format!(
        "ADVANCED_BREP_SHAPE_REPRESENTATION({},(#{axis},#{brep}),#{ctx})",
        string(name)
    ));
    // AP214 product structure
    let app = d.add("APPLICATION_CONTEXT('core data for automotive mechanical design processes')");
    d.add(format!(
        "APPLICATION_PROTOCOL_DEFINITION('international standard','automotive_design',2000,#{app})"
    ));
    let pctx = d.add(format!("PRODUCT_CONTEXT('',#{app},'mechanical')"));
    let description = format!("camforge face cam. {}", crate::frame::frame_text());
    let product = d.add(format!(
        "PRODUCT({},{},{},(#{pctx}))",
        string(name),
        string(name),
        string(&description)
    ));
    d.add(format!(
        "PRODUCT_RELATED_PRODUCT_CATEGORY('part',$,(#{product}))"
    ));
    let form = d.add(format!("PRODUCT_DEFINITION_FORMATION('','',#{product})"));
    let dctx = d.add(format!(
        "PRODUCT_DEFINITION_CONTEXT('part definition',#{app},'design')"
    ));
    let def = d.add(format!("PRODUCT_DEFINITION('design','',#{form},#{dctx})"));
    let shape = d.add(format!("PRODUCT_DEFINITION_SHAPE('','',#{def})"));
    d.add(format!("SHAPE_DEFINITION_REPRESENTATION(#{shape},#{rep})"));

    let mut out = String::with_capacity(d.text.len() + 1024);
    out.push_str("ISO-10303-21;\nHEADER;\n");
    let _ = writeln!(
        out,
        "FILE_DESCRIPTION(({},{}),'2;1');",
        string(&format!("camforge face cam: {name}")),
        string(&crate::frame::frame_text())
    );
    let _ = writeln!(
        out,
        "FILE_NAME('cam.step','1970-01-01T00:00:00',(''),(''),'camforge {}','camforge','');",
        env!("CARGO_PKG_VERSION")
    );
    out.push_str("FILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));\nENDSEC;\nDATA;\n");
    out.push_str(&d.text);
    out.push_str("ENDSEC;\nEND-ISO-10303-21;\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn real_has_a_point_and_round_trips() {
        assert_eq!(real(12.0), "12.");
        assert_eq!(real(-0.0), "0.");
        assert_eq!(real(1e-15), "0.");
        assert_eq!(real(0.1), "0.1");
        let v = 3.141_592_653_589_793e-5;
        assert_eq!(real(v).parse::<f64>().unwrap(), v);
    }

    #[test]
    fn string_escapes_quotes_and_non_ascii() {
        assert_eq!(string("it's"), "'it''s'");
        assert_eq!(string("θ"), "'\\X2\\03B8\\X0\\'");
        assert_eq!(string("a\\b"), "'a\\\\b'");
    }
}
