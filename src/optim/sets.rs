//! Drive sets: one design per drive of the study. Every objective (motor mass, energy per
//! shift, …: two or three of them) is a sum over the members, so the Pareto front of the sets
//! is the front of the sum of the per-drive fronts (see [`super::pareto`]): the cross product
//! of every feasible design is never enumerated.

use super::pareto::{Point, front, sum_front};

/// Design ids of a set, one per drive in the study's order.
pub type SetKey = Vec<usize>;

/// The Pareto-optimal sets.
#[derive(Debug, Clone, PartialEq)]
pub struct SetFront {
    /// Non-dominated sets, in lexicographic order of their objectives (so by the first
    /// objective ascending).
    pub front: Vec<Point<SetKey>>,
}

impl SetFront {
    /// The set the report describes: the best in the study's first objective.
    pub fn chosen(&self) -> Option<&Point<SetKey>> {
        self.best(0)
    }

    /// The set best in objective `k` (ties: the lexicographic order of the objectives, then
    /// the smallest ids). A minimum of one objective is always on the front.
    pub fn best(&self, k: usize) -> Option<&Point<SetKey>> {
        self.front.iter().min_by(|x, y| {
            x.v[k]
                .total_cmp(&y.v[k])
                .then_with(|| super::pareto::order(x, y))
        })
    }
}

/// The front of the sets from the per-drive fronts (each a list of points keyed by design
/// id), in the study's drive order. The sums are formed left to right, so the objective
/// values are bit-identical to adding the members in drive order. No drives, or a drive
/// without a feasible design, give no sets.
pub fn set_front(drives: &[Vec<Point<usize>>]) -> SetFront {
    let Some((first, rest)) = drives.split_first() else {
        return SetFront { front: Vec::new() };
    };
    let mut acc: Vec<Point<SetKey>> = front(first.to_vec())
        .into_iter()
        .map(|p| Point {
            v: p.v,
            key: vec![p.key],
        })
        .collect();
    for d in rest {
        acc = sum_front(&acc, &front(d.to_vec()), |k: &SetKey, x: &usize| {
            let mut k = k.clone();
            k.push(*x);
            k
        });
    }
    SetFront { front: acc }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(a: f64, b: f64, key: usize) -> Point<usize> {
        Point::two(a, b, key)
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
                        v: std::array::from_fn(|i| x.v[i] + y.v[i] + z.v[i]),
                        key: vec![x.key, y.key, z.key],
                    });
                }
            }
        }
        let brute = front(all);
        let fast = set_front(&[t, f, h]);
        assert_eq!(fast.front.len(), brute.len());
        for (x, y) in fast.front.iter().zip(&brute) {
            assert_eq!(x.key, y.key);
            assert_eq!(x.v.map(f64::to_bits), y.v.map(f64::to_bits));
        }
        assert_eq!(fast.best(0).unwrap().key, vec![0, 100, 202]);
        assert_eq!(fast.best(1).unwrap().key, vec![3, 102, 201]);
    }

    #[test]
    fn an_empty_drive_gives_no_sets() {
        let t = vec![p(1.0, 1.0, 0)];
        let s = set_front(&[t.clone(), vec![], t.clone()]);
        assert!(s.front.is_empty() && s.best(0).is_none());
        assert!(set_front(&[]).front.is_empty());
        // One drive: its own front.
        assert_eq!(set_front(&[t]).front.len(), 1);
    }
}
