//! Every value inside a declared range works: each finite bound of each
//! parameter, set alone, initializes and steps with finite outputs — alone
//! with reference errors and a 0.5 rad/s gyro bias on the input, and for
//! 1 s closed loop with the plant (bias on, reference steps at 0.5 s).

use ::QuadKalmanPID::{KalmanPidVar, QuadKalmanPid};
use QuadrotorPlant::QuadrotorPlant;
use fmi2_cs::Causality;
use fmi2_cs::testing::{Harness, parameter_bounds};

const SIGNALS: [&str; 5] = ["position_measured", "velocity_measured", "attitude_measured", "gyro", "accelerometer"];

fn assert_finite_outputs(c: &Harness<QuadKalmanPid>, what: &str) {
    for v in KalmanPidVar::TABLE.iter().filter(|v| v.causality == Causality::Output) {
        for k in 0..v.len {
            let name = v.element_name(k);
            let x = c.get(&name);
            assert!(x.is_finite(), "{what}: {name} = {x}");
        }
    }
}

#[test]
fn every_declared_parameter_bound_initializes_and_steps() {
    let h = 0.005;
    for (name, value) in parameter_bounds(KalmanPidVar::TABLE) {
        let what = format!("{name} = {value}");
        let mut c = Harness::<QuadKalmanPid>::new();
        c.set(&name, value).set("position_ref[1]", 1.0).set("position_ref[3]", 2.0).set("yaw_ref", 0.5);
        c.set_array("gyro", &[0.5; 3]);
        c.init(0.0);
        assert_finite_outputs(&c, &what);
        for _ in 0..5 {
            c.step(h);
            assert_finite_outputs(&c, &what);
        }

        let mut plant = Harness::<QuadrotorPlant>::new();
        plant.set_array("gyro_bias", &[0.5; 3]).init(0.0);
        let mut c = Harness::<QuadKalmanPid>::new();
        c.set(&name, value);
        for s in SIGNALS {
            c.set_array(s, &plant.get_array::<3>(s));
        }
        c.init(0.0);
        while plant.time() < 1.0 - 1e-9 {
            if (plant.time() - 0.5).abs() < 1e-9 {
                c.set("position_ref[1]", 1.0).set("position_ref[3]", 2.0).set("yaw_ref", 0.5);
            }
            for s in SIGNALS {
                c.set_array(s, &plant.get_array::<3>(s));
            }
            c.step(h);
            assert_finite_outputs(&c, &what);
            plant.set_array("motor_cmd", &c.get_array::<4>("motor_cmd"));
            plant.step(h);
        }
    }
}
