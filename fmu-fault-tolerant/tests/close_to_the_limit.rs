//! Issue 27: a complete loss of one rotor close to the thrust limit. Rotor 1 lost at 5 s in hover
//! at 10 m (5 ms steps, the run ending 8 s after the fault: the rotor-loss campaign's case),
//! max_rotor_thrust set on plant and controller alike. The feasibility oracle keeps the steady
//! relaxed hover feasible down to 7.34 N; the law flies the oracle's equilibrium once the bias
//! equilibrium would ask a neighbour of the lost rotor more than `equilibrium_switch_share` of
//! its limit (`crate::ftc`, step 3), and with rotors that small gives the pair's lift priority
//! over its torque (`small_rotor_thrust_priority`) and, not told, puts the lost thrust on the
//! neighbours during the reflex (`reflex_collective`). The smallest surviving value on the
//! 0.25 N grid is still 8.75 N, told and not told (on a 0.05 N grid 8.6 N told, 8.7 N not told).
//!
//! Why not lower: the spin-up. Until the spin has built (`J_z / D_z` ≈ 4 s) the opposite rotor
//! cannot carry (its one-sided torque is balanced only through the spin's coupling), and the
//! neighbours alone lift `2 T_max` < m g = 17.42 N below 8.71 N. `feasibility::transient` bounds
//! the altitude any law loses on the way (fastest spin-up, quasi-steady relaxed hover at that
//! spin; the assumptions are in its docs): 0.248 m at 8.5 N, 1.516 m at 8.25 N, 2.890 m at 8.07 N
//! (1.1 × 7.34 N), and the 1 m band needs at least 8.336 N (a strategy in the same model,
//! `feasibility::greedy_transient_loss`, needs 8.401 N: the model's optimum lies in between). So
//! under that model issue 27's 10 % target (8.07 N) cannot be met with the 1 m band by any law;
//! between the bound's 8.34 N and the law's 8.6 N (told) lie the law's own losses (the attitude
//! torque it spends, the tilt, and not told the detection).

mod common;

use QuadFaultTolerant::QuadFaultTolerant;
use airframe::{PAPER_002, Params};
use common::{Outcome, Scenario, run};
use feasibility::{TransientOptions, transient_loss_bound, transient_thrust_limit};

/// The law before issue 27's small-rotor changes (`small_rotor_thrust_priority`,
/// `reflex_collective` off), and before the equilibrium switch too.
const BEFORE: [(&str, f64); 2] = [("small_rotor_thrust_priority", 0.0), ("reflex_collective", 0.0)];
const BEFORE_SWITCH: [(&str, f64); 3] =
    [("small_rotor_thrust_priority", 0.0), ("reflex_collective", 0.0), ("equilibrium_switch_share", 10.0)];

fn fly(t_max: f64, told: bool, params: &[(&str, f64)]) -> Outcome {
    let s = Scenario { max_rotor_thrust: t_max, duration_after: 8.0, ..Scenario::hover_loss(1, told) };
    let o = run::<QuadFaultTolerant>(&s, params);
    println!(
        "T_max {t_max} N, told {told}, {params:?}: survived {}, altitude loss {:.3} m, crashed {}",
        o.survived(),
        o.max_altitude_loss,
        o.crashed
    );
    o
}

/// Measured (this harness, Jacobi exchange), altitude loss after the fault (m): the law, the law
/// before the small-rotor changes, and before the equilibrium switch too
/// (`equilibrium_switch_share` = 10); the last column the transient bound (no law loses less,
/// under its assumptions):
///
/// | max_rotor_thrust | told | law | before | before the switch | bound |
/// | --- | --- | --- | --- | --- | --- |
/// | 8.75 N | yes | 0.206 survived | 0.240 survived | 0.301 survived | 0.000 |
/// | 8.75 N | no | 0.568 survived | 0.864 survived | 0.890 survived | 0.000 |
/// | 8.7 N | yes | 0.342 survived | 0.389 survived | 0.463 survived | 0.000 |
/// | 8.7 N | no | 0.775 survived | 1.113 lost | 1.150 lost | 0.000 |
/// | 8.65 N | yes | 0.523 survived | 0.578 survived | 0.681 survived | 0.000 |
/// | 8.65 N | no | 1.032 lost | 1.404 lost | 1.496 lost | 0.000 |
/// | 8.6 N | yes | 0.747 survived | 0.815 survived | 0.991 survived | 0.002 |
/// | 8.6 N | no | 1.333 lost | 1.730 lost | 1.984 lost | 0.002 |
/// | 8.55 N | yes | 1.015 lost | 1.107 lost | 1.484 lost | 0.130 |
/// | 8.55 N | no | 1.685 lost | 2.116 lost | 2.786 lost | 0.130 |
/// | 8.5 N | yes | 1.334 lost | 1.446 lost | 2.525 lost | 0.248 |
/// | 8.5 N | no | 2.070 lost | 2.535 lost | 4.010 lost | 0.248 |
/// | 8.25 N | yes | 3.707 lost | 3.935 lost | 8.749 lost | 1.516 |
/// | 8.25 N | no | 5.074 lost | 5.830 lost | crashed | 1.516 |
///
/// Bounds: +25 % on the law's losses at 8.75 N; +15 % on its not-told loss at 8.7 N (the band
/// is 29 % away); at 8.5 N the law's loss +10 % and the older laws' −10 %.
#[test]
fn complete_loss_at_8_75_n_survives_and_the_small_rotor_law_cuts_the_loss_below() {
    let told = fly(8.75, true, &[]);
    assert!(told.survived() && told.max_altitude_loss < 0.26, "8.75 N told: {told:?}");
    let not_told = fly(8.75, false, &[]);
    assert!(not_told.survived() && not_told.max_altitude_loss < 0.71, "8.75 N not told: {not_told:?}");

    // 8.7 N not told: the law survives, the law before did not.
    let law = fly(8.7, false, &[]);
    assert!(law.survived() && law.max_altitude_loss < 0.89, "8.7 N not told: {law:?}");
    let before = fly(8.7, false, &BEFORE);
    assert!(!before.survived() && before.max_altitude_loss > 1.0, "8.7 N not told, before: {before:?}");

    // Ablation at 8.5 N: all fail (the issue's target is not met), each change loses less.
    for (told, law_bound, before_bound, switch_bound) in [(true, 1.47, 1.30, 2.27), (false, 2.28, 2.28, 3.6)] {
        let law = fly(8.5, told, &[]);
        let before = fly(8.5, told, &BEFORE);
        let before_switch = fly(8.5, told, &BEFORE_SWITCH);
        assert!(!law.survived() && law.max_altitude_loss < law_bound, "8.5 N told {told}: {law:?}");
        assert!(!before.survived() && before.max_altitude_loss > before_bound, "8.5 N told {told}, before: {before:?}");
        assert!(
            !before_switch.survived() && before_switch.max_altitude_loss > switch_bound,
            "8.5 N told {told}, before the switch: {before_switch:?}"
        );
    }
}

/// The transient bound (`feasibility::transient`) against the flights: it is a lower bound on
/// what the law loses (told, the law's best case) at every max_rotor_thrust of the table, and
/// the 1 m band needs T_max ≥ 8.336 N under it (measured; 8.3–8.4 asserted), more than 1.1 × the
/// oracle's steady limit 7.34 N = 8.07 N, where the bound loses 2.890 m (asserted > 2.5 m).
#[test]
fn no_law_keeps_a_complete_loss_within_1_m_at_the_issues_target() {
    let o = TransientOptions::default();
    for t_max in [8.75, 8.6, 8.5, 8.25] {
        let b = transient_loss_bound(&Params { max_rotor_thrust: t_max, ..PAPER_002 }, 0, &o).unwrap();
        let law = fly(t_max, true, &[]);
        println!("T_max {t_max} N: bound {:.3} m, law (told) {:.3} m", b.loss, law.max_altitude_loss);
        assert!(b.recovered && b.loss <= law.max_altitude_loss, "{t_max} N: bound {b:?}, law {law:?}");
    }
    let limit = transient_thrust_limit(&PAPER_002, 0, 1.0, (7.3, 9.5), 1e-3, &o).unwrap();
    println!("the 1 m band needs T_max >= {limit:.3} N under the transient bound");
    assert!((8.3..8.4).contains(&limit), "{limit}");
    let target = 1.1 * 7.34;
    let at_target = transient_loss_bound(&Params { max_rotor_thrust: target, ..PAPER_002 }, 0, &o).unwrap();
    assert!(at_target.loss > 2.5, "{at_target:?}");
}
