//! temp
use camdesign::{DriveModel, OscarParams, SliderLoads, oscar};
use std::time::Instant;
#[test]
fn dbg() {
    for blend in [0.0003, 0.00015] {
        let law = oscar(0.010, &OscarParams::paper(1, blend)).unwrap();
        let loads = SliderLoads {
            mass: 0.0015,
            spring_rate: 5000.0,
            preload: 2.0,
            wall_friction: 0.14,
            guide_friction: 0.02,
            contact_friction: 0.0,
        };
        let m = DriveModel::new(&law, 12, loads, 0.0, 0.009).unwrap();
        let t = Instant::now();
        for _ in 0..100 {
            std::hint::black_box(m.peak_drive_and_brake(1.047));
        }
        println!("drive+brake {:?}", t.elapsed() / 100);
        let t = Instant::now();
        for _ in 0..100 {
            std::hint::black_box(m.motor_torque(1.047, 3600));
        }
        println!("report {:?}", t.elapsed() / 100);
        let t = Instant::now();
        for _ in 0..100 {
            std::hint::black_box(m.separation(1.047));
        }
        println!("sep {:?}", t.elapsed() / 100);
        println!("{:?}", m.peak_drive_and_brake(1.047));
    }
}
