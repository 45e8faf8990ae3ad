//! Flight on three rotors: reduced-attitude control of the spin axis with
//! dynamic inversion of the full rigid-body model, and allocation over the
//! remaining rotors. Pure Rust, no FMI, no allocation.
//!
//! After the complete loss of rotor f the yaw torque `k Σ sᵢ Tᵢ` can no
//! longer be balanced: the vehicle spins (≈ 20 rad/s on the default
//! airframe, set by the yaw damping). What stays controllable is the
//! *reduced attitude*: the direction of the desired thrust vector in body
//! axes, `n = Rᵀ n_w` (Mueller & D'Andrea, ICRA 2014 / IJRR 2016, "relaxed
//! hover"; Sun, Wang, Chu & de Visser, T-RO 2021,
//! "reduced attitude" `h = [n_x, n_y]`). In relaxed hover the body turns
//! at a constant rate ω about a body-fixed axis that points along n_w;
//! the thrust (body z) cones around it and averages to n_w over a turn.
//!
//! The law (one sample):
//!
//! 1. Position: a PID gives a world acceleration `a`; the desired thrust
//!    vector is `F = m (a + g e_z)`, `n_w = F/|F|`.
//! 2. Reduced attitude: `n = Rᵀ n_w` with `R` predicted `prediction_time`
//!    ahead along the measured rate (sensor hold, sampling and rotor lag
//!    delay the torque while the body turns at 20 rad/s). With
//!    `ṅ = n × ω`, `n̈ = ṅ × ω + n × ω̇`, the outputs `h = [n_x, n_y]` have
//!    relative degree two and `ḧ` is affine in `ṗ, q̇` with gain `n_z`, so
//!    `ḧ = −ω_n² (h − h_t) − 2 ζ ω_n ḣ` is inverted for `ṗ, q̇` (NDI of the
//!    reduced attitude, Sun et al.'s outer loop written with the model
//!    instead of the incremental form), and the torque follows from the full
//!    Euler equations: `τ = J ω̇ + ω × (J ω + h_r e_z) + D ω` (rigid-body
//!    Coriolis, rotor gyroscopic momentum `h_r = J_r Σ −sᵢ Ωᵢ`, damping) —
//!    `inner_loop = 1` — or, `inner_loop = 2`, INDI's increment on the
//!    measured angular acceleration ([`crate::indi`], Sun et al.'s inner
//!    loop), which needs only J.
//! 3. The target `h_t` is the body direction of the spin axis at the
//!    relaxed-hover equilibrium in which the rotor opposite the lost one
//!    makes `opposite_rotor_thrust` (a bias that keeps its one-sided torque
//!    usable in both directions): with constant ω the Euler equations give
//!    the torque `τ_s` that bias makes, and `[p, q] = A⁻¹ τ_s` with
//!    `A = [[d_x, c_y], [−c_x, d_y]]`, `c = r (J_z − J) + h_r`; the spin axis
//!    is `h_t = [p, q]/r`. Faded in between 5 and 10 rad/s of spin. With a neighbour of the
//!    lost rotor weakened (on the estimate, [`ThreeRotorControl::rotor_limit`]) the target is
//!    instead the spin axis of the relaxed hover with the largest margin on every rotor's limit
//!    (the feasibility oracle's criterion and equations, `crates/feasibility`, searched
//!    allocation-free when the estimate moves; the pair next to the loss then makes unequal
//!    thrust, the tilt absorbing it), its steady offset integrated out; when that hover has no
//!    margin, the one that lifts most (the model's emergency landing).
//!
//!    The same equilibrium is flown when the rotors are small for the airframe, none weakened:
//!    the bias equilibrium asks each neighbour `(m g − T_o)/2` (more with the tilt: 8.2 N on
//!    PAPER_002 with `T_o` = 1 N), while the best relaxed hover (Mueller & D'Andrea, IJRR 2016:
//!    the steady Euler equations `D p + c q = τ_x`, `D q − c p = τ_y`, `D_z r = τ_z` and the
//!    vertical balance `ΣT |r|/|ω| = m g`, maximising the least headroom, as `crates/feasibility`)
//!    needs 7.31 N of them at 9.5 N, the opposite rotor at 3.96 N (7.34 N at the oracle's limit
//!    T_max = 7.34 N), computed when the loss is declared (again only when a rotor limit moves by
//!    more than EQUILIBRIUM_REFRESH), allocation-free. The switch is
//!    `equilibrium_switch_share` (0.9, as EQUILIBRIUM_SHARE): above that share of a neighbour's
//!    limit the target is the oracle's. Chosen on the dev case only (rotor 1 lost at 5 s in hover,
//!    10 m, 5 ms steps, max_rotor_thrust 8.25–8.75 N, told and not told): 0.85–0.93 give the
//!    same flights, 0.95 leaves 8.75 N on the bias equilibrium (not told 0.974 m instead of
//!    0.991 m, told 0.354 m instead of 0.292 m), 0.97 leaves 8.5 N on it too. Measured effect
//!    (`quadsim`, the rotor-loss campaign's case): at 8.5 N the altitude loss goes from 2.68 to
//!    1.61 m told and from 3.35 to 2.72 m not told, 8.25 N from a crash (not told) to 6.1 m;
//!    still outside the 1 m band, so the smallest surviving max_rotor_thrust stays 8.75 N. The
//!    held-out cases (rotors 2, 3, 4 at 5 s, rotor 1 at 12 s) fly the same to the millimetre
//!    (the plus airframe's symmetry; noise-free hover is the same at 5 and 12 s). What binds
//!    below 8.75 N is the spin-up, not the equilibrium: until the spin reaches ≈ 9 rad/s (≈ 2 s at
//!    the largest yaw torque `k (T₂ + T₄)`, `J_z` 0.0566 kg m²) the opposite rotor's one-sided
//!    torque tilts the spin axis by ≈ `l T_o / (|r| |c|)`, so it can carry little, and the
//!    neighbours alone lift `2 T_max` < `m g` = 17.42 N below 8.71 N.
//! 4. Allocation: `[ΣT, τ_x, τ_y]` over the three remaining rotors (a 3×3
//!    inverse per lost rotor; yaw is free). Torque before thrust (Sun et
//!    al.'s priority): the total thrust is moved into the interval where the
//!    rotors that carry it stay within [0, T_max]; if there is none the
//!    torque is scaled down. Rotors small for the airframe
//!    ([`ThreeRotorControl::small_rotors`]): when the thrust is short, a share
//!    `small_rotor_thrust_priority` of the torque about the remaining pair's axis
//!    is given up first (altitude priority while the spin builds: the transient
//!    bound of `crates/feasibility` says the pair's lift is what holds altitude
//!    until the spin lets the opposite rotor carry).
//! 5. Rotor lag: a fraction `lag_compensation` of the dead-beat inverse of
//!    the first-order lag (internal model of the rotor thrusts).
//! 6. While the rotor opposite the lost one would have to pull, the rates are steered through
//!    the gyroscopic coupling (`ThreeRotorControl::steer_through_coupling`), and the coupling
//!    `c` of steps 2–3 is estimated in flight ([`CouplingEstimate`]).
//!
//! Two opposite rotors lost (told): [`ThreeRotorControl::update_two`], the same position loop
//! and reduced attitude with one output (the remaining pair has one torque axis).

use airframe::math::{Mat3, cross, invert3, mat_mul, norm, rodrigues, rotate_inv, rotation_from_euler};
use airframe::{Params, SPIN, Vec3};
use controller_core::Measurement;
use serde::{Deserialize, Serialize};

use crate::indi::Indi;

/// Gains and limits of the three-rotor law: each field one FMI parameter of QuadFaultTolerant,
/// declared here once (`FtGains::DEFAULT` is the start values).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, fmi2_cs::VariableGroup)]
pub struct FtGains {
    /// Three-rotor law: natural frequency of the reduced-attitude (thrust-direction) loop
    #[fmi(name = "ft_attitude_frequency", start = 7.0, unit = "rad/s", range = (0.1, 100.0))]
    pub attitude_frequency: f64,
    /// Three-rotor law: damping ratio of the reduced-attitude loop
    #[fmi(name = "ft_attitude_damping", start = 0.5, range = (0.05, 5.0))]
    pub attitude_damping: f64,
    /// Three-rotor law: horizontal position P gain (acceleration per metre)
    #[fmi(name = "ft_position_kp", start = 2.0, unit = "1/s2", range = (0.0, 100.0))]
    pub position_kp: f64,
    /// Three-rotor law: horizontal position I gain
    #[fmi(name = "ft_position_ki", start = 0.3, unit = "1/s3", range = (0.0, 100.0))]
    pub position_ki: f64,
    /// Three-rotor law: horizontal velocity gain
    #[fmi(name = "ft_position_kd", start = 2.5, unit = "1/s", range = (0.0, 100.0))]
    pub position_kd: f64,
    /// Three-rotor law: altitude P gain
    #[fmi(name = "ft_altitude_kp", start = 6.0, unit = "1/s2", range = (0.0, 100.0))]
    pub altitude_kp: f64,
    /// Three-rotor law: altitude I gain
    #[fmi(name = "ft_altitude_ki", start = 3.0, unit = "1/s3", range = (0.0, 100.0))]
    pub altitude_ki: f64,
    /// Three-rotor law: vertical velocity gain (also the descent-rate gain while landing)
    #[fmi(name = "ft_altitude_kd", start = 5.0, unit = "1/s", range = (0.0, 100.0))]
    pub altitude_kd: f64,
    /// Three-rotor law: largest tilt of the desired thrust direction
    #[fmi(name = "ft_max_tilt", start = 0.35, unit = "rad", range = (0.0, 1.2))]
    pub max_tilt: f64,
    /// Three-rotor law: limit on the vertical acceleration command
    #[fmi(name = "ft_max_vertical_accel", start = 5.0, unit = "m/s2", range = (0.0, 50.0))]
    pub max_vertical_accel: f64,
    /// Three-rotor law: clamp on the position and altitude integrators (m s)
    #[fmi(name = "ft_integral_limit", start = 2.0, range = (0.0, 100.0))]
    pub integral_limit: f64,
    /// Three-rotor law: thrust of the rotor opposite the lost one at the relaxed-hover equilibrium it steers to (its torque acts one way only; the bias makes it usable both ways). Used fully above 10 rad/s of spin, faded in from 5 rad/s
    #[fmi(start = 1.0, unit = "N", range = (0.0, 100.0))]
    pub opposite_rotor_thrust: f64,
    /// Three-rotor law: the attitude is predicted this far ahead along the measured rate (sampling, input hold and rotor lag delay the torque while the body spins)
    #[fmi(start = 0.0, unit = "s", range = (0.0, 0.1))]
    pub prediction_time: f64,
    /// Three-rotor law: fraction of the dead-beat inverse of the rotor lag added to the thrust commands (0 off, 1 dead-beat)
    #[fmi(start = 0.0, range = (0.0, 1.0))]
    pub lag_compensation: f64,
    /// Three-rotor law: with position_ref[3] <= 0 the vehicle descends at this rate down to 1 m, slowing to 30 % of it at 0.3 m, and cuts the motors below 0.02 m (touch-down)
    #[fmi(start = 0.5, unit = "m/s", range = (0.05, 3.0))]
    pub landing_speed: f64,
    /// Three-rotor law: level first, then position. Below this spin rate the horizontal position loop's output is scaled by (|r|/position_fade_rate)^2 (while the spin builds up the thrust direction is barely controllable); 0 = full gain always
    #[fmi(start = 10.0, unit = "rad/s", range = (0.0, 100.0))]
    pub position_fade_rate: f64,
    // Chosen by simulation: rotors 1 and 3 or 2 and 4 lost, 2 m/s wind, noise, a 1 m step, 12 N
    // rotors, survive from 0.75 to 1.15 rad (test `two_opposite_rotors_lost`); the middle.
    /// Two opposite rotors lost (told): the angle, from the remaining pair's single torque axis in the sense of the spin, of the one reduced-attitude output that axis controls, y = cos(chi) n_x + sin(chi) n_y (the output redefinition of Sun, Wang, Chu & de Visser, IEEE T-RO 2021); the other combination is internal dynamics
    #[fmi(start = 0.95, unit = "rad", range = (-3.15, 3.15))]
    pub two_rotor_output_angle: f64,
    // Chosen by simulation: 5 and 8 both bring every combined-fault case of the campaign inside
    // the band and every rotor loss at 10 ms inside it; 5 loses less altitude not told at 5 ms
    // steps (0.04 m against 0.06 m), and 10 or more gives the told losses more (0.19 m at 10,
    // 0.32 m at 20).
    /// Three-rotor law: while the rotor opposite the lost one would have to pull (its torque acts one way) and the rotors' gyroscopic momentum still dominates the coupling (before the spin builds up), the rate about the remaining pair's torque axis is steered (at this gain) to the value whose gyroscopic coupling gives the wanted acceleration instead; takes out the rate the loss builds up during the command delay. 0 = off (the law without it)
    #[fmi(start = 5.0, unit = "1/s", range = (0.0, 100.0))]
    pub coupling_steering: f64,
    /// Three-rotor law: when the opposite_rotor_thrust equilibrium would ask a rotor next to the lost one for more than this share of the thrust it can make (max_rotor_thrust, or its estimate), the target is instead the relaxed hover with the largest margin on every rotor's limit (the feasibility oracle's equilibrium, Mueller & D'Andrea 2014/2016): small rotors fly the equilibrium that needs least of them. A weakened neighbour switches at 0.9 regardless; 10 = only then (the law before)
    #[fmi(start = 0.9, range = (0.0, 10.0))]
    pub equilibrium_switch_share: f64,
    // Chosen on issue 27's DEV set (tests/transient_dev.rs: rotors 2, 3, 4 lost in hover, told
    // and not told, 8.25–8.75 N): 0.2, 0.3, 0.4, 0.5 sum 62.3, 61.1, 60.9, 61.4 m of altitude
    // loss over its 42 flights (with reflex_collective 1.5); 1 crashes not told.
    /// Three-rotor law, rotors small for the airframe only (the single-loss bias equilibrium would ask a neighbour of the lost rotor more than equilibrium_switch_share of max_rotor_thrust): when the total thrust asked cannot be made with the torque asked, this share of the torque about the remaining pair's axis (the one that costs the pair's lift) is given up before the thrust is cut (altitude priority while the spin builds; the transient bound of crates/feasibility). 0 = torque first always (the law before)
    #[fmi(start = 0.3, range = (0.0, 1.0))]
    pub small_rotor_thrust_priority: f64,
}

/// Spin rate below which the opposite-rotor bias is not used, and above
/// which it is fully used (rad/s): the equilibrium tilt `h_t ∝ 1/r²`.
const BIAS_FADE: (f64, f64) = (5.0, 10.0);
/// Coupling below which [`ThreeRotorControl::steer_through_coupling`] does not steer (N m s).
const MIN_COUPLING: f64 = 0.02;
/// Largest rate about the pair's axis it asks for (rad/s).
const MAX_STEERED_RATE: f64 = 3.0;
/// Largest spin-axis tilt the bias may ask for (rad).
const MAX_TARGET_TILT: f64 = 0.2;
/// ... and the equilibrium with a weakened neighbour of the lost rotor (rad; chosen on the DEV
/// sample of tests/double_faults.rs).
const MAX_WEAKENED_TILT: f64 = 0.4;
/// Share of what a rotor next to the lost one can make that the equilibrium asks of it (chosen on
/// the DEV sample of tests/double_faults.rs).
const EQUILIBRIUM_SHARE: f64 = 0.9;
/// Largest spin-axis tilt the weakened-neighbour equilibrium may ask for (rad).
const MAX_EQUILIBRIUM_TILT: f64 = 0.6;
/// Integral gain of the spin axis' offset, in units of the attitude loop's ω_n² (1/s), and the
/// integral's clamp (rad s).
const DIRECTION_INTEGRAL: f64 = 0.7;
const DIRECTION_INTEGRAL_LIMIT: f64 = 0.2;
/// Rotor-limit change (N) after which the weakened-neighbour equilibrium is recomputed.
const EQUILIBRIUM_REFRESH: f64 = 0.1;
/// Divisions of the thrust-share simplex of the weakened-neighbour equilibrium's search.
const EQUILIBRIUM_GRID: usize = 24;
/// Altitude below which a landing cuts the motors (m): the touch-down,
/// within the measurement noise.
pub const TOUCHDOWN_ALTITUDE: f64 = 0.02;

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FtOutput {
    /// Rotor thrust commands (N), before the thrust curve.
    pub thrust_cmd: [f64; 4],
    pub total_thrust: f64,
    pub torque: Vec3,
    /// Desired thrust direction as roll, pitch (rad), and 0.
    pub tilt_ref: Vec3,
    /// Angle between the desired direction in body axes and the target spin axis (rad).
    pub direction_error: f64,
    pub saturated: bool,
    pub landed: bool,
}

/// What [`ThreeRotorControl::allocate`] decided.
struct Allocation {
    /// Thrust per rotor (N), 0 for the lost one.
    desired: [f64; 4],
    total_thrust: f64,
    /// Share of the torque kept (1 = all).
    scale: f64,
    tau_x: f64,
    tau_y: f64,
    saturated: bool,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ThreeRotorControl {
    pub gains: FtGains,
    pub airframe: Params,
    /// Remaining rotors (indices) and the inverse of their [ΣT, τx, τy]
    /// allocation, per lost rotor.
    remaining: [[usize; 3]; 4],
    inverse: [Mat3; 4],
    integral_xy: [f64; 2],
    integral_z: f64,
    /// Internal model of the rotors' actual thrusts (N).
    pub thrust_estimate: [f64; 4],
    /// Attitude used last sample and the measurement it came from.
    rotation: Mat3,
    last_attitude: Vec3,
    have_rotation: bool,
    landed: bool,
    /// The coupling's online estimate (`coupling_estimation = 1`).
    pub coupling: CouplingEstimate,
    /// The thrust (N) each rotor can make: max_rotor_thrust times its effectiveness (estimated,
    /// or told); the allocation keeps within it and the relaxed-hover target is built on it.
    pub rotor_limit: [f64; 4],
    /// Thrust (N) the rotor flown without still makes when it is only weakened below the
    /// four-rotor limit (set by the model each sample; 0 = a lost rotor): a fixed feed-forward
    /// taken out of the wrench before the three-rotor allocation and put into the target's
    /// equilibrium (the oracle's four-rotor relaxed hover, Mueller & D'Andrea IJRR 2016, in
    /// which the weakened rotor carries part of the weight).
    pub lost_rotor_thrust: f64,
    /// The relaxed-hover equilibrium flown with a weakened neighbour of the lost rotor
    /// ([`ThreeRotorControl::weakened_equilibrium`]): its thrusts (N), the lost rotor and the
    /// rotor limits it was computed for (recomputed when they move by more than
    /// EQUILIBRIUM_REFRESH).
    equilibrium: [f64; 4],
    equilibrium_for: (usize, [f64; 4]),
    /// Its margin (N, the least headroom of a rotor): negative when no steady state exists on the
    /// rotor limits; then `equilibrium` is the steady state that lifts most within them.
    pub equilibrium_margin: f64,
    /// Integral of the spin axis' offset from its target (rad s), with a weakened neighbour.
    direction_integral: [f64; 2],
}

/// Online estimate of the coupling `c = a r + b h_r` of the roll/pitch rates (a = J_z − J_x,
/// b = 1 on the assumed airframe). The law steers through c, inverts it and builds its
/// relaxed-hover target on it; with the yaw inertia or the rotor inertia off the assumption the
/// model's c has the wrong size and, between the two zero crossings, the wrong sign (measured:
/// yaw inertia ×0.7 and rotor_inertia ×2 crash with the model's c and survive with the true one).
///
/// From the Euler equations, `J ω̇ + d ω − τ = c [−q, p]` (x, y), with ω̇, ω and the rotor-model
/// torque τ through one filter (synchronized as INDI's, [`crate::indi`]): least squares for (a, b)
/// over the three-rotor flight, with the assumed values as a prior (`PRIOR_WEIGHT`). The same
/// idea as INDI's, that the measured angular acceleration carries what the model does not know
/// (Sun et al., T-RO 2021), applied to the one model term the law cannot do without: estimated
/// instead of cancelled. Allocation-free: five running sums.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CouplingEstimate {
    pub enabled: bool,
    filter: Indi,
    sums: [f64; 5],
    a0: f64,
    /// Current estimates of a (kg m²) and b.
    pub a: f64,
    pub b: f64,
}

/// Prior weights of a and b in the least squares (units of the summed squared regressors × s),
/// chosen by simulation (before the residual weighting was added): 1/300 of it lets the noise
/// through (the 10 ms combined campaign lost 25 of 300), from 1 to 3 times it every model-error
/// row survives, 10 times it is too slow for yaw inertia ×0.7.
const PRIOR_WEIGHT: [f64; 2] = [2.0, 5e-3];
/// Residual (N m) at which a sample's weight is halved, chosen by simulation: with 0.2 a
/// 0.5 rad/s gyro bias on every axis at the instant of a complete loss, not told, survives 4/4
/// (without the weighting 3/4) and every model-error row still does; with 0.1 yaw inertia ×0.7
/// told does not.
const RESIDUAL_SCALE: f64 = 0.2;

impl CouplingEstimate {
    fn new(a0: f64, enabled: bool) -> Self {
        CouplingEstimate {
            enabled,
            filter: Indi::new(crate::indi::IndiConfig::DEFAULT),
            sums: [0.0; 5],
            a0,
            a: a0,
            b: 1.0,
        }
    }

    /// Starts a new estimate at the prior (the three-rotor law engages).
    fn restart(&mut self) {
        self.sums = [0.0; 5];
        self.a = self.a0;
        self.b = 1.0;
    }

    /// The coupling `a r + b h_r`.
    pub fn coupling(&self, r: f64, h_r: f64) -> f64 {
        self.a * r + self.b * h_r
    }
}

impl ThreeRotorControl {
    pub fn new(gains: FtGains, airframe: Params) -> Result<Self, String> {
        let b = airframe.layout.allocation(airframe.arm_length, airframe.yaw_moment_coefficient);
        let mut remaining = [[0usize; 3]; 4];
        let mut inverse = [[[0.0; 3]; 3]; 4];
        for f in 0..4 {
            let rem = [(f + 1) % 4, (f + 2) % 4, (f + 3) % 4];
            let mut m = [[0.0; 3]; 3];
            for row in 0..3 {
                for (col, &i) in rem.iter().enumerate() {
                    m[row][col] = b[row][i];
                }
            }
            remaining[f] = rem;
            inverse[f] = invert3(m).ok_or("the three-rotor allocation of the assumed airframe is singular")?;
        }
        let hover = airframe.hover_thrust_per_rotor().min(airframe.max_rotor_thrust);
        let t_max0 = airframe.max_rotor_thrust;
        let a0 = airframe.inertia[2] - 0.5 * (airframe.inertia[0] + airframe.inertia[1]);
        Ok(ThreeRotorControl {
            gains,
            airframe,
            remaining,
            inverse,
            integral_xy: [0.0; 2],
            integral_z: 0.0,
            thrust_estimate: [hover; 4],
            rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            last_attitude: [0.0; 3],
            have_rotation: false,
            landed: false,
            coupling: CouplingEstimate::new(a0, false),
            rotor_limit: [t_max0; 4],
            lost_rotor_thrust: 0.0,
            equilibrium: [0.0; 4],
            equilibrium_for: (4, [0.0; 4]),
            equilibrium_margin: f64::INFINITY,
            direction_integral: [0.0; 2],
        })
    }

    /// Turns the coupling estimate on (`coupling_estimation = 1`).
    pub fn estimate_coupling(&mut self, on: bool) {
        self.coupling.enabled = on;
    }

    /// Every sample, both modes: the estimator's filter sees the gyro and the rotor-model torque;
    /// with `learn` (three rotors) the sums take the sample.
    pub fn observe_coupling(&mut self, gyro: Vec3, dt: f64, learn: bool) {
        if !self.coupling.enabled {
            return;
        }
        let torque = self.rotor_torque();
        let h_r = self.rotor_momentum();
        let (j, d) = (self.airframe.inertia, self.airframe.rotational_damping);
        let e = &mut self.coupling;
        e.filter.observe(gyro, torque, dt);
        if !learn || dt <= 0.0 {
            return;
        }
        let (w, tau) = e.filter.filtered();
        let wd = e.filter.angular_acceleration();
        let y = [j[0] * wd[0] + d[0] * w[0] - tau[0], j[1] * wd[1] + d[1] * w[1] - tau[1]];
        let phi = [-w[1], w[0]];
        let f1 = [w[2] * phi[0], w[2] * phi[1]];
        let f2 = [h_r * phi[0], h_r * phi[1]];
        let dot = |u: [f64; 2], v: [f64; 2]| u[0] * v[0] + u[1] * v[1];
        let add = [dot(f1, f1), dot(f1, f2), dot(f2, f2), dot(f1, y), dot(f2, y)];
        // A sample the current estimate explains badly weighs less (Cauchy weight): a gyro bias
        // stepping in at the loss makes a spike of ω̇ that is not coupling.
        let c = e.a * w[2] + e.b * h_r;
        let res = [y[0] - c * phi[0], y[1] - c * phi[1]];
        let weight = 1.0 / (1.0 + dot(res, res) / (RESIDUAL_SCALE * RESIDUAL_SCALE));
        for k in 0..5 {
            e.sums[k] += weight * dt * add[k];
        }
        let [s11, s12, s22, t1, t2] = e.sums;
        let (la, lb) = (PRIOR_WEIGHT[0], PRIOR_WEIGHT[1]);
        let (m11, m12, m22) = (s11 + la, s12, s22 + lb);
        let det = m11 * m22 - m12 * m12;
        if det > 0.0 && det.is_finite() {
            let (r1, r2) = (t1 + la * e.a0, t2 + lb);
            e.a = ((m22 * r1 - m12 * r2) / det).clamp(0.0, 3.0 * e.a0.abs());
            e.b = ((m11 * r2 - m12 * r1) / det).clamp(0.0, 4.0);
        }
    }

    /// Rotor speed `Ω_max √(T/T_max)`.
    fn rotor_speed(&self, t: f64) -> f64 {
        let p = &self.airframe;
        p.max_rotor_speed * (t.max(0.0) / p.max_rotor_thrust).sqrt()
    }

    /// Rotor angular momentum about body z, `J_r Σ −sᵢ Ωᵢ`.
    pub fn rotor_momentum(&self) -> f64 {
        let sum: f64 = (0..4).map(|i| -SPIN[i] * self.rotor_speed(self.thrust_estimate[i])).sum();
        self.airframe.rotor_inertia * sum
    }

    /// Advances the internal rotor model by `dt` under the commands `cmd`
    /// (N, after the effectiveness `health`).
    pub fn advance_rotor_model(&mut self, cmd: &[f64; 4], health: &[f64; 4], dt: f64) {
        let decay = (-dt / self.airframe.rotor_time_constant).exp();
        for i in 0..4 {
            let target = cmd[i] * health[i];
            self.thrust_estimate[i] = target + (self.thrust_estimate[i] - target) * decay;
        }
    }

    /// Starts tracking from the current rotor model (the healthy
    /// controller's commands), without integrator state.
    pub fn engage(&mut self, thrust_estimate: [f64; 4]) {
        self.thrust_estimate = thrust_estimate;
        self.coupling.restart();
        self.integral_xy = [0.0; 2];
        self.integral_z = 0.0;
        self.landed = false;
        self.equilibrium_for.0 = 4;
        self.equilibrium_margin = f64::INFINITY;
    }

    /// The torque the rotor model says the rotors make now (thrust estimates through the
    /// assumed allocation): what INDI's increment starts from.
    pub fn rotor_torque(&self) -> Vec3 {
        let p = &self.airframe;
        let b = p.layout.allocation(p.arm_length, p.yaw_moment_coefficient);
        std::array::from_fn(|k| (0..4).map(|i| b[k + 1][i] * self.thrust_estimate[i]).sum())
    }

    /// One sample with rotor `lost` (0-based) out of use. With `indi`, the torque is INDI's
    /// increment on the measured angular acceleration ([`crate::indi`]) instead of the
    /// rigid-body model's inverse.
    ///
    /// About 90 lines: the reduced-attitude law's one pass (position and altitude loops, the
    /// thrust direction, the target axis, the allocation), already split into
    /// `thrust_vector`, `target_axis` and `allocate`; what is left is their sequencing and the
    /// landing and fade logic between them.
    pub fn update(&mut self, lost: usize, m: &Measurement, reference: Vec3, dt: f64, indi: Option<&Indi>) -> FtOutput {
        let gyro = m.gyro;
        let rot = self.predicted_rotation(m, dt);
        if self.weakened_neighbour(lost) {
            self.refresh_equilibrium(lost);
        } else {
            self.equilibrium_for.0 = 4;
            self.equilibrium_margin = f64::INFINITY;
        }

        // --- position loop → desired thrust vector (world)
        let Some(f) = self.thrust_vector(m, reference, dt) else {
            return FtOutput { landed: true, ..FtOutput::default() };
        };
        let g = &self.gains;
        let p = &self.airframe;
        let t_max = p.max_rotor_thrust;
        let f_norm = norm(f);
        let n_w = [f[0] / f_norm, f[1] / f_norm, f[2] / f_norm];

        // --- reduced attitude
        let n = rotate_inv(&rot, n_w);
        let w = gyro;
        let (j, d) = (p.inertia, p.rotational_damping);
        let h_r = self.rotor_momentum();
        let r = w[2];
        let (c_x, c_y) = if self.coupling.enabled {
            let c = self.coupling.coupling(r, h_r);
            (c, c)
        } else {
            (r * (j[2] - j[0]) + h_r, r * (j[2] - j[1]) + h_r)
        };
        // The rotors' share of it, as estimated (the steering's window).
        let h_r = if self.coupling.enabled { self.coupling.b * h_r } else { h_r };

        // target: body direction of the spin axis at the biased equilibrium
        let h_t = self.target_axis(lost, r, c_x, c_y);

        let n_dot = cross(n, w);
        let n_ddot_free = cross(n_dot, w);
        let tau_z_est = {
            let b = p.layout.allocation(p.arm_length, p.yaw_moment_coefficient);
            (0..4).map(|i| b[3][i] * self.thrust_estimate[i]).sum::<f64>()
        };
        let r_dot = match indi {
            Some(indi) => indi.angular_acceleration()[2],
            None => (tau_z_est - d[2] * r) / j[2],
        };
        let (wn, zeta) = (g.attitude_frequency, g.attitude_damping);
        // With a weakened neighbour, the spin axis' steady offset from its target (the
        // equilibrium's model error) is integrated out (DIRECTION_INTEGRAL, faded in with the spin).
        let weakened = self.equilibrium_for.0 == lost;
        if weakened && dt > 0.0 {
            let fade = ((r.abs() - BIAS_FADE.0) / (BIAS_FADE.1 - BIAS_FADE.0)).clamp(0.0, 1.0);
            for k in 0..2 {
                self.direction_integral[k] = (self.direction_integral[k] + fade * (n[k] - h_t[k]) * dt)
                    .clamp(-DIRECTION_INTEGRAL_LIMIT, DIRECTION_INTEGRAL_LIMIT);
            }
        } else {
            self.direction_integral = [0.0; 2];
        }
        let ki = DIRECTION_INTEGRAL * wn * wn;
        let nu = [
            -wn * wn * (n[0] - h_t[0]) - ki * self.direction_integral[0] - 2.0 * zeta * wn * n_dot[0],
            -wn * wn * (n[1] - h_t[1]) - ki * self.direction_integral[1] - 2.0 * zeta * wn * n_dot[1],
        ];
        let nz = n[2].max(0.3);
        // ḧ_x = (ṅ×ω)_x + n_y ṙ − n_z q̇ ;  ḧ_y = (ṅ×ω)_y + n_z ṗ − n_x ṙ
        let q_dot = (n_ddot_free[0] + n[1] * r_dot - nu[0]) / nz;
        let p_dot = (nu[1] - n_ddot_free[1] + n[0] * r_dot) / nz;
        let [p_dot, q_dot] = self.steer_through_coupling(lost, w, [p_dot, q_dot], 0.5 * (c_x + c_y), h_r);
        let tau = match indi {
            Some(indi) => {
                let t = indi.torque([p_dot, q_dot, 0.0], j);
                [t[0], t[1]]
            }
            None => [j[0] * p_dot + w[1] * c_y + d[0] * w[0], j[1] * q_dot - w[0] * c_x + d[1] * w[1]],
        };

        // --- total thrust: its component along n_w carries |F|
        let total = (f_norm / n[2].clamp(0.5, 1.0)).clamp(0.0, 3.0 * t_max);

        // --- a weakened rotor flown without at a fixed thrust: its share of ΣT and its torque
        // (τ = T [y, −x], the plus/cross layout's lever) taken out before the allocation.
        let t_w = self.lost_rotor_thrust.clamp(0.0, t_max);
        let pos_w = p.layout.rotor_positions(p.arm_length)[lost];
        let tau_w = [t_w * pos_w[1], -t_w * pos_w[0]];
        let tau = [tau[0] - tau_w[0], tau[1] - tau_w[1]];

        // --- allocation over the remaining rotors, torque first
        let Allocation { desired, total_thrust: thrust_total, scale, tau_x, tau_y, saturated } =
            self.allocate(lost, (total - t_w).max(0.0), tau);
        let thrust_total = thrust_total + t_w;

        // --- rotor lag: part of the dead-beat inverse
        let decay = (-dt / p.rotor_time_constant).exp();
        let lead = if dt > 0.0 { g.lag_compensation * decay / (1.0 - decay) } else { 0.0 };
        let mut cmd = [0.0; 4];
        for i in 0..4 {
            if i != lost {
                cmd[i] = (desired[i] + lead * (desired[i] - self.thrust_estimate[i])).clamp(0.0, t_max);
            }
        }
        cmd[lost] = t_w;

        let tilt_ref = [(-n_w[1]).asin(), (n_w[0] / (1.0 - n_w[1] * n_w[1]).sqrt().max(1e-9)).asin(), 0.0];
        let err = [n[0] - h_t[0], n[1] - h_t[1]];
        FtOutput {
            thrust_cmd: cmd,
            total_thrust: thrust_total,
            torque: [scale * tau_x + tau_w[0], scale * tau_y + tau_w[1], tau_z_est],
            tilt_ref,
            direction_error: (err[0] * err[0] + err[1] * err[1]).sqrt(),
            saturated,
            landed: false,
        }
    }

    /// Steering through the gyroscopic coupling while the one-sided axis cannot act.
    ///
    /// The rotor opposite the lost one makes torque about its lever `u_b` one way only; the
    /// remaining pair makes it both ways about `u_a = [u_b,y, −u_b,x]`. With `J_x = J_y = J` the
    /// Euler equations read `J ω̇_b = τ_b − d ω_b + c ω_a`, c the coupling `r (J_z − J) + h_r`.
    /// When the acceleration `ν_b` the reduced-attitude loop asks needs `τ_b < 0`, the coupling
    /// can give it instead: the rate about `u_a` is steered to `ω_a* = (J ν_b + d ω_b)/c`
    /// (`ν_a = k (ω_a* − ω_a)`, at most MAX_STEERED_RATE), which leaves `τ_b = 0`.
    ///
    /// Why it matters: during the command delay and the rotor lag after a loss, the opposite rotor
    /// still pushes, and builds a rate about `u_b` that its one-way torque cannot take out. Without
    /// this the law carried that rate until the spin had turned the opposite rotor round (0.43 rad/s
    /// told, 0.66 not told at 5 ms steps, carried for ≈ 0.8 s: 0.4–0.7 rad of tilt). Right after
    /// the loss, before the body spins, `c` is the rotors' gyroscopic momentum `h_r` alone (≈ 0.11
    /// N m s on the default airframe), a gyroscope the pair can steer (the pair `(ω_a, ω_b)` is
    /// controllable from `τ_a` whenever c ≠ 0). This is the law's own addition. `coupling_steering` is
    /// k (1/s; 0 = off, the law before it).
    /// The unit torque axes of the rotor opposite `lost`: `u_b` along its torque lever (the axis
    /// its one-sided torque acts on) and `u_a = (u_b,y, −u_b,x)`, the pair's axis.
    fn opposite_axes(&self, lost: usize) -> ([f64; 2], [f64; 2]) {
        let p = &self.airframe;
        let pos = p.layout.rotor_positions(p.arm_length);
        let o = (lost + 2) % 4;
        let lever = [pos[o][1], -pos[o][0]];
        let len = (lever[0] * lever[0] + lever[1] * lever[1]).sqrt().max(1e-9);
        let ub = [lever[0] / len, lever[1] / len];
        (ub, [ub[1], -ub[0]])
    }

    fn steer_through_coupling(&self, lost: usize, w: Vec3, nu: [f64; 2], c: f64, h_r: f64) -> [f64; 2] {
        let k = self.gains.coupling_steering;
        // Only while the rotors' momentum dominates the coupling (before the spin r (J_z − J)
        // cancels it, near 4 rad/s on the default airframe): afterwards the relaxed-hover bias
        // keeps the opposite rotor usable both ways, and steering there was measured to make the
        // steady spin worse (yaw inertia ×0.95 crashed with it).
        if k <= 0.0 || c.abs() < MIN_COUPLING || c * h_r <= 0.0 {
            return nu;
        }
        let p = &self.airframe;
        let (ub, ua) = self.opposite_axes(lost);
        let (j, d) = (0.5 * (p.inertia[0] + p.inertia[1]), 0.5 * (p.rotational_damping[0] + p.rotational_damping[1]));
        let (wa, wb) = (w[0] * ua[0] + w[1] * ua[1], w[0] * ub[0] + w[1] * ub[1]);
        let nu_b = nu[0] * ub[0] + nu[1] * ub[1];
        if j * nu_b + d * wb - c * wa >= 0.0 {
            return nu;
        }
        let wa_star = ((j * nu_b + d * wb) / c).clamp(-MAX_STEERED_RATE, MAX_STEERED_RATE);
        let nu_a = k * (wa_star - wa);
        [nu_a * ua[0] + nu_b * ub[0], nu_a * ua[1] + nu_b * ub[1]]
    }

    /// The body-to-world rotation `prediction_time` ahead: a fresh attitude measurement, or the
    /// last one turned on by the gyro (the master holds inputs over a communication step).
    fn predicted_rotation(&mut self, m: &Measurement, dt: f64) -> Mat3 {
        let (attitude, gyro) = (m.attitude, m.gyro);
        if !self.have_rotation || attitude != self.last_attitude {
            self.rotation = rotation_from_euler(attitude);
            self.last_attitude = attitude;
            self.have_rotation = true;
        } else {
            self.rotation = mat_mul(&self.rotation, &rodrigues([gyro[0] * dt, gyro[1] * dt, gyro[2] * dt]));
        }
        let tp = self.gains.prediction_time;
        mat_mul(&self.rotation, &rodrigues([gyro[0] * tp, gyro[1] * tp, gyro[2] * tp]))
    }

    /// Two opposite rotors lost (`lost`, 0-based): the remaining pair spins the same way, so the
    /// vehicle spins fast (≈ 20 rad/s) and their thrust difference is the only torque, about one
    /// body axis `u`. Sun, Wang, Chu & de Visser (IEEE T-RO 2021, complete loss of two
    /// opposing rotors) control one combination of the reduced attitude, `y = cos χ n_x +
    /// sin χ n_y` (the spin axis is the target, `h_t = 0`: the pair shares the thrust equally at
    /// the equilibrium), and the altitude; the other combination is internal dynamics, stable
    /// for a range of χ (`two_rotor_output_angle`, measured from the torque axis in the sense
    /// of the spin). `ÿ` is affine in the thrust difference δ
    /// through the Euler equations (the torque `δ u`), so `ÿ = −ω_n² y − 2ζω_n ẏ` is inverted
    /// for δ; the total thrust carries |F| along the spin axis, the torque comes first.
    pub fn update_two(&mut self, lost: [usize; 2], m: &Measurement, reference: Vec3, dt: f64) -> FtOutput {
        let w = m.gyro;
        let rot = self.predicted_rotation(m, dt);
        let Some(f) = self.thrust_vector(m, reference, dt) else {
            return FtOutput { landed: true, ..FtOutput::default() };
        };
        let (g, p) = (&self.gains, &self.airframe);
        let t_max = p.max_rotor_thrust;
        let f_norm = norm(f);
        let n_w = [f[0] / f_norm, f[1] / f_norm, f[2] / f_norm];
        let n = rotate_inv(&rot, n_w);
        let (j, d) = (p.inertia, p.rotational_damping);
        let h_r = self.rotor_momentum();
        let r = w[2];
        let (c_x, c_y) = (r * (j[2] - j[0]) + h_r, r * (j[2] - j[1]) + h_r);
        let mut pair = (0..4).filter(|i| !lost.contains(i));
        let (a, b) = (pair.next().unwrap_or(0), pair.next().unwrap_or(2));
        let pos = p.layout.rotor_positions(p.arm_length);
        // τ = T_a [y_a, −x_a] + T_b [y_b, −x_b] = (T_a − T_b) u for an opposite pair.
        let u = [pos[a][1], -pos[a][0]];
        let n_dot = cross(n, w);
        let n_ddot_free = cross(n_dot, w);
        let bm = p.layout.allocation(p.arm_length, p.yaw_moment_coefficient);
        let tau_z_est = (0..4).map(|i| bm[3][i] * self.thrust_estimate[i]).sum::<f64>();
        let r_dot = (tau_z_est - d[2] * r) / j[2];
        // χ from the torque axis, in the sense the pair spins the body (the sign of its yaw
        // torque): the same stable output for either pair (measured: the band 0.75–1.15 rad
        // for both, with `two_rotor_output_angle` 0.95).
        let spin = bm[3][a].signum();
        let chi = u[1].atan2(u[0]) + spin * g.two_rotor_output_angle;
        let (cs, sn) = (chi.cos(), chi.sin());
        let nz = n[2].max(0.3);
        // ḧ_x = (ṅ×ω)_x + n_y ṙ − n_z q̇, ḧ_y = (ṅ×ω)_y + n_z ṗ − n_x ṙ (as the three-rotor law), with
        // ṗ = (δ u_x − q c_y − d_x p)/J_x and q̇ = (δ u_y + p c_x − d_y q)/J_y.
        let p_dot0 = (-w[1] * c_y - d[0] * w[0]) / j[0];
        let q_dot0 = (w[0] * c_x - d[1] * w[1]) / j[1];
        let y = cs * n[0] + sn * n[1];
        let y_dot = cs * n_dot[0] + sn * n_dot[1];
        let (wn, zeta) = (g.attitude_frequency, g.attitude_damping);
        let wanted = -wn * wn * y - 2.0 * zeta * wn * y_dot;
        let free =
            cs * (n_ddot_free[0] + n[1] * r_dot - nz * q_dot0) + sn * (n_ddot_free[1] - n[0] * r_dot + nz * p_dot0);
        let gain = nz * (sn * u[0] / j[0] - cs * u[1] / j[1]);
        let delta = if gain.abs() > 1e-9 { (wanted - free) / gain } else { 0.0 };
        // Torque first: the difference as asked (within T_max), the total moved to fit it.
        let delta = if delta.is_finite() { delta.clamp(-t_max, t_max) } else { 0.0 };
        let total = (f_norm / n[2].clamp(0.5, 1.0)).clamp(delta.abs(), 2.0 * t_max - delta.abs());
        let mut cmd = [0.0; 4];
        cmd[a] = (0.5 * (total + delta)).clamp(0.0, t_max);
        cmd[b] = (0.5 * (total - delta)).clamp(0.0, t_max);
        let saturated = total != f_norm / n[2].clamp(0.5, 1.0);
        let tilt_ref = [(-n_w[1]).asin(), (n_w[0] / (1.0 - n_w[1] * n_w[1]).sqrt().max(1e-9)).asin(), 0.0];
        FtOutput {
            thrust_cmd: cmd,
            total_thrust: cmd[a] + cmd[b],
            torque: [delta * u[0], delta * u[1], tau_z_est],
            tilt_ref,
            direction_error: (n[0] * n[0] + n[1] * n[1]).sqrt(),
            saturated,
            landed: false,
        }
    }

    /// The position loop's desired thrust vector (world, N): PID on position and altitude (or
    /// the landing descent), the horizontal part faded in with the spin rate and limited to
    /// max_tilt, never below the horizon. None once landed.
    fn thrust_vector(&mut self, m: &Measurement, reference: Vec3, dt: f64) -> Option<Vec3> {
        let (position, velocity, gyro) = (m.position, m.velocity, m.gyro);
        let g = &self.gains;
        let (mass, gravity) = (self.airframe.mass, self.airframe.gravity);
        let landing = reference[2] <= 0.0;
        if landing && position[2] < TOUCHDOWN_ALTITUDE {
            self.landed = true;
        }
        if self.landed {
            return None;
        }
        let mut a = [0.0; 3];
        let max_h = gravity.max(1.0) * g.max_tilt.tan();
        for k in 0..2 {
            let e = reference[k] - position[k];
            let out = g.position_kp * e + g.position_ki * self.integral_xy[k] - g.position_kd * velocity[k];
            if out.abs() < max_h {
                self.integral_xy[k] = (self.integral_xy[k] + e * dt).clamp(-g.integral_limit, g.integral_limit);
            }
            a[k] = out;
        }
        // Level first, then position: while the spin builds up the
        // thrust direction is barely controllable (the rotor gyroscopic
        // momentum cancels the body's coupling near 4 rad/s), so the
        // horizontal loop is faded in with the spin rate.
        if g.position_fade_rate > 0.0 {
            let s = (gyro[2].abs() / g.position_fade_rate).clamp(0.0, 1.0);
            a[0] *= s * s;
            a[1] *= s * s;
        }
        let horizontal = (a[0] * a[0] + a[1] * a[1]).sqrt();
        if horizontal > max_h {
            a[0] *= max_h / horizontal;
            a[1] *= max_h / horizontal;
        }
        a[2] = if landing {
            // landing_speed down to 1 m, then slowing to 30 % of it.
            let sink = g.landing_speed * position[2].clamp(0.3, 1.0);
            g.altitude_kd * (-sink - velocity[2])
        } else {
            let e = reference[2] - position[2];
            let out = g.altitude_kp * e + g.altitude_ki * self.integral_z - g.altitude_kd * velocity[2];
            if out.abs() < g.max_vertical_accel {
                self.integral_z = (self.integral_z + e * dt).clamp(-g.integral_limit, g.integral_limit);
            }
            out
        }
        .clamp(-g.max_vertical_accel, g.max_vertical_accel);
        let mut f = [mass * a[0], mass * a[1], mass * (gravity + a[2])];
        // Never ask for a thrust direction below the horizon.
        f[2] = f[2].max(0.1 * mass * gravity.max(1.0));
        Some(f)
    }

    /// The body direction `h_t` of the spin axis at the relaxed-hover equilibrium in which the
    /// rotor opposite the lost one makes `opposite_rotor_thrust` (faded in with the spin `r`),
    /// from the constant-rate Euler equations with coupling `c_x`, `c_y`; at most
    /// MAX_TARGET_TILT.
    fn target_axis(&self, lost: usize, r: f64, c_x: f64, c_y: f64) -> [f64; 2] {
        let (g, p) = (&self.gains, &self.airframe);
        let d = p.rotational_damping;
        let fade = ((r.abs() - BIAS_FADE.0) / (BIAS_FADE.1 - BIAS_FADE.0)).clamp(0.0, 1.0);
        let o = (lost + 2) % 4;
        let pos = p.layout.rotor_positions(p.arm_length);
        // The equilibrium thrusts: the rotor opposite the lost one at the bias, its neighbours
        // sharing the rest of the weight — a weakened one at most EQUILIBRIUM_SHARE of what it can make,
        // the opposite rotor taking what a weakened neighbour cannot (its torque, and the
        // neighbours' difference, then tilt the spin axis further).
        let bias = g.opposite_rotor_thrust.min(self.rotor_limit[o]);
        // A weakened rotor flown without at `lost_rotor_thrust` carries that much of the weight
        // and adds its torque to the equilibrium's (the steady Euler equations of the four-rotor
        // relaxed hover).
        let t_w = self.lost_rotor_thrust.max(0.0);
        let weight = p.mass * p.gravity - t_w;
        let mut tau_s = [t_w * pos[lost][1], -t_w * pos[lost][0]];
        if self.weakened_neighbour(lost)
            && self.equilibrium_for.0 == lost
            && let Some(w) = self.steady_rates(&self.equilibrium)
        {
            // A weakened neighbour: the spin axis of the best relaxed hover on the rotor limits
            // (body axes), faded in with the spin.
            let n = norm(w).max(1e-9) * w[2].signum();
            let mut h_t = [fade * w[0] / n, fade * w[1] / n];
            let tilt = (h_t[0] * h_t[0] + h_t[1] * h_t[1]).sqrt();
            if tilt > MAX_EQUILIBRIUM_TILT {
                h_t = [h_t[0] * MAX_EQUILIBRIUM_TILT / tilt, h_t[1] * MAX_EQUILIBRIUM_TILT / tilt];
            }
            return h_t;
        }
        let max_tilt = {
            let mut carried = 0.0;
            for i in self.remaining[lost] {
                if i != o {
                    let share = 0.5 * (weight - bias);
                    let t = if self.rotor_limit[i] < p.max_rotor_thrust {
                        share.min(EQUILIBRIUM_SHARE * self.rotor_limit[i]).max(0.0)
                    } else {
                        share
                    };
                    carried += t;
                    tau_s[0] += t * pos[i][1];
                    tau_s[1] -= t * pos[i][0];
                }
            }
            let t_o = (weight - carried).clamp(bias, self.rotor_limit[o].max(bias));
            tau_s[0] += t_o * pos[o][1];
            tau_s[1] -= t_o * pos[o][0];
            if t_o > bias + 1e-9 { MAX_WEAKENED_TILT } else { MAX_TARGET_TILT }
        };
        let tau_s = [fade * tau_s[0], fade * tau_s[1]];
        let det = d[0] * d[1] + c_x * c_y;
        let mut h_t = [0.0, 0.0];
        if det.abs() > 1e-9 && r.abs() > 1e-3 {
            let ps = (d[1] * tau_s[0] - c_y * tau_s[1]) / det;
            let qs = (c_x * tau_s[0] + d[0] * tau_s[1]) / det;
            h_t = [ps / r, qs / r];
            let tilt = (h_t[0] * h_t[0] + h_t[1] * h_t[1]).sqrt();
            if tilt > max_tilt {
                h_t = [h_t[0] * max_tilt / tilt, h_t[1] * max_tilt / tilt];
            }
        }
        h_t
    }

    /// Whether the rotors are small for the airframe: the single-loss bias equilibrium would ask
    /// a neighbour of the lost rotor, `(m g − opposite_rotor_thrust) / 2`, more than
    /// `equilibrium_switch_share` of `max_rotor_thrust` (a property of the airframe, not of the
    /// faults; 8.2 N against 0.9 × 9.5 N = 8.55 N on PAPER_002: not small, 8.75 N and below: small).
    pub fn small_rotors(&self) -> bool {
        let p = &self.airframe;
        self.gains.equilibrium_switch_share * p.max_rotor_thrust < self.neighbour_share(p.max_rotor_thrust)
    }

    /// What the single-loss bias equilibrium asks of each neighbour of the lost rotor,
    /// `(m g − opposite_rotor_thrust) / 2`, the opposite rotor capped at `opposite_limit`.
    fn neighbour_share(&self, opposite_limit: f64) -> f64 {
        let p = &self.airframe;
        0.5 * (p.mass * p.gravity - self.gains.opposite_rotor_thrust.min(opposite_limit))
    }

    /// Whether a neighbour of the lost rotor is weakened so far that the single-loss equilibrium
    /// (the neighbours sharing the weight) would ask more than EQUILIBRIUM_SHARE of what it can
    /// make.
    fn weakened_neighbour(&self, lost: usize) -> bool {
        let p = &self.airframe;
        let o = (lost + 2) % 4;
        let share = self.neighbour_share(self.rotor_limit[o]);
        let switch = self.gains.equilibrium_switch_share;
        self.remaining[lost].iter().any(|&i| {
            i != o
                && ((self.rotor_limit[i] < p.max_rotor_thrust && EQUILIBRIUM_SHARE * self.rotor_limit[i] < share)
                    || switch * self.rotor_limit[i] < share)
        })
    }

    /// Recomputes [`ThreeRotorControl::weakened_equilibrium`] when the lost rotor or a rotor
    /// limit has changed (by more than EQUILIBRIUM_REFRESH) since the last time.
    fn refresh_equilibrium(&mut self, lost: usize) {
        let (l, lim) = self.equilibrium_for;
        if l == lost && (0..4).all(|i| (lim[i] - self.rotor_limit[i]).abs() <= EQUILIBRIUM_REFRESH) {
            return;
        }
        (self.equilibrium, self.equilibrium_margin) = self.weakened_equilibrium(lost);
        self.equilibrium_for = (lost, self.rotor_limit);
    }

    /// The rates `[p, q, r]` at which thrusts `t` are in rotational equilibrium on the assumed
    /// airframe (J_x = J_y: `r = τ_z / D_z`, then the 2×2 of the x and y Euler equations; the
    /// oracle's model, `crates/feasibility`), None if singular.
    fn steady_rates(&self, t: &[f64; 4]) -> Option<Vec3> {
        let p = &self.airframe;
        let b = p.layout.allocation(p.arm_length, p.yaw_moment_coefficient);
        let tau: [f64; 3] = std::array::from_fn(|k| (0..4).map(|i| b[k + 1][i] * t[i]).sum());
        let speed: f64 = (0..4).map(|i| -SPIN[i] * self.rotor_speed(t[i])).sum();
        let h = p.rotor_inertia * speed;
        let [jx, jy, jz] = p.inertia;
        let [dx, dy, dz] = p.rotational_damping;
        if dz <= 0.0 {
            return None;
        }
        let r = tau[2] / dz;
        let (c1, c2) = ((jz - jy) * r + h, (jz - jx) * r + h);
        let det = dx * dy + c1 * c2;
        if det.abs() < 1e-12 || !det.is_finite() {
            return None;
        }
        Some([(tau[0] * dy - c1 * tau[1]) / det, (dx * tau[1] + c2 * tau[0]) / det, r])
    }

    /// The vertical force `ΣT cos tilt − m g` of thrusts `S d` (and `lost_rotor_thrust` on the
    /// rotor flown without) at their equilibrium rates.
    fn lift_excess(&self, lost: usize, d: [f64; 3], s: f64) -> Option<f64> {
        let mut t = [0.0; 4];
        for (k, &i) in self.remaining[lost].iter().enumerate() {
            t[i] = s * d[k];
        }
        t[lost] = self.lost_rotor_thrust.max(0.0);
        let w = self.steady_rates(&t)?;
        let n = norm(w);
        let cos = if n > 0.0 { w[2].abs() / n } else { 1.0 };
        Some((s + t[lost]) * cos - self.airframe.mass * self.airframe.gravity)
    }

    /// Along thrust direction `d` (shares of the three rotors left): the smallest total `S ≥ m g`
    /// that carries the weight at its equilibrium (a scan up to 2 m g and bisection), and the
    /// margin `min (limit − S dₖ)` (N) there.
    fn along(&self, lost: usize, d: [f64; 3]) -> Option<(f64, f64)> {
        let weight = self.airframe.mass * self.airframe.gravity;
        let steps = 16;
        let mut prev = (weight, self.lift_excess(lost, d, weight)?);
        if prev.1 >= 0.0 {
            return Some((weight, self.margin_of(lost, d, weight)));
        }
        for k in 1..=steps {
            let s = weight * (1.0 + k as f64 / steps as f64);
            let f = self.lift_excess(lost, d, s)?;
            if f >= 0.0 {
                let (mut a, mut b) = (prev.0, s);
                for _ in 0..20 {
                    let m = 0.5 * (a + b);
                    if self.lift_excess(lost, d, m)? >= 0.0 { b = m } else { a = m }
                }
                return Some((b, self.margin_of(lost, d, b)));
            }
            prev = (s, f);
        }
        None
    }

    fn margin_of(&self, lost: usize, d: [f64; 3], s: f64) -> f64 {
        let rem = self.remaining[lost];
        (0..3).map(|k| self.rotor_limit[rem[k]] - s * d[k]).fold(f64::INFINITY, f64::min)
    }

    /// The relaxed-hover equilibrium with the largest margin on the rotor limits (the
    /// feasibility oracle's criterion, `crates/feasibility`, on the law's assumed airframe and
    /// its estimate of each rotor): a grid over the simplex of thrust shares, then a finer grid
    /// round the best point. Returns the thrusts (N, rotors 1..4) and the margin (N, the least
    /// headroom); with a negative margin (no steady state on the limits) the thrusts are instead
    /// the steady state within the limits that lifts most (what the emergency landing flies).
    /// Allocation-free; about 10⁴ evaluations of the closed-form equilibrium, done only when the
    /// estimate moves.
    fn weakened_equilibrium(&self, lost: usize) -> ([f64; 4], f64) {
        let n = EQUILIBRIUM_GRID;
        let rem = self.remaining[lost];
        // Best margin; and, in case there is none, the most lift at the limits (S d within them).
        let mut best: Option<(f64, [f64; 3], f64)> = None;
        let mut lift: Option<(f64, [f64; 3], f64)> = None;
        let consider =
            |d: [f64; 3], best: &mut Option<(f64, [f64; 3], f64)>, lift: &mut Option<(f64, [f64; 3], f64)>| {
                if d.iter().any(|&x| x < 0.0) {
                    return;
                }
                if let Some((s, m)) = self.along(lost, d)
                    && best.is_none_or(|b| m > b.0)
                {
                    *best = Some((m, d, s));
                }
                let s_max = (0..3)
                    .map(|k| if d[k] > 0.0 { self.rotor_limit[rem[k]] / d[k] } else { f64::INFINITY })
                    .fold(f64::INFINITY, f64::min);
                if s_max.is_finite()
                    && let Some(f) = self.lift_excess(lost, d, s_max)
                    && lift.is_none_or(|b| f > b.0)
                {
                    *lift = Some((f, d, s_max));
                }
            };
        for i in 0..=n {
            for j in 0..=n - i {
                let d = [i as f64 / n as f64, j as f64 / n as f64, (n - i - j) as f64 / n as f64];
                consider(d, &mut best, &mut lift);
            }
        }
        let h = 1.0 / n as f64;
        for d0 in [best.map(|b| b.1), lift.map(|b| b.1)].into_iter().flatten() {
            for a in -4..=4 {
                for b in -4..=4 {
                    let (x, y) = (d0[0] + 0.25 * h * a as f64, d0[1] + 0.25 * h * b as f64);
                    consider([x, y, 1.0 - x - y], &mut best, &mut lift);
                }
            }
        }
        let margin = best.map_or(f64::NEG_INFINITY, |b| b.0);
        let chosen = if margin >= 0.0 { best } else { lift.map(|(f, d, s)| (f.min(0.0), d, s)) };
        let mut t = [0.0; 4];
        if let Some((_, d, s)) = chosen {
            for (k, &i) in rem.iter().enumerate() {
                t[i] = s * d[k];
            }
            t[lost] = self.lost_rotor_thrust.max(0.0);
        }
        (t, margin)
    }

    /// `[ΣT, τx, τy]` over the three rotors left, torque before thrust (Sun et al.'s priority):
    /// the rotor opposite the lost one is clamped first (its torque is one-sided), the total
    /// thrust is moved into the interval where the rotors that carry it stay in [0, T_max], and
    /// the torque is scaled down when there is none.
    fn allocate(&self, lost: usize, total: f64, tau: [f64; 2]) -> Allocation {
        let first = self.allocate_core(lost, total, tau);
        let w = if self.small_rotors() { self.gains.small_rotor_thrust_priority } else { 0.0 };
        if w <= 0.0 || first.total_thrust >= total - 1e-9 {
            return first;
        }
        // Altitude priority (rotors small for the airframe, the thrust short): the pair's torque
        // `τ_a = τ · u_a` costs the pair `|τ_a| / l` of lift (T = ΣT/2 ± τ_a/(2l) within
        // [0, T_max]); give up the share w of it and allocate again. While the spin builds the
        // opposite rotor cannot carry (Mueller & D'Andrea, IJRR 2016: its torque is one-sided
        // until the spin's coupling turns it round), so the pair's lift is what holds altitude
        // (crates/feasibility, `transient`).
        // (ta ua is the same for either sense of the axis)
        let (_, ua) = self.opposite_axes(lost);
        let ta = tau[0] * ua[0] + tau[1] * ua[1];
        self.allocate_core(lost, total, [tau[0] - w * ta * ua[0], tau[1] - w * ta * ua[1]])
    }

    /// [`ThreeRotorControl::allocate`] for one torque.
    fn allocate_core(&self, lost: usize, total: f64, tau: [f64; 2]) -> Allocation {
        let p = &self.airframe;
        let t_max = p.max_rotor_thrust;
        let pos = p.layout.rotor_positions(p.arm_length);
        let inv = &self.inverse[lost];
        let rem = self.remaining[lost];
        let lim: [f64; 4] = std::array::from_fn(|i| self.rotor_limit[i].clamp(0.0, t_max));
        let mut scale = 1.0;
        let mut thrust_total = total;
        let mut saturated = false;
        let mut t_rem = [0.0; 3];
        // The rotor opposite the lost one makes the torque along its own
        // lever alone (it carries no share of ΣT): clamp it first and give
        // the pair only the torque it can then make.
        let (mut tau_x, mut tau_y) = (tau[0], tau[1]);
        for k in 0..3 {
            if inv[k][0].abs() <= 1e-9 {
                let t = inv[k][1] * tau_x + inv[k][2] * tau_y;
                let excess = t.clamp(0.0, lim[rem[k]]) - t;
                let i = rem[k];
                tau_x += excess * pos[i][1];
                tau_y -= excess * pos[i][0];
                saturated |= excess != 0.0;
            }
        }
        for _ in 0..30 {
            let (tx, ty) = (scale * tau_x, scale * tau_y);
            // T_i = a_i ΣT + b_i
            let mut lo = f64::NEG_INFINITY;
            let mut hi = f64::INFINITY;
            let mut ok = true;
            let mut a_i = [0.0; 3];
            let mut b_i = [0.0; 3];
            for k in 0..3 {
                a_i[k] = inv[k][0];
                b_i[k] = inv[k][1] * tx + inv[k][2] * ty;
                let t_max = lim[rem[k]];
                if a_i[k] > 1e-9 {
                    lo = lo.max(-b_i[k] / a_i[k]);
                    hi = hi.min((t_max - b_i[k]) / a_i[k]);
                } else if a_i[k] < -1e-9 {
                    lo = lo.max((t_max - b_i[k]) / a_i[k]);
                    hi = hi.min(-b_i[k] / a_i[k]);
                } else if b_i[k] > t_max {
                    ok = false;
                }
            }
            if ok && lo <= hi {
                let t = total.clamp(lo, hi);
                saturated |= t != total;
                thrust_total = t;
                for k in 0..3 {
                    t_rem[k] = a_i[k] * t + b_i[k];
                }
                break;
            }
            saturated = true;
            scale *= 0.8;
            thrust_total = total;
            for k in 0..3 {
                t_rem[k] = a_i[k] * total + b_i[k];
            }
        }
        let mut desired = [0.0; 4];
        for k in 0..3 {
            let t = t_rem[k];
            let t_max = lim[rem[k]];
            saturated |= !(0.0..=t_max).contains(&t);
            desired[rem[k]] = t.clamp(0.0, t_max);
        }

        Allocation { desired, total_thrust: thrust_total, scale, tau_x, tau_y, saturated }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The weakened-neighbour equilibrium is the feasibility oracle's best steady state
    /// (`crates/feasibility`, the same model and criterion): margins within 0.05 N and thrusts
    /// within 0.5 N (measured 0.33 N on the rotor opposite the loss at 64 %: the margin is set by
    /// the neighbours, flat in that rotor's thrust) on PAPER_002, a neighbour of the lost rotor at 64 %, 71 %, 86 % and 81 %; and
    /// a negative margin where the oracle finds none (55 %).
    #[test]
    fn the_weakened_neighbour_equilibrium_is_the_oracles() {
        let airframe = airframe::PAPER_002;
        let mut law = ThreeRotorControl::new(FtGains::DEFAULT, airframe.clone()).unwrap();
        let t_max = airframe.max_rotor_thrust;
        for e in [
            [1.0, 0.0, 0.64, 1.0],
            [1.0, 0.0, 0.71, 1.0],
            [0.86, 0.0, 1.0, 1.0],
            [1.0, 1.0, 0.81, 0.0],
            [1.0, 0.0, 0.55, 1.0],
        ] {
            let lost = (0..4).find(|&i| e[i] == 0.0).unwrap();
            law.rotor_limit = e.map(|x: f64| x * t_max);
            let (t, margin) = law.weakened_equilibrium(lost);
            let v = feasibility::verdict(&airframe, e);
            assert_eq!(margin >= 0.0, v.feasible, "{e:?}: margin {margin} N, oracle {v:?}");
            assert!(
                (margin - v.margin * t_max).abs() < 0.05,
                "{e:?}: margin {margin} N, oracle {} N",
                v.margin * t_max
            );
            if v.feasible {
                for i in 0..4 {
                    assert!((t[i] - v.thrusts[i]).abs() < 0.5, "{e:?}: thrusts {t:?}, oracle {:?}", v.thrusts);
                }
            }
        }
    }

    /// A free precession with a known coupling: four rotors at hover thrust (no torque, no rotor
    /// momentum: h_r = 0, so only a = J_z − J is seen), a constant spin r, and the roll/pitch rate
    /// vector turning and decaying as `J ω̇ + d ω = c [−q, p]` prescribes, exactly (sampled every
    /// 5 ms). The estimate starts at the assumed a0 and must find the true a.
    #[test]
    fn the_coupling_estimate_finds_the_coupling_of_a_free_precession() {
        let airframe = airframe::PAPER_002;
        let gains = FtGains::DEFAULT;
        let mut law = ThreeRotorControl::new(gains, airframe.clone()).unwrap();
        law.estimate_coupling(true);
        law.thrust_estimate = [airframe.hover_thrust_per_rotor(); 4];
        let a0 = law.coupling.a;
        let a_true = 0.4 * a0; // the yaw inertia 0.7 times the assumed one gives 0.37 a0
        let (j, d) = (airframe.inertia[0], airframe.rotational_damping[0]);
        let r = 15.0;
        let c = a_true * r;
        let (omega, decay) = (c / j, d / j);
        let rate = |t: f64| {
            let (s, k) = ((omega * t).sin(), (-decay * t).exp());
            let cs = (omega * t).cos();
            // [p, q] = k R(Ω t) [0.5, 0]: ṗ = −Ω q − (d/J) p, q̇ = Ω p − (d/J) q.
            [0.5 * k * cs, 0.5 * k * s, r]
        };
        let dt = 0.005;
        law.observe_coupling(rate(0.0), 0.0, false);
        for n in 1..=400 {
            law.observe_coupling(rate(n as f64 * dt), dt, true);
        }
        let got = law.coupling.a;
        // Measured 2.5 % above the true value after 2 s: the prior's pull (its weight 2 against
        // about 110 of summed data, times a0 − a); a 3 % bound, and it must have left the prior.
        assert!((got - a_true).abs() < 0.03 * a_true, "a = {got}, true {a_true}, assumed {a0}");
        assert!((law.coupling.b - 1.0).abs() < 1e-3, "b = {} moved without rotor momentum", law.coupling.b);
    }
}
