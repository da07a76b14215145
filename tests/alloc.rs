//! Heap use of the FMU through its C ABI (product issue "Speed", docs/performance.md):
//!
//! * fmi2DoStep and fmi2GetReal allocate nothing in steady state (after a few warm-up steps),
//!   also right after an input change by fmi2SetReal, for the three integrators;
//! * one instance holds less than 1 MiB of heap: the bytes allocated minus the bytes freed
//!   during fmi2Instantiate + fmi2SetupExperiment + fmi2EnterInitializationMode +
//!   fmi2ExitInitializationMode (which builds and trims the model), i.e. what is live when
//!   initialization is done;
//! * a serialized FMU state (fmi2SerializedFMUstateSize) is below 16 KiB;
//!
//! for the paper's clamped blade with 1 to 4 flap modes (`blade_modes`) and the hinged blade
//! (`blade_root = 1`, its own stiffness) with 1 to 4 modes (issue 12).
//!
//! A counting `#[global_allocator]` wraps the system allocator; it counts only on the thread
//! that switched counting on (a thread-local flag), so other test threads cannot disturb it.
//! All checks are in one `#[test]`. Run: `cargo test --release --test alloc -- --nocapture`.

#[path = "../benches/common/fmu.rs"]
mod fmu;

use fmu::{output_vrs, vr, Fmu, InstantiateArgs, Val};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

#[derive(Clone, Copy, Default, Debug)]
struct Counts {
    allocs: u64,
    frees: u64,
    bytes_allocated: u64,
    bytes_freed: u64,
    /// Largest `bytes_allocated − bytes_freed` seen while counting.
    peak_live: i64,
}

thread_local! {
    // const-initialized, no destructor: safe to touch from inside the allocator
    static ACTIVE: Cell<bool> = const { Cell::new(false) };
    static COUNTS: Cell<Counts> = const { Cell::new(Counts { allocs: 0, frees: 0, bytes_allocated: 0, bytes_freed: 0, peak_live: 0 }) };
}

fn record(alloc_bytes: usize, free_bytes: usize) {
    let on = ACTIVE.try_with(|a| a.get()).unwrap_or(false);
    if !on {
        return;
    }
    let _ = COUNTS.try_with(|c| {
        let mut k = c.get();
        if alloc_bytes > 0 {
            k.allocs += 1;
            k.bytes_allocated += alloc_bytes as u64;
        }
        if free_bytes > 0 {
            k.frees += 1;
            k.bytes_freed += free_bytes as u64;
        }
        k.peak_live = k.peak_live.max(k.bytes_allocated as i64 - k.bytes_freed as i64);
        c.set(k);
    });
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        record(layout.size().max(1), 0);
        // SAFETY: the caller's contract, passed on to the system allocator
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        record(layout.size().max(1), 0);
        // SAFETY: the caller's contract, passed on to the system allocator
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        record(0, layout.size().max(1));
        // SAFETY: the caller's contract, passed on to the system allocator
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        record(new_size.max(1), layout.size().max(1));
        // SAFETY: the caller's contract, passed on to the system allocator
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The heap activity of `f` on this thread.
fn counted<T>(f: impl FnOnce() -> T) -> (T, Counts) {
    COUNTS.with(|c| c.set(Counts::default()));
    ACTIVE.with(|a| a.set(true));
    let r = f();
    ACTIVE.with(|a| a.set(false));
    (r, COUNTS.with(|c| c.get()))
}

const H: f64 = 0.01;
const MIB: i64 = 1 << 20;

/// The blades the test runs: (blade_root, blade_modes).
const BLADES: [(i32, i32); 8] = [(0, 1), (0, 2), (0, 3), (0, 4), (1, 1), (1, 2), (1, 3), (1, 4)];

fn params(integrator: i32, (root, modes): (i32, i32)) -> Vec<(u32, Val)> {
    let mut p = vec![
        (vr("Nr"), Val::Int(10)),
        (vr("Nw"), Val::Int(20)),
        (vr("elastic_blade"), Val::Bool(true)),
        (vr("integrator"), Val::Int(integrator)),
        (vr("blade_root"), Val::Int(root)),
        (vr("blade_modes"), Val::Int(modes)),
    ];
    if root == 1 {
        // the hinged blade's own stiffness (46.39 rad/s is below what its mode 2 can reach)
        p.push((vr("blade_frequency"), Val::Real(0.0)));
    }
    p
}

/// `n` steps each followed by fmi2GetReal of every output.
fn steps(f: &mut Fmu, n: usize, vrs: &[u32], out: &mut [f64]) {
    for _ in 0..n {
        f.step(H);
        f.get_reals(vrs, out);
    }
}

#[test]
fn do_step_and_get_real_do_not_allocate_and_an_instance_is_small() {
    // the counter counts (a counter that never counts would pass everything below)
    let (v, c) = counted(|| std::hint::black_box(Vec::<u64>::with_capacity(100)));
    drop(v);
    assert_eq!((c.allocs, c.bytes_allocated), (1, 800), "{c:?}");
    let vrs = output_vrs();
    let mut out = vec![0.0; vrs.len()];
    for (integrator, blade) in [0, 1, 2].into_iter().flat_map(|i| BLADES.map(|b| (i, b))) {
        let (root, modes) = blade;
        let label = format!("integrator {integrator}, blade_root {root}, blade_modes {modes}");
        // ---- memory of one instance: live heap after initialization
        let args = InstantiateArgs::new("alloc");
        let p = params(integrator, blade);
        let (mut f, init) = counted(|| {
            let mut f = Fmu::instantiate(&args);
            f.initialize(&p);
            f
        });
        let live = init.bytes_allocated as i64 - init.bytes_freed as i64;
        println!(
            "{label}: instantiate + initialization: {} allocations, {} bytes allocated, {} freed: {live} bytes live ({:.1} KiB); peak {:.1} KiB",
            init.allocs,
            init.bytes_allocated,
            init.bytes_freed,
            live as f64 / 1024.0,
            init.peak_live as f64 / 1024.0
        );
        assert!(live < MIB, "one instance holds {live} bytes of heap, more than 1 MiB");

        // ---- steady state: no allocation in fmi2DoStep and fmi2GetReal
        steps(&mut f, 5, &vrs, &mut out); // warm-up
        let ((), c) = counted(|| steps(&mut f, 200, &vrs, &mut out));
        println!("{label}: 200 x (fmi2DoStep + fmi2GetReal of {} outputs): {c:?}", vrs.len());
        assert_eq!(c.allocs, 0, "fmi2DoStep/fmi2GetReal allocated in steady state: {c:?}");
        assert!(out.iter().all(|x| x.is_finite()));

        // ---- after an input change (fmi2SetReal itself may allocate: not counted)
        let ((), set) = counted(|| f.set_real(vr("collective_delta"), 0.5));
        println!("{label}: fmi2SetReal(collective_delta) itself: {} allocations (not required to be 0)", set.allocs);
        let ((), c) = counted(|| steps(&mut f, 50, &vrs, &mut out));
        println!("{label}: 50 steps right after fmi2SetReal: {c:?}");
        assert_eq!(c.allocs, 0, "fmi2DoStep/fmi2GetReal allocated after an input change: {c:?}");
        f.set_real(vr("wind_north"), 2.0);
        let ((), c) = counted(|| steps(&mut f, 50, &vrs, &mut out));
        assert_eq!(c.allocs, 0, "fmi2DoStep/fmi2GetReal allocated after a wind input change: {c:?}");

        // ---- serialized state
        let n = f.serialized_state_size();
        println!("{label}: serialized FMU state: {n} bytes ({:.1} KiB)", n as f64 / 1024.0);
        assert!(n < 16 * 1024, "serialized FMU state is {n} bytes, not below 16 KiB");
    }
}

#[test]
fn free_instance_frees_the_fmu_states_the_importer_left() {
    // 1000 states of about 1 KiB of heap each, never freed by fmi2FreeFMUstate: fmi2FreeInstance
    // frees them, so that the instance's whole life leaves (almost) nothing live on the heap
    let args = InstantiateArgs::new("states");
    let p = params(0, (0, 1));
    let ((), c) = counted(|| {
        let mut f = Fmu::instantiate(&args);
        f.initialize(&p);
        f.step(H);
        for _ in 0..1000 {
            let mut s: helielastic::fmi::types::fmi2FMUstate = std::ptr::null_mut();
            let st = unsafe { helielastic::fmu::exports::fmi2GetFMUstate(f.c, &mut s) };
            assert_eq!(st, helielastic::fmi::types::fmi2OK);
        }
        drop(f);
    });
    let live = c.bytes_allocated as i64 - c.bytes_freed as i64;
    println!(
        "1000 FMU states left to fmi2FreeInstance: peak {:.1} KiB live, {live} bytes live after",
        c.peak_live as f64 / 1024.0
    );
    assert!(c.peak_live > 1000 * 512, "the states were not made: peak {} bytes", c.peak_live);
    assert!(live.abs() < 16 * 1024, "{live} bytes still live after fmi2FreeInstance");
}
