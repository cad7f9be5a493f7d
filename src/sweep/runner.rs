//! The parallel block runner: evaluates designs `0..total` in parallel with rayon, block by
//! block, and hands each result to a sink **in design order**, so memory stays bounded by one
//! block whatever the number of designs, and the sink's output is the same for any thread
//! count. Thread count is the caller's (a rayon pool installed around the call).

use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};

use rayon::prelude::*;

/// How far a sweep is: in designs, and in their expected cost ([`super::cost`]), which the
/// estimate of the time left is weighted by.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    /// Designs finished so far (this run, including any skipped at the start).
    pub done: usize,
    /// Designs in the sweep.
    pub total: usize,
    /// Expected cost of the designs finished so far (including any skipped at the start).
    pub work_done: u64,
    /// Expected cost of every design of the sweep.
    pub work_total: u64,
    /// Designs and expected cost already done when this run started (a resumed run, a shard).
    pub at_start: (usize, u64),
}

impl Progress {
    /// The time left, s, for `elapsed_s` spent on this run's work: the remaining expected
    /// cost at the rate seen so far. `None` before any work.
    pub fn seconds_left(&self, elapsed_s: f64) -> Option<f64> {
        let done = self.work_done.checked_sub(self.at_start.1)?;
        (done > 0).then(|| {
            elapsed_s * self.work_total.saturating_sub(self.work_done) as f64 / done as f64
        })
    }
}

/// What [`run_blocks`] evaluates: `eval(i)` for each item, weighted by `cost(i)`; items with
/// the same `group(i)` are consecutive and evaluated in order by one worker (a design's
/// scenarios, which share its start-up and plateaus: evaluated apart, each worker would
/// compute them again).
pub struct Work<'w, T> {
    /// The evaluation of item i.
    pub eval: &'w (dyn Fn(usize) -> T + Sync),
    /// Its expected cost: the progress's weights and the blocks' lengths
    /// ([`BLOCK_MAX_COST_US`]).
    pub cost: &'w (dyn Fn(usize) -> u64 + Sync),
    /// Its group.
    pub group: &'w (dyn Fn(usize) -> usize + Sync),
}

/// A block is twice as long as the one before it, up to this many times the first: the
/// first rows reach the sink soon (a killed run keeps them), and a long sweep waits at few
/// block ends (each leaves cores idle while the block's last group finishes).
pub const BLOCK_GROWTH: usize = 8;

/// A block grows past its first length only while its expected cost ([`Work::cost`]) stays
/// below this, µs on one core: a cancel (checked between blocks) and the rows' arrival at
/// the sink wait at most some seconds on heavy rows (traction missions), while light rows
/// (fan duties) fill long blocks.
pub const BLOCK_MAX_COST_US: u64 = 4_000_000;

/// The end of the block from `lo`: `size` items (at least `min` and at most `size` while
/// its expected cost stays below [`BLOCK_MAX_COST_US`]), then on to the end of a group.
fn block_end<T>(lo: usize, (size, min): (usize, usize), total: usize, work: &Work<'_, T>) -> usize {
    let (mut hi, mut cost) = (lo, 0u64);
    let full = (lo + size).min(total);
    while hi < full && (hi < lo + min || cost < BLOCK_MAX_COST_US) {
        cost = cost.saturating_add((work.cost)(hi));
        hi += 1;
    }
    while hi < total && hi > lo && (work.group)(hi) == (work.group)(hi - 1) {
        hi += 1;
    }
    hi
}

/// Evaluates `work` for `i` in `start..total`, some `block_size` at a time in parallel (a
/// block ends at the end of a group; each block twice as long as the one before, up to
/// [`BLOCK_GROWTH`] times `block_size` and while its expected cost is below
/// [`BLOCK_MAX_COST_US`]), and calls `sink(i, result)` in increasing `i`.
/// `on_progress` is called (from worker threads) after each evaluation, with the work
/// weighted by its cost. Stops at the first sink error.
///
/// The sink of one block runs beside the evaluation of the next (`rayon::join`): a worker
/// that writes rows is not a worker that waits, and the other workers steal the block's
/// designs meanwhile. At most two blocks are held at a time.
pub fn run_blocks<T, E>(
    (start, total): (usize, usize),
    block_size: usize,
    work: &Work<'_, T>,
    sink: &mut (dyn FnMut(usize, T) -> Result<(), E> + Send),
    on_progress: &(dyn Fn(Progress) + Sync),
) -> Result<(), E>
where
    T: Send,
    E: Send,
{
    let Work { eval, cost, group } = *work;
    let block_size = block_size.max(1);
    let done = AtomicUsize::new(start);
    let work_total: u64 = (0..total).map(cost).sum();
    let at_start = (start, (0..start.min(total)).map(cost).sum());
    let work_done = AtomicU64::new(at_start.1);
    let one = |i: usize| {
        let r = eval(i);
        let (d, c) = (done.fetch_add(1, Ordering::Relaxed) + 1, cost(i));
        let w = work_done.fetch_add(c, Ordering::Relaxed) + c;
        on_progress(Progress {
            done: d,
            total,
            work_done: w,
            work_total,
            at_start,
        });
        r
    };
    let evaluate = |lo: usize, hi: usize| -> Vec<T> {
        let firsts: Vec<usize> = (lo..hi)
            .filter(|&i| i == lo || group(i) != group(i - 1))
            .collect();
        let groups: Vec<Vec<T>> = (0..firsts.len())
            .into_par_iter()
            .map(|k| {
                (firsts[k]..firsts.get(k + 1).copied().unwrap_or(hi))
                    .map(one)
                    .collect()
            })
            .collect();
        groups.into_iter().flatten().collect()
    };
    // The block evaluated last, waiting for the sink: (its first design, its results).
    let mut pending: (usize, Vec<T>) = (start, Vec::new());
    let (mut lo, mut size) = (start, block_size);
    while lo < total || !pending.1.is_empty() {
        let hi = block_end(lo, (size, block_size), total, work);
        let (first, block) = std::mem::take(&mut pending);
        let (sunk, next) = rayon::join(
            || (block.into_iter().enumerate()).try_for_each(|(k, r)| sink(first + k, r)),
            || evaluate(lo, hi),
        );
        sunk?;
        pending = (lo, next);
        lo = hi;
        size = (2 * size).min(BLOCK_GROWTH * block_size);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn collect(threads: usize, block: usize, group: usize) -> Vec<(usize, u64)> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut out = Vec::new();
        let work = Work {
            eval: &|i| (i as u64).wrapping_mul(2654435761) % 1009,
            cost: &|_| 1,
            group: &|i| i / group,
        };
        pool.install(|| {
            run_blocks::<u64, ()>(
                (0, 1000),
                block,
                &work,
                &mut |i, r| {
                    out.push((i, r));
                    Ok(())
                },
                &|_| {},
            )
        })
        .unwrap();
        out
    }

    /// Blocks of light items grow to their full length; heavy ones stop at the first
    /// length once their expected cost reaches the cap; either ends at a group's end.
    #[test]
    fn a_block_ends_at_its_length_its_cost_cap_or_its_groups_end() {
        let heavy = BLOCK_MAX_COST_US / 3;
        let work = Work {
            eval: &|i| i,
            cost: &|i| if i < 100 { 1 } else { heavy },
            group: &|i| i / 5,
        };
        // Light items: the full 32, then on to the group's end at 35.
        assert_eq!(block_end(0, (32, 8), 1000, &work), 35);
        // Heavy items from 100: the first 8 whatever their cost, then the group's end.
        assert_eq!(block_end(100, (32, 8), 1000, &work), 110);
        // Light then heavy: past the first 8 until the cost reaches the cap (3 heavy items
        // from 100), then the group's end.
        assert_eq!(block_end(80, (64, 8), 1000, &work), 105);
        // The end of the items.
        assert_eq!(block_end(990, (64, 8), 1000, &work), 1000);
    }

    #[test]
    fn results_arrive_in_order_for_any_thread_count_block_and_group() {
        let one = collect(1, 7, 1);
        assert_eq!(one.len(), 1000);
        assert!(one.iter().enumerate().all(|(k, (i, _))| k == *i));
        for (threads, block, group) in [(2, 7, 1), (2, 1000, 1), (2, 1, 1), (2, 7, 50), (2, 64, 3)]
        {
            assert_eq!(
                one,
                collect(threads, block, group),
                "{threads} {block} {group}"
            );
        }
    }

    /// A group's items are evaluated in order by one worker, in one block.
    #[test]
    fn a_group_is_evaluated_in_order_by_one_worker() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let seen = std::sync::Mutex::new(Vec::new());
        let eval = |i: usize| {
            seen.lock()
                .unwrap()
                .push((i, rayon::current_thread_index()));
            i
        };
        let work = Work {
            eval: &eval,
            cost: &|_| 1,
            group: &|i| i / 50,
        };
        pool.install(|| run_blocks::<usize, ()>((0, 500), 64, &work, &mut |_, _| Ok(()), &|_| {}))
            .unwrap();
        let seen = seen.into_inner().unwrap();
        for g in 0..10 {
            let items: Vec<_> = seen.iter().filter(|(i, _)| i / 50 == g).collect();
            assert!(
                items
                    .windows(2)
                    .all(|w| w[0].0 + 1 == w[1].0 && w[0].1 == w[1].1),
                "group {g}"
            );
        }
    }

    #[test]
    fn a_sink_error_stops_the_run() {
        let mut seen = 0;
        let work = Work {
            eval: &|i| i,
            cost: &|_| 1,
            group: &|i| i,
        };
        let r = run_blocks(
            (0, 100),
            10,
            &work,
            &mut |i, _| {
                seen += 1;
                if i == 25 { Err("stop") } else { Ok(()) }
            },
            &|_| {},
        );
        assert_eq!(r, Err("stop"));
        assert_eq!(seen, 26);
    }

    #[test]
    fn progress_counts_every_design_and_its_cost() {
        let max = AtomicUsize::new(0);
        let max_work = AtomicU64::new(0);
        // Design i costs i + 1: the 5 skipped ones 15, all 50 of them 1275.
        let cost = |i: usize| i as u64 + 1;
        let work = Work {
            eval: &|i| i,
            cost: &cost,
            group: &|i| i,
        };
        run_blocks::<usize, ()>((5, 50), 8, &work, &mut |_, _| Ok(()), &|p| {
            max.fetch_max(p.done, Ordering::Relaxed);
            max_work.fetch_max(p.work_done, Ordering::Relaxed);
            assert_eq!((p.total, p.work_total, p.at_start), (50, 1275, (5, 15)));
            assert!(p.work_done > 15 && p.work_done <= 1275, "{p:?}");
        })
        .unwrap();
        assert_eq!(max.load(Ordering::Relaxed), 50);
        assert_eq!(max_work.load(Ordering::Relaxed), 1275);
    }

    #[test]
    fn the_time_left_is_the_remaining_cost_at_the_rate_seen() {
        let p = Progress {
            done: 10,
            total: 100,
            work_done: 400,
            work_total: 1000,
            at_start: (2, 100),
        };
        // 300 units since the start (100 were done before) took 30 s: 600 left take 60 s.
        assert_eq!(p.seconds_left(30.0), Some(60.0));
        let none_yet = Progress {
            at_start: (10, 400),
            ..p
        };
        assert_eq!(none_yet.seconds_left(30.0), None);
    }
}
