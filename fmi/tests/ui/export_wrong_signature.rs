// The 34 exports of an FMU, one with the length of fmi2GetReal as a C int instead of size_t: the
// check that `export_fmu!` runs on its exports must reject it.
#![allow(non_snake_case, unused_variables)]

use srths_fmi::abi::sys::*;

type VR = *const fmi2ValueReference;

#[unsafe(no_mangle)] pub extern "C" fn fmi2GetTypesPlatform() -> *const fmi2Char { c"default".as_ptr() }
#[unsafe(no_mangle)] pub extern "C" fn fmi2GetVersion() -> *const fmi2Char { c"2.0".as_ptr() }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2SetDebugLogging(c: fmi2Component, on: fmi2Boolean, n: usize, cats: *const fmi2String) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2Instantiate(name: fmi2String, ty: fmi2Type, guid: fmi2String, res: fmi2String, f: *const fmi2CallbackFunctions, visible: fmi2Boolean, log: fmi2Boolean) -> fmi2Component { std::ptr::null_mut() }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {}
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2SetupExperiment(c: fmi2Component, td: fmi2Boolean, tol: fmi2Real, t0: fmi2Real, sd: fmi2Boolean, t1: fmi2Real) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2GetReal(c: fmi2Component, vr: VR, n: std::ffi::c_int, v: *mut fmi2Real) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2GetInteger(c: fmi2Component, vr: VR, n: usize, v: *mut fmi2Integer) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2GetBoolean(c: fmi2Component, vr: VR, n: usize, v: *mut fmi2Boolean) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2GetString(c: fmi2Component, vr: VR, n: usize, v: *mut fmi2String) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2SetReal(c: fmi2Component, vr: VR, n: usize, v: *const fmi2Real) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2SetInteger(c: fmi2Component, vr: VR, n: usize, v: *const fmi2Integer) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2SetBoolean(c: fmi2Component, vr: VR, n: usize, v: *const fmi2Boolean) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2SetString(c: fmi2Component, vr: VR, n: usize, v: *const fmi2String) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: fmi2Component, s: fmi2FMUstate, size: *mut usize) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2SerializeFMUstate(c: fmi2Component, s: fmi2FMUstate, b: *mut fmi2Byte, size: usize) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2DeSerializeFMUstate(c: fmi2Component, b: *const fmi2Byte, size: usize, s: *mut fmi2FMUstate) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2GetDirectionalDerivative(c: fmi2Component, u: VR, nu: usize, z: VR, nz: usize, dv: *const fmi2Real, dz: *mut fmi2Real) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2SetRealInputDerivatives(c: fmi2Component, vr: VR, n: usize, order: *const fmi2Integer, v: *const fmi2Real) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(c: fmi2Component, vr: VR, n: usize, order: *const fmi2Integer, v: *mut fmi2Real) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2DoStep(c: fmi2Component, t: fmi2Real, h: fmi2Real, no_prior: fmi2Boolean) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Status) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Real) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2GetIntegerStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Integer) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2GetBooleanStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Boolean) -> fmi2Status { fmi2Error }
#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2GetStringStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2String) -> fmi2Status { fmi2Error }

srths_fmi::abi::sys::fmi2_check_exports!();

fn main() {}
