//! The experiments' jobs over the machine's cores with `std::thread::scope`: every job is
//! independent and seeded, and results come back in job order, so a run is the same on one
//! core or many.

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Runs `f` on every job on up to `threads` threads (at least one) and returns the results in
/// job order; `done(n)` is called with the count finished so far after each job.
pub fn map<J: Sync, R: Send>(
    jobs: &[J],
    threads: usize,
    f: &(dyn Fn(&J) -> R + Sync),
    done: &(dyn Fn(usize) + Sync),
) -> Vec<R> {
    let next = AtomicUsize::new(0);
    let finished = AtomicUsize::new(0);
    let out: Mutex<Vec<Option<R>>> = Mutex::new((0..jobs.len()).map(|_| None).collect());
    let threads = threads.clamp(1, jobs.len().max(1));
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(job) = jobs.get(i) else { break };
                    let r = f(job);
                    if let Ok(mut o) = out.lock() {
                        o[i] = Some(r);
                    }
                    done(finished.fetch_add(1, Ordering::Relaxed) + 1);
                }
            });
        }
    });
    out.into_inner()
        .unwrap_or_default()
        .into_iter()
        .flatten()
        .collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn results_come_back_in_job_order_on_any_thread_count() {
        let jobs: Vec<u64> = (0..37).collect();
        let one = super::map(&jobs, 1, &|j| j * j, &|_| {});
        let three = super::map(&jobs, 3, &|j| j * j, &|_| {});
        assert_eq!(one, three);
        assert_eq!(one[6], 36);
        assert_eq!(one.len(), 37);
    }
}
