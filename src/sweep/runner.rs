//! The parallel block runner: evaluates designs `0..total` in parallel with rayon, block by
//! block, and hands each result to a sink **in design order**, so memory stays bounded by one
//! block whatever the number of designs, and the sink's output is the same for any thread
//! count. Thread count is the caller's (a rayon pool installed around the call).

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

/// How far a sweep is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    /// Designs finished so far (this run, including any skipped at the start).
    pub done: usize,
    /// Designs in the sweep.
    pub total: usize,
}

/// Evaluates `eval(i)` for `i` in `start..total`, `block_size` at a time in parallel, and
/// calls `sink(i, result)` in increasing `i`. `on_progress` is called (from worker threads)
/// after each evaluation. Stops at the first sink error.
pub fn run_blocks<T, E>(
    start: usize,
    total: usize,
    block_size: usize,
    eval: &(dyn Fn(usize) -> T + Sync),
    sink: &mut dyn FnMut(usize, T) -> Result<(), E>,
    on_progress: &(dyn Fn(Progress) + Sync),
) -> Result<(), E>
where
    T: Send,
{
    let block_size = block_size.max(1);
    let done = AtomicUsize::new(start);
    let mut lo = start;
    while lo < total {
        let hi = (lo + block_size).min(total);
        let results: Vec<T> = (lo..hi)
            .into_par_iter()
            .map(|i| {
                let r = eval(i);
                let d = done.fetch_add(1, Ordering::Relaxed) + 1;
                on_progress(Progress { done: d, total });
                r
            })
            .collect();
        for (k, r) in results.into_iter().enumerate() {
            sink(lo + k, r)?;
        }
        lo = hi;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn collect(threads: usize, block: usize) -> Vec<(usize, u64)> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut out = Vec::new();
        pool.install(|| {
            run_blocks::<u64, ()>(
                0,
                1000,
                block,
                &|i| (i as u64).wrapping_mul(2654435761) % 1009,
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

    #[test]
    fn results_arrive_in_order_for_any_thread_count_and_block() {
        let one = collect(1, 7);
        assert_eq!(one.len(), 1000);
        assert!(one.iter().enumerate().all(|(k, (i, _))| k == *i));
        assert_eq!(one, collect(2, 7));
        assert_eq!(one, collect(2, 1000));
        assert_eq!(one, collect(2, 1));
    }

    #[test]
    fn a_sink_error_stops_the_run() {
        let mut seen = 0;
        let r = run_blocks(
            0,
            100,
            10,
            &|i| i,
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
    fn progress_counts_every_design() {
        let max = AtomicUsize::new(0);
        run_blocks::<usize, ()>(5, 50, 8, &|i| i, &mut |_, _| Ok(()), &|p| {
            max.fetch_max(p.done, Ordering::Relaxed);
            assert_eq!(p.total, 50);
        })
        .unwrap();
        assert_eq!(max.load(Ordering::Relaxed), 50);
    }
}
