//! Issue 27: a complete loss of one rotor close to the thrust limit. Rotor 1 lost at 5 s in hover
//! at 10 m (5 ms steps, the run ending 8 s after the fault: the rotor-loss campaign's case),
//! max_rotor_thrust set on plant and controller alike. The feasibility oracle keeps the steady
//! relaxed hover feasible down to 7.34 N; the law flies the oracle's equilibrium once the bias
//! equilibrium would ask a neighbour of the lost rotor more than `equilibrium_switch_share` of
//! its limit (`crate::ftc`, step 3). The smallest surviving value on the 0.25 N grid is still
//! 8.75 N, told and not told: below it the spin-up (the neighbours alone lift 2 T_max < m g while
//! the opposite rotor cannot yet carry) loses more than 1 m, with or without the switch.

mod common;

use QuadFaultTolerant::QuadFaultTolerant;
use common::{Outcome, Scenario, run};

fn fly(t_max: f64, told: bool, switch: Option<f64>) -> Outcome {
    let s = Scenario { max_rotor_thrust: t_max, duration_after: 8.0, ..Scenario::hover_loss(1, told) };
    let o = match switch {
        Some(v) => run::<QuadFaultTolerant>(&s, &[("equilibrium_switch_share", v)]),
        None => run::<QuadFaultTolerant>(&s, &[]),
    };
    println!(
        "T_max {t_max} N, told {told}, switch {switch:?}: survived {}, altitude loss {:.3} m, crashed {}",
        o.survived(),
        o.max_altitude_loss,
        o.crashed
    );
    o
}

/// Measured (this harness, Jacobi exchange), altitude loss after the fault (m), the law and the
/// law before the switch (`equilibrium_switch_share` = 10):
///
/// | max_rotor_thrust | told | law | before |
/// | --- | --- | --- | --- |
/// | 8.75 N | yes | 0.240 survived | 0.301 survived |
/// | 8.75 N | no | 0.864 survived | 0.890 survived |
/// | 8.5 N | yes | 1.446 lost | 2.525 lost |
/// | 8.5 N | no | 2.535 lost | 4.010 lost |
/// | 8.25 N | yes | 3.935 lost | 8.749 lost |
/// | 8.25 N | no | 5.830 lost | crashed |
///
/// Bounds: +25 % on the told loss at 8.75 N; +10 % not told (the 1 m band is only 16 % away);
/// at 8.5 N the law's loss +10 % and the old law's −10 %.
#[test]
fn complete_loss_at_8_75_n_survives_and_the_switch_cuts_the_loss_at_8_5_n() {
    let told = fly(8.75, true, None);
    assert!(told.survived() && told.max_altitude_loss < 0.30, "8.75 N told: {told:?}");
    let not_told = fly(8.75, false, None);
    assert!(not_told.survived() && not_told.max_altitude_loss < 0.95, "8.75 N not told: {not_told:?}");

    // Ablation at 8.5 N: both fail (the target is not met), the switch loses less.
    for (told, law_bound, before_bound) in [(true, 1.6, 2.3), (false, 2.8, 3.6)] {
        let law = fly(8.5, told, None);
        let before = fly(8.5, told, Some(10.0));
        assert!(!law.survived() && law.max_altitude_loss < law_bound, "8.5 N told {told}: {law:?}");
        assert!(!before.survived() && before.max_altitude_loss > before_bound, "8.5 N told {told}, before: {before:?}");
    }
}
