//! `Database::lookup` allocates nothing (the onboard daemon answers at every position update):
//! a counting global allocator of this test binary counts the heap allocations of this thread
//! during many nearest and conservative lookups, including refused and mirrored queries.

mod database_common;

use database_common::{filled, small_header};
use paroll::database::{Database, Query};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

// SAFETY: every call is forwarded unchanged to the system allocator; the counter is a
// thread-local `Cell` with a constant initialiser, which itself never allocates.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn lookup_makes_no_heap_allocation() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("a.prdb");
    filled(small_header()).write_atomic(&p).unwrap();
    let db = Database::open(&p).unwrap();
    let queries: Vec<Query> = (0..400)
        .map(|k| Query {
            device_state: 0,
            gm_m: 0.5 + 0.01 * k as f64,
            tz_s: if k % 50 == 0 {
                f64::NAN
            } else {
                5.0 + 0.01 * k as f64
            },
            hs_m: 0.2 + 0.01 * k as f64,
            heading_deg: -400.0 + 2.0 * k as f64,
            speed_kn: 0.05 * k as f64,
            notation: k % 3,
            conservative: k % 2 == 0,
        })
        .collect();
    // The counter works: a Vec allocates.
    let before = ALLOCATIONS.with(Cell::get);
    let v = std::hint::black_box(vec![1u8; 10]);
    assert!(ALLOCATIONS.with(Cell::get) > before);
    drop(v);
    let before = ALLOCATIONS.with(Cell::get);
    let mut sum = 0.0f64;
    for q in &queries {
        let l = db.lookup(q);
        sum += f64::from(l.theta_sh_deg).max(0.0) + l.heading_index as f64;
        let c = db.closest_plot(0, q.gm_m, q.tz_s, q.hs_m);
        sum += c.hs.index as f64;
    }
    let after = ALLOCATIONS.with(Cell::get);
    assert_eq!(
        after - before,
        0,
        "lookups allocated {} times",
        after - before
    );
    assert!(sum.is_finite());
}
