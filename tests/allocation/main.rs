//! Per-frame heap allocations of a headless app with many dancers, counted by a
//! global allocator. Its own test binary, since the counting allocator is global.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use bevy::prelude::*;

#[path = "../common/crowd.rs"]
mod crowd;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call is forwarded unchanged to the system allocator; we only count.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

fn allocations_per_frame(app: &mut App, frames: usize) -> f64 {
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    for _ in 0..frames {
        app.update();
    }
    (ALLOCATIONS.load(Ordering::Relaxed) - before) as f64 / frames as f64
}

#[test]
fn a_thousand_dancers_cost_no_more_allocations_per_frame_than_one() {
    let mut one = crowd::crowd_app(1, false);
    let baseline = allocations_per_frame(&mut one, 120);
    let mut thousand = crowd::crowd_app(1000, false);
    let crowd = allocations_per_frame(&mut thousand, 120);
    println!("heap allocations per frame: 1 dancer {baseline:.1}, 1000 dancers {crowd:.1}");
    // Whatever Bevy's own frame costs, the dance adds nothing that grows with the dancers.
    assert!(crowd <= baseline + 1.0, "1 dancer: {baseline:.1} allocations per frame, 1000 dancers: {crowd:.1}");
}
