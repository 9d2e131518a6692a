//! The constrained control update allocates nothing: the saturated benchmark's closed loop (50 mm,
//! 2 Hz) with the active-set method, counting heap allocations of this thread around every
//! controller step (a counting global allocator; this file holds a single test so that no other
//! test thread allocates meanwhile).

mod common;

use common::{H, sine};
use fmu_controller::{Controller, ControllerParams};
use fmu_damper::actuator::{Actuator, ActuatorModel};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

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
static GLOBAL: Counting = Counting;

#[test]
fn constrained_updates_do_not_allocate() {
    let mut controller = Controller::new(&ControllerParams::NOMINAL).unwrap();
    let mut actuator = Actuator::new(ActuatorModel::PAPER);
    let target = sine(0.05, 2.0, 4096);
    let (mut applied, mut allocations) = (0.0, 0);
    for &x_t in &target {
        let x_m = actuator.displacement();
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        controller.step(x_t, x_m, H).unwrap();
        allocations += ALLOCATIONS.load(Ordering::Relaxed) - before;
        actuator.step(applied, H);
        applied = controller.command();
    }
    println!(
        "{} control updates, {} constrained (active set {}), {allocations} allocations",
        controller.control_updates(),
        controller.constrained_solves(),
        controller.active_set_solves()
    );
    assert!(controller.constrained_solves() > 1000);
    assert_eq!(
        controller.active_set_solves(),
        controller.constrained_solves()
    );
    assert_eq!(allocations, 0);
}
