/*
 * Python runtime support: the exception classes, the GIL release around every call, and the
 * exceptions raised inside callbacks, kept until the call that ran them returns.
 */

%{
#include <Python.h>

#include <string>

#include <mofb.h>
#include "helpers.h"

namespace mofb_py {

// Calls into libmofb currently running on this thread with the GIL released. A callback that
// finds none (it runs on a thread the library started) cannot hand its exception to a caller
// and reports it through sys.unraisablehook instead.
static thread_local int t_calls_in_progress = 0;

// The first exception raised by a callback during the current call on this thread.
static thread_local PyObject* t_pending_type = nullptr;
static thread_local PyObject* t_pending_value = nullptr;
static thread_local PyObject* t_pending_traceback = nullptr;

// Releases the GIL for the duration of a library call.
class ReleasedGil {
 public:
  ReleasedGil() : state_(PyEval_SaveThread()) { ++t_calls_in_progress; }
  ~ReleasedGil() {
    --t_calls_in_progress;
    PyEval_RestoreThread(state_);
  }
  ReleasedGil(const ReleasedGil&) = delete;
  ReleasedGil& operator=(const ReleasedGil&) = delete;

 private:
  PyThreadState* state_;
};

// Holds the GIL inside a callback, from whichever thread the library calls it on.
class HeldGil {
 public:
  HeldGil() : state_(PyGILState_Ensure()) {}
  ~HeldGil() { PyGILState_Release(state_); }
  HeldGil(const HeldGil&) = delete;
  HeldGil& operator=(const HeldGil&) = delete;

 private:
  PyGILState_STATE state_;
};

// With the GIL held and a Python error set: keeps it for the waiting caller, or reports it as
// unraisable when there is none (or one is already kept).
static void capture_callback_exception(PyObject* context) {
  if (t_calls_in_progress > 0 && t_pending_type == nullptr) {
    PyErr_Fetch(&t_pending_type, &t_pending_value, &t_pending_traceback);
    PyErr_NormalizeException(&t_pending_type, &t_pending_value, &t_pending_traceback);
    if (t_pending_traceback != nullptr) {
      PyException_SetTraceback(t_pending_value, t_pending_traceback);
    }
  } else {
    PyErr_WriteUnraisable(context);
  }
}

static bool has_pending_exception() { return t_pending_type != nullptr; }

// True on a thread that is inside a libmofb call made from Python (a callback there has a
// caller to hand its exception to); false on the library's own worker threads.
static bool has_call_in_progress() { return t_calls_in_progress > 0; }

// The exception class of each status, filled at module initialisation.
struct StatusClass {
  int status;
  const char* name;
  PyObject* python_base;  // a builtin second base, or nullptr
  const char* doc;
  PyObject* type;
};

static PyObject* g_error_base = nullptr;
static StatusClass g_status_classes[] = {
    {MOFB_EINVAL, "InvalidArgumentError", nullptr, "An argument is invalid (MOFB_EINVAL).", nullptr},
    {MOFB_ENOMEM, "OutOfMemoryError", nullptr, "Out of memory (MOFB_ENOMEM).", nullptr},
    {MOFB_ERANGE, "RangeError", nullptr, "A length, size or index is out of range (MOFB_ERANGE).", nullptr},
    {MOFB_ESTATE, "StateError", nullptr, "Wrong call order (MOFB_ESTATE).", nullptr},
    {MOFB_EVERSION, "VersionError", nullptr, "Unsupported version (MOFB_EVERSION).", nullptr},
    {MOFB_ENOTSUP, "NotSupportedError", nullptr, "Not supported by this object (MOFB_ENOTSUP).", nullptr},
    {MOFB_EIO, "FileError", nullptr, "Reading or writing a file failed (MOFB_EIO).", nullptr},
    {MOFB_ECALLBACK, "CallbackError", nullptr, "A callback failed or produced invalid data (MOFB_ECALLBACK).", nullptr},
    {MOFB_ECANCELED, "CanceledError", nullptr, "The operation was cancelled (MOFB_ECANCELED).", nullptr},
    {MOFB_EINTERNAL, "InternalError", nullptr, "A bug in libmofb (MOFB_EINTERNAL): please report it.", nullptr},
    {MOFB_ENOTFOUND, "NotFoundError", nullptr, "A named object does not exist (MOFB_ENOTFOUND).", nullptr},
};

// Creates mofb.Error and one subclass per status (each also a subclass of the matching
// builtin exception, so that `except ValueError` catches a bad argument) in module `m`.
static int create_exception_classes(PyObject* m) {
  g_error_base = PyErr_NewExceptionWithDoc("mofb.Error",
      "Base class of libmofb's errors; .status is the mofb_status code.", PyExc_RuntimeError,
      nullptr);
  if (g_error_base == nullptr || PyModule_AddObjectRef(m, "Error", g_error_base) < 0) return -1;
  for (StatusClass& c : g_status_classes) {
    switch (c.status) {
      case MOFB_EINVAL: case MOFB_ERANGE: c.python_base = PyExc_ValueError; break;
      case MOFB_ENOMEM: c.python_base = PyExc_MemoryError; break;
      case MOFB_EIO: c.python_base = PyExc_OSError; break;
      case MOFB_ENOTFOUND: c.python_base = PyExc_LookupError; break;
      case MOFB_ENOTSUP: c.python_base = PyExc_NotImplementedError; break;
      default: c.python_base = nullptr;
    }
    PyObject* bases = c.python_base ? PyTuple_Pack(2, g_error_base, c.python_base)
                                    : PyTuple_Pack(1, g_error_base);
    if (bases == nullptr) return -1;
    const std::string qualified = std::string("mofb.") + c.name;
    c.type = PyErr_NewExceptionWithDoc(qualified.c_str(), c.doc, bases, nullptr);
    Py_DECREF(bases);
    if (c.type == nullptr || PyModule_AddObjectRef(m, c.name, c.type) < 0) return -1;
  }
  return 0;
}

static PyObject* class_of(int status) {
  for (const StatusClass& c : g_status_classes) {
    if (c.status == status) return c.type;
  }
  return g_error_base;
}

// Raises the error of a failed call: the exception a callback raised during it (with a note
// carrying the library's message), else the status's class with the library's message.
static void raise_status(int status) {
  const std::string message = mofb_last_error();
  mofb_clear_error();
  if (has_pending_exception()) {
    PyObject* value = t_pending_value;
    if (!message.empty()) {
      PyObject* note = PyUnicode_FromFormat("raised in a libmofb callback; libmofb: %s",
                                            message.c_str());
      if (note != nullptr) {
        PyObject* r = PyObject_CallMethod(value, "add_note", "O", note);
        Py_XDECREF(r);
        Py_DECREF(note);
        PyErr_Clear();  // add_note exists from Python 3.11; without it the note is dropped
      }
    }
    PyErr_Restore(t_pending_type, t_pending_value, t_pending_traceback);
    t_pending_type = t_pending_value = t_pending_traceback = nullptr;
    return;
  }
  PyObject* cls = class_of(status);
  PyObject* error = PyObject_CallFunction(cls, "s", message.empty() ? mofb_status_str((mofb_status)status)
                                                                   : message.c_str());
  if (error == nullptr) return;
  PyObject* code = PyLong_FromLong(status);
  if (code != nullptr) {
    PyObject_SetAttrString(error, "status", code);
    Py_DECREF(code);
  }
  PyErr_SetObject(cls, error);
  Py_DECREF(error);
}

}  // namespace mofb_py
%}

%init %{
  if (mofb_py::create_exception_classes(m) < 0) return NULL;
%}

/* Every call releases the GIL; callbacks take it back (HeldGil). */
%exception {
  {
    mofb_py::ReleasedGil released_gil;
    $action
  }
}

/* A status becomes None or an exception. */
%typemap(out) mofb_status {
  if ($1 < 0 || mofb_py::has_pending_exception()) {
    mofb_py::raise_status($1);
    SWIG_fail;
  }
  $result = SWIG_Py_Void();
}

%pythoncode %{
from ._capi import (Error, InvalidArgumentError, OutOfMemoryError, RangeError, StateError,
                    VersionError, NotSupportedError, FileError, CallbackError, CanceledError,
                    InternalError, NotFoundError)
%}
