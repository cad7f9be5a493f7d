//! Two-objective Pareto fronts (both minimised), and the front of sums.
//!
//! A point dominates another if it is no worse in both objectives and better in at least one.
//! Fronts are kept sorted by the first objective, ties broken by the second and then by the
//! caller's key, so every result is deterministic and independent of input order.
//!
//! **Front of sums.** For sets made of one member from each of several groups, with both
//! objectives summed over the members, the Pareto front of the sets is the non-dominated part
//! of the Minkowski sum of the per-group fronts: a set containing a dominated member is
//! dominated by the same set with that member replaced by one dominating it. So
//! `front(A ⊕ B ⊕ C) = front(front(front(A) ⊕ front(B)) ⊕ front(C))`, and the reduction is
//! associative and commutative (tested against brute force over every set).

use std::cmp::Ordering;

/// A point of a front: two objectives and a key that identifies it (ties broken by the key).
#[derive(Debug, Clone, PartialEq)]
pub struct Point<K> {
    /// First objective (e.g. mass, kg).
    pub a: f64,
    /// Second objective (e.g. energy, kWh).
    pub b: f64,
    /// What the point is (e.g. a design id, or the ids of a set).
    pub key: K,
}

fn order<K: Ord>(x: &Point<K>, y: &Point<K>) -> Ordering {
    x.a.total_cmp(&y.a)
        .then(x.b.total_cmp(&y.b))
        .then_with(|| x.key.cmp(&y.key))
}

/// The non-dominated points of `points`, sorted by `a` ascending (so `b` strictly descending).
/// Of exactly equal points only the one with the smallest key is kept. Non-finite points are
/// dropped.
pub fn front<K: Ord>(mut points: Vec<Point<K>>) -> Vec<Point<K>> {
    points.retain(|p| p.a.is_finite() && p.b.is_finite());
    // `total_cmp` orders −0.0 before 0.0; adding 0.0 turns −0.0 into 0.0 and changes nothing
    // else, so equal objectives compare equal.
    for p in &mut points {
        p.a += 0.0;
        p.b += 0.0;
    }
    points.sort_by(order);
    let mut out: Vec<Point<K>> = Vec::new();
    for p in points {
        // Sorted by a, then b: p is dominated iff some kept point has b <= p.b.
        match out.last() {
            Some(last) if last.b <= p.b => {}
            _ => out.push(p),
        }
    }
    out
}

/// The front of the Minkowski sum of two fronts: every pair summed, keys combined by `join`.
pub fn sum_front<K: Ord, L: Ord, M: Ord>(
    x: &[Point<K>],
    y: &[Point<L>],
    join: impl Fn(&K, &L) -> M,
) -> Vec<Point<M>> {
    let mut all = Vec::with_capacity(x.len() * y.len());
    for p in x {
        for q in y {
            all.push(Point {
                a: p.a + q.a,
                b: p.b + q.b,
                key: join(&p.key, &q.key),
            });
        }
    }
    front(all)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn pts(v: &[(f64, f64)]) -> Vec<Point<usize>> {
        v.iter()
            .enumerate()
            .map(|(key, &(a, b))| Point { a, b, key })
            .collect()
    }

    fn dominates(p: &Point<usize>, q: &Point<usize>) -> bool {
        p.a <= q.a && p.b <= q.b && (p.a < q.a || p.b < q.b)
    }

    #[test]
    fn front_of_a_small_set() {
        let f = front(pts(&[
            (3.0, 1.0),
            (1.0, 3.0),
            (2.0, 2.0),
            (2.0, 3.0),
            (4.0, 4.0),
        ]));
        let keys: Vec<usize> = f.iter().map(|p| p.key).collect();
        assert_eq!(keys, vec![1, 2, 0]);
    }

    #[test]
    fn equal_points_keep_the_smallest_key() {
        let f = front(pts(&[(1.0, 1.0), (1.0, 1.0)]));
        assert_eq!(f.len(), 1);
        assert_eq!(f[0].key, 0);
    }

    proptest! {
        #[test]
        fn front_is_mutually_non_dominated_and_covers_everything(
            v in prop::collection::vec((0u8..20, 0u8..20), 0..40)
        ) {
            let p = pts(&v.iter().map(|&(a, b)| (f64::from(a), f64::from(b))).collect::<Vec<_>>());
            let f = front(p.clone());
            for x in &f {
                for y in &f {
                    prop_assert!(!dominates(x, y));
                }
            }
            // Every input point is dominated by or equal to a front point.
            for q in &p {
                prop_assert!(f.iter().any(|x| x.a <= q.a && x.b <= q.b));
            }
        }

        #[test]
        fn front_does_not_depend_on_input_order(
            v in prop::collection::vec((0u8..20, 0u8..20), 0..30), seed in 0u64..1000
        ) {
            let p = pts(&v.iter().map(|&(a, b)| (f64::from(a), f64::from(b))).collect::<Vec<_>>());
            let mut q = p.clone();
            // a deterministic shuffle
            let n = q.len();
            for i in (1..n).rev() {
                let j = ((seed.wrapping_mul(6364136223846793005).wrapping_add(i as u64)) % (i as u64 + 1)) as usize;
                q.swap(i, j);
            }
            prop_assert_eq!(front(p), front(q));
        }

        #[test]
        fn front_of_sums_equals_brute_force_over_every_set(
            x in prop::collection::vec((0u8..15, 0u8..15), 1..8),
            y in prop::collection::vec((0u8..15, 0u8..15), 1..8),
            z in prop::collection::vec((0u8..15, 0u8..15), 1..8),
        ) {
            let f = |v: &Vec<(u8, u8)>| pts(&v.iter().map(|&(a, b)| (f64::from(a), f64::from(b))).collect::<Vec<_>>());
            let (x, y, z) = (f(&x), f(&y), f(&z));
            let mut all = Vec::new();
            for p in &x { for q in &y { for r in &z {
                all.push(Point { a: p.a + q.a + r.a, b: p.b + q.b + r.b, key: (p.key, q.key, r.key) });
            }}}
            let brute = front(all);
            let xy = sum_front(&front(x.clone()), &front(y.clone()), |p, q| (*p, *q));
            let reduced = sum_front(&xy, &front(z.clone()), |pq, r| (pq.0, pq.1, *r));
            // Associativity: (y ⊕ z) first gives the same front.
            let yz = sum_front(&front(y), &front(z), |q, r| (*q, *r));
            let other = sum_front(&front(x), &yz, |p, qr| (*p, qr.0, qr.1));
            prop_assert_eq!(&brute, &reduced);
            prop_assert_eq!(&brute, &other);
        }
    }
}
