/*
 * The Python target of libmofb's SWIG interface: the low-level module mofb.capi, which the
 * mofb package wraps in Python classes (bindings/python/mofb/). Its conversions:
 *  - arrays are numpy arrays (any array-like in; float64 / int32 / uint32 out), lengths are
 *    taken from the arrays, output arrays are sized by an integer argument;
 *  - a failed status raises the mofb exception for that status, with the library's message;
 *  - Python callables serve as progress, reward and utility callbacks, and a Python object with
 *    reset/step as an environment; an exception they raise reaches the caller with its
 *    traceback;
 *  - every call into the library releases the GIL, and callbacks take it back.
 */
%module(package="mofb", docstring="Low-level wrapper of libmofb's C API (use the mofb package).") capi

%{
#define SWIG_FILE_WITH_INIT
%}

/* Docstrings with each function's Python signature. */
%feature("autodoc", "3");

%include "runtime.i"
%include "arrays.i"
%include "callbacks.i"
%include "../mofb.i"
%include "custom_env.i"
