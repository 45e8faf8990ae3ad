//! The position loop every position-holding controller of the project shares: position error →
//! world acceleration command → roll/pitch references in the heading frame and the total thrust.
//! `CascadedPid` (QuadPID, QuadFuzzyPID, QuadKalmanPID, QuadFaultTolerant's healthy flight) and
//! QuadAdaptiveFuzzy use it; only the attitude and rate laws below it differ.
//!
//! **Loop.** Per axis a PID on the position error with the velocity-weighted integrator of
//! [`Gains`] (the integrator integrates `e + w·(v_ref − v)`; `w = 0` is a plain PID) and the
//! derivative on the measured velocity (`kd·(v_ref − v)`).
//!
//! **Reference feed-forward** (optional, `feedforward ∈ [0, 1]`, 0 = the plain PID, bit for bit):
//! the reference passes a critically damped second-order filter at `bandwidth` (capped at
//! 0.5/dt so every sample period integrates stably), whose velocity `v_ref` enters the derivative
//! term (advanced by the filter's group delay 2/ω_f) and whose acceleration `a_ref` (low-passed
//! with τ = 2/ω_f: a reference held over each communication step is a staircase) is added to the
//! command. Paper 001 is silent on the outer loop; this is the project's choice, made a parameter.
//!
//! Feed-forward of a reference the vehicle cannot follow (a step, whose filtered acceleration
//! far exceeds what the tilt and thrust limits allow) only adds to the feedback's own response
//! and overshoots (14.5 % on a 1 m altitude step, measured before this gate). So a **gate**
//! scales the feed-forward: it drops at once to `min(1, a_lim / |a_filter|)` when the filter's
//! acceleration exceeds the vehicle's limit a_lim on any axis, holds while it is above a_lim/2,
//! and then recovers with a 1 s time constant (`GATE_RECOVERY`); a smooth reference (the
//! circle, 0.5 m/s² here) trips it only at its start.
//!
//! **Start.** The filter starts at the first reference it samples (initialization, and again at
//! the first sample after it, so a master that sets `position_ref` only after initialization —
//! libcosim scenarios, Simulink sources — causes no transient).

use airframe::{Params, Vec3};
use serde::{Deserialize, Serialize};

use crate::pid::{Gains, Integrator, LoopGains, Measurement, Reference};

/// Recovery time constant of the feed-forward gate (s).
pub const GATE_RECOVERY: f64 = 1.0;

/// The feed-forward settings: the PID-based controllers' `reference_feedforward` and
/// `reference_bandwidth` parameters (off by default; QuadAdaptiveFuzzy declares its own, on).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, fmi2_cs::VariableGroup)]
pub struct Feedforward {
    /// Scale of the position loop's reference velocity and acceleration feed-forward (from a critically damped filter on position_ref, gated off for references the vehicle cannot follow): 0 = plain PID position loop (the default of the papers' PID-based controllers), 1 = full (QuadAdaptiveFuzzy's own loop and QuadFaultTolerant's default)
    #[fmi(name = "reference_feedforward", start = 0.0, range = (0.0, 1.0))]
    pub gain: f64,
    /// Bandwidth of the critically damped second-order filter that differentiates position_ref for the feed-forward (capped at 0.5/sample_period)
    #[fmi(name = "reference_bandwidth", start = 20.0, unit = "1/s", range = (0.1, 1000.0))]
    pub bandwidth: f64,
}

impl Feedforward {
    pub const OFF: Feedforward = Feedforward::DEFAULT;
}

/// What the position loop decided.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PositionCommand {
    /// World acceleration command (m/s²); z clamped to ±max_vertical_accel.
    pub accel: Vec3,
    /// Roll and pitch references (rad), clamped to ±max_tilt.
    pub roll_ref: f64,
    pub pitch_ref: f64,
    /// Whether the unclamped roll or pitch reference exceeded max_tilt.
    pub tilt_saturated: bool,
    /// Total thrust with tilt compensation (N), within [0, 4 T_max].
    pub thrust: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PositionLoop {
    pub feedforward: Feedforward,
    pub integral_xy: [Integrator; 2],
    pub integral_z: Integrator,
    /// Reference filter: position, velocity, low-passed acceleration.
    pub ref_pos: Vec3,
    pub ref_vel: Vec3,
    pub ref_acc: Vec3,
    /// Feed-forward gate in [0, 1].
    pub gate: f64,
    /// Samples since initialization (the filter restarts at the first one).
    samples: u64,
}

impl PositionLoop {
    pub fn new(feedforward: Feedforward) -> Self {
        PositionLoop {
            feedforward,
            integral_xy: [Integrator::default(); 2],
            integral_z: Integrator::default(),
            ref_pos: [0.0; 3],
            ref_vel: [0.0; 3],
            ref_acc: [0.0; 3],
            gate: 1.0,
            samples: 0,
        }
    }

    /// Feed-forward velocity and acceleration of this sample (zero when the gain is 0).
    fn reference_feedforward(&mut self, r: &Reference, dt: f64, g: &Gains, gravity: f64) -> (Vec3, Vec3) {
        let f = self.feedforward;
        if f.gain == 0.0 {
            return ([0.0; 3], [0.0; 3]);
        }
        // Restart at the reference of initialization (dt = 0) and of the first sample.
        if dt == 0.0 || self.samples == 0 {
            self.ref_pos = r.position;
            self.ref_vel = [0.0; 3];
            self.ref_acc = [0.0; 3];
            self.gate = 1.0;
        }
        let wf = if dt == 0.0 { f.bandwidth } else { f.bandwidth.min(0.5 / dt) };
        let a_lim_xy = gravity.max(1.0) * g.max_tilt.tan();
        let a_lim = [a_lim_xy, a_lim_xy, g.max_vertical_accel];
        if dt > 0.0 {
            let alpha_a = 1.0 - (-dt * wf / 2.0).exp();
            let mut gate_now: f64 = 1.0;
            let mut calm = true;
            for k in 0..3 {
                let acc = wf * wf * (r.position[k] - self.ref_pos[k]) - 2.0 * wf * self.ref_vel[k];
                self.ref_vel[k] += acc * dt;
                self.ref_pos[k] += self.ref_vel[k] * dt;
                self.ref_acc[k] += alpha_a * (acc - self.ref_acc[k]);
                if acc.abs() > a_lim[k] {
                    gate_now = gate_now.min(a_lim[k] / acc.abs());
                }
                calm &= acc.abs() <= 0.5 * a_lim[k];
            }
            // Recovery only once the filter's acceleration is well inside the limits again (the
            // tail of a step's transient still carries velocity feed-forward).
            let recovered =
                if calm { self.gate + (1.0 - (-dt / GATE_RECOVERY).exp()) * (1.0 - self.gate) } else { self.gate };
            self.gate = recovered.min(gate_now);
        }
        let s = f.gain * self.gate;
        let v_ref = std::array::from_fn(|k| s * (self.ref_vel[k] + 2.0 / wf * self.ref_acc[k]));
        let a_ref = std::array::from_fn(|k| (s * self.ref_acc[k]).clamp(-a_lim[k], a_lim[k]));
        (v_ref, a_ref)
    }

    /// One update: the world acceleration command, the attitude references and the thrust.
    /// `altitude` are the altitude gains of this update (scheduled, or `g`'s); `last_tilt_saturated`
    /// and `last_thrust` (the previous update's) stop the integrators winding up.
    #[allow(clippy::too_many_arguments)]
    pub fn update(
        &mut self,
        m: &Measurement,
        r: &Reference,
        dt: f64,
        g: &Gains,
        altitude: LoopGains,
        p: &Params,
        last_tilt_saturated: bool,
        last_thrust: f64,
    ) -> PositionCommand {
        let (v_ref, a_ref) = self.reference_feedforward(r, dt, g, p.gravity);
        if dt > 0.0 {
            self.samples += 1;
        } else {
            self.samples = 0;
        }
        let e = [r.position[0] - m.position[0], r.position[1] - m.position[1], r.position[2] - m.position[2]];
        let ev = [v_ref[0] - m.velocity[0], v_ref[1] - m.velocity[1], v_ref[2] - m.velocity[2]];
        for k in 0..2 {
            let integrand = e[k] + g.xy_i_velocity_weight * ev[k];
            self.integral_xy[k].update(integrand, dt, g.integral_limit, last_tilt_saturated, last_tilt_saturated);
        }
        let ax = a_ref[0] + g.xy_kp * e[0] + g.xy_ki * self.integral_xy[0].value + g.xy_kd * ev[0];
        let ay = a_ref[1] + g.xy_kp * e[1] + g.xy_ki * self.integral_xy[1].value + g.xy_kd * ev[1];

        // Altitude, derivative on the measurement.
        let thrust_high = last_thrust >= 4.0 * p.max_rotor_thrust * 0.999;
        let thrust_low = last_thrust <= 0.0;
        let integrand_z = e[2] + g.z_i_velocity_weight * ev[2];
        self.integral_z.update(integrand_z, dt, g.integral_limit, thrust_high, thrust_low);
        let z = altitude;
        let az = (a_ref[2] + z.kp * e[2] + z.ki * self.integral_z.value + z.kd * ev[2])
            .clamp(-g.max_vertical_accel, g.max_vertical_accel);

        // Attitude references from the horizontal acceleration, in the heading frame. +pitch
        // (nose down) accelerates toward +x_heading; +roll accelerates toward −y_heading.
        let (sy, cy) = m.attitude[2].sin_cos();
        let ax_h = cy * ax + sy * ay;
        let ay_h = -sy * ax + cy * ay;
        // Floor: a tenth of gravity, and never 0 (gravity = 0 is in range).
        let vertical = (p.gravity + az).max(0.1 * p.gravity.max(1.0));
        let pitch_raw = (ax_h / vertical).atan();
        let pitch_ref = pitch_raw.clamp(-g.max_tilt, g.max_tilt);
        let roll_raw = (-ay_h * pitch_ref.cos() / vertical).atan();
        let roll_ref = roll_raw.clamp(-g.max_tilt, g.max_tilt);

        // Thrust with tilt compensation.
        let tilt_cos = (m.attitude[0].cos() * m.attitude[1].cos()).max(0.5);
        let thrust = (p.mass * (p.gravity + az) / tilt_cos).clamp(0.0, 4.0 * p.max_rotor_thrust);
        PositionCommand {
            accel: [ax, ay, az],
            roll_ref,
            pitch_ref,
            tilt_saturated: pitch_raw.abs() > g.max_tilt || roll_raw.abs() > g.max_tilt,
            thrust,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn step_response(ff: Feedforward, dt: f64, seconds: f64) -> f64 {
        // The loop on an ideal double integrator in z (z'' = a_z): overshoot of a 1 m step.
        let g = Gains::TUNED;
        let p = Params::paper_002();
        let mut l = PositionLoop::new(ff);
        let mut m = Measurement { position: [0.0; 3], ..Default::default() };
        let r = Reference { position: [0.0, 0.0, 1.0], yaw: 0.0 };
        let hold = Reference { position: [0.0; 3], yaw: 0.0 };
        let alt = g.base_schedule().altitude;
        l.update(&m, &hold, 0.0, &g, alt, &p, false, p.mass * p.gravity);
        let mut peak: f64 = 0.0;
        for _ in 0..(seconds / dt) as usize {
            let c = l.update(&m, &r, dt, &g, alt, &p, false, p.mass * p.gravity);
            m.velocity[2] += c.accel[2] * dt;
            m.position[2] += m.velocity[2] * dt;
            peak = peak.max(m.position[2]);
        }
        assert!((m.position[2] - 1.0).abs() < 1e-3, "settled at {}", m.position[2]);
        peak - 1.0
    }

    #[test]
    fn the_gate_keeps_a_step_within_the_plain_pids_overshoot() {
        let plain = step_response(Feedforward::OFF, 0.005, 8.0);
        let full = step_response(Feedforward { gain: 1.0, bandwidth: 20.0 }, 0.005, 8.0);
        eprintln!("overshoot of a 1 m step: plain {plain:.4} m, gated feed-forward {full:.4} m");
        // Measured (ideal double integrator, 5 ms): 0.0018 m both, the gate closes at the step;
        // without it, 14.5 % on the plant. The bound is 2 %.
        assert!(full <= 0.02 && full <= plain + 0.002, "overshoot {full} (plain {plain})");
    }

    #[test]
    fn a_reference_first_set_after_initialization_causes_no_transient() {
        let g = Gains::TUNED;
        let p = Params::paper_002();
        let mut l = PositionLoop::new(Feedforward { gain: 1.0, bandwidth: 20.0 });
        let m = Measurement { position: [0.0, 0.0, 2.0], ..Default::default() };
        let alt = g.base_schedule().altitude;
        // Initialized with the start value 0 of position_ref, then set to the hover point.
        l.update(&m, &Reference::default(), 0.0, &g, alt, &p, false, 0.0);
        let r = Reference { position: [0.0, 0.0, 2.0], yaw: 0.0 };
        for _ in 0..100 {
            let c = l.update(&m, &r, 0.005, &g, alt, &p, false, p.mass * p.gravity);
            assert_eq!(c.accel, [0.0; 3]);
        }
    }
}
