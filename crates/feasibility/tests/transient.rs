//! The spin-up transient's altitude-loss bound (`feasibility::transient`) against hand-derived
//! numbers, PAPER_002 (tests/oracle.rs has the airframe's numbers: m g = 17.42256 N, J_z = 0.0566
//! kg m², D_z = 0.014 N m s, k = 0.016 m, J_r Ω_max = 0.06 N m s, D_t,z = 0.25 N s/m, rotor lag
//! τ_m = 0.02 s, T_h = m g / 4 = 4.35564 N).
//!
//! `cargo test --release -p feasibility --test transient -- --nocapture` prints the limit.

use airframe::{PAPER_002, Params};
use feasibility::{
    TransientOptions, greedy_transient_loss, lift_at_spin_bound, min_max_rotor_thrust, spin_bound,
    transient_loss_bound, transient_thrust_limit,
};

const MG: f64 = 1.776 * 9.81;

/// Rotor 1 lost: the neighbours (s = −1) spin the body about −z. τ = J_z / D_z = 4.042857 s,
/// β = D_z J_r Ω_max / J_z = 0.0148410 N m. At t = 0 only the rotors' momentum moves the spin:
/// h_max = 2 J_r Ω_max = 0.12 N m s (neighbours at full speed, the other two stopped), so
/// r̄(0) = 0.12 / 0.0566 = 2.120141 rad/s. Later
/// r̄(t) = [−g_min τ (1 − e^{−t/τ}) + h_max] / J_z with
/// g_min = 2 φ_min − 2 (k T_max − β), φ_min = −β² / (4 k T_max) (rotor 3, and the lost rotor's
/// decaying thrust): at T_max = 9.5 N, 6.425196 rad/s at 1 s and 14.461694 rad/s at 4 s (by hand,
/// from these formulas); the fastest spin-up alone, r_∞ (1 − e^{−t/τ}) + (h_max/J_z) e^{−t/τ}
/// with r_∞ = 2 k T_max / D_z = 21.714 rad/s, is 6.413856 and 14.429183 (the φ_min terms
/// add 0.01–0.03 rad/s).
#[test]
fn the_spin_bound_is_the_fastest_spin_up() {
    for (t, want) in [(0.0, 2.120141342756184), (1.0, 6.42519604095069), (4.0, 14.46169386961443)] {
        let r = spin_bound(&PAPER_002, 0, t).unwrap();
        println!("r̄({t} s) = {r:.6} rad/s");
        assert!((r - want).abs() < 1e-9, "t {t}: {r} vs {want}");
    }
    // Every lost rotor alike on the plus airframe (the spin the other way for rotors 2 and 4).
    for lost in 1..4 {
        assert!((spin_bound(&PAPER_002, lost, 1.0).unwrap() - 6.42519604095069).abs() < 1e-9);
    }
    let unequal = Params { inertia: [0.03, 0.0296, 0.0566], ..PAPER_002 };
    assert!(spin_bound(&unequal, 0, 1.0).is_none());
}

/// Without spin the opposite rotor cannot lift: at r = 0 the roll/pitch equilibrium is
/// ω_xy = A⁻¹ τ with A invertible (D > 0), so ω points along body z only for τ = 0, i.e. T₂ = T₄
/// and T₃ = 0: L*(0) = 2 T_max. With the spin it grows. At r = −12 rad/s (9.5 N), neighbours at
/// T_max and the opposite rotor at x (by hand: h = J_r Ω_max (2 − √(x/9.5)), c = 0.027 (−12) + h,
/// |ω_xy| = l x / √(D² + c²), lift = (19 + x) 12 / √(144 + |ω_xy|²)), a scan of x in 1 mN steps
/// gives the largest lift 21.47702 N at x = 6.134 N: the search finds the same.
#[test]
fn the_lift_at_a_spin() {
    for tmax in [9.5, 8.25] {
        let p = Params { max_rotor_thrust: tmax, ..PAPER_002 };
        let l0 = lift_at_spin_bound(&p, 0, 0.0, 16);
        assert!((l0 - 2.0 * tmax).abs() < 1e-9, "{l0}");
    }
    let l12 = lift_at_spin_bound(&PAPER_002, 0, -12.0, 16);
    println!("L*(−12 rad/s) = {l12:.4} N");
    assert!((l12 - 21.47702).abs() < 1e-4, "{l12}");
    // A finer grid changes the refined maximum by less than 1e-6 N.
    assert!((lift_at_spin_bound(&PAPER_002, 0, -12.0, 32) - l12).abs() < 1e-6);
}

/// No yaw moment and no rotor inertia: the body never spins (r̄ = 0), the lift is 2 T_max, and
/// the lag credit is 2 T_h e^{−t/τ_m}. At T_max = 8 N the deficit is Δ = m g − 16 = 1.42256 N, and
/// m v̇ + D v = −Δ + 2 T_h e^{−t/τ_m} from rest (a = D/m) gives
/// z(t) = −(Δ/D)(t − (1 − e^{−a t})/a) + (2 T_h/m)/(a − 1/τ_m) (τ_m (1 − e^{−t/τ_m}) − (1 − e^{−a t})/a):
/// z(2 s) = −1.292142 m (by hand). Not recovered within a 2 s horizon.
#[test]
fn without_spin_the_loss_is_the_deficit_through_the_drag() {
    let p = Params { yaw_moment_coefficient: 0.0, rotor_inertia: 0.0, max_rotor_thrust: 8.0, ..PAPER_002 };
    assert_eq!(spin_bound(&p, 0, 3.0), Some(0.0));
    let b = transient_loss_bound(&p, 0, &TransientOptions { horizon: 2.0, ..Default::default() }).unwrap();
    println!("{b:?}");
    assert!(!b.recovered && (b.loss - 1.2921418235861568).abs() < 1e-6, "{b:?}");
    assert!(b.weight_carried_at.is_infinite());
}

/// Issue 27's question. Measured (this test, default options): the bound loses nothing at 8.75 N
/// (2 T_max > m g), 0.248 m at 8.5 N (the weight carried from 1.89 s, at r̄ = 8.6 rad/s),
/// 1.516 m at 8.25 N and 2.890 m at 8.07 N = 1.1 × the oracle's steady limit (7.34 N); the 1 m
/// band holds down to 8.336 N for every lost rotor. So under the model's assumptions no law keeps a
/// complete loss at 8.07 N within 1 m: the 10 % target is out of reach with the 1 m band.
#[test]
fn no_law_keeps_the_loss_within_1_m_below_8_35_n() {
    let o = TransientOptions::default();
    let at = |tmax: f64| transient_loss_bound(&Params { max_rotor_thrust: tmax, ..PAPER_002 }, 0, &o).unwrap();
    for (tmax, lo, hi) in [(8.75, 0.0, 1e-12), (8.5, 0.23, 0.27), (8.25, 1.45, 1.6), (8.07, 2.75, 3.05)] {
        let b = at(tmax);
        println!("T_max {tmax} N: {b:?}");
        assert!(b.recovered && b.loss >= lo && b.loss <= hi, "{tmax}: {b:?}");
    }
    let steady = min_max_rotor_thrust(&PAPER_002, [0.0, 1.0, 1.0, 1.0], 5.0, 9.5, 1e-3).unwrap();
    for lost in 0..4 {
        let limit = transient_thrust_limit(&PAPER_002, lost, 1.0, (7.3, 9.5), 1e-3, &o).unwrap();
        println!(
            "rotor {} lost: the 1 m band needs T_max ≥ {limit:.3} N (steady limit {steady:.3} N, × {:.3})",
            lost + 1,
            limit / steady
        );
        assert!((8.3..8.4).contains(&limit) && limit > 1.1 * steady, "{limit} {steady}");
        assert!(2.0 * limit < MG, "below m g / 2: the transient binds, not the neighbours alone");
    }
}

/// A strategy in the bound's own model (`greedy_transient_loss`, 5 ms steps, a 6-level thrust
/// grid) loses at least what the bound says, and not much more. Measured: 0.420 m at 8.5 N,
/// 2.313 m at 8.25 N, 4.854 m at 8.07 N, 0 at 8.75 N; the 1 m band from 8.401 N (bisection to
/// 1 mN), against the bound's 8.336 N. So the model's best strategy needs 8.336–8.401 N.
#[test]
fn a_strategy_in_the_model_brackets_the_bound() {
    let o = TransientOptions::default();
    let g = TransientOptions { levels: 6, dt: 5e-3, ..o };
    for (tmax, want) in [(8.75, 0.0), (8.5, 0.420), (8.25, 2.313), (8.07, 4.854)] {
        let p = Params { max_rotor_thrust: tmax, ..PAPER_002 };
        let bound = transient_loss_bound(&p, 0, &o).unwrap();
        let flown = greedy_transient_loss(&p, 0, &g).unwrap();
        println!("T_max {tmax} N: bound {:.3} m, greedy strategy {:.3} m", bound.loss, flown.loss);
        assert!(flown.recovered && flown.loss >= bound.loss - 1e-9, "{tmax}: {flown:?} vs {bound:?}");
        assert!((flown.loss - want).abs() < 0.01, "{tmax}: {flown:?}");
    }
    let within =
        |t: f64| greedy_transient_loss(&Params { max_rotor_thrust: t, ..PAPER_002 }, 0, &g).unwrap().loss <= 1.0;
    let (mut a, mut b) = (8.38, 8.43);
    assert!(!within(a) && within(b));
    while b - a > 1e-3 {
        let m = 0.5 * (a + b);
        if within(m) { b = m } else { a = m }
    }
    println!("the greedy strategy keeps the 1 m band from {b:.3} N");
    assert!((b - 8.401).abs() < 0.005, "{b}");
}

// ---------------------------------------------------------------------------------------------
// The general fault (`transient_loss_bound_from`) and two faults (`double_fault_transient`)
// ---------------------------------------------------------------------------------------------

use feasibility::{
    DoubleFaultOptions, FaultStart, StartKind, double_fault_transient, lift_at_spin_bound_with, residual, steady_rates,
    steady_states, transient_loss_bound_from,
};

/// `L*` with any effectiveness. With the spin held at 0 the rates' equilibrium ω_xy = A⁻¹ τ tilts
/// ω off the body axis unless τ_x = τ_y = 0, so L*(0) is the largest ΣT with opposite rotors
/// equal (T₁ = T₃, T₂ = T₄): rotor 1 lost and rotor 2 at 60 %: T₃ = T₁ = 0, T₂ = T₄ ≤ 5.7, 11.4 N
/// (by hand). The search finds 10.6875 N = 11.4 · 15/16, the next grid point: at exactly r = 0,
/// τ_x = τ_y = 0 holds at the grid's top point only up to the allocation's rounding, a rounding-sized
/// ω_xy tilts ω by 90° there, and no single-rotor move of the pattern search keeps τ_xy = 0. (The
/// bound reads its spin grid rounded outward, so ±spin_step is read with r = 0.) One rotor at 0 is
/// `lift_at_spin_bound`.
#[test]
fn the_lift_at_a_spin_with_partial_rotors() {
    let l = lift_at_spin_bound_with(&PAPER_002, [0.0, 0.6, 1.0, 1.0], 0.0, 16);
    assert!(l <= 11.4 + 1e-9 && (l - 11.4 * 15.0 / 16.0).abs() < 1e-9, "{l}");
    for r in [-12.0, -5.0, 3.0] {
        let a = lift_at_spin_bound_with(&PAPER_002, [0.0, 1.0, 1.0, 1.0], r, 16);
        assert_eq!(a, lift_at_spin_bound(&PAPER_002, 0, r, 16), "{r}");
    }
}

/// A partial fault on every rotor, without yaw moment or rotor inertia (so r ≡ 0): T_max = 5 N at
/// 80 % leaves 4 × 4 = 16 N, Δ = m g − 16 = 1.42256 N short. From hover (4.35564 N each) each rotor
/// decays to its 4 N limit through the lag: the credit is twice the excess,
/// 2 · 4 · 0.35564 e^{−t/τ_m} = 2 Δ e^{−t/τ_m}, and the vertical equation is the one of
/// `without_spin_the_loss_is_the_deficit_through_the_drag` with 2 T_h replaced by 2 Δ:
/// z(2 s) = −1.406294 m (by hand).
#[test]
fn a_partial_fault_loses_the_deficit_less_the_lag_credit() {
    let p = Params { yaw_moment_coefficient: 0.0, rotor_inertia: 0.0, max_rotor_thrust: 5.0, ..PAPER_002 };
    let start = FaultStart { thrusts: [p.hover_thrust_per_rotor(); 4], spin: 0.0 };
    let o = TransientOptions { horizon: 2.0, ..Default::default() };
    let b = transient_loss_bound_from(&p, [0.8; 4], &start, &o).unwrap();
    println!("{b:?}");
    assert!(!b.recovered && (b.loss - 1.4062937154952042).abs() < 1e-6, "{b:?}");
    // The no-spin single loss through the general function: the hand-worked 1.292142 m.
    let q = Params { max_rotor_thrust: 8.0, ..p.clone() };
    let h = FaultStart { thrusts: [q.hover_thrust_per_rotor(); 4], spin: 0.0 };
    let b = transient_loss_bound_from(&q, [0.0, 1.0, 1.0, 1.0], &h, &o).unwrap();
    assert!(!b.recovered && (b.loss - 1.2921418235861568).abs() < 1e-6, "{b:?}");
    assert!((b.loss - transient_loss_bound(&q, 0, &o).unwrap().loss).abs() < 1e-6);
}

/// The general bound with one complete loss from hover (e one rotor at 0, r₀ = 0, thrusts m g / 4)
/// is the single-loss bound of the module docs' model, computed as stated: the lift credited is the
/// best L* over every grid spin in [r_min(t), r_max(t)] up to t, and the lost rotor's decaying
/// thrust enters the spin terms through the lag (∫ ≤ x τ_m) instead of at T_h for all time. So it is
/// `transient_loss_bound` itself (its special case, one computation). Measured: 0.248 m at 8.5 N,
/// 1.516 m at 8.25 N, 2.890 m at 8.07 N; 0 at 8.75 N. The spin range at the loss
/// is the hand-worked r̄(0) = 2 J_r Ω_max / J_z = 2.1201 rad/s plus the lost rotor's h.
#[test]
fn the_general_bound_from_hover_is_the_single_loss_bound() {
    let o = TransientOptions::default();
    for (tmax, want) in [(8.75, 0.0), (8.5, 0.248), (8.25, 1.516), (8.07, 2.890)] {
        let p = Params { max_rotor_thrust: tmax, ..PAPER_002 };
        let h = FaultStart { thrusts: [p.hover_thrust_per_rotor(); 4], spin: 0.0 };
        for lost in 0..4 {
            let e: [f64; 4] = std::array::from_fn(|i| if i == lost { 0.0 } else { 1.0 });
            let g = transient_loss_bound_from(&p, e, &h, &o).unwrap();
            let single = transient_loss_bound(&p, lost, &o).unwrap();
            println!("T_max {tmax} N, rotor {} lost: general {:.3} m, single {:.3} m", lost + 1, g.loss, single.loss);
            assert!(g.recovered && (g.loss - want).abs() < 0.005, "{tmax} {lost}: {g:?}");
            assert!(g.loss <= single.loss + 1e-12 && single.loss - g.loss < 0.1, "{g:?} {single:?}");
        }
    }
}

/// The steady states of a single loss include the two-opposite static spin (Mueller & D'Andrea's
/// relaxed hover family ends there): T₂ = T₄ = m g / 2 = 8.71128 N, r = −k m g / D_z =
/// −19.911497 rad/s (by hand); healthy rotors include the hover at m g / 4 and no spin. Every state
/// found is an equilibrium of the crate's model (residual ≈ 0) within the limits.
#[test]
fn the_steady_states_of_a_fault() {
    let lost = steady_states(&PAPER_002, [0.0, 1.0, 1.0, 1.0], 12);
    assert!(lost.iter().any(|s| (s.spin + 19.911497142857144).abs() < 1e-6
        && (s.thrusts[1] - MG / 2.0).abs() < 1e-6
        && s.thrusts[2] == 0.0));
    let healthy = steady_states(&PAPER_002, [1.0; 4], 12);
    assert!(healthy.iter().any(|s| s.spin == 0.0 && s.thrusts.iter().all(|&t| (t - MG / 4.0).abs() < 1e-9)));
    for (e, states) in [([0.0, 1.0, 1.0, 1.0], &lost), ([1.0; 4], &healthy)] {
        assert!(states.len() > 100);
        for s in states.iter() {
            let w = steady_rates(&PAPER_002, &s.thrusts)[0];
            assert!((w[2] - s.spin).abs() < 1e-9);
            assert!(residual(&PAPER_002, &s.thrusts, w).iter().all(|x| x.abs() < 1e-6), "{s:?}");
            assert!((0..4).all(|i| s.thrusts[i] <= e[i] * PAPER_002.max_rotor_thrust + 1e-9), "{s:?}");
        }
    }
}

/// Rotor 1 lost, then rotor 2 at 65 % (T_max 9.5 N). The single loss's steady spins have
/// |r| ≥ 10.3 rad/s, out of reach 1 s after the loss (r̄(1 s) ≈ 6.43 rad/s,
/// `the_spin_bound_is_the_fastest_spin_up`), so the start is relaxed to any spin within reach and
/// thrusts within the limits: the bound still loses 0.646 m (measured). 4 s after, the steady
/// spins from −10.3 rad/s are within reach (14.5 rad/s): nothing need be lost. Rotor 1 at 60 %
/// then rotor 2 lost, 1 s apart: from the most favourable steady state within reach (spin ≈
/// −6.8 rad/s), 0.875 m (0.898 m from one of `steady_states`' two direction grids alone: the
/// sampled edge of the set within reach matters at the 0.02 m level); from the steady state with
/// no spin (also one of the first fault's), 27.6 m.
#[test]
fn two_faults_from_the_most_favourable_start() {
    let o = DoubleFaultOptions::default();
    let d = double_fault_transient(&PAPER_002, [0.0, 1.0, 1.0, 1.0], [0.0, 0.65, 1.0, 1.0], Some(1.0), &o).unwrap();
    println!("{d:?}");
    assert_eq!(d.start, StartKind::Reachable);
    assert!(d.steady_spins[1] < -10.0 && d.reachable_spins[0] > -6.5 && d.steady_states_in_reach == 0);
    assert!(d.bound.recovered && (d.bound.loss - 0.646).abs() < 0.005, "{d:?}");
    let d = double_fault_transient(&PAPER_002, [0.0, 1.0, 1.0, 1.0], [0.0, 0.65, 1.0, 1.0], Some(4.0), &o).unwrap();
    assert_eq!((d.start, d.bound.loss), (StartKind::Steady, 0.0), "{d:?}");
    let d = double_fault_transient(&PAPER_002, [0.6, 1.0, 1.0, 1.0], [0.6, 0.0, 1.0, 1.0], Some(1.0), &o).unwrap();
    println!("{d:?}");
    assert_eq!(d.start, StartKind::Steady);
    assert!(d.bound.recovered && (d.bound.loss - 0.875).abs() < 0.005, "{d:?}");
    assert!(d.spin_before > d.reachable_spins[0] - o.spin_bin && d.spin_before < -6.0, "{d:?}");
    // The start is the most favourable: from hover itself (a steady state of the first fault
    // too, r = 0) the loss is not smaller.
    let hover = FaultStart { thrusts: [MG / 4.0; 4], spin: 0.0 };
    let from_hover = transient_loss_bound_from(&PAPER_002, [0.6, 0.0, 1.0, 1.0], &hover, &o.transient).unwrap();
    println!("from hover: {from_hover:?}");
    assert!(from_hover.loss >= d.bound.loss, "{from_hover:?}");
    // The slowest start (the steady state of the first fault with the spin nearest 0) loses more.
    println!("slowest start {:.2} rad/s: {:?}", d.slowest_spin_before, d.slowest);
    assert!(d.slowest.loss >= d.bound.loss && d.slowest_spin_before.abs() <= d.spin_before.abs());
}
