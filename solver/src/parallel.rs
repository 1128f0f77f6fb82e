//! How the step uses threads: the passes over elements, nodes, patches and bonds are cut into
//! runs of [`RUN`] items, the runs go to the rayon threads of the pool the caller runs in, and
//! every sum, list and "first found" is gathered from them in index order. The runs are fixed by
//! the data, never by the thread count, so results are bit-identical on any number of threads
//! (and to a serial pass).
//!
//! A pass goes parallel only on a worker thread of a pool of more than one thread: a
//! [`crate::Simulation::run`] inside `rayon::ThreadPool::install` (the study runner gives each
//! case its own pool). Anywhere else (a test that steps a [`crate::System`] from its own thread,
//! a pool of one) the runs go in order on the calling thread and never touch a pool: handing
//! work to a pool from outside it costs tens of microseconds a pass.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Items per run of a parallel pass: a few hundred keep a run's arrays in cache and the
/// scheduling cost, about a microsecond a run, small against its work.
pub(crate) const RUN: usize = 256;

/// The least number of runs one thread takes from a parallel iterator over runs: 1 when the
/// calling thread is a worker of a pool with more than one thread, else all of them (the
/// iterator then folds them in order on the calling thread).
pub(crate) fn min_len() -> usize {
    if rayon::current_thread_index().is_some() && rayon::current_num_threads() > 1 {
        1
    } else {
        usize::MAX
    }
}

/// While alive, keeps every other thread of the current pool busy-waiting for this thread's
/// parallel passes ([`Team::gather`]). A thread that sleeps between passes has to be woken for
/// each (a futex and, on a virtual machine, an interrupt to an idle virtual CPU: some 50 µs
/// measured here, against passes of 20–300 µs), so a pass on two threads took longer than on
/// one; a waiting thread that keeps looking for work (`rayon::yield_now`) takes its share at
/// once. The price is that the team's threads stay busy while the caller runs serial code: a
/// team is worth its threads only when the pool has a core for each, which is how the study
/// runner sizes the pools it gives its cases.
pub(crate) struct Team {
    stop: Arc<AtomicBool>,
}

impl Team {
    /// A team of the current pool's threads, if this thread is a worker of a pool of more than
    /// one (else none: the passes run in order on this thread anyway).
    pub(crate) fn gather() -> Option<Self> {
        let me = rayon::current_thread_index()?;
        if rayon::current_num_threads() < 2 {
            return None;
        }
        let stop = Arc::new(AtomicBool::new(false));
        let done = Arc::clone(&stop);
        rayon::spawn_broadcast(move |ctx| {
            if ctx.index() == me {
                return;
            }
            let mut idle = 0u32;
            while !done.load(Ordering::Acquire) {
                if rayon::yield_now() == Some(rayon::Yield::Executed) {
                    idle = 0;
                } else {
                    idle = idle.wrapping_add(1);
                    if idle.is_multiple_of(64) {
                        // Give the core away now and then, in case it is oversubscribed.
                        std::thread::yield_now();
                    } else {
                        std::hint::spin_loop();
                    }
                }
            }
        });
        Some(Self { stop })
    }
}

impl Drop for Team {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Release);
    }
}
