//! The plant against analytic results, through the same instance logic the
//! FMU uses (no C ABI). Tolerances are stated per test; RK4 with 1 ms
//! sub-steps integrates polynomials of degree ≤ 4 in time exactly, so the
//! closed-form cases are held to round-off.

use QuadrotorPlant::QuadrotorPlant as Plant;
use QuadrotorPlant::physics::{self, rotation, rotor_wrench};
use fmi2_testkit::Harness;

const G: f64 = 9.81;
const MASS: f64 = 1.776;
const T_MAX: f64 = 9.5;

fn hover_cmd() -> f64 {
    MASS * G / (4.0 * T_MAX)
}

fn plant() -> Harness<Plant> {
    Harness::new()
}

fn set_hover_cmds(h: &mut Harness<Plant>) {
    h.set_array("motor_cmd", &[hover_cmd(); 4]);
}

fn no_aero(h: &mut Harness<Plant>) {
    h.set_array("translational_drag", &[0.0; 3]).set_array("rotational_damping", &[0.0; 3]).set("rotor_inertia", 0.0);
}

#[test]
fn free_fall_matches_z0_minus_half_g_t_squared() {
    let mut h = plant();
    no_aero(&mut h);
    h.set("initial_position[3]", 100.0).set("initial_rotor_thrust", 0.0);
    h.init(0.0);
    let mut worst: f64 = 0.0;
    for _ in 0..300 {
        h.step(0.01);
        let t = h.time();
        let z = h.get("position[3]");
        worst = worst.max((z - (100.0 - 0.5 * G * t * t)).abs());
        // Free fall: the accelerometer reads no specific force (measured 0 at every step;
        // bound 1e-14, a few ulps of g).
        assert!(h.get_array::<3>("accelerometer").iter().all(|a| a.abs() < 1e-14));
    }
    println!("free fall: max |z - (z0 - g t^2/2)| over 3 s = {worst:.3e} m");
    // measured 1.8e-12 m (round-off over 300 steps from z0 = 100 m); bound 1e-11.
    assert!(worst < 1e-11, "{worst}");
}

#[test]
fn hover_thrust_holds_the_vehicle_still() {
    let mut h = plant();
    set_hover_cmds(&mut h);
    h.init(0.0);
    h.run_until(10.0, 0.01);
    let p = h.get_array::<3>("position");
    let v = h.get_array::<3>("velocity");
    println!("hover: after 10 s position {p:?}, velocity {v:?}");
    // Every difference below measured 0 (exact); bounds a few ulps of the quantities (1e-15 for
    // those of order 1, 1e-14 for g and the rotor thrust, 4.36 N).
    assert!(h.get_array::<3>("attitude").iter().all(|a| a.abs() < 1e-15));
    assert!((p[2] - 1.0).abs() < 1e-15 && p[0].abs() < 1e-15 && p[1].abs() < 1e-15);
    assert!(v.iter().all(|x| x.abs() < 1e-15));
    let acc = h.get_array::<3>("accelerometer");
    assert!((acc[2] - G).abs() < 1e-14 && acc[0].abs() < 1e-15 && acc[1].abs() < 1e-15, "{acc:?}");
    for t in h.get_array::<4>("rotor_thrust") {
        assert!((t - MASS * G / 4.0).abs() < 1e-14);
    }
}

#[test]
fn yaw_torque_step_gives_psi_ddot_tau_over_izz() {
    let mut h = plant();
    no_aero(&mut h);
    set_hover_cmds(&mut h);
    let tau = 0.01;
    h.set("torque_disturbance[3]", tau);
    h.init(0.0);
    h.run_until(1.0, 0.01);
    let izz = 0.0566;
    let psi = h.get("attitude[3]");
    let r = h.get("body_rate[3]");
    let expected = tau / izz * 0.5;
    println!("yaw step: psi(1 s) = {psi:.12}, expected {expected:.12}; r = {r:.12}, expected {:.12}", tau / izz);
    // measured 1.1e-16 rad and 1.9e-15 rad/s; bounds 1e-15 and 1e-14.
    assert!((psi - expected).abs() < 1e-15);
    assert!((r - tau / izz).abs() < 1e-14);
}

fn angular_momentum_and_energy(plant: &Plant) -> ([f64; 3], f64) {
    let s = plant.state;
    let j = plant.params.inertia;
    let jw = physics::mul(j, s.body_rate);
    (physics::rotate(&rotation(s.attitude), jw), 0.5 * physics::dot(s.body_rate, jw))
}

#[test]
fn torque_free_tumbling_conserves_angular_momentum_and_energy() {
    let mut h = plant();
    no_aero(&mut h);
    h.set_array("inertia", &[0.02, 0.03, 0.05]);
    h.set_array("initial_body_rate", &[1.0, 2.0, 3.0]).set("initial_rotor_thrust", 0.0);
    h.set("initial_position[3]", 1000.0);
    h.init(0.0);
    let (l0, e0) = angular_momentum_and_energy(h.model());
    h.run_until(10.0, 0.01);
    let (l1, e1) = angular_momentum_and_energy(h.model());
    let dl = physics::norm(physics::sub(l1, l0)) / physics::norm(l0);
    let de = (e1 - e0).abs() / e0;
    println!("tumbling 10 s: relative drift |dL|/|L| = {dl:.3e}, |dE|/E = {de:.3e}");
    // measured 1.9e-12 and 9.6e-14 (RK4 and round-off over 10 s); bounds 1e-11 and 1e-12.
    assert!(dl < 1e-11 && de < 1e-12, "dL {dl}, dE {de}");
    // It really tumbled (the body rates changed, Euler's equations at work): measured
    // p = 2.21 rad/s from 1; bound |Δp| > 0.6 rad/s (-50 %).
    let w = h.get_array::<3>("body_rate");
    assert!((w[0] - 1.0).abs() > 0.6, "{w:?}");
}

#[test]
fn losing_rotor_1_pitches_nose_down_and_yaws_negative() {
    // Analytic torques: thrusts [0, T, T, T] in the plus layout give
    // τx = L (T4 − T2) = 0, τy = L (T3 − T1) = L T > 0 (nose down),
    // τz = k (T1 − T2 + T3 − T4) = −k T < 0.
    let params = airframe::PAPER_002;
    let t = 4.0;
    let (total, torque) = rotor_wrench(&params, &[0.0, t, t, t]);
    // measured 0 (exact) each; bounds a few ulps of 12 N, 1.2 N m, 1.2 N m and 0.064 N m.
    assert!((total - 3.0 * t).abs() < 1e-14);
    assert!(torque[0].abs() < 1e-15);
    assert!((torque[1] - 0.30 * t).abs() < 1e-15);
    assert!((torque[2] + 0.016 * t).abs() < 1e-16);

    // Rotor gyroscopic torque off: it couples pitch into roll (ω × h_rotors,
    // physically right but not part of this sign check).
    let mut h = plant();
    set_hover_cmds(&mut h);
    h.set("rotor_effectiveness[1]", 0.0).set("rotor_inertia", 0.0);
    h.init(0.0);
    h.run_until(0.2, 0.01);
    let w = h.get_array::<3>("body_rate");
    println!("rotor 1 lost, 0.2 s: body rates {w:?}");
    // Roll stays small: only the rigid-body coupling q r (Jz − Jy) feeds it. Measured
    // q = 7.82 rad/s, r = -0.217 rad/s, |p| = 0.0119 q: bounds q > 3.9, r < -0.108 (-50 %),
    // |p| < 0.02 q (+68 %).
    assert!(w[1] > 3.9 && w[2] < -0.108 && w[0].abs() < 0.02 * w[1], "{w:?}");
    // The lost rotor's thrust decays with the lag: measured 1.98e-4 N (4.36 N e^(-0.2/0.02));
    // bound +50 %.
    assert!(h.get("rotor_thrust[1]") < 3.0e-4, "{}", h.get("rotor_thrust[1]"));
}

#[test]
fn raising_each_motor_alone_gives_the_documented_rate_signs() {
    // (index, sign of p, sign of q, sign of r); 0 means "stays near zero".
    let expected = [(1, 0.0, -1.0, 1.0), (2, -1.0, 0.0, -1.0), (3, 0.0, 1.0, 1.0), (4, 1.0, 0.0, -1.0)];
    for (motor, sp, sq, sr) in expected {
        let mut h = plant();
        set_hover_cmds(&mut h);
        // Without rotor gyroscopic coupling each motor moves only its axes.
        h.set(&format!("motor_cmd[{motor}]"), hover_cmd() + 0.05).set("rotor_inertia", 0.0);
        h.init(0.0);
        h.run_until(0.1, 0.01);
        let w = h.get_array::<3>("body_rate");
        for (k, s) in [sp, sq, sr].into_iter().enumerate() {
            let largest = w.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            if s == 0.0 {
                // Only rigid-body coupling (ω × Jω) feeds the other axis: measured 2.68e-4 of
                // the largest rate for every motor; bound +50 %.
                assert!(w[k].abs() < 4.0e-4 * largest, "motor {motor}: rate {k} = {}", w[k]);
            } else {
                // measured 0.383 rad/s (roll or pitch) and 0.0106 rad/s (yaw) for every motor;
                // bounds -50 %.
                let floor = if k == 2 { 0.0053 } else { 0.19 };
                assert!(w[k] * s > floor, "motor {motor}: rate {k} = {} should have sign {s}", w[k]);
            }
        }
    }
}

#[test]
fn gyro_reads_scale_times_rate_plus_bias_plus_drift() {
    let mut h = plant();
    no_aero(&mut h);
    let (bias, drift, scale, t_fault) = ([0.5, -0.2, 0.1], [0.01, 0.02, -0.03], [2.0, 1.0, 0.5], 1.0);
    h.set_array("gyro_bias", &bias).set_array("gyro_drift", &drift).set_array("gyro_scale", &scale);
    h.set("gyro_fault_time", t_fault);
    h.set_array("initial_body_rate", &[0.3, -0.4, 0.5]).set("initial_position[3]", 100.0);
    h.init(0.0);
    h.run_until(0.5, 0.01);
    // Before the fault time: the truth.
    let (w, g) = (h.get_array::<3>("body_rate"), h.get_array::<3>("gyro"));
    assert_eq!(w, g);
    h.run_until(3.0, 0.01);
    let (w, g) = (h.get_array::<3>("body_rate"), h.get_array::<3>("gyro"));
    for k in 0..3 {
        let model = scale[k] * w[k] + bias[k] + drift[k] * (3.0 - t_fault);
        // measured 6.1e-16 at most; bound 1e-14.
        assert!((g[k] - model).abs() < 1e-14, "axis {k}: {} vs {model}", g[k]);
    }
}

#[test]
fn accelerometer_reads_plus_g_at_rest_on_the_ground() {
    let mut h = plant();
    h.set("initial_position[3]", 0.0);
    h.init(0.0);
    let acc = h.get_array::<3>("accelerometer");
    assert_eq!(acc, [0.0, 0.0, G]);
    h.run_until(1.0, 0.01);
    assert_eq!(h.get_array::<3>("accelerometer"), [0.0, 0.0, G]);
    assert_eq!(h.get("position[3]"), 0.0);
    assert_eq!(h.get_array::<4>("rotor_thrust"), [0.0; 4]);
}

#[test]
fn force_disturbance_gives_acceleration_f_over_m() {
    let mut h = plant();
    no_aero(&mut h);
    set_hover_cmds(&mut h);
    let f = [2.0, -1.0, 0.5];
    h.set_array("force_disturbance", &f);
    h.init(0.0);
    h.run_until(2.0, 0.01);
    let p = h.get_array::<3>("position");
    let start = [0.0, 0.0, 1.0];
    for k in 0..3 {
        let expected = start[k] + f[k] / MASS * 0.5 * 4.0;
        // measured 6.0e-14 m at most; bound 1e-12 m.
        assert!((p[k] - expected).abs() < 1e-12, "axis {k}: {} vs {expected}", p[k]);
    }
    // The accelerometer sees F/m on top of gravity (specific force): measured 0 (exact) on
    // both axes; bounds a few ulps of 1.1 and 10.1 m/s2.
    let acc = h.get_array::<3>("accelerometer");
    assert!((acc[0] - f[0] / MASS).abs() < 1e-15 && (acc[2] - (G + f[2] / MASS)).abs() < 1e-14, "{acc:?}");
}

#[test]
fn rotor_lag_is_first_order_with_the_rotor_time_constant() {
    let mut h = plant();
    h.set_array("motor_cmd", &[1.0; 4]).set("initial_position[3]", 100.0);
    h.init(0.0);
    let tau = 0.02;
    h.run_until(tau, 0.001);
    let t0 = MASS * G / 4.0;
    let expected = T_MAX + (t0 - T_MAX) * (-1.0f64).exp();
    let got = h.get("rotor_thrust[1]");
    println!("rotor lag: T(tau) = {got:.9} N, analytic {expected:.9} N");
    // measured 1.03e-7 N (RK4's error at h/τ = 0.05); bound +50 %.
    assert!((got - expected).abs() < 1.6e-7, "{got} vs {expected}");
}

#[test]
fn ground_contact_touchdown_speed_and_crash_flag() {
    for (drop_height, should_crash) in [(1.0, true), (0.04, false)] {
        let mut h = plant();
        no_aero(&mut h);
        h.set("initial_position[3]", drop_height).set("initial_rotor_thrust", 0.0);
        h.init(0.0);
        h.run_until(1.5, 0.01);
        let expected = (2.0 * G * drop_height).sqrt();
        let got = h.get("touchdown_speed");
        println!("drop from {drop_height} m: touchdown {got:.6} m/s, analytic {expected:.6} m/s");
        // measured 4.8e-15 and 5.6e-16 (relative); bound 5e-14.
        assert!((got - expected).abs() < 5e-14 * expected.max(1.0), "{got} vs {expected}");
        assert_eq!(h.get("position[3]"), 0.0, "fell through the ground");
        assert_eq!(h.get_array::<3>("velocity"), [0.0; 3]);
        assert_eq!(h.get("crashed") != 0.0, should_crash);
    }
}

#[test]
fn vehicle_lifts_off_the_ground_when_thrust_exceeds_weight() {
    let mut h = plant();
    h.set("initial_position[3]", 0.0).set_array("motor_cmd", &[0.6; 4]);
    h.init(0.0);
    h.run_until(1.0, 0.01);
    assert!(h.get("position[3]") > 0.1);
    assert_eq!(h.get("crashed"), 0.0);
}

#[test]
fn airframe_preset_fills_unset_parameters_only() {
    let mut h = plant();
    h.set("mass", 1.5).set("airframe", 2.0);
    assert_eq!(h.get("mass"), 1.5, "explicit mass must win");
    assert_eq!(h.get("inertia[1]"), 0.01);
    assert_eq!(h.get("max_rotor_thrust"), 6.0);
}

#[test]
fn sensor_noise_is_deterministic_per_seed_and_has_the_set_spread() {
    let run = |seed: f64| {
        let mut h = plant();
        set_hover_cmds(&mut h);
        h.set("noise_seed", seed).set("gyro_noise_std", 0.1).set("position_noise_std", 0.02);
        h.init(0.0);
        let mut samples = Vec::new();
        for _ in 0..2000 {
            h.step(0.01);
            samples.push((h.get("gyro[1]"), h.get("position_measured[3]")));
        }
        samples
    };
    let a = run(7.0);
    let b = run(7.0);
    let c = run(8.0);
    assert!(a.iter().zip(&b).all(|(x, y)| x.0.to_bits() == y.0.to_bits() && x.1.to_bits() == y.1.to_bits()));
    assert!(a != c);
    let n = a.len() as f64;
    let mean = a.iter().map(|s| s.0).sum::<f64>() / n;
    let std = (a.iter().map(|s| (s.0 - mean).powi(2)).sum::<f64>() / n).sqrt();
    println!("gyro noise: sample mean {mean:.4}, std {std:.4} (set 0.1)");
    // 2000 samples: the sample std is within 5 % of sigma with > 99.9 % probability (measured
    // 2.5 %, seed 7). The mean: measured 2.65e-3 (1.2 standard errors, 0.1 / √2000 =
    // 2.24e-3); bound +50 %, 4e-3 (the seed fixes the samples).
    assert!((std - 0.1).abs() < 0.005 && mean.abs() < 4e-3, "std {std}, mean {mean}");
}

#[test]
fn non_finite_and_out_of_range_values_are_refused() {
    use fmi2_cs::ffi::Fmi2Status;
    let mut h = plant();
    assert_eq!(h.try_set("wind[1]", f64::NAN), Fmi2Status::Error);
    assert_eq!(h.try_set("mass", f64::INFINITY), Fmi2Status::Error);
    assert_eq!(h.try_set("mass", -1.0), Fmi2Status::Error);
    assert_eq!(h.try_set("rotor_effectiveness[2]", 1.5), Fmi2Status::Error);
    assert_eq!(h.try_set("fault_rotor", 5.0), Fmi2Status::Error);
    assert!(h.log().iter().any(|m| m.contains("wind[1]") && m.contains("not finite")), "{:?}", h.log());
    // motor_cmd is documented as clamped.
    assert_eq!(h.try_set("motor_cmd[1]", 1.7), Fmi2Status::Ok);
    assert_eq!(h.get("motor_cmd[1]"), 1.0);
    assert_eq!(h.get("mass"), MASS, "a refused set must change nothing");
}

#[test]
fn complete_rotor_loss_settles_into_a_bounded_yaw_spin() {
    // Rotor 1 lost; rotor 3 off to balance pitch; rotors 2 and 4 carry the
    // weight (thrust-to-weight > 2 allows it). The unbalanced reaction
    // torque is τz = k (T1 + T3 − T2 − T4) = −k m g, so the yaw rate settles
    // at r = −k m g / D_ψ with time constant Jz / D_ψ ≈ 4 s.
    let mut h = plant();
    let two_rotor_cmd = MASS * G / (2.0 * T_MAX);
    h.set_array("motor_cmd", &[0.0, two_rotor_cmd, 0.0, two_rotor_cmd]);
    h.set("rotor_effectiveness[1]", 0.0).set("initial_rotor_thrust", 0.0);
    h.set("initial_position[3]", 50.0);
    h.init(0.0);
    h.run_until(40.0, 0.01);
    let expected = -0.016 * MASS * G / 0.014;
    let r = h.get("body_rate[3]");
    println!(
        "rotor loss: steady yaw rate {r:.4} rad/s, analytic {expected:.4} rad/s, z = {:.3} m",
        h.get("position[3]")
    );
    // measured 4.56e-5 relative (what is left of the transient after 10 time constants,
    // e^-10 = 4.5e-5); bound +50 %.
    assert!((r - expected).abs() < 6.9e-5 * expected.abs(), "{r} vs {expected}");
    // Altitude holds apart from the sag while the motors spin up from 0
    // (≈ 0.2 m/s sink, then decaying through drag: about 1.4 m in all).
    assert!((h.get("position[3]") - 50.0).abs() < 2.0);
}

/// Rotor speed Ω = Ω_max √(T/T_max) of the default airframe.
fn rotor_speed(t: f64) -> f64 {
    1000.0 * (t / T_MAX).sqrt()
}

#[test]
fn spinning_up_one_clockwise_rotor_from_hover_gives_its_reaction_torque() {
    // Rotor 1 (clockwise, s = +1) from hover thrust T_h to the demand
    // Tc = 0.7 T_max. At t = 0 the thrust has not changed yet (lag), so the
    // drag reaction k s ΔT is still 0 and the whole yaw torque is the
    // spin-up reaction J_r Ω̇ = J_r Ω_max Ṫ / (2 √(T_h T_max)), Ṫ = (Tc −
    // T_h)/τ, on the body about +z.
    let (j_r, jz, tau, k) = (6.0e-5, 0.0566, 0.02, 0.016);
    let th = MASS * G / 4.0;
    let tc = 0.7 * T_MAX;
    let thrust_dot = (tc - th) / tau;
    let omega_dot = 1000.0 / (2.0 * (th * T_MAX).sqrt()) * thrust_dot;
    let spin_torque = j_r * omega_dot;
    println!(
        "rotor 1, hover -> 0.7: spin-up reaction torque {spin_torque:.4} N m per rotor (Omega_dot {omega_dot:.1} rad/s^2), \
         steady drag reaction at 0.7 k*Tc = {:.4} N m, its change k*(Tc - T_h) = {:.4} N m",
        k * tc,
        k * (tc - th)
    );
    assert!((spin_torque - 0.5).abs() < 0.05, "the issue's ≈ 0.5 N m: {spin_torque}");

    let p = airframe::PAPER_002;
    let state = physics::State {
        position: [0.0, 0.0, 10.0],
        attitude: [1.0, 0.0, 0.0, 0.0],
        rotor_thrust: [th; 4],
        ..Default::default()
    };
    let hover = hover_cmd();
    let input = physics::Input { motor_cmd: [0.7, hover, hover, hover], ..Default::default() };
    let d = physics::derivatives(&p, &state, &input);
    let expected = spin_torque / jz;
    println!("initial yaw acceleration {:.9} rad/s^2, hand-computed {expected:.9}", d.body_rate[2]);
    // measured 0 (exact) both ways; bound 1e-15 relative, a few ulps.
    assert!((d.body_rate[2] - expected).abs() < 1e-15 * expected, "{} vs {expected}", d.body_rate[2]);
    // Counter-clockwise rotor 2 the same step: the opposite sign.
    let input2 = physics::Input { motor_cmd: [hover, 0.7, hover, hover], ..Default::default() };
    assert!((physics::derivatives(&p, &state, &input2).body_rate[2] + expected).abs() < 1e-15 * expected);

    // Integrated: with no damping, Jz r(t) = k (Tc − T_h)(t − τ(1 − e^(−t/τ)))
    // + J_r (Ω(T(t)) − Ω(T_h)), T(t) = Tc + (T_h − Tc) e^(−t/τ). Jx = Jy, so
    // the pitch and the gyroscopic roll it causes add no yaw torque.
    let mut h = plant();
    h.set_array("rotational_damping", &[0.0; 3]).set("initial_position[3]", 10.0);
    h.set_array("motor_cmd", &[0.7, hover, hover, hover]);
    h.init(0.0);
    for t_end in [0.002, 0.01, 0.05, 0.2] {
        h.run_until(t_end, 0.001);
        let t = h.time();
        let e = (-t / tau).exp();
        let thrust = tc + (th - tc) * e;
        let jz_r = k * (tc - th) * (t - tau * (1.0 - e)) + j_r * (rotor_speed(thrust) - rotor_speed(th));
        let r = h.get("body_rate[3]");
        println!(
            "t = {t:.3} s: r = {r:.12} rad/s, analytic {:.12} (spin-up share {:.12})",
            jz_r / jz,
            j_r * (rotor_speed(thrust) - rotor_speed(th)) / jz
        );
        // RK4's lag error (h/τ = 0.05: ~1e-9 of ΔT) bounds the difference: measured
        // 8.4e-10, 2.6e-9, 1.6e-9, 3.5e-12 rad/s; bound 4e-9 (+50 % on the largest).
        assert!((r - jz_r / jz).abs() < 4e-9, "t = {t}: {r} vs {}", jz_r / jz);
    }
}

#[test]
fn spin_up_from_zero_thrust_hands_the_rotor_momentum_to_the_body_exactly() {
    // Rotors 1 and 3 (both clockwise) from T = 0 to 0.7 T_max in the air,
    // 2 and 4 off; no drag reaction (k = 0), no damping: pitch and roll
    // torques cancel, and yaw momentum is conserved, so Jz r = J_r (Ω1 + Ω3)
    // at every instant. dΩ/dT is infinite at T = 0: this is the case the
    // momentum form of the integrator exists for.
    let (j_r, jz, tau) = (6.0e-5, 0.0566, 0.02);
    let mut h = plant();
    no_aero(&mut h);
    h.set("rotor_inertia", j_r).set("yaw_moment_coefficient", 0.0);
    h.set("initial_position[3]", 100.0).set("initial_rotor_thrust", 0.0);
    h.set_array("motor_cmd", &[0.7, 0.0, 0.7, 0.0]);
    h.init(0.0);
    // Its reported derivative at T = 0 is finite (regularised).
    let p = &h.model().params;
    let d = physics::derivatives(
        p,
        &h.model().state,
        &physics::Input { motor_cmd: [0.7, 0.0, 0.7, 0.0], ..Default::default() },
    );
    assert!(d.is_finite() && d.body_rate[2] > 0.0, "{d:?}");
    for t_end in [0.001, 0.005, 0.02, 0.1, 0.5] {
        h.run_until(t_end, 0.001);
        let thrust = h.get("rotor_thrust[1]");
        let analytic = 0.7 * T_MAX * (1.0 - (-h.time() / tau).exp());
        let expected = j_r * 2.0 * rotor_speed(thrust) / jz;
        let r = h.get("body_rate[3]");
        println!(
            "t = {:.3} s: T = {thrust:.9} N (exact lag {analytic:.9}), r = {r:.12}, J_r(Ω1+Ω3)/Jz = {expected:.12}",
            h.time()
        );
        assert!(h.get_array::<3>("body_rate").iter().all(|x| x.is_finite()));
        // measured 0 (exact) at every instant, all three; bounds a few ulps of r (up to 1.8 rad/s).
        assert!((r - expected).abs() < 1e-15, "{r} vs {expected}");
        assert!(h.get("body_rate[1]").abs() < 1e-15 && h.get("body_rate[2]").abs() < 1e-15);
    }
}

#[test]
fn spin_up_from_a_ground_start_at_zero_thrust_stays_finite() {
    // Ground start, rotors at 0, a full-throttle step on rotors 1 and 3 and
    // 0.5 on 2 and 4: spin-up at T = 0 on the ground (the ground takes the
    // reaction), lift-off, then yaw from the unbalanced rotors.
    let mut h = plant();
    h.set("initial_position[3]", 0.0).set_array("motor_cmd", &[1.0, 0.5, 1.0, 0.5]);
    h.init(0.0);
    for _ in 0..100 {
        h.step(0.01);
        for name in ["position", "velocity", "attitude", "body_rate", "accelerometer"] {
            assert!(h.get_array::<3>(name).iter().all(|x| x.is_finite()), "{name}");
        }
    }
    assert!(!h.model().on_ground && h.get("body_rate[3]") > 0.0);
}

/// The accelerometer's acceleration from the rotation the outputs already hold is the same bits
/// as the one computed from the quaternion (the plain path takes R's third column, the same
/// expressions).
#[test]
fn acceleration_from_the_rotation_is_the_same_bits() {
    let p = airframe::PAPER_002;
    let c = physics::Coefficients::new(&p);
    let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for _ in 0..1000 {
        let mut state = physics::State {
            velocity: [next() * 5.0, next() * 5.0, next() * 5.0],
            attitude: [next(), next(), next(), next()],
            rotor_thrust: [next().abs() * 6.0, next().abs() * 6.0, next().abs() * 6.0, next().abs() * 6.0],
            ..Default::default()
        };
        state.normalize_attitude();
        let input = physics::Input {
            force_disturbance: [next(), next(), next()],
            wind: [next() * 3.0, next() * 3.0, next()],
            ..Default::default()
        };
        let r = rotation(state.attitude);
        let a = physics::acceleration_with(&c, &state, &input);
        let b = physics::acceleration_with_rotation(&c, &r, &state, &input);
        assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "{state:?}");
    }
}

#[test]
fn is_finite_sees_every_component() {
    // Finite however large (1e308 twice would overflow a plain sum; x · 0 does not), and any
    // one of the 17 components infinite or NaN makes the state non-finite.
    let finite = physics::State {
        position: [1e308, -1e308, 0.0],
        velocity: [-0.0, 5e-324, 1.0],
        attitude: [1.0, 0.0, 0.0, 0.0],
        body_rate: [1e300, -1e300, 2.0],
        rotor_thrust: [1e308; 4],
    };
    assert!(finite.is_finite());
    for k in 0..17 {
        for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
            let mut s = finite;
            match k {
                0..3 => s.position[k] = bad,
                3..6 => s.velocity[k - 3] = bad,
                6..10 => s.attitude[k - 6] = bad,
                10..13 => s.body_rate[k - 10] = bad,
                _ => s.rotor_thrust[k - 13] = bad,
            }
            assert!(!s.is_finite(), "component {k} = {bad}");
        }
    }
}
