//! Capturing a command's `--json` output instead of printing it: how one file's result
//! becomes a record. Every command prints its JSON through [`crate::common::print_json`],
//! which hands the value here while a capture is active on the thread.

use std::cell::RefCell;

thread_local! {
    static CAPTURED: RefCell<Option<Vec<String>>> = const { RefCell::new(None) };
}

/// Stores `value` when a capture is active on this thread (and says whether it did).
pub(crate) fn store(value: &impl serde::Serialize) -> bool {
    CAPTURED.with(|c| match c.borrow_mut().as_mut() {
        Some(values) => {
            // As text, as the command prints it: an f32 (image metadata) reads back as
            // written (0.1), not widened (0.10000000149011612); a worker passes the text
            // on as it is (see `record::Raw`).
            values.push(serde_json::to_string(value).unwrap_or_else(|_| "null".into()));
            true
        }
        None => false,
    })
}

/// Runs `f` with a capture; returns what it returned and the JSON texts it printed.
pub(crate) fn capture<R>(f: impl FnOnce() -> R) -> (R, Vec<String>) {
    CAPTURED.with(|c| *c.borrow_mut() = Some(Vec::new()));
    struct Reset;
    impl Drop for Reset {
        fn drop(&mut self) {
            CAPTURED.with(|c| *c.borrow_mut() = None);
        }
    }
    let reset = Reset;
    let r = f();
    let values = CAPTURED.with(|c| c.borrow_mut().take()).unwrap_or_default();
    drop(reset);
    (r, values)
}
