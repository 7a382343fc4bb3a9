/*
 * Python callables as libmofb callbacks. The callable is passed as the callback's user_data,
 * borrowed: for the calls that use it only while they run (training, mofb_job_run,
 * reward latents) the argument keeps it alive; for mofb_job_set_utility_fn the caller must
 * keep it alive while the job may use it (the mofb package's Job does).
 *
 * Progress callables receive a dict and may return a true value to stop the call (the C
 * convention of a non-zero return). An exception they raise stops the call and is re-raised
 * to its caller.
 */

%{
#include <cmath>
#include <cstring>

namespace mofb_py {

// Calls `callable(argument)` and maps the result to a C callback's "stop" flag; an exception
// stops the call and is kept for the caller.
static int call_progress(PyObject* callable, PyObject* argument) {
  if (argument == nullptr) {
    capture_callback_exception(callable);
    return 1;
  }
  PyObject* result = PyObject_CallOneArg(callable, argument);
  Py_DECREF(argument);
  if (result == nullptr) {
    capture_callback_exception(callable);
    return 1;
  }
  const int stop = PyObject_IsTrue(result);
  Py_DECREF(result);
  if (stop < 0) {
    capture_callback_exception(callable);
    return 1;
  }
  return stop;
}

static int train_progress(const mofb_train_progress* p, void* user_data) {
  HeldGil gil;
  PyObject* info = Py_BuildValue(
      "{s:K,s:K,s:K,s:K,s:K,s:d,s:d,s:d,s:d,s:d}", "env_steps", (unsigned long long)p->env_steps,
      "updates", (unsigned long long)p->updates, "episodes", (unsigned long long)p->episodes,
      "done", (unsigned long long)p->done, "total", (unsigned long long)p->total,
      "elapsed_seconds", p->elapsed_seconds, "loss_fb_offdiag", p->loss_fb_offdiag,
      "loss_fb_diag", p->loss_fb_diag, "loss_ortho", p->loss_ortho, "ortho_error",
      p->ortho_error);
  return call_progress(static_cast<PyObject*>(user_data), info);
}

static int job_progress(const mofb_job_progress* p, void* user_data) {
  HeldGil gil;
  PyObject* info = Py_BuildValue("{s:i,s:K,s:K,s:K,s:d}", "phase", (int)p->phase, "done",
                                 (unsigned long long)p->done, "total",
                                 (unsigned long long)p->total, "env_steps",
                                 (unsigned long long)p->env_steps, "elapsed_seconds",
                                 p->elapsed_seconds);
  return call_progress(static_cast<PyObject*>(user_data), info);
}

// A float64 numpy copy of n values.
static PyObject* array_copy(const double* values, size_t n) {
  npy_intp dims[1] = {(npy_intp)n};
  PyObject* array = PyArray_SimpleNew(1, dims, NPY_DOUBLE);
  if (array != nullptr && n != 0) {
    std::memcpy(PyArray_DATA((PyArrayObject*)array), values, n * sizeof(double));
  }
  return array;
}

// Calls `callable(*arguments)` (a new tuple, stolen) and converts its result to a double.
static int call_for_double(double* out, PyObject* callable, PyObject* arguments) {
  if (arguments == nullptr) {
    capture_callback_exception(callable);
    return -1;
  }
  PyObject* result = PyObject_Call(callable, arguments, nullptr);
  Py_DECREF(arguments);
  if (result == nullptr) {
    capture_callback_exception(callable);
    return -1;
  }
  *out = PyFloat_AsDouble(result);
  Py_DECREF(result);
  if (*out == -1.0 && PyErr_Occurred()) {
    capture_callback_exception(callable);
    return -1;
  }
  return 0;
}

static int reward_of_observation(double* reward_out, const double* next_obs, size_t obs_len,
                                 void* user_data) {
  HeldGil gil;
  PyObject* callable = static_cast<PyObject*>(user_data);
  PyObject* obs = array_copy(next_obs, obs_len);
  PyObject* arguments = obs ? PyTuple_Pack(1, obs) : nullptr;
  Py_XDECREF(obs);
  return call_for_double(reward_out, callable, arguments);
}

static double utility_of_returns(const double* returns, const double* weight, size_t n,
                                 void* user_data) {
  HeldGil gil;
  PyObject* callable = static_cast<PyObject*>(user_data);
  PyObject* r = array_copy(returns, n);
  PyObject* w = array_copy(weight, n);
  double value = 0.0;
  PyObject* arguments = (r && w) ? PyTuple_Pack(2, r, w) : nullptr;
  Py_XDECREF(r);
  Py_XDECREF(w);
  // A failure returns NaN, which the job reports as MOFB_ECALLBACK.
  if (call_for_double(&value, callable, arguments) != 0) return NAN;
  return value;
}

}  // namespace mofb_py
%}

%define MOFB_PY_CALLBACK(fn_type, trampoline)
%typemap(in) (fn_type, void *user_data) {
  if ($input == Py_None) {
    $1 = NULL;
    $2 = NULL;
  } else if (!PyCallable_Check($input)) {
    PyErr_SetString(PyExc_TypeError, "the callback must be callable or None");
    SWIG_fail;
  } else {
    $1 = mofb_py::trampoline;
    $2 = (void *)$input;
  }
}
%enddef

MOFB_PY_CALLBACK(mofb_progress_fn progress, train_progress)
MOFB_PY_CALLBACK(mofb_job_progress_fn progress, job_progress)
MOFB_PY_CALLBACK(mofb_reward_fn reward, reward_of_observation)
MOFB_PY_CALLBACK(mofb_utility_fn fn, utility_of_returns)
