//! The joint reference: integrated along the kinematic model at a fine step under the setpoint the
//! strategy level gives, each substep inverting the kinematics afresh so that the reference pose
//! follows the commanded twist (a straight line for a constant V_A) instead of the chord of held
//! joint rates. A new setpoint of the same kind is blended in linearly over one strategy period
//! (a first-order hold), so the reference's acceleration stays bounded and the servos' lag
//! compensation sees no impulses; a change of kind (a stop above all) takes effect at once.
//!
//! Under a twist every substep's rates are the inversion of a twist, so that a turn keeps its
//! centre at any speed: the reference goes from the twist it moves by toward the one asked as far
//! as the joints' acceleration allows (`twist_step`), and a hold after a twist brakes
//! along it; a twist is slowed where keeping it would take more than [`KEEPING_SHARE`] of the
//! joints' acceleration (near a wrist singularity, or turning fast); the rates are those at the
//! substep's midpoint (second order: the chord of rates held from its start lets the guided point
//! drift by the square of the step, some tenths of a millimetre a second of turn).

use nalgebra::Vector3;

use super::envelope::Envelope;
use super::inversion::{Inversion, decoupled_rates};
use super::limits::{accel_limited, position_limit_scale, speed_limit_scale};
use super::setpoint::{CoordinationReport, Setpoint, Twist};
use super::twist_step::{carried, slowed, twist_of_rates, twist_step};
use crate::cell::damper::Limit;
use crate::robot::{ArmModel, Joints};

/// The share of each joint's speed and acceleration limits the reference may use: the rest is
/// the servos' room to correct the arm's lag without clipping at a limit (which would bend the
/// path).
pub const PLANNING_SPEED_FRACTION: f64 = 0.95;
/// The share of each joint's acceleration limit the reference may use.
pub const PLANNING_ACCEL_FRACTION: f64 = 0.8;

/// The share of each joint's acceleration that keeping the commanded twist may take (see
/// `Coordination::twist_step`); the rest is there to change it.
pub const KEEPING_SHARE: f64 = 0.3;

/// The coordination level's state: the joint reference and its rate.
#[derive(Debug, Clone)]
pub struct Coordination {
    reference: Joints,
    rate: Joints,
    substep_secs: f64,
    blend_secs: f64,
    from: Setpoint,
    to: Setpoint,
    blended_secs: f64,
    /// The twist the reference moved by at the last substep and its point (in R_A); `None` when
    /// it moved in joint space.
    moving: Option<(Twist, Vector3<f64>)>,
    inversion: Inversion,
    min: Joints,
    max: Joints,
    speed: Joints,
    accel: Joints,
    /// A point of R_A whose speed the joint rates may not take past a cap (the stick modes'
    /// 250 mm/s): (the point in R_A, metres; the cap, m/s).
    point_cap: Option<(Vector3<f64>, f64)>,
    /// The work cell's limits on the rates (the velocity damper within the braking envelope),
    /// for the strategy period.
    envelope: Envelope,
    /// Whether the motion slides along what it nears (a stick's), or is slowed along its path.
    sliding: bool,
}

impl Coordination {
    /// A coordination level starting at `q`, integrating at `substep_secs` and blending new
    /// setpoints in over `blend_secs` (the strategy period).
    #[must_use]
    pub fn new(
        model: &ArmModel,
        q: Joints,
        substep_secs: f64,
        blend_secs: f64,
        inversion: Inversion,
    ) -> Self {
        Self {
            reference: q,
            rate: Joints::zeros(),
            substep_secs,
            blend_secs,
            from: Setpoint::Hold,
            to: Setpoint::Hold,
            blended_secs: 0.0,
            moving: None,
            inversion,
            min: model.min_limits(),
            max: model.max_limits(),
            speed: model.speed_limits() * PLANNING_SPEED_FRACTION,
            accel: model.servo.accel_rad_s2 * PLANNING_ACCEL_FRACTION,
            point_cap: None,
            envelope: Envelope::new(model.servo.accel_rad_s2 * PLANNING_ACCEL_FRACTION, blend_secs),
            sliding: false,
        }
    }

    /// Caps the speed of a point of R_A (the active OT point in the stick modes) as the joint
    /// rates give it, whatever the inversion did: near a singularity the damped solve turns R_A
    /// otherwise than asked, and the point's speed with it. `None`: no cap.
    pub fn set_point_cap(&mut self, cap: Option<(Vector3<f64>, f64)>) {
        self.point_cap = cap;
    }

    /// The work cell's limits on the joint rates until the next call (the velocity damper,
    /// [`crate::cell::damper`], within the braking envelope, [`super::envelope`]); none: the
    /// cell is clear. Allocates nothing once its buffer has grown.
    pub fn set_limits(&mut self, limits: &[Limit]) {
        self.envelope.set(limits);
    }

    /// Whether the motion slides along what it nears (a stick's: only the approach is cut) or
    /// is slowed along its path (an automatic motion, and the braking after a stop).
    pub fn set_sliding(&mut self, sliding: bool) {
        self.sliding = sliding;
    }

    /// Puts the reference at `q`, at rest (after a fault, or at start).
    pub fn reset(&mut self, q: Joints) {
        self.reference = q;
        self.rate = Joints::zeros();
        // The limits were taken at the old reference: the next strategy tick takes them again.
        self.envelope.set(&[]);
        self.from = Setpoint::Hold;
        self.to = Setpoint::Hold;
        self.moving = None;
    }

    /// Takes the strategy level's new setpoint: blended in from the present one when both are
    /// twists of the same point or both joint rates, else at once.
    pub fn set_setpoint(&mut self, setpoint: Setpoint) {
        let current = self.current();
        let blends = match (&current, &setpoint) {
            (Setpoint::Twist { point_in_ra: a, .. }, Setpoint::Twist { point_in_ra: b, .. }) => {
                a == b
            }
            (Setpoint::JointRates(_), Setpoint::JointRates(_)) => true,
            _ => false,
        };
        self.from = if blends { current } else { setpoint };
        self.to = setpoint;
        self.blended_secs = 0.0;
    }

    /// The setpoint in force now, part way through its blend.
    fn current(&self) -> Setpoint {
        let f = if self.blend_secs > 0.0 {
            (self.blended_secs / self.blend_secs).min(1.0)
        } else {
            1.0
        };
        match (self.from, self.to) {
            (Setpoint::Twist { twist: a, point_in_ra }, Setpoint::Twist { twist: b, .. }) => {
                Setpoint::Twist {
                    twist: Twist {
                        linear: a.linear + (b.linear - a.linear) * f,
                        angular: a.angular + (b.angular - a.angular) * f,
                    },
                    point_in_ra,
                }
            }
            (Setpoint::JointRates(a), Setpoint::JointRates(b)) => {
                Setpoint::JointRates(a + (b - a) * f)
            }
            (_, to) => to,
        }
    }

    /// The joint reference, radians.
    #[must_use]
    pub fn reference(&self) -> Joints {
        self.reference
    }

    /// The joint reference's rate, rad/s.
    #[must_use]
    pub fn rate(&self) -> Joints {
        self.rate
    }

    /// The rate on the way from the last one to `next` that takes the capped point to its cap at
    /// most: `next` itself when it is under the cap.
    fn toward_under_cap(&self, model: &ArmModel, next: &Joints) -> Joints {
        let Some((point_in_ra, cap)) = self.point_cap else { return *next };
        let pose = model.forward(&self.reference);
        let j = pose.jacobian_at(&pose.point_in_world(&point_in_ra));
        let linear = |r: &Joints| (j * r).fixed_rows::<3>(0).into_owned();
        let (a, b) = (linear(&self.rate), linear(next));
        if b.norm() <= cap {
            return *next;
        }
        if a.norm() >= cap {
            // Already over it at this pose: the least change that brings it back.
            return self.rate * (cap / a.norm());
        }
        // The largest c in [0, 1] with |a + c·(b − a)| = cap.
        let d = b - a;
        let (qa, qb, qc) = (d.dot(&d), 2.0 * a.dot(&d), a.dot(&a) - cap * cap);
        let c = (-qb + (qb * qb - 4.0 * qa * qc).max(0.0).sqrt()) / (2.0 * qa);
        self.rate + (next - self.rate) * c.clamp(0.0, 1.0)
    }

    /// Advances the reference by `dt_secs` under the setpoint in force.
    pub fn advance(&mut self, model: &ArmModel, dt_secs: f64) -> CoordinationReport {
        let steps = crate::control::periods::periods_in(dt_secs, self.substep_secs).max(1);
        let h = dt_secs / steps as f64;
        let mut report = CoordinationReport {
            speed_scale: 1.0,
            cell_scale: 1.0,
            ..CoordinationReport::default()
        };
        for _ in 0..steps {
            self.blended_secs += h;
            let step = match self.current() {
                Setpoint::Twist { twist, point_in_ra } => {
                    self.twist_step(model, &twist, &point_in_ra, h)
                }
                // A hold after a twist brakes along that twist.
                Setpoint::Hold => match self.moving {
                    Some((_, point)) if self.rate != Joints::zeros() => {
                        self.twist_step(model, &Twist::default(), &point, h)
                    }
                    _ => self.joint_step(&Joints::zeros(), h),
                },
                Setpoint::JointRates(rates) => self.joint_step(&rates, h),
            };
            report.damped |= step.damped;
            report.speed_scale = report.speed_scale.min(step.speed_scale);
            let mut rate = step.rate;
            // The stick cap on the active OT point as the joints move it: from the last rate
            // toward this one only as far as the cap allows (within the acceleration too).
            rate = self.toward_under_cap(model, &rate);
            // The work cell: the approach toward an obstacle within what the damper and the
            // braking allow.
            let mut moving = step.moving;
            if !self.envelope.is_empty() {
                let damped = self.envelope.apply(&rate, &self.rate, h, self.sliding);
                if damped != rate {
                    // Back within every joint's speed limit: a uniform scale keeps every
                    // approach within its bound (slowing an approach never breaks one); an
                    // opening asked within the arrival margin may be slowed with it.
                    let damped = damped * speed_limit_scale(&damped, &self.speed);
                    if rate.norm() > 1e-9 {
                        report.cell_scale = report.cell_scale.min(damped.norm() / rate.norm());
                    }
                    rate = damped;
                    moving = moving.map(|(_, point)| {
                        let pose = model.forward(&self.reference);
                        (twist_of_rates(&pose, &pose.point_in_world(&point), &rate), point)
                    });
                }
            }
            let (limit_scale, joint) = position_limit_scale(
                &self.reference,
                &rate,
                h,
                (&self.min, &self.max),
                &self.accel,
            );
            if joint.is_some() {
                report.limited_by = joint;
            }
            rate *= limit_scale;
            self.moving = moving.map(|(twist, point)| {
                let twist = Twist {
                    linear: twist.linear * limit_scale,
                    angular: twist.angular * limit_scale,
                };
                (twist, point)
            });
            self.reference += rate * h;
            self.envelope.advance(&rate, h);
            // Rounding must not carry the reference a hair past a limit.
            for i in 0..6 {
                self.reference[i] = self.reference[i].clamp(self.min[i], self.max[i]);
            }
            self.rate = rate;
        }
        report
    }

    /// One substep in joint space toward `rates`, scaled to the joints' speed limits, the change
    /// within their acceleration.
    fn joint_step(&self, rates: &Joints, h: f64) -> Step {
        let speed_scale = speed_limit_scale(rates, &self.speed);
        let rate = accel_limited(&self.rate, &(rates * speed_scale), &self.accel, h);
        Step { rate, moving: None, speed_scale, damped: false }
    }

    /// One substep toward the twist `wanted` of the point `point_in_ra`, scaled to the joints'
    /// speed limits, reached from the twist the reference moves by as far as the joints'
    /// acceleration allows (see [`twist_step`]), or that twist slowed where the joints cannot
    /// keep it (see [`slowed`]); in joint space where neither serves. The rates are those at the
    /// substep's midpoint, predicted from the present rates (a second-order step: rates held
    /// from its start would let the guided point drift by the square of the step).
    fn twist_step(
        &self,
        model: &ArmModel,
        wanted: &Twist,
        point_in_ra: &Vector3<f64>,
        h: f64,
    ) -> Step {
        let middle = self.reference + self.rate * (h / 2.0);
        let pose = model.forward(&middle);
        let a = pose.point_in_world(point_in_ra);
        let (to_rates, to_damped) =
            decoupled_rates(&pose, &a, &wanted.linear, &wanted.angular, &self.inversion);
        let speed_scale = speed_limit_scale(&to_rates, &self.speed);
        // Keeping a twist asks the joints for accelerations that grow as its square: slow it so
        // that keeping it takes at most a share of their acceleration, the rest left to change
        // it (the joints could otherwise not follow it without letting its point drift).
        let to =
            Twist { linear: wanted.linear * speed_scale, angular: wanted.angular * speed_scale };
        let ahead = model.forward(&(middle + to_rates * (speed_scale * h)));
        let (ahead_rates, _) = decoupled_rates(
            &ahead,
            &ahead.point_in_world(point_in_ra),
            &to.linear,
            &to.angular,
            &self.inversion,
        );
        let keeping = (ahead_rates - to_rates * speed_scale).abs();
        let budget = self.accel * h;
        let slowing = keeping
            .iter()
            .zip(budget.iter())
            .filter(|(k, _)| **k > 0.0)
            .map(|(k, b)| (KEEPING_SHARE * b / k).sqrt())
            .fold(1.0, f64::min);
        let to_rates = to_rates * (speed_scale * slowing);
        let to = Twist { linear: to.linear * slowing, angular: to.angular * slowing };
        let from = match self.moving {
            Some((twist, point)) => carried(&twist, &pose.point_in_world(&point), &a),
            None => twist_of_rates(&pose, &a, &self.rate),
        };
        let (from_rates, from_damped) =
            decoupled_rates(&pose, &a, &from.linear, &from.angular, &self.inversion);
        let damped = to_damped || from_damped;
        let (rate, twist) =
            if let Some(lambda) = twist_step(&self.rate, &from_rates, &to_rates, &budget) {
                let twist = Twist {
                    linear: from.linear + (to.linear - from.linear) * lambda,
                    angular: from.angular + (to.angular - from.angular) * lambda,
                };
                (from_rates + (to_rates - from_rates) * lambda, twist)
            } else if let Some(mu) = slowed(&self.rate, &from_rates, &budget) {
                (from_rates * mu, Twist { linear: from.linear * mu, angular: from.angular * mu })
            } else {
                let rate = accel_limited(&self.rate, &to_rates, &self.accel, h);
                return Step { rate, moving: None, speed_scale, damped };
            };
        Step { rate, moving: Some((twist, *point_in_ra)), speed_scale, damped }
    }
}

/// The outcome of one substep, before the position limits.
struct Step {
    /// The joint rates.
    rate: Joints,
    /// The twist they give and its point (in R_A), `None` for a step in joint space.
    moving: Option<(Twist, Vector3<f64>)>,
    /// The speed scale applied.
    speed_scale: f64,
    /// A block of the inversion was damped.
    damped: bool,
}
