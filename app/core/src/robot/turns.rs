//! Whole-turn aliases of an inverse-kinematics solution. A joint whose range spans more than a turn
//! reaches the same axis angle at several values q + 2πk (on the RV80, J4 over ±200° and J6 over
//! ±360°), and each is a configuration of its own: the arm gets there by another way, and a motion
//! from it winds the joint's cables differently. Every alias within the limits is listed, from the
//! limits alone (no joint is special); when some joint has none, the miss is measured from the alias
//! nearest its range.

use std::f64::consts::TAU;

use super::Joints;
use super::inverse::{IkError, IkSolution};

/// At most this many solutions are listed for one pose, and this many turns of one joint. Only an
/// arm whose joints span many turns each could reach them (the RV80 has at most 48 solutions:
/// eight branches, two turns of J4, three of J6).
pub(super) const MAX_SOLUTIONS: usize = 4096;
const MAX_TURNS: u32 = 64;

/// A solution that leaves the limits whatever the turns: its worst joint's excess (radians) and
/// the error that names that joint.
pub(super) type Miss = (f64, IkError);

/// An alias this close to a limit (radians) is taken as on it, and put there: the limit is not
/// lost to rounding.
const LIMIT_SLACK: f64 = 1e-12;

/// The aliases of one solution within the limits: joint i takes `first[i] + 2πk` for k in
/// `0..count[i]`, kept within `limits[i]`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Aliases {
    first: [f64; 6],
    count: [u32; 6],
    limits: [(f64, f64); 6],
}

impl Aliases {
    /// The aliases of `raw` within `limits` (lower, upper, radians), or the miss of the joint that
    /// is farthest outside its limits.
    #[inline]
    pub(super) fn within(raw: &Joints, limits: &[(f64, f64); 6]) -> Result<Self, Miss> {
        let mut aliases = Self { first: [0.0; 6], count: [0; 6], limits: *limits };
        let mut worst: Option<Miss> = None;
        for (i, &(lo, hi)) in limits.iter().enumerate() {
            // The lowest alias at or above the lower limit.
            let low = lowest_turn(raw[i], lo);
            if low <= hi + LIMIT_SLACK {
                let mut count = 1;
                while count < MAX_TURNS && low + f64::from(count) * TAU <= hi + LIMIT_SLACK {
                    count += 1;
                }
                aliases.first[i] = low;
                aliases.count[i] = count;
                continue;
            }
            // None fits: the nearer of the alias above the range and the one below it.
            let below = low - TAU;
            let (angle, excess) =
                if low - hi <= lo - below { (low, low - hi) } else { (below, lo - below) };
            if worst.is_none_or(|(e, _)| excess > e) {
                let error = IkError::JointLimit {
                    joint: i + 1,
                    angle_deg: angle.to_degrees(),
                    min_deg: lo.to_degrees(),
                    max_deg: hi.to_degrees(),
                };
                worst = Some((excess, error));
            }
        }
        worst.map_or(Ok(aliases), Err)
    }

    /// Appends every alias to `out` (until it holds [`MAX_SOLUTIONS`]), the one nearest to zero
    /// in every joint first, then by growing Σ|qᵢ|.
    #[inline]
    pub(super) fn push_into(&self, out: &mut Vec<IkSolution>) {
        let start = out.len();
        let mut k = [0u32; 6];
        while out.len() < MAX_SOLUTIONS {
            let q = Joints::from_fn(|i, _| {
                let (lo, hi) = self.limits[i];
                (self.first[i] + f64::from(k[i]) * TAU).clamp(lo, hi)
            });
            out.push(IkSolution { q });
            // The next combination, as an odometer over the joints' counts.
            let Some(i) = (0..6).find(|&i| k[i] + 1 < self.count[i]) else { break };
            k[i] += 1;
            k[..i].fill(0);
        }
        let items = &mut out[start..];
        if items.len() > SHORT {
            items.sort_by(|a, b| a.q.lp_norm(1).total_cmp(&b.q.lp_norm(1)));
            return;
        }
        // The same stable order by insertion, each key computed once.
        let mut keys = [0.0; SHORT];
        for (j, item) in items.iter().enumerate() {
            keys[j] = item.q.lp_norm(1);
        }
        for j in 1..items.len() {
            let (key, item) = (keys[j], items[j]);
            let mut m = j;
            while m > 0 && key.total_cmp(&keys[m - 1]).is_lt() {
                keys[m] = keys[m - 1];
                items[m] = items[m - 1];
                m -= 1;
            }
            keys[m] = key;
            items[m] = item;
        }
    }
}

/// Up to this many aliases are sorted by insertion.
const SHORT: usize = 32;

/// The lowest alias of `raw` at or above the lower limit `lo`.
#[inline]
fn lowest_turn(raw: f64, lo: f64) -> f64 {
    raw + turns_up(lo - LIMIT_SLACK - raw) * TAU
}

/// Whether some alias of the joint angle `raw` lies within `(lo, hi)`: exactly the test
/// [`Aliases::within`] makes.
#[inline]
pub(super) fn joint_fits(raw: f64, (lo, hi): (f64, f64)) -> bool {
    lowest_turn(raw, lo) <= hi + LIMIT_SLACK
}

/// `(x / TAU).ceil()`, bit for bit, by a product where that cannot change the result (the quotient
/// is then farther than its rounding from every integer), the division otherwise.
fn turns_up(x: f64) -> f64 {
    const INV_TAU: f64 = 1.0 / TAU;
    let t = x * INV_TAU;
    let up = ceil(t);
    if up - t > 1e-9 && t - (up - 1.0) > 1e-9 && t.abs() < 1e6 { up } else { ceil(x / TAU) }
}

/// `x.ceil()`, without the library call where the target has no rounding instruction: exact for
/// |x| < 2⁵² (an integer there is exact in both i64 and f64), the call beyond.
fn ceil(x: f64) -> f64 {
    if x.abs() < 4_503_599_627_370_496.0 {
        #[allow(clippy::cast_possible_truncation, clippy::cast_precision_loss)]
        let t = x as i64 as f64;
        if t < x { t + 1.0 } else { t }
    } else {
        x.ceil()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DEG: f64 = std::f64::consts::PI / 180.0;

    fn limits_deg(l: [(f64, f64); 6]) -> [(f64, f64); 6] {
        l.map(|(lo, hi)| (lo * DEG, hi * DEG))
    }

    fn aliases_deg(raw_deg: [f64; 6], limits: &[(f64, f64); 6]) -> Vec<Joints> {
        let mut out = Vec::new();
        Aliases::within(&(Joints::from(raw_deg) * DEG), limits).unwrap().push_into(&mut out);
        out.iter().map(|s| s.q / DEG).collect()
    }

    #[test]
    fn every_turn_within_the_limits_is_listed_nearest_to_zero_first() {
        let rv80 = [(-165.0, 165.0), (-70.0, 96.0), (-60.0, 65.0)];
        let rv80 = limits_deg([
            rv80[0],
            rv80[1],
            rv80[2],
            (-200.0, 200.0),
            (-120.0, 120.0),
            (-360.0, 360.0),
        ]);
        let found = aliases_deg([10.0, 20.0, -10.0, -170.0, 40.0, -110.0], &rv80);
        let expected = [
            [10.0, 20.0, -10.0, -170.0, 40.0, -110.0],
            [10.0, 20.0, -10.0, 190.0, 40.0, -110.0],
            [10.0, 20.0, -10.0, -170.0, 40.0, 250.0],
            [10.0, 20.0, -10.0, 190.0, 40.0, 250.0],
        ];
        assert_eq!(found.len(), expected.len(), "{found:?}");
        for (f, e) in found.iter().zip(expected) {
            assert!((f - Joints::from(e)).amax() < 1e-9, "{f} vs {e:?}");
        }
    }

    #[test]
    fn a_joint_at_its_limit_keeps_it_and_a_full_range_lists_three_turns() {
        let found = aliases_deg([0.0; 6], &limits_deg([(-360.0, 360.0); 6]));
        assert_eq!(found.len(), 3usize.pow(6));
        assert!(found.iter().all(|q| q.amax() <= 360.0 + 1e-9));
        assert_eq!(found[0], Joints::zeros());
        let found = aliases_deg([90.0; 6], &limits_deg([(-270.0, 90.0); 6]));
        assert_eq!(found.len(), 2usize.pow(6));
        assert!(found.iter().all(|q| q.max() <= 90.0));
    }

    #[test]
    fn the_miss_names_the_worst_joint_from_its_nearest_turn() {
        // J2 misses by 4°, J3 by 15°: J3 is named.
        let limits = limits_deg([
            (-10.0, 10.0),
            (-70.0, 96.0),
            (-60.0, 65.0),
            (-200.0, 200.0),
            (-120.0, 120.0),
            (0.0, 90.0),
        ]);
        let raw = Joints::from([0.0, 100.0, 80.0, 0.0, 0.0, 0.0]) * DEG;
        match Aliases::within(&raw, &limits) {
            Err((excess, IkError::JointLimit { joint: 3, angle_deg, .. })) => {
                assert!((excess / DEG - 15.0).abs() < 1e-9 && (angle_deg - 80.0).abs() < 1e-9);
            }
            other => panic!("{other:?}"),
        }
        // J6 (0…90°) at −170° misses by 100° from its turn at 190°, not by 170°.
        let raw = Joints::from([0.0, 0.0, 0.0, 0.0, 0.0, -170.0]) * DEG;
        match Aliases::within(&raw, &limits) {
            Err((excess, IkError::JointLimit { joint: 6, angle_deg, .. })) => {
                assert!((excess / DEG - 100.0).abs() < 1e-9, "{excess}");
                assert!((angle_deg - 190.0).abs() < 1e-9, "{angle_deg}");
            }
            other => panic!("{other:?}"),
        }
    }
}
