//! Feasibility oracle (issue 27, part 1): for an airframe ([`airframe::Params`]) and a rotor-effectiveness
//! vector `e ∈ [0, 1]⁴` (rotor i gives thrust in `[0, eᵢ T_max]`, as the plant's `rotor_effectiveness`),
//! does a steady flight state exist that holds altitude, and with what thrust margin?
//!
//! # The model (the plant's, `fmu-plant/src/physics.rs`)
//!
//! Body frame x forward, y left, z up; thrust along body z. At a steady state the body rates
//! `ω = [p, q, r]` are constant in the body frame, so the Euler equation of the plant,
//!
//! ```text
//! J ω̇ = τ(T) − D ω − ω × (J ω + h e_z),   h = −J_r Σ sᵢ Ωᵢ,   Ωᵢ = Ω_max √(Tᵢ / T_max)
//! ```
//!
//! (`τ(T)`: rows 2–4 of [`airframe::Layout::allocation`], arm × thrust plus the reaction torque `k sᵢ Tᵢ`
//! about z; `sᵢ` = [`airframe::SPIN`]; `h` is the rotors' angular momentum along body z with the plant's sign:
//! a clockwise rotor, s = +1, spins about −z; J = diag(J_x, J_y, J_z), D = diag(D_x, D_y, D_z)), becomes
//!
//! ```text
//! x:  D_x p + ((J_z − J_y) r + h) q = τ_x
//! y:  D_y q − ((J_z − J_x) r + h) p = τ_y
//! z:  D_z r + (J_y − J_x) p q       = τ_z
//! ```
//!
//! The spin-up reaction torque `J_r Σ sᵢ Ω̇ᵢ` vanishes (constant thrusts). A body rotating at a constant
//! body-frame ω rotates about the fixed axis ω itself (ω is unchanged by a rotation about ω), so ω is
//! constant in the world too; for the centre of mass to stay (on average) in one place that axis must be
//! vertical (Mueller & D'Andrea, IJRR 2016, abstract: "the vehicle's angular velocity is then shown to be
//! either zero or parallel to gravity"). The thrust's vertical component then carries the weight:
//!
//! ```text
//! vertical:  (Σ Tᵢ) |r| / |ω| = m g        (|r|/|ω| = cos tilt; tilt = 0 for ω = 0)
//! ```
//!
//! `ω = 0` or `ω ∥ z_b` (any r, with `D_z r = τ_z`) is **static hover**: tilt 0, `ω × (Jω + h e_z) = 0`
//! exactly (principal axes), so τ_x = τ_y = 0 and Σ T = m g. Otherwise it is **relaxed hover** (Mueller &
//! D'Andrea, ICRA 2014 and IJRR 2016): the body spins about the world vertical with its thrust axis tilted by
//! `tilt` from it. The equations above are derived here from the plant's equations (first principles); the
//! papers' own equations could not be consulted (only the IJRR abstract was found), so no equation numbers
//! are cited.
//!
//! What is neglected:
//! * **The circle.** In relaxed hover the thrust's horizontal part, `ΣT sin(tilt)`, turns with the body
//!   at |ω| and drives the centre of mass round a horizontal circle. Without drag its radius is
//!   `ΣT sin(tilt) / (m |ω|²)` (centripetal balance); with the plant's linear translational drag `D_t`
//!   (equal on x and y) the steady orbit of `m ẍ = F e^{i|ω|t} − D_t ẋ` is a circle of radius
//!   `ΣT sin(tilt) / (|ω| √((m|ω|)² + D_t²))`, slightly smaller, with the thrust leading the position by
//!   a little less than 180°. About 2 cm for a single loss on PAPER_002 (6.5 N at 13 rad/s). It does not change
//!   the vertical balance or the attitude equations, so the oracle ignores it; vertical drag is zero at a
//!   constant altitude. (The plant's drag is on world axes; unequal D_t,x and D_t,y would make an ellipse.)
//! * Wind, disturbances, sensor noise, the rotor lag (the oracle is about equilibria, not about reaching
//!   them), the ground, and the controller's ability to stabilise the equilibrium (controllability).
//! * The thrust curve's shape: it maps [0, 1] onto [0, T_max] monotonically, so it does not change the
//!   set of reachable thrusts; only `T_max` and `e` do.
//!
//! # The method
//!
//! Unknowns: the thrusts of the rotors still in use (`eᵢ > 0`; a lost rotor has `Tᵢ = 0`) and ω; four
//! equations. Given the thrusts, `h` is known, and the three Euler equations fix ω: with J_x = J_y the z
//! equation gives `r = τ_z / D_z` and then (p, q) solve a 2×2 linear system; with J_x ≠ J_y, (p, q) are
//! linear in r for given r and the z equation is a scalar equation in r, whose roots are found by a scan of
//! `|r| ≤` [`MAX_SPIN_RATE`] and bisection ([`steady_rates`]). Write the thrusts as `T = S d`, S = Σ T, d on
//! the simplex of the rotors in use. For a fixed direction d the headroom of every rotor falls as S grows, so
//! the best steady state along d is the **smallest root** `S ≥ m g` of `S cos tilt(S d) − m g = 0` (a scan
//! of S and bisection). The margin is then maximised over d: a deterministic grid over the simplex, then
//! Nelder–Mead (with restarts) from the best grid points. No randomness.
//!
//! The **margin** is `min over the rotors in use (eᵢ > 0) of (eᵢ T_max − Tᵢ) / T_max` — the upper headroom.
//! The lower bound `Tᵢ ≥ 0` is kept exactly by the parametrisation; a rotor that is not lost but sits at 0
//! is reported in [`Verdict::binding`] as a binding lower bound. The upper limits are not imposed during the
//! search: the best steady state *with the upper limits lifted* is found, and the case is feasible iff its
//! margin is ≥ 0. So an infeasible verdict still tells how far it is (a negative margin: the shortfall) and
//! what it would take.
//!
//! # Results on PAPER_002 (tests/oracle.rs; T_max = 9.5 N, m g = 17.42 N)
//!
//! | rotor effectiveness | feasible | mode | thrusts (N) | ω (rad/s) | tilt (rad) | margin |
//! | --- | --- | --- | --- | --- | --- | --- |
//! | healthy | yes | four, static | 4.356 each | 0 | 0 | 0.5415 |
//! | rotor 1 lost | yes | three, relaxed | 0, 7.312, 3.957, 7.312 | 4.52, 0.09, −12.19 | 0.355 | 0.2303 |
//! | rotors 1, 3 lost | yes | two opposite, static spin | 0, 8.711, 0, 8.711 | 0, 0, −19.91 | 0 | 0.0830 |
//! | rotors 1, 2 lost | no (needs T_max ≥ 18.46 N) | — | — | — | — | −0.96 |
//! | rotor 2 at 50 %, rotor 4 lost | yes | three, relaxed | 7.499, 2.749, 7.499, 0 | −0.04, −2.72, 14.00 | 0.192 | 0.2106 |
//! | rotor 3 at 50 %, rotor 4 lost | no | — | — | — | — | −0.064 |
//! | rotor 1 at 80 %, rotor 4 lost | yes | three, relaxed | 6.446, 3.942, 8.346, 0 | −2.21, −4.38, 12.40 | 0.376 | 0.1215 |
//!
//! A single complete loss stays feasible down to T_max = 7.34 N (7.13 N without rotor inertia).
//! Reaching that hover from hover on four rotors is another matter: the spin has to build first,
//! and [`transient`] bounds the altitude lost on the way (the 1 m band needs T_max ≥ 8.35 N).
//! [`transient_loss_bound_from`] generalizes the bound to any effectiveness after a fault (partial
//! rotors, complete losses) from any level flight (thrusts and spin), and [`double_fault_transient`]
//! applies it to a second fault from the most favourable steady state of the first.
//!
//! What the search cannot guarantee: roots of the S scan closer together than the scan step can be missed,
//! and the global optimum over d is found by grid plus local search (not proven global). The tests check
//! cases against hand derivations.
#![forbid(unsafe_code)]

use airframe::{Params, SPIN, Vec3};
use serde::Serialize;

pub mod transient;
pub use transient::{
    DoubleFaultOptions, DoubleFaultTransient, FaultStart, StartKind, TransientBound, TransientOptions,
    double_fault_transient, greedy_transient_loss, lift_at_spin_bound, lift_at_spin_bound_with, spin_bound,
    steady_states, transient_loss_bound, transient_loss_bound_from, transient_thrust_limit,
};

/// Bound on |r| (rad/s) of the scan for the yaw rate when J_x ≠ J_y (with J_x = J_y no scan is needed).
pub const MAX_SPIN_RATE: f64 = 200.0;

/// Thrust (as a fraction of `T_max`) above which a rotor counts as used by a solution.
pub const IN_USE: f64 = 1e-6;

/// The rotors the best steady state uses (`Tᵢ > IN_USE · T_max`). Opposite pairs are rotors 1–3 and 2–4 in
/// both layouts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Mode {
    FourRotors,
    ThreeRotors,
    TwoOpposite,
    TwoAdjacent,
    OneRotor,
    None,
}

/// The oracle's answer. Thrusts, headroom and rates describe the best steady state found with the rotors'
/// upper limits lifted; `feasible` says whether it respects them (margin ≥ 0).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Verdict {
    /// A steady state exists within `0 ≤ Tᵢ ≤ eᵢ T_max`.
    pub feasible: bool,
    /// The rotors the best steady state uses.
    pub mode: Mode,
    /// Tilt 0: thrust axis vertical (ω = 0 or a pure spin about body z).
    pub static_hover: bool,
    /// Rotor thrusts (N), rotors 1..4.
    pub thrusts: [f64; 4],
    /// `eᵢ T_max − Tᵢ` (N); negative where a rotor would have to exceed its limit. 0 for a lost rotor.
    pub headroom: [f64; 4],
    /// `min over rotors in use of headroomᵢ / T_max` (≥ 0 iff feasible); −∞ if no steady state was found
    /// even with the limits lifted (serialises as null).
    pub margin: f64,
    /// Body rates ω = [p, q, r] (rad/s).
    pub body_rate: Vec3,
    /// |ω| (rad/s).
    pub spin_rate: f64,
    /// Angle between body z and the (vertical) spin axis (rad); 0 in static hover.
    pub tilt: f64,
    /// Σ Tᵢ (N).
    pub total_thrust: f64,
    /// What limits the margin (or why it is infeasible).
    pub binding: String,
    /// [`residual`] of the solution (vertical force in N, then the three torques in N m).
    pub residual: [f64; 4],
}

/// Search settings. The defaults are what the tests use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Grid divisions of the thrust-direction simplex, by the number of rotors in use (index 0: one rotor …
    /// index 3: four rotors).
    pub grid: [usize; 4],
    /// Steps of the scan for the smallest total thrust along a direction.
    pub scan_steps: usize,
    /// Largest total thrust searched, in multiples of m g.
    pub total_thrust_cap: f64,
    /// Local searches, from the best distinct grid points.
    pub starts: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options { grid: [1, 1000, 60, 20], scan_steps: 200, total_thrust_cap: 10.0, starts: 3 }
    }
}

fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn norm(a: Vec3) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// Rotor torque τ(T) on the body (N m): the plant's allocation (arm × thrust, reaction `k sᵢ Tᵢ` about z).
pub fn rotor_torque(p: &Params, t: &[f64; 4]) -> Vec3 {
    let b = p.layout.allocation(p.arm_length, p.yaw_moment_coefficient);
    std::array::from_fn(|k| (0..4).map(|i| b[k + 1][i] * t[i]).sum())
}

/// The rotors' angular momentum along body z, `h = −J_r Σ sᵢ Ωᵢ` with `Ωᵢ = Ω_max √(Tᵢ/T_max)` (the plant's
/// `h_rotors`; a clockwise rotor spins about −z).
pub fn rotor_momentum(p: &Params, t: &[f64; 4]) -> f64 {
    if p.rotor_inertia == 0.0 {
        return 0.0;
    }
    let speed: f64 = (0..4).map(|i| SPIN[i] * p.max_rotor_speed * (t[i].max(0.0) / p.max_rotor_thrust).sqrt()).sum();
    -p.rotor_inertia * speed
}

/// `|r| / |ω|`, the cosine of the tilt between body z and the spin axis (1 for ω = 0).
pub fn cos_tilt(omega: Vec3) -> f64 {
    let n = norm(omega);
    if n == 0.0 { 1.0 } else { omega[2].abs() / n }
}

/// The four steady-state equations at thrusts `t` and body rates `omega`, evaluated from scratch:
/// `[ΣT cos tilt − m g, τ − D ω − ω × (J ω + h e_z)]` (N, then N m). All zero at a steady hover.
pub fn residual(p: &Params, t: &[f64; 4], omega: Vec3) -> [f64; 4] {
    let tau = rotor_torque(p, t);
    let h = rotor_momentum(p, t);
    let j = p.inertia;
    let ang = [j[0] * omega[0], j[1] * omega[1], j[2] * omega[2] + h];
    let gyro = cross(omega, ang);
    let d = p.rotational_damping;
    let total: f64 = t.iter().sum();
    [
        total * cos_tilt(omega) - p.mass * p.gravity,
        tau[0] - d[0] * omega[0] - gyro[0],
        tau[1] - d[1] * omega[1] - gyro[1],
        tau[2] - d[2] * omega[2] - gyro[2],
    ]
}

/// (p, q) from the x and y equations for a given r; `None` if the 2×2 system is singular.
fn roll_pitch_rates(p: &Params, tau: Vec3, h: f64, r: f64) -> Option<(f64, f64)> {
    let [jx, jy, jz] = p.inertia;
    let [dx, dy, _] = p.rotational_damping;
    let c1 = (jz - jy) * r + h;
    let c2 = (jz - jx) * r + h;
    // [dx c1; −c2 dy] [p; q] = [τx; τy]
    let det = dx * dy + c1 * c2;
    if det.abs() < 1e-300 || !det.is_finite() {
        return None;
    }
    Some(((tau[0] * dy - c1 * tau[1]) / det, (dx * tau[1] + c2 * tau[0]) / det))
}

/// Every body rate ω at which thrusts `t` are in rotational equilibrium (the three Euler equations at
/// ω̇ = 0). With J_x = J_y there is at most one; otherwise the roots with |r| ≤ [`MAX_SPIN_RATE`] found by a
/// scan (500 steps) and bisection. Requires D_z > 0 (else only τ_z = 0 with r = 0 is returned).
pub fn steady_rates(p: &Params, t: &[f64; 4]) -> Vec<Vec3> {
    let tau = rotor_torque(p, t);
    let h = rotor_momentum(p, t);
    let [jx, jy, _] = p.inertia;
    let dz = p.rotational_damping[2];
    let symmetric = (jx - jy).abs() <= 1e-12 * jx.abs().max(jy.abs());
    if symmetric || dz <= 0.0 {
        let r = if dz > 0.0 {
            tau[2] / dz
        } else if tau[2].abs() <= 1e-12 {
            0.0
        } else {
            return Vec::new();
        };
        return roll_pitch_rates(p, tau, h, r).map(|(pp, q)| vec![[pp, q, r]]).unwrap_or_default();
    }
    // z equation as a function of r: φ(r) = D_z r + (J_y − J_x) p(r) q(r) − τ_z.
    let phi = |r: f64| roll_pitch_rates(p, tau, h, r).map(|(pp, q)| dz * r + (jy - jx) * pp * q - tau[2]);
    let steps = 500;
    let mut out = Vec::new();
    let mut prev: Option<(f64, f64)> = None;
    for k in 0..=steps {
        let r = -MAX_SPIN_RATE + 2.0 * MAX_SPIN_RATE * k as f64 / steps as f64;
        let Some(f) = phi(r) else {
            prev = None;
            continue;
        };
        if f == 0.0 {
            out.push(r);
        } else if let Some((r0, f0)) = prev
            && f0 != 0.0
            && f0.signum() != f.signum()
        {
            let (mut a, mut b, mut fa) = (r0, r, f0);
            for _ in 0..100 {
                let m = 0.5 * (a + b);
                let Some(fm) = phi(m) else { break };
                if fm == 0.0 {
                    a = m;
                    b = m;
                    break;
                }
                if fm.signum() == fa.signum() {
                    a = m;
                    fa = fm;
                } else {
                    b = m;
                }
                if b - a <= 1e-15 * (1.0 + a.abs()) {
                    break;
                }
            }
            let m = 0.5 * (a + b);
            // A sign change across a pole of φ (singular 2×2) is not a root.
            if phi(m).is_some_and(|f| f.abs() <= 1e-9 * (1.0 + tau[2].abs())) {
                out.push(m);
            }
        }
        prev = Some((r, f));
    }
    out.into_iter().filter_map(|r| roll_pitch_rates(p, tau, h, r).map(|(pp, q)| [pp, q, r])).collect()
}

/// The equilibrium rate with the largest cos tilt at thrusts `t` (the one that lifts most), and that cosine.
/// With J_x ≠ J_y, first the root of the z equation reached by a secant iteration from the J_x = J_y
/// estimate `r = τ_z / D_z` (cheap, and continuous in the thrusts); if that fails, the scan of
/// [`steady_rates`].
fn best_rates(p: &Params, t: &[f64; 4]) -> Option<(Vec3, f64)> {
    let [jx, jy, _] = p.inertia;
    let dz = p.rotational_damping[2];
    if (jx - jy).abs() > 1e-12 * jx.abs().max(jy.abs()) && dz > 0.0 {
        let tau = rotor_torque(p, t);
        let h = rotor_momentum(p, t);
        let phi = |r: f64| roll_pitch_rates(p, tau, h, r).map(|(pp, q)| dz * r + (jy - jx) * pp * q - tau[2]);
        let mut r0 = tau[2] / dz;
        let mut r1 = r0 * (1.0 + 1e-3) + 1e-3;
        if let (Some(mut f0), Some(mut f1)) = (phi(r0), phi(r1)) {
            for _ in 0..60 {
                if f1.abs() <= 1e-13 * (1.0 + tau[2].abs()) {
                    if r1.abs() <= MAX_SPIN_RATE
                        && let Some((pp, q)) = roll_pitch_rates(p, tau, h, r1)
                    {
                        let w = [pp, q, r1];
                        return Some((w, cos_tilt(w)));
                    }
                    break;
                }
                if f1 == f0 {
                    break;
                }
                let r2 = r1 - f1 * (r1 - r0) / (f1 - f0);
                let Some(f2) = phi(r2) else { break };
                (r0, f0, r1, f1) = (r1, f1, r2, f2);
            }
        }
    }
    steady_rates(p, t).into_iter().map(|w| (w, cos_tilt(w))).max_by(|a, b| a.1.total_cmp(&b.1))
}

/// One candidate steady state.
#[derive(Clone, Copy, Debug)]
struct Candidate {
    thrusts: [f64; 4],
    omega: Vec3,
    margin: f64,
}

struct Problem<'a> {
    p: &'a Params,
    e: [f64; 4],
    /// Rotors in use (eᵢ > 0), indices into 0..4.
    used: Vec<usize>,
    weight: f64,
    opts: Options,
}

impl Problem<'_> {
    fn thrusts(&self, d: &[f64], s: f64) -> [f64; 4] {
        let mut t = [0.0; 4];
        for (k, &i) in self.used.iter().enumerate() {
            t[i] = s * d[k];
        }
        t
    }

    fn margin(&self, t: &[f64; 4]) -> f64 {
        let tmax = self.p.max_rotor_thrust;
        self.used.iter().map(|&i| (self.e[i] * tmax - t[i]) / tmax).fold(f64::INFINITY, f64::min)
    }

    /// `S cos tilt(S d) − m g` and the rate, at total thrust `s` along `d`.
    fn vertical(&self, d: &[f64], s: f64) -> Option<(f64, Vec3)> {
        let t = self.thrusts(d, s);
        best_rates(self.p, &t).map(|(w, c)| (s * c - self.weight, w))
    }

    /// The smallest total thrust along direction `d` (on the simplex) that holds altitude; or, if none, the
    /// largest vertical residual met in the scan (negative) as `Err`.
    /// The scan stops once the margin along `d` would fall below `floor` (it only falls as S grows).
    fn along(&self, d: &[f64], floor: f64) -> Result<Candidate, f64> {
        let mg = self.weight;
        let cap = self.opts.total_thrust_cap * mg;
        let tol = 1e-12 * mg;
        let mut best_residual = f64::NEG_INFINITY;
        let mut prev: Option<(f64, f64)> = None;
        let n = self.opts.scan_steps;
        for k in 0..=n {
            let x = k as f64 / n as f64;
            let s = mg + (cap - mg) * x * x;
            if self.margin(&self.thrusts(d, s)) < floor {
                break;
            }
            let Some((v, w)) = self.vertical(d, s) else {
                prev = None;
                continue;
            };
            best_residual = best_residual.max(v);
            if (k == 0 && v >= -tol) || v.abs() <= tol {
                let t = self.thrusts(d, s);
                return Ok(Candidate { thrusts: t, omega: w, margin: self.margin(&t) });
            }
            if let Some((s0, v0)) = prev
                && v0 < 0.0
                && v > 0.0
            {
                let (mut a, mut b) = (s0, s);
                for _ in 0..200 {
                    let m = 0.5 * (a + b);
                    match self.vertical(d, m) {
                        Some((vm, _)) if vm < 0.0 => a = m,
                        Some(_) => b = m,
                        None => break,
                    }
                    if b - a <= 4.0 * f64::EPSILON * b {
                        break;
                    }
                }
                // The end with the smaller |residual|.
                let pick = [a, b]
                    .into_iter()
                    .filter_map(|s| self.vertical(d, s).map(|(v, w)| (s, v, w)))
                    .min_by(|x, y| x.1.abs().total_cmp(&y.1.abs()));
                if let Some((s, v, w)) = pick
                    && v.abs() <= 1e-9 * mg
                {
                    let t = self.thrusts(d, s);
                    return Ok(Candidate { thrusts: t, omega: w, margin: self.margin(&t) });
                }
            }
            prev = Some((s, v));
        }
        Err(best_residual)
    }

    /// Objective for the local search over the first n−1 simplex coordinates `y` (maximised).
    fn objective(&self, y: &[f64], floor: f64) -> (f64, Option<Candidate>) {
        let mut d: Vec<f64> = y.to_vec();
        d.push(1.0 - y.iter().sum::<f64>());
        let projected = project_to_simplex(&d);
        let dist2: f64 = d.iter().zip(&projected).map(|(a, b)| (a - b) * (a - b)).sum();
        match self.along(&projected, floor) {
            Ok(c) => (c.margin - 10.0 * dist2, Some(c)),
            Err(v) => (-10.0 + v / self.weight - 10.0 * dist2, None),
        }
    }

    fn solve(&self) -> Option<Candidate> {
        let n = self.used.len();
        if n == 0 {
            return None;
        }
        let divisions = self.opts.grid[n - 1].max(1);
        // Grid over the simplex: compositions of `divisions` into n parts.
        let mut scored: Vec<(f64, Vec<f64>, Option<Candidate>)> = Vec::new();
        let mut parts = vec![0usize; n];
        let mut best_grid_margin = f64::NEG_INFINITY;
        loop {
            let used_so_far: usize = parts[..n - 1].iter().sum();
            if used_so_far <= divisions {
                parts[n - 1] = divisions - used_so_far;
                let y: Vec<f64> = parts[..n - 1].iter().map(|&k| k as f64 / divisions as f64).collect();
                // Directions whose margin would fall 0.1 below the best so far are not scanned further.
                let (f, c) = self.objective(&y, best_grid_margin - 0.1);
                if let Some(c) = c {
                    best_grid_margin = best_grid_margin.max(c.margin);
                }
                scored.push((f, y, c));
            }
            // Next composition (odometer over the first n−1 parts).
            let mut k = 0;
            loop {
                if k == n - 1 {
                    break;
                }
                parts[k] += 1;
                if parts[..n - 1].iter().sum::<usize>() <= divisions {
                    break;
                }
                parts[k] = 0;
                k += 1;
            }
            if k == n - 1 {
                break;
            }
        }
        scored.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut best: Option<(f64, Candidate)> = scored.iter().find_map(|(f, _, c)| c.map(|c| (*f, c)));
        if n >= 2 {
            let step = 1.0 / divisions as f64;
            let mut starts: Vec<&Vec<f64>> = Vec::new();
            for (_, y, _) in &scored {
                if starts.len() >= self.opts.starts {
                    break;
                }
                // Distinct starts: at least two grid steps apart.
                if starts.iter().all(|s| s.iter().zip(y).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) > 1.5 * step) {
                    starts.push(y);
                }
            }
            for y0 in starts {
                let mut f = |y: &[f64]| self.objective(y, f64::NEG_INFINITY).0;
                let (y, _) = nelder_mead(&mut f, y0, step);
                let (v, c) = self.objective(&y, f64::NEG_INFINITY);
                if let Some(c) = c
                    && best.is_none_or(|(b, _)| v > b)
                {
                    best = Some((v, c));
                }
            }
        }
        best.map(|(_, c)| c)
    }
}

/// Euclidean projection onto the simplex {d ≥ 0, Σ d = 1}.
fn project_to_simplex(d: &[f64]) -> Vec<f64> {
    if d.iter().all(|&x| x >= 0.0) {
        let s: f64 = d.iter().sum();
        if (s - 1.0).abs() < 1e-15 {
            return d.to_vec();
        }
    }
    let mut u = d.to_vec();
    u.sort_by(|a, b| b.total_cmp(a));
    let mut cumulative = 0.0;
    let mut theta = 0.0;
    for (j, &x) in u.iter().enumerate() {
        cumulative += x;
        let t = (cumulative - 1.0) / (j + 1) as f64;
        if x - t > 0.0 {
            theta = t;
        }
    }
    d.iter().map(|&x| (x - theta).max(0.0)).collect()
}

/// Nelder–Mead maximisation of `f` from `x0` with initial step `step`, restarted from the best point with a
/// shrinking step until a restart no longer improves. Deterministic.
fn nelder_mead(f: &mut impl FnMut(&[f64]) -> f64, x0: &[f64], step: f64) -> (Vec<f64>, f64) {
    let dim = x0.len();
    let mut best = x0.to_vec();
    let mut best_f = f(&best);
    let mut step = step;
    for _restart in 0..12 {
        let mut simplex: Vec<(Vec<f64>, f64)> = Vec::with_capacity(dim + 1);
        simplex.push((best.clone(), best_f));
        for k in 0..dim {
            let mut x = best.clone();
            x[k] += step;
            let v = f(&x);
            simplex.push((x, v));
        }
        for _ in 0..4000 {
            simplex.sort_by(|a, b| b.1.total_cmp(&a.1));
            let size = simplex[1..]
                .iter()
                .map(|(x, _)| x.iter().zip(&simplex[0].0).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max))
                .fold(0.0, f64::max);
            if size < 1e-14 {
                break;
            }
            let worst = simplex[dim].clone();
            let centroid: Vec<f64> =
                (0..dim).map(|k| simplex[..dim].iter().map(|(x, _)| x[k]).sum::<f64>() / dim as f64).collect();
            let along =
                |t: f64| -> Vec<f64> { (0..dim).map(|k| centroid[k] + t * (worst.0[k] - centroid[k])).collect() };
            let xr = along(-1.0);
            let fr = f(&xr);
            if fr > simplex[0].1 {
                let xe = along(-2.0);
                let fe = f(&xe);
                simplex[dim] = if fe > fr { (xe, fe) } else { (xr, fr) };
            } else if fr > simplex[dim - 1].1 {
                simplex[dim] = (xr, fr);
            } else {
                let (xc, fc) = if fr > worst.1 {
                    let x = along(-0.5);
                    let v = f(&x);
                    (x, v)
                } else {
                    let x = along(0.5);
                    let v = f(&x);
                    (x, v)
                };
                if fc > worst.1.max(fr) {
                    simplex[dim] = (xc, fc);
                } else {
                    let x0 = simplex[0].0.clone();
                    for (x, v) in simplex.iter_mut().skip(1) {
                        for k in 0..dim {
                            x[k] = x0[k] + 0.5 * (x[k] - x0[k]);
                        }
                        *v = f(x);
                    }
                }
            }
        }
        simplex.sort_by(|a, b| b.1.total_cmp(&a.1));
        let improved = simplex[0].1 > best_f;
        if simplex[0].1 >= best_f {
            best = simplex[0].0.clone();
            best_f = simplex[0].1;
        }
        if !improved && step < 1e-9 {
            break;
        }
        step *= 0.25;
    }
    (best, best_f)
}

fn mode_of(t: &[f64; 4], tmax: f64) -> Mode {
    let on: Vec<usize> = (0..4).filter(|&i| t[i] > IN_USE * tmax).collect();
    match on.len() {
        4 => Mode::FourRotors,
        3 => Mode::ThreeRotors,
        2 if on[1] - on[0] == 2 => Mode::TwoOpposite,
        2 => Mode::TwoAdjacent,
        1 => Mode::OneRotor,
        _ => Mode::None,
    }
}

/// [`verdict_with`] with the default [`Options`].
pub fn verdict(p: &Params, effectiveness: [f64; 4]) -> Verdict {
    verdict_with(p, effectiveness, &Options::default())
}

/// Whether a steady hover (static or relaxed) exists for airframe `p` with rotor effectiveness
/// `effectiveness` (clamped to [0, 1]; 0 = lost), and the one with the largest margin.
pub fn verdict_with(p: &Params, effectiveness: [f64; 4], opts: &Options) -> Verdict {
    let e = effectiveness.map(|x| if x.is_finite() { x.clamp(0.0, 1.0) } else { 0.0 });
    let used: Vec<usize> = (0..4).filter(|&i| e[i] > 0.0).collect();
    let weight = p.mass * p.gravity;
    let tmax = p.max_rotor_thrust;
    let problem = Problem { p, e, used: used.clone(), weight, opts: *opts };
    let Some(c) = problem.solve() else {
        let binding = if used.is_empty() {
            "every rotor lost".to_string()
        } else {
            format!(
                "no thrust direction balances the torques (no steady state up to {} m g total thrust, even without rotor limits)",
                opts.total_thrust_cap
            )
        };
        return Verdict {
            feasible: false,
            mode: Mode::None,
            static_hover: false,
            thrusts: [0.0; 4],
            headroom: std::array::from_fn(|i| e[i] * tmax),
            margin: f64::NEG_INFINITY,
            body_rate: [0.0; 3],
            spin_rate: 0.0,
            tilt: 0.0,
            total_thrust: 0.0,
            binding,
            residual: [0.0; 4],
        };
    };
    let t = c.thrusts;
    let headroom: [f64; 4] = std::array::from_fn(|i| if e[i] > 0.0 { e[i] * tmax - t[i] } else { 0.0 });
    let feasible = c.margin >= 0.0;
    let tilt = cos_tilt(c.omega).clamp(-1.0, 1.0).acos();
    let tol = 1e-6 * tmax;
    let binding = if feasible {
        let limiting: Vec<String> = used
            .iter()
            .filter(|&&i| headroom[i] <= c.margin * tmax + tol)
            .map(|&i| format!("rotor {}", i + 1))
            .collect();
        let mut text = if c.margin * tmax <= tol {
            format!("{} at its maximum thrust", limiting.join(" and "))
        } else {
            format!("{}: least headroom, {:.4} N below e·T_max", limiting.join(" and "), c.margin * tmax)
        };
        let at_zero: Vec<String> =
            used.iter().filter(|&&i| t[i] <= IN_USE * tmax).map(|&i| format!("rotor {}", i + 1)).collect();
        if !at_zero.is_empty() {
            text.push_str(&format!("; {} at zero thrust (lower bound, not lost)", at_zero.join(" and ")));
        }
        text
    } else if used.iter().map(|&i| e[i] * tmax).sum::<f64>() < weight {
        format!(
            "total available thrust {:.4} N below the weight {:.4} N",
            used.iter().map(|&i| e[i] * tmax).sum::<f64>(),
            weight
        )
    } else {
        let over: Vec<String> = used
            .iter()
            .filter(|&&i| headroom[i] < 0.0)
            .map(|&i| format!("rotor {} would need {:.4} N > {:.4} N", i + 1, t[i], e[i] * tmax))
            .collect();
        format!("no steady state within the rotor limits: the best {}", over.join(", "))
    };
    Verdict {
        feasible,
        mode: mode_of(&t, tmax),
        static_hover: tilt <= 1e-9,
        thrusts: t,
        headroom,
        margin: c.margin,
        body_rate: c.omega,
        spin_rate: norm(c.omega),
        tilt,
        total_thrust: t.iter().sum(),
        binding,
        residual: residual(p, &t, c.omega),
    }
}

/// The most vertical lift (N) a steady state gives within the rotor limits, `max Σ Tᵢ cos tilt` over
/// thrusts `Tᵢ ∈ [0, eᵢ T_max]` on a grid of `levels + 1` values per rotor in use and every steady body
/// rate [`steady_rates`] gives for them. With no steady hover (a negative margin) this is what a law
/// can hold at best in a steady descent: the rest of the weight goes into the translational drag,
/// [`steady_sink`]. A grid, so a lower bound on the true maximum (finer with `levels`).
pub fn most_steady_lift(p: &Params, e: [f64; 4], levels: usize) -> f64 {
    most_lift_on_grid(p, e, levels, |t, sum| {
        steady_rates(p, t).into_iter().fold(0.0, |best: f64, w| best.max(sum * cos_tilt(w)))
    })
}

/// The grid of [`most_steady_lift`] and [`most_lift_at_spin`]: thrusts `Tᵢ ∈ [0, eᵢ T_max]` on
/// `levels + 1` values per rotor in use (a rotor with `eᵢ = 0` only at 0), and the best of
/// `lift(T, ΣT)` over them; a thrust set whose sum cannot beat the best so far is skipped (the
/// vertical lift is at most the sum).
fn most_lift_on_grid(p: &Params, e: [f64; 4], levels: usize, lift: impl Fn(&[f64; 4], f64) -> f64) -> f64 {
    let e = e.map(|x| if x.is_finite() { x.clamp(0.0, 1.0) } else { 0.0 });
    let n = levels.max(1);
    let top = |i: usize| if e[i] > 0.0 { n } else { 0 };
    let mut best: f64 = 0.0;
    for i0 in 0..=top(0) {
        for i1 in 0..=top(1) {
            for i2 in 0..=top(2) {
                for i3 in 0..=top(3) {
                    let idx = [i0, i1, i2, i3];
                    let t: [f64; 4] = std::array::from_fn(|k| e[k] * p.max_rotor_thrust * idx[k] as f64 / n as f64);
                    let sum: f64 = t.iter().sum();
                    if sum <= best {
                        continue;
                    }
                    best = best.max(lift(&t, sum));
                }
            }
        }
    }
    best
}

/// The most vertical lift (N) the rotors give while the body spins at `r` (rad/s, body z): the same
/// grid as [`most_steady_lift`] (`levels` per rotor), but with the spin held at `r` instead of
/// set by the yaw balance `D_z r = τ_z` — the roll and pitch rates at their equilibrium for that
/// `r` (the x and y equations of the module's model), the thrust `ΣT cos tilt`. The quasi-steady
/// bound of a transient: the roll/pitch rates settle in `J_x / |c|`, c = (J_z − J_x) r + h
/// (≈ 0.1 s at 10 rad/s on PAPER_002), the spin only in `J_z / D_z` (4 s), so for a while after
/// the second of two rotor faults the spin is what the first left (a single loss spins up from 0
/// at about `k m g / J_z`, 4.9 rad/s² on PAPER_002) and, once the roll and pitch rates have
/// settled, the lift is at most this at that spin — far below [`most_steady_lift`] when the spin
/// is slow (tests/oracle.rs). A grid, as [`most_steady_lift`]; the spin-up reaction torque and the
/// rates' own transient are not in it.
pub fn most_lift_at_spin(p: &Params, e: [f64; 4], r: f64, levels: usize) -> f64 {
    most_lift_on_grid(p, e, levels, |t, sum| {
        roll_pitch_rates(p, rotor_torque(p, t), rotor_momentum(p, t), r)
            .map_or(0.0, |(pp, q)| sum * cos_tilt([pp, q, r]))
    })
}

/// The steady vertical descent (m/s, ≥ 0) that a vertical `lift` (N) leaves: the rest of the weight
/// over the translational drag on z; with [`most_steady_lift`], the slowest steady descent within the
/// rotor limits (0 when a steady hover exists). Against the plant's `crash_speed` it says whether any
/// law can touch down without a crash in a steady descent (a transient could brake only with a thrust
/// surplus, which a case without steady hover does not have).
pub fn steady_sink(p: &Params, lift: f64) -> f64 {
    ((p.mass * p.gravity - lift) / p.translational_drag[2]).max(0.0)
}

/// The smallest `max_rotor_thrust` in `[lo, hi]` (N) at which airframe `p` with effectiveness `e` has a
/// feasible steady hover, by bisection to `tol` (N); `None` if even `hi` is infeasible. Assumes feasibility
/// is monotone in `T_max` (the rotor speed at a given thrust, `Ω_max √(T/T_max)`, also changes with it).
pub fn min_max_rotor_thrust(p: &Params, e: [f64; 4], lo: f64, hi: f64, tol: f64) -> Option<f64> {
    let at = |tmax: f64| verdict(&Params { max_rotor_thrust: tmax, ..p.clone() }, e);
    let feasible = |tmax: f64| at(tmax).feasible;
    let top = at(hi);
    if !top.feasible {
        return None;
    }
    if feasible(lo) {
        return Some(lo);
    }
    let (mut a, mut b) = (lo, hi);
    // The best state at `hi` needs T_max ≥ max Tᵢ/eᵢ (exactly so without rotor inertia): bracket ±3 %
    // around it when both ends check out.
    let guess = (0..4).filter(|&i| e[i] > 0.0).map(|i| top.thrusts[i] / e[i].min(1.0)).fold(0.0, f64::max);
    let (ga, gb) = ((guess * 0.97).max(lo), (guess * 1.03).min(hi));
    if ga < gb && feasible(gb) {
        b = gb;
        if !feasible(ga) {
            a = ga;
        }
    }
    while b - a > tol {
        let m = 0.5 * (a + b);
        if feasible(m) { b = m } else { a = m }
    }
    Some(b)
}
