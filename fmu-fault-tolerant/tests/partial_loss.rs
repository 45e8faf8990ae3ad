//! Issue 17: partial losses flown on four rotors. A rotor keeps a share `e` of its effectiveness
//! from 5 s in hover at 10 m, not told: the detector declares it (or, between
//! detection_threshold and reflex_threshold, only sees it weakened), the reflex holds the
//! opposite rotor while the estimate settles (DECISION_WINDOW), then the vehicle stays on four
//! rotors with that rotor's command divided by the estimate as long as four-rotor hover is
//! feasible — e T_max >= (1 + four_rotor_margin) m g / 4, e >= 0.48 on the default airframe —
//! and goes to the spinning law only below: there, while the estimate stays above loss_threshold
//! (0.35), the weakened rotor is still flown in the spin at WEAK_SHARE of its estimated thrust
//! (a four-rotor relaxed hover, issue 27; `lost_rotor` 0), below it the rotor is flown without
//! (three rotors, `lost_rotor` the rotor).
//!
//! Measured (each rotor, 5 ms steps, Jacobi exchange; [`MEASURED`]): every e in 0..0.9 survived;
//! e <= 0.3 flown on three rotors (altitude dip 0.020-0.038 m), e = 0.4 (before issue 27 on three
//! rotors: 0.028 m, late error 0.025 m) spinning on four at 13.9 rad/s, the weakened rotor at
//! 0.15 of its estimate (0.025 m, late error 0.027 m: the row's bounds kept); e = 0.5: dip 0.151 m, spin
//! 4.6e-6 rad/s, 0.014 m from the target 5-10 s after the fault; e = 0.6: 0.044 m, 0.0008 m
//! (before this: crashed, the reflex kept yaw off for good); e = 0.8 spins the most on four
//! rotors, 8.7e-4 rad/s. Bounds: the measured value + 50 %.

/// Measured per e = 0.0, 0.1, ..., 0.9 (the largest over the four rotors, rounded up):
/// (altitude deviation after the fault (m), largest horizontal error 5-10 s after (m),
/// |mean yaw rate| 5-10 s after (rad/s), asserted on four rotors only: on three the body spins
/// at 15.3-15.4 rad/s).
const MEASURED: [(f64, f64, f64); 10] = [
    (0.0376, 0.199, 15.4),
    (0.0267, 0.158, 15.4),
    (0.0301, 0.174, 15.4),
    (0.0199, 0.118, 15.4),
    (0.0282, 0.0249, 15.4),
    // The spin 4.64e-6 rad/s before the gyro FDI's failed axes were left out of the rotor fit
    // (the FDI declares the pitch axis failed after this loss; the estimate then comes from the
    // other axis and the thrust): 7.95e-6 rad/s, still no spin.
    (0.152, 0.0143, 7.96e-6),
    (0.0440, 7.84e-4, 1.09e-6),
    (0.0302, 3.91e-4, 3.58e-7),
    (0.0564, 8.84e-3, 8.71e-4),
    (0.0168, 6.18e-3, 3.87e-8),
];

/// The margin on every [`MEASURED`] value: +50 %.
const MARGIN: f64 = 1.5;

mod common;

use QuadFaultTolerant::QuadFaultTolerant;
use common::*;

#[test]
#[ignore = "about 20 s in release: scripts/test.sh runs it"]
fn partial_losses_not_told_fly_on_four_rotors_while_they_can() {
    let mut failures = Vec::new();
    for rotor in 1..=4u8 {
        for tenths in 0..10 {
            let effectiveness = f64::from(tenths) / 10.0;
            let o = run::<QuadFaultTolerant>(&Scenario { effectiveness, ..Scenario::hover_loss(rotor, false) }, &[]);
            println!(
                "rotor {rotor} at {effectiveness:.1}: survived {}, altitude dev {:.3} m, late error {:.3} m, spin {:.2} rad/s, lost {}",
                o.survived(),
                o.max_altitude_deviation,
                o.late_position_error,
                o.yaw_rate,
                o.lost_rotor
            );
            let four_rotors = effectiveness >= 0.5;
            // Below the four-rotor limit but above loss_threshold: spinning, the rotor still flown.
            let weakened_flown = effectiveness > 0.35 && !four_rotors;
            let (altitude, late, spin) = MEASURED[tenths as usize];
            let ok = o.survived()
                && o.max_altitude_deviation < MARGIN * altitude
                && o.late_position_error < MARGIN * late
                && if four_rotors {
                    o.lost_rotor == 0 && o.yaw_rate.abs() < MARGIN * spin
                } else if weakened_flown {
                    o.lost_rotor == 0 && o.yaw_rate.abs() > 5.0
                } else {
                    o.lost_rotor == rotor
                };
            if !ok {
                failures.push(format!("rotor {rotor} at {effectiveness:.1}: {o:?}"));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
