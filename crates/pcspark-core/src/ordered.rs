//! Independent jobs 0..n run side by side on the rayon pool, their results taken one by one in
//! order ([`OrderedJobs::next_result`]). At most as many jobs run at once as the pool has threads, and
//! at most twice that many results are ahead of the consumer, so the memory a job needs is held
//! at most once per thread. A job's result depends on its index only, never on the thread that
//! ran it, so the sequence of results is the same for any thread count.
//!
//! The consumer may be any thread: one outside the pool waits for the next result; one of the
//! pool's own threads (inside `ThreadPool::install`) runs pending jobs while it waits, so a pool
//! of one thread runs the jobs one after another on the consumer. Dropping the jobs asks the
//! running ones to stop (the flag a job is given) and starts no more.

use std::collections::BTreeMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, TryRecvError, channel};

/// A job: index → result, `None` when it stopped because the flag was raised.
pub type Job<T> = dyn Fn(usize, &AtomicBool) -> Option<T> + Send + Sync;

/// Jobs 0..`count` on the current rayon pool, results in order.
pub struct OrderedJobs<T: Send + 'static> {
    job: Arc<Job<T>>,
    count: usize,
    threads: usize,
    /// Jobs started so far (0..dispatched).
    dispatched: usize,
    /// Started jobs whose result has not come back.
    running: usize,
    /// Index of the next result to give.
    next: usize,
    ready: BTreeMap<usize, Option<T>>,
    sender: Sender<(usize, Option<T>)>,
    receiver: Receiver<(usize, Option<T>)>,
    stop: Arc<AtomicBool>,
}

impl<T: Send + 'static> std::fmt::Debug for OrderedJobs<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OrderedJobs")
            .field("count", &self.count)
            .field("threads", &self.threads)
            .field("next", &self.next)
            .finish_non_exhaustive()
    }
}

impl<T: Send + 'static> OrderedJobs<T> {
    /// `count` jobs of `job`, on as many threads at once as the current rayon pool has.
    pub fn new(count: usize, job: Arc<Job<T>>) -> OrderedJobs<T> {
        let (sender, receiver) = channel();
        OrderedJobs {
            job,
            count,
            threads: rayon::current_num_threads().max(1),
            dispatched: 0,
            running: 0,
            next: 0,
            ready: BTreeMap::new(),
            sender,
            receiver,
            stop: Arc::new(AtomicBool::new(false)),
        }
    }

    /// The result of the next job in order (waiting for it), `None` once every result was taken.
    pub fn next_result(&mut self) -> Option<T> {
        if self.next == self.count {
            return None;
        }
        self.dispatch();
        let result = loop {
            if let Some(r) = self.ready.remove(&self.next) {
                break r;
            }
            self.receive();
            self.dispatch();
        };
        self.next += 1;
        self.dispatch();
        result
    }

    /// Start jobs while fewer than `threads` run and fewer than 2·`threads` results are ahead.
    fn dispatch(&mut self) {
        while self.dispatched < self.count
            && self.running < self.threads
            && self.dispatched < self.next + 2 * self.threads
        {
            let (k, job, sender, stop) = (
                self.dispatched,
                Arc::clone(&self.job),
                self.sender.clone(),
                Arc::clone(&self.stop),
            );
            rayon::spawn(move || {
                let result = if stop.load(Ordering::Relaxed) {
                    None
                } else {
                    job(k, &stop)
                };
                // The consumer may be gone (dropped): nothing then waits for the result.
                let _ = sender.send((k, result));
            });
            self.dispatched += 1;
            self.running += 1;
        }
    }

    /// Wait for one result. On a thread of the pool, pending jobs are run meanwhile; once none
    /// is pending, every started job is running on some thread, so blocking is safe.
    fn receive(&mut self) {
        let (k, result) = loop {
            match self.receiver.try_recv() {
                Ok(m) => break m,
                Err(TryRecvError::Disconnected) => return,
                Err(TryRecvError::Empty) => {}
            }
            if rayon::yield_now() != Some(rayon::Yield::Executed) {
                match self.receiver.recv() {
                    Ok(m) => break m,
                    Err(_) => return,
                }
            }
        };
        self.running -= 1;
        self.ready.insert(k, result);
    }
}

impl<T: Send + 'static> Drop for OrderedJobs<T> {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::AtomicUsize;

    /// Results in order for 1, 2 and 3 threads, never more jobs at once than threads.
    #[test]
    fn results_come_in_order_with_at_most_one_job_per_thread() {
        for threads in 1..=3 {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let (alive, most) = (Arc::new(AtomicUsize::new(0)), Arc::new(AtomicUsize::new(0)));
            let (a, m) = (Arc::clone(&alive), Arc::clone(&most));
            let job: Arc<Job<usize>> = Arc::new(move |k, _| {
                let now = a.fetch_add(1, Ordering::SeqCst) + 1;
                m.fetch_max(now, Ordering::SeqCst);
                // Later jobs finish first: the order must come from the consumer.
                std::thread::sleep(std::time::Duration::from_millis(20 - k as u64));
                a.fetch_sub(1, Ordering::SeqCst);
                Some(k * k)
            });
            let got: Vec<usize> = pool.install(|| {
                let mut jobs = OrderedJobs::new(12, job);
                std::iter::from_fn(|| jobs.next_result()).collect()
            });
            assert_eq!(got, (0..12).map(|k| k * k).collect::<Vec<_>>());
            let most = most.load(Ordering::SeqCst);
            assert!(most <= threads, "{most} jobs at once on {threads} threads");
        }
    }

    /// Dropping the jobs raises the flag of the running ones (a consumer outside the pool).
    #[test]
    fn dropping_stops_the_running_jobs() {
        let (started, stopped) = (Arc::new(AtomicUsize::new(0)), Arc::new(AtomicUsize::new(0)));
        let (a, b) = (Arc::clone(&started), Arc::clone(&stopped));
        let job: Arc<Job<()>> = Arc::new(move |k, stop| {
            if k == 0 {
                return Some(());
            }
            a.fetch_add(1, Ordering::SeqCst);
            let t = std::time::Instant::now();
            while !stop.load(Ordering::Relaxed) && t.elapsed().as_secs() < 10 {
                std::thread::sleep(std::time::Duration::from_millis(1));
            }
            if stop.load(Ordering::Relaxed) {
                b.fetch_add(1, Ordering::SeqCst);
            }
            None
        });
        let mut jobs = OrderedJobs::new(5, job);
        assert_eq!(jobs.next_result(), Some(()));
        std::thread::sleep(std::time::Duration::from_millis(50));
        drop(jobs);
        let t = std::time::Instant::now();
        while stopped.load(Ordering::SeqCst) < started.load(Ordering::SeqCst) {
            assert!(
                t.elapsed().as_secs() < 5,
                "a running job did not see the flag"
            );
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
        assert!(started.load(Ordering::SeqCst) <= rayon::current_num_threads());
    }
}
