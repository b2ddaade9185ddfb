//! A unit's gets and sets of each base type by value reference, through either version's
//! functions (FMI 2.0 booleans as C ints).

use std::ffi::{c_char, c_int, CString};

use super::api::Api;
use super::error::FmiError;
use super::log::text;
use super::unit::Unit;

/// A get of one value type through either version: FMI 2.0 takes (vr, nvr, values), FMI 3.0
/// adds the number of values. SAFETY: as many values as value references (checked by callers).
macro_rules! get_values {
    ($self:ident, $vrs:ident, $out:ident, $v2:ident $n2:literal, $v3:ident $n3:literal) => {{
        debug_assert_eq!($vrs.len(), $out.len());
        let (name, s) = match &$self.api {
            Api::V2(f) => ($n2, unsafe {
                (f.$v2)(
                    $self.component,
                    $vrs.as_ptr(),
                    $vrs.len(),
                    $out.as_mut_ptr(),
                )
            }),
            Api::V3(f) => ($n3, unsafe {
                (f.$v3)(
                    $self.component,
                    $vrs.as_ptr(),
                    $vrs.len(),
                    $out.as_mut_ptr(),
                    $out.len(),
                )
            }),
        };
        $self.check(name, s)
    }};
}

/// A set of one value type through either version (see [`get_values`]).
macro_rules! set_values {
    ($self:ident, $vrs:ident, $values:ident, $v2:ident $n2:literal, $v3:ident $n3:literal) => {{
        debug_assert_eq!($vrs.len(), $values.len());
        let (name, s) = match &$self.api {
            Api::V2(f) => ($n2, unsafe {
                (f.$v2)($self.component, $vrs.as_ptr(), $vrs.len(), $values.as_ptr())
            }),
            Api::V3(f) => ($n3, unsafe {
                (f.$v3)(
                    $self.component,
                    $vrs.as_ptr(),
                    $vrs.len(),
                    $values.as_ptr(),
                    $values.len(),
                )
            }),
        };
        $self.check(name, s)
    }};
}

impl Unit {
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), FmiError> {
        get_values!(self, vrs, out, get_real "fmi2GetReal", get_float64 "fmi3GetFloat64")
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), FmiError> {
        set_values!(self, vrs, values, set_real "fmi2SetReal", set_float64 "fmi3SetFloat64")
    }

    // c_int is i32 on every FMI platform.
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), FmiError> {
        get_values!(self, vrs, out, get_integer "fmi2GetInteger", get_int32 "fmi3GetInt32")
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), FmiError> {
        set_values!(self, vrs, values, set_integer "fmi2SetInteger", set_int32 "fmi3SetInt32")
    }

    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), FmiError> {
        let n = vrs.len();
        let (name, s) = match &self.api {
            Api::V2(f) => {
                self.scratch_int.clear();
                self.scratch_int.resize(n, 0);
                // SAFETY: as many values as value references.
                let s = unsafe {
                    (f.get_boolean)(
                        self.component,
                        vrs.as_ptr(),
                        n,
                        self.scratch_int.as_mut_ptr(),
                    )
                };
                for (o, &v) in out.iter_mut().zip(&self.scratch_int) {
                    *o = v != 0;
                }
                ("fmi2GetBoolean", s)
            }
            Api::V3(f) => ("fmi3GetBoolean", unsafe {
                (f.get_boolean)(self.component, vrs.as_ptr(), n, out.as_mut_ptr(), n)
            }),
        };
        self.check(name, s)
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), FmiError> {
        let n = vrs.len();
        let (name, s) = match &self.api {
            Api::V2(f) => {
                self.scratch_int.clear();
                self.scratch_int.extend(values.iter().map(|&b| b as c_int));
                // SAFETY: as many values as value references.
                ("fmi2SetBoolean", unsafe {
                    (f.set_boolean)(self.component, vrs.as_ptr(), n, self.scratch_int.as_ptr())
                })
            }
            Api::V3(f) => {
                self.scratch_bool.clear();
                self.scratch_bool.extend_from_slice(values);
                ("fmi3SetBoolean", unsafe {
                    (f.set_boolean)(
                        self.component,
                        vrs.as_ptr(),
                        n,
                        self.scratch_bool.as_ptr(),
                        n,
                    )
                })
            }
        };
        self.check(name, s)
    }

    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>, FmiError> {
        let n = vrs.len();
        let mut ptrs: Vec<*const c_char> = vec![std::ptr::null(); n];
        // SAFETY: as many values as value references; the strings are copied at once.
        let (name, s) = match &self.api {
            Api::V2(f) => ("fmi2GetString", unsafe {
                (f.get_string)(self.component, vrs.as_ptr(), n, ptrs.as_mut_ptr())
            }),
            Api::V3(f) => ("fmi3GetString", unsafe {
                (f.get_string)(self.component, vrs.as_ptr(), n, ptrs.as_mut_ptr(), n)
            }),
        };
        self.check(name, s)?;
        Ok(ptrs.into_iter().map(text).collect())
    }

    pub fn set_string(&mut self, vrs: &[u32], values: &[String]) -> Result<(), FmiError> {
        let n = vrs.len();
        let owned: Vec<CString> = values
            .iter()
            .map(|v| CString::new(v.replace('\0', "")).unwrap_or_default())
            .collect();
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: as many values as value references; the strings live through the call.
        let (name, s) = match &self.api {
            Api::V2(f) => ("fmi2SetString", unsafe {
                (f.set_string)(self.component, vrs.as_ptr(), n, ptrs.as_ptr())
            }),
            Api::V3(f) => ("fmi3SetString", unsafe {
                (f.set_string)(self.component, vrs.as_ptr(), n, ptrs.as_ptr(), n)
            }),
        };
        self.check(name, s)
    }
}
