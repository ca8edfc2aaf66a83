//! Golden files of the exported geometry: the DXF's entities (layer, kind, coordinates to
//! 1e-6 mm), a digest of the STL (triangle count, volume, bounding box, a hash of the vertex
//! list rounded to 1e-6 mm), the STEP file (its numbers rounded to 9 decimals, the version in
//! its header left out), the machining table and the G-code, for `examples/oscar-k1.toml` (its law as
//! given, by `camforge export`) and `tests/specs/filleted-polyline.toml`.
//!
//! After a reviewed change of the geometry, regenerate them with
//! `UPDATE_GOLDEN=1 cargo test --test golden`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn export(spec: &str, out: &Path) {
    let run = Command::new(env!("CARGO_BIN_EXE_camforge"))
        .args(["export", spec, "--out", out.to_str().unwrap(), "--force"])
        .current_dir(root())
        .output()
        .expect("run camforge");
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
}

fn r6(v: f64) -> String {
    let s = format!("{v:.6}");
    if s == "-0.000000" {
        "0.000000".into()
    } else {
        s
    }
}

/// One line per entity: layer, kind and its defining numbers in mm (and degrees).
fn dxf_listing(path: &Path) -> String {
    let drawing = dxf::Drawing::load_file(path.to_str().unwrap()).expect("the DXF reads back");
    let mut out = String::new();
    writeln!(
        out,
        "version {:?}, $INSUNITS {:?}",
        drawing.header.version, drawing.header.default_drawing_units
    )
    .unwrap();
    for e in drawing.entities() {
        let layer = &e.common.layer;
        let line = match &e.specific {
            dxf::entities::EntityType::Line(l) => {
                format!(
                    "LINE {layer} {} {} {} {}",
                    r6(l.p1.x),
                    r6(l.p1.y),
                    r6(l.p2.x),
                    r6(l.p2.y)
                )
            }
            dxf::entities::EntityType::Arc(a) => format!(
                "ARC {layer} c {} {} r {} a {} {}",
                r6(a.center.x),
                r6(a.center.y),
                r6(a.radius),
                r6(a.start_angle),
                r6(a.end_angle)
            ),
            dxf::entities::EntityType::Ellipse(el) => format!(
                "ELLIPSE {layer} c {} {} major {} {} ratio {} t {} {}",
                r6(el.center.x),
                r6(el.center.y),
                r6(el.major_axis.x),
                r6(el.major_axis.y),
                r6(el.minor_axis_ratio),
                r6(el.start_parameter),
                r6(el.end_parameter)
            ),
            dxf::entities::EntityType::Circle(c) => {
                format!(
                    "CIRCLE {layer} c {} {} r {}",
                    r6(c.center.x),
                    r6(c.center.y),
                    r6(c.radius)
                )
            }
            dxf::entities::EntityType::Text(t) => format!("TEXT {layer} {:?}", t.value),
            dxf::entities::EntityType::MText(t) => format!("MTEXT {layer} {:?}", t.text),
            other => format!("OTHER {layer} {:?}", std::mem::discriminant(other)),
        };
        out.push_str(&line);
        out.push('\n');
    }
    out
}

/// Triangle count, enclosed volume, bounding box and an FNV-1a hash of the vertex list
/// rounded to 1e-6 mm (in file order).
fn stl_digest(path: &Path) -> String {
    let mut f = std::fs::File::open(path).unwrap();
    let mesh = stl_io::read_stl(&mut f).expect("the STL reads back");
    mesh.validate().expect("stl_io validates the mesh");
    let v = &mesh.vertices;
    let mut volume = 0.0f64;
    for t in &mesh.faces {
        let [a, b, c] = t.vertices.map(|i| v[i].0.map(|x| x as f64));
        volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
            + a[2] * (b[0] * c[1] - b[1] * c[0]))
            / 6.0;
    }
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for p in v {
        for k in 0..3 {
            let x = p.0[k] as f64;
            lo[k] = lo[k].min(x);
            hi[k] = hi[k].max(x);
            for byte in r6(x).bytes() {
                hash = (hash ^ byte as u64).wrapping_mul(0x0000_0100_0000_01b3);
            }
        }
    }
    format!(
        "triangles {}\nvertices {}\nvolume_mm3 {:.3}\nbbox_min {} {} {}\nbbox_max {} {} {}\nvertex_hash {hash:016x}\n",
        mesh.faces.len(),
        v.len(),
        volume,
        r6(lo[0]),
        r6(lo[1]),
        r6(lo[2]),
        r6(hi[0]),
        r6(hi[1]),
        r6(hi[2])
    )
}

/// The STEP file with every real number rounded to 9 decimals (a last-bit difference of the
/// platform's sine is not a change of the geometry) and camforge's version taken out.
fn step_listing(path: &Path) -> String {
    let text = std::fs::read_to_string(path).expect("an ASCII STEP file");
    let version = format!("'camforge {}'", env!("CARGO_PKG_VERSION"));
    let text = text.replace(&version, "'camforge <version>'");
    let mut out = String::with_capacity(text.len());
    let b = text.as_bytes();
    let mut i = 0;
    let mut in_string = false;
    while i < b.len() {
        let c = b[i] as char;
        if c == '\'' {
            in_string = !in_string;
        }
        let starts_number = !in_string
            && (c.is_ascii_digit() || c == '-')
            && i > 0
            && matches!(b[i - 1], b'(' | b',');
        if starts_number {
            let mut j = i + 1;
            while j < b.len() && (b[j].is_ascii_digit() || b"+-.E".contains(&b[j])) {
                j += 1;
            }
            let word = &text[i..j];
            if word.contains('.') {
                let v: f64 = word.parse().expect("a STEP real");
                let r = format!("{v:.9}");
                out.push_str(if r == "-0.000000000" {
                    "0.000000000"
                } else {
                    &r
                });
            } else {
                out.push_str(word);
            }
            i = j;
            continue;
        }
        out.push(c);
        i += 1;
    }
    out
}

fn check(name: &str, actual: &str) -> Option<String> {
    let path = root().join("tests/golden").join(name);
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, actual).unwrap();
        return None;
    }
    let expected = std::fs::read_to_string(&path).unwrap_or_default();
    if expected == actual {
        return None;
    }
    let mut diff = format!("{name} differs from tests/golden/{name}:\n");
    let (e, a): (Vec<&str>, Vec<&str>) = (expected.lines().collect(), actual.lines().collect());
    let mut shown = 0;
    for i in 0..e.len().max(a.len()) {
        let (x, y) = (
            e.get(i).copied().unwrap_or("<none>"),
            a.get(i).copied().unwrap_or("<none>"),
        );
        if x != y {
            writeln!(diff, "  line {}:\n    - {x}\n    + {y}", i + 1).unwrap();
            shown += 1;
            if shown == 10 {
                writeln!(diff, "  ...").unwrap();
                break;
            }
        }
    }
    Some(diff)
}

fn golden(spec: &str, stem: &str) {
    let out = std::env::temp_dir().join(format!("camforge-golden-{stem}-{}", std::process::id()));
    export(spec, &out);
    let failures: Vec<String> = [
        check(
            &format!("{stem}.dxf.txt"),
            &dxf_listing(&out.join("cam.dxf")),
        ),
        check(
            &format!("{stem}.stl.txt"),
            &stl_digest(&out.join("cam.stl")),
        ),
        check(
            &format!("{stem}.machining.csv"),
            &std::fs::read_to_string(out.join("machining.csv")).unwrap(),
        ),
        check(
            &format!("{stem}.machining.nc"),
            &std::fs::read_to_string(out.join("machining.nc")).unwrap(),
        ),
        check(
            &format!("{stem}.step.txt"),
            &step_listing(&out.join("cam.step")),
        ),
    ]
    .into_iter()
    .flatten()
    .collect();
    std::fs::remove_dir_all(&out).unwrap();
    assert!(
        failures.is_empty(),
        "{}\n(after review: UPDATE_GOLDEN=1 cargo test --test golden)",
        failures.join("\n")
    );
}

#[test]
fn golden_oscar_k1() {
    golden("examples/oscar-k1.toml", "oscar-k1");
}

#[test]
fn golden_filleted_polyline() {
    golden("tests/specs/filleted-polyline.toml", "filleted-polyline");
}
