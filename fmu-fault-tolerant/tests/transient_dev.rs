//! Issue 27's DEV set for the spin-up transient after a complete loss (the TEST case is rotor 1
//! in close_to_the_limit.rs): rotors 2, 3 and 4 lost at 5 s in hover at 10 m, initial yaw
//! 0.6 rad (plant and yaw reference), told and not told, max_rotor_thrust 8.25, 8.5 and 8.75 N,
//! 5 ms steps, 8 s after the fault. `#[ignore]`d: run with
//! `cargo test --release -p fmu-fault-tolerant --test transient_dev -- --ignored --nocapture`
//! (`FTC_DEV` = "name=value,…" adds controller parameters; `FTC_TMAX`, `FTC_ROTORS` the grid).
//!
//! Measured, altitude loss (m) of rotors 2 / 3 / 4 (alike to the millimetre: the plus airframe's
//! symmetry), the law before issue 27's small-rotor changes (`small_rotor_thrust_priority` and
//! `reflex_collective` 0) and the law:
//!
//! | max_rotor_thrust | told | before | law |
//! | --- | --- | --- | --- |
//! | 8.75 N | yes | 0.240 survived | 0.206 survived |
//! | 8.75 N | no | 0.864 survived | 0.567 survived |
//! | 8.7 N | yes | 0.389 survived | 0.342 survived |
//! | 8.7 N | no | 1.112 lost | 0.773 survived |
//! | 8.65 N | yes | 0.578 survived | 0.523 survived |
//! | 8.65 N | no | 1.402 lost | 1.029 lost |
//! | 8.6 N | yes | 0.815 survived | 0.747 survived |
//! | 8.6 N | no | 1.728 lost | 1.330 lost |
//! | 8.55 N | yes | 1.107 lost | 1.015 lost |
//! | 8.55 N | no | 2.112 lost | 1.680 lost |
//! | 8.5 N | yes | 1.446 lost | 1.334 lost |
//! | 8.5 N | no | 2.529 lost | 2.063 lost |
//! | 8.25 N | yes | 3.935 lost | 3.707 lost |
//! | 8.25 N | no | 5.819 lost | 5.058 lost |
//!
//! Summed over the 42 flights, 72.26 m before, 61.15 m with the law. `campaign_check` flies the
//! rotor-loss campaign's cases (9.5 N rotors, where neither change acts): identical before and
//! after.

mod common;

use QuadFaultTolerant::QuadFaultTolerant;
use common::{Outcome, Scenario, run_with};

pub const YAW: f64 = 0.6;

fn extra() -> Vec<(String, f64)> {
    std::env::var("FTC_DEV")
        .unwrap_or_default()
        .split(',')
        .filter(|s| !s.is_empty())
        .map(|kv| {
            let (k, v) = kv.split_once('=').expect("name=value");
            (k.to_string(), v.parse().expect("a number"))
        })
        .collect()
}

pub fn fly_dev(rotor: u8, told: bool, t_max: f64, params: &[(&str, f64)]) -> Outcome {
    let s = Scenario { max_rotor_thrust: t_max, duration_after: 8.0, ..Scenario::hover_loss(rotor, told) };
    let mut ctrl: Vec<(&str, f64)> = vec![("yaw_ref", YAW)];
    ctrl.extend_from_slice(params);
    run_with::<QuadFaultTolerant>(&s, &[("initial_attitude[3]", YAW)], &ctrl)
}

#[test]
#[ignore]
fn dev_table() {
    let e = extra();
    let params: Vec<(&str, f64)> = e.iter().map(|(k, v)| (k.as_str(), *v)).collect();
    println!("params {params:?}");
    let mut sum = 0.0;
    let grid: Vec<f64> = std::env::var("FTC_TMAX")
        .map(|v| v.split(',').map(|x| x.parse().expect("a number")).collect())
        .unwrap_or_else(|_| vec![8.75, 8.5, 8.25]);
    for t_max in grid {
        for told in [true, false] {
            let mut row = format!("| {t_max} | {told} |");
            let rotors: Vec<u8> = std::env::var("FTC_ROTORS")
                .map(|v| v.split(',').map(|x| x.parse().expect("2, 3 or 4")).filter(|&r| r != 1).collect())
                .unwrap_or_else(|_| vec![2, 3, 4]);
            for rotor in rotors {
                let o = fly_dev(rotor, told, t_max, &params);
                sum += o.max_altitude_loss.min(10.0);
                row += &format!(
                    " {:.3}{} |",
                    o.max_altitude_loss,
                    if o.crashed || o.touched_down {
                        " crashed"
                    } else if o.survived() {
                        " ok"
                    } else {
                        ""
                    }
                );
            }
            println!("{row}");
        }
    }
    println!("sum of losses {sum:.3}");
}

/// A trace of one DEV case (`FTC_TRACE` = "rotor,told,t_max", default "2,1,8.5").
#[test]
#[ignore]
fn dev_trace() {
    let spec = std::env::var("FTC_TRACE").unwrap_or_else(|_| "2,1,8.5".to_string());
    let v: Vec<f64> = spec.split(',').map(|x| x.parse().unwrap()).collect();
    let (rotor, told, t_max) = (v[0] as u8, v[1] != 0.0, v[2]);
    assert!(rotor != 1, "rotor 1 is the TEST case");
    let e = extra();
    let mut ctrl: Vec<(&str, f64)> = vec![
        ("position_ref[3]", common::ALTITUDE),
        ("max_rotor_thrust", t_max),
        ("fault_information", if told { 1.0 } else { 0.0 }),
        ("yaw_ref", YAW),
    ];
    ctrl.extend(e.iter().map(|(k, v)| (k.as_str(), *v)));
    let plant = [
        ("initial_position[3]", common::ALTITUDE),
        ("fault_rotor", f64::from(rotor)),
        ("fault_time", 5.0),
        ("fault_effectiveness", 0.0),
        ("max_rotor_thrust", t_max),
        ("initial_attitude[3]", YAW),
    ];
    let mut l = common::Loop::<QuadFaultTolerant>::new(&plant, &ctrl);
    let h = 0.005;
    let mut n = 0usize;
    while l.plant.time() < 13.0 - 1e-9 {
        l.step(h);
        n += 1;
        let t = l.plant.time();
        let fine = std::env::var("FTC_FINE").is_ok() && (4.99..5.4).contains(&t);
        if t >= 4.99 && (n.is_multiple_of(20) || fine) {
            let p = l.plant.get_array::<3>("position");
            let v = l.plant.get_array::<3>("velocity");
            let w = l.plant.get_array::<3>("body_rate");
            let th = l.plant.get_array::<4>("rotor_thrust");
            let a = l.plant.get_array::<3>("attitude");
            let tilt = (a[0].cos() * a[1].cos()).acos();
            println!(
                "mode {} lost {} det {} | t {:.3} z {:.3} vz {:.3} w [{:.2} {:.2} {:.2}] T [{:.2} {:.2} {:.2} {:.2}] tilt {:.3} lift {:.2}",
                l.ctrl.get("flight_mode"),
                l.ctrl.get("lost_rotor"),
                l.ctrl.get("detected_rotor"),
                t - 5.0,
                p[2] - 10.0,
                v[2],
                w[0],
                w[1],
                w[2],
                th[0],
                th[1],
                th[2],
                th[3],
                tilt,
                th.iter().sum::<f64>() * tilt.cos()
            );
        }
    }
}

/// The single-fault campaign's cases in this harness (rotors 1–4 at 2, 5, 12 s, effectiveness 0,
/// 0.25, 0.5, hover and 2 m/s forward, told and not told, 8 s after the fault, 9.5 N unless
/// `FTC_CAMPAIGN_TMAX`), with the
/// `FTC_DEV` parameters: the survivors and the largest and summed altitude losses per row.
#[test]
#[ignore]
fn campaign_check() {
    let e = extra();
    let params: Vec<(&str, f64)> = e.iter().map(|(k, v)| (k.as_str(), *v)).collect();
    // `FTC_CAMPAIGN_TMAX`: the rotors' max thrust (N, plant and controller; 9.5 the campaign's).
    let t_max: f64 = std::env::var("FTC_CAMPAIGN_TMAX").map_or(9.5, |v| v.parse().expect("a number"));
    println!("params {params:?}, max_rotor_thrust {t_max} N");
    for told in [true, false] {
        for speed in [0.0, 2.0] {
            for eff in [0.5, 0.25, 0.0] {
                let (mut ok, mut worst, mut sum, mut err) = (0, 0.0_f64, 0.0, 0.0_f64);
                for rotor in 1..=4u8 {
                    for fault_time in [2.0, 5.0, 12.0] {
                        let s = Scenario {
                            max_rotor_thrust: t_max,
                            fault_time,
                            effectiveness: eff,
                            speed,
                            duration_after: 8.0,
                            ..Scenario::hover_loss(rotor, told)
                        };
                        let o = common::run::<QuadFaultTolerant>(&s, &params);
                        if o.survived() {
                            ok += 1;
                        }
                        worst = worst.max(o.max_altitude_loss);
                        sum += o.max_altitude_loss;
                        err = err.max(o.position_error_5s);
                    }
                }
                println!(
                    "told {told} speed {speed} eff {eff}: survived {ok}/12, altitude loss max {worst:.3} sum {sum:.3}, error +5 s max {err:.3}"
                );
            }
        }
    }
}
