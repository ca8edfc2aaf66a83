use std::f64::consts::TAU;
use camdesign::smooth::{MotionLaw, Smooth, SmoothSpan, fit_law};
use camdesign::{CamLaw, Line, Segment};

fn law(rise: MotionLaw, fall: MotionLaw) -> CamLaw {
    let rp = 0.01;
    let l = TAU * rp;
    let (a, b, c, d) = (0.05 * l, 0.55 * l, 0.60 * l, 0.90 * l);
    let h = 0.004;
    CamLaw::new(rp, vec![
        Segment::Line(Line::new(0.0, 0.0, a, 0.0)),
        Segment::Smooth(SmoothSpan::new(Smooth::new(a, 0.0, b, h, rise).unwrap())),
        Segment::Line(Line::new(b, h, c, h)),
        Segment::Smooth(SmoothSpan::new(Smooth::new(c, h, d, 0.0, fall).unwrap())),
        Segment::Line(Line::new(d, 0.0, l, 0.0)),
    ]).unwrap()
}

#[test]
fn probe() {
    let law = law(MotionLaw::Cycloidal, MotionLaw::ModifiedSine);
    let surf = law.surface(0.0005).unwrap();
    println!("surface segs {}", surf.segments().len());
    for tol in [5e-7, 5e-9] {
        for (name, l) in [("pitch", &law), ("surface", &surf)] {
            let t = std::time::Instant::now();
            let f = fit_law(l, tol).unwrap();
            println!("{name} tol {tol}: {} prims, dev {:?} sampled {:?} in {:?}", f.primitives, f.deviation, f.sampled_deviation, t.elapsed());
        }
    }
    let path = surf.offset_up(0.000145).unwrap();
    let f = fit_law(&path, 5e-7).unwrap();
    println!("path {} prims dev {:?}", f.primitives, f.deviation);
}
