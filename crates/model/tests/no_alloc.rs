//! Stepping never touches the heap: a counting global allocator watches RK4 and Dormand–Prince
//! steps of both plants, for a heap-backed state (Vec) and a fixed-size one (SVector).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use nalgebra::SVector;
use spacearm_model::integrate::{DormandPrince, DormandPrinceOptions, Rk4};
use spacearm_model::{ArmOde, Model, Mount};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    // Only the measured thread counts: the test harness allocates on its own threads.
    static WATCHED: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if WATCHED.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_during(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    WATCHED.with(|w| w.set(true));
    f();
    WATCHED.with(|w| w.set(false));
    ALLOCATIONS.load(Ordering::SeqCst) - before
}

#[test]
fn integrator_steps_do_not_allocate() {
    let free = Model::paper_table4(Mount::FreeFloating);
    let mut ode = ArmOde::new(&free);
    let mut x = SVector::<f64, 10>::from_column_slice(&[
        0.0, 0.0, 0.0, -1.0, 1.2, 0.0, 0.0, 0.0, 0.3, -0.2,
    ]);
    let mut rk = Rk4::new(&x);
    let mut dp = DormandPrince::new(&x, DormandPrinceOptions::default());
    let n = allocations_during(|| {
        for i in 0..200 {
            ode.set_torque(&[1.0, -(i as f64) * 0.01]).unwrap();
            rk.step(&mut ode, i as f64 * 0.01, &mut x, 0.01).unwrap();
            dp.integrate(
                &mut ode,
                2.0 + i as f64 * 0.01,
                &mut x,
                2.0 + (i + 1) as f64 * 0.01,
            )
            .unwrap();
        }
    });
    assert_eq!(n, 0, "free base, SVector state");

    let fixed = Model::paper_table4(Mount::Fixed { g: 9.8 });
    let mut ode = ArmOde::new(&fixed);
    let mut x = vec![0.3, -0.5, 0.0, 0.0];
    let mut rk = Rk4::new(&x);
    let n = allocations_during(|| {
        for i in 0..200 {
            rk.step(&mut ode, i as f64 * 0.01, &mut x, 0.01).unwrap();
        }
    });
    assert_eq!(n, 0, "fixed base, Vec state");
}
