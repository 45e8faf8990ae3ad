//! The oracle against hand-derived numbers, PAPER_002 airframe unless said.
//!
//! PAPER_002: m = 1.776 kg, g = 9.81 m/s² (m g = 17.42256 N), J = diag(0.0296, 0.0296, 0.0566) kg m²
//! (J_x = J_y = J, ΔJ = J_z − J = 0.027), plus layout, arm l = 0.30 m, k = 0.016 m, T_max = 9.5 N,
//! D = diag(0.005, 0.005, 0.014) N m s, J_r = 6e-5 kg m², Ω_max = 1000 rad/s.
//!
//! Plus layout torques (airframe::Layout::allocation: τ = [y T, −x T, k s T], rotors 1 front (l, 0),
//! 2 right (0, −l), 3 rear (−l, 0), 4 left (0, l), s = [+1, −1, +1, −1]):
//!   τ_x = l (T₄ − T₂),  τ_y = l (T₃ − T₁),  τ_z = k (T₁ − T₂ + T₃ − T₄).
//! With J_x = J_y = J the steady Euler equations (crate docs) read, with c = ΔJ r + h,
//!   x: D p + c q = τ_x,   y: D q − c p = τ_y,   z: D_z r = τ_z,
//! so r = τ_z / D_z and
//!   p = (D τ_x − c τ_y) / (D² + c²),   q = (D τ_y + c τ_x) / (D² + c²),   |(p, q)| = |(τ_x, τ_y)| / √(D² + c²),
//! and the vertical equation is (Σ T) |r| / √(r² + p² + q²) = m g.

use airframe::{PAPER_001, PAPER_002, Params};
use feasibility::{
    Mode, Options, Verdict, min_max_rotor_thrust, most_lift_at_spin, most_steady_lift, residual, steady_rates,
    steady_sink, verdict, verdict_with,
};

const MG: f64 = 1.776 * 9.81;

fn row(name: &str, v: &Verdict) {
    println!(
        "| {name} | {} | {:?} | [{:.4}, {:.4}, {:.4}, {:.4}] | [{:.4}, {:.4}, {:.4}] | {:.4} | {:.4} | {:.6} | {} |",
        v.feasible,
        v.mode,
        v.thrusts[0],
        v.thrusts[1],
        v.thrusts[2],
        v.thrusts[3],
        v.body_rate[0],
        v.body_rate[1],
        v.body_rate[2],
        v.spin_rate,
        v.tilt,
        v.margin,
        v.binding
    );
}

fn max_residual(v: &Verdict, p: &Params) -> f64 {
    // Evaluated again from scratch, not the verdict's own copy.
    residual(p, &v.thrusts, v.body_rate).iter().fold(0.0, |m, r| m.max(r.abs()))
}

/// Healthy: by symmetry (all four rotors alike and the margin is the smallest headroom), T_i = m g / 4 =
/// 4.35564 N, ω = 0 (static hover: τ = 0 needs T₁ = T₃, T₂ = T₄, T₁ + T₃ = T₂ + T₄; any tilt would need
/// Σ T > m g), margin 1 − m g / (4 T_max) = 1 − 4.35564 / 9.5 = 0.541512.
#[test]
fn healthy_is_static_hover_at_a_quarter_of_the_weight() {
    for p in [PAPER_002, Params { layout: airframe::Layout::X, ..PAPER_002 }, PAPER_001] {
        let v = verdict(&p, [1.0; 4]);
        row("healthy", &v);
        let w = p.mass * p.gravity;
        assert!(v.feasible && v.static_hover && v.mode == Mode::FourRotors, "{v:?}");
        for t in v.thrusts {
            assert!((t - w / 4.0).abs() < 1e-9, "{v:?}");
        }
        assert!((v.margin - (1.0 - w / (4.0 * p.max_rotor_thrust))).abs() < 1e-12, "{v:?}");
        assert!(v.spin_rate < 1e-12 && v.tilt == 0.0);
    }
}

/// Rotor 1 lost, plus, h neglected. Mueller & D'Andrea's single-loss solution keeps the two rotors beside the
/// lost one equal; here T₂ = T₄ = T, T₃ = a (the opposite rotor). Then τ_x = 0, τ_y = l a,
/// τ_z = k (a − 2T), so
///   r = k (a − 2T) / D_z  (< 0: rotor 1 was a clockwise rotor pushing +z),  c = ΔJ r,
///   p = −c l a / (D² + c²),  q = D l a / (D² + c²),
///   vertical: (2T + a) |r| / √(r² + l² a² / (D² + c²)) = m g.
/// For a given a, the vertical equation fixes T (one scalar equation, bisection below); the margin
/// 1 − T / T_max is best at the a that minimises T(a) (golden section below). No simpler closed form: the
/// opposite rotor's best thrust is an optimum of this one-parameter family, not a root. (If a = 0 the family
/// degenerates to the two-opposite static spin, T = m g / 2, r = −k m g / D_z = −19.91 rad/s; the optimum
/// uses the opposite rotor and lowers T.)
fn single_loss_by_hand(p: &Params) -> (f64, f64, [f64; 3]) {
    let l = p.arm_length;
    let k = p.yaw_moment_coefficient;
    let d = p.rotational_damping[0];
    let dz = p.rotational_damping[2];
    let dj = p.inertia[2] - p.inertia[0];
    let w = p.mass * p.gravity;
    let rates = |a: f64, t: f64| {
        let r = k * (a - 2.0 * t) / dz;
        let c = dj * r;
        let den = d * d + c * c;
        [-c * l * a / den, d * l * a / den, r]
    };
    let vertical = |a: f64, t: f64| {
        let [pp, q, r] = rates(a, t);
        (2.0 * t + a) * r.abs() / (r * r + pp * pp + q * q).sqrt() - w
    };
    // T(a): the smallest T > a/2 with vertical = 0. vertical < 0 just above a/2 (r → 0), > 0 for large T.
    let t_of = |a: f64| {
        let (mut lo, mut hi) = (a / 2.0 + 1e-9, w);
        assert!(vertical(a, lo) < 0.0 && vertical(a, hi) > 0.0);
        for _ in 0..200 {
            let m = 0.5 * (lo + hi);
            if vertical(a, m) < 0.0 { lo = m } else { hi = m }
        }
        0.5 * (lo + hi)
    };
    // Golden section for the minimum of T(a) over a in [0, 9]; then the optimum is checked interior.
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a0, mut a1) = (0.0, 9.0);
    for _ in 0..200 {
        let x1 = a1 - g * (a1 - a0);
        let x2 = a0 + g * (a1 - a0);
        if t_of(x1) < t_of(x2) { a1 = x2 } else { a0 = x1 }
    }
    let a = 0.5 * (a0 + a1);
    let t = t_of(a);
    (a, t, rates(a, t))
}

#[test]
fn single_loss_matches_the_hand_reduction_without_rotor_inertia() {
    let p = Params { rotor_inertia: 0.0, ..PAPER_002 };
    let (a, t, w) = single_loss_by_hand(&p);
    let v = verdict(&p, [0.0, 1.0, 1.0, 1.0]);
    row("rotor 1 lost, J_r = 0", &v);
    println!("by hand: T3 = {a:.9}, T2 = T4 = {t:.9}, omega = {w:?}");
    assert!(v.feasible && v.mode == Mode::ThreeRotors && !v.static_hover, "{v:?}");
    // The objective (margin) agrees to round-off; the flat optimum's location to 1e-6.
    assert!((v.margin - (1.0 - t / p.max_rotor_thrust)).abs() < 1e-9, "{} vs {}", v.margin, 1.0 - t / 9.5);
    assert!((v.thrusts[1] - t).abs() < 1e-6 && (v.thrusts[3] - t).abs() < 1e-6, "{v:?} vs {t}");
    assert!((v.thrusts[2] - a).abs() < 1e-6, "opposite rotor {} vs {a}", v.thrusts[2]);
    for i in 0..3 {
        assert!((v.body_rate[i] - w[i]).abs() < 1e-6, "omega {:?} vs {w:?}", v.body_rate);
    }
    let tilt = (w[2].abs() / (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt()).acos();
    assert!((v.tilt - tilt).abs() < 1e-6);
    assert!(max_residual(&v, &p) < 1e-9);
}

/// Each single complete loss, with the rotors' angular momentum: feasible relaxed hover on three rotors,
/// the equations satisfied to 1e-9; the spin turns against the lost rotor's reaction (rotor 1, 3 clockwise:
/// r < 0; rotor 2, 4: r > 0), the two neighbours of the lost rotor carry the most, equal, and the margin is the
/// same for the two rotors of one spin direction (the plus layout maps 1 → 3 by a half turn about z).
#[test]
fn every_single_loss_is_a_relaxed_hover() {
    let p = PAPER_002;
    let mut margins = [0.0; 4];
    for lost in 0..4 {
        let mut e = [1.0; 4];
        e[lost] = 0.0;
        let v = verdict(&p, e);
        row(&format!("rotor {} lost", lost + 1), &v);
        assert!(v.feasible && v.mode == Mode::ThreeRotors && !v.static_hover, "{v:?}");
        assert!(max_residual(&v, &p) < 1e-9, "{v:?}");
        let (left, right, opposite) = ((lost + 1) % 4, (lost + 3) % 4, (lost + 2) % 4);
        assert!((v.thrusts[left] - v.thrusts[right]).abs() < 1e-6, "{v:?}");
        assert!(v.thrusts[opposite] > 1.0 && v.thrusts[opposite] < v.thrusts[left], "{v:?}");
        assert_eq!(v.body_rate[2].signum(), -airframe::SPIN[lost], "{v:?}");
        assert!(v.tilt > 0.1 && v.tilt < 0.6, "{v:?}");
        margins[lost] = v.margin;
    }
    assert!((margins[0] - margins[2]).abs() < 1e-9 && (margins[1] - margins[3]).abs() < 1e-9, "{margins:?}");
}

/// Two opposite rotors lost (1 and 3): τ_y = 0, τ_x = l (T₄ − T₂), τ_z = −k (T₂ + T₄). Any solution has
/// T₂ + T₄ = m g / cos(tilt) ≥ m g, so max(T₂, T₄) ≥ m g / 2 = 8.71128 N, with equality exactly at
/// T₂ = T₄ = m g / 2, p = q = 0 (τ_x = 0), r = −k m g / D_z = −0.016 · 17.42256 / 0.014 = −19.9115 rad/s:
/// a static hover spinning about body z. Feasible iff T_max ≥ m g / 2; margin 1 − m g / (2 T_max) = 0.083023
/// at 9.5 N.
#[test]
fn two_opposite_lost_needs_half_the_weight_per_rotor() {
    let e = [0.0, 1.0, 0.0, 1.0];
    let v = verdict(&PAPER_002, e);
    row("rotors 1, 3 lost", &v);
    assert!(v.feasible && v.static_hover && v.mode == Mode::TwoOpposite, "{v:?}");
    assert!((v.thrusts[1] - MG / 2.0).abs() < 1e-9 && (v.thrusts[3] - MG / 2.0).abs() < 1e-9);
    assert!((v.body_rate[2] + 0.016 * MG / 0.014).abs() < 1e-9 && v.body_rate[0].abs() < 1e-12);
    assert!((v.margin - (1.0 - MG / (2.0 * 9.5))).abs() < 1e-12);
    for (factor, feasible) in [(1.0 + 1e-6, true), (1.0 - 1e-6, false)] {
        let p = Params { max_rotor_thrust: MG / 2.0 * factor, ..PAPER_002 };
        let v = verdict(&p, e);
        assert_eq!(v.feasible, feasible, "T_max = {}: {v:?}", p.max_rotor_thrust);
        // The other pair alike.
        assert_eq!(verdict(&p, [1.0, 0.0, 1.0, 0.0]).feasible, feasible);
    }
}

/// Two adjacent rotors lost (1 and 2; 3 rear and 4 left remain): τ_x = l T₄, τ_y = l T₃, τ_z = k (T₃ − T₄).
/// By hand, no relaxed hover within 9.5 N: the vertical equation needs T₃ + T₄ ≥ m g, so with Tᵢ ≤ T_max,
/// |T₃ − T₄| ≤ 2 T_max − m g = 1.5774 N and |r| = k |T₃ − T₄| / D_z ≤ r_max = 1.8027 rad/s. The coupling
/// c = ΔJ r + h is then at most c_max = ΔJ r_max + J_r Ω_max = 0.1087 (|h| ≤ J_r Ω_max: rotors 3 and 4 spin
/// opposite ways), while |(p, q)| = l √(T₃² + T₄²) / √(D² + c²) ≥ l (m g/√2) / √(D² + c_max²) = 33.9 rad/s.
/// So cos tilt ≤ r_max / √(r_max² + 33.9²) = 0.053 and (T₃ + T₄) cos tilt ≤ 2 · 9.5 · 0.053 ≈ 1.0 N, far below
/// m g = 17.4 N. The precession term ΔJ r [q, −p] and the damping cannot balance the two rotors' roll and
/// pitch torques because the yaw rate that would make the precession strong needs a thrust difference
/// the limits do not allow. (Mueller & D'Andrea, IJRR 2016, report two-adjacent and three-lost relaxed hover
/// in simulation for their vehicle; on this airframe the equations say no.) Without the limits the oracle's
/// best steady state is nearly the one-rotor relaxed hover: one rotor at ≈ 18.6 N, the other ≈ 3 N; it becomes
/// feasible from T_max ≈ 18.46 N (bisection, printed).
#[test]
fn two_adjacent_lost_is_infeasible_on_this_airframe() {
    let p = PAPER_002;
    let tmax = p.max_rotor_thrust;
    let (l, k, d, dz) = (p.arm_length, p.yaw_moment_coefficient, p.rotational_damping[0], p.rotational_damping[2]);
    let dj = p.inertia[2] - p.inertia[0];
    let r_max = k * (2.0 * tmax - MG) / dz;
    let c_max = dj * r_max + p.rotor_inertia * p.max_rotor_speed;
    let pq_min = l * (MG / 2f64.sqrt()) / (d * d + c_max * c_max).sqrt();
    let cos_max = r_max / (r_max * r_max + pq_min * pq_min).sqrt();
    println!(
        "two adjacent by hand: r_max {r_max:.4}, c_max {c_max:.4}, |pq| >= {pq_min:.2}, cos tilt <= {cos_max:.4}, lift <= {:.3} N",
        2.0 * tmax * cos_max
    );
    assert!(2.0 * tmax * cos_max < MG / 10.0);
    for e in [[0.0, 0.0, 1.0, 1.0], [1.0, 0.0, 0.0, 1.0], [1.0, 1.0, 0.0, 0.0], [0.0, 1.0, 1.0, 0.0]] {
        let v = verdict(&p, e);
        row(&format!("lost {e:?}"), &v);
        assert!(!v.feasible && v.margin < -0.5, "{v:?}");
        assert!(max_residual(&v, &p) < 1e-9, "the limit-free best is a true steady state: {v:?}");
    }
    // One rotor alone (rotor 3): τ = [0, l T₃, k T₃], so r = k T₃ / D_z and cos tilt = r / √(r² + l² T₃² /
    // (D² + c²)); lifting m g needs T₃ ≈ 19.5 N (c ≈ 0.52 with h = −J_r Ω₃), twice T_max: infeasible.
    let one = verdict(&p, [0.0, 0.0, 1.0, 0.0]);
    row("only rotor 3", &one);
    assert!(!one.feasible && one.mode == Mode::OneRotor && max_residual(&one, &p) < 1e-9, "{one:?}");
    assert!(one.thrusts[2] > 18.0 && one.thrusts[2] < 21.0, "{one:?}");
    let need = min_max_rotor_thrust(&p, [0.0, 0.0, 1.0, 1.0], 9.5, 40.0, 1e-3).unwrap();
    let at = verdict(&Params { max_rotor_thrust: need, ..p }, [0.0, 0.0, 1.0, 1.0]);
    println!("two adjacent lost: feasible from T_max = {need:.3} N");
    row("rotors 1, 2 lost at that T_max", &at);
    assert!(need > 1.9 * p.max_rotor_thrust && at.feasible && at.mode == Mode::TwoAdjacent);
}

/// Sequential faults. (a) The rotor opposite the later loss at 50 %, then the loss: rotor 2 at 50 %, rotor 4
/// lost, e = [1, 0.5, 1, 0]. Rotors 1 and 3 alone could carry m g as the two-opposite static spin, 8.71 N
/// each of 9.5 N (margin 0.083, test above); the best steady state also uses the half rotor and is a relaxed
/// hover on three rotors with all three at the same headroom, better than 0.083.
/// The literal e = [1, 1, 0.5, 0] has the half rotor (3) *beside* the lost one (4): the pair 1–3 cannot carry
/// m g (T₃ ≤ 4.75 N) and 2–4 has 4 lost, so only a three-rotor relaxed hover could; the oracle finds none within
/// the limits (the best would need rotor 1 at ≈ 10.1 N > 9.5 N): infeasible.
/// (b) A neighbour of the later loss at 80 %: e = [0.8, 1, 1, 0] (rotor 1 beside the lost 4): feasible on three
/// rotors, rotor 1 carrying less (≈ 6.4 N of 7.6 N) and the opposite rotor 3 more (≈ 8.3 N), both with the same
/// headroom; the other neighbour at 80 % (e = [1, 1, 0.8, 0]) likewise.
#[test]
fn sequential_faults() {
    let p = PAPER_002;
    let opts_fine = Options { grid: [1, 2000, 120, 30], starts: 6, ..Options::default() };

    let a = verdict(&p, [1.0, 0.5, 1.0, 0.0]);
    row("rotor 2 at 50 %, rotor 4 lost", &a);
    assert!(a.feasible && a.mode == Mode::ThreeRotors && a.margin > 1.0 - MG / (2.0 * 9.5), "{a:?}");
    assert!((a.headroom[0] - a.headroom[1]).abs() < 1e-6 && (a.headroom[0] - a.headroom[2]).abs() < 1e-6);
    assert!(max_residual(&a, &p) < 1e-9);

    let literal = verdict(&p, [1.0, 1.0, 0.5, 0.0]);
    row("rotor 3 at 50 %, rotor 4 lost", &literal);
    assert!(!literal.feasible, "{literal:?}");
    let fine = verdict_with(&p, [1.0, 1.0, 0.5, 0.0], &opts_fine);
    assert!(!fine.feasible && (fine.margin - literal.margin).abs() < 1e-6, "{fine:?}");

    for e in [[0.8, 1.0, 1.0, 0.0], [1.0, 1.0, 0.8, 0.0]] {
        let b = verdict(&p, e);
        row(&format!("{e:?}"), &b);
        assert!(b.feasible && b.mode == Mode::ThreeRotors && b.margin > 0.05, "{b:?}");
        assert!(max_residual(&b, &p) < 1e-9);
        let fine = verdict_with(&p, e, &opts_fine);
        assert!((fine.margin - b.margin).abs() < 1e-6, "{fine:?} vs {b:?}");
    }
}

/// The smallest T_max for a single complete loss. Without rotor inertia it is, by the hand reduction above,
/// the smallest T(a) (T_max does not enter the equations then, only the limits). With rotor inertia the rotor
/// speeds Ω_max √(T/T_max) grow as T_max falls, so bisect. The flown campaigns
/// (docs/studies/rotor_loss_campaign.md) survive down to 8.75 N, which must not be below the oracle's limit.
/// Issue 27 asks for within 10 % of it (8.07 N); not met: QuadFaultTolerant now flies this equilibrium
/// below 0.9 T_max of headroom (fmu-fault-tolerant/tests/close_to_the_limit.rs), which cuts the loss at 8.5 N
/// but not inside the 1 m band. The gap is printed as a share of the limit (measured 19 %).
/// The smallest max_rotor_thrust a complete loss of rotor 1 in hover is survived at, told and not told
/// (0.25 N grid, docs/studies/rotor_loss_campaign.md).
const FLOWN: f64 = 8.75;

#[test]
fn smallest_max_rotor_thrust_for_a_single_loss() {
    let e = [0.0, 1.0, 1.0, 1.0];
    let p0 = Params { rotor_inertia: 0.0, ..PAPER_002 };
    let (_, t, _) = single_loss_by_hand(&p0);
    let limit0 = min_max_rotor_thrust(&p0, e, 5.0, 9.5, 1e-6).unwrap();
    println!("J_r = 0: smallest T_max {limit0:.6} N (by hand {t:.6} N)");
    assert!((limit0 - t).abs() < 2e-6);

    let limit = min_max_rotor_thrust(&PAPER_002, e, 5.0, 9.5, 1e-4).unwrap();
    println!(
        "PAPER_002: smallest T_max for a single loss {limit:.4} N; flown down to {FLOWN} N: gap {:.4} N ({:.1} % of the limit)",
        FLOWN - limit,
        100.0 * (FLOWN - limit) / limit
    );
    assert!(limit < FLOWN, "{limit}");
    let v = verdict(&Params { max_rotor_thrust: limit, ..PAPER_002 }, e);
    row("rotor 1 lost at the smallest T_max", &v);
    assert!(v.feasible && v.margin < 2e-5);
    assert!(!verdict(&Params { max_rotor_thrust: limit - 2e-4, ..PAPER_002 }, e).feasible);
}

/// J_x ≠ J_y takes the scan for the yaw rate; the solution still satisfies the full equations.
#[test]
fn unequal_roll_and_pitch_inertia() {
    let p = Params { inertia: [0.0296, 0.0330, 0.0566], ..PAPER_002 };
    let v = verdict(&p, [0.0, 1.0, 1.0, 1.0]);
    row("rotor 1 lost, J_y = 0.033", &v);
    assert!(v.feasible && v.mode == Mode::ThreeRotors, "{v:?}");
    assert!(max_residual(&v, &p) < 1e-9, "{v:?}");
    // Every rate steady_rates returns is an equilibrium of the given thrusts.
    for w in steady_rates(&p, &v.thrusts) {
        let r = residual(&p, &v.thrusts, w);
        assert!(r[1..].iter().all(|x| x.abs() < 1e-9), "{r:?}");
    }
}

#[test]
fn nothing_left_and_too_weak() {
    let v = verdict(&PAPER_002, [0.0; 4]);
    assert!(!v.feasible && v.mode == Mode::None);
    let v = verdict(&Params { max_rotor_thrust: 4.0, ..PAPER_002 }, [1.0; 4]);
    assert!(!v.feasible && v.binding.contains("below the weight"), "{v:?}");
}

/// The descent bound. Healthy, by hand: four equal thrusts at T_max balance every torque (ω = 0,
/// level), so the most lift is 4 T_max and the sink 0. A single loss has a steady hover, so its most
/// lift is at least the weight. Two adjacent rotors lost have none (the oracle's verdict above): the
/// most steady lift falls short of the weight, by more than the 0.25 N the translational drag gives at
/// the crash speed (1 m/s), so no steady descent touches down without a crash.
#[test]
fn the_slowest_steady_descent() {
    let p = PAPER_002;
    let weight = p.mass * p.gravity;
    let healthy = most_steady_lift(&p, [1.0; 4], 10);
    assert!((healthy - 4.0 * p.max_rotor_thrust).abs() < 1e-9, "{healthy}");
    assert_eq!(steady_sink(&p, healthy), 0.0);
    let single = most_steady_lift(&p, [0.0, 1.0, 1.0, 1.0], 40);
    assert!(single >= weight, "a single loss has a steady hover: {single}");
    let adjacent = most_steady_lift(&p, [0.0, 0.0, 1.0, 1.0], 40);
    let sink = steady_sink(&p, adjacent);
    println!("rotors 1, 2 lost: most steady lift {adjacent:.3} N of {weight:.3} N, slowest steady sink {sink:.2} m/s");
    assert!(sink > 1.0, "{sink}");
}

/// The quasi-steady bound with the spin held. Healthy and level (r = 0, four equal thrusts: no
/// torque) it is 4 T_max, as the steady one. Rotor 2 lost and rotor 1 at 0.59 (just below the
/// three-rotor limit; the most steady lift, at |r| ≈ 12.9 rad/s, falls 0.18 N short of the weight):
/// held at the spin of its best steady state the bound is at least the most steady lift (that
/// state is on the grid), and with the spin a single loss builds in its first two seconds
/// (8 rad/s, in the sense of that steady spin, +z here) it is far below the weight (measured
/// 12.4 N of 17.4 N on a 24-level grid: the roll and pitch rates the torque needs, |τ| / |c|,
/// tilt the thrust by ≈ 0.8 rad) — why a partial loss that comes 1-2 s after a complete one sinks
/// fast whatever the law does, feasible or not. (Held faster than the yaw balance gives, the
/// bound exceeds the weight — measured 21.4 N at the best of 0.5-15 rad/s — but the spin decays
/// towards that balance in J_z / D_z.)
#[test]
fn the_lift_at_a_held_spin() {
    let p = PAPER_002;
    let weight = p.mass * p.gravity;
    let level = most_lift_at_spin(&p, [1.0; 4], 0.0, 10);
    assert!((level - 4.0 * p.max_rotor_thrust).abs() < 1e-9, "{level}");
    let e = [0.59, 0.0, 1.0, 1.0];
    let steady = most_steady_lift(&p, e, 24);
    assert!(steady < weight && steady > weight - 0.5, "{steady}");
    let fast = (1..=30).map(|k| most_lift_at_spin(&p, e, 0.5 * k as f64, 24)).fold(0.0, f64::max);
    assert!(fast >= steady - 1e-9, "held spin {fast} N against the steady {steady} N");
    let slow = most_lift_at_spin(&p, e, 8.0, 24);
    println!("rotor 2 lost, rotor 1 at 0.59: steady {steady:.2} N, at 8 rad/s {slow:.2} N, best held spin {fast:.2} N");
    assert!(slow < weight - 4.0, "{slow}");
}
