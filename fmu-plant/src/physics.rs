//! Quadrotor rigid-body physics: a pure `derivatives(params, state, input)`
//! and a fixed-step RK4 integrator, with no FMI in sight.
//!
//! Frames: world ENU-like, **z up**; body x forward, y left, z up.
//! Attitude is a unit quaternion (body → world), so there is no gimbal
//! singularity; Euler angles (ZYX: yaw ψ, then pitch θ, then roll φ) are
//! only an output. With z up and y left, **positive pitch is nose down**
//! (body z tilts toward +x, so thrust accelerates the vehicle toward +x)
//! and **positive roll lifts the left side** (thrust tilts toward −y).
//!
//! Equations (Newton–Euler, paper 002 §II; drag and disturbance terms as in
//! paper 001 eq. 1):
//!
//! ```text
//! ṗ = v
//! m v̇ = R(q) [0 0 ΣTᵢ]ᵀ + F_dist − D_t ⊙ (v − wind) − [0 0 m g]ᵀ
//! q̇ = ½ q ⊗ [0 ω]
//! J ω̇ = τ_rotors + τ_spin + τ_dist − D_r ⊙ ω − ω × (J ω) − ω × h_rotors
//! Ṫᵢ = (Tcmdᵢ − Tᵢ) / τ_m                      (paper 000 eq. 2, K w/(s+w))
//! Tcmdᵢ = lᵢ · T_max · ((1 − a) uᵢ + a uᵢ²)     (paper 000 eq. 5-6, u_f = L_f u)
//! ```
//!
//! `ω × (J ω)` is the Coriolis (gyroscopic rigid-body) term; `ω × h_rotors`
//! the rotors' gyroscopic effect with `h_rotors = J_r Σ(−sᵢ Ωᵢ) e_z`, rotor
//! speed `Ωᵢ = Ω_max √(Tᵢ/T_max)` (thrust ∝ speed²).
//!
//! `τ_spin = J_r Σ sᵢ Ω̇ᵢ e_z` is the rotors' spin-up reaction torque. The
//! rotors' angular momentum is `h_rotors` (a clockwise rotor, s = +1, spins
//! about −z), so the body-frame balance `d(J ω + h_rotors)/dt + ω × (J ω +
//! h_rotors) = τ_ext` puts `−ḣ_rotors = J_r Σ sᵢ Ω̇ᵢ e_z` on the body:
//! spinning a clockwise rotor faster takes a torque on the rotor about −z,
//! so the body gets +z — the same sign as that rotor's drag reaction
//! `k sᵢ Tᵢ` (`τ_rotors`). `Ω̇ᵢ = Ω_max Ṫᵢ / (2 √(Tᵢ T_max))` follows from
//! the lag; it is infinite for a spin-up from Tᵢ = 0, though its integral
//! (the momentum `J_r Ωᵢ` handed to the body) is finite. So [`rk4_step`]
//! never evaluates it: it integrates the total yaw momentum, `r̃ = r −
//! (J_r/J_z) Σ sᵢ Ωᵢ` in place of r (`J_z dr̃/dt` is the yaw torque without
//! `τ_spin`), and recovers `r = r̃ + (J_r/J_z) Σ sᵢ Ωᵢ` after the step — the
//! same ODE in other coordinates, finite for every T ≥ 0, and the momentum
//! exchange is exact. [`derivatives`] reports `τ_spin` with `Ω̇ᵢ`
//! evaluated at `max(Tᵢ, SPIN_UP_THRUST_FLOOR · T_max)` so it stays finite.

use serde::{Deserialize, Serialize};

pub use airframe::{Layout, Params, SPIN};

pub use airframe::Vec3;
/// Quaternion `[w, x, y, z]`.
pub type Quat = [f64; 4];

pub fn add(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
pub fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub fn scale(a: Vec3, s: f64) -> Vec3 {
    [a[0] * s, a[1] * s, a[2] * s]
}
pub fn mul(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] * b[0], a[1] * b[1], a[2] * b[2]]
}
pub fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
pub fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
pub fn norm(a: Vec3) -> f64 {
    dot(a, a).sqrt()
}

/// Rotation matrix (body → world) of a unit quaternion, row-major.
pub fn rotation(q: Quat) -> [[f64; 3]; 3] {
    let [w, x, y, z] = q;
    [
        [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)],
        [2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)],
        [2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)],
    ]
}

pub fn rotate(r: &[[f64; 3]; 3], v: Vec3) -> Vec3 {
    [dot(r[0], v), dot(r[1], v), dot(r[2], v)]
}

/// `Rᵀ v`: a world vector in body axes.
pub fn rotate_inv(r: &[[f64; 3]; 3], v: Vec3) -> Vec3 {
    [
        r[0][0] * v[0] + r[1][0] * v[1] + r[2][0] * v[2],
        r[0][1] * v[0] + r[1][1] * v[1] + r[2][1] * v[2],
        r[0][2] * v[0] + r[1][2] * v[1] + r[2][2] * v[2],
    ]
}

/// Quaternion of ZYX Euler angles `[roll, pitch, yaw]`.
pub fn quat_from_euler(e: Vec3) -> Quat {
    let (sr, cr) = (0.5 * e[0]).sin_cos();
    let (sp, cp) = (0.5 * e[1]).sin_cos();
    let (sy, cy) = (0.5 * e[2]).sin_cos();
    [cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy]
}

/// ZYX Euler angles `[roll, pitch, yaw]` of a unit quaternion; yaw and
/// roll in (−π, π], pitch in [−π/2, π/2].
pub fn euler_from_quat(q: Quat) -> Vec3 {
    let [w, x, y, z] = q;
    let roll = (2.0 * (w * x + y * z)).atan2(1.0 - 2.0 * (x * x + y * y));
    let pitch = (2.0 * (w * y - z * x)).clamp(-1.0, 1.0).asin();
    let yaw = (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z));
    [roll, pitch, yaw]
}

/// Continuous state. Also used for its time derivative.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct State {
    pub position: Vec3,
    pub velocity: Vec3,
    pub attitude: Quat,
    pub body_rate: Vec3,
    /// Lagged rotor thrusts (the motors' actual thrust).
    pub rotor_thrust: [f64; 4],
}

impl State {
    /// `self + h · d`, element-wise.
    pub fn add_scaled(&self, d: &State, h: f64) -> State {
        let mut s = *self;
        for k in 0..3 {
            s.position[k] += h * d.position[k];
            s.velocity[k] += h * d.velocity[k];
            s.body_rate[k] += h * d.body_rate[k];
        }
        for k in 0..4 {
            s.attitude[k] += h * d.attitude[k];
            s.rotor_thrust[k] += h * d.rotor_thrust[k];
        }
        s
    }

    pub fn normalize_attitude(&mut self) {
        let q = self.attitude;
        let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
        if n > 0.0 {
            self.attitude = q.map(|c| c / n);
        }
    }

    pub fn is_finite(&self) -> bool {
        self.position
            .iter()
            .chain(&self.velocity)
            .chain(&self.attitude)
            .chain(&self.body_rate)
            .chain(&self.rotor_thrust)
            .all(|x| x.is_finite())
    }
}

/// Inputs held constant over one integration step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Input {
    /// Normalized motor commands in [0, 1].
    pub motor_cmd: [f64; 4],
    /// 1 healthy … 0 lost (already combined with the fault schedule).
    pub rotor_effectiveness: [f64; 4],
    /// World frame.
    pub force_disturbance: Vec3,
    /// Body frame.
    pub torque_disturbance: Vec3,
    /// World frame.
    pub wind: Vec3,
}

impl Default for Input {
    fn default() -> Self {
        Input {
            motor_cmd: [0.0; 4],
            rotor_effectiveness: [1.0; 4],
            force_disturbance: [0.0; 3],
            torque_disturbance: [0.0; 3],
            wind: [0.0; 3],
        }
    }
}

/// Total thrust and body torque produced by rotor thrusts `t`.
pub fn rotor_wrench(p: &Params, t: &[f64; 4]) -> (f64, Vec3) {
    let b = p.layout.allocation(p.arm_length, p.yaw_moment_coefficient);
    let row = |r: usize| (0..4).map(|i| b[r][i] * t[i]).sum::<f64>();
    (row(0), [row(1), row(2), row(3)])
}

/// Rotor speed `Ω = Ω_max √(T/T_max)` of a rotor making thrust `t` (thrust
/// ∝ speed²); 0 for `t ≤ 0`.
pub fn rotor_speed(p: &Params, t: f64) -> f64 {
    p.max_rotor_speed * (t.max(0.0) / p.max_rotor_thrust).sqrt()
}

/// `Σ sᵢ Ωᵢ` (rad/s): the signed sum of rotor speeds. The rotors' angular
/// momentum about body z is `−J_r Σ sᵢ Ωᵢ` (a clockwise rotor, s = +1,
/// spins about −z), and `(J_r/J_z) Σ sᵢ Ωᵢ` is the offset between r and
/// the integrated total-momentum rate `r̃`. 0 without rotor inertia (no
/// square roots then).
pub fn signed_rotor_speed_sum(p: &Params, t: &[f64; 4]) -> f64 {
    if p.rotor_inertia == 0.0 {
        return 0.0;
    }
    (0..4).map(|i| SPIN[i] * rotor_speed(p, t[i])).sum()
}

/// `(J_r/J_z) Σ sᵢ Ωᵢ`: the rotors' yaw momentum in body-rate units, the
/// offset between r and the integrated total-momentum rate `r̃`.
pub fn spin_rate_offset(p: &Params, t: &[f64; 4]) -> f64 {
    p.rotor_inertia / p.inertia[2] * signed_rotor_speed_sum(p, t)
}

/// Thrust floor, as a fraction of `T_max`, at which [`spin_up_torque`]
/// evaluates `dΩ/dT = Ω_max / (2 √(T T_max))` (infinite at T = 0). Only the
/// reported derivative uses it; the integrator does not (see the module
/// documentation).
pub const SPIN_UP_THRUST_FLOOR: f64 = 1e-6;

/// Spin-up reaction torque on the body about body z, `J_r Σ sᵢ Ω̇ᵢ`, for
/// thrust rates `thrust_dot` (N/s) at thrusts `t`.
pub fn spin_up_torque(p: &Params, t: &[f64; 4], thrust_dot: &[f64; 4]) -> f64 {
    let floor = SPIN_UP_THRUST_FLOOR * p.max_rotor_thrust;
    let sum: f64 = (0..4)
        .map(|i| {
            let speed_per_thrust = p.max_rotor_speed / (2.0 * (t[i].max(floor) * p.max_rotor_thrust).sqrt());
            SPIN[i] * speed_per_thrust * thrust_dot[i]
        })
        .sum();
    p.rotor_inertia * sum
}

/// The state derivative: a pure function of parameters, state and input,
/// including the spin-up reaction torque (regularised at T = 0, see
/// [`SPIN_UP_THRUST_FLOOR`]).
pub fn derivatives(p: &Params, s: &State, u: &Input) -> State {
    let speed_sum = signed_rotor_speed_sum(p, &s.rotor_thrust);
    let mut d = derivatives_without_spin_up(p, s, u, &demanded_thrust(p, u), speed_sum);
    d.body_rate[2] += spin_up_torque(p, &s.rotor_thrust, &d.rotor_thrust) / p.inertia[2];
    d
}

/// The state derivative without the spin-up reaction torque: with body
/// rate r, the derivative of the total-momentum rate r̃ (module docs).
/// `demanded` is [`demanded_thrust`] of `u` and `speed_sum`
/// [`signed_rotor_speed_sum`] of `s.rotor_thrust`, computed by the caller
/// (once per sub-step and once per evaluation: they cost divisions and
/// square roots).
fn derivatives_without_spin_up(p: &Params, s: &State, u: &Input, demanded: &[f64; 4], speed_sum: f64) -> State {
    let r = rotation(s.attitude);
    let (thrust, rotor_torque) = rotor_wrench(p, &s.rotor_thrust);

    let thrust_world = rotate(&r, [0.0, 0.0, thrust]);
    let drag = mul(p.translational_drag, sub(s.velocity, u.wind));
    let force = sub(add(thrust_world, u.force_disturbance), drag);
    let accel = add(scale(force, 1.0 / p.mass), [0.0, 0.0, -p.gravity]);

    let [w, x, y, z] = s.attitude;
    let [wx, wy, wz] = s.body_rate;
    // q̇ = ½ q ⊗ (0, ω)
    let q_dot = [
        0.5 * (-x * wx - y * wy - z * wz),
        0.5 * (w * wx + y * wz - z * wy),
        0.5 * (w * wy + z * wx - x * wz),
        0.5 * (w * wz + x * wy - y * wx),
    ];

    let j = p.inertia;
    let j_omega = mul(j, s.body_rate);
    let coriolis = cross(s.body_rate, j_omega);
    // A clockwise rotor (s = +1) spins about −z.
    let rotor_momentum = -p.rotor_inertia * speed_sum;
    let rotor_gyro = cross(s.body_rate, [0.0, 0.0, rotor_momentum]);
    let damping = mul(p.rotational_damping, s.body_rate);
    let torque = sub(sub(sub(add(rotor_torque, u.torque_disturbance), damping), coriolis), rotor_gyro);
    let omega_dot = [torque[0] / j[0], torque[1] / j[1], torque[2] / j[2]];

    let thrust_dot: [f64; 4] = std::array::from_fn(|i| (demanded[i] - s.rotor_thrust[i]) / p.rotor_time_constant);

    State { position: s.velocity, velocity: accel, attitude: q_dot, body_rate: omega_dot, rotor_thrust: thrust_dot }
}

/// World-frame acceleration of the state (for the accelerometer).
pub fn acceleration(p: &Params, s: &State, u: &Input) -> Vec3 {
    derivatives(p, s, u).velocity
}

/// The derivative of a state `y` whose `body_rate[2]` holds the total yaw
/// momentum rate `r̃ = r − (J_r/J_z) Σ sᵢ Ωᵢ` instead of r (module docs):
/// the ODE [`rk4_step`] integrates, and the Model Exchange right-hand side
/// (finite for every T ≥ 0). `demanded` is [`demanded_thrust`] of `u`.
pub fn momentum_form_derivatives(p: &Params, y: &State, u: &Input, demanded: &[f64; 4]) -> State {
    let offset_per_speed = p.rotor_inertia / p.inertia[2];
    let speed_sum = signed_rotor_speed_sum(p, &y.rotor_thrust);
    let mut x = *y;
    x.body_rate[2] += offset_per_speed * speed_sum;
    derivatives_without_spin_up(p, &x, u, demanded, speed_sum)
}

/// One classical Runge–Kutta step of length `h`; renormalizes the
/// quaternion and keeps thrusts within [0, T_max] (motor saturation).
///
/// The yaw rate is integrated as the total-momentum rate `r̃ = r −
/// (J_r/J_z) Σ sᵢ Ωᵢ` (module docs), so the spin-up reaction torque enters
/// as the exact momentum exchange and stays finite at T = 0. With
/// `rotor_inertia = 0` this is the plain RK4 step of [`derivatives`].
pub fn rk4_step(p: &Params, s: &State, u: &Input, h: f64) -> State {
    // The input is held over the sub-step: its demand once.
    let demanded = demanded_thrust(p, u);
    let f = |y: &State| momentum_form_derivatives(p, y, u, &demanded);
    let mut y = *s;
    y.body_rate[2] -= spin_rate_offset(p, &s.rotor_thrust);
    let k1 = f(&y);
    let k2 = f(&y.add_scaled(&k1, 0.5 * h));
    let k3 = f(&y.add_scaled(&k2, 0.5 * h));
    let k4 = f(&y.add_scaled(&k3, h));
    let mut next = y;
    next = next.add_scaled(&k1, h / 6.0);
    next = next.add_scaled(&k2, h / 3.0);
    next = next.add_scaled(&k3, h / 3.0);
    next = next.add_scaled(&k4, h / 6.0);
    next.normalize_attitude();
    for t in &mut next.rotor_thrust {
        *t = t.clamp(0.0, p.max_rotor_thrust);
    }
    next.body_rate[2] += spin_rate_offset(p, &next.rotor_thrust);
    next
}

/// Largest RK4 sub-step the plant takes for parameters `p`: half the
/// fastest linear time constant among the rotor lag (`τ_m`), the
/// rotational damping (`J_k / D_r,k`) and the translational drag
/// (`m / D_t,k`). RK4 is stable for `h λ` up to ≈ 2.79 on a decaying mode;
/// `h λ ≤ 0.5` keeps every such mode stable (and within 3e-4 per step of
/// its exact decay) for any parameter values, e.g. `rotor_time_constant =
/// 1e-4 s` or `inertia = 1e-6 kg m²` with the default `integration_step`.
/// For the presets this is ≥ 0.01 s, above the default 1 ms step.
pub fn stable_step(p: &Params) -> f64 {
    let mut fastest = p.rotor_time_constant;
    for k in 0..3 {
        if p.rotational_damping[k] > 0.0 {
            fastest = fastest.min(p.inertia[k] / p.rotational_damping[k]);
        }
        if p.translational_drag[k] > 0.0 {
            fastest = fastest.min(p.mass / p.translational_drag[k]);
        }
    }
    0.5 * fastest
}

/// Thrusts after time `t` of the exact first-order lag from `t0` toward
/// the constant demand `demanded`, `T(t) = Tc + (T0 − Tc) e^(−t/τ_m)`
/// (the ground phase, where nothing else moves).
pub fn lag_exact(p: &Params, t0: &[f64; 4], demanded: &[f64; 4], t: f64) -> [f64; 4] {
    let decay = (-t / p.rotor_time_constant).exp();
    std::array::from_fn(|i| demanded[i] + (t0[i] - demanded[i]) * decay)
}

/// Thrust each rotor is demanded for input `u` (after the thrust curve and
/// the rotor's effectiveness): the lag's target.
pub fn demanded_thrust(p: &Params, u: &Input) -> [f64; 4] {
    std::array::from_fn(|i| u.rotor_effectiveness[i].clamp(0.0, 1.0) * p.thrust_curve(u.motor_cmd[i]))
}

/// `(a, b)` such that the net upward force on the vehicle at rest (v = 0,
/// ω = 0) with attitude `q` and rotor thrusts T is `a ΣTᵢ + b`: thrust's
/// world-z component, the vertical force disturbance, the vertical wind's
/// drag on the resting body, and the weight — the same terms as
/// [`derivatives`]' `m v̇_z` at v = 0.
pub fn vertical_force_at_rest(p: &Params, q: Quat, u: &Input) -> (f64, f64) {
    let r = rotation(q);
    (r[2][2], u.force_disturbance[2] + p.translational_drag[2] * u.wind[2] - p.mass * p.gravity)
}
