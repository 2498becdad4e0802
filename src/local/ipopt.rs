//! IPOPT (Wächter and Biegler's primal-dual interior-point method) as the
//! local stage's solver, through the C interface the library itself ships
//! (`IpStdCInterface.h`, stable since IPOPT 3.x), behind the `ipopt`
//! feature.
//!
//! Why not the `ipopt` crate: its `ipopt-sys` compiles a C++ wrapper of its
//! own with cmake and bindgen and carries download code (curl and an
//! unmaintained hashing crate) for when no IPOPT is installed; the five
//! functions used here need none of that, only `-lipopt`.
//!
//! The solver sees what SLSQP sees (the tracker's unit box, constraints
//! `c(u) <= 0` shifted by the margin, each equality as two rows), with the
//! constraint Jacobian dense and the Hessian of the Lagrangian approximated
//! by limited-memory BFGS: the crate's problems offer first derivatives
//! only.

use std::ffi::{CString, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind, resume_unwind};
use std::sync::Mutex;

use crate::run::LocalStop;

use super::tracker::Tracker;

type Number = f64;
type Index = c_int;
type Bool = c_int;

/// IPOPT's problem object, opaque.
#[repr(C)]
struct IpoptProblemInfo {
    _private: [u8; 0],
}

type EvalF = extern "C" fn(Index, *mut Number, Bool, *mut Number, *mut c_void) -> Bool;
type EvalGradF = extern "C" fn(Index, *mut Number, Bool, *mut Number, *mut c_void) -> Bool;
type EvalG = extern "C" fn(Index, *mut Number, Bool, Index, *mut Number, *mut c_void) -> Bool;
type EvalJacG = extern "C" fn(
    Index,
    *mut Number,
    Bool,
    Index,
    Index,
    *mut Index,
    *mut Index,
    *mut Number,
    *mut c_void,
) -> Bool;
type EvalH = extern "C" fn(
    Index,
    *mut Number,
    Bool,
    Number,
    Index,
    *mut Number,
    Bool,
    Index,
    *mut Index,
    *mut Index,
    *mut Number,
    *mut c_void,
) -> Bool;
type Intermediate = extern "C" fn(
    Index,
    Index,
    Number,
    Number,
    Number,
    Number,
    Number,
    Number,
    Number,
    Number,
    Index,
    *mut c_void,
) -> Bool;

#[link(name = "ipopt")]
unsafe extern "C" {
    fn CreateIpoptProblem(
        n: Index,
        x_l: *mut Number,
        x_u: *mut Number,
        m: Index,
        g_l: *mut Number,
        g_u: *mut Number,
        nele_jac: Index,
        nele_hess: Index,
        index_style: Index,
        eval_f: EvalF,
        eval_g: EvalG,
        eval_grad_f: EvalGradF,
        eval_jac_g: EvalJacG,
        eval_h: EvalH,
    ) -> *mut IpoptProblemInfo;
    fn FreeIpoptProblem(problem: *mut IpoptProblemInfo);
    fn AddIpoptStrOption(problem: *mut IpoptProblemInfo, key: *mut i8, value: *mut i8) -> Bool;
    fn AddIpoptNumOption(problem: *mut IpoptProblemInfo, key: *mut i8, value: Number) -> Bool;
    fn AddIpoptIntOption(problem: *mut IpoptProblemInfo, key: *mut i8, value: Index) -> Bool;
    fn SetIntermediateCallback(problem: *mut IpoptProblemInfo, cb: Intermediate) -> Bool;
    fn IpoptSolve(
        problem: *mut IpoptProblemInfo,
        x: *mut Number,
        g: *mut Number,
        obj_val: *mut Number,
        mult_g: *mut Number,
        mult_x_l: *mut Number,
        mult_x_u: *mut Number,
        user_data: *mut c_void,
    ) -> c_int;
}

/// One solve at a time in the process: the sequential MUMPS that Debian's
/// IPOPT factorises with keeps state in Fortran globals, so two solves on
/// two threads could corrupt each other. Starts that run side by side
/// wait here; their results do not depend on the order. While a thread
/// holds it, its evaluations stay on that thread ([`Tracker::serial`]).
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// What the callbacks reach through IPOPT's user-data pointer.
struct Context<'t, 'a> {
    tracker: &'t mut Tracker<'a>,
    n: usize,
    /// A panic in the problem's code, carried over the C frames and
    /// resumed once IPOPT has returned.
    panic: Option<Box<dyn std::any::Any + Send>>,
    /// A scratch row for the constraints' gradients.
    row: Vec<f64>,
    /// The Jacobian's entries `(row, column)` IPOPT is given, when the
    /// problem declares its pattern; `None`: all `m n`, row by row.
    pattern: Option<Vec<(usize, usize)>>,
}

impl Context<'_, '_> {
    /// Runs `f` on the context behind `data`; `false` (IPOPT's "could not
    /// evaluate") when it panics, after keeping the panic, or when an
    /// earlier call panicked.
    fn with(data: *mut c_void, f: impl FnOnce(&mut Self) -> bool) -> Bool {
        // SAFETY: `data` is the `&mut Context` that `solve` passed to
        // `IpoptSolve`, alive and not otherwise borrowed for the whole
        // call, and IPOPT calls back on the calling thread only.
        let context = unsafe { &mut *data.cast::<Self>() };
        if context.panic.is_some() {
            return 0;
        }
        match catch_unwind(AssertUnwindSafe(|| f(context))) {
            Ok(ok) => Bool::from(ok),
            Err(payload) => {
                context.panic = Some(payload);
                0
            }
        }
    }
}

/// A slice of `len` numbers at `ptr`, as IPOPT hands them.
///
/// # Safety
/// `ptr` points to `len` initialised numbers that stay valid and are not
/// written elsewhere while the slice lives.
unsafe fn numbers<'p>(ptr: *const Number, len: usize) -> &'p [Number] {
    // SAFETY: as the caller promises.
    unsafe { std::slice::from_raw_parts(ptr, len) }
}

/// As [`numbers`], writable.
///
/// # Safety
/// As [`numbers`], and nothing else reads or writes them meanwhile.
unsafe fn numbers_mut<'p>(ptr: *mut Number, len: usize) -> &'p mut [Number] {
    // SAFETY: as the caller promises.
    unsafe { std::slice::from_raw_parts_mut(ptr, len) }
}

extern "C" fn eval_f(n: Index, x: *mut Number, _: Bool, f: *mut Number, data: *mut c_void) -> Bool {
    Context::with(data, |c| {
        // SAFETY: IPOPT passes its iterate of `n` numbers and one output.
        let u = unsafe { numbers(x, n as usize) };
        let value = c.tracker.objective(u, None);
        // SAFETY: `f` is IPOPT's output for one number.
        unsafe { *f = value };
        value.is_finite()
    })
}

extern "C" fn eval_grad_f(
    n: Index,
    x: *mut Number,
    _: Bool,
    grad: *mut Number,
    data: *mut c_void,
) -> Bool {
    Context::with(data, |c| {
        // SAFETY: the iterate and the gradient's output, `n` numbers each,
        // distinct arrays of IPOPT's.
        let (u, g) = unsafe { (numbers(x, n as usize), numbers_mut(grad, n as usize)) };
        c.tracker.objective(u, Some(g));
        g.iter().all(|v| v.is_finite())
    })
}

extern "C" fn eval_g(
    n: Index,
    x: *mut Number,
    _: Bool,
    m: Index,
    g: *mut Number,
    data: *mut c_void,
) -> Bool {
    Context::with(data, |c| {
        // SAFETY: the iterate (`n`) and the constraints' output (`m`).
        let (u, out) = unsafe { (numbers(x, n as usize), numbers_mut(g, m as usize)) };
        for (i, v) in out.iter_mut().enumerate() {
            *v = c.tracker.constraint(u, i, None);
        }
        out.iter().all(|v| v.is_finite())
    })
}

#[allow(clippy::too_many_arguments)]
extern "C" fn eval_jac_g(
    _: Index,
    x: *mut Number,
    _: Bool,
    _: Index,
    nele: Index,
    rows: *mut Index,
    cols: *mut Index,
    values: *mut Number,
    data: *mut c_void,
) -> Bool {
    Context::with(data, |c| {
        let n = c.n;
        if values.is_null() {
            // The structure: the problem's pattern, or dense row by row.
            // SAFETY: IPOPT's index arrays of `nele` entries, the count
            // `solve` declared.
            let (r, k) = unsafe {
                (
                    std::slice::from_raw_parts_mut(rows, nele as usize),
                    std::slice::from_raw_parts_mut(cols, nele as usize),
                )
            };
            for (e, (ri, ci)) in r.iter_mut().zip(k.iter_mut()).enumerate() {
                let (i, j) = c.pattern.as_ref().map_or((e / n, e % n), |p| p[e]);
                *ri = i as Index;
                *ci = j as Index;
            }
            return true;
        }
        // SAFETY: the iterate (`n`) and the values' output (`nele`).
        let (u, out) = unsafe { (numbers(x, n), numbers_mut(values, nele as usize)) };
        let Context {
            tracker,
            row,
            pattern,
            ..
        } = c;
        match pattern {
            None => {
                for (i, values) in out.chunks_exact_mut(n).enumerate() {
                    tracker.constraint(u, i, Some(row));
                    values.copy_from_slice(row);
                }
            }
            Some(pattern) => {
                // Entries come row by row: one gradient per row.
                let mut last = usize::MAX;
                for (v, &(i, j)) in out.iter_mut().zip(pattern.iter()) {
                    if i != last {
                        tracker.constraint(u, i, Some(row));
                        last = i;
                    }
                    *v = row[j];
                }
            }
        }
        out.iter().all(|v| v.is_finite())
    })
}

/// Never called: the Hessian is approximated by limited-memory BFGS.
/// IPOPT 3.11 refuses a problem without this callback all the same.
#[allow(clippy::too_many_arguments)]
extern "C" fn eval_h(
    _: Index,
    _: *mut Number,
    _: Bool,
    _: Number,
    _: Index,
    _: *mut Number,
    _: Bool,
    _: Index,
    _: *mut Index,
    _: *mut Index,
    _: *mut Number,
    _: *mut c_void,
) -> Bool {
    0
}

#[allow(clippy::too_many_arguments)]
extern "C" fn intermediate(
    _: Index,
    _: Index,
    _: Number,
    _: Number,
    _: Number,
    _: Number,
    _: Number,
    _: Number,
    _: Number,
    _: Number,
    _: Index,
    data: *mut c_void,
) -> Bool {
    // Go on while the start has budget and the observer has not asked
    // to stop (the tracker then holds the reason).
    Context::with(data, |c| c.tracker.stop.is_none())
}

/// Sets one option; `false` if IPOPT does not know it or its value.
fn option(problem: *mut IpoptProblemInfo, key: &str, value: OptionValue<'_>) -> bool {
    let Ok(key) = CString::new(key) else {
        return false;
    };
    // SAFETY: `problem` is a live problem from `CreateIpoptProblem`; the
    // strings are NUL-terminated and outlive the call, which copies them.
    unsafe {
        match value {
            OptionValue::Text(v) => {
                let Ok(v) = CString::new(v) else { return false };
                AddIpoptStrOption(problem, key.as_ptr().cast_mut(), v.as_ptr().cast_mut()) != 0
            }
            OptionValue::Number(v) => AddIpoptNumOption(problem, key.as_ptr().cast_mut(), v) != 0,
            OptionValue::Integer(v) => AddIpoptIntOption(problem, key.as_ptr().cast_mut(), v) != 0,
        }
    }
}

enum OptionValue<'s> {
    Text(&'s str),
    Number(f64),
    Integer(Index),
}

/// Runs IPOPT from `x0` on the tracker's view of the problem; what ended
/// it, when the tracker did not end it first.
pub(crate) fn solve(tracker: &mut Tracker<'_>, x0: &[f64], max_iterations: usize) -> LocalStop {
    let mut u = tracker.to_unit(x0);
    tracker.without_stall_limit();
    tracker.lazy_derivatives();
    tracker.serial();
    tracker.screen_at(&u);
    let (n, m) = (u.len(), tracker.columns());
    // The problem's pattern spares IPOPT's factorisation the structural
    // zeros (9,576 of 53,001 entries for the reference scenario).
    let pattern = tracker.solver_pattern();
    let entries = pattern.as_ref().map_or(n.checked_mul(m), |p| Some(p.len()));
    let (Ok(ni), Ok(mi), Some(Ok(nele))) = (
        Index::try_from(n),
        Index::try_from(m),
        entries.map(Index::try_from),
    ) else {
        return LocalStop::SolverFailed("too large for IPOPT's 32-bit indices".into());
    };
    let (mut lower, mut upper) = (vec![0.0; n], vec![1.0; n]);
    // Every row holds when <= 0; IPOPT reads below -1e19 as no bound.
    let (mut g_lower, mut g_upper) = (vec![-1e20; m], vec![0.0; m]);
    let tolerance = tracker.tolerance();
    let guard = ONE_AT_A_TIME
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    // SAFETY: the bound arrays hold `n` and `m` numbers and are copied by
    // the call; the callbacks match the header's signatures.
    let problem = unsafe {
        CreateIpoptProblem(
            ni,
            lower.as_mut_ptr(),
            upper.as_mut_ptr(),
            mi,
            g_lower.as_mut_ptr(),
            g_upper.as_mut_ptr(),
            nele,
            0,
            0,
            eval_f,
            eval_g,
            eval_grad_f,
            eval_jac_g,
            eval_h,
        )
    };
    if problem.is_null() {
        return LocalStop::SolverFailed("IPOPT refused the problem's definition".into());
    }
    let options = [
        // Quiet: the library prints nothing.
        ("print_level", OptionValue::Integer(0)),
        ("sb", OptionValue::Text("yes")),
        ("hessian_approximation", OptionValue::Text("limited-memory")),
        ("tol", OptionValue::Number(tolerance)),
        (
            "max_iter",
            OptionValue::Integer(Index::try_from(max_iterations).unwrap_or(Index::MAX)),
        ),
        // The bounds are the problem's box: no relaxation beyond it.
        ("bound_relax_factor", OptionValue::Number(0.0)),
        // A warm start: the stage starts from an engine's good point, on
        // or near the constraints' boundary. IPOPT's defaults (a barrier
        // of 0.1, points pushed 1 % into the box) first move it far
        // inside and it does not come back within a stage's budget: on
        // the reference scenario they ended at T = 161 s from 161 s,
        // these at 109 s (docs/local-search.md).
        ("mu_init", OptionValue::Number(1e-5)),
        ("bound_push", OptionValue::Number(1e-8)),
        ("bound_frac", OptionValue::Number(1e-8)),
        // IPOPT's default, but set: left unset, IPOPT 3.11.9 took another
        // path from the same start (the default command's HPSOGA stage
        // ended at 125.26 s instead of 109.14 s).
        ("mu_strategy", OptionValue::Text("monotone")),
    ];
    let set = options.into_iter().all(|(k, v)| option(problem, k, v));
    let (status, panic) = if set {
        let mut context = Context {
            tracker,
            n,
            panic: None,
            row: vec![0.0; n],
            pattern,
        };
        let (mut g, mut mult_g) = (vec![0.0; m], vec![0.0; m]);
        let (mut mult_lower, mut mult_upper) = (vec![0.0; n], vec![0.0; n]);
        let mut objective = 0.0;
        // SAFETY: `problem` is live; every array has the length IPOPT
        // expects (`n` or `m`); the context outlives the call and is
        // reached only through the callbacks, on this thread.
        let status = unsafe {
            SetIntermediateCallback(problem, intermediate);
            IpoptSolve(
                problem,
                u.as_mut_ptr(),
                g.as_mut_ptr(),
                &mut objective,
                mult_g.as_mut_ptr(),
                mult_lower.as_mut_ptr(),
                mult_upper.as_mut_ptr(),
                (&raw mut context).cast::<c_void>(),
            )
        };
        (Some(status), context.panic.take())
    } else {
        (None, None)
    };
    // SAFETY: created above and freed once.
    unsafe { FreeIpoptProblem(problem) };
    drop(guard);
    if let Some(payload) = panic {
        resume_unwind(payload);
    }
    match status {
        None => LocalStop::SolverFailed("IPOPT refused an option".into()),
        Some(status) => reason(status),
    }
}

/// What IPOPT's `ApplicationReturnStatus` means for the start.
fn reason(status: c_int) -> LocalStop {
    match status {
        0 | 1 => LocalStop::Converged,
        -1 => LocalStop::BudgetExhausted,
        3 => LocalStop::RoundoffLimited,
        2 => LocalStop::SolverFailed("IPOPT: infeasible problem detected".into()),
        4 => LocalStop::SolverFailed("IPOPT: diverging iterates".into()),
        5 => LocalStop::SolverFailed("IPOPT: stopped by request".into()),
        -2 => LocalStop::SolverFailed("IPOPT: restoration failed".into()),
        -3 => LocalStop::SolverFailed("IPOPT: error in step computation".into()),
        -13 => LocalStop::SolverFailed("IPOPT: invalid number detected".into()),
        other => LocalStop::SolverFailed(format!("IPOPT: status {other}")),
    }
}
