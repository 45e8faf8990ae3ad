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
//! J ω̇ = τ_rotors + τ_dist − D_r ⊙ ω − ω × (J ω) − ω × h_rotors
//! Ṫᵢ = (Tcmdᵢ − Tᵢ) / τ_m                      (paper 000 eq. 2, K w/(s+w))
//! Tcmdᵢ = lᵢ · T_max · ((1 − a) uᵢ + a uᵢ²)     (paper 000 eq. 5-6, u_f = L_f u)
//! ```
//!
//! `ω × (J ω)` is the Coriolis (gyroscopic rigid-body) term; `ω × h_rotors`
//! the rotors' gyroscopic effect with `h_rotors = J_r Σ(−sᵢ Ωᵢ) e_z`, rotor
//! speed `Ωᵢ = Ω_max √(Tᵢ/T_max)` (thrust ∝ speed²).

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

/// The state derivative: a pure function of parameters, state and input.
pub fn derivatives(p: &Params, s: &State, u: &Input) -> State {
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
    let rotor_momentum: f64 = (0..4)
        .map(|i| {
            let speed = p.max_rotor_speed * (s.rotor_thrust[i].max(0.0) / p.max_rotor_thrust).sqrt();
            // A clockwise rotor (s = +1) spins about −z.
            -SPIN[i] * speed
        })
        .sum::<f64>()
        * p.rotor_inertia;
    let rotor_gyro = cross(s.body_rate, [0.0, 0.0, rotor_momentum]);
    let damping = mul(p.rotational_damping, s.body_rate);
    let torque = sub(sub(sub(add(rotor_torque, u.torque_disturbance), damping), coriolis), rotor_gyro);
    let omega_dot = [torque[0] / j[0], torque[1] / j[1], torque[2] / j[2]];

    let thrust_dot: [f64; 4] = std::array::from_fn(|i| {
        let demanded = u.rotor_effectiveness[i].clamp(0.0, 1.0) * p.thrust_curve(u.motor_cmd[i]);
        (demanded - s.rotor_thrust[i]) / p.rotor_time_constant
    });

    State { position: s.velocity, velocity: accel, attitude: q_dot, body_rate: omega_dot, rotor_thrust: thrust_dot }
}

/// World-frame acceleration of the state (for the accelerometer).
pub fn acceleration(p: &Params, s: &State, u: &Input) -> Vec3 {
    derivatives(p, s, u).velocity
}

/// One classical Runge–Kutta step of length `h`; renormalizes the
/// quaternion and keeps thrusts within [0, T_max] (motor saturation).
pub fn rk4_step(p: &Params, s: &State, u: &Input, h: f64) -> State {
    let k1 = derivatives(p, s, u);
    let k2 = derivatives(p, &s.add_scaled(&k1, 0.5 * h), u);
    let k3 = derivatives(p, &s.add_scaled(&k2, 0.5 * h), u);
    let k4 = derivatives(p, &s.add_scaled(&k3, h), u);
    let mut next = *s;
    next = next.add_scaled(&k1, h / 6.0);
    next = next.add_scaled(&k2, h / 3.0);
    next = next.add_scaled(&k3, h / 3.0);
    next = next.add_scaled(&k4, h / 6.0);
    next.normalize_attitude();
    for t in &mut next.rotor_thrust {
        *t = t.clamp(0.0, p.max_rotor_thrust);
    }
    next
}

/// Number of equal sub-steps of at most `max_step` that cover `h` exactly.
pub fn substeps(h: f64, max_step: f64) -> usize {
    ((h / max_step) * (1.0 - 1e-12)).ceil().max(1.0) as usize
}
