//! A two-way fork–join for work of tens of microseconds to milliseconds: one model build's
//! two sides, half of an OPTIMIZE round's trials (while the helper runs one job, every other
//! [`join`] runs both its closures on its caller's thread).
//!
//! Thread pools put idle workers to sleep, and on a virtual machine waking a sleeping core
//! costs tens of microseconds (measured here: two 5 µs tasks took 17 µs with `rayon::join`
//! against 9.4 µs one after the other, two 33 µs tasks 116 µs against 66 µs) — as much as a
//! build's half. [`join`] hands its second closure to one helper thread that keeps spinning
//! for [`SPIN`] after each job, so that builds that follow each other (a drag, a motion, an
//! optimisation, a benchmark) find it awake (then two 33 µs tasks take 34 µs); and the
//! caller takes the closure back and runs it itself when the helper has not started it by
//! the time the first closure is done (the helper asleep, or busy with another caller). The
//! result never depends on which thread ran what.
//!
//! The helper is not used on a machine with one core, with `CURVEFOLD_THREADS=1` in the
//! environment, or inside [`serial`] (for callers that already keep every core busy, such as
//! a parallel batch of motion frames).

use std::cell::Cell;
use std::panic::{AssertUnwindSafe, catch_unwind, resume_unwind};
use std::sync::atomic::{AtomicBool, AtomicU8, AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex, OnceLock};
use std::time::{Duration, Instant};

/// How long the helper stays awake after a job before it sleeps.
pub const SPIN: Duration = Duration::from_millis(2);

/// The helper's slot is free.
const IDLE: u8 = 0;
/// A caller owns the slot and has posted (or is posting) a job.
const POSTED: u8 = 1;

type Job = Box<dyn FnOnce() + Send>;

struct Helper {
    /// Who owns the job slot: [`IDLE`] or [`POSTED`] (one caller at a time).
    state: AtomicU8,
    /// The posted job, until the helper or its caller takes it.
    job: Mutex<Option<Job>>,
    /// Counts posted jobs: the helper watches it instead of the job's lock.
    posted: AtomicU64,
    sleeping: AtomicBool,
    bell: Mutex<()>,
    wake: Condvar,
}

fn helper() -> Option<&'static Helper> {
    static HELPER: OnceLock<Option<&'static Helper>> = OnceLock::new();
    *HELPER.get_or_init(|| {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let off = std::env::var("CURVEFOLD_THREADS").is_ok_and(|v| v.trim() == "1");
        if cores < 2 || off {
            return None;
        }
        let h: &'static Helper = Box::leak(Box::new(Helper {
            state: AtomicU8::new(IDLE),
            job: Mutex::new(None),
            posted: AtomicU64::new(0),
            sleeping: AtomicBool::new(false),
            bell: Mutex::new(()),
            wake: Condvar::new(),
        }));
        std::thread::Builder::new()
            .name("curvefold-helper".into())
            .spawn(move || h.run())
            .ok()
            .map(|_| h)
    })
}

impl Helper {
    fn run(&self) {
        let mut seen = 0u64;
        let mut awake_until = Instant::now() + SPIN;
        let mut spins = 0u32;
        loop {
            let now_posted = self.posted.load(Ordering::SeqCst);
            if now_posted != seen {
                seen = now_posted;
                // `None` when its caller took it back first.
                let job = self.job.lock().ok().and_then(|mut j| j.take());
                if let Some(job) = job {
                    job();
                }
                awake_until = Instant::now() + SPIN;
                continue;
            }
            std::hint::spin_loop();
            spins = spins.wrapping_add(1);
            if spins.is_multiple_of(64) && Instant::now() > awake_until {
                self.sleep(seen);
                awake_until = Instant::now() + SPIN;
            }
        }
    }

    /// Sleeps until a job is posted after the `seen`-th (a caller that finds `sleeping` set
    /// rings the bell; the count is read again under the bell's lock, so no job is missed).
    fn sleep(&self, seen: u64) {
        let Ok(mut guard) = self.bell.lock() else {
            return;
        };
        self.sleeping.store(true, Ordering::SeqCst);
        while self.posted.load(Ordering::SeqCst) == seen {
            match self.wake.wait_timeout(guard, Duration::from_millis(100)) {
                Ok((g, _)) => guard = g,
                Err(_) => break,
            }
        }
        self.sleeping.store(false, Ordering::SeqCst);
    }
}

/// Whether [`join`] runs everything on its caller's thread here (one core, or
/// `CURVEFOLD_THREADS=1`).
pub fn disabled() -> bool {
    helper().is_none()
}

thread_local! {
    static SERIAL: Cell<bool> = const { Cell::new(false) };
}

/// Runs `f` with every [`join`] inside it (on this thread) running both closures here.
pub fn serial<R>(f: impl FnOnce() -> R) -> R {
    let before = SERIAL.with(|s| s.replace(true));
    struct Restore(bool);
    impl Drop for Restore {
        fn drop(&mut self) {
            SERIAL.with(|s| s.set(self.0));
        }
    }
    let _restore = Restore(before);
    f()
}

/// Runs `a` on this thread and `b` on the helper thread when it is awake and free, else
/// also here; returns both results. A panic in either is resumed here, after both ended.
pub fn join<RA, RB>(a: impl FnOnce() -> RA, b: impl FnOnce() -> RB + Send + 'static) -> (RA, RB)
where
    RB: Send + 'static,
{
    let helper = helper().filter(|_| !SERIAL.with(Cell::get));
    let Some(h) = helper.filter(|h| {
        h.state
            .compare_exchange(IDLE, POSTED, Ordering::SeqCst, Ordering::SeqCst)
            .is_ok()
    }) else {
        return (a(), b());
    };
    let out: Arc<Mutex<Option<std::thread::Result<RB>>>> = Arc::new(Mutex::new(None));
    let done = Arc::new(AtomicBool::new(false));
    let job: Job = {
        let (out, done) = (out.clone(), done.clone());
        Box::new(move || {
            let r = catch_unwind(AssertUnwindSafe(b));
            if let Ok(mut slot) = out.lock() {
                *slot = Some(r);
            }
            done.store(true, Ordering::SeqCst);
        })
    };
    if let Ok(mut slot) = h.job.lock() {
        *slot = Some(job);
    }
    h.posted.fetch_add(1, Ordering::SeqCst);
    if h.sleeping.load(Ordering::SeqCst) {
        let _bell = h.bell.lock();
        h.wake.notify_one();
    }
    let ra = catch_unwind(AssertUnwindSafe(a));
    // Take the job back if the helper has not started it; else wait for it.
    let mine = h.job.lock().ok().and_then(|mut j| j.take());
    if let Some(job) = mine {
        job();
    } else {
        let t0 = Instant::now();
        while !done.load(Ordering::SeqCst) {
            if t0.elapsed() < Duration::from_micros(200) {
                std::hint::spin_loop();
            } else {
                std::thread::yield_now();
            }
        }
    }
    h.state.store(IDLE, Ordering::SeqCst);
    let rb = out.lock().ok().and_then(|mut s| s.take());
    match (ra, rb) {
        (Ok(ra), Some(Ok(rb))) => (ra, rb),
        (Err(p), _) | (_, Some(Err(p))) => resume_unwind(p),
        (Ok(_), None) => unreachable!("the job ran and stored its result before `done`"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_results_come_back_in_order_whoever_runs_them() {
        for i in 0..2000u64 {
            let (a, b) = join(move || i * 3, move || i * 7);
            assert_eq!((a, b), (i * 3, i * 7));
        }
        let (a, b) = serial(|| join(|| 1, || 2));
        assert_eq!((a, b), (1, 2));
    }

    #[test]
    fn joins_from_several_threads_at_once_all_complete() {
        let handles: Vec<_> = (0..4u64)
            .map(|t| {
                std::thread::spawn(move || {
                    (0..500u64)
                        .map(|i| {
                            let (a, b) = join(move || t + i, move || t * i);
                            a + b
                        })
                        .sum::<u64>()
                })
            })
            .collect();
        for (t, h) in handles.into_iter().enumerate() {
            let t = t as u64;
            let want: u64 = (0..500u64).map(|i| t + i + t * i).sum();
            assert_eq!(h.join().unwrap(), want);
        }
    }

    #[test]
    fn a_panic_in_the_second_closure_reaches_the_caller() {
        let r = catch_unwind(|| join(|| 1, || -> u32 { panic!("b failed") }));
        assert!(r.is_err());
        // The helper is still usable afterwards.
        assert_eq!(join(|| 2, || 3), (2, 3));
    }
}
