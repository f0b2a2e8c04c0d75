//! The cores of a CPU device kept running while a submission is in flight.
//!
//! On a CPU Vulkan driver (lavapipe) every dispatch wakes the driver's compute threads and
//! every barrier between dispatches puts them back to sleep; a core left with nothing to run
//! halts. On a virtual machine waking a halted core goes through the hypervisor, and the
//! woken thread waits until the host runs that core again: on a 2-core KVM guest, 1 % of the
//! compute threads' wake-ups in a frame of six dispatches waited more than a millisecond, a
//! quarter of the frame's time in all (docs/PERFORMANCE.md, fourteenth round).
//!
//! While a submission runs, and for [`LINGER`] after the last one ended (the next frame of a
//! loop of frames comes within it), one thread per core spins at the lowest scheduling
//! priority (Linux's `SCHED_IDLE`: it runs only where no other thread can, and a thread
//! that becomes runnable preempts it at once), so no core halts and a wake-up is a
//! reschedule of a running core. The spinning threads take no time from any other thread
//! (they do keep the cores busy: power, and a shared host's accounting); they park
//! otherwise. They are started once a process, on the first CPU device, and never at
//! normal priority: where the priority cannot be set (or off Linux) nothing spins.
//! `TILESHADE_KEEP_CORES_AWAKE=0` turns them off. What they do not fix: a busy core's
//! utilisation makes Linux skip its search for an idle core at a wake-up, so two of the
//! driver's threads can share a core for a while (the fourteenth round measured it).

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, OnceLock};
use std::thread::Thread;

/// The environment variable that turns the spinning threads off (`0`, `off`, `no`, `false`).
pub const KEEP_CORES_AWAKE_ENV: &str = "TILESHADE_KEEP_CORES_AWAKE";

/// The process's spinning threads and the count of submissions in flight.
pub(crate) struct CoreKeeper {
    in_flight: Arc<AtomicUsize>,
    spinners: Vec<Thread>,
}

/// Keeps the cores awake until dropped (one submission in flight).
pub(crate) struct Awake {
    keeper: &'static CoreKeeper,
}

impl Drop for Awake {
    fn drop(&mut self) {
        self.keeper.in_flight.fetch_sub(1, Ordering::Release);
    }
}

/// How long the threads go on spinning after the last submission ended, for the next one
/// of a loop of frames (their own wake-up would wait for a halted core too).
const LINGER: std::time::Duration = std::time::Duration::from_millis(50);

static KEEPER: OnceLock<Option<CoreKeeper>> = OnceLock::new();

/// The process's keeper, started on the first call; `None` when turned off or unsupported.
pub(crate) fn core_keeper() -> Option<&'static CoreKeeper> {
    KEEPER.get_or_init(CoreKeeper::start).as_ref()
}

/// The number of spinning threads this process started (0 before a CPU device was opened,
/// or where they are off).
pub fn core_keeper_threads() -> usize {
    KEEPER
        .get()
        .and_then(Option::as_ref)
        .map_or(0, CoreKeeper::spinner_count)
}

/// Whether the environment leaves the spinning threads on (the default).
fn keep_cores_awake_enabled() -> bool {
    enabled_by(std::env::var(KEEP_CORES_AWAKE_ENV).ok().as_deref())
}

/// Whether a value of [`KEEP_CORES_AWAKE_ENV`] (`None`: unset) leaves the threads on.
fn enabled_by(value: Option<&str>) -> bool {
    value.is_none_or(|v| {
        !matches!(
            v.trim().to_ascii_lowercase().as_str(),
            "0" | "off" | "no" | "false"
        )
    })
}

impl CoreKeeper {
    fn start() -> Option<CoreKeeper> {
        if !cfg!(target_os = "linux") || !keep_cores_awake_enabled() {
            return None;
        }
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let in_flight = Arc::new(AtomicUsize::new(0));
        let mut spinners = Vec::with_capacity(cores);
        for core in 0..cores {
            let flag = in_flight.clone();
            let spawned = std::thread::Builder::new()
                .name(format!("tileshade-awake-{core}"))
                .stack_size(64 * 1024)
                .spawn(move || spin_while_in_flight(&flag));
            match spawned {
                Ok(handle) => spinners.push(handle.thread().clone()),
                Err(_) => break,
            }
        }
        (!spinners.is_empty()).then_some(CoreKeeper {
            in_flight,
            spinners,
        })
    }

    /// Marks a submission in flight: the spinning threads run until the guard is dropped
    /// (and every other submission in flight has ended).
    pub(crate) fn awake(&'static self) -> Awake {
        self.in_flight.fetch_add(1, Ordering::Release);
        for spinner in &self.spinners {
            spinner.unpark();
        }
        Awake { keeper: self }
    }

    /// The number of spinning threads (one per core).
    pub(crate) fn spinner_count(&self) -> usize {
        self.spinners.len()
    }
}

/// A spinning thread's life: at the lowest priority, spin while a submission is in flight,
/// park otherwise (an unpark before the park makes the park return at once, so no
/// submission is missed). Returns, never to spin, when the priority cannot be lowered.
fn spin_while_in_flight(in_flight: &AtomicUsize) {
    if !lower_to_idle_priority() {
        return;
    }
    loop {
        let mut last_seen = std::time::Instant::now();
        loop {
            if in_flight.load(Ordering::Acquire) > 0 {
                last_seen = std::time::Instant::now();
            } else if last_seen.elapsed() > LINGER {
                break;
            }
            for _ in 0..64 {
                std::hint::spin_loop();
            }
        }
        std::thread::park();
    }
}

/// Puts the calling thread in Linux's `SCHED_IDLE` class; false where that fails.
#[cfg(target_os = "linux")]
fn lower_to_idle_priority() -> bool {
    let param = libc::sched_param { sched_priority: 0 };
    // SAFETY: pid 0 is the calling thread; `param` is a valid sched_param for SCHED_IDLE.
    unsafe { libc::sched_setscheduler(0, libc::SCHED_IDLE, &param) == 0 }
}

#[cfg(not(target_os = "linux"))]
fn lower_to_idle_priority() -> bool {
    false
}

#[cfg(all(test, target_os = "linux"))]
mod tests {
    use super::*;

    /// The scheduling policy of every thread of this process named `tileshade-awake-*`.
    fn spinner_policies() -> Vec<i32> {
        let mut policies = Vec::new();
        for task in std::fs::read_dir("/proc/self/task").expect("task list") {
            let task = task.expect("task entry");
            let comm = std::fs::read_to_string(task.path().join("comm")).unwrap_or_default();
            if !comm.starts_with("tileshade-awake") {
                continue;
            }
            let tid: i32 = task.file_name().to_string_lossy().parse().expect("tid");
            // SAFETY: querying a thread id of this process.
            policies.push(unsafe { libc::sched_getscheduler(tid) });
        }
        policies
    }

    #[test]
    fn spinners_run_only_at_idle_priority_and_count_submissions() {
        if !keep_cores_awake_enabled() {
            eprintln!("skipped: {KEEP_CORES_AWAKE_ENV} turns the spinning threads off");
            return;
        }
        let keeper = core_keeper().expect("the keeper starts on Linux");
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        assert_eq!(keeper.spinner_count(), cores);
        {
            let _first = keeper.awake();
            let _second = keeper.awake();
            assert_eq!(keeper.in_flight.load(Ordering::Acquire), 2);
        }
        assert_eq!(keeper.in_flight.load(Ordering::Acquire), 0);
        // The threads lower their own priority as they start: wait for that, then check
        // that none of them runs in any class but SCHED_IDLE.
        let deadline = std::time::Instant::now() + std::time::Duration::from_secs(10);
        loop {
            let policies = spinner_policies();
            if policies.len() == cores && policies.iter().all(|&p| p == libc::SCHED_IDLE) {
                break;
            }
            assert!(
                std::time::Instant::now() < deadline,
                "spinning threads' policies {policies:?}, expected {cores} × SCHED_IDLE ({})",
                libc::SCHED_IDLE
            );
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
    }

    #[test]
    fn only_an_off_value_turns_the_keeper_off() {
        for off in ["0", "off", "OFF", " no ", "false"] {
            assert!(!enabled_by(Some(off)), "{off:?}");
        }
        for on in ["1", "on", "yes", ""] {
            assert!(enabled_by(Some(on)), "{on:?}");
        }
        assert!(enabled_by(None));
    }
}
