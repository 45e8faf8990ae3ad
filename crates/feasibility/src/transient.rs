//! A lower bound on the altitude any law must lose after the complete loss of one rotor from
//! hover (issue 27): the spin-up transient.
//!
//! # Why there is a transient
//!
//! After the loss the rotor opposite the lost one can push its arm only one way, so its torque
//! is usable only when the spin's gyroscopic coupling turns it round (relaxed hover, Mueller &
//! D'Andrea, ICRA 2014 and IJRR 2016). The spin starts from 0 and builds only at the yaw torque
//! over `J_z` (settling time `J_z / D_z`, 4.04 s on PAPER_002); until it has built, the body
//! cannot hold the opposite rotor's thrust level, and the two neighbours alone lift at most
//! `2 T_max`. Below `T_max = m g / 2` (8.71 N on PAPER_002) the vehicle sinks until the spin
//! lets the opposite rotor carry the rest. How far it sinks at best is this module's bound.
//!
//! # The reduced model and its assumptions
//!
//! The plant's Euler equation (crate docs), `J ω̇ = τ − ḣ e_z − D ω − ω × (J ω + h e_z)`, with
//! `h = −J_r Σ sᵢ Ωᵢ`, `Ωᵢ = Ω_max √(Tᵢ / T_max)` the rotors' angular momentum (the plant's
//! `τ_spin = J_r Σ sᵢ Ω̇ᵢ = −ḣ`). Hover before the fault: every rotor at `T_h = m g / 4`, ω = 0.
//!
//! 1. **The spin is bounded (exact, given `J_x = J_y`).** The z row is then
//!    `J_z ṙ = τ_z − ḣ − D_z r` (the term `(J_y − J_x) p q` vanishes). With `τ = J_z / D_z`,
//!    integrating by parts,
//!    ```text
//!    J_z r(t) = ∫₀ᵗ e^{−(t−s)/τ} g(s) ds − h(t) + h(0) e^{−t/τ},
//!    g = τ_z + h/τ = Σ sᵢ φ(Tᵢ),   φ(T) = k T − β √(T/T_max),   β = D_z J_r Ω_max / J_z,
//!    ```
//!    so with `g` and `h` at their extremes over the thrust box (the lost rotor's thrust in
//!    `[0, T_h]`, decaying as `T_h e^{−t/τ_m}` through the rotor lag `τ_m`, as the plant's
//!    `rotor_effectiveness` does), `r_min(t) ≤ r(t) ≤ r_max(t)` (each sign bounded on its own:
//!    the spin the law's neighbours drive is fast, the other way slow), `|r(t)| ≤ r̄(t)` =
//!    [`spin_bound`]. On PAPER_002 with rotor 1
//!    lost this is the spin of the neighbours at `T_max` from the instant of the loss and the
//!    opposite rotor off: `r̄(t) = r_∞ (1 − e^{−t/τ}) + (h_max / J_z) e^{−t/τ}`, plus
//!    `β² / (2 k T_max D_z)` (≈ 0.01 rad/s), `r_∞ = 2 k T_max / D_z`, `h_max = 2 J_r Ω_max` (the
//!    spin-up reaction torque turns the body by `−Δh / J_z` at once, ≈ 2.1 rad/s).
//! 2. **Quasi-steady roll and pitch (an assumption).** At the spin r the roll and pitch rates
//!    are at their equilibrium for the thrusts, `(p, q)` from the x and y rows at `ṗ = q̇ = 0`
//!    (`D p + c q = τ_x`, `D q − c p = τ_y`, `c = (J_z − J) r + h`), and the spin axis ω is held
//!    vertical (a tilted axis only lowers the average of the thrust's vertical component, by
//!    `cos`), so the lift is at most `L*(r) = max_T ΣT |r| / |ω|` over the thrust box
//!    ([`lift_at_spin_bound`]: [`crate::most_lift_at_spin`]'s grid, then a pattern search). It is what
//!    rules out the opposite rotor while the spin is slow: its torque `l T_o` then tilts the axis
//!    by `≈ l T_o / (|r| √(D² + c²))`. The rates settle in `J / √(D² + c²)` (0.1 s at 10
//!    rad/s on PAPER_002) but in `J / D` (6 s) near the spin where `c = 0` (≈ 4 rad/s): a
//!    law could store a short pulse of the opposite rotor's torque in a transient of the rates,
//!    which this bound does not credit. So it is a bound on laws that fly through quasi-steady
//!    relaxed hovers, not a proof over every thrust history.
//! 3. **The two are relaxed independently.** `L_up(t) = max_{r_min(t) ≤ r ≤ r_max(t)} L*(r)`: the spin may be
//!    at its fastest *and* the thrusts those that lift most at that spin, although the opposite
//!    rotor's thrust slows the spin-up (`+k T_o`). Optimistic for the law (a lower loss).
//! 4. **Rotor lag.** The lost rotor's decaying thrust and an equal thrust of the opposite rotor
//!    (whose torques cancel) are credited, `2 T_h e^{−t/τ_m}`; the rise of the remaining rotors
//!    through the lag is not charged (both optimistic for the law).
//! 5. **Vertical.** `m ż̇ = L_up(t) − m g − D_t,z ż` from rest (the plant's linear drag on world
//!    z; the comparison principle: a larger lift gives a larger speed at every time). The loss
//!    bound is the largest `z(0) − z(t)`.
//!
//! Neglected as in the oracle: wind, noise, the ground, the horizontal drift, sensing and the
//! law's delays (a law that is told at once and acts at once). Within the model the bound is a
//! lower bound on the altitude loss: no law that meets assumption 2 loses less.
//!
//! # Result on PAPER_002 (tests/transient.rs)
//!
//! | max_rotor_thrust | loss bound | weight carried from | at r̄ |
//! | --- | --- | --- | --- |
//! | 8.75 N | 0 (2 T_max > m g) | 0 s | — |
//! | 8.5 N | 0.248 m | 1.89 s | 8.6 rad/s |
//! | 8.25 N | 1.516 m | 2.43 s | 9.7 rad/s |
//! | 8.07 N (1.1 × 7.34 N) | 2.890 m | 2.75 s | 10.2 rad/s |
//!
//! The 1 m band needs `T_max ≥ 8.336 N` ([`transient_thrust_limit`]; 1.136 × the steady limit
//! 7.34 N), for every lost rotor: under these assumptions issue 27's 10 % target (8.07 N) is out of
//! reach with the 1 m band. The relaxation 3 gives away little: a strategy in the same model
//! ([`greedy_transient_loss`]: the most lift at the current spin, the spin following) loses
//! 0.420 m at 8.5 N, 2.313 m at 8.25 N, 4.854 m at 8.07 N and needs 8.401 N for the band, so the
//! model's own optimum needs between 8.336 and 8.401 N.
//!
//! The grid over the spin (step `spin_step`) is read rounded up (at time t the best `L*` over
//! the grid spins up to the first one beyond `r̄(t)`), so an `L*` rising with the spin is never
//! underestimated.
//!
//! # One computation ([`transient_loss_bound`] is [`transient_loss_bound_from`]'s special case)
//!
//! The single loss from hover is the general fault with `e` one rotor at 0, every rotor at
//! `T_h = m g / 4` and no spin. An earlier, separate computation of it credited each grid spin
//! only when the fast side's `|r_min(t)|` reached it (a spin of the other sign never later), so
//! less lift than assumption 3's `max_{r_min(t) ≤ r ≤ r_max(t)} L*(r)` — and on PAPER_002 `L*` is
//! larger at the slow side's spins (rotor 1 lost, 8.5 N: `L*(+5) = 17.45 N`, `L*(−5) = 17.00 N`:
//! the rotors' momentum h adds to the gyroscopic stiffness `c = (J_z − J) r + h` when r > 0). It
//! gave 0.297 m at 8.5 N, 1.589 m at 8.25 N, 2.977 m at 8.07 N and the band from 8.347 N: higher
//! than its own model allows, so not a lower bound of it. The numbers above are the general
//! function's, computed as stated (the lost rotor's thrust decaying through the lag, below).
//!
//! # The general fault ([`transient_loss_bound_from`])
//!
//! The same model after the effectiveness becomes any `e` (rotor i's thrust in `[0, eᵢ T_max]`: a
//! partial rotor `eᵢ T_max`, a complete loss 0) from any level flight: the thrusts `Tᵢ(0)` and the
//! spin `r₀` at the instant of the fault (a steady state of the previous effectiveness, so ω
//! vertical and the vertical speed 0). What changes:
//!
//! * The spin: `J_z r(t) = ∫₀ᵗ e^{−(t−s)/τ} g(s) ds − h(t) + u₀ e^{−t/τ}`, `u₀ = J_z r₀ + h(T(0))`
//!   (a range of `u₀` is taken as a range: its ends bound r). Each rotor's φ over `[0, eᵢ T_max]` in
//!   g; a rotor whose limit fell below its thrust keeps the excess `xᵢ = Tᵢ(0) − eᵢ T_max` only
//!   through the lag, `xᵢ e^{−t/τ_m}`, and adds to the integral at most `k xᵢ τ_m` (and at least
//!   `−2 τ_m β √(xᵢ/T_max)`): `φ(c + y) ≤ φ(c) + k y`, `φ ≥ min_{[0,c]} φ − β √(y/T_max)` on
//!   `[0, c + y]`. h at time t: each rotor's `√(T/T_max)` up to `√((eᵢ T_max + xᵢ e^{−t/τ_m})/T_max)`.
//! * The lift: `L*(r)` over the box `[0, eᵢ T_max]` ([`lift_at_spin_bound_with`]), credited at time t
//!   as the best over every grid spin in the hull of the spin ranges up to t, rounded outward by
//!   one grid step (the hull, not the range at t: a further relaxation, favourable to the law,
//!   that keeps "the lift only grows" and so the stop rule).
//! * The lag credit: `2 Σᵢ xᵢ e^{−t/τ_m}` (each rotor's decaying excess and as much again on another
//!   rotor; for a complete loss from hover, the `2 T_h e^{−t/τ_m}` of assumption 4).
//!
//! With `e` one rotor at 0, `Tᵢ(0) = m g / 4` and `r₀ = 0` this is the single-loss model (tests:
//! the hand-worked no-spin loss 1.292142 m, and the bound as stated above).
//!
//! # Two faults ([`double_fault_transient`])
//!
//! Issue 27's double faults: a first fault (effectiveness `e1`) from hover, a second (`e2`) `gap`
//! seconds later. The spin at the second fault depends on the law; for a bound on ANY law the
//! start is the most favourable one the first fault allows: a steady state of `e1`
//! ([`steady_states`]: static or relaxed hover, Mueller & D'Andrea, ICRA 2014 and IJRR 2016 — for
//! a complete first loss the family from the three-rotor relaxed hover to the two-opposite static
//! spin, `|r|` from 10.3 to 19.9 rad/s on PAPER_002; for a partial one, spins from static hover to
//! those) whose spin the first fault's transient can have reached by the second (the spin range
//! above, from hover with `e1`; 6.4 rad/s 1 s after a complete loss). The law is assumed to fly level
//! in that steady state when the second fault comes, and the altitude it lost before counts as 0.
//! If no steady state is within reach, the start is any spin within reach with any thrusts within
//! `e1`'s limits (the vertical speed still 0). The states are sampled on a grid of thrust
//! directions and grouped in spin bins, each bin's spin range widened by the bin width (favourable).
//! Beside it, [`DoubleFaultTransient::slowest`] is the same bound from the start whose spin is
//! nearest 0 — not a bound on every law, but on one that holds the yaw as still as the first
//! fault's steady states allow (a partial first fault: static hover without spin).
//!
//! On studies/double_faults.py's samples (PAPER_002, T_max 9.5 N) the bound from the most
//! favourable start is 0 for every steady-feasible case (TEST 42 of 42, DEV 47 of 47): with the
//! spin the first fault allows, the lift at the second fault's spin already carries the weight.
//! From the slowest start, 7 of TEST's 42 (all "partial then complete": 3.3–14.3 m) and 4 of DEV's
//! 47 (also "partial then complete": 3.9–23.7 m) lose more than 1 m. So under this model no
//! steady-feasible case is ruled out by the transient; it costs altitude only a law whose spin is
//! slow when the second fault comes (QuadFaultTolerant fails all 7 TEST cases of that kind, and 8
//! of the 35 others).
//!
//! Sun et al. (T-RO 2021) fly the lost-rotor cases with a law (incremental, on the reduced
//! attitude) that relies on that spin and on the two-opposite static spin; the bound is about any
//! law, so it credits the spin the first fault allows, not the one a law builds.

use airframe::{Params, SPIN};
use serde::Serialize;

use crate::{cos_tilt, roll_pitch_rates, rotor_momentum, rotor_torque};

/// Settings of [`transient_loss_bound`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransientOptions {
    /// Grid divisions per rotor of [`lift_at_spin_bound`] (refined by a pattern search after).
    pub levels: usize,
    /// Step of the spin grid (rad/s).
    pub spin_step: f64,
    /// Time step of the vertical integration (s; exact for a lift held over the step).
    pub dt: f64,
    /// Time after the loss at which a bound still descending is reported as not recovered (s).
    pub horizon: f64,
}

impl Default for TransientOptions {
    fn default() -> Self {
        TransientOptions { levels: 16, spin_step: 0.1, dt: 1e-3, horizon: 30.0 }
    }
}

/// What [`transient_loss_bound`] found.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TransientBound {
    /// Lower bound on the largest altitude loss after the fault (m); at the horizon if not
    /// recovered.
    pub loss: f64,
    /// Whether the bound's descent stopped within the horizon.
    pub recovered: bool,
    /// Time after the fault of the lowest point (s).
    pub time_of_lowest: f64,
    /// Fastest descent on the way (m/s, ≥ 0).
    pub sink_speed: f64,
    /// First time the lift bound (without the lag credit) reaches m g (s; ∞ if never).
    pub weight_carried_at: f64,
    /// The spin bound r̄ at that time (rad/s).
    pub spin_at_weight: f64,
}

impl TransientBound {
    /// Before the fault: level, nothing lost.
    fn start() -> Self {
        TransientBound {
            loss: 0.0,
            recovered: false,
            time_of_lowest: 0.0,
            sink_speed: 0.0,
            weight_carried_at: f64::INFINITY,
            spin_at_weight: f64::NAN,
        }
    }

    /// One step `dt` of the vertical motion `m z̈ = force − D ż` (exact for a force constant over
    /// the step) from the speed `v` and height `z`, ending at `t1`; the fastest sink and the
    /// lowest point kept.
    fn fall(&mut self, v: &mut f64, z: &mut f64, force: f64, (m, drag, dt): (f64, f64, f64), t1: f64) {
        if drag > 0.0 {
            let v_inf = force / drag;
            let e = (-drag * dt / m).exp();
            *z += v_inf * dt + (*v - v_inf) * (m / drag) * (1.0 - e);
            *v = v_inf + (*v - v_inf) * e;
        } else {
            let a = force / m;
            *z += *v * dt + 0.5 * a * dt * dt;
            *v += a * dt;
        }
        self.sink_speed = self.sink_speed.max(-*v);
        if -*z > self.loss {
            self.loss = -*z;
            self.time_of_lowest = t1;
        }
    }
}

fn symmetric(p: &Params) -> bool {
    let [jx, jy, _] = p.inertia;
    (jx - jy).abs() <= 1e-12 * jx.abs().max(jy.abs())
}

/// The rotor limits after a fault and the state at its instant, as the bound's spin and lift terms
/// take them (the general case of [`transient_loss_bound_from`]).
#[derive(Clone, Copy, Debug)]
struct Setup {
    /// `eᵢ T_max` after the fault (N).
    tops: [f64; 4],
    /// Upper bound on each rotor's thrust at the instant of the fault (N); a rotor whose limit fell
    /// below it decays to the limit through the lag, `excess e^{−t/τ_m}`.
    before: [f64; 4],
    /// The range of `u(0) = J_z r(0) + h(0)` (N m s).
    u0: (f64, f64),
}

impl Setup {
    fn new(p: &Params, e: [f64; 4], before: [f64; 4], u0: (f64, f64)) -> Self {
        let e = e.map(|x| if x.is_finite() { x.clamp(0.0, 1.0) } else { 0.0 });
        Setup { tops: e.map(|x| x * p.max_rotor_thrust), before, u0 }
    }

    /// One rotor lost from hover, every rotor at `T_h` and no spin (the single-loss case).
    fn single_loss(p: &Params, lost: usize) -> Self {
        let hover = p.hover_thrust_per_rotor().min(p.max_rotor_thrust);
        let e: [f64; 4] = std::array::from_fn(|i| if i == lost { 0.0 } else { 1.0 });
        let h0 = rotor_momentum(p, &[hover; 4]);
        Setup::new(p, e, [hover; 4], (h0, h0))
    }

    /// `max(0, before − top)`: the thrust above the new limit, decaying through the lag.
    fn excess(&self, i: usize) -> f64 {
        (self.before[i] - self.tops[i]).max(0.0)
    }
}

/// The extremes of the yaw-spin terms over the thrust box: `(g_min, g_max)` of
/// `g = Σ sᵢ φ(Tᵢ)` (each rotor over `[0, max(eᵢ T_max, Tᵢ(0))]`) and, at time t, `(h_min, h_max)`
/// of h.
struct SpinTerms {
    g: (f64, f64),
    /// Bounds on the excess thrusts' share of `∫₀ᵗ e^{−(t−s)/τ} g(s) ds` (N m s), for every t.
    extra: (f64, f64),
    setup: Setup,
    tau: f64,
    jz: f64,
}

impl SpinTerms {
    /// Each rotor's `φ` over `[0, eᵢ T_max]` in g; the excess `xᵢ = max(0, Tᵢ(0) − eᵢ T_max)`, which
    /// decays as `xᵢ e^{−t/τ_m}`, apart: over `[0, c + y]` (c = `eᵢ T_max`, y = `xᵢ e^{−s/τ_m}`)
    /// `φ ≤ max(φ(0), φ(c)) + k y` and `φ ≥ min_{[0,c]} φ − β √(y / T_max)`, and
    /// `∫ e^{−(t−s)/τ} y ds ≤ xᵢ τ_m`, `∫ e^{−(t−s)/τ} √y ds ≤ 2 τ_m √xᵢ`.
    fn new(p: &Params, setup: Setup) -> Self {
        Self::build(p, setup, false)
    }

    /// The looser terms of [`spin_bound`]: each rotor's `φ` over `[0, max(eᵢ T_max, Tᵢ(0))]` for all
    /// time (its hand-worked values in tests/transient.rs).
    fn wide(p: &Params, setup: Setup) -> Self {
        Self::build(p, setup, true)
    }

    fn build(p: &Params, setup: Setup, wide: bool) -> Self {
        let tmax = p.max_rotor_thrust;
        let k = p.yaw_moment_coefficient;
        let jz = p.inertia[2];
        let dz = p.rotational_damping[2];
        let beta = if p.rotor_inertia > 0.0 { dz * p.rotor_inertia * p.max_rotor_speed / jz } else { 0.0 };
        // φ(T) = k T − β √(T/T_max) on [0, top]: convex, largest at an end, smallest at the
        // stationary point √(T/T_max) = β / (2 k T_max) when it lies inside.
        let phi = |t: f64| k * t - beta * (t.max(0.0) / tmax).sqrt();
        let range = |top: f64| {
            let hi = phi(0.0).max(phi(top));
            let x = if k > 0.0 { beta / (2.0 * k * tmax) } else { f64::INFINITY };
            let lo = if x * x * tmax <= top { phi(x * x * tmax) } else { phi(0.0).min(phi(top)) };
            (lo, hi)
        };
        let tm = p.rotor_time_constant.max(0.0);
        let (mut g, mut extra) = ((0.0, 0.0), (0.0, 0.0));
        for i in 0..4 {
            let (lo, hi) = range(if wide { setup.tops[i].max(setup.before[i]) } else { setup.tops[i] });
            let x = if wide { 0.0 } else { setup.excess(i) };
            let (x_lo, x_hi) = (-2.0 * tm * beta * (x / tmax).sqrt(), k * x * tm);
            if SPIN[i] > 0.0 {
                g = (g.0 + lo, g.1 + hi);
                extra = (extra.0 + x_lo, extra.1 + x_hi);
            } else {
                g = (g.0 - hi, g.1 - lo);
                extra = (extra.0 - x_hi, extra.1 - x_lo);
            }
        }
        SpinTerms { g, extra, setup, tau: if dz > 0.0 { jz / dz } else { f64::INFINITY }, jz }
    }

    /// `(h_min, h_max)` at time t: each rotor's `√(T/T_max)` in `[0, √(top_i(t) / T_max)]`,
    /// `top_i(t) = eᵢ T_max + max(0, Tᵢ(0) − eᵢ T_max) e^{−t/τ_m}` (a lost rotor's: `Tᵢ(0) e^{−t/τ_m}`).
    fn h_range(&self, p: &Params, t: f64) -> (f64, f64) {
        let tmax = p.max_rotor_thrust;
        let lag = (-t / p.rotor_time_constant.max(1e-12)).exp();
        let a = p.rotor_inertia * p.max_rotor_speed;
        let (mut lo, mut hi) = (0.0, 0.0);
        for i in 0..4 {
            let s = &self.setup;
            let top = if s.tops[i] >= tmax && s.excess(i) == 0.0 {
                1.0
            } else {
                ((s.tops[i] + s.excess(i) * lag) / tmax).sqrt()
            };
            // h = −J_r Ω_max Σ sᵢ √(Tᵢ/T_max)
            let term = -SPIN[i] * a * top;
            if term > 0.0 {
                hi += term;
            } else {
                lo += term;
            }
        }
        (lo, hi)
    }
}

/// `r̄(t)`: the largest |r| (rad/s) any thrust history can give `t` seconds after rotor `lost`
/// (0-based) is lost from hover (assumption 1 of the module docs; requires `J_x = J_y`, else
/// `None`).
pub fn spin_bound(p: &Params, lost: usize, t: f64) -> Option<f64> {
    if !symmetric(p) || lost > 3 {
        return None;
    }
    let s = SpinTerms::wide(p, Setup::single_loss(p, lost));
    let (lower, upper) = spin_range(p, &s, t);
    Some(lower.abs().max(upper.abs()))
}

/// `(r_min(t), r_max(t))`, the spin's range at time t:
/// `J_z r = g τ (1 − e^{−t/τ}) − h(t) + u(0) e^{−t/τ}` at the extremes of g, h and u(0).
fn spin_range(p: &Params, s: &SpinTerms, t: f64) -> (f64, f64) {
    let decay = if s.tau.is_finite() { (-t / s.tau).exp() } else { 1.0 };
    let grown = if s.tau.is_finite() { s.tau * (1.0 - decay) } else { t };
    let (h_lo, h_hi) = s.h_range(p, t);
    let (u_lo, u_hi) = s.setup.u0;
    ((s.g.0 * grown + s.extra.0 - h_hi + u_lo * decay) / s.jz, (s.g.1 * grown + s.extra.1 - h_lo + u_hi * decay) / s.jz)
}

/// `L*(r)`: the most vertical lift (N) at the spin `r` (rad/s) with rotor `lost` lost, the roll and
/// pitch rates at their equilibrium for that spin and ω vertical (assumption 2 of the module
/// docs): [`crate::most_lift_at_spin`]'s grid with `levels` divisions per rotor, then a pattern search
/// from its best point (the step halved down to 1e-9 T_max). A maximisation by search, so
/// (up to the search's resolution) a lower estimate of the true maximum.
pub fn lift_at_spin_bound(p: &Params, lost: usize, r: f64, levels: usize) -> f64 {
    best_at_spin(p, lost, r, levels).0
}

/// [`lift_at_spin_bound`] for any rotor effectiveness `e` (rotor i's thrust in `[0, eᵢ T_max]`;
/// a complete loss `eᵢ = 0`): the same grid (`levels` divisions of each `[0, eᵢ T_max]`) and
/// pattern search. `lift_at_spin_bound(p, lost, r, n)` is this with `e` one rotor at 0.
pub fn lift_at_spin_bound_with(p: &Params, e: [f64; 4], r: f64, levels: usize) -> f64 {
    let e = e.map(|x| if x.is_finite() { x.clamp(0.0, 1.0) } else { 0.0 });
    best_at_spin_in(p, e.map(|x| x * p.max_rotor_thrust), r, levels).0
}

/// [`lift_at_spin_bound`] and the thrusts (N) that give it.
fn best_at_spin(p: &Params, lost: usize, r: f64, levels: usize) -> (f64, [f64; 4]) {
    let tops: [f64; 4] = std::array::from_fn(|i| if i == lost { 0.0 } else { p.max_rotor_thrust });
    best_at_spin_in(p, tops, r, levels)
}

/// The search of [`lift_at_spin_bound_with`] over thrusts `Tᵢ ∈ [0, topsᵢ]` (N).
fn best_at_spin_in(p: &Params, tops: [f64; 4], r: f64, levels: usize) -> (f64, [f64; 4]) {
    let tmax = p.max_rotor_thrust;
    let lift = |t: &[f64; 4]| lift_at(p, t, r);
    let n = levels.max(1);
    let used: [bool; 4] = std::array::from_fn(|i| tops[i] > 0.0);
    let top = |i: usize| if used[i] { n } else { 0 };
    let (mut best, mut arg) = (0.0, [0.0; 4]);
    for i0 in 0..=top(0) {
        for i1 in 0..=top(1) {
            for i2 in 0..=top(2) {
                for i3 in 0..=top(3) {
                    let idx = [i0, i1, i2, i3];
                    let t: [f64; 4] = std::array::from_fn(|k| tops[k] * idx[k] as f64 / n as f64);
                    if t.iter().sum::<f64>() <= best {
                        continue;
                    }
                    let v = lift(&t);
                    if v > best {
                        (best, arg) = (v, t);
                    }
                }
            }
        }
    }
    let mut step = tmax / n as f64;
    while step > 1e-9 * tmax {
        let mut moved = false;
        for i in (0..4).filter(|&i| used[i]) {
            for sign in [1.0, -1.0] {
                let mut t = arg;
                t[i] = (t[i] + sign * step).clamp(0.0, tops[i]);
                let v = lift(&t);
                if v > best {
                    (best, arg, moved) = (v, t, true);
                }
            }
        }
        if !moved {
            step *= 0.5;
        }
    }
    (best, arg)
}

/// The altitude a strategy loses in the same idealised model (assumptions 2, 4 and 5 of the
/// module docs, without the relaxation 3): at each step of `opts.dt` (5 ms is plenty; the thrust
/// search is the cost) the thrusts that lift most at the current spin ([`lift_at_spin_bound`]'s
/// search, `opts.levels`), held over the step, and the spin following from them through
/// `u = J_z r + h`, `u̇ = τ_z − D_z r` (exact over the step). Greedy, so not the model's best
/// strategy, but one of its strategies: the model's optimum lies between [`transient_loss_bound`]
/// and this, which brackets what the relaxation 3 gives away. `None` as [`transient_loss_bound`].
pub fn greedy_transient_loss(p: &Params, lost: usize, opts: &TransientOptions) -> Option<TransientBound> {
    if !symmetric(p) || lost > 3 {
        return None;
    }
    let weight = p.mass * p.gravity;
    let (m, drag) = (p.mass, p.translational_drag[2]);
    let (jz, dz) = (p.inertia[2], p.rotational_damping[2]);
    let hover = p.hover_thrust_per_rotor().min(p.max_rotor_thrust);
    let tm = p.rotor_time_constant.max(1e-12);
    let dt = opts.dt;
    let mut u = rotor_momentum(p, &[hover; 4]);
    let (mut v, mut z) = (0.0_f64, 0.0_f64);
    let mut out = TransientBound::start();
    let steps = (opts.horizon / dt).ceil() as usize;
    for n in 0..steps {
        let (t0, t1) = (n as f64 * dt, (n + 1) as f64 * dt);
        // The thrusts and the spin they leave (the rotors' momentum moves with the thrusts):
        // a few fixed-point passes of r = (u − h(T*(r))) / J_z.
        let mut r = u / jz;
        let mut best = (0.0, [0.0; 4]);
        for _ in 0..4 {
            best = best_at_spin(p, lost, r, opts.levels);
            r = (u - rotor_momentum(p, &best.1)) / jz;
        }
        let (lift, t) = (lift_at(p, &best.1, r), best.1);
        if lift >= weight && !out.weight_carried_at.is_finite() {
            out.weight_carried_at = t0;
            out.spin_at_weight = r;
        }
        // u̇ = τ_z − (D_z / J_z)(u − h): exact for thrusts held over the step.
        let tau_z = rotor_torque(p, &t)[2];
        let h = rotor_momentum(p, &t);
        if dz > 0.0 {
            let u_inf = tau_z * jz / dz + h;
            u = u_inf + (u - u_inf) * (-dz * dt / jz).exp();
        } else {
            u += tau_z * dt;
        }
        let credit = 2.0 * hover * tm / dt * ((-t0 / tm).exp() - (-t1 / tm).exp());
        let force = lift + credit - weight;
        out.fall(&mut v, &mut z, force, (m, drag, dt), t1);
        if v >= 0.0 && lift >= weight && t1 > 10.0 * tm {
            out.recovered = true;
            break;
        }
    }
    Some(out)
}

/// `ΣT |r| / |ω|` at thrusts `t` and spin `r` with the roll and pitch rates at their equilibrium.
fn lift_at(p: &Params, t: &[f64; 4], r: f64) -> f64 {
    let sum: f64 = t.iter().sum();
    roll_pitch_rates(p, rotor_torque(p, t), rotor_momentum(p, t), r).map_or(0.0, |(pp, q)| sum * cos_tilt([pp, q, r]))
}

/// The lower bound on the altitude loss after the complete loss of rotor `lost` (0-based) from
/// hover (module docs): `None` if `J_x ≠ J_y` or `lost > 3`. The special case of
/// [`transient_loss_bound_from`]: `e` rotor `lost` at 0, every rotor at `T_h = m g / 4` and no
/// spin at the instant of the loss.
pub fn transient_loss_bound(p: &Params, lost: usize, opts: &TransientOptions) -> Option<TransientBound> {
    if lost > 3 {
        return None;
    }
    let hover = p.hover_thrust_per_rotor().min(p.max_rotor_thrust);
    let e: [f64; 4] = std::array::from_fn(|i| if i == lost { 0.0 } else { 1.0 });
    transient_loss_bound_from(p, e, &FaultStart { thrusts: [hover; 4], spin: 0.0 }, opts)
}

/// The state at the instant of a fault: the rotor thrusts (N) and the yaw spin `r` (rad/s).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FaultStart {
    pub thrusts: [f64; 4],
    pub spin: f64,
}

/// The generalized bound (module docs, "The general fault"): the altitude any law must lose after
/// the rotor effectiveness becomes `e` (rotor i's thrust limited to `eᵢ T_max`: a partial rotor
/// `0 < eᵢ < 1`, a complete loss `eᵢ = 0`) from a level flight in which the rotors give
/// `start.thrusts` and the body spins at `start.spin` about the vertical. With `e` one rotor at 0,
/// the thrusts all `m g / 4` and the spin 0 this is [`transient_loss_bound`]. `None` if `J_x ≠ J_y`.
pub fn transient_loss_bound_from(
    p: &Params,
    e: [f64; 4],
    start: &FaultStart,
    opts: &TransientOptions,
) -> Option<TransientBound> {
    if !symmetric(p) {
        return None;
    }
    let u0 = p.inertia[2] * start.spin + rotor_momentum(p, &start.thrusts);
    let mut cache = LiftCache::new(e, opts);
    Some(bound_core(p, Setup::new(p, e, start.thrusts, (u0, u0)), &mut cache, opts))
}

/// `L*` on the spin grid `k · spin_step` for one effectiveness, computed once per grid spin.
struct LiftCache {
    e: [f64; 4],
    levels: usize,
    step: f64,
    values: std::collections::HashMap<i64, f64>,
}

impl LiftCache {
    fn new(e: [f64; 4], opts: &TransientOptions) -> Self {
        let e = e.map(|x| if x.is_finite() { x.clamp(0.0, 1.0) } else { 0.0 });
        LiftCache { e, levels: opts.levels, step: opts.spin_step.max(1e-6), values: Default::default() }
    }

    fn at(&mut self, p: &Params, k: i64) -> f64 {
        let (e, levels, r) = (self.e, self.levels, k as f64 * self.step);
        *self.values.entry(k).or_insert_with(|| lift_at_spin_bound_with(p, e, r, levels))
    }
}

/// The vertical integration of the bound (assumptions 3–5) for one [`Setup`]: the lift credited at
/// time t is the best `L*` over the grid spins in the hull of the spin ranges up to t, each read
/// rounded outward by one grid step.
fn bound_core(p: &Params, setup: Setup, cache: &mut LiftCache, opts: &TransientOptions) -> TransientBound {
    let terms = SpinTerms::new(p, setup);
    let weight = p.mass * p.gravity;
    let (m, drag) = (p.mass, p.translational_drag[2]);
    let excess: f64 = (0..4).map(|i| setup.excess(i)).sum();
    let step = cache.step;
    // The grid indices already credited, `lo..=hi` (empty until the first step).
    let mut done: Option<(i64, i64)> = None;
    let mut best_lift: f64 = 0.0;
    let (mut v, mut z) = (0.0_f64, 0.0_f64);
    let mut out = TransientBound::start();
    let steps = (opts.horizon / opts.dt).ceil() as usize;
    for n in 0..steps {
        let t0 = n as f64 * opts.dt;
        let t1 = t0 + opts.dt;
        // The lift over [t0, t1]: the spin range at its end, the lag credit at its start.
        let (r_lo, r_hi) = spin_range(p, &terms, t1);
        let r_top = r_lo.abs().max(r_hi.abs());
        let lo = ((r_lo - step) / step).ceil() as i64;
        let hi = ((r_hi + step) / step).floor() as i64;
        let (new_lo, new_hi) = match done {
            None => (lo, hi),
            Some((a, b)) => (lo.min(a), hi.max(b)),
        };
        for k in new_lo..=new_hi {
            if done.is_none_or(|(a, b)| k < a || k > b) {
                best_lift = best_lift.max(cache.at(p, k));
            }
        }
        done = Some((new_lo, new_hi));
        if best_lift >= weight && !out.weight_carried_at.is_finite() {
            out.weight_carried_at = t1;
            out.spin_at_weight = r_top;
        }
        // The lag credit's mean over the step (exact for the exponential).
        let tm = p.rotor_time_constant.max(1e-12);
        let credit = 2.0 * excess * tm / opts.dt * ((-t0 / tm).exp() - (-t1 / tm).exp());
        let force = best_lift + credit - weight;
        out.fall(&mut v, &mut z, force, (m, drag, opts.dt), t1);
        // From here on z cannot fall: rising (or level), the lift carries the weight and only grows.
        if v >= 0.0 && best_lift >= weight && t1 > 10.0 * p.rotor_time_constant {
            out.recovered = true;
            break;
        }
    }
    out
}

/// The smallest `max_rotor_thrust` in `[lo, hi]` (N) at which [`transient_loss_bound`] stays within
/// `band` (m), by bisection to `tol` (N); `None` if even `hi` does not, `Some(lo)` if `lo` does.
/// Assumes the bound falls as `T_max` grows.
pub fn transient_thrust_limit(
    p: &Params,
    lost: usize,
    band: f64,
    (lo, hi): (f64, f64),
    tol: f64,
    opts: &TransientOptions,
) -> Option<f64> {
    let within = |tmax: f64| {
        transient_loss_bound(&Params { max_rotor_thrust: tmax, ..p.clone() }, lost, opts)
            .is_some_and(|b| b.recovered && b.loss <= band)
    };
    if !within(hi) {
        return None;
    }
    if within(lo) {
        return Some(lo);
    }
    let (mut a, mut b) = (lo, hi);
    while b - a > tol {
        let mid = 0.5 * (a + b);
        if within(mid) { b = mid } else { a = mid }
    }
    Some(b)
}

/// The steady level flights of effectiveness `e` (static or relaxed hover, `J_x = J_y`): for each
/// thrust direction of two grids (`levels` divisions of `[0, T_max]`, so equal thrusts are on it,
/// and of `[0, eᵢ T_max]`, per rotor in use; proportional directions once), every scale `s` at which the thrusts `s T` hold the weight, `ΣT cos tilt = m g` with the
/// spin `r = τ_z / D_z` and the roll and pitch rates at their equilibrium (the crate's steady
/// state), and `s T` within the limits (a scan of 100 steps of s, then bisection). Each is an exact
/// steady state of the crate's model; the set is sampled, so its extremes may lie a little beyond
/// the samples. Empty if `J_x ≠ J_y`.
pub fn steady_states(p: &Params, e: [f64; 4], levels: usize) -> Vec<FaultStart> {
    if !symmetric(p) || p.rotational_damping[2] <= 0.0 {
        return Vec::new();
    }
    let e = e.map(|x| if x.is_finite() { x.clamp(0.0, 1.0) } else { 0.0 });
    let weight = p.mass * p.gravity;
    let dz = p.rotational_damping[2];
    let state = |t: &[f64; 4]| {
        let r = rotor_torque(p, t)[2] / dz;
        (lift_at(p, t, r), r)
    };
    let n = levels.max(1);
    let top = |i: usize| if e[i] > 0.0 { n } else { 0 };
    let gcd = |mut a: usize, mut b: usize| {
        while b != 0 {
            (a, b) = (b, a % b);
        }
        a
    };
    let mut out = Vec::new();
    for i0 in 0..=top(0) {
        for i1 in 0..=top(1) {
            for i2 in 0..=top(2) {
                for i3 in 0..=top(3) {
                    let idx = [i0, i1, i2, i3];
                    let largest = *idx.iter().max().unwrap();
                    if largest == 0 || idx.iter().fold(0, |g, &k| gcd(g, k)) != 1 {
                        continue;
                    }
                    // Directions in thrust (the largest share at T_max), scaled s ∈ (0, s_top]: s_top
                    // puts the first rotor at its limit eᵢ T_max.
                    for relative in [false, true] {
                        let unit = |k: usize| if relative { e[k] * p.max_rotor_thrust } else { p.max_rotor_thrust };
                        let dir: [f64; 4] = std::array::from_fn(|k| unit(k) * idx[k] as f64 / largest as f64);
                        let s_top = (0..4)
                            .filter(|&k| idx[k] > 0)
                            .map(|k| e[k] * p.max_rotor_thrust / dir[k])
                            .fold(f64::INFINITY, f64::min);
                        let at = |s: f64| dir.map(|x| s * x);
                        if s_top * dir.iter().sum::<f64>() < weight {
                            continue;
                        }
                        let scan = 100;
                        let mut prev = (0.0, -weight);
                        for j in 1..=scan {
                            let s = s_top * j as f64 / scan as f64;
                            let f = state(&at(s)).0 - weight;
                            if prev.1 < 0.0 && f >= 0.0 {
                                let (mut a, mut b) = (prev.0, s);
                                for _ in 0..60 {
                                    let m = 0.5 * (a + b);
                                    if state(&at(m)).0 < weight { a = m } else { b = m }
                                }
                                let t = at(b);
                                out.push(FaultStart { thrusts: t, spin: state(&t).1 });
                            } else if prev.1 >= 0.0 && f < 0.0 {
                                let (mut a, mut b) = (prev.0, s);
                                for _ in 0..60 {
                                    let m = 0.5 * (a + b);
                                    if state(&at(m)).0 >= weight { a = m } else { b = m }
                                }
                                let t = at(a);
                                out.push(FaultStart { thrusts: t, spin: state(&t).1 });
                            }
                            prev = (s, f);
                        }
                    }
                }
            }
        }
    }
    out
}

/// Settings of [`double_fault_transient`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DoubleFaultOptions {
    /// The bound's own settings.
    pub transient: TransientOptions,
    /// Grid divisions per rotor of the first fault's steady states ([`steady_states`]).
    pub steady_levels: usize,
    /// Width of the bins of the steady spin (rad/s): the states of a bin are taken together,
    /// each bin's spin range widened by the bin width on both sides (favourable to the law).
    pub spin_bin: f64,
}

impl Default for DoubleFaultOptions {
    fn default() -> Self {
        DoubleFaultOptions { transient: TransientOptions::default(), steady_levels: 12, spin_bin: 0.5 }
    }
}

/// Where [`double_fault_transient`] started the second fault from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum StartKind {
    /// A steady state of the first fault's effectiveness (within reach by the second fault).
    Steady,
    /// No steady state of the first fault is within reach by the second fault: any spin the first
    /// fault's transient allows by then, any thrusts within its limits.
    Reachable,
}

/// What [`double_fault_transient`] found.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DoubleFaultTransient {
    /// The bound from the most favourable start.
    pub bound: TransientBound,
    /// What the start is.
    pub start: StartKind,
    /// The spin credited at the second fault (rad/s): the centre of the start's spin range.
    pub spin_before: f64,
    /// The start's spin range `[lo, hi]` (rad/s), before the widening.
    pub spin_range_before: [f64; 2],
    /// The largest thrust of each rotor over the start's states (N; the lag credit's start).
    pub thrusts_before: [f64; 4],
    /// The range of spins of all the first fault's steady states found (rad/s).
    pub steady_spins: [f64; 2],
    /// How many steady states of the first fault were found, and how many were within reach.
    pub steady_states: usize,
    pub steady_states_in_reach: usize,
    /// The spin range the first fault's transient allows by the second (rad/s; ±∞ without a gap).
    pub reachable_spins: [f64; 2],
    /// Not a bound on every law: the bound from the start whose spin is nearest 0 (a law that
    /// holds the yaw as still as the first fault's steady states allow), and that spin (rad/s).
    pub slowest: TransientBound,
    pub slowest_spin_before: f64,
}

/// The transient bound of a second fault from the flight the first left, for ANY law (module
/// docs, "Two faults"): the first fault (effectiveness `e1`, from hover on four rotors, no spin)
/// comes `gap` seconds before the second (effectiveness `e2`; `None`: any time), and the law flies
/// level in a steady state of `e1` when the second comes. [`transient_loss_bound_from`] from the
/// most favourable such state: [`steady_states`] of `e1` whose spin the first fault's transient
/// can have reached by `gap` (the spin range of the module docs, from hover with `e1`), grouped
/// in bins of `spin_bin` of their spin — each bin's range of `u(0) = J_z r + h` widened by
/// `J_z · spin_bin` either way, the thrusts at their largest over the bin —, the smallest loss over
/// the bins. If no steady state is within reach, the start is relaxed to any spin within reach and
/// any thrusts within `e1`'s limits ([`StartKind::Reachable`]). `None` if `J_x ≠ J_y`.
pub fn double_fault_transient(
    p: &Params,
    e1: [f64; 4],
    e2: [f64; 4],
    gap: Option<f64>,
    opts: &DoubleFaultOptions,
) -> Option<DoubleFaultTransient> {
    if !symmetric(p) {
        return None;
    }
    let clamp = |e: [f64; 4]| e.map(|x: f64| if x.is_finite() { x.clamp(0.0, 1.0) } else { 0.0 });
    let (e1, e2) = (clamp(e1), clamp(e2));
    let tmax = p.max_rotor_thrust;
    let width = opts.spin_bin.max(1e-6);
    let jz = p.inertia[2];
    let hover = p.hover_thrust_per_rotor().min(tmax);
    let reach = match gap {
        Some(g) => {
            let h0 = rotor_momentum(p, &[hover; 4]);
            let first = SpinTerms::new(p, Setup::new(p, e1, [hover; 4], (h0, h0)));
            let (lo, hi) = spin_range(p, &first, g.max(0.0));
            [lo, hi]
        }
        None => [f64::NEG_INFINITY, f64::INFINITY],
    };
    let states = steady_states(p, e1, opts.steady_levels);
    let spins = states.iter().fold([f64::INFINITY, f64::NEG_INFINITY], |a, s| [a[0].min(s.spin), a[1].max(s.spin)]);
    let within: Vec<&FaultStart> =
        states.iter().filter(|s| s.spin >= reach[0] - width && s.spin <= reach[1] + width).collect();
    // (spin lo, spin hi, u lo, u hi, thrusts) per start.
    let mut starts: Vec<(f64, f64, f64, f64, [f64; 4])> = Vec::new();
    let kind = if within.is_empty() {
        if !reach[0].is_finite() || !reach[1].is_finite() {
            return None;
        }
        // Any thrusts within e1's limits: h over that box.
        let a = p.rotor_inertia * p.max_rotor_speed;
        let (mut h_lo, mut h_hi) = (0.0, 0.0);
        for i in 0..4 {
            let term = -SPIN[i] * a * e1[i].sqrt();
            if term > 0.0 { h_hi += term } else { h_lo += term }
        }
        starts.push((reach[0], reach[1], jz * reach[0] + h_lo, jz * reach[1] + h_hi, e1.map(|x| x * tmax)));
        StartKind::Reachable
    } else {
        let mut bins: std::collections::BTreeMap<i64, (f64, f64, f64, f64, [f64; 4])> = Default::default();
        for s in within {
            let u = jz * s.spin + rotor_momentum(p, &s.thrusts);
            let b = bins.entry((s.spin / width).round() as i64).or_insert((
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
                [0.0; 4],
            ));
            (b.0, b.1, b.2, b.3) = (b.0.min(s.spin), b.1.max(s.spin), b.2.min(u), b.3.max(u));
            for i in 0..4 {
                b.4[i] = b.4[i].max(s.thrusts[i]);
            }
        }
        starts.extend(bins.values().map(|&(a, b, c, d, t)| (a, b, c - jz * width, d + jz * width, t)));
        StartKind::Steady
    };
    let in_reach = if kind == StartKind::Steady {
        states.iter().filter(|s| s.spin >= reach[0] - width && s.spin <= reach[1] + width).count()
    } else {
        0
    };
    let mut cache = LiftCache::new(e2, &opts.transient);
    let centre = |s: &(f64, f64, f64, f64, [f64; 4])| 0.5 * (s.0 + s.1);
    let slowest = *starts.iter().min_by(|a, b| centre(a).abs().total_cmp(&centre(b).abs()))?;
    let slowest_bound =
        bound_core(p, Setup::new(p, e2, slowest.4, (slowest.2, slowest.3)), &mut cache, &opts.transient);
    let mut best: Option<DoubleFaultTransient> = None;
    for &(r_lo, r_hi, u_lo, u_hi, thrusts) in &starts {
        let bound = bound_core(p, Setup::new(p, e2, thrusts, (u_lo, u_hi)), &mut cache, &opts.transient);
        let better = best.is_none_or(|b| {
            (bound.recovered && !b.bound.recovered)
                || (bound.recovered == b.bound.recovered && bound.loss < b.bound.loss)
        });
        if better {
            best = Some(DoubleFaultTransient {
                bound,
                start: kind,
                spin_before: 0.5 * (r_lo + r_hi),
                spin_range_before: [r_lo, r_hi],
                thrusts_before: thrusts,
                steady_spins: spins,
                steady_states: states.len(),
                steady_states_in_reach: in_reach,
                reachable_spins: reach,
                slowest: slowest_bound,
                slowest_spin_before: centre(&slowest),
            });
        }
        if best.is_some_and(|b| b.bound.loss == 0.0) {
            break;
        }
    }
    best
}
