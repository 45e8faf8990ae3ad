//! The closed loop scores a run as it flies (`quadsim::metrics::Scorer`, issue 26: a run that
//! writes no record keeps none); a recorded run scored afterwards (`Metrics::of`, what
//! `quadsim metrics --csv` does with a CSV read back) gives the same bits. Checked for every
//! controller of dist/fmus.json on a held reference with a rotor fault (the after-fault metrics
//! and QuadFaultTolerant's `detection_time`), a steps reference (the step response) and a circle.

use std::path::Path;

use quadsim::{Fmu, Metrics, Options, Scenario};

mod common;
use common::dist;

fn scenario(file: &str) -> Scenario {
    Scenario::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios").join(file)).unwrap()
}

#[test]
fn scoring_while_flying_equals_scoring_the_record() {
    let dir = dist();
    let plant = Fmu::load(&dir.join("QuadrotorPlant.fmu")).unwrap();
    let mut hold = scenario("rotor_loss_12s.json");
    hold.faults[0].time = 2.0;
    hold.duration = 8.0;
    let mut steps = scenario("x_step_5m_wind.json");
    steps.duration = 6.0;
    let mut circle = scenario("circle_gyro_bias.json");
    circle.duration = 6.0;
    assert!(matches!(circle.reference, quadsim::scenario::Reference::Circle { .. }));
    let scenarios = [("hold", hold), ("steps", steps), ("circle", circle)];
    assert!(matches!(scenarios[1].1.reference, quadsim::scenario::Reference::Steps { .. }));
    let controllers: Vec<_> = quadsim::registry(&dir).unwrap().into_iter().filter(|e| e.kind == "controller").collect();
    assert!(controllers.len() >= 6);
    let json = |m: &Option<Metrics>| serde_json::to_string(m).unwrap();
    let mut detection_seen = false;
    for entry in controllers {
        let controller = Fmu::load(&dir.join(&entry.file)).unwrap();
        for (what, s) in &scenarios {
            let run = |record_all| {
                quadsim::run(s, &plant, &controller, Options { progress: false, record_all, ..Options::default() })
                    .unwrap()
            };
            let (bare, full) = (run(false), run(true));
            let id = format!("{}, {what}", entry.identifier);
            assert!(bare.names.is_empty(), "{id}: a run without the record keeps no column");
            assert!(full.names.len() > 20, "{id}: the record of every signal");
            let m = bare.metrics.as_ref().unwrap_or_else(|| panic!("{id}: not scored"));
            assert_eq!(json(&bare.metrics), json(&full.metrics), "{id}: scored with and without the record");
            assert_eq!(json(&Metrics::of(s, &full)), json(&full.metrics), "{id}: the record scored afterwards");
            assert_eq!(m.step_axis.is_some(), *what == "steps", "{id}: a step response only for steps");
            assert_eq!(m.max_altitude_loss_after_fault_m.is_some(), *what == "hold", "{id}: after the rotor fault");
            assert!(m.mean_motor_cmd.is_some_and(|u| u > 0.2 && u < 0.9), "{id}: effort {m:?}");
            detection_seen |= m.detection_time_s.is_some();
        }
    }
    assert!(detection_seen, "QuadFaultTolerant reports its detection time");
}
