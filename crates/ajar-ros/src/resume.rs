//! Noticing that this process was stopped and continued (`SIGSTOP` or Ctrl-Z, then `SIGCONT`).
//!
//! On Linux a thread blocked in `epoll_wait` while its process is stopped wakes with `EINTR`
//! when the process continues, even with no signal handler installed (signal(7), "Interruption
//! of system calls and library functions by stop signals"). RustDDS 0.15 ends its participant's
//! event loop and its discovery thread on any poll error (`dp_event_loop.rs`: "dp_event_loop
//! poll failed"; `discovery.rs`: "Failed in waiting of poll in discovery"), so after even a
//! brief pause the participant is silently deaf: nothing is sent or received and no new peer is
//! discovered, while every call on it still succeeds. Whoever owns a participant counts the
//! continues seen here and builds a new participant when the count moves.
//!
//! The handler only bumps an atomic counter (async-signal-safe) and is installed with
//! `SA_RESTART`, so no other call of the process is interrupted by it.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Once;

static CONTINUES: AtomicU64 = AtomicU64::new(0);
static INSTALL: Once = Once::new();

/// How many times this process has been continued after a stop since [`watch`] was first
/// called.
pub(crate) fn continues() -> u64 {
    CONTINUES.load(Ordering::SeqCst)
}

/// Starts counting continues (idempotent); returns the count now. Where it cannot be installed
/// (not Unix, or `sigaction` refused) the count stays 0 and a pause goes unnoticed.
pub(crate) fn watch() -> u64 {
    INSTALL.call_once(install);
    continues()
}

#[cfg(unix)]
extern "C" fn on_continue(_signal: libc::c_int) {
    CONTINUES.fetch_add(1, Ordering::SeqCst);
}

#[cfg(unix)]
fn install() {
    // SAFETY: `action` is fully initialised (zeroed, then the fields sigaction reads are set);
    // the handler only touches an atomic, which is async-signal-safe.
    unsafe {
        let mut action: libc::sigaction = std::mem::zeroed();
        action.sa_sigaction = on_continue as extern "C" fn(libc::c_int) as libc::sighandler_t;
        action.sa_flags = libc::SA_RESTART;
        libc::sigemptyset(&mut action.sa_mask);
        if libc::sigaction(libc::SIGCONT, &action, std::ptr::null_mut()) != 0 {
            eprintln!(
                "ajar: could not watch for SIGCONT ({}); a paused DDS participant will not \
                 be rebuilt",
                std::io::Error::last_os_error()
            );
        }
    }
}

#[cfg(not(unix))]
fn install() {}

#[cfg(all(test, unix))]
mod tests {
    use super::*;

    // Raising SIGCONT counts a continue for the whole process: no test of this binary may hold
    // a participant (the DDS loopback tests are in tests/, a process of their own).
    #[test]
    fn a_continue_is_counted() {
        let before = watch();
        // SAFETY: raising SIGCONT on a running process only runs the handler.
        assert_eq!(unsafe { libc::raise(libc::SIGCONT) }, 0);
        assert!(continues() > before);
    }
}
