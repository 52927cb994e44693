//! The FMI 3.0 C API (`fmi3Functions.h` of the FMI 3.0 standard): every function an FMI 3.0
//! binary exports. Co-simulation without event mode is implemented ([`crate::instance`]);
//! model exchange, scheduled execution, event mode, clocks, directional derivatives and
//! variable types other than `Float64` are refused with `fmi3Error` and a logged reason.
//!
//! Every entry point checks its pointers and runs its body inside `catch_unwind`: a bad
//! argument or an internal error returns `fmi3Error` with a message to the importer's logger
//! and never unwinds into or aborts the host process. An instance whose call panicked is
//! unusable until `fmi3Reset`.
//!
//! Safety contract of all functions (the FMI standard's): `instance` is null or a pointer
//! returned by `fmi3InstantiateCoSimulation` and not yet freed, used by one thread at a time;
//! array arguments point to at least as many elements as their size arguments say; strings
//! are null or NUL-terminated.
#![allow(clippy::missing_safety_doc)] // the contract is the FMI standard's, stated above
#![allow(clippy::too_many_arguments)] // the signatures are the standard's

use crate::instance::{FmuState, Instance, Mode};
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// `fmi3Status`.
pub type Status = c_int;
/// `fmi3OK`.
pub const OK: Status = 0;
/// `fmi3Warning`.
pub const WARNING: Status = 1;
/// `fmi3Error`.
pub const ERROR: Status = 3;

/// `fmi3LogMessageCallback`.
pub type LogMessage =
    Option<unsafe extern "C" fn(*mut c_void, Status, *const c_char, *const c_char)>;

/// What the C side holds behind an `fmi3Instance`.
pub struct Handle {
    inst: Instance,
    name: CString,
    env: *mut c_void,
    log: LogMessage,
    logging_on: bool,
    poisoned: bool,
}

fn cstring(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}

fn send(log: LogMessage, env: *mut c_void, status: Status, category: &str, msg: &str) {
    if let Some(f) = log {
        let (c, m) = (cstring(category), cstring(msg));
        // SAFETY: the importer's callback with NUL-terminated strings that outlive the call
        unsafe { f(env, status, c.as_ptr(), m.as_ptr()) };
    }
}

impl Handle {
    fn error(&self, msg: &str) {
        let who = self.name.to_string_lossy();
        send(
            self.log,
            self.env,
            ERROR,
            "logStatusError",
            &format!("{who}: {msg}"),
        );
    }

    fn event(&self, msg: &str) {
        if self.logging_on {
            let who = self.name.to_string_lossy();
            send(
                self.log,
                self.env,
                OK,
                "logEvents",
                &format!("{who}: {msg}"),
            );
        }
    }
}

fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Runs `f` on the instance behind `instance`: `fmi3OK`, or `fmi3Error` with the message
/// logged (also for a panic, which poisons the instance).
unsafe fn with(
    instance: *mut c_void,
    what: &str,
    f: impl FnOnce(&mut Handle) -> Result<(), String>,
) -> Status {
    if instance.is_null() {
        return ERROR;
    }
    // SAFETY: a live handle of fmi3InstantiateCoSimulation (the caller's contract)
    let h = unsafe { &mut *(instance as *mut Handle) };
    if h.poisoned && what != "fmi3Reset" && what != "fmi3FreeInstance" {
        h.error(&format!(
            "{what}: the instance is unusable after an internal error; call fmi3Reset or free it"
        ));
        return ERROR;
    }
    match catch_unwind(AssertUnwindSafe(|| f(&mut *h))) {
        Ok(Ok(())) => OK,
        Ok(Err(msg)) => {
            h.error(&msg);
            ERROR
        }
        Err(p) => {
            h.poisoned = true;
            h.error(&format!(
                "{what}: internal error ({}); the instance is unusable until fmi3Reset",
                panic_text(&*p)
            ));
            ERROR
        }
    }
}

/// `n` elements at `p` (none when `n` is 0), or an error naming the argument.
unsafe fn slice<'a, T>(p: *const T, n: usize, arg: &str) -> Result<&'a [T], String> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(format!("{arg} is null but {n} elements were announced"))
    } else {
        // SAFETY: the caller's contract: `p` points to `n` elements
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, arg: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(format!("{arg} is null but {n} elements were announced"))
    } else {
        // SAFETY: the caller's contract: `p` points to `n` writable elements
        Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

unsafe fn put<T>(p: *mut T, v: T) {
    if !p.is_null() {
        // SAFETY: a non-null output argument of the caller
        unsafe { p.write(v) };
    }
}

unsafe fn text(p: *const c_char) -> Option<String> {
    if p.is_null() {
        None
    } else {
        // SAFETY: a NUL-terminated string of the caller
        Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
    }
}

// ---------------------------------------------------------------------------------------
// inquire version numbers, logging

static VERSION: &CStr = c"3.0";

/// `fmi3GetVersion`: "3.0".
#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    VERSION.as_ptr()
}

/// `fmi3SetDebugLogging`: switches the `logEvents` messages (errors are always logged).
#[no_mangle]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: *mut c_void,
    logging_on: u8,
    _n_categories: usize,
    _categories: *const *const c_char,
) -> Status {
    unsafe {
        with(instance, "fmi3SetDebugLogging", |h| {
            h.logging_on = logging_on != 0;
            Ok(())
        })
    }
}

// ---------------------------------------------------------------------------------------
// creation and destruction

/// `fmi3InstantiateModelExchange`: not supported (null).
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instance_name: *const c_char,
    _token: *const c_char,
    _resource_path: *const c_char,
    _visible: u8,
    _logging_on: u8,
    env: *mut c_void,
    log: LogMessage,
) -> *mut c_void {
    let name = unsafe { text(instance_name) }.unwrap_or_default();
    send(
        log,
        env,
        ERROR,
        "logStatusError",
        &format!("{name}: this FMU supports co-simulation only (no model exchange)"),
    );
    std::ptr::null_mut()
}

/// `fmi3InstantiateScheduledExecution`: not supported (null).
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    instance_name: *const c_char,
    _token: *const c_char,
    _resource_path: *const c_char,
    _visible: u8,
    _logging_on: u8,
    env: *mut c_void,
    log: LogMessage,
    _clock_update: *const c_void,
    _lock: *const c_void,
    _unlock: *const c_void,
) -> *mut c_void {
    let name = unsafe { text(instance_name) }.unwrap_or_default();
    send(
        log,
        env,
        ERROR,
        "logStatusError",
        &format!("{name}: this FMU supports co-simulation only (no scheduled execution)"),
    );
    std::ptr::null_mut()
}

/// Loads the model from `resources/model.bin` and checks the instantiation token.
fn load(resource_path: Option<String>, token: Option<String>) -> Result<Instance, String> {
    let dir = resource_path.ok_or("resourcePath is null: the FMU needs its resources/model.bin")?;
    let dir = dir.strip_prefix("file://").unwrap_or(&dir).to_string();
    let path = std::path::Path::new(&dir).join(crate::MODEL_FILE);
    let bytes = std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let m = crate::model_from_bytes(&bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    let expected = crate::instantiation_token(&m);
    match token {
        Some(t) if t == expected => {}
        t => {
            return Err(format!(
                "instantiationToken {:?} does not match the model in the resources ({expected}): \
                 modelDescription.xml and resources/{} come from different builds",
                t.unwrap_or_default(),
                crate::MODEL_FILE
            ))
        }
    }
    Instance::new(m)
}

/// `fmi3InstantiateCoSimulation`: loads and settles the model of the FMU's resources. Event
/// mode is not supported (`eventModeUsed` must be false); early return is never used.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: *const c_char,
    token: *const c_char,
    resource_path: *const c_char,
    _visible: u8,
    logging_on: u8,
    event_mode_used: u8,
    _early_return_allowed: u8,
    _required_intermediate: *const u32,
    _n_required_intermediate: usize,
    env: *mut c_void,
    log: LogMessage,
    _intermediate_update: *const c_void,
) -> *mut c_void {
    let r = catch_unwind(AssertUnwindSafe(|| {
        let name = unsafe { text(instance_name) }.unwrap_or_else(|| "gangway".into());
        let token = unsafe { text(token) };
        let path = unsafe { text(resource_path) };
        let fail = |msg: String| {
            send(log, env, ERROR, "logStatusError", &format!("{name}: {msg}"));
            std::ptr::null_mut()
        };
        if event_mode_used != 0 {
            return fail(
                "eventModeUsed = true: this FMU has no event mode (hasEventMode = false)".into(),
            );
        }
        match load(path, token) {
            Ok(inst) => {
                let h = Box::new(Handle {
                    inst,
                    name: cstring(&name),
                    env,
                    log,
                    logging_on: logging_on != 0,
                    poisoned: false,
                });
                h.event("instantiated and settled at t = 0 s");
                Box::into_raw(h) as *mut c_void
            }
            Err(e) => fail(e),
        }
    }));
    r.unwrap_or_else(|p| {
        send(
            log,
            env,
            ERROR,
            "logStatusError",
            &format!(
                "fmi3InstantiateCoSimulation: internal error ({})",
                panic_text(&*p)
            ),
        );
        std::ptr::null_mut()
    })
}

/// `fmi3FreeInstance`.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: *mut c_void) {
    if !instance.is_null() {
        // SAFETY: a handle of fmi3InstantiateCoSimulation, freed once (the caller's contract)
        let h = unsafe { Box::from_raw(instance as *mut Handle) };
        let _ = catch_unwind(AssertUnwindSafe(move || drop(h)));
    }
}

// ---------------------------------------------------------------------------------------
// initialisation, termination, reset

/// `fmi3EnterInitializationMode`: the start time must be 0 s.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: *mut c_void,
    _tolerance_defined: u8,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: u8,
    stop_time: f64,
) -> Status {
    unsafe {
        with(instance, "fmi3EnterInitializationMode", |h| {
            h.inst
                .enter_initialization(start_time, (stop_time_defined != 0).then_some(stop_time))
        })
    }
}

/// `fmi3ExitInitializationMode`.
#[no_mangle]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: *mut c_void) -> Status {
    unsafe {
        with(instance, "fmi3ExitInitializationMode", |h| {
            h.inst.exit_initialization()
        })
    }
}

/// `fmi3Terminate`.
#[no_mangle]
pub unsafe extern "C" fn fmi3Terminate(instance: *mut c_void) -> Status {
    unsafe { with(instance, "fmi3Terminate", |h| h.inst.terminate()) }
}

/// `fmi3Reset`: back to the instantiated, settled state (also after an internal error).
#[no_mangle]
pub unsafe extern "C" fn fmi3Reset(instance: *mut c_void) -> Status {
    unsafe {
        with(instance, "fmi3Reset", |h| {
            h.inst.reset();
            h.poisoned = false;
            h.event("reset to t = 0 s");
            Ok(())
        })
    }
}

// ---------------------------------------------------------------------------------------
// Float64 variables

/// `fmi3GetFloat64`: values in SI.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: *mut c_void,
    vrs: *const u32,
    n_vrs: usize,
    values: *mut f64,
    n_values: usize,
) -> Status {
    unsafe {
        with(instance, "fmi3GetFloat64", |h| {
            let vrs = slice(vrs, n_vrs, "valueReferences")?;
            let out = slice_mut(values, n_values, "values")?;
            h.inst.get_f64(vrs, out)
        })
    }
}

/// `fmi3SetFloat64`: inputs and parameters in SI.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: *mut c_void,
    vrs: *const u32,
    n_vrs: usize,
    values: *const f64,
    n_values: usize,
) -> Status {
    unsafe {
        with(instance, "fmi3SetFloat64", |h| {
            let vrs = slice(vrs, n_vrs, "valueReferences")?;
            let vals = slice(values, n_values, "values")?;
            h.inst.set_f64(vrs, vals)
        })
    }
}

/// Other variable types: this FMU has none.
fn no_variables(ty: &str, n: usize) -> Result<(), String> {
    if n == 0 {
        Ok(())
    } else {
        Err(format!(
            "fmi3Get/Set{ty}: this FMU has no {ty} variables (all its variables are Float64)"
        ))
    }
}

macro_rules! other_types {
    ($($get:ident, $set:ident, $t:ty, $name:literal;)*) => {$(
        #[doc = concat!("`", stringify!($get), "`: no variables of this type.")]
        #[no_mangle]
        pub unsafe extern "C" fn $get(
            instance: *mut c_void,
            _vrs: *const u32,
            n_vrs: usize,
            _values: *mut $t,
            _n_values: usize,
        ) -> Status {
            unsafe { with(instance, stringify!($get), |_| no_variables($name, n_vrs)) }
        }
        #[doc = concat!("`", stringify!($set), "`: no variables of this type.")]
        #[no_mangle]
        pub unsafe extern "C" fn $set(
            instance: *mut c_void,
            _vrs: *const u32,
            n_vrs: usize,
            _values: *const $t,
            _n_values: usize,
        ) -> Status {
            unsafe { with(instance, stringify!($set), |_| no_variables($name, n_vrs)) }
        }
    )*};
}

other_types! {
    fmi3GetFloat32, fmi3SetFloat32, f32, "Float32";
    fmi3GetInt8, fmi3SetInt8, i8, "Int8";
    fmi3GetUInt8, fmi3SetUInt8, u8, "UInt8";
    fmi3GetInt16, fmi3SetInt16, i16, "Int16";
    fmi3GetUInt16, fmi3SetUInt16, u16, "UInt16";
    fmi3GetInt32, fmi3SetInt32, i32, "Int32";
    fmi3GetUInt32, fmi3SetUInt32, u32, "UInt32";
    fmi3GetInt64, fmi3SetInt64, i64, "Int64";
    fmi3GetUInt64, fmi3SetUInt64, u64, "UInt64";
    fmi3GetBoolean, fmi3SetBoolean, u8, "Boolean";
    fmi3GetString, fmi3SetString, *const c_char, "String";
}

/// `fmi3GetBinary`: no Binary variables.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: *mut c_void,
    _vrs: *const u32,
    n_vrs: usize,
    _sizes: *mut usize,
    _values: *mut *const u8,
    _n_values: usize,
) -> Status {
    unsafe { with(instance, "fmi3GetBinary", |_| no_variables("Binary", n_vrs)) }
}

/// `fmi3SetBinary`: no Binary variables.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: *mut c_void,
    _vrs: *const u32,
    n_vrs: usize,
    _sizes: *const usize,
    _values: *const *const u8,
    _n_values: usize,
) -> Status {
    unsafe { with(instance, "fmi3SetBinary", |_| no_variables("Binary", n_vrs)) }
}

/// `fmi3GetClock`: no clocks.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetClock(
    instance: *mut c_void,
    _vrs: *const u32,
    n_vrs: usize,
    _values: *mut u8,
) -> Status {
    unsafe { with(instance, "fmi3GetClock", |_| no_variables("Clock", n_vrs)) }
}

/// `fmi3SetClock`: no clocks.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetClock(
    instance: *mut c_void,
    _vrs: *const u32,
    n_vrs: usize,
    _values: *const u8,
) -> Status {
    unsafe { with(instance, "fmi3SetClock", |_| no_variables("Clock", n_vrs)) }
}

// ---------------------------------------------------------------------------------------
// co-simulation

/// `fmi3DoStep`: advances by a whole number of PLC scans; never returns early, never asks
/// for event handling or termination.
#[no_mangle]
pub unsafe extern "C" fn fmi3DoStep(
    instance: *mut c_void,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: u8,
    event_handling_needed: *mut u8,
    terminate_simulation: *mut u8,
    early_return: *mut u8,
    last_successful_time: *mut f64,
) -> Status {
    unsafe {
        put(event_handling_needed, 0);
        put(terminate_simulation, 0);
        put(early_return, 0);
        with(instance, "fmi3DoStep", |h| {
            let r = h
                .inst
                .do_step(current_communication_point, communication_step_size);
            put(last_successful_time, h.inst.time());
            if r.is_err() && h.inst.mode() == Mode::Failed {
                put(terminate_simulation, 1);
            }
            r
        })
    }
}

// ---------------------------------------------------------------------------------------
// FMU state

/// `fmi3GetFMUState`: a copy of the model and its data (a new one, or written into
/// `*state` when that is a state of this FMU already).
#[no_mangle]
pub unsafe extern "C" fn fmi3GetFMUState(instance: *mut c_void, state: *mut *mut c_void) -> Status {
    unsafe {
        with(instance, "fmi3GetFMUState", |h| {
            if state.is_null() {
                return Err("fmi3GetFMUState: FMUState is null".into());
            }
            let s = h.inst.get_state();
            let old = *state;
            if old.is_null() {
                *state = Box::into_raw(Box::new(s)) as *mut c_void;
            } else {
                // SAFETY: a state of fmi3GetFMUState (the caller's contract)
                *(old as *mut FmuState) = s;
            }
            h.event(&format!("state saved at t = {} s", h.inst.time()));
            Ok(())
        })
    }
}

/// `fmi3SetFMUState`: continues from a saved state (also after a failed step).
#[no_mangle]
pub unsafe extern "C" fn fmi3SetFMUState(instance: *mut c_void, state: *mut c_void) -> Status {
    unsafe {
        with(instance, "fmi3SetFMUState", |h| {
            if state.is_null() {
                return Err("fmi3SetFMUState: FMUState is null".into());
            }
            // SAFETY: a state of fmi3GetFMUState or fmi3DeserializeFMUState
            let s = &*(state as *const FmuState);
            h.inst.set_state(s)?;
            h.event(&format!("state restored at t = {} s", h.inst.time()));
            Ok(())
        })
    }
}

/// `fmi3FreeFMUState`.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: *mut c_void,
    state: *mut *mut c_void,
) -> Status {
    unsafe {
        with(instance, "fmi3FreeFMUState", |_| {
            if !state.is_null() && !(*state).is_null() {
                // SAFETY: a state of fmi3GetFMUState, freed once
                drop(Box::from_raw(*state as *mut FmuState));
                *state = std::ptr::null_mut();
            }
            Ok(())
        })
    }
}

/// `fmi3SerializedFMUStateSize`.
#[no_mangle]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: *mut c_void,
    state: *mut c_void,
    size: *mut usize,
) -> Status {
    unsafe {
        with(instance, "fmi3SerializedFMUStateSize", |_| {
            if state.is_null() || size.is_null() {
                return Err("fmi3SerializedFMUStateSize: FMUState or size is null".into());
            }
            *size = Instance::serialize(&*(state as *const FmuState)).len();
            Ok(())
        })
    }
}

/// `fmi3SerializeFMUState`: `gw_run::SavedRun` bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: *mut c_void,
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
) -> Status {
    unsafe {
        with(instance, "fmi3SerializeFMUState", |_| {
            if state.is_null() {
                return Err("fmi3SerializeFMUState: FMUState is null".into());
            }
            let b = Instance::serialize(&*(state as *const FmuState));
            if b.len() != size {
                return Err(format!(
                    "fmi3SerializeFMUState: the state has {} bytes, the buffer {size} (ask fmi3SerializedFMUStateSize)",
                    b.len()
                ));
            }
            slice_mut(bytes, size, "serializedState")?.copy_from_slice(&b);
            Ok(())
        })
    }
}

/// `fmi3DeserializeFMUState`: a state from `fmi3SerializeFMUState` bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: *mut c_void,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> Status {
    unsafe {
        with(instance, "fmi3DeserializeFMUState", |h| {
            if state.is_null() {
                return Err("fmi3DeserializeFMUState: FMUState is null".into());
            }
            let b = slice(bytes, size, "serializedState")?;
            let s = h.inst.deserialize(b)?;
            *state = Box::into_raw(Box::new(s)) as *mut c_void;
            Ok(())
        })
    }
}

// ---------------------------------------------------------------------------------------
// refused: event mode, clocks, derivatives, dependencies, model exchange, scheduled execution

fn unsupported(what: &str) -> Result<(), String> {
    Err(format!(
        "{what} is not supported by this FMU (co-simulation with a fixed communication step, no event mode, no clocks, no derivatives)"
    ))
}

macro_rules! refused {
    ($($name:ident($($arg:ident: $t:ty),*);)*) => {$(
        #[doc = concat!("`", stringify!($name), "`: not supported (`fmi3Error`).")]
        #[no_mangle]
        pub unsafe extern "C" fn $name(instance: *mut c_void $(, $arg: $t)*) -> Status {
            $(let _ = $arg;)*
            unsafe { with(instance, stringify!($name), |_| unsupported(stringify!($name))) }
        }
    )*};
}

refused! {
    fmi3EnterEventMode();
    fmi3EnterStepMode();
    fmi3EnterConfigurationMode();
    fmi3ExitConfigurationMode();
    fmi3EvaluateDiscreteStates();
    fmi3UpdateDiscreteStates(a: *mut u8, b: *mut u8, c: *mut u8, d: *mut u8, e: *mut u8, f: *mut f64);
    fmi3GetNumberOfVariableDependencies(vr: u32, n: *mut usize);
    fmi3GetVariableDependencies(vr: u32, a: *mut usize, b: *mut u32, c: *mut usize, d: *mut c_int, n: usize);
    fmi3GetDirectionalDerivative(u: *const u32, nu: usize, k: *const u32, nk: usize, s: *const f64, ns: usize, o: *mut f64, no: usize);
    fmi3GetAdjointDerivative(u: *const u32, nu: usize, k: *const u32, nk: usize, s: *const f64, ns: usize, o: *mut f64, no: usize);
    fmi3GetOutputDerivatives(vrs: *const u32, n: usize, orders: *const i32, values: *mut f64, nv: usize);
    fmi3GetIntervalDecimal(vrs: *const u32, n: usize, intervals: *mut f64, q: *mut c_int);
    fmi3GetIntervalFraction(vrs: *const u32, n: usize, c: *mut u64, r: *mut u64, q: *mut c_int);
    fmi3GetShiftDecimal(vrs: *const u32, n: usize, shifts: *mut f64);
    fmi3GetShiftFraction(vrs: *const u32, n: usize, c: *mut u64, r: *mut u64);
    fmi3SetIntervalDecimal(vrs: *const u32, n: usize, intervals: *const f64);
    fmi3SetIntervalFraction(vrs: *const u32, n: usize, c: *const u64, r: *const u64);
    fmi3SetShiftDecimal(vrs: *const u32, n: usize, shifts: *const f64);
    fmi3SetShiftFraction(vrs: *const u32, n: usize, c: *const u64, r: *const u64);
    fmi3EnterContinuousTimeMode();
    fmi3CompletedIntegratorStep(no_set: u8, enter_event: *mut u8, terminate: *mut u8);
    fmi3SetTime(time: f64);
    fmi3SetContinuousStates(x: *const f64, n: usize);
    fmi3GetContinuousStateDerivatives(dx: *mut f64, n: usize);
    fmi3GetEventIndicators(z: *mut f64, n: usize);
    fmi3GetContinuousStates(x: *mut f64, n: usize);
    fmi3GetNominalsOfContinuousStates(x: *mut f64, n: usize);
    fmi3GetNumberOfEventIndicators(n: *mut usize);
    fmi3GetNumberOfContinuousStates(n: *mut usize);
    fmi3ActivateModelPartition(clock: u32, time: f64);
}
