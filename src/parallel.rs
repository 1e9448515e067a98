//! The one parallel pattern vdyn uses: independent work items shared out over scoped
//! threads, each thread taking the next item, with the results put back in item order.
//! Every item is a pure function of its inputs, so the results do not depend on the number
//! of threads or on which thread ran what.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// `f` applied to every item on `jobs` threads (1: on this thread, in order, where a panic
/// propagates as usual). The results come back in item order; on threads, an item whose
/// `f` panicked gives None and the others still run.
pub fn map_in_order<T: Sync, R: Send>(
    items: &[T],
    jobs: usize,
    f: impl Fn(&T) -> R + Sync,
) -> Vec<Option<R>> {
    let jobs = jobs.clamp(1, items.len().max(1));
    if jobs == 1 {
        return items.iter().map(|t| Some(f(t))).collect();
    }
    let next = AtomicUsize::new(0);
    let slots: Vec<Mutex<Option<R>>> = items.iter().map(|_| Mutex::new(None)).collect();
    std::thread::scope(|sc| {
        for _ in 0..jobs {
            sc.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(t) = items.get(i) else { break };
                // A panicking item leaves its slot empty and the thread takes the next
                // one (without this, the scope would re-raise the panic when it ends).
                let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| f(t)));
                if let (Ok(r), Ok(mut slot)) = (r, slots[i].lock()) {
                    *slot = Some(r);
                }
            });
        }
    });
    slots
        .into_iter()
        .map(|m| m.into_inner().ok().flatten())
        .collect()
}
