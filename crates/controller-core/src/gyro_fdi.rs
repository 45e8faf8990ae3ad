//! Gyro fault detection and isolation from attitude redundancy, shared by every controller that
//! reads the gyro (`gyro_fdi = 1`; on by default in QuadKalmanPID, QuadAdaptiveFuzzy and
//! QuadFaultTolerant, off in the papers' baselines).
//!
//! Paper 001's failure case is `Ω_h = K_h β` with `K_h → 0`: a dead (or stuck) rate axis. The
//! attitude is measured as well (`attitude_measured`), so the body rates are observable without
//! the gyro: this is the analytical redundancy the detector uses.
//!
//! **Rate from the attitude.** Per Euler angle a two-state Kalman filter `[η, η̇]` (constant
//! angular acceleration between samples, driven by the controller's last commanded angular
//! acceleration `τ/J` as a known input, white acceleration noise `fdi_accel_noise`; measurement
//! `attitude_measured` with `fdi_attitude_std`; the yaw innovation wrapped), then the inverse
//! Euler kinematics of paper 001's E matrix, `Ω = E⁻¹(η) η̇`:
//! `p = φ̇ − ψ̇ sin θ`, `q = θ̇ cos φ + ψ̇ sin φ cos θ`, `r = −θ̇ sin φ + ψ̇ cos φ cos θ`.
//!
//! **Detection.** A bias or drift (`Ω_h = Ω + d_h`) leaves the gyro's *changes* intact; a dead
//! or stuck axis (`K_h ≈ 0`) does not follow the motion at all. So per axis both the gyro and the
//! attitude-derived rate pass the same first-order high-pass filter (τ = `HIGHPASS`, which
//! removes any bias) and a low-pass (`LOWPASS`, removes noise). Over an exponential window
//! (`WINDOW`) the amplitude ratio `A = √(Σ g̃² / Σ ã²)` (1 healthy, 0 dead or stuck, K for a
//! scale K) and the scale `K̂ = Σ g̃ ã / Σ ã²` (output `gyro_scale_estimate`) are formed. The
//! axis is declared failed when the motion is large enough to judge — the RMS of `ã` above
//! `gyro_fdi_excitation` — and `A < gyro_fdi_scale_threshold` for `gyro_fdi_confirm_time`
//! without a break. The amplitude ratio, unlike a residual `g̃ − ã`, does not see the attitude
//! filter's lag behind the gyro in an aggressive manoeuvre (a residual test declared a healthy
//! pitch gyro failed in a 1 m step: measured, then replaced). The declaration
//! latches (a failed sensor does not heal in flight); `gyro_fault_time` is the time of the first.
//! A bias step only adds a decaying transient to the high-passed gyro that is uncorrelated with
//! the motion: it does not trip the test (a test below and the campaigns check it).
//!
//! **Isolation and fallback.** The failed axis's rate is taken from the attitude filter
//! (output `gyro_rate_estimate`, what the control law receives); the healthy axes keep the gyro.
//!
//! Cited: paper 001 (the fault model and E); the residual between the gyro and the rate implied
//! by the measured attitude is the standard attitude-redundancy residual of sensor FDI
//! (e.g. Chen & Patton, *Robust model-based fault diagnosis*, 1999, ch. 1: analytical
//! redundancy).

use airframe::{Vec3, wrap_angle};
use serde::{Deserialize, Serialize};

/// High-pass time constant of the detection signals (s): long against the sample period, short
/// against a bias's life, and short because what a frozen reading held before it froze decays
/// out of the detection signal with it.
pub const HIGHPASS: f64 = 0.1;
/// Low-pass time constant of the detection signals (s).
pub const LOWPASS: f64 = 0.03;
/// Detection window (exponential forgetting time constant, s): a few periods of the rate loop's
/// motion, short enough to declare a dead axis within 0.3 s.
pub const WINDOW: f64 = 0.15;
/// The detection signals start WARMUP seconds after initialization, when the attitude filter
/// has converged from its start at rest (s).
pub const WARMUP: f64 = 0.5;

/// A change of the gyro reading within one sample larger than this (rad/s), and larger than
/// this beyond what the attitude-derived rate changed, is a step of the reading (a bias
/// appearing), not motion: it is left out of the detection signal. A real rate changes by at most (angular acceleration × dt),
/// which the attitude filter, driven by the commanded acceleration, follows.
pub const JUMP: f64 = 0.2;

/// The FDI settings (the `gyro_fdi*` rows).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FdiConfig {
    pub enabled: bool,
    /// RMS of the high-passed attitude rate above which the scale is judged (rad/s).
    pub excitation: f64,
    /// Scale estimate below which an axis counts as failed.
    pub scale_threshold: f64,
    /// How long the failure condition must hold (s).
    pub confirm_time: f64,
    /// Measurement noise the attitude filter assumes (rad).
    pub attitude_std: f64,
    /// Process noise of the attitude filter: white angular acceleration (rad/s²).
    pub accel_noise: f64,
    /// Estimate and remove the healthy axes' bias (`gyro_fdi = 2`).
    pub correct_bias: bool,
    /// Time constant of the bias estimate (s).
    pub bias_time_constant: f64,
}

impl FdiConfig {
    pub const DEFAULT: FdiConfig = FdiConfig {
        enabled: true,
        excitation: 0.15,
        scale_threshold: 0.3,
        confirm_time: 0.05,
        attitude_std: 0.005,
        accel_noise: 10.0,
        correct_bias: false,
        bias_time_constant: 1.0,
    };
}

/// One Euler angle's filter: angle, angle rate and their covariance.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
struct AngleFilter {
    angle: f64,
    rate: f64,
    p: [[f64; 2]; 2],
}

impl AngleFilter {
    fn start(angle: f64, rate: f64, cfg: &FdiConfig) -> Self {
        let s = cfg.attitude_std.max(1e-6);
        AngleFilter { angle, rate, p: [[s * s, 0.0], [0.0, 1.0]] }
    }

    /// Predict with the input angular acceleration `u` over `dt`, correct with `measured`.
    fn update(&mut self, measured: f64, u: f64, dt: f64, cfg: &FdiConfig, wrap: bool) {
        // Predict: x = F x + B u, P = F P Fᵀ + Q (white acceleration, variance q per unit time).
        self.angle += self.rate * dt + 0.5 * u * dt * dt;
        self.rate += u * dt;
        let [[p00, p01], [_, p11]] = self.p;
        let q = cfg.accel_noise * cfg.accel_noise;
        let (dt2, dt3) = (dt * dt, dt * dt * dt);
        let n00 = p00 + 2.0 * dt * p01 + dt2 * p11 + q * dt3 * dt / 4.0;
        let n01 = p01 + dt * p11 + q * dt3 / 2.0;
        let n11 = p11 + q * dt2;
        // Correct with the measured angle (H = [1 0]).
        let r = cfg.attitude_std.max(1e-6).powi(2);
        let s = n00 + r;
        let (k0, k1) = (n00 / s, n01 / s);
        let innovation = if wrap { wrap_angle(measured - self.angle) } else { measured - self.angle };
        self.angle += k0 * innovation;
        self.rate += k1 * innovation;
        if wrap {
            self.angle = wrap_angle(self.angle);
        }
        self.p = [[(1.0 - k0) * n00, (1.0 - k0) * n01], [(1.0 - k0) * n01, n11 - k1 * n01]];
    }
}

/// Band-pass of the detection signals: first-order high-pass `y' = −y/τ + x'` (backward
/// difference; removes a bias), then a first-order low-pass at `LOWPASS` (removes the
/// measurement noise the attitude filter passes; the motion a failed rate loop makes is a few
/// hertz).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
struct HighPass {
    y: f64,
    x_prev: f64,
    smooth: f64,
}

impl HighPass {
    fn update(&mut self, x: f64, dt: f64) -> f64 {
        self.update_increment(x - self.x_prev, x, dt)
    }

    /// With the increment of this sample given (a step removed from it).
    fn update_increment(&mut self, dx: f64, x: f64, dt: f64) -> f64 {
        let a = HIGHPASS / (HIGHPASS + dt);
        self.y = a * (self.y + dx);
        self.x_prev = x;
        self.smooth += (1.0 - (-dt / LOWPASS).exp()) * (self.y - self.smooth);
        self.smooth
    }
}

/// What the detector decided at one sample (also written to the `gyro_*` outputs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FdiOutput {
    /// The body rates the control law receives: the gyro, with failed axes replaced.
    pub rate: Vec3,
    /// The body rates implied by the measured attitude.
    pub attitude_rate: Vec3,
    pub detected: [bool; 3],
    /// Time of the first declaration (s); NaN-free: 0 until then, see `any`.
    pub fault_time: f64,
    pub scale_estimate: Vec3,
    /// Bias of each healthy axis: gyro minus the attitude-derived rate, low-passed with
    /// `bias_time_constant` (removed from `rate` when `correct_bias`). Not a step detector: a
    /// fast manoeuvre at a 10 ms communication step changes the held gyro reading by more than
    /// a bias step does, so only the slow average is trusted.
    pub bias_estimate: Vec3,
}

impl FdiOutput {
    pub fn any(&self) -> bool {
        self.detected.iter().any(|&d| d)
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GyroFdi {
    pub cfg: FdiConfig,
    angles: [AngleFilter; 3],
    hp_gyro: [HighPass; 3],
    hp_attitude: [HighPass; 3],
    /// Exponentially weighted Σ g̃ã, Σ ã², Σ g̃², and the weight sum.
    s_ga: Vec3,
    s_aa: Vec3,
    s_gg: Vec3,
    weight: f64,
    /// How long each axis has met the failure condition (s).
    failing_for: Vec3,
    /// Time since initialization (s).
    elapsed: f64,
    /// The attitude measured and the gyro read at the last sample.
    last_attitude: Vec3,
    last_gyro: Vec3,
    pub out: FdiOutput,
}

/// `η̇ = E(η) Ω` (ZYX; paper 001's E), |cos θ| kept ≥ 0.1.
pub fn euler_rates_of(attitude: Vec3, body: Vec3) -> Vec3 {
    let (sphi, cphi) = attitude[0].sin_cos();
    let (sth, cth) = attitude[1].sin_cos();
    let cth = if cth.abs() < 0.1 { 0.1_f64.copysign(cth) } else { cth };
    let tth = sth / cth;
    let w = body;
    [w[0] + sphi * tth * w[1] + cphi * tth * w[2], cphi * w[1] - sphi * w[2], (sphi * w[1] + cphi * w[2]) / cth]
}

/// `Ω = E⁻¹(η) η̇` (ZYX; paper 001's E).
pub fn body_rates(attitude: Vec3, euler_rates: Vec3) -> Vec3 {
    let (sphi, cphi) = attitude[0].sin_cos();
    let (sth, cth) = attitude[1].sin_cos();
    let [dphi, dth, dpsi] = euler_rates;
    [dphi - sth * dpsi, cphi * dth + sphi * cth * dpsi, -sphi * dth + cphi * cth * dpsi]
}

impl GyroFdi {
    pub fn new(cfg: FdiConfig) -> Self {
        GyroFdi {
            cfg,
            angles: [AngleFilter::default(); 3],
            hp_gyro: [HighPass::default(); 3],
            hp_attitude: [HighPass::default(); 3],
            s_ga: [0.0; 3],
            s_aa: [0.0; 3],
            s_gg: [0.0; 3],
            weight: 0.0,
            failing_for: [0.0; 3],
            elapsed: 0.0,
            last_attitude: [0.0; 3],
            last_gyro: [0.0; 3],
            out: FdiOutput { scale_estimate: [1.0; 3], ..Default::default() },
        }
    }

    /// One sample at time `t` with sample time `dt` (0 = initialization: the filters start at
    /// the measurement). `accel_input` is the body angular acceleration the controller
    /// commanded at the previous sample (its torque over the assumed inertia; zeros if unknown).
    /// Returns the rates the control law should use.
    pub fn update(&mut self, attitude: Vec3, gyro: Vec3, accel_input: Vec3, t: f64, dt: f64) -> FdiOutput {
        let cfg = self.cfg;
        if !cfg.enabled {
            self.out.rate = gyro;
            return self.out;
        }
        if dt == 0.0 {
            // The filters start at the measured attitude at rest (the gyro may already be
            // biased: it is not trusted for the start), and nothing is judged for WARMUP.
            *self = GyroFdi::new(cfg);
            self.last_attitude = attitude;
            self.last_gyro = gyro;
            for k in 0..3 {
                self.angles[k] = AngleFilter::start(attitude[k], 0.0, &cfg);
                self.hp_gyro[k].x_prev = gyro[k];
            }
            self.out.rate = gyro;
            return self.out;
        }
        self.elapsed += dt;
        // Euler accelerations from the commanded body angular acceleration: η̈ ≈ E(η) ω̇ (the
        // Ė ω term, products of rates, is left to the filter's correction).
        let euler_accel = euler_rates_of(attitude, accel_input);
        for k in 0..3 {
            self.angles[k].update(attitude[k], euler_accel[k], dt, &cfg, k == 2);
        }
        let euler_rates = [self.angles[0].rate, self.angles[1].rate, self.angles[2].rate];
        let filtered_attitude = [self.angles[0].angle, self.angles[1].angle, self.angles[2].angle];
        let attitude_rate = body_rates(filtered_attitude, euler_rates);

        if self.elapsed < WARMUP {
            self.last_attitude = attitude;
            self.last_gyro = gyro;
            // The attitude filter converges; the detection signals start when it has.
            for k in 0..3 {
                self.hp_gyro[k] = HighPass { x_prev: gyro[k], ..HighPass::default() };
                self.hp_attitude[k] = HighPass { x_prev: attitude_rate[k], ..HighPass::default() };
            }
            self.out.attitude_rate = attitude_rate;
            self.out.rate = gyro;
            return self.out;
        }
        self.judge_axes(attitude_rate, gyro, t, dt);
        self.track_bias(attitude, gyro, dt);
        self.last_attitude = attitude;
        self.last_gyro = gyro;
        // Whatever the inputs did to the filters, the law gets finite rates: the gyro itself.
        if !(attitude_rate.iter().chain(&self.out.bias_estimate).all(|x| x.is_finite())) {
            let detected = self.out.detected;
            let fault_time = self.out.fault_time;
            *self = GyroFdi::new(cfg);
            self.out.detected = detected;
            self.out.fault_time = fault_time;
            self.out.rate = gyro;
            return self.out;
        }
        self.out.attitude_rate = attitude_rate;
        let correct = cfg.correct_bias;
        self.out.rate = std::array::from_fn(|k| {
            if self.out.detected[k] {
                attitude_rate[k]
            } else if correct {
                gyro[k] - self.out.bias_estimate[k]
            } else {
                gyro[k]
            }
        });
        self.out
    }

    /// Detection and isolation of a failed axis: gyro and attitude-derived rate through the same
    /// band-pass, their amplitude ratio over WINDOW, the axis that moves least declared when the
    /// ratio stays below `scale_threshold` while the motion is above `excitation`.
    fn judge_axes(&mut self, attitude_rate: Vec3, gyro: Vec3, t: f64, dt: f64) {
        let cfg = self.cfg;
        let forget = (-dt / WINDOW).exp();
        self.weight = forget * self.weight + 1.0;
        // Per axis: does it meet the failure condition, and by how much does it miss the motion.
        let mut candidate: Option<(usize, f64)> = None;
        for k in 0..3 {
            let da = attitude_rate[k] - self.hp_attitude[k].x_prev;
            let dg = gyro[k] - self.hp_gyro[k].x_prev;
            // The gyro jumped and the attitude did not: a step of the reading.
            let step = (dg - da).abs() > JUMP && dg.abs() > JUMP;
            let dg = if step { da } else { dg };
            let g = self.hp_gyro[k].update_increment(dg, gyro[k], dt);
            let a = self.hp_attitude[k].update(attitude_rate[k], dt);
            self.s_ga[k] = forget * self.s_ga[k] + g * a;
            self.s_aa[k] = forget * self.s_aa[k] + a * a;
            self.s_gg[k] = forget * self.s_gg[k] + g * g;
            let rms = (self.s_aa[k] / self.weight).sqrt();
            let (scale, amplitude) = if self.s_aa[k] > 0.0 {
                (self.s_ga[k] / self.s_aa[k], (self.s_gg[k] / self.s_aa[k]).sqrt())
            } else {
                (1.0, 1.0)
            };
            self.out.scale_estimate[k] = scale;
            let failing = !self.out.detected[k] && rms > cfg.excitation && amplitude < cfg.scale_threshold;
            if failing && candidate.is_none_or(|(_, lowest)| amplitude < lowest) {
                candidate = Some((k, amplitude));
            }
        }
        // Isolation: only the axis whose reading moves the least counts (a failed rate loop shakes the
        // vehicle about every axis; the others' filtered rates then lag their gyros a little).
        for k in 0..3 {
            if candidate.is_some_and(|(c, _)| c == k) {
                self.failing_for[k] += dt;
            } else {
                self.failing_for[k] = 0.0;
            }
            // A second failed axis must show it ten times as long: after the first, the fallback
            // rate's small lag shakes the vehicle a little on the other axes too.
            let confirm = if self.out.any() { 10.0 * cfg.confirm_time } else { cfg.confirm_time };
            if !self.out.detected[k] && self.failing_for[k] >= confirm - 1e-12 {
                if !self.out.any() {
                    self.out.fault_time = t;
                }
                self.out.detected[k] = true;
            }
        }
    }

    /// The bias of each healthy axis against the measured attitude (`bias_estimate`).
    fn track_bias(&mut self, attitude: Vec3, gyro: Vec3, dt: f64) {
        let cfg = self.cfg;
        // Bias: the gyro against the rate of the *measured* attitude differenced over one sample
        // (no filter, no input model: a commanded torque the mixer could not make would bias the
        // filter's rate), averaged over bias_time_constant. The attitude noise differenced and
        // averaged telescopes to about √2 σ / τ (0.007 rad/s for 0.005 rad over 1 s).
        let step_rate: Vec3 = std::array::from_fn(|k| {
            let d = attitude[k] - self.last_attitude[k];
            (if k == 2 { wrap_angle(d) } else { d }) / dt
        });
        // Both at the middle of the sample: the attitude's difference and the mean of the two
        // gyro readings (a rate changing at ω̇ would otherwise leave ω̇ dt / 2 in the estimate).
        let mid =
            [0.5 * (attitude[0] + self.last_attitude[0]), 0.5 * (attitude[1] + self.last_attitude[1]), attitude[2]];
        let measured_rate = body_rates(mid, step_rate);
        let alpha = 1.0 - (-dt / cfg.bias_time_constant.max(dt)).exp();
        for k in 0..3 {
            if !self.out.detected[k] {
                let b = &mut self.out.bias_estimate[k];
                *b += alpha * (0.5 * (gyro[k] + self.last_gyro[k]) - measured_rate[k] - *b);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{UnitQuaternion, Vector3};

    #[test]
    fn body_rates_invert_the_euler_kinematics_of_the_quaternion() {
        // Independent check: integrate a body rate on the quaternion (q̇ = q ⊗ ω/2, the
        // plant's convention), read Euler angles before and after, difference them.
        let w = Vector3::new(0.3, -0.2, 0.5);
        let q0 = UnitQuaternion::from_euler_angles(0.2, -0.3, 1.0);
        let h = 1e-6;
        let q1 = q0 * UnitQuaternion::from_scaled_axis(w * h);
        let (r0, p0, y0) = q0.euler_angles();
        let (r1, p1, y1) = q1.euler_angles();
        let rates = [(r1 - r0) / h, (p1 - p0) / h, (y1 - y0) / h];
        let b = body_rates([r0, p0, y0], rates);
        for k in 0..3 {
            assert!((b[k] - w[k]).abs() < 1e-5, "{b:?} vs {w:?}");
        }
    }

    /// A sinusoidal roll/pitch motion seen by the attitude and by a gyro of the given fault.
    fn run(fault: impl Fn(f64, Vec3) -> Vec3, seconds: f64) -> (GyroFdi, Option<f64>, Vec3) {
        let mut f = GyroFdi::new(FdiConfig::DEFAULT);
        let dt = 0.005;
        let motion = |t: f64| -> (Vec3, Vec3) {
            // Euler angles and their rates: 0.1 rad at 2 Hz in roll, 0.08 rad at 1.5 Hz in pitch.
            let (w1, w2) = (2.0 * std::f64::consts::PI * 2.0, 2.0 * std::f64::consts::PI * 1.5);
            let e = [0.1 * (w1 * t).sin(), 0.08 * (w2 * t).sin(), 0.3];
            let de = [0.1 * w1 * (w1 * t).cos(), 0.08 * w2 * (w2 * t).cos(), 0.0];
            (e, body_rates(e, de))
        };
        let (e, w) = motion(0.0);
        f.update(e, w, [0.0; 3], 0.0, 0.0);
        let mut first = None;
        let mut last = w;
        for n in 1..=(seconds / dt) as usize {
            let t = n as f64 * dt;
            let (e, w) = motion(t);
            let o = f.update(e, fault(t, w), [0.0; 3], t, dt);
            if o.any() && first.is_none() {
                first = Some(t);
            }
            last = w;
        }
        (f, first, last)
    }

    #[test]
    fn a_bias_step_on_every_axis_is_not_a_failure() {
        let (f, first, _) = run(|t, w| if t >= 1.0 { [w[0] + 0.5, w[1] + 0.5, w[2] + 0.5] } else { w }, 4.0);
        assert_eq!(first, None, "scale estimates {:?}", f.out.scale_estimate);
        // Healthy scale is estimated near 1 (lag of the filtered attitude rate at 2 Hz).
        assert!((f.out.scale_estimate[0] - 1.0).abs() < 0.1, "{:?}", f.out.scale_estimate);
    }

    #[test]
    fn a_dead_roll_axis_is_isolated_and_replaced_by_the_attitude_rate() {
        let (f, first, w) = run(|t, w| if t >= 1.0 { [0.0, w[1], w[2]] } else { w }, 3.0);
        let at = first.expect("detected");
        // Open loop (the motion does not grow as a failed rate loop makes it): measured 0.54 s
        // after the failure; in the closed loops 0.28-0.45 s (packaging/tests/gyro_failures.rs).
        assert!(at > 1.0 && at < 1.65, "declared at {at}");
        assert_eq!(f.out.detected, [true, false, false]);
        assert_eq!(f.out.fault_time, at);
        // The replacement follows the true roll rate (amplitude 1.26 rad/s).
        assert!((f.out.rate[0] - w[0]).abs() < 0.1, "{} vs {}", f.out.rate[0], w[0]);
    }

    #[test]
    fn a_stuck_pitch_axis_is_isolated() {
        let (f, first, _) = run(|t, w| if t >= 1.0 { [w[0], 0.1, w[2]] } else { w }, 3.0);
        assert!(first.is_some_and(|at| at < 1.65), "{first:?}");
        assert_eq!(f.out.detected, [false, true, false]);
    }

    #[test]
    fn a_half_scale_axis_is_estimated() {
        // Starting while the roll rate is at its peak (1.26 rad/s), the scale fault's step is
        // taken out of the detection signal as a bias step would be, and the offset it leaves
        // decays with the high-pass: ρ crosses the threshold then, and the axis is declared
        // (the attitude rate replaces it, a correct rate). The scale estimate settles at 0.5.
        let (f, _, _) = run(|t, w| if t >= 1.0 { [0.5 * w[0], w[1], w[2]] } else { w }, 4.0);
        assert!((f.out.scale_estimate[0] - 0.5).abs() < 0.05, "{:?}", f.out.scale_estimate);
        assert_eq!(f.out.detected[1..], [false, false]);
    }

    #[test]
    fn without_motion_nothing_is_judged() {
        let mut f = GyroFdi::new(FdiConfig::DEFAULT);
        f.update([0.0; 3], [0.0; 3], [0.0; 3], 0.0, 0.0);
        for n in 1..1000 {
            let o = f.update([0.0; 3], [0.0; 3], [0.0; 3], n as f64 * 0.005, 0.005);
            assert!(!o.any());
        }
    }
}
