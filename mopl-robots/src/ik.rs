//! Damped-least-squares inverse kinematics for any chain that offers forward kinematics and a
//! geometric Jacobian of its tool frame.
//!
//! The key decision: one generic solver ([`DlsIk`]) over a small [`Kinematics`] trait, so every
//! serial chain (URDF arms, torso + arm) gets the same IK: warm start, step caps, a null-space term
//! that keeps joints away from their limits, and random restarts. Tasks of dimension 3, 5 and 6
//! are all expressed as a 6-row problem whose unused rows are zeroed, which keeps the linear
//! algebra on fixed 6 × 6 matrices (no allocation per iteration).
//!
//! Two additions to plain damped least squares make it reliable: Levenberg–Marquardt damping
//! that grows with the error, so steps far from the target stay short, and locking of joints
//! that sit on a limit the step pushes against, so the others take over instead of stalling
//! behind a clamped joint. Attempts that stop improving are abandoned early in favour of the
//! next restart.
//!
//! 5-D targets ([`Orientation::FreeAbout`]): each iteration the target is rotated about the free
//! axis to the orientation closest to the current one (the "twist" about the axis is removed),
//! and the angular task keeps only the two directions orthogonal to the axis; the rotation about
//! the axis is left to the null space. Both halves matter: the first makes the error the true
//! distance to the set of acceptable orientations, the second stops the solver from fighting for
//! a yaw it does not need.

use mopl_core::robot::{IkGoal, InverseKinematics, JointLimit, Orientation};
use mopl_core::{Iso3, Rng, Vec3};
use nalgebra::{DVector, Matrix3, Matrix6, Matrix6xX, UnitQuaternion, Vector6};
use rand::RngExt;
use serde::Deserialize;

/// What the IK solver needs from a robot: limits, the tool pose and its geometric Jacobian.
pub trait Kinematics {
    /// Degrees of freedom.
    fn dof(&self) -> usize {
        self.limits().len()
    }
    /// One limit per degree of freedom.
    fn limits(&self) -> &[JointLimit];
    /// World pose of the tool frame for joint vector `q`.
    fn tool_pose(&self, q: &[f64]) -> Iso3;
    /// Geometric Jacobian of the tool frame's origin for `q`, written into `out` (6 × dof): rows
    /// 0..3 the linear velocity, rows 3..6 the angular velocity, both in the world frame; returns
    /// the tool pose, which the Jacobian needs anyway. Called once per IK iteration:
    /// implementations should not allocate.
    fn tool_jacobian(&self, q: &[f64], out: &mut Matrix6xX<f64>) -> Iso3;
}

/// Settings of [`DlsIk`]; the defaults are the original planner's (the original task files: λ = 1e-3, 100
/// iterations, 30° step caps) with a tighter position tolerance, plus restarts.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DlsParams {
    /// Damping λ of the pseudo-inverse `Jᵀ (J Jᵀ + μ I)⁻¹`, μ = λ² + ½‖e‖² (e the task error):
    /// λ² is the damping left once the error is small.
    pub damping: f64,
    /// Iterations per attempt (the warm start and each restart).
    pub max_iterations: usize,
    /// Accepted distance of the tool origin from the target (m).
    pub position_tolerance: f64,
    /// Accepted rotation angle between the tool and the target (rad).
    pub orientation_tolerance: f64,
    /// Largest change of any joint in one iteration (rad or m); the whole step is scaled down,
    /// so its direction is kept.
    pub max_step: f64,
    /// Gain of the null-space term pulling joints towards the middle of their ranges (rad per
    /// iteration for a joint at its limit).
    pub null_space_gain: f64,
    /// Attempts from uniformly sampled configurations after the warm start fails.
    pub restarts: usize,
    /// Iterations of a search near the seed alone ([`DlsIk::near`]), which follows paths in
    /// small steps: from a seed a step away, converging takes a few iterations, so a search
    /// still going after this many is
    /// heading for a distant solution or none, and the path is better cut there.
    pub near_iterations: usize,
}

impl Default for DlsParams {
    fn default() -> Self {
        DlsParams {
            damping: 1e-3,
            max_iterations: 100,
            position_tolerance: 1e-4,
            orientation_tolerance: 1e-3,
            max_step: 30f64.to_radians(),
            null_space_gain: 0.1,
            restarts: 10,
            near_iterations: 16,
        }
    }
}

/// Damped-least-squares IK with a joint-limit null-space term, step caps, warm start and random
/// restarts. Deterministic for a given seed and rng state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DlsIk {
    /// Settings.
    pub params: DlsParams,
}

/// An attempt is abandoned when its task error has not fallen below `STALL_RATIO` times its value
/// `STALL_WINDOW` iterations earlier. Converging attempts gain orders of magnitude in that time.
const STALL_WINDOW: usize = 20;
const STALL_RATIO: f64 = 0.95;

/// Buffers reused by every iteration of one call.
struct Work {
    j: Matrix6xX<f64>,
    z: DVector<f64>,
    dq: DVector<f64>,
}

/// How the angular rows of the task are treated.
#[derive(Clone, Copy)]
enum Angular {
    /// Position only: the angular rows are dropped.
    None,
    /// All three angular rows.
    Full(UnitQuaternion<f64>),
    /// Only the two rows orthogonal to the free axis; `basis` has the axis as its last row.
    Swing {
        axis: nalgebra::Unit<Vec3>,
        nominal: UnitQuaternion<f64>,
        basis: Matrix3<f64>,
    },
}

impl DlsIk {
    /// A solver with the given settings.
    pub fn new(params: DlsParams) -> DlsIk {
        DlsIk { params }
    }

    /// The same solver without random restarts and with [`DlsParams::near_iterations`]: it
    /// searches from the seed only.
    pub fn near(&self) -> DlsIk {
        DlsIk {
            params: DlsParams {
                restarts: 0,
                max_iterations: self.params.near_iterations.min(self.params.max_iterations),
                ..self.params
            },
        }
    }

    /// A joint vector inside `k`'s limits that puts the tool at `goal`, starting from `seed`
    /// (ignored when its length is wrong or it is not finite), then from up to
    /// `params.restarts` configurations drawn from `rng`; `None` when no attempt converged.
    pub fn solve<K: Kinematics + ?Sized>(
        &self,
        k: &K,
        goal: &IkGoal,
        seed: &[f64],
        rng: &mut Rng,
    ) -> Option<Vec<f64>> {
        let n = k.dof();
        let limits = k.limits();
        if n == 0 || limits.len() != n || !limits.iter().all(|l| l.min <= l.max) {
            return None;
        }
        let angular = angular_task(goal)?;
        if !goal.position.coords.iter().all(|v| v.is_finite()) {
            return None;
        }
        let mut w = Work {
            j: Matrix6xX::zeros(n),
            z: DVector::zeros(n),
            dq: DVector::zeros(n),
        };
        let mut q = vec![0.0; n];
        let warm = seed.len() == n && seed.iter().all(|v| v.is_finite());
        for attempt in 0..=self.params.restarts {
            if attempt == 0 && warm {
                for ((qi, s), l) in q.iter_mut().zip(seed).zip(limits) {
                    *qi = s.clamp(l.min, l.max);
                }
            } else {
                for (qi, l) in q.iter_mut().zip(limits) {
                    *qi = rng.random_range(l.min..=l.max);
                }
            }
            if self.descend(k, goal, angular, &mut q, &mut w) {
                return Some(q);
            }
        }
        None
    }

    /// Iterates from `q`; true when it converged to a configuration inside the limits.
    fn descend<K: Kinematics + ?Sized>(
        &self,
        k: &K,
        goal: &IkGoal,
        angular: Angular,
        q: &mut [f64],
        w: &mut Work,
    ) -> bool {
        let p = &self.params;
        let limits = k.limits();
        let lambda2 = p.damping * p.damping;
        let mut checkpoint = f64::INFINITY;
        // One more pass than steps so the last step's result is checked too.
        for it in 0..=p.max_iterations {
            // One pass of forward kinematics gives the pose and the Jacobian; the Jacobian of
            // the final, converged iteration is the only one not used.
            let pose = k.tool_jacobian(q, &mut w.j);
            let (e, ang_err) = task_error(goal, angular, &pose);
            let pos_err = e.fixed_rows::<3>(0).norm();
            if !(pos_err.is_finite() && ang_err.is_finite()) {
                return false;
            }
            if pos_err <= p.position_tolerance && ang_err <= p.orientation_tolerance {
                return q.iter().zip(limits).all(|(v, l)| l.contains(*v, 0.0));
            }
            if it == p.max_iterations {
                return false;
            }
            // An attempt that has stopped improving (a local minimum, often against a limit)
            // is abandoned early: the iterations are better spent on the next restart.
            let err = e.norm();
            if it % STALL_WINDOW == 0 {
                if it > 0 && err > STALL_RATIO * checkpoint {
                    return false;
                }
                checkpoint = err;
            }
            let masked = mask_angular(angular, &mut w.j);

            // The null-space velocity: gradient descent on Σ (qᵢ − midᵢ)² / spanᵢ, faded with the
            // task error so that it cannot keep the final convergence from reaching the
            // tolerance (its second-order effect on the task would otherwise stall there).
            let fade = (err / 1e-2).min(1.0);
            for ((zi, v), l) in w.z.iter_mut().zip(q.iter()).zip(limits) {
                let span = l.span();
                *zi = if span > 0.0 {
                    -p.null_space_gain * fade * 2.0 * (v - 0.5 * (l.min + l.max)) / span
                } else {
                    0.0
                };
            }

            // Levenberg–Marquardt damping after Sugihara (2011): the error term damps long
            // steps far from the target (where the linearisation is poor and near-singular
            // directions would swing joints wildly); λ² is the floor near convergence.
            let mu = lambda2 + 0.5 * e.norm_squared();
            // Joints resting on a limit that the step pushes further out are locked and the step
            // solved again without them: clamping alone would stall there, since the other
            // joints would keep waiting for the clamped one to move.
            for _ in 0..q.len() {
                if !dls_step(w, &e, mu, masked.clone()) {
                    return false;
                }
                let mut locked_more = false;
                for (i, (v, l)) in q.iter().zip(limits).enumerate() {
                    let d = w.dq[i];
                    if (*v <= l.min && d < 0.0) || (*v >= l.max && d > 0.0) {
                        w.j.column_mut(i).fill(0.0);
                        w.z[i] = 0.0;
                        locked_more = true;
                    }
                }
                if !locked_more {
                    break;
                }
            }

            let biggest = w.dq.amax();
            let scale = if biggest > p.max_step {
                p.max_step / biggest
            } else {
                1.0
            };
            for ((v, d), l) in q.iter_mut().zip(w.dq.iter()).zip(limits) {
                *v = (*v + scale * d).clamp(l.min, l.max);
            }
        }
        false
    }
}

/// Δq = J⁺ (e − J z) + z with J⁺ = Jᵀ (J Jᵀ + μ I)⁻¹, into `w.dq`: the task step plus the
/// null-space velocity `w.z` with its task-space part removed. False when the system is singular.
fn dls_step(w: &mut Work, e: &Vector6<f64>, mu: f64, masked: std::ops::Range<usize>) -> bool {
    let mut a = Matrix6::<f64>::zeros();
    let mut rhs = *e;
    for r in 0..6 {
        for c in r..6 {
            let v = w.j.row(r).dot(&w.j.row(c));
            a[(r, c)] = v;
            a[(c, r)] = v;
        }
        a[(r, r)] += mu;
        rhs[r] -= w.j.row(r).transpose().dot(&w.z);
    }
    // Dropped rows are all zero; a unit diagonal keeps A invertible without damping and gives
    // them a zero multiplier.
    for r in masked {
        a[(r, r)] = 1.0;
    }
    let Some(chol) = a.cholesky() else {
        return false;
    };
    let y = chol.solve(&rhs);
    w.dq.copy_from(&w.z);
    w.dq.gemv_tr(1.0, &w.j, &y, 1.0);
    true
}

/// The angular part of the task for `goal`; `None` when the goal is not finite.
fn angular_task(goal: &IkGoal) -> Option<Angular> {
    let finite_q = |q: &UnitQuaternion<f64>| q.coords.iter().all(|v| v.is_finite());
    match goal.orientation {
        Orientation::Free => Some(Angular::None),
        Orientation::Fixed(r) => finite_q(&r).then_some(Angular::Full(r)),
        Orientation::FreeAbout { axis, nominal } => {
            if !(finite_q(&nominal) && axis.iter().all(|v| v.is_finite())) {
                return None;
            }
            // Any unit vector not parallel to the axis gives the two orthogonal directions.
            let helper = if axis.x.abs() < 0.9 {
                Vec3::x()
            } else {
                Vec3::y()
            };
            let b1 = axis.cross(&helper).normalize();
            let b2 = axis.cross(&b1);
            let basis = Matrix3::from_rows(&[b1.transpose(), b2.transpose(), axis.transpose()]);
            Some(Angular::Swing {
                axis,
                nominal,
                basis,
            })
        }
    }
}

/// The task error (linear rows, then angular rows in the task's own basis, dropped rows zero)
/// and the rotation angle to the nearest acceptable orientation.
fn task_error(goal: &IkGoal, angular: Angular, pose: &Iso3) -> (Vector6<f64>, f64) {
    let mut e = Vector6::zeros();
    let d = goal.position.coords - pose.translation.vector;
    e.fixed_rows_mut::<3>(0).copy_from(&d);
    let ang = match angular {
        Angular::None => 0.0,
        Angular::Full(target) => {
            let w = (target * pose.rotation.inverse()).scaled_axis();
            e.fixed_rows_mut::<3>(3).copy_from(&w);
            w.norm()
        }
        Angular::Swing {
            axis,
            nominal,
            basis,
        } => {
            // err = nominal · current⁻¹ = (s, v); turning the target by θ about the axis gives
            // Rot(axis, θ) · err, whose scalar part cos(θ/2)·s − sin(θ/2)·(axis·v) is largest,
            // i.e. whose angle is smallest, at θ/2 = atan2(−axis·v, s). The remaining error
            // is orthogonal to the axis.
            let err = nominal * pose.rotation.inverse();
            let theta = 2.0 * (-axis.dot(&err.imag())).atan2(err.w);
            let swing = UnitQuaternion::from_axis_angle(&axis, theta) * err;
            let w = basis * swing.scaled_axis();
            e[3] = w[0];
            e[4] = w[1];
            swing.angle()
        }
    };
    (e, ang)
}

/// Rewrites the angular rows of `j` into the task's basis, zeroes the dropped ones and returns
/// their indices.
fn mask_angular(angular: Angular, j: &mut Matrix6xX<f64>) -> std::ops::Range<usize> {
    match angular {
        Angular::None => {
            j.fixed_rows_mut::<3>(3).fill(0.0);
            3..6
        }
        Angular::Full(_) => 6..6,
        Angular::Swing { basis, .. } => {
            for mut col in j.column_iter_mut() {
                let w = basis * col.fixed_rows::<3>(3);
                col[3] = w[0];
                col[4] = w[1];
                col[5] = 0.0;
            }
            5..6
        }
    }
}

/// A chain bundled with a [`DlsIk`]: the form a robot hands out as its IK capability.
#[derive(Debug, Clone)]
pub struct ChainIk<K> {
    /// The kinematics solved for.
    pub kinematics: K,
    /// The solver.
    pub ik: DlsIk,
}

impl<K: Kinematics + Send + Sync> InverseKinematics for ChainIk<K> {
    fn solve(&self, goal: &IkGoal, seed: &[f64], rng: &mut Rng) -> Option<Vec<f64>> {
        self.ik.solve(&self.kinematics, goal, seed, rng)
    }

    fn solve_near(&self, goal: &IkGoal, seed: &[f64], rng: &mut Rng) -> Option<Vec<f64>> {
        self.ik.near().solve(&self.kinematics, goal, seed, rng)
    }
}

#[cfg(test)]
mod tests;
