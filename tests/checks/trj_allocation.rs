//! A `.trj` header that claims more points than the file holds must not
//! make the reader allocate for the claim. A counting global allocator
//! records the largest single allocation made by a thread while it is
//! counting, so that the other tests of this binary, allocating on their own
//! threads meanwhile, do not count.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use m16ib_core::io::trj::{parse_trj, MAX_POINTS};

struct Counting;

thread_local! {
    /// The largest allocation of this thread since it started counting; `None` when not counting.
    static LARGEST: Cell<Option<usize>> = const { Cell::new(None) };
}

fn note(size: usize) {
    // `try_with`: a thread being torn down has no slot, and then nothing is counted.
    let _ = LARGEST.try_with(|l| {
        if let Some(m) = l.get() {
            l.set(Some(m.max(size)));
        }
    });
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note(layout.size());
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note(new_size);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

#[test]
fn a_huge_point_count_allocates_nothing_for_the_claim() {
    let row = "0.1 0.2 0.3 0.4 0.5 0.6 1\n";
    for claim in ["999999999999".to_string(), MAX_POINTS.to_string()] {
        let text = format!("{claim} 0.04\n{row}{row}");
        LARGEST.with(|l| l.set(Some(0)));
        let r = parse_trj(&text);
        let largest = LARGEST.with(|l| l.take()).unwrap();
        assert!(r.is_err(), "{claim}: accepted");
        // Two points need a few hundred bytes; the claim would need ≥ 480 MB.
        assert!(largest < 4096, "{claim}: an allocation of {largest} bytes");
    }
}
