//! Drive sets: one traction, one fan and one electrohydraulic design. Both objectives (set
//! mass, DC energy per shift) are sums over the members, so the Pareto front of the sets is
//! the front of the sum of the per-drive fronts (see [`super::pareto`]): the cross product of
//! every feasible design is never enumerated.

use super::pareto::{Point, front, sum_front};

/// Design ids of a set: (traction, fan, hydraulic).
pub type SetKey = (usize, usize, usize);

/// The Pareto-optimal sets and the two extreme ones.
#[derive(Debug, Clone, PartialEq)]
pub struct SetFront {
    /// Non-dominated sets, by mass ascending (energy descending).
    pub front: Vec<Point<SetKey>>,
}

impl SetFront {
    /// The lightest set (ties: least energy, then smallest ids).
    pub fn min_mass(&self) -> Option<&Point<SetKey>> {
        self.front.first()
    }

    /// The least-energy set (ties: lightest, then smallest ids).
    pub fn min_energy(&self) -> Option<&Point<SetKey>> {
        self.front.last()
    }
}

/// The front of the sets from the three per-drive fronts (each a list of (mass, energy,
/// design id)). The sums are formed as (traction + fan) + hydraulic, always in that order, so
/// the objective values are bit-identical to adding the three members in that order.
pub fn set_front(
    traction: &[Point<usize>],
    fan: &[Point<usize>],
    hydraulic: &[Point<usize>],
) -> SetFront {
    let (t, f, h) = (
        front(traction.to_vec()),
        front(fan.to_vec()),
        front(hydraulic.to_vec()),
    );
    let tf = sum_front(&t, &f, |a, b| (*a, *b));
    SetFront {
        front: sum_front(&tf, &h, |ab, c| (ab.0, ab.1, *c)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(a: f64, b: f64, key: usize) -> Point<usize> {
        Point { a, b, key }
    }

    #[test]
    fn front_of_sets_equals_brute_force_bit_for_bit() {
        // A small "catalog": a few designs per drive with awkward decimals.
        let t: Vec<_> = [
            (20.3, 7.11),
            (25.1, 6.93),
            (20.5, 7.5),
            (42.0, 6.2),
            (33.3, 6.93),
        ]
        .iter()
        .enumerate()
        .map(|(k, &(a, b))| p(a, b, k))
        .collect();
        let f: Vec<_> = [(7.3, 9.7), (9.4, 9.1), (25.0, 9.05), (7.3, 9.8)]
            .iter()
            .enumerate()
            .map(|(k, &(a, b))| p(a, b, 100 + k))
            .collect();
        let h: Vec<_> = [(7.3, 2.2), (9.4, 2.1), (5.2, 2.9), (11.0, 2.1)]
            .iter()
            .enumerate()
            .map(|(k, &(a, b))| p(a, b, 200 + k))
            .collect();
        let mut all = Vec::new();
        for x in &t {
            for y in &f {
                for z in &h {
                    all.push(Point {
                        a: x.a + y.a + z.a,
                        b: x.b + y.b + z.b,
                        key: (x.key, y.key, z.key),
                    });
                }
            }
        }
        let brute = front(all);
        let fast = set_front(&t, &f, &h);
        assert_eq!(fast.front.len(), brute.len());
        for (x, y) in fast.front.iter().zip(&brute) {
            assert_eq!(x.key, y.key);
            assert_eq!(x.a.to_bits(), y.a.to_bits());
            assert_eq!(x.b.to_bits(), y.b.to_bits());
        }
        assert_eq!(fast.min_mass().unwrap().key, (0, 100, 202));
        assert_eq!(fast.min_energy().unwrap().key, (3, 102, 201));
    }

    #[test]
    fn an_empty_drive_gives_no_sets() {
        let t = vec![p(1.0, 1.0, 0)];
        let s = set_front(&t, &[], &t);
        assert!(s.front.is_empty() && s.min_mass().is_none());
    }
}
