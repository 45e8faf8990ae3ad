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
//!
//! Aerodynamics and the rotor-speed motor state (`rotor_model = 2`, rotor drag,
//! induced drag, blade flapping, parasitic drag, ground effect) are in
//! [`crate::aero`]; with all of them off (the default) this module's plain path
//! runs unchanged. With `rotor_model = 2` the motor state `rotor_thrust` holds
//! the rotor speeds ωᵢ (rad/s) with the same lag, `ω̇ᵢ = (ω_cmd,ᵢ − ωᵢ)/τ_m`,
//! and `Ωᵢ = ωᵢ` above (`τ_spin = J_r Σ sᵢ ω̇ᵢ`, finite).

use serde::{Deserialize, Serialize};

pub use airframe::{Layout, Params, SPIN};

// The vector, quaternion and rotation helpers are airframe's, shared with the controllers.
pub use airframe::Vec3;
pub use airframe::math::{
    Quat, add, cross, dot, euler_from_quat, euler_from_rotation, mul, norm, quat_from_euler, rotate, rotate_inv,
    rotation, scale, sub,
};

/// Continuous state. Also used for its time derivative.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct State {
    pub position: Vec3,
    pub velocity: Vec3,
    pub attitude: Quat,
    pub body_rate: Vec3,
    /// The motor state: lagged rotor thrusts (the motors' actual thrust, N) with
    /// `rotor_model = 1`; rotor speeds (rad/s) with `rotor_model = 2`.
    pub rotor_thrust: [f64; 4],
}

impl State {
    /// `self + h · d`, element-wise.
    #[inline]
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
            let inverse = 1.0 / n;
            self.attitude = q.map(|c| c * inverse);
        }
    }

    pub fn is_finite(&self) -> bool {
        // x · 0 is ±0 for finite x and NaN for ±∞ and NaN: one sum and one
        // comparison instead of a branch per component. The 17 components as one list, summed
        // in two lanes (even and odd places), so that the products and sums go two at a time.
        let s = self;
        let x = [
            s.position[0],
            s.position[1],
            s.position[2],
            s.velocity[0],
            s.velocity[1],
            s.velocity[2],
            s.attitude[0],
            s.attitude[1],
            s.attitude[2],
            s.attitude[3],
            s.body_rate[0],
            s.body_rate[1],
            s.body_rate[2],
            s.rotor_thrust[0],
            s.rotor_thrust[1],
            s.rotor_thrust[2],
            s.rotor_thrust[3],
        ];
        let mut lanes = [0.0; 2];
        for pair in x.chunks_exact(2) {
            lanes[0] += pair[0] * 0.0;
            lanes[1] += pair[1] * 0.0;
        }
        lanes[0] + lanes[1] + x[16] * 0.0 == 0.0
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
    wrench(&p.layout.allocation(p.arm_length, p.yaw_moment_coefficient), t)
}

/// `B t` for the allocation matrix `b`: total thrust and body torque.
fn wrench(b: &[[f64; 4]; 4], t: &[f64; 4]) -> (f64, Vec3) {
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
    Coefficients::new(p).signed_rotor_speed_sum(t)
}

/// `(J_r/J_z) Σ sᵢ Ωᵢ`: the rotors' yaw momentum in body-rate units, the
/// offset between r and the integrated total-momentum rate `r̃`.
pub fn spin_rate_offset(p: &Params, t: &[f64; 4]) -> f64 {
    Coefficients::new(p).spin_rate_offset(t)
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

/// What the integrator needs of [`Params`], derived once (at
/// initialization) instead of in every derivative evaluation: the
/// allocation matrix, and reciprocals in place of divisions.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Coefficients {
    /// `[ΣT, τx, τy, τz]ᵀ = B T` ([`Layout::allocation`]).
    allocation: [[f64; 4]; 4],
    inverse_mass: f64,
    gravity: f64,
    inertia: Vec3,
    inverse_inertia: Vec3,
    translational_drag: Vec3,
    rotational_damping: Vec3,
    inverse_time_constant: f64,
    rotor_inertia: f64,
    /// `Ω_max / √T_max`, so `Ω = √T · speed_per_root_thrust`.
    speed_per_root_thrust: f64,
    /// `J_r / J_z`: yaw body rate per unit of `Σ sᵢ Ωᵢ`.
    offset_per_speed: f64,
    max_rotor_thrust: f64,
    thrust_curve_quadratic: f64,
    /// The aerodynamic terms and the rotor-speed state ([`crate::aero`]).
    pub aero: crate::aero::Aero,
    /// `aero.active()`: the general path (set at initialization).
    general: bool,
    /// The motor state's upper bound: `T_max` (rotor_model 1) or `Ω_max` (2).
    max_motor_state: f64,
    mass: f64,
}

impl Coefficients {
    pub fn new(p: &Params) -> Self {
        let aero = crate::aero::Aero::new(p);
        Coefficients {
            allocation: p.layout.allocation(p.arm_length, p.yaw_moment_coefficient),
            inverse_mass: 1.0 / p.mass,
            gravity: p.gravity,
            inertia: p.inertia,
            inverse_inertia: p.inertia.map(|j| 1.0 / j),
            translational_drag: p.translational_drag,
            rotational_damping: p.rotational_damping,
            inverse_time_constant: 1.0 / p.rotor_time_constant,
            rotor_inertia: p.rotor_inertia,
            speed_per_root_thrust: p.max_rotor_speed / p.max_rotor_thrust.sqrt(),
            offset_per_speed: p.rotor_inertia / p.inertia[2],
            max_rotor_thrust: p.max_rotor_thrust,
            thrust_curve_quadratic: p.thrust_curve_quadratic,
            aero,
            general: aero.active(),
            max_motor_state: if p.rotor_model == 2 { p.max_rotor_speed } else { p.max_rotor_thrust },
            mass: p.mass,
        }
    }

    /// Any aerodynamic term or the rotor-speed state is on (the general path).
    pub fn general(&self) -> bool {
        self.general
    }

    /// The rotors' thrusts out of ground effect from motor state `m` (the state itself with
    /// rotor_model 1).
    pub fn rotor_thrusts(&self, m: &[f64; 4]) -> [f64; 4] {
        self.aero.thrusts(m)
    }

    /// The rotors' speeds (rad/s) from motor state `m`.
    pub fn rotor_speeds(&self, m: &[f64; 4]) -> [f64; 4] {
        self.aero.speeds(m)
    }

    /// The motor state's target for input `u`: [`Coefficients::demanded_thrust`] with
    /// rotor_model 1, the speed making that thrust with rotor_model 2 (so a rotor
    /// effectiveness lᵢ scales the achievable thrust alike, its speed by √lᵢ).
    #[inline]
    pub fn demanded_motor_state(&self, u: &Input) -> [f64; 4] {
        let thrust = self.demanded_thrust(u);
        if self.aero.speed_state { thrust.map(|t| self.aero.motor_state_for_thrust(t)) } else { thrust }
    }

    /// The net upward world force on the vehicle of state `s` held at rest (v = 0, ω = 0)
    /// under input `u`: thrust (with ground effect), the air's forces on the resting body in
    /// the wind, the force disturbance, the weight — the general path's counterpart of
    /// [`vertical_force_at_rest`].
    pub fn lift_at_rest(&self, s: &State, u: &Input) -> f64 {
        let (force, _) = crate::aero::world_force_and_torque(
            &self.aero,
            &self.allocation,
            &s.rotor_thrust,
            &s.position,
            &[0.0; 3],
            s.attitude,
            [0.0; 3],
            &u.wind,
        );
        force[2] + u.force_disturbance[2] + self.translational_drag[2] * u.wind[2] - self.mass * self.gravity
    }

    /// World-frame acceleration and body torque of the rotors and the air (general path).
    /// Out of line: the plain path's RK4 stages stay as small as they were.
    #[inline(never)]
    fn general_acceleration_and_torque(&self, s: &State, omega: Vec3, u: &Input) -> (Vec3, Vec3) {
        let (f, torque) = crate::aero::world_force_and_torque(
            &self.aero,
            &self.allocation,
            &s.rotor_thrust,
            &s.position,
            &s.velocity,
            s.attitude,
            omega,
            &u.wind,
        );
        let d = self.translational_drag;
        let force: Vec3 = std::array::from_fn(|k| f[k] + u.force_disturbance[k] - d[k] * (s.velocity[k] - u.wind[k]));
        let a = scale(force, self.inverse_mass);
        ([a[0], a[1], a[2] - self.gravity], torque)
    }

    /// [`signed_rotor_speed_sum`]: four square roots, none without rotor
    /// inertia.
    fn signed_rotor_speed_sum(&self, t: &[f64; 4]) -> f64 {
        if self.rotor_inertia == 0.0 {
            return 0.0;
        }
        if self.aero.speed_state {
            return (t[0] + t[2]) - (t[1] + t[3]);
        }
        let root = t.map(|t| t.max(0.0).sqrt());
        // Pairs of equal spin first: equal thrusts give exactly 0.
        ((root[0] + root[2]) - (root[1] + root[3])) * self.speed_per_root_thrust
    }

    /// [`Coefficients::signed_rotor_speed_sum`] on the integrator's path: the plain path
    /// (`GENERAL` false) has no rotor-speed state (that state makes the path general), so it
    /// does not test for one.
    #[inline(always)]
    fn speed_sum_on<const GENERAL: bool>(&self, t: &[f64; 4]) -> f64 {
        if GENERAL {
            return self.signed_rotor_speed_sum(t);
        }
        if self.rotor_inertia == 0.0 {
            return 0.0;
        }
        let root = t.map(|t| t.max(0.0).sqrt());
        ((root[0] + root[2]) - (root[1] + root[3])) * self.speed_per_root_thrust
    }

    pub fn spin_rate_offset(&self, t: &[f64; 4]) -> f64 {
        self.offset_per_speed * self.signed_rotor_speed_sum(t)
    }

    /// [`demanded_thrust`] with the thrust curve of these coefficients.
    pub fn demanded_thrust(&self, u: &Input) -> [f64; 4] {
        std::array::from_fn(|i| {
            let thrust = airframe::thrust_curve(self.max_rotor_thrust, self.thrust_curve_quadratic, u.motor_cmd[i]);
            u.rotor_effectiveness[i].clamp(0.0, 1.0) * thrust
        })
    }

    /// World-frame acceleration `v̇` of state `s`: thrust along body z
    /// (the third column of R(q)), disturbance, drag, weight.
    fn acceleration(&self, s: &State, u: &Input) -> Vec3 {
        if self.general {
            return self.general_acceleration_and_torque(s, s.body_rate, u).0;
        }
        self.plain_acceleration(s, u)
    }

    /// [`Coefficients::acceleration`] without the aerodynamic terms (the plain path).
    #[inline(always)]
    fn plain_acceleration(&self, s: &State, u: &Input) -> Vec3 {
        let [w, x, y, z] = s.attitude;
        let body_z = [2.0 * (x * z + w * y), 2.0 * (y * z - w * x), 1.0 - 2.0 * (x * x + y * y)];
        self.plain_acceleration_along(body_z, s, u)
    }

    /// [`Coefficients::plain_acceleration`] with body z in world axes given (the third column of
    /// R(q), the same expressions: a caller holding R passes its column).
    #[inline(always)]
    fn plain_acceleration_along(&self, body_z: Vec3, s: &State, u: &Input) -> Vec3 {
        let thrust: f64 = s.rotor_thrust.iter().sum();
        let d = self.translational_drag;
        let force: Vec3 =
            std::array::from_fn(|k| body_z[k] * thrust + u.force_disturbance[k] - d[k] * (s.velocity[k] - u.wind[k]));
        let a = scale(force, self.inverse_mass);
        [a[0], a[1], a[2] - self.gravity]
    }
}

/// The state derivative: a pure function of parameters, state and input,
/// including the spin-up reaction torque (regularised at T = 0, see
/// [`SPIN_UP_THRUST_FLOOR`]).
pub fn derivatives(p: &Params, s: &State, u: &Input) -> State {
    let c = Coefficients::new(p);
    let speed_sum = c.signed_rotor_speed_sum(&s.rotor_thrust);
    let demanded = c.demanded_motor_state(u);
    let mut d = if c.general {
        derivatives_without_spin_up::<true>(&c, s, s.body_rate[2], u, &demanded, speed_sum)
    } else {
        derivatives_without_spin_up::<false>(&c, s, s.body_rate[2], u, &demanded, speed_sum)
    };
    d.body_rate[2] += if c.aero.speed_state {
        // The rotor speeds are the state: τ_spin = J_r Σ sᵢ ω̇ᵢ.
        p.rotor_inertia * ((d.rotor_thrust[0] + d.rotor_thrust[2]) - (d.rotor_thrust[1] + d.rotor_thrust[3]))
    } else {
        spin_up_torque(p, &s.rotor_thrust, &d.rotor_thrust)
    } / p.inertia[2];
    d
}

/// The state derivative without the spin-up reaction torque, with yaw
/// rate `r` in place of `s.body_rate[2]` (the integrator holds r̃ there,
/// module docs): the derivative of the total-momentum rate r̃.
/// `demanded` is [`demanded_thrust`] of `u` and `speed_sum`
/// [`signed_rotor_speed_sum`] of `s.rotor_thrust`, computed by the caller
/// (once per sub-step and once per evaluation: they cost square roots).
/// Inlined into the integrator's four stages: as a call, its 136-byte
/// result is copied out with `memcpy` each time. `GENERAL` is
/// [`Coefficients::general`], a type parameter so the plain path's stages
/// contain no call (which would keep their temporaries in memory).
#[inline(always)]
fn derivatives_without_spin_up<const GENERAL: bool>(
    c: &Coefficients,
    s: &State,
    r: f64,
    u: &Input,
    demanded: &[f64; 4],
    speed_sum: f64,
) -> State {
    let omega = [s.body_rate[0], s.body_rate[1], r];
    let (rotor_torque, accel) = if GENERAL {
        let (a, torque) = c.general_acceleration_and_torque(s, omega, u);
        (torque, a)
    } else {
        (wrench(&c.allocation, &s.rotor_thrust).1, c.plain_acceleration(s, u))
    };

    let [w, x, y, z] = s.attitude;
    let [wx, wy, wz] = omega;
    // q̇ = ½ q ⊗ (0, ω)
    let q_dot = [
        0.5 * (-x * wx - y * wy - z * wz),
        0.5 * (w * wx + y * wz - z * wy),
        0.5 * (w * wy + z * wx - x * wz),
        0.5 * (w * wz + x * wy - y * wx),
    ];

    let j_omega = mul(c.inertia, omega);
    // ω × (J ω + h_rotors): Coriolis and rotor gyroscopic terms; a
    // clockwise rotor (s = +1) spins about −z, h_rotors = −J_r Σ sᵢ Ωᵢ e_z.
    let h = add(j_omega, [0.0, 0.0, -c.rotor_inertia * speed_sum]);
    let gyroscopic = cross(omega, h);
    let damping = mul(c.rotational_damping, omega);
    let torque = sub(sub(add(rotor_torque, u.torque_disturbance), damping), gyroscopic);
    let omega_dot = mul(torque, c.inverse_inertia);

    let thrust_dot: [f64; 4] = std::array::from_fn(|i| (demanded[i] - s.rotor_thrust[i]) * c.inverse_time_constant);

    State { position: s.velocity, velocity: accel, attitude: q_dot, body_rate: omega_dot, rotor_thrust: thrust_dot }
}

/// World-frame acceleration of the state (for the accelerometer).
pub fn acceleration(p: &Params, s: &State, u: &Input) -> Vec3 {
    Coefficients::new(p).acceleration(s, u)
}

/// World-frame acceleration of the state with precomputed coefficients
/// (once per communication point, for the accelerometer).
pub fn acceleration_with(c: &Coefficients, s: &State, u: &Input) -> Vec3 {
    c.acceleration(s, u)
}

/// [`acceleration_with`] for a caller that holds `r = rotation(s.attitude)`: the plain path
/// takes body z from it instead of computing the same column again (the same bits).
pub fn acceleration_with_rotation(c: &Coefficients, r: &airframe::math::Mat3, s: &State, u: &Input) -> Vec3 {
    if c.general {
        return c.acceleration(s, u);
    }
    c.plain_acceleration_along([r[0][2], r[1][2], r[2][2]], s, u)
}

/// The derivative of a state `y` whose `body_rate[2]` holds the total yaw
/// momentum rate `r̃ = r − (J_r/J_z) Σ sᵢ Ωᵢ` instead of r (module docs):
/// the ODE [`rk4_step`] integrates, and the Model Exchange right-hand side
/// (finite for every T ≥ 0). `demanded` is [`demanded_thrust`] of `u`.
pub fn momentum_form_derivatives(p: &Params, y: &State, u: &Input, demanded: &[f64; 4]) -> State {
    momentum_form_derivatives_with(&Coefficients::new(p), y, u, demanded)
}

/// [`momentum_form_derivatives`] with the coefficients derived once.
#[inline(always)]
pub fn momentum_form_derivatives_with(c: &Coefficients, y: &State, u: &Input, demanded: &[f64; 4]) -> State {
    if c.general { momentum_form::<true>(c, y, u, demanded) } else { momentum_form::<false>(c, y, u, demanded) }
}

#[inline(always)]
fn momentum_form<const GENERAL: bool>(c: &Coefficients, y: &State, u: &Input, demanded: &[f64; 4]) -> State {
    let speed_sum = c.speed_sum_on::<GENERAL>(&y.rotor_thrust);
    let r = y.body_rate[2] + c.offset_per_speed * speed_sum;
    derivatives_without_spin_up::<GENERAL>(c, y, r, u, demanded, speed_sum)
}

/// One classical Runge–Kutta step of length `h`; renormalizes the
/// quaternion and keeps thrusts within [0, T_max] (motor saturation).
///
/// The yaw rate is integrated as the total-momentum rate `r̃ = r −
/// (J_r/J_z) Σ sᵢ Ωᵢ` (module docs), so the spin-up reaction torque enters
/// as the exact momentum exchange and stays finite at T = 0. With
/// `rotor_inertia = 0` this is the plain RK4 step of [`derivatives`].
pub fn rk4_step(p: &Params, s: &State, u: &Input, h: f64) -> State {
    rk4_step_with(&Coefficients::new(p), s, u, h)
}

/// [`rk4_step`] with the coefficients derived once, in place (a returned
/// `State` is copied with `memcpy` into the caller's).
pub fn rk4_advance(c: &Coefficients, s: &mut State, u: &Input, h: f64) {
    if c.general {
        return rk4_advance_general(c, s, u, h);
    }
    *s = rk4_stages::<false>(c, s, u, h);
}

/// [`rk4_advance`] with the aerodynamic terms or the rotor-speed state on (out of line, so
/// the plain path is the step it was).
#[inline(never)]
fn rk4_advance_general(c: &Coefficients, s: &mut State, u: &Input, h: f64) {
    *s = rk4_stages::<true>(c, s, u, h);
}

/// [`rk4_step`] with the coefficients derived once.
#[inline(always)]
pub fn rk4_step_with(c: &Coefficients, s: &State, u: &Input, h: f64) -> State {
    if c.general {
        return rk4_step_general(c, s, u, h);
    }
    rk4_stages::<false>(c, s, u, h)
}

/// [`rk4_step_with`] with the aerodynamic terms or the rotor-speed state on (out of line).
#[inline(never)]
fn rk4_step_general(c: &Coefficients, s: &State, u: &Input, h: f64) -> State {
    rk4_stages::<true>(c, s, u, h)
}

#[inline(always)]
fn rk4_stages<const GENERAL: bool>(c: &Coefficients, s: &State, u: &Input, h: f64) -> State {
    // The input is held over the sub-step: its demand once.
    let demanded = c.demanded_motor_state(u);
    // State with r̃ in place of r → derivative of that state.
    let f = |y: &State| momentum_form::<GENERAL>(c, y, u, &demanded);
    // The first stage is at `s` itself: its rotor speeds give the offset,
    // and its yaw rate is r.
    let speed_sum = c.speed_sum_on::<GENERAL>(&s.rotor_thrust);
    let mut y = *s;
    y.body_rate[2] -= c.offset_per_speed * speed_sum;
    let k1 = derivatives_without_spin_up::<GENERAL>(c, &y, s.body_rate[2], u, &demanded, speed_sum);
    let k2 = f(&y.add_scaled(&k1, 0.5 * h));
    let k3 = f(&y.add_scaled(&k2, 0.5 * h));
    let k4 = f(&y.add_scaled(&k3, h));
    let mut next = y.add_scaled(&k1.add_scaled(&k2.add_scaled(&k3, 1.0), 2.0).add_scaled(&k4, 1.0), h / 6.0);
    next.normalize_attitude();
    for t in &mut next.rotor_thrust {
        *t = t.clamp(0.0, c.max_motor_state);
    }
    next.body_rate[2] += c.offset_per_speed * c.speed_sum_on::<GENERAL>(&next.rotor_thrust);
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
    // Rotor and induced drag: linear in the hub airspeed with gain kᵢ ωᵢ ≤ k Ω_max per rotor,
    // on the translation (4 k Ω_max / m) and, through the hubs' rotation, on the body rates
    // (at most 4 k Ω_max l² / J). The quadratic parasitic drag's rate 2 c_D |v| / m is not
    // bounded here (its declared range keeps it slow at the speeds the plant reaches).
    let k = p.rotor_drag_coefficient.max(p.induced_drag_coefficient);
    if k > 0.0 && p.max_rotor_speed > 0.0 {
        let gain = 4.0 * k * p.max_rotor_speed;
        fastest = fastest.min(p.mass / gain);
        let j = p.inertia.iter().copied().fold(f64::INFINITY, f64::min);
        fastest = fastest.min(j / (gain * p.arm_length * p.arm_length));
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
