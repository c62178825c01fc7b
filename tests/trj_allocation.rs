//! A `.trj` header that claims more points than the file holds must not
//! make the reader allocate for the claim. A counting global allocator
//! records the largest single allocation (this file holds one test, so no
//! other test allocates meanwhile).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use m16ib_core::trj::{parse_trj, MAX_POINTS};

struct Counting;
static LARGEST: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        LARGEST.fetch_max(layout.size(), Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        LARGEST.fetch_max(new_size, Ordering::Relaxed);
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
        LARGEST.store(0, Ordering::Relaxed);
        let r = parse_trj(&text);
        let largest = LARGEST.load(Ordering::Relaxed);
        assert!(r.is_err(), "{claim}: accepted");
        // Two points need a few hundred bytes; the claim would need ≥ 480 MB.
        assert!(largest < 4096, "{claim}: an allocation of {largest} bytes");
    }
}
