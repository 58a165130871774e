//! The heap: a fixed static buffer handed to the [talc](https://crates.io/crates/talc) allocator (a free-list
//! allocator with size-class bins; it frees and coalesces), behind a spin lock, wrapped in counters.
//!
//! Why talc (crates.io, MIT): of the allocators for a fixed region, `linked_list_allocator` searches a first-fit
//! list; `embedded-alloc` (its LLFF on that list, or TLSF) locks through the platform's `critical-section`
//! implementation, one more thing a host build or a firmware must supply; talc keeps its free chunks in
//! size-class bins, frees and coalesces, and needs only a `lock_api` mutex (`spinning_top`'s here). Nothing is
//! written by hand but the counting wrapper.
//!
//! Everything the library allocates — the model, its `Data`, the planned walk, the controller — comes from this
//! buffer at start-up; ticks allocate nothing, which the counters let a caller verify
//! ([`bipedyn_heap_stats`](crate::ffi::bipedyn_heap_stats)).
//!
//! The buffer is [`HEAP_BYTES`] long: 16 MiB unless the build sets the environment variable
//! `BIPEDYN_EMBED_HEAP_BYTES` (decimal bytes) — a microcontroller build sets what its RAM allows. An allocation
//! that does not fit returns null to its caller inside Rust. The library's own boxes (the handles) and the
//! core's `Data::try_new` are fallible and report [`Status::OutOfMemory`](crate::status::Status::OutOfMemory);
//! the core's model builder, gait planner and the controller's constructor allocate infallibly (a null there
//! ends in the allocation-error handler, which panics, hence aborts), so the constructors first check the free
//! heap against a measured bound ([`require_free`](crate::robot::require_free)).
//!
//! The spin lock is never contended in the intended use (allocation at start-up from one context). An interrupt
//! handler that allocates while the main loop holds the lock would spin forever: call the library's
//! constructors from one context only.

use core::alloc::{GlobalAlloc, Layout};
use core::sync::atomic::{AtomicUsize, Ordering};

use spinning_top::RawSpinlock;
use talc::source::Claim;
use talc::sync::TalcLock;
use talc::DefaultBinning;

/// Parses the decimal `BIPEDYN_EMBED_HEAP_BYTES` at compile time (a build with a malformed value fails).
const fn parse_bytes(s: &str) -> usize {
    let b = s.as_bytes();
    assert!(!b.is_empty(), "BIPEDYN_EMBED_HEAP_BYTES is empty");
    let mut n: usize = 0;
    let mut i = 0;
    while i < b.len() {
        assert!(
            b[i].is_ascii_digit(),
            "BIPEDYN_EMBED_HEAP_BYTES must be decimal digits"
        );
        n = match n.checked_mul(10) {
            Some(m) => m + (b[i] - b'0') as usize,
            None => panic!("BIPEDYN_EMBED_HEAP_BYTES overflows usize"),
        };
        i += 1;
    }
    n
}

/// Size of the static heap (bytes): `BIPEDYN_EMBED_HEAP_BYTES` at build time, 16 MiB by default.
pub const HEAP_BYTES: usize = match option_env!("BIPEDYN_EMBED_HEAP_BYTES") {
    Some(s) => parse_bytes(s),
    None => 16 << 20,
};

/// Counters of the heap, all since start-up.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[repr(C)]
pub struct HeapCounters {
    /// Successful allocations (a successful reallocation counts as one).
    pub allocations: u64,
    /// Deallocations.
    pub deallocations: u64,
    /// Allocations refused (out of memory).
    pub failures: u64,
    /// Bytes currently allocated (as requested; talc's per-chunk overhead excluded).
    pub bytes_in_use: u64,
    /// Largest `bytes_in_use` so far.
    pub peak_bytes: u64,
    /// Size of the static buffer (bytes).
    pub capacity: u64,
}

/// talc over the static buffer, with counters.
pub struct CountingHeap {
    talc: TalcLock<RawSpinlock, Claim, DefaultBinning>,
    allocations: AtomicUsize,
    deallocations: AtomicUsize,
    failures: AtomicUsize,
    in_use: AtomicUsize,
    peak: AtomicUsize,
}

impl CountingHeap {
    /// A heap over `claim` (talc claims the memory at the first allocation).
    pub const fn new(claim: Claim) -> Self {
        Self {
            talc: TalcLock::new(claim),
            allocations: AtomicUsize::new(0),
            deallocations: AtomicUsize::new(0),
            failures: AtomicUsize::new(0),
            in_use: AtomicUsize::new(0),
            peak: AtomicUsize::new(0),
        }
    }

    /// The counters now.
    pub fn stats(&self) -> HeapCounters {
        let get = |a: &AtomicUsize| a.load(Ordering::Relaxed) as u64;
        HeapCounters {
            allocations: get(&self.allocations),
            deallocations: get(&self.deallocations),
            failures: get(&self.failures),
            bytes_in_use: get(&self.in_use),
            peak_bytes: get(&self.peak),
            capacity: HEAP_BYTES as u64,
        }
    }

    fn grew(&self, bytes: usize) {
        let now = self.in_use.fetch_add(bytes, Ordering::Relaxed) + bytes;
        self.peak.fetch_max(now, Ordering::Relaxed);
    }

    fn counted(&self, ptr: *mut u8, bytes: usize) -> *mut u8 {
        if ptr.is_null() {
            self.failures.fetch_add(1, Ordering::Relaxed);
        } else {
            self.allocations.fetch_add(1, Ordering::Relaxed);
            self.grew(bytes);
        }
        ptr
    }
}

// SAFETY: every method forwards to talc's `GlobalAlloc` implementation with the caller's arguments unchanged
// (so the caller's contract is talc's), and only updates atomic counters besides.
unsafe impl GlobalAlloc for CountingHeap {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: the caller upholds `GlobalAlloc::alloc`'s contract (non-zero size), forwarded as is.
        let ptr = unsafe { self.talc.alloc(layout) };
        self.counted(ptr, layout.size())
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: as for `alloc`.
        let ptr = unsafe { self.talc.alloc_zeroed(layout) };
        self.counted(ptr, layout.size())
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller passes a block of this allocator with its layout, forwarded as is.
        unsafe { self.talc.dealloc(ptr, layout) };
        self.deallocations.fetch_add(1, Ordering::Relaxed);
        self.in_use.fetch_sub(layout.size(), Ordering::Relaxed);
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: the caller passes a block of this allocator, its layout and a valid new size, forwarded as is.
        let new = unsafe { self.talc.realloc(ptr, layout, new_size) };
        if new.is_null() {
            self.failures.fetch_add(1, Ordering::Relaxed);
        } else {
            self.allocations.fetch_add(1, Ordering::Relaxed);
            self.in_use.fetch_sub(layout.size(), Ordering::Relaxed);
            self.grew(new_size);
        }
        new
    }
}

/// The static buffer. Only talc touches it, through the pointer handed over below.
static mut HEAP: [u8; HEAP_BYTES] = [0; HEAP_BYTES];

/// The library's heap. It is the global allocator of the static library; the crate's own tests run on the
/// system allocator (the test harness needs std's) and use a heap of their own where they test this one.
#[cfg_attr(not(test), global_allocator)]
pub static ALLOCATOR: CountingHeap = CountingHeap::new(
    // SAFETY: `HEAP` is handed to talc once, here, and nothing else reads or writes it: talc has the buffer to
    // itself for the life of the program, which is `Claim`'s contract.
    unsafe { Claim::array(&raw mut HEAP) },
);
