//! The steps of `TopSplitting` are allocation-free: a counting global allocator sees the same
//! number of allocations for a run of 10 steps and for a run of 100 000 steps (only the set-up
//! of a run and the returned state allocate). In its own test binary because it replaces the
//! global allocator. Allocations are counted per thread: the test harness's own threads
//! allocate now and then (e.g. its 60-second warning on a busy machine), which made a global
//! count fail once in a while.

use dressing::ode::Control;
use dressing::splitting::{SplittingOrder, TopSplitting};
use dressing::top::{RMat, Top, TopState};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    // a const-initialised Cell: accessing it never allocates
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

fn bump() {
    let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
}

fn allocs() -> usize {
    ALLOCS.with(|c| c.get())
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        bump();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        bump();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn top_splitting_steps_do_not_allocate() {
    let j = vec![1.0, 2.0, 3.0];
    let top = Top::new(j.clone(), true).unwrap();
    let s = TopState {
        omega: RMat::from_row_slice(3, 3, &[0., 0., 1., 0., 0., 1., -1., -1., 0.]),
        p: RMat::from_row_slice(3, 3, &[8., 1., 2., 1., 0., 1., 2., 1., -8.]),
        g: None,
    };
    let y0 = top.pack(&s);
    for o in SplittingOrder::ALL {
        let mut sp = TopSplitting::new(j.clone(), o, true).unwrap();
        let mut count = |n: usize| {
            let before = allocs();
            let y = sp
                .integrate(&y0, 0.0, 0.01, n, |_, _, y| {
                    std::hint::black_box(y);
                    Control::Continue
                })
                .unwrap();
            std::hint::black_box(y);
            allocs() - before
        };
        let (a, b) = (count(10), count(100_000));
        println!(
            "{}: {a} allocations for 10 steps, {b} for 1e5 steps",
            o.name()
        );
        assert_eq!(a, b, "{o:?}: the steps allocate");
    }
}
