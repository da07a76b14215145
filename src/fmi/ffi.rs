//! The C data of the boundary, the kit's lowest `unsafe` code (with `boundary.rs`, the only
//! `unsafe` of the crate): the call of the importer's logger, and C arrays, strings and
//! out-pointers turned into Rust slices and references after a NULL check. Nothing here knows
//! the kit above it.

#![allow(unsafe_code)]

use super::categories::Category;
use super::failure::Failure;
use super::types::{fmi2CallbackFunctions, fmi2Status, fmi2String};
use std::ffi::{CStr, CString};
use std::os::raw::c_char;

/// Sends one message to the importer's logger (§2.1.5). The message is passed as the printf
/// format without arguments, so every `%` is doubled (and a NUL byte, which would end it, is a
/// blank).
pub fn call_logger(
    callbacks: &fmi2CallbackFunctions,
    instance_name: &CStr,
    status: fmi2Status,
    category: Category,
    message: &str,
) {
    let Some(logger) = callbacks.logger else { return };
    let text = CString::new(message.replace('%', "%%").replace('\0', " ")).unwrap_or_default();
    // SAFETY: the logger is the importer's function of the standard type; all strings are
    // NUL-terminated and live for the duration of the call; no variadic arguments are passed
    // and the format contains no conversion (every % is escaped).
    unsafe {
        logger(
            callbacks.componentEnvironment,
            instance_name.as_ptr(),
            status,
            category.c_name().as_ptr(),
            text.as_ptr(),
        )
    }
}

pub fn null_arg(name: &str) -> Failure {
    Failure::Error(format!("the argument `{name}` is NULL"))
}

/// A slice from a C array of `n` elements (`p` may be NULL only when `n == 0`).
///
/// # Safety
/// `p` must point to `n` readable elements when not NULL.
pub unsafe fn slice_in<'a, T>(p: *const T, n: usize, name: &str) -> Result<&'a [T], Failure> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(null_arg(name));
    }
    // SAFETY: the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// # Safety
/// `p` must point to `n` writable elements when not NULL.
pub unsafe fn slice_out<'a, T>(p: *mut T, n: usize, name: &str) -> Result<&'a mut [T], Failure> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(null_arg(name));
    }
    // SAFETY: the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// `*p`, checked for NULL.
///
/// # Safety
/// `p` must be NULL or point to a writable `T`.
pub unsafe fn out<'a, T>(p: *mut T, name: &str) -> Result<&'a mut T, Failure> {
    // SAFETY: the caller's contract.
    unsafe { p.as_mut() }.ok_or_else(|| null_arg(name))
}

/// # Safety
/// `p` must be NULL or a NUL-terminated string.
pub unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a CStr> {
    // SAFETY: the caller's contract.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) })
}

/// The C strings of an array of `n`, as Rust strings (each must be UTF-8 when `utf8`).
///
/// # Safety
/// `p` must point to `n` NUL-terminated strings (or NULLs, which are refused) when not NULL.
pub unsafe fn strings_in(p: *const fmi2String, n: usize, name: &str, utf8: bool) -> Result<Vec<String>, Failure> {
    // SAFETY: the caller's contract.
    let ptrs = unsafe { slice_in(p, n, name)? };
    let mut strings = Vec::with_capacity(n);
    for (i, &s) in ptrs.iter().enumerate() {
        // SAFETY: the caller's contract.
        let s = unsafe { c_str(s) }.ok_or_else(|| null_arg(&format!("{name}[{i}]")))?;
        strings.push(match (utf8, s.to_str()) {
            (_, Ok(s)) => s.to_string(),
            (false, Err(_)) => s.to_string_lossy().into_owned(),
            (true, Err(_)) => return Err(Failure::Error(format!("{name}[{i}] is not UTF-8"))),
        });
    }
    Ok(strings)
}
