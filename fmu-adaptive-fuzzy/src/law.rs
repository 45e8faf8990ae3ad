//! The controller, pure Rust, no FMI. Paper 001's two inner loops as
//! implemented here (per axis k = roll, pitch, yaw; `⊙` elementwise;
//! η = `attitude_measured`, Ω_h = `gyro`, the faulty reading):
//!
//! **Attitude loop** (backstepping, fuzzy approximator of `E h(t)`):
//! * `η̃ = η − η_d` (yaw wrapped), `ξ1 = ξ(η̃)` ([`crate::fuzzy`]),
//! * virtual control `Ω_a = E⁻¹(η) (−D1 η̃ + Ŵ1ᵀ ξ1 + η̇_d)`,
//! * adaptation `Ŵ1' = N1 (−ξ1 η̃ᵀ − C1 Ŵ1)`,
//! * command filter `τ1 Ω̄_a' + Ω̄_a = Ω_a`, `e1 = Ω̄_a − Ω_a`.
//!
//! **Rate loop** (sliding mode, fuzzy approximator of `Δ_h − a E h`):
//! * `Ω̃ = Ω_h − Ω̄_a`, `S = a ⊙ η̃ + Ω̃`, `ξ2 = ξ(S)`,
//! * `Γ = J ⊙ [−a ⊙ (−D1 η̃ + Ŵ1ᵀξ1 + E Ω̃ + E e1) − h_h − D1 S
//!   − D2 sw(S) − Ŵ2ᵀ ξ2 + Ω̄_a']`, with `g_f = J⁻¹` and
//!   `h_h = −J⁻¹ (Ω_h × J Ω_h)` (the rigid-body term of the plant),
//!   `Ω̄_a' = (Ω_a − Ω̄_a)/τ1`,
//! * `sw(S) = sign(S)` (boundary layer φ = 0, the paper) or `sat(S/φ)`,
//! * adaptation `Ŵ2' = N2 (ξ2 Sᵀ − C2 Ŵ2)` (C2 = 0 is the paper's law).
//!
//! Weights are integrated by explicit Euler at the sample time and then
//! projected onto the box `|Ŵᵢₖ| ≤ weight_limit`; with the leakage C1 > 0
//! (σ-modification) and that projection the weights stay bounded, and
//! they cannot go NaN: ξ is finite and normalized, η̃ and S are finite (the
//! FMI layer refuses non-finite inputs), and any non-finite increment is
//! dropped.
//!
//! **Position loop** (the paper is silent; chosen here): controller-core's
//! [`PositionLoop`], the one `QuadPID` runs, with its tuned gains and the
//! reference feed-forward on (`reference_feedforward`, 0 = QuadPID's loop
//! exactly). `η̇_d` is the difference of η_d over one sample, low-passed
//! with τ1.
//!
//! What it uses: `position_measured`, `velocity_measured`,
//! `attitude_measured`, `gyro`. Not the accelerometer.

use airframe::{Params, Vec3, wrap_angle};
use controller_core::gyro_fdi::{body_rates, euler_rates_of};
use controller_core::{Diagnostics, Feedforward, Gains, Measurement, Mixer, PositionLoop, Reference};
use serde::{Deserialize, Serialize};

use crate::fuzzy::{self, RULES, Weights};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Config {
    // ---- position loop (controller-core's, shared with QuadPID): its position, altitude gains
    // and limits of `Gains` are used, the tilt and rate gains are not.
    pub position: Gains,
    pub feedforward: Feedforward,
    // ---- attitude and rate loops (paper 001)
    pub d1: Vec3,
    pub d2: Vec3,
    pub n1: Vec3,
    pub n2: Vec3,
    pub a: Vec3,
    pub c1: f64,
    pub c2: f64,
    pub tau1: f64,
    pub boundary_layer: f64,
    pub weight_limit: f64,
    pub width1: f64,
    pub width2: f64,
}

impl Config {
    /// Paper 001 where it gives numbers (D1 = D2 = diag(5,5,5), N1 = N2 =
    /// diag(0.1,0.1,0.1), sign(S)); the rest chosen here: a = 5 (attitude
    /// error decays at D1 + a = 10 1/s on the sliding surface), C1 = 0.01,
    /// C2 = 0, τ1 = 0.1 s (at 0.02 s, the rotor time constant, the loop limit-cycles on the circle; 0.05–0.2 s all track within 2 cm), weight box 10, basis widths 0.5 rad and
    /// 1 rad/s; position loop = QuadPID's tuned gains with full reference
    /// feed-forward through a 20 rad/s filter.
    pub const DEFAULT: Config = Config {
        position: Gains::TUNED,
        feedforward: Feedforward { gain: 1.0, bandwidth: 20.0 },
        d1: [5.0; 3],
        d2: [5.0; 3],
        n1: [0.1; 3],
        n2: [0.1; 3],
        a: [5.0; 3],
        c1: 0.01,
        c2: 0.0,
        tau1: 0.1,
        boundary_layer: 0.0,
        weight_limit: 10.0,
        width1: 0.5,
        width2: 1.0,
    };
}

/// Everything the law decided in one update, beyond [`Diagnostics`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Internals {
    pub sliding_surface: Vec3,
    pub approximation1: Vec3,
    pub approximation2: Vec3,
    pub virtual_rate: Vec3,
    pub attitude_error: Vec3,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AdaptiveFuzzy {
    pub cfg: Config,
    pub mixer: Mixer,
    pub w1: Weights,
    pub w2: Weights,
    /// Command-filter output Ω̄_a.
    pub omega_bar: Vec3,
    pub eta_d_prev: Vec3,
    pub eta_d_dot: Vec3,
    pub position: PositionLoop,
    pub tilt_saturated: bool,
    pub last: Diagnostics,
    pub internals: Internals,
}

fn sat(x: f64) -> f64 {
    x.clamp(-1.0, 1.0)
}

fn finite_or(x: f64, fallback: f64) -> f64 {
    if x.is_finite() { x } else { fallback }
}

impl AdaptiveFuzzy {
    pub fn new(cfg: Config, airframe: Params) -> Result<Self, String> {
        Ok(AdaptiveFuzzy {
            cfg,
            mixer: Mixer::new(airframe)?,
            w1: [[0.0; 3]; RULES],
            w2: [[0.0; 3]; RULES],
            omega_bar: [0.0; 3],
            eta_d_prev: [0.0; 3],
            eta_d_dot: [0.0; 3],
            position: PositionLoop::new(cfg.feedforward),
            tilt_saturated: false,
            last: Diagnostics::default(),
            internals: Internals::default(),
        })
    }

    /// One update with sample time `dt` (0: initialization — filters start
    /// at the current values, nothing is integrated).
    ///
    /// Long (about 100 lines) on purpose: it is paper 001's equation chain in the paper's order
    /// (command filter, attitude loop, rate loop, adaptation), each step using the previous
    /// one's values; split, the equations could no longer be read against the paper.
    pub fn update(&mut self, m: &Measurement, r: &Reference, dt: f64) -> Diagnostics {
        let c = self.cfg;
        let p = self.mixer.airframe.clone(); // plain numbers: no allocation
        let init = dt == 0.0;

        // ---- position loop (controller-core's, with reference feed-forward) → attitude
        // references and thrust
        let pc = self.position.update(
            m,
            r,
            dt,
            &c.position,
            c.position.base_schedule().altitude,
            &p,
            self.tilt_saturated,
            self.last.thrust,
        );
        self.tilt_saturated = pc.tilt_saturated;
        let eta_d = [pc.roll_ref, pc.pitch_ref, r.yaw];
        let thrust = pc.thrust;

        // ---- η̇_d: one-sample difference, low-passed with τ1
        let alpha = if init { 0.0 } else { 1.0 - (-dt / c.tau1).exp() };
        if init {
            self.eta_d_dot = [0.0; 3];
        } else {
            for k in 0..3 {
                let d = if k == 2 { wrap_angle(eta_d[k] - self.eta_d_prev[k]) } else { eta_d[k] - self.eta_d_prev[k] };
                let raw = (d / dt).clamp(-10.0, 10.0);
                self.eta_d_dot[k] += alpha * (raw - self.eta_d_dot[k]);
            }
        }
        self.eta_d_prev = eta_d;

        // ---- attitude loop
        let eta = m.attitude;
        let eta_e = [eta[0] - eta_d[0], eta[1] - eta_d[1], wrap_angle(eta[2] - eta_d[2])];
        let xi1 = fuzzy::basis(eta_e, c.width1);
        let w1xi = fuzzy::output(&self.w1, &xi1);
        // η̇ = E Ω and Ω = E⁻¹ η̇ (ZYX, paper 001's E), the FDI's own functions: E keeps |cos θ| ≥ 0.1
        // (singular at pitch ±90°); E⁻¹ has no singularity.
        let e_mul = |w: Vec3| euler_rates_of(eta, w);
        let e_inv_mul = |v: Vec3| body_rates(eta, v);
        let inner1: Vec3 = std::array::from_fn(|k| -c.d1[k] * eta_e[k] + w1xi[k] + self.eta_d_dot[k]);
        let omega_a = e_inv_mul(inner1);
        if init {
            self.omega_bar = omega_a;
        } else {
            for k in 0..3 {
                self.omega_bar[k] += alpha * (omega_a[k] - self.omega_bar[k]);
            }
        }
        let omega_bar_dot: Vec3 = std::array::from_fn(|k| (omega_a[k] - self.omega_bar[k]) / c.tau1);
        let e1: Vec3 = std::array::from_fn(|k| self.omega_bar[k] - omega_a[k]);

        // ---- rate loop
        let w = m.gyro;
        let omega_e: Vec3 = std::array::from_fn(|k| w[k] - self.omega_bar[k]);
        let s: Vec3 = std::array::from_fn(|k| c.a[k] * eta_e[k] + omega_e[k]);
        let xi2 = fuzzy::basis(s, c.width2);
        let w2xi = fuzzy::output(&self.w2, &xi2);
        let e_oe = e_mul(omega_e);
        let e_e1 = e_mul(e1);
        let j = p.inertia;
        let jw = [j[0] * w[0], j[1] * w[1], j[2] * w[2]];
        let gyroscopic = [w[1] * jw[2] - w[2] * jw[1], w[2] * jw[0] - w[0] * jw[2], w[0] * jw[1] - w[1] * jw[0]];
        let torque_limit = 4.0 * p.max_rotor_thrust * p.arm_length.max(p.yaw_moment_coefficient);
        let mut torque = [0.0; 3];
        for k in 0..3 {
            let h_h = -gyroscopic[k] / j[k];
            let switching = if c.boundary_layer > 0.0 { sat(s[k] / c.boundary_layer) } else { s[k].signum() };
            let switching = if s[k] == 0.0 { 0.0 } else { switching };
            let accel = -c.a[k] * (-c.d1[k] * eta_e[k] + w1xi[k] + e_oe[k] + e_e1[k])
                - h_h
                - c.d1[k] * s[k]
                - c.d2[k] * switching
                - w2xi[k]
                + omega_bar_dot[k];
            torque[k] = finite_or(j[k] * accel, 0.0).clamp(-torque_limit, torque_limit);
        }

        // ---- adaptation (Euler, then projection onto the weight box)
        if !init {
            let lim = c.weight_limit;
            for i in 0..RULES {
                for k in 0..3 {
                    let d1 = c.n1[k] * (-xi1[i] * eta_e[k] - c.c1 * self.w1[i][k]) * dt;
                    let d2 = c.n2[k] * (xi2[i] * s[k] - c.c2 * self.w2[i][k]) * dt;
                    self.w1[i][k] = (self.w1[i][k] + finite_or(d1, 0.0)).clamp(-lim, lim);
                    self.w2[i][k] = (self.w2[i][k] + finite_or(d2, 0.0)).clamp(-lim, lim);
                }
            }
        }

        let (motor_cmd, saturated) = self.mixer.mix(thrust, torque);
        self.internals = Internals {
            sliding_surface: s,
            approximation1: w1xi,
            approximation2: w2xi,
            virtual_rate: self.omega_bar,
            attitude_error: eta_e,
        };
        self.last = Diagnostics { motor_cmd, thrust, torque, attitude_ref: eta_d, rate_ref: self.omega_bar, saturated };
        self.last
    }
}
