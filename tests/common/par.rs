//! `par_map`: independent runs (one per recording, say) on one thread per core, for the
//! tests whose binary would otherwise keep one core busy and leave the other idle
//! (`cargo test` runs one test binary at a time). Not a module of `common`, which every
//! test crate compiles: the crates that use it include it with
//! `#[path = "common/par.rs"] mod par;`.

/// `f(index, item)` over `items` on one thread per core (independent runs, e.g. one per
/// recording, that would otherwise leave the other core idle), the results in the items'
/// order. A panic in `f` is raised again as it was, so the test fails with its message.
pub fn par_map<T: Sync, R: Send>(items: &[T], f: impl Fn(usize, &T) -> R + Sync) -> Vec<R> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let next = AtomicUsize::new(0);
    let done: Vec<Vec<(usize, R)>> = std::thread::scope(|s| {
        let workers: Vec<_> = (0..threads.min(items.len()))
            .map(|_| {
                s.spawn(|| {
                    let mut mine = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        let Some(item) = items.get(i) else {
                            return mine;
                        };
                        mine.push((i, f(i, item)));
                    }
                })
            })
            .collect();
        workers
            .into_iter()
            .map(|w| w.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    });
    let mut out: Vec<Option<R>> = (0..items.len()).map(|_| None).collect();
    for (i, r) in done.into_iter().flatten() {
        out[i] = Some(r);
    }
    out.into_iter()
        .map(|r| r.expect("every item run"))
        .collect()
}
