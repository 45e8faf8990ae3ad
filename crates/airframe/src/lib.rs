//! The airframe shared by the plant and the controllers: rotor layout and
//! numbering, the allocation matrix, the thrust curve and its inverse, and
//! the papers' airframe presets. One copy, so a controller's physical
//! assumptions default to exactly the plant's defaults.
#![forbid(unsafe_code)]

use serde::{Deserialize, Serialize};

pub mod math;

pub type Vec3 = [f64; 3];

/// Rotor arrangement. Numbering as in paper 002: motor 1 front, 2 right,
/// 3 rear, 4 left (plus); the X layout turns that cross 45° clockwise seen
/// from above (1 front-right, 2 rear-right, 3 rear-left, 4 front-left).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Layout {
    Plus,
    X,
}

/// Spin sign of each rotor: +1 clockwise seen from above (motors 1 and 3),
/// −1 counter-clockwise (2 and 4). A clockwise rotor's drag torque turns the
/// body counter-clockwise, i.e. about +z.
pub const SPIN: [f64; 4] = [1.0, -1.0, 1.0, -1.0];

/// The FMI code of a layout (`rotor_layout`): 1 plus, 2 X; any other code reads as plus (the
/// parameters' range admits only 1 and 2).
impl From<i32> for Layout {
    fn from(code: i32) -> Self {
        Layout::from_code(code).unwrap_or(Layout::Plus)
    }
}

impl From<Layout> for i32 {
    fn from(layout: Layout) -> i32 {
        match layout {
            Layout::Plus => 1,
            Layout::X => 2,
        }
    }
}

impl Layout {
    pub fn from_code(code: i32) -> Option<Self> {
        match code {
            1 => Some(Layout::Plus),
            2 => Some(Layout::X),
            _ => None,
        }
    }

    /// Rotor positions in the body x-y plane for arm length `l`. Written as
    /// exact unit vectors (not cos/sin of 90°, which is 6e-17, not 0) so a
    /// symmetric hover produces exactly zero torque.
    pub fn rotor_positions(self, l: f64) -> [[f64; 2]; 4] {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        // Plus: front, right, rear, left (y is left). X: the cross turned
        // 45° clockwise seen from above.
        let unit = match self {
            Layout::Plus => [[1.0, 0.0], [0.0, -1.0], [-1.0, 0.0], [0.0, 1.0]],
            Layout::X => [[h, -h], [-h, -h], [-h, h], [h, h]],
        };
        unit.map(|[x, y]| [l * x, l * y])
    }

    /// Allocation matrix: `[ΣT, τx, τy, τz]ᵀ = B T`, with
    /// `τ = r × [0 0 T] = [y T, −x T, 0]` plus the reaction torque
    /// `k sᵢ Tᵢ` about z.
    pub fn allocation(self, arm_length: f64, yaw_moment_coefficient: f64) -> [[f64; 4]; 4] {
        let r = self.rotor_positions(arm_length);
        let mut b = [[0.0; 4]; 4];
        for i in 0..4 {
            b[0][i] = 1.0;
            b[1][i] = r[i][1];
            b[2][i] = -r[i][0];
            b[3][i] = yaw_moment_coefficient * SPIN[i];
        }
        b
    }
}

/// Physical parameters of the airframe and environment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, fmi2_cs::VariableGroup)]
pub struct Params {
    /// 1 = plus (1 front, 2 right, 3 rear, 4 left), 2 = X (the plus cross turned 45 deg clockwise: 1 front-right, 2 rear-right, 3 rear-left, 4 front-left)
    #[fmi(name = "rotor_layout", integer, start = 1, range = (1.0, 2.0))]
    pub layout: Layout,
    /// Flying mass
    #[fmi(start = PAPER_002.mass, unit = "kg", range = (1e-3, 1e4))]
    pub mass: f64,
    /// Gravitational acceleration (acts along world -z)
    #[fmi(start = PAPER_002.gravity, unit = "m/s2", range = (0.0, 100.0))]
    pub gravity: f64,
    /// Principal moments of inertia Jx, Jy, Jz (body axes)
    #[fmi(start = PAPER_002.inertia, unit = "kg.m2", range = (1e-6, 1e4))]
    pub inertia: [f64; 3],
    /// Distance from the centre to each rotor axis
    #[fmi(start = PAPER_002.arm_length, unit = "m", range = (1e-3, 100.0))]
    pub arm_length: f64,
    /// Thrust of one rotor at motor_cmd = 1 (saturation)
    #[fmi(start = PAPER_002.max_rotor_thrust, unit = "N", range = (1e-3, 1e3))]
    pub max_rotor_thrust: f64,
    /// Motor lag time constant 1/w (paper 000 eq. 2)
    #[fmi(start = PAPER_002.rotor_time_constant, unit = "s", range = (1e-4, 10.0))]
    pub rotor_time_constant: f64,
    /// Thrust curve shape a: thrust = max_rotor_thrust*((1-a)*cmd + a*cmd^2); 0 linear (paper 000), 1 quadratic
    #[fmi(start = PAPER_002.thrust_curve_quadratic, range = (0.0, 1.0))]
    pub thrust_curve_quadratic: f64,
    /// Rotor reaction torque per newton of thrust; a clockwise rotor pushes the body counter-clockwise (+z)
    #[fmi(start = PAPER_002.yaw_moment_coefficient, unit = "m", range = (0.0, 10.0))]
    pub yaw_moment_coefficient: f64,
    /// Linear translational drag coefficients per world axis, on the velocity relative to the wind
    #[fmi(start = PAPER_002.translational_drag, unit = "N.s/m", range = (0.0, 1e4))]
    pub translational_drag: [f64; 3],
    /// Linear rotational damping per body axis. Yaw default 0.014 gives a bounded ~20 rad/s yaw spin after complete loss of one rotor (unbalanced torque ~ yaw_moment_coefficient*m*g = 0.28 N m)
    #[fmi(start = PAPER_002.rotational_damping, unit = "N.m.s/rad", range = (0.0, 1e3))]
    pub rotational_damping: [f64; 3],
    /// Moment of inertia J_r of one rotor about its axis: rotor gyroscopic torque, and the spin-up reaction torque J_r*dOmega_i/dt about body z (a clockwise rotor spinning up pushes the body +z, like its drag reaction)
    #[fmi(start = PAPER_002.rotor_inertia, unit = "kg.m2", range = (0.0, 1.0))]
    pub rotor_inertia: f64,
    /// Rotor speed at max_rotor_thrust; speed = max_rotor_speed*sqrt(thrust/max_rotor_thrust)
    #[fmi(start = PAPER_002.max_rotor_speed, unit = "rad/s", range = (0.0, 1e5))]
    pub max_rotor_speed: f64,
    /// Motor state: 1 = the rotor's thrust through the first-order lag rotor_time_constant (paper 000); 2 = the rotor's speed w through that lag, dw/dt = (w_cmd - w)/rotor_time_constant, with thrust k_T*w^2 and reaction torque k_Q*w^2 (k_T = max_rotor_thrust/max_rotor_speed^2, k_Q = yaw_moment_coefficient*k_T), w at most max_rotor_speed (needs max_rotor_speed > 0); the command w_cmd = max_rotor_speed*sqrt(l_i*thrust(motor_cmd)/max_rotor_thrust), so a rotor effectiveness l_i scales the rotor's achievable thrust (its speed by sqrt(l_i)) as with 1
    #[fmi(start = PAPER_002.rotor_model, range = (1.0, 2.0))]
    pub rotor_model: i32,
    /// Rotor radius R for the ground effect (Cheeseman and Bennett 1955): each rotor's thrust is multiplied by 1/(1 - (R/(4 z))^2), z = its hub's height above the ground plane, held at z >= R/2 (at most 4/3); 0 = no ground effect
    #[fmi(start = PAPER_002.rotor_radius, unit = "m", range = (0.0, 1.0))]
    pub rotor_radius: f64,
    /// Rotor drag (H-force) coefficient k_d: each rotor feels -k_d*w_i*v_inplane at its hub, v = body-frame velocity of the hub relative to the wind (including body_rate x r_i), w_i its rotor speed (RotorPy's rotor drag); its moment about the centre of mass follows from the hub position
    #[fmi(start = PAPER_002.rotor_drag_coefficient, unit = "kg/rad", range = (0.0, 1e-2))]
    pub rotor_drag_coefficient: f64,
    /// Induced drag (inflow) coefficient k_z: each rotor feels -k_z*w_i*v_axial along its axis (body z) at its hub, v as for rotor_drag_coefficient (RotorPy's induced inflow)
    #[fmi(start = PAPER_002.induced_drag_coefficient, unit = "kg/rad", range = (0.0, 1e-2))]
    pub induced_drag_coefficient: f64,
    /// Blade flapping coefficient k_flap: each rotor makes the moment k_flap*w_i*(v x e_z), v its hub's velocity relative to the wind as for rotor_drag_coefficient: nose up for a forward airspeed (the disc flaps back; RotorPy writes the opposite sign)
    #[fmi(start = PAPER_002.flapping_coefficient, unit = "kg.m/rad", range = (0.0, 1e-3))]
    pub flapping_coefficient: f64,
    /// Parasitic (frame) drag c_D per body axis, quadratic in the airspeed: force -|v_b|*c_D*v_b at the centre of mass, v_b the body-frame velocity relative to the wind
    #[fmi(start = PAPER_002.parasitic_drag, unit = "kg/m", range = (0.0, 10.0))]
    pub parasitic_drag: [f64; 3],
}

/// Paper 002's airframe (the default): 1.776 kg, Jx = Jy = 0.0296,
/// Jz = 0.0566 kg m², 24-inch crossed arms (≈ 0.30 m). Max thrust 9.5 N
/// per rotor gives thrust-to-weight 2.18, so two rotors can carry the
/// weight (paper 002 §II). Yaw damping: after complete loss of one rotor
/// the unbalanced yaw torque is about k m g = 0.016 × 17.4 ≈ 0.28 N m;
/// flight tests show ≈ 20 rad/s steady yaw spin, so D_ψ = 0.28/20 ≈
/// 0.014 N m s/rad. Rotor time constant 0.02 s (paper 000 leaves w open).
pub const PAPER_002: Params = Params {
    layout: Layout::Plus,
    mass: 1.776,
    gravity: 9.81,
    inertia: [0.0296, 0.0296, 0.0566],
    arm_length: 0.30,
    max_rotor_thrust: 9.5,
    rotor_time_constant: 0.02,
    thrust_curve_quadratic: 0.0,
    yaw_moment_coefficient: 0.016,
    translational_drag: [0.25, 0.25, 0.25],
    rotational_damping: [0.005, 0.005, 0.014],
    rotor_inertia: 6.0e-5,
    max_rotor_speed: 1000.0,
    rotor_model: 1,
    rotor_radius: 0.0,
    rotor_drag_coefficient: 0.0,
    induced_drag_coefficient: 0.0,
    flapping_coefficient: 0.0,
    parasitic_drag: [0.0; 3],
};

/// Paper 001's airframe: 1.2 kg; 0.01, 0.01, 0.02 kg m². The paper gives
/// no arm length, thrust or damping: 0.2 m arm, 6 N per rotor
/// (thrust-to-weight 2.04), damping scaled with the smaller inertia.
pub const PAPER_001: Params = Params {
    mass: 1.2,
    inertia: [0.01, 0.01, 0.02],
    arm_length: 0.20,
    max_rotor_thrust: 6.0,
    translational_drag: [0.2, 0.2, 0.2],
    rotational_damping: [0.003, 0.003, 0.01],
    rotor_inertia: 3.0e-5,
    ..PAPER_002
};

/// RotorPy's AscTec Hummingbird (`airframe = 3`, the aerodynamic preset): the vehicle of
/// S. Folk, J. Paulos, V. Kumar, *RotorPy: A Python-based Multirotor Simulator with
/// Aerodynamics for Education and Research* (arXiv:2306.04485, 2023), parameter file
/// `rotorpy/vehicles/hummingbird_params.py` (github.com/spencerfolk/rotorpy), used with its
/// own mass, inertia and arm (no scaling to paper 002's airframe). That file cites for its
/// values a UNM thesis (digitalrepository.unm.edu, ece_etds 1189) and IEEE 7991501; its
/// rotor coefficients cite Forster, *System Identification of the Crazyflie 2.0 Nano
/// Quadrocopter* (ETH, 2015), and it notes that k_d and k_z were taken an order of magnitude
/// smaller than identified (1e-3 was too large). Mapped to this plant's parameters:
/// `max_rotor_thrust = k_eta * rotor_speed_max^2`, `yaw_moment_coefficient = k_m / k_eta`.
pub const HUMMINGBIRD: Params = Params {
    // RotorPy's rotor_pos: rotors at d (±1/√2, ±1/√2, 0), the X layout.
    layout: Layout::X,
    // 'mass': 0.500 kg
    mass: 0.5,
    gravity: 9.81,
    // 'Ixx', 'Iyy', 'Izz': 3.65e-3, 3.68e-3, 7.03e-3 kg m² (products of inertia 0)
    inertia: [3.65e-3, 3.68e-3, 7.03e-3],
    // d = 0.17 m
    arm_length: 0.17,
    // k_eta * rotor_speed_max^2 = 5.57e-6 N/(rad/s)² × (1500 rad/s)² = 12.5325 N
    max_rotor_thrust: 5.57e-6 * 1500.0 * 1500.0,
    // 'tau_m': 0.005 s
    rotor_time_constant: 0.005,
    // RotorPy's thrust is k_eta w² with the speed as command; here the command is a thrust
    // fraction (linear), as the controllers assume by default.
    thrust_curve_quadratic: 0.0,
    // k_m / k_eta = 1.36e-7 / 5.57e-6 m (reaction torque per newton of thrust)
    yaw_moment_coefficient: 1.36e-7 / 5.57e-6,
    // RotorPy has no linear drag: the quadratic parasitic drag and the rotor drag replace it.
    translational_drag: [0.0; 3],
    // RotorPy has no rotational damping: the rotor drag of the hubs' rotation damps yaw.
    rotational_damping: [0.0; 3],
    // RotorPy neglects the rotor inertia (no gyroscopic or spin-up terms).
    rotor_inertia: 0.0,
    // 'rotor_speed_max': 1500 rad/s
    max_rotor_speed: 1500.0,
    // RotorPy integrates the rotor speeds as the motor state.
    rotor_model: 2,
    // 'rotor_radius': 0.10 m (RotorPy uses it for no ground effect; here Cheeseman-Bennett)
    rotor_radius: 0.10,
    // 'k_d': 1.19e-4 kg/rad
    rotor_drag_coefficient: 1.19e-4,
    // 'k_z': 2.32e-4 kg/rad
    induced_drag_coefficient: 2.32e-4,
    // 'k_flap': 0.0 kg m/rad (RotorPy's Hummingbird sets no flapping)
    flapping_coefficient: 0.0,
    // 'c_Dx', 'c_Dy', 'c_Dz': 0.5e-2, 0.5e-2, 1e-2 N/(m/s)²
    parasitic_drag: [0.5e-2, 0.5e-2, 1e-2],
};

impl Params {
    pub const fn hummingbird() -> Self {
        HUMMINGBIRD
    }

    /// The rotor thrust coefficient k_T = T_max / Ω_max² (N/(rad/s)²): thrust k_T Ω².
    pub fn thrust_coefficient(&self) -> f64 {
        self.max_rotor_thrust / (self.max_rotor_speed * self.max_rotor_speed)
    }

    /// The rotor reaction-torque coefficient k_Q = k T_max / Ω_max² (N m/(rad/s)²).
    pub fn torque_coefficient(&self) -> f64 {
        self.yaw_moment_coefficient * self.thrust_coefficient()
    }

    pub const fn paper_002() -> Self {
        PAPER_002
    }

    pub const fn paper_001() -> Self {
        PAPER_001
    }

    pub fn hover_thrust_per_rotor(&self) -> f64 {
        self.mass * self.gravity / 4.0
    }

    /// Rotor thrust demanded by a normalized command (before the lag).
    pub fn thrust_curve(&self, cmd: f64) -> f64 {
        thrust_curve(self.max_rotor_thrust, self.thrust_curve_quadratic, cmd)
    }

    /// The normalized command that makes `thrust` (inverse of
    /// [`Params::thrust_curve`]), clamped to [0, 1].
    pub fn command_for_thrust(&self, thrust: f64) -> f64 {
        let f = (thrust / self.max_rotor_thrust).clamp(0.0, 1.0);
        let a = self.thrust_curve_quadratic;
        if a < 1e-9 {
            return f;
        }
        // a u² + (1 − a) u − f = 0, positive root.
        let b = 1.0 - a;
        ((-b + (b * b + 4.0 * a * f).sqrt()) / (2.0 * a)).clamp(0.0, 1.0)
    }
}

/// [`Params::thrust_curve`] from the two parameters it uses, for callers
/// that keep them apart from a `Params` (the plant's integrator).
/// `#[inline]`: the plant's RK4 takes it for four rotors per step, and as a call across the
/// crate boundary it cost the call and its argument moves four times over.
#[inline]
pub fn thrust_curve(max_rotor_thrust: f64, quadratic: f64, cmd: f64) -> f64 {
    let u = cmd.clamp(0.0, 1.0);
    max_rotor_thrust * ((1.0 - quadratic) * u + quadratic * u * u)
}

/// Wraps an angle into (−π, π]: the one copy shared by the plant's yaw
/// output and the controllers' heading errors.
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let turns = (a + std::f64::consts::PI) / tau;
    // An angle already in [−π, π) has 0 turns: floor is 0 on [0, 1) (never −0 here: a + π is
    // +0 at a = −π), so skip it. Baseline x86-64 has no rounding instruction, and `floor` is a
    // call of a dozen instructions; the plant wraps its yaw output every step.
    let whole = if (0.0..1.0).contains(&turns) { 0.0 } else { turns.floor() };
    let w = a - tau * whole;
    if w <= -std::f64::consts::PI { w + tau } else { w }
}

/// Inverse of a 4×4 matrix by Gauss–Jordan elimination with partial
/// pivoting; `None` if singular (e.g. zero arm length).
pub fn invert4(m: [[f64; 4]; 4]) -> Option<[[f64; 4]; 4]> {
    let mut a = m;
    let mut inv = [[0.0; 4]; 4];
    for (i, row) in inv.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for col in 0..4 {
        let pivot = (col..4).max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))?;
        if a[pivot][col].abs() < 1e-12 {
            return None;
        }
        a.swap(col, pivot);
        inv.swap(col, pivot);
        let d = a[col][col];
        for k in 0..4 {
            a[col][k] /= d;
            inv[col][k] /= d;
        }
        for r in 0..4 {
            if r != col {
                let f = a[r][col];
                for k in 0..4 {
                    a[r][k] -= f * a[col][k];
                    inv[r][k] -= f * inv[col][k];
                }
            }
        }
    }
    Some(inv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn allocation_inverse_recovers_thrusts() {
        for layout in [Layout::Plus, Layout::X] {
            let b = layout.allocation(0.3, 0.016);
            let inv = invert4(b).unwrap();
            let t = [1.0, 2.0, 3.0, 4.5];
            let w: Vec<f64> = (0..4).map(|r| (0..4).map(|i| b[r][i] * t[i]).sum()).collect();
            for i in 0..4 {
                let back: f64 = (0..4).map(|r| inv[i][r] * w[r]).sum();
                assert!((back - t[i]).abs() < 1e-12, "{layout:?} rotor {i}: {back} vs {}", t[i]);
            }
        }
    }

    #[test]
    fn plus_layout_torques_have_the_documented_signs() {
        // Motor 1 front: lifting it pitches the nose up (negative pitch
        // torque); motor 4 left: positive roll torque; motors 1 and 3 are
        // clockwise and push the body counter-clockwise (+z).
        let b = Layout::Plus.allocation(0.3, 0.016);
        assert!((b[2][0] + 0.3).abs() < 1e-12 && b[1][0].abs() < 1e-12);
        assert!((b[1][3] - 0.3).abs() < 1e-12 && (b[1][1] + 0.3).abs() < 1e-12);
        assert!((b[2][2] - 0.3).abs() < 1e-12);
        assert_eq!(b[3].map(f64::signum), [1.0, -1.0, 1.0, -1.0]);
    }

    #[test]
    fn wrap_angle_lands_in_the_half_open_interval() {
        use std::f64::consts::PI;
        assert_eq!(wrap_angle(0.25), 0.25);
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12, "-pi maps to +pi");
        assert!((wrap_angle(PI + 0.5) - (0.5 - PI)).abs() < 1e-12);
        assert!((wrap_angle(-7.0) - (-7.0 + 2.0 * PI)).abs() < 1e-12);
    }

    #[test]
    fn wrap_angle_is_the_floor_formula_bit_for_bit() {
        // wrap_angle skips `floor` where it is 0; the formula with it, as it was, gives the same
        // bits everywhere: at the interval's ends, around them, ±0, far out, NaN.
        use std::f64::consts::{PI, TAU};
        let formula = |a: f64| {
            let w = a - TAU * ((a + PI) / TAU).floor();
            if w <= -PI { w + TAU } else { w }
        };
        let mut angles = vec![0.0, -0.0, PI, -PI, 1e-300, -1e-300, 7.0, -7.0, 1e6, -1e6, 1e300, f64::NAN];
        for edge in [PI, -PI, 3.0 * PI, -3.0 * PI] {
            let mut below = edge;
            let mut above = edge;
            for _ in 0..4 {
                below = below.next_down();
                above = above.next_up();
                angles.extend([below, above]);
            }
        }
        angles.extend((-2000..=2000).map(|k| f64::from(k) * 0.0123));
        for a in angles {
            assert_eq!(wrap_angle(a).to_bits(), formula(a).to_bits(), "{a:e}");
        }
    }

    #[test]
    fn thrust_curve_inverse() {
        for a in [0.0, 0.3, 1.0] {
            let p = Params { thrust_curve_quadratic: a, ..Params::paper_002() };
            for u in [0.0, 0.1, 0.46, 0.9, 1.0] {
                let back = p.command_for_thrust(p.thrust_curve(u));
                assert!((back - u).abs() < 1e-12, "a = {a}, u = {u}: {back}");
            }
        }
    }
}
