//! Rotor fault detection and isolation from the measurements alone: a
//! model-based residual of the body torque and the thrust.
//!
//! The controller knows what it commanded; an internal first-order model of
//! the rotor lag gives the thrusts `T̂ᵢ` the rotors should make (three
//! models, for commands reaching the plant 0, 1 or 2 samples late; the
//! residual is taken against the closest, see [`DELAYS`]). The gyro,
//! differentiated between two fresh readings, gives the angular
//! acceleration, and the Euler equations turn it into the torque that acted:
//! `τ_m = J ω̇ + ω × (J ω + h_r e_z) + D ω`. The accelerometer's body-z
//! specific force gives the thrust that acted, `m a_z`. The residual
//! `ρ = [(τ_m − τ(T̂))_x / l, (τ_m − τ(T̂))_y / l, m a_z − Σ T̂]` is low-pass
//! filtered. A rotor that lost `δ` newton of thrust makes `ρ = −δ cᵢ` with
//! `cᵢ = [yᵢ/l, −xᵢ/l, 1]` (its roll/pitch lever and its share of the
//! thrust): the rotor whose column explains ρ best (least squares, one
//! fault at a time) is isolated, its effectiveness estimated as
//! `1 − δ/T̂ᵢ`, and a fault declared when that estimate stays below
//! `detection_threshold` for `detection_persistence`. Yaw is left out: the
//! rotors' spin-up reaction torque dominates it in transients.
//!
//! This is the residual form of the incremental (INDI) idea of Sun, de
//! Visser et al.: the measured angular acceleration carries what the model
//! does not know.

use airframe::{Params, SPIN, Vec3};
use serde::{Deserialize, Serialize};

use airframe::math::cross;

/// The detector's settings: QuadFaultTolerant's FMI parameters, declared here once.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, fmi2_cs::VariableGroup)]
pub struct DetectorConfig {
    /// Not told: a rotor is declared faulty (and the three-rotor law takes over without it) when its effectiveness estimate stays below this
    #[fmi(name = "detection_threshold", start = 0.6, range = (0.0, 1.0))]
    pub threshold: f64,
    /// Not told: ... for this long
    #[fmi(name = "detection_persistence", start = 0.015, unit = "s", range = (0.0, 1.0))]
    pub persistence: f64,
    /// Not told: time constant of the low-pass filter on the torque/thrust residual
    #[fmi(name = "detection_filter", start = 0.005, unit = "s", range = (1e-3, 1.0))]
    pub filter: f64,
    /// Not told: rotors expected to make less thrust than this are not judged
    #[fmi(name = "detection_min_thrust", start = 0.5, unit = "N", range = (0.0, 100.0))]
    pub min_thrust: f64,
    // Chosen on the DEV sample of tests/double_faults.rs (a dead or stuck pitch gyro read as a
    // rotor loss): a rotor loss makes the thrust residual drop by the thrust it lost, a failed
    // gyro axis makes a torque residual with no thrust deficit.
    /// Not told: a rotor is judged weakened (the reflex, the estimate, the declaration) only when the thrust residual (accelerometer z) shows at least this share of the thrust the torque/thrust fit says it lost (a rotor loss takes thrust; a failed gyro axis makes a torque residual without a thrust deficit); 0 = off
    #[fmi(name = "detection_thrust_consistency", start = 0.3, range = (0.0, 1.0))]
    pub thrust_consistency: f64,
}

/// Command delays (in samples) the rotor models assume: 0, 1 and 2. How
/// long a command takes to reach the plant depends on the master's
/// exchange and the communication step, which the controller does not
/// know; the residual is taken against the model closest to the
/// measurement, so a healthy manoeuvre with fast-changing commands is not
/// mistaken for a fault, while a lost rotor is far from all of them.
pub const DELAYS: usize = 3;

/// After a first declaration, a second rotor judged below this effectiveness makes the estimates
/// of both come from the pair's least squares (chosen on the DEV sample of
/// tests/double_faults.rs).
pub const PAIR_ESTIMATE: f64 = 0.9;

/// The pair's fit must leave at most this share of the residual unexplained (squared) for the
/// second rotor to be judged (chosen on beyond_design_point's mass x1.1 row and the DEV sample).
pub const PAIR_FIT: f64 = 0.25;

/// A second rotor is judged from this long after the first declaration on, once the first is no
/// longer driven (s), chosen on
/// beyond_design_point's mass x1.1 row (the first loss's transient read as a second).
pub const PAIR_SETTLE: f64 = 0.3;

/// See [`Detector::refinement_consistent`] (chosen on the DEV sample).
pub const REFINE_AGREEMENT: f64 = 1.5;
/// ... plus this much (N): the noise.
pub const REFINE_SLACK: f64 = 0.2;

/// A failed roll or pitch gyro axis leaves two rotors with the same column in the weighted fit
/// (on the plus layout the pair on that axis: roll 2 and 4, pitch 1 and 3): they are told apart
/// by the sign of that axis' torque residual taken from the gyro FDI's attitude-derived rate and
/// low-passed over SLOW_FILTER (s), once it exceeds SLOW_MIN (N); until then neither is judged
/// (chosen on the DEV sample of tests/double_faults.rs, dev_gyro_rotor_cases). SLOW_FILTER 0.1 s
/// (was 0.2; 0.05, 0.1, 0.15 measured the same on every DEV list but the one case below): until
/// the pair is told apart no reflex acts, while the rate loop of the failed axis flies on the
/// FDI's attitude-derived rate, which lags (its Kalman filter's known input is the commanded
/// torque, not the loss's): a dead roll gyro, rotor 2 at 0.42 in a step (DEV gyro), isolated at
/// 0.085 s instead of 0.11 s, enters the spin at a smaller roll rate, 0.46 m low instead of 1.10 m.
pub const SLOW_FILTER: f64 = 0.1;
pub const SLOW_MIN: f64 = 0.3;

/// Time constant of the pre-declaration estimate of each rotor (s; chosen on the DEV sample).
pub const PRIOR_TIME: f64 = 0.5;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Detector {
    pub cfg: DetectorConfig,
    airframe: Params,
    columns: [Vec3; 4],
    last_gyro: Vec3,
    last_reading: Vec3,
    /// The gyro FDI's rate (a failed axis from the attitude) at the last fresh reading.
    last_rate: Vec3,
    /// Roll and pitch torque residual (/l, N) from the FDI's rate, low-passed over SLOW_FILTER.
    slow: [f64; 2],
    /// Weights of the residual's components in the fit: 0 for a failed gyro axis.
    weights: Vec3,
    /// Thrust commands (N) of the last samples, most recent first.
    history: [[f64; 4]; DELAYS],
    /// Rotor thrust models (first-order lag), one per command delay, now
    /// and at the last fresh gyro reading.
    models: [[f64; 4]; DELAYS],
    last_models: [[f64; 4]; DELAYS],
    have_last: bool,
    since_fresh: f64,
    residual: Vec3,
    /// Effectiveness estimates (1 for the rotors not isolated).
    pub health: [f64; 4],
    candidate: Option<usize>,
    below_for: f64,
    /// Isolated rotor (0-based) once declared, and when.
    pub detected: Option<usize>,
    pub detection_time: f64,
    /// A second faulty rotor (0-based) once declared, and when: judged jointly with the first
    /// (the two-rotor least squares, [`Detector::pair_fit`]).
    pub second: Option<usize>,
    pub second_time: f64,
    second_candidate: Option<usize>,
    second_below_for: f64,
    /// Before any declaration: each rotor's effectiveness as the isolation has seen it, low-passed
    /// over PRIOR_TIME (a weakened rotor never declared); the other rotors' estimates start from
    /// it at the first declaration.
    prior: [f64; 4],
    /// The smallest thrust (N) an isolation decision divides by: half the hover thrust.
    judge_floor: f64,
}

impl Detector {
    pub fn new(cfg: DetectorConfig, airframe: Params) -> Self {
        let pos = airframe.layout.rotor_positions(airframe.arm_length);
        let l = airframe.arm_length;
        let columns = std::array::from_fn(|i| [pos[i][1] / l, -pos[i][0] / l, 1.0]);
        let hover = airframe.hover_thrust_per_rotor().min(airframe.max_rotor_thrust);
        Detector {
            cfg,
            airframe,
            columns,
            last_gyro: [0.0; 3],
            last_reading: [f64::NAN; 3],
            last_rate: [0.0; 3],
            slow: [0.0; 2],
            weights: [1.0; 3],
            history: [[hover; 4]; DELAYS],
            models: [[hover; 4]; DELAYS],
            last_models: [[hover; 4]; DELAYS],
            have_last: false,
            since_fresh: 0.0,
            residual: [0.0; 3],
            health: [1.0; 4],
            candidate: None,
            below_for: 0.0,
            detected: None,
            detection_time: -1.0,
            second: None,
            second_time: -1.0,
            second_candidate: None,
            second_below_for: 0.0,
            prior: [1.0; 4],
            judge_floor: 0.5 * hover,
        }
    }

    pub fn residual(&self) -> Vec3 {
        self.residual
    }

    /// Starts the rotor models at `thrust` (N).
    pub fn reset_models(&mut self, thrust: &[f64; 4]) {
        self.history = [*thrust; DELAYS];
        self.models = [*thrust; DELAYS];
        self.last_models = [*thrust; DELAYS];
    }

    /// The thrusts (N) this sample commands, as the rotors will make them
    /// (a healthy rotor: the command); advances the rotor models by `dt`.
    pub fn command(&mut self, cmd: &[f64; 4], dt: f64) {
        for d in (1..DELAYS).rev() {
            self.history[d] = self.history[d - 1];
        }
        self.history[0] = *cmd;
        let decay = (-dt / self.airframe.rotor_time_constant).exp();
        for d in 0..DELAYS {
            for i in 0..4 {
                let target = self.history[d][i];
                self.models[d][i] = target + (self.models[d][i] - target) * decay;
            }
        }
    }

    /// One sample at `time` (dt since the last one), before this sample's
    /// command: `accel_z` is the body-z specific force.
    /// `failed`: the gyro axes the gyro FDI declared failed; their torque residual is left out
    /// of the fit (a rotor is then judged on the other torque axis and the thrust).
    /// `rate`: the gyro FDI's rate (a failed axis taken from the attitude), for [`SLOW_FILTER`].
    pub fn update(&mut self, gyro: Vec3, rate: Vec3, failed: [bool; 3], accel_z: f64, dt: f64, time: f64) {
        self.since_fresh += dt;
        let fresh = gyro != self.last_reading;
        self.last_reading = gyro;
        self.weights = [f64::from(u8::from(!failed[0])), f64::from(u8::from(!failed[1])), 1.0];
        if !self.have_last {
            self.last_gyro = gyro;
            self.last_rate = rate;
            self.last_models = self.models;
            self.have_last = true;
            self.since_fresh = 0.0;
            return;
        }
        // Only a fresh gyro reading carries new information (the master
        // holds the inputs over a communication step).
        if !fresh || self.since_fresh <= 0.0 {
            return;
        }
        let elapsed = self.since_fresh;
        let (rho, best_d) = self.residual_against_models(gyro, accel_z, elapsed);
        let thrust = self.models[best_d];
        let alpha = 1.0 - (-elapsed / self.cfg.filter).exp();
        for k in 0..3 {
            self.residual[k] += alpha * (rho[k] - self.residual[k]);
        }
        let slow = self.slow_residual(rate, best_d, elapsed);
        let alpha = 1.0 - (-elapsed / SLOW_FILTER).exp();
        for k in 0..2 {
            self.slow[k] += alpha * (slow[k] - self.slow[k]);
        }
        self.last_rate = rate;
        self.last_gyro = gyro;
        self.last_models = self.models;
        self.since_fresh = 0.0;
        match self.detected {
            // Declared: keep refining the isolated rotor's estimate while it is still driven
            // (the fault-tolerant law stops driving a lost rotor).
            Some(i) => {
                if !self.judge_pair(i, &thrust, elapsed, time)
                    && thrust[i] >= self.cfg.min_thrust
                    && self.refinement_consistent(self.lost_thrust(i))
                {
                    self.health[i] = (1.0 - self.lost_thrust(i) / thrust[i]).clamp(0.0, 1.0);
                }
            }
            None => self.isolate(&thrust, elapsed, time),
        }
    }

    /// The residual `ρ` of this fresh reading against the rotor model closest to it (of the
    /// [`DELAYS`] models), and which model that was.
    fn residual_against_models(&self, gyro: Vec3, accel_z: f64, elapsed: f64) -> (Vec3, usize) {
        let p = &self.airframe;
        let (j, d) = (p.inertia, p.rotational_damping);
        let w_mid = [
            0.5 * (gyro[0] + self.last_gyro[0]),
            0.5 * (gyro[1] + self.last_gyro[1]),
            0.5 * (gyro[2] + self.last_gyro[2]),
        ];
        let w_dot = [
            (gyro[0] - self.last_gyro[0]) / elapsed,
            (gyro[1] - self.last_gyro[1]) / elapsed,
            (gyro[2] - self.last_gyro[2]) / elapsed,
        ];
        let b = p.layout.allocation(p.arm_length, p.yaw_moment_coefficient);
        let l = p.arm_length;
        let mut rho = [0.0; 3];
        let mut best_norm = f64::INFINITY;
        let mut best_d = 0;
        for m in 0..DELAYS {
            let now = &self.models[m];
            let t_avg: [f64; 4] = std::array::from_fn(|i| 0.5 * (now[i] + self.last_models[m][i]));
            let h_r = p.rotor_inertia
                * (0..4)
                    .map(|i| -SPIN[i] * p.max_rotor_speed * (t_avg[i].max(0.0) / p.max_rotor_thrust).sqrt())
                    .sum::<f64>();
            let momentum = [j[0] * w_mid[0], j[1] * w_mid[1], j[2] * w_mid[2] + h_r];
            let gyroscopic = cross(w_mid, momentum);
            let mut r = [0.0; 3];
            for k in 0..2 {
                let modelled: f64 = (0..4).map(|i| b[k + 1][i] * t_avg[i]).sum();
                let measured = j[k] * w_dot[k] + gyroscopic[k] + d[k] * w_mid[k];
                r[k] = (measured - modelled) / l;
            }
            r[2] = p.mass * accel_z - now.iter().sum::<f64>();
            let n = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
            if n < best_norm {
                best_norm = n;
                best_d = m;
                rho = r;
            }
        }
        (rho, best_d)
    }

    /// The roll and pitch torque residual (/l, N) from the FDI's rate (no gyroscopic term) against
    /// rotor model `m`.
    fn slow_residual(&self, rate: Vec3, m: usize, elapsed: f64) -> [f64; 2] {
        let p = &self.airframe;
        let b = p.layout.allocation(p.arm_length, p.yaw_moment_coefficient);
        let t_avg: [f64; 4] = std::array::from_fn(|i| 0.5 * (self.models[m][i] + self.last_models[m][i]));
        std::array::from_fn(|k| {
            let modelled: f64 = (0..4).map(|i| b[k + 1][i] * t_avg[i]).sum();
            let w_mid = 0.5 * (rate[k] + self.last_rate[k]);
            let measured = p.inertia[k] * (rate[k] - self.last_rate[k]) / elapsed + p.rotational_damping[k] * w_mid;
            (measured - modelled) / p.arm_length
        })
    }

    /// With a failed roll or pitch axis, rotor `i` may share its weighted column with another:
    /// Some(the one of the two the slow residual points to, or None while it is too small to
    /// tell); Some(i) when `i` is not ambiguous.
    fn disambiguate(&self, i: usize) -> Option<usize> {
        let w = self.weights;
        let ci = self.columns[i];
        for k in 0..2 {
            if w[k] != 0.0 || ci[k] == 0.0 {
                continue;
            }
            let twin = (0..4).find(|&j| {
                let cj = self.columns[j];
                j != i && (0..3).all(|a| (w[a] * (cj[a] - ci[a])).abs() < 1e-9)
            });
            if let Some(j) = twin {
                if self.slow[k].abs() < SLOW_MIN {
                    return None;
                }
                // A loss of rotor n makes the residual -δ c_n.
                return Some(if ci[k] * self.slow[k] < 0.0 { i } else { j });
            }
        }
        Some(i)
    }

    /// The thrust (N) rotor `i` would have lost to explain the filtered residual alone.
    fn lost_thrust(&self, i: usize) -> f64 {
        let (c, res, w) = (self.columns[i], self.residual, self.weights);
        -(w[0] * c[0] * res[0] + w[1] * c[1] * res[1] + w[2] * c[2] * res[2])
            / (w[0] * c[0] * c[0] + w[1] * c[1] * c[1] + w[2] * c[2] * c[2])
    }

    /// The thrusts (N) rotors `i` and `j` would have lost to explain the filtered residual
    /// together (least squares over the weighted residual), and the fit's squared error; None
    /// when the pair is not separable (a failed gyro axis left out).
    fn pair_fit(&self, i: usize, j: usize) -> Option<(f64, f64, f64)> {
        let (ci, cj, r, w) = (self.columns[i], self.columns[j], self.residual, self.weights);
        let dot = |a: Vec3, b: Vec3| w[0] * a[0] * b[0] + w[1] * a[1] * b[1] + w[2] * a[2] * b[2];
        let (a11, a12, a22) = (dot(ci, ci), dot(ci, cj), dot(cj, cj));
        let det = a11 * a22 - a12 * a12;
        if det.abs() < 1e-6 {
            return None;
        }
        let (b1, b2) = (-dot(ci, r), -dot(cj, r));
        let (di, dj) = ((a22 * b1 - a12 * b2) / det, (a11 * b2 - a12 * b1) / det);
        let e = [r[0] + di * ci[0] + dj * cj[0], r[1] + di * ci[1] + dj * cj[1], r[2] + di * ci[2] + dj * cj[2]];
        Some((di, dj, dot(e, e)))
    }

    /// After the first declaration (rotor `i`): the rotor pair (i, j) that explains the residual
    /// best. When its j has lost thrust (judged below PAIR_ESTIMATE), both estimates come from
    /// the pair (a second fault no longer reads as more loss of the first rotor); j is declared
    /// the second faulty rotor when its judged effectiveness stays below the threshold for the
    /// persistence (then the pair is judged every sample). Returns whether the pair estimated.
    fn judge_pair(&mut self, i: usize, thrust: &[f64; 4], elapsed: f64, time: f64) -> bool {
        // The first fault's transient once the law stops driving that rotor (the rotor lag, the
        // switch to the three-rotor law) is not a second fault.
        if self.history[0][i] < self.cfg.min_thrust && time - self.detection_time < PAIR_SETTLE {
            return false;
        }
        let mut best: Option<(usize, f64, f64, f64)> = None;
        let (r, w) = (self.residual, self.weights);
        let norm = w[0] * r[0] * r[0] + w[1] * r[1] * r[1] + w[2] * r[2] * r[2];
        for j in 0..4 {
            if j == i || self.second.is_some_and(|s| s != j) || thrust[j] < self.cfg.min_thrust.max(1e-3) {
                continue;
            }
            // The first rotor no longer driven (flown without): j alone explains the residual.
            let fit = if thrust[i] >= self.cfg.min_thrust.max(1e-3) {
                self.pair_fit(i, j)
            } else {
                let (c, dj) = (self.columns[j], self.lost_thrust(j));
                let e = [r[0] + dj * c[0], r[1] + dj * c[1], r[2] + dj * c[2]];
                Some((0.0, dj, w[0] * e[0] * e[0] + w[1] * e[1] * e[1] + w[2] * e[2] * e[2]))
            };
            let Some((di, dj, fit)) = fit else { continue };
            // A second rotor's loss explains the residual (its torque and its thrust alike); a
            // thrust residual alone (a heavier vehicle than assumed) or a torque residual alone
            // (a failed gyro axis) leaves most of it unexplained.
            if dj <= 0.0 || !self.thrust_consistent(di.max(0.0) + dj) || fit > PAIR_FIT * norm {
                continue;
            }
            if best.is_none_or(|b| fit < b.3) {
                best = Some((j, di, dj, fit));
            }
        }
        for k in 0..4 {
            if k != i && Some(k) != self.second {
                self.health[k] = if self.prior[k] < PAIR_ESTIMATE { self.prior[k] } else { 1.0 };
            }
        }
        let Some((j, di, dj, _)) = best else {
            self.second_candidate = None;
            self.second_below_for = 0.0;
            return false;
        };
        let judged = 1.0 - dj / thrust[j].max(self.judge_floor);
        if self.second.is_none() {
            if judged < self.cfg.threshold {
                if self.second_candidate == Some(j) {
                    self.second_below_for += elapsed;
                } else {
                    self.second_candidate = Some(j);
                    self.second_below_for = elapsed;
                }
                if self.second_below_for >= self.cfg.persistence {
                    self.second = Some(j);
                    self.second_time = time;
                }
            } else {
                self.second_candidate = None;
                self.second_below_for = 0.0;
            }
        }
        if self.second.is_none() && judged >= PAIR_ESTIMATE {
            return false;
        }
        // The second rotor is flown on its estimate once declared; before, the pair keeps the
        // first rotor's estimate from taking the second's loss.
        // Flown without the first rotor, a weakened one next to it changes the equilibrium the
        // three-rotor law steers to: its estimate is used from PAIR_ESTIMATE on.
        if self.second == Some(j) || self.history[0][i] < self.cfg.min_thrust {
            self.health[j] = (1.0 - dj / thrust[j]).clamp(0.0, 1.0);
        }
        if thrust[i] >= self.cfg.min_thrust.max(1e-3) {
            self.health[i] = (1.0 - di / thrust[i]).clamp(0.0, 1.0);
        }
        true
    }

    /// Whether the thrust residual shows the share `thrust_consistency` of a loss of `lost` N:
    /// a rotor hypothesis, not a failed gyro axis (which leaves the thrust as modelled).
    fn thrust_consistent(&self, lost: f64) -> bool {
        -self.residual[2] >= self.cfg.thrust_consistency * lost
    }

    /// The declared rotor's estimate is refined only while the thrust residual alone tells the
    /// same loss as the torque/thrust fit (within a factor REFINE_AGREEMENT either way): a gyro
    /// axis failing after a partial loss (its torque residual growing before the gyro FDI
    /// declares it) leaves the estimate where it was instead of declaring the rotor lost.
    fn refinement_consistent(&self, lost: f64) -> bool {
        let thrust_only = -self.residual[2];
        self.thrust_consistent(lost)
            && (self.cfg.thrust_consistency == 0.0
                || (lost <= REFINE_AGREEMENT * thrust_only.max(0.0) + REFINE_SLACK
                    && thrust_only <= REFINE_AGREEMENT * lost.max(0.0) + REFINE_SLACK))
    }

    /// Isolation: the single rotor whose column explains the residual best; declared when its
    /// judged effectiveness stays below the threshold for the persistence.
    fn isolate(&mut self, thrust: &[f64; 4], elapsed: f64, time: f64) {
        let res = self.residual;
        let mut best: Option<(usize, f64, f64)> = None;
        for i in 0..4 {
            if thrust[i] < self.cfg.min_thrust {
                continue;
            }
            let c = self.columns[i];
            let lost = self.lost_thrust(i);
            if lost <= 0.0 || !self.thrust_consistent(lost) {
                continue;
            }
            let e = [res[0] + lost * c[0], res[1] + lost * c[1], res[2] + lost * c[2]];
            let w = self.weights;
            let fit = w[0] * e[0] * e[0] + w[1] * e[1] * e[1] + w[2] * e[2] * e[2];
            if best.is_none_or(|(_, _, f)| fit < f) {
                best = Some((i, lost, fit));
            }
        }
        // Two rotors a failed gyro axis leaves alike, not yet told apart: the estimates are held
        // (a rotor weakened before the gyro failed keeps its compensation, the reflex is not
        // restarted).
        let best = match best {
            Some((i, lost, fit)) => match self.disambiguate(i) {
                Some(j) => Some((j, lost, fit)),
                None => return,
            },
            None => None,
        };
        // A failed gyro axis and a rotor already seen weakened (its prior below PAIR_ESTIMATE):
        // its loss stays in the residual (the detector's model is the healthy rotors), and with
        // the axis out of the fit a manoeuvre's torque transient on the other axis can move the
        // isolation to another rotor; it does only when the thrust residual shows at least
        // judge_floor more than the known loss (a second loss), else the estimates are held.
        if let Some((i, _, _)) = best
            && (self.weights[0] == 0.0 || self.weights[1] == 0.0)
            && let Some(k) = (0..4)
                .filter(|&k| k != i && self.prior[k] < PAIR_ESTIMATE)
                .min_by(|&a, &b| self.prior[a].total_cmp(&self.prior[b]))
            && -self.residual[2] < (1.0 - self.prior[k]) * thrust[k] + self.judge_floor
        {
            return;
        }
        self.health = [1.0; 4];
        let Some((i, lost, _)) = best else {
            self.candidate = None;
            self.below_for = 0.0;
            return;
        };
        let h = (1.0 - lost / thrust[i]).clamp(0.0, 1.0);
        self.health[i] = h;
        self.prior[i] += (elapsed / PRIOR_TIME).min(1.0) * (h - self.prior[i]);
        // The decision divides by at least half the hover thrust: a rotor the law has
        // commanded almost to 0 (a saturated manoeuvre) makes a small thrust whose ratio
        // to a transient residual of a few tenths of a newton says nothing (measured: a
        // 9 m start with a 0.5 rad/s gyro bias at 10 ms steps read 0.43 for a healthy
        // rotor at 1 N). A lost rotor still reads below the threshold from 1 N on.
        let judged = 1.0 - lost / thrust[i].max(self.judge_floor);
        if judged < self.cfg.threshold {
            if self.candidate == Some(i) {
                self.below_for += elapsed;
            } else {
                self.candidate = Some(i);
                self.below_for = elapsed;
            }
            if self.below_for >= self.cfg.persistence {
                self.detected = Some(i);
                self.detection_time = time;
                for k in 0..4 {
                    if k != i && self.prior[k] < PAIR_ESTIMATE {
                        self.health[k] = self.prior[k];
                    }
                }
            }
        } else {
            self.candidate = None;
            self.below_for = 0.0;
        }
    }
}
