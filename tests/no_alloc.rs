//! One evaluation of the formation problem allocates nothing: a counting
//! global allocator sees no allocation during it. It counts each thread's
//! allocations apart, so that the test harness's other threads cannot make
//! it fail.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use hpsoga::Problem;
use hpsoga::formation::{
    Alignment, FormationProblem, NoFlyZone, PathMeasure, PointMassAircraft, Scenario,
    SlotAssignment, SlotFrame,
};
use nalgebra::Vector3;

struct Counting;

thread_local! {
    /// This thread's allocations. A `const` thread-local of a `Cell` with
    /// no destructor needs no allocation to initialise and is never torn
    /// down, so touching it from inside the allocator is safe.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn note() {
    ALLOCATIONS.with(|n| n.set(n.get() + 1));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// `f`'s result and the allocations this thread made while it ran.
fn count<R>(f: impl FnOnce() -> R) -> (R, usize) {
    let before = ALLOCATIONS.with(Cell::get);
    let r = f();
    (r, ALLOCATIONS.with(Cell::get) - before)
}

#[test]
fn one_evaluation_allocates_nothing() {
    let reference = FormationProblem::new(Scenario::duan2013()).unwrap();
    let integral = FormationProblem::new(Scenario::duan2013())
        .unwrap()
        .with_path_measure(PathMeasure::Integral);
    let a = PointMassAircraft::default();
    let sc = Scenario::duan2013();
    let mut b = Scenario::builder().alignment(Alignment::fly_on()).centre(2);
    for i in 0..5 {
        b = b.vehicle(a, sc.initial_states()[i], sc.slots()[i]);
    }
    let aligned = FormationProblem::new(b.build().unwrap()).unwrap();
    // Slots assigned by type in two formations, in the heading frame,
    // with a no-fly zone: the assignment and the zones on the stack too.
    let km = 1e3;
    let crowded = Scenario::duan2013()
        .into_builder()
        .slot_assignment(SlotAssignment::ByType)
        .slot_frame(SlotFrame::Heading)
        .formations([0, 0, 0, 1, 1])
        .centres([2, 3])
        .slots(
            [
                [-20.0, 20.0, 0.0],
                [-10.0, 10.0, 0.0],
                [0.0; 3],
                [0.0; 3],
                [-10.0, -10.0, 0.0],
            ]
            .map(|s| Vector3::from(s) * km),
        )
        .no_fly_zone(NoFlyZone::cylinder([12e3, 35e3], 4e3, (0.0, 20e3)).unwrap())
        .build()
        .unwrap();
    let crowded = FormationProblem::new(crowded).unwrap();

    for problem in [&reference, &integral, &aligned, &crowded] {
        let bounds = problem.bounds();
        let mid: Vec<f64> = bounds
            .lower()
            .iter()
            .zip(bounds.upper())
            .map(|(l, h)| 0.5 * (l + h))
            .collect();
        let mut level = mid.clone();
        let layout = problem.layout();
        for v in 0..5 {
            for k in 0..10 {
                level[layout.index(v, k, 0)] = a.level_flight_drag(200.0);
                level[layout.index(v, k, 1)] = 1.0;
                level[layout.index(v, k, 2)] = 0.1;
            }
        }
        for x in [
            &mid,
            &level,
            &bounds.lower().to_vec(),
            &bounds.upper().to_vec(),
        ] {
            let (e, n) = count(|| problem.evaluate(x));
            assert!(e.is_ok());
            assert_eq!(n, 0, "an evaluation allocated {n} times");
        }
    }
    // The counter does count: assessing a trajectory allocates.
    let (_, n) = count(|| reference.simulate(reference.bounds().lower()).unwrap());
    assert!(n > 0);
}
