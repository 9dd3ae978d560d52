//! The inverse kinematics of a chain without a closed form: Levenberg–Marquardt steps on the
//! pose's error (P's position and R_A's rotation) through the geometric Jacobian, from several
//! starts (the home pose, zero, the middle of the limits and a Halton sequence over the joints'
//! ranges), the distinct solutions kept. A general six-revolute chain has up to sixteen; a search
//! may miss some, and its list says so ([`IkSolutions::is_every_solution`]).

use nalgebra::{Isometry3, Matrix6, Vector6};

use super::arm::{gather, wrap};
use super::{IkError, IkSolution, IkSolutions};
use crate::robot::turns::{Aliases, Miss};
use crate::robot::{ArmModel, Joints};

/// The starts of a full search.
const STARTS: usize = 32;
/// The descents of a bounded one (the controller's check before a motion).
const QUICK_STARTS: usize = 6;
/// At most this many steps from one start.
const STEPS: usize = 80;
/// A solution puts P within this (m) and R_A within this (rad) of the target.
const CONVERGED: f64 = 1e-10;
/// The Halton sequence's bases, one a joint.
const PRIMES: [u32; 6] = [2, 3, 5, 7, 11, 13];
/// The damping never falls below this (metres a radian): near a singular iterate, JᵀJ + λ²I stays
/// well conditioned.
const LEAST_DAMPING: f64 = 1e-6;
/// No step moves a joint by more than this, radians.
const LONGEST_STEP: f64 = 0.5;

/// The arm and the starts of the search.
#[derive(Debug, Clone)]
pub(super) struct Search {
    model: ArmModel,
    starts: Vec<Joints>,
    limits: [(f64, f64); 6],
}

impl Search {
    pub(super) fn new(model: &ArmModel) -> Self {
        let limits: [(f64, f64); 6] =
            std::array::from_fn(|i| (model.joints[i].min_rad, model.joints[i].max_rad));
        // Within one turn about zero: the aliases are added from the limits afterwards.
        let span = |i: usize| {
            let (lo, hi) = limits[i];
            let (a, b) = (lo.max(-std::f64::consts::PI), hi.min(std::f64::consts::PI));
            // A range wholly beyond ±π: its own.
            if a < b { (a, b) } else { (lo, hi) }
        };
        let mut starts = vec![
            model.home,
            Joints::zeros(),
            Joints::from_fn(|i, _| {
                let (lo, hi) = span(i);
                f64::midpoint(lo, hi)
            }),
        ];
        for k in 1..=(STARTS - starts.len()) {
            starts.push(Joints::from_fn(|i, _| {
                let (lo, hi) = span(i);
                lo + (hi - lo) * halton(k, PRIMES[i])
            }));
        }
        Self { model: model.clone(), starts, limits }
    }

    /// The solutions found from every start.
    pub(super) fn solve(&self, target: &Isometry3<f64>) -> Result<IkSolutions, IkError> {
        let mut found = IkSolutions { items: Vec::new(), every: false };
        let mut branches: Vec<Joints> = Vec::new();
        let mut nearest_miss: Option<Miss> = None;
        for start in &self.starts {
            let Some(q) = self.descend(target, start) else { continue };
            let raw = q.map(wrap);
            gather(&raw, &self.limits, &mut branches, &mut found.items, &mut nearest_miss);
        }
        match (found.items.is_empty(), nearest_miss) {
            (false, _) => Ok(found),
            (true, Some((_, err))) => Err(err),
            (true, None) => Err(IkError::NotFound { starts: self.starts.len() }),
        }
    }

    /// Whether a solution within the limits is found from `from`, then from the first few starts
    /// (at most [`QUICK_STARTS`] descents in all).
    pub(super) fn reach(&self, target: &Isometry3<f64>, from: &Joints) -> Result<(), IkError> {
        let mut nearest_miss: Option<Miss> = None;
        for start in std::iter::once(from).chain(&self.starts).take(QUICK_STARTS) {
            let Some(q) = self.descend(target, start) else { continue };
            match Aliases::within(&q.map(wrap), &self.limits) {
                Ok(_) => return Ok(()),
                Err((excess, err)) => {
                    if nearest_miss.is_none_or(|(best, _)| excess < best) {
                        nearest_miss = Some((excess, err));
                    }
                }
            }
        }
        Err(nearest_miss.map_or(IkError::NotFound { starts: QUICK_STARTS }, |(_, err)| err))
    }

    /// The solution reached from `q` itself, if within the limits.
    pub(super) fn from(&self, target: &Isometry3<f64>, q: &Joints) -> Option<IkSolution> {
        let found = self.descend(target, q)?;
        self.model.joint_outside_limits(&found).is_none().then_some(IkSolution { q: found })
    }

    /// Levenberg–Marquardt from `start`: the joints that put R_A on `target`, if it converges.
    fn descend(&self, target: &Isometry3<f64>, start: &Joints) -> Option<Joints> {
        let mut q = *start;
        let mut error = self.error(target, &q);
        let mut cost = error.norm_squared();
        let mut lambda = 1e-3;
        for _ in 0..STEPS {
            if error.fixed_rows::<3>(0).norm() < CONVERGED
                && error.fixed_rows::<3>(3).norm() < CONVERGED
            {
                return Some(q);
            }
            let pose = self.model.forward(&q);
            let j = pose.jacobian_at(&pose.wrist());
            let jt = j.transpose();
            let normal = jt * j + Matrix6::identity() * (lambda * lambda);
            let Some(factor) = normal.cholesky() else {
                // Singular at this damping: damp more.
                lambda *= 4.0;
                if lambda > 1e3 {
                    return None;
                }
                continue;
            };
            let step = factor.solve(&(jt * error));
            let longest = step.amax();
            let step = if longest > LONGEST_STEP { step * (LONGEST_STEP / longest) } else { step };
            let trial = q + step;
            let trial_error = self.error(target, &trial);
            let trial_cost = trial_error.norm_squared();
            if trial_cost.is_finite() && trial_cost < cost {
                (q, error, cost) = (trial, trial_error, trial_cost);
                lambda = (lambda / 3.0).max(LEAST_DAMPING);
            } else {
                lambda *= 4.0;
                if lambda > 1e3 {
                    return None;
                }
            }
        }
        None
    }

    /// P's position error and R_A's rotation error (a rotation vector), both in R0.
    fn error(&self, target: &Isometry3<f64>, q: &Joints) -> Vector6<f64> {
        let at = self.model.world_from_ra(q);
        let dp = target.translation.vector - at.translation.vector;
        let dr = (target.rotation * at.rotation.inverse()).scaled_axis();
        Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
    }
}

/// The k-th term of the Halton sequence in base `base`, in (0, 1).
fn halton(mut k: usize, base: u32) -> f64 {
    let base_f = f64::from(base);
    let base = base as usize;
    let (mut term, mut scale) = (0.0, 1.0);
    while k > 0 {
        scale /= base_f;
        term += scale * (k % base) as f64;
        k /= base;
    }
    term
}

#[cfg(test)]
mod tests {
    use super::halton;

    #[test]
    fn halton_terms_fill_the_unit_interval() {
        assert!((halton(1, 2) - 0.5).abs() < 1e-15);
        assert!((halton(2, 2) - 0.25).abs() < 1e-15);
        assert!((halton(3, 3) - 1.0 / 9.0).abs() < 1e-15);
        assert!((1..100).all(|k| (0.0..1.0).contains(&halton(k, 7))));
    }
}
