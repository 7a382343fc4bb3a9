/*
 * User-defined environments written in Python. mofb_py_env_create takes an adapter object
 * with these methods (the mofb package's mofb.env._PythonEnvAdapter provides them around any
 * Gymnasium-style object):
 *   reset(seed: int) -> float64 array of obs_dim values
 *   step(action) -> (float64 obs, float64 reward, bool terminated, bool truncated), the
 *     action an int, or for a continuous environment a float64 array of action_dim values
 *   outcome_features() -> float64 array of feature_dim values (only when it declares some)
 *   clone() -> a new adapter around an independent copy (only called when `clonable`)
 * and an `errors` attribute (mofb.env._CallbackErrors) that records the exceptions its
 * methods raise. The environment holds a reference to the adapter until it is destroyed.
 * Without clone an extraction job steps it in place, on the thread that runs the job; with
 * clone the job steps copies in lockstep chunks, possibly on its worker threads, where an
 * exception has no Python caller: it is then left to `errors`, from which the mofb package
 * re-raises it to the caller of the job (see capture_env_exception).
 */

%{
#include <vector>

namespace mofb_py {

// Copies a float64 array of exactly `len` values into `out`; else sets a Python error.
static int copy_values(double* out, size_t len, PyObject* value, const char* what) {
  int is_new = 0;
  PyArrayObject* array = obj_to_array_contiguous_allow_conversion(value, NPY_DOUBLE, &is_new);
  if (array == nullptr) return -1;
  const size_t n = (size_t)PyArray_SIZE(array);
  int rc = 0;
  if (n != len) {
    PyErr_Format(PyExc_ValueError, "%s has %zu values, expected %zu", what, n, len);
    rc = -1;
  } else if (n != 0) {
    std::memcpy(out, PyArray_DATA(array), n * sizeof(double));
  }
  if (is_new) Py_DECREF(array);
  return rc;
}

// With the GIL held and a Python error set by the adapter's method: kept for this thread's
// caller, or, on a library worker thread while the mofb package collects the adapter's
// errors (it re-raises them after the call), dropped because `errors` already has it.
static void capture_env_exception(PyObject* adapter) {
  if (!has_call_in_progress()) {
    PyObject *type = nullptr, *value = nullptr, *traceback = nullptr;
    PyErr_Fetch(&type, &value, &traceback);  // attribute lookups need a clear error state
    PyObject* errors = PyObject_GetAttrString(adapter, "errors");
    PyObject* collecting =
        errors == nullptr ? nullptr : PyObject_GetAttrString(errors, "collecting");
    const bool dropped = collecting != nullptr && PyObject_IsTrue(collecting) == 1;
    Py_XDECREF(collecting);
    Py_XDECREF(errors);
    PyErr_Clear();
    if (dropped) {
      Py_XDECREF(type);
      Py_XDECREF(value);
      Py_XDECREF(traceback);
      return;
    }
    PyErr_Restore(type, value, traceback);
  }
  capture_callback_exception(adapter);
}

static int env_reset(void* user_data, uint64_t seed, double* obs_out, size_t obs_len) {
  HeldGil gil;
  PyObject* adapter = static_cast<PyObject*>(user_data);
  PyObject* obs = PyObject_CallMethod(adapter, "reset", "K", (unsigned long long)seed);
  if (obs == nullptr || copy_values(obs_out, obs_len, obs, "reset()'s observation") != 0) {
    Py_XDECREF(obs);
    capture_env_exception(adapter);
    return -1;
  }
  Py_DECREF(obs);
  return 0;
}

static int finish_step(PyObject* adapter, PyObject* result, double* obs_out, size_t obs_len,
                       double* reward_out, size_t reward_len, int32_t* terminated_out,
                       int32_t* truncated_out);

static int env_step(void* user_data, int32_t action, double* obs_out, size_t obs_len,
                    double* reward_out, size_t reward_len, int32_t* terminated_out,
                    int32_t* truncated_out) {
  HeldGil gil;
  PyObject* adapter = static_cast<PyObject*>(user_data);
  PyObject* result = PyObject_CallMethod(adapter, "step", "i", (int)action);
  return finish_step(adapter, result, obs_out, obs_len, reward_out, reward_len, terminated_out,
                     truncated_out);
}

// A step's result (the adapter's tuple, or null after its exception) into the outputs; releases
// it. With the GIL held.
static int finish_step(PyObject* adapter, PyObject* result, double* obs_out, size_t obs_len,
                       double* reward_out, size_t reward_len, int32_t* terminated_out,
                       int32_t* truncated_out) {
  int rc = result == nullptr ? -1 : 0;
  if (rc == 0 && !(PyTuple_Check(result) && PyTuple_GET_SIZE(result) == 4)) {
    PyErr_SetString(PyExc_TypeError,
                    "step() must return (observation, reward, terminated, truncated)");
    rc = -1;
  }
  if (rc == 0) {
    rc = copy_values(obs_out, obs_len, PyTuple_GET_ITEM(result, 0), "step()'s observation");
  }
  if (rc == 0) {
    rc = copy_values(reward_out, reward_len, PyTuple_GET_ITEM(result, 1), "step()'s reward");
  }
  if (rc == 0) {
    const int terminated = PyObject_IsTrue(PyTuple_GET_ITEM(result, 2));
    const int truncated = PyObject_IsTrue(PyTuple_GET_ITEM(result, 3));
    if (terminated < 0 || truncated < 0) {
      rc = -1;
    } else {
      *terminated_out = terminated;
      *truncated_out = truncated;
    }
  }
  Py_XDECREF(result);
  if (rc != 0) capture_env_exception(adapter);
  return rc;
}

// step() of a continuous environment: the action as a new float64 array.
static int env_step_continuous(void* user_data, const double* action, size_t action_len,
                               double* obs_out, size_t obs_len, double* reward_out,
                               size_t reward_len, int32_t* terminated_out, int32_t* truncated_out) {
  HeldGil gil;
  PyObject* adapter = static_cast<PyObject*>(user_data);
  npy_intp dims[1] = {(npy_intp)action_len};
  PyObject* array = PyArray_SimpleNew(1, dims, NPY_DOUBLE);
  if (array == nullptr) {
    capture_env_exception(adapter);
    return -1;
  }
  std::memcpy(PyArray_DATA(reinterpret_cast<PyArrayObject*>(array)), action,
              action_len * sizeof(double));
  PyObject* result = PyObject_CallMethod(adapter, "step", "O", array);
  Py_DECREF(array);
  return finish_step(adapter, result, obs_out, obs_len, reward_out, reward_len, terminated_out,
                     truncated_out);
}

static int env_outcome_features(void* user_data, double* features_out, size_t features_len) {
  HeldGil gil;
  PyObject* adapter = static_cast<PyObject*>(user_data);
  PyObject* features = PyObject_CallMethod(adapter, "outcome_features", nullptr);
  if (features == nullptr ||
      copy_values(features_out, features_len, features, "outcome_features()") != 0) {
    Py_XDECREF(features);
    capture_env_exception(adapter);
    return -1;
  }
  Py_DECREF(features);
  return 0;
}

static int env_clone(void* user_data, void** clone_out) {
  HeldGil gil;
  PyObject* adapter = static_cast<PyObject*>(user_data);
  PyObject* copy = PyObject_CallMethod(adapter, "clone", nullptr);
  if (copy == nullptr) {
    capture_env_exception(adapter);
    return -1;
  }
  *clone_out = copy;  // the clone's reference, released by its env_destroy
  return 0;
}

// The batched callbacks of a vectorised environment: one call of the first adapter's
// step_batch(adapters, actions) / reset_batch(adapters, seeds) for every copy, which returns
// flat float64 arrays (obs, rewards, terminated, truncated) / obs.
static PyObject* adapter_list(void* const* user_data, size_t count) {
  PyObject* list = PyList_New((Py_ssize_t)count);
  if (list == nullptr) return nullptr;
  for (size_t i = 0; i < count; ++i) {
    PyObject* adapter = static_cast<PyObject*>(user_data[i]);
    Py_INCREF(adapter);
    PyList_SET_ITEM(list, (Py_ssize_t)i, adapter);
  }
  return list;
}

static int env_step_batch(void* const* user_data, size_t count, const int32_t* actions,
                          double* obs_out, size_t obs_len, double* reward_out, size_t reward_len,
                          int32_t* terminated_out, int32_t* truncated_out) {
  HeldGil gil;
  PyObject* first = static_cast<PyObject*>(user_data[0]);
  npy_intp dims[1] = {(npy_intp)count};
  PyObject* adapters = adapter_list(user_data, count);
  PyObject* action_array = PyArray_SimpleNew(1, dims, NPY_INT32);
  PyObject* result = nullptr;
  int rc = -1;
  if (adapters != nullptr && action_array != nullptr) {
    std::memcpy(PyArray_DATA(reinterpret_cast<PyArrayObject*>(action_array)), actions,
                count * sizeof(int32_t));
    result = PyObject_CallMethod(first, "step_batch", "OO", adapters, action_array);
  }
  if (result != nullptr && PyTuple_Check(result) && PyTuple_GET_SIZE(result) == 4) {
    std::vector<double> flags(2 * count);
    rc = copy_values(obs_out, obs_len, PyTuple_GET_ITEM(result, 0), "step_batch's observations");
    if (rc == 0) {
      rc = copy_values(reward_out, reward_len, PyTuple_GET_ITEM(result, 1),
                       "step_batch's rewards");
    }
    if (rc == 0) {
      rc = copy_values(flags.data(), count, PyTuple_GET_ITEM(result, 2), "step_batch's terminated");
    }
    if (rc == 0) {
      rc = copy_values(flags.data() + count, count, PyTuple_GET_ITEM(result, 3),
                       "step_batch's truncated");
    }
    for (size_t i = 0; rc == 0 && i < count; ++i) {
      terminated_out[i] = flags[i] != 0.0;
      truncated_out[i] = flags[count + i] != 0.0;
    }
  } else if (result != nullptr) {
    PyErr_SetString(PyExc_TypeError, "step_batch() must return 4 arrays");
  }
  Py_XDECREF(result);
  Py_XDECREF(action_array);
  Py_XDECREF(adapters);
  if (rc != 0) capture_env_exception(first);
  return rc;
}

static int env_reset_batch(void* const* user_data, size_t count, const uint64_t* seeds,
                           double* obs_out, size_t obs_len) {
  HeldGil gil;
  PyObject* first = static_cast<PyObject*>(user_data[0]);
  npy_intp dims[1] = {(npy_intp)count};
  PyObject* adapters = adapter_list(user_data, count);
  PyObject* seed_array = PyArray_SimpleNew(1, dims, NPY_UINT64);
  PyObject* result = nullptr;
  int rc = -1;
  if (adapters != nullptr && seed_array != nullptr) {
    std::memcpy(PyArray_DATA(reinterpret_cast<PyArrayObject*>(seed_array)), seeds,
                count * sizeof(uint64_t));
    result = PyObject_CallMethod(first, "reset_batch", "OO", adapters, seed_array);
  }
  if (result != nullptr) rc = copy_values(obs_out, obs_len, result, "reset_batch's observations");
  Py_XDECREF(result);
  Py_XDECREF(seed_array);
  Py_XDECREF(adapters);
  if (rc != 0) capture_env_exception(first);
  return rc;
}

// A sequence of strings into `out`; false with the library's error set otherwise.
static bool read_names(PyObject* value, const char* what, std::vector<std::string>& out) {
  PyObject* sequence = PySequence_Fast(value, what);
  if (sequence == nullptr) {
    PyErr_Clear();
    mofb_bind::fail(MOFB_EINVAL, std::string(what) + " must be a sequence of strings or None");
    return false;
  }
  const Py_ssize_t n = PySequence_Fast_GET_SIZE(sequence);
  for (Py_ssize_t i = 0; i < n; ++i) {
    const char* text = PyUnicode_AsUTF8(PySequence_Fast_GET_ITEM(sequence, i));
    if (text == nullptr) {
      PyErr_Clear();
      Py_DECREF(sequence);
      mofb_bind::fail(MOFB_EINVAL,
                      std::string(what) + "[" + std::to_string(i) + "] is not a string");
      return false;
    }
    out.emplace_back(text);
  }
  Py_DECREF(sequence);
  return true;
}

static void env_destroy(void* user_data) {
  if (!Py_IsInitialized()) return;  // the interpreter is gone: nothing left to release
  HeldGil gil;
  Py_DECREF(static_cast<PyObject*>(user_data));
}

}  // namespace mofb_py
%}

/* Runs with the GIL held: it reads Python objects. */
%exception mofb_py_env_create {
  $action
}

%feature("docstring") mofb_py_env_create
"mofb_py_env_create(adapter, obs_dim, num_actions, reward_dim, max_steps, name, objective_names,
                   obs_low, obs_high, reward_low, reward_high, clonable, batched,
                   action_low, action_high, feature_names)
    -> mofb_env: an environment whose reset/step call the adapter's methods. Each bound is None
    (unbounded) or a float64 array of obs_dim (reward_dim) values; clonable installs the
    clone callback (the adapter's clone()), batched the batched ones (its step_batch() and
    reset_batch(), given the adapters of every copy). action_low and action_high (None for
    discrete actions; num_actions is then 0) declare a continuous action box, whose step()
    receives float64 arrays; feature_names (None or a sequence of strings) declares outcome
    features, read with the adapter's outcome_features() after each step.";

%inline %{
mofb_status mofb_py_env_create(mofb_env **out, PyObject *adapter, uint32_t obs_dim,
                               uint32_t num_actions, uint32_t reward_dim, uint32_t max_steps,
                               const char *name, PyObject *objective_names, PyObject *obs_low,
                               PyObject *obs_high, PyObject *reward_low, PyObject *reward_high,
                               int clonable, int batched, PyObject *action_low,
                               PyObject *action_high, PyObject *feature_names) {
  mofb_clear_error();
  // A continuous action box: both bounds, of one length.
  std::vector<double> action_box[2];
  if ((action_low == Py_None) != (action_high == Py_None)) {
    mofb_bind::fail(MOFB_EINVAL, "action_low and action_high must both be given, or neither");
    return MOFB_EINVAL;
  }
  if (action_low != Py_None) {
    PyObject* const box[2] = {action_low, action_high};
    const Py_ssize_t dim = PyObject_Length(action_low);
    if (dim < 1 || PyObject_Length(action_high) != dim) {
      PyErr_Clear();
      mofb_bind::fail(MOFB_ERANGE, "action_low and action_high must hold the same number (>= 1) "
                                   "of values");
      return MOFB_ERANGE;
    }
    for (int b = 0; b < 2; ++b) {
      action_box[b].resize((size_t)dim);
      if (mofb_py::copy_values(action_box[b].data(), action_box[b].size(), box[b],
                               b == 0 ? "action_low" : "action_high") != 0) {
        PyErr_Clear();
        mofb_bind::fail(MOFB_EINVAL, std::string(b == 0 ? "action_low" : "action_high") +
                                         " must hold numbers");
        return MOFB_EINVAL;
      }
    }
  }
  std::vector<std::string> features;
  std::vector<const char*> feature_pointers;
  if (feature_names != Py_None && !mofb_py::read_names(feature_names, "feature_names", features)) {
    return MOFB_EINVAL;
  }
  for (const std::string& s : features) feature_pointers.push_back(s.c_str());
  // The declared bounds, copied (None: that bound is not declared; the library checks pairs).
  std::vector<double> bounds[4];
  PyObject* const bound_objects[4] = {obs_low, obs_high, reward_low, reward_high};
  const char* const bound_names[4] = {"obs_low", "obs_high", "reward_low", "reward_high"};
  for (int b = 0; b < 4; ++b) {
    if (bound_objects[b] == Py_None) continue;
    bounds[b].resize(b < 2 ? obs_dim : reward_dim);
    if (mofb_py::copy_values(bounds[b].data(), bounds[b].size(), bound_objects[b],
                             bound_names[b]) != 0) {
      PyErr_Clear();
      mofb_bind::fail(MOFB_ERANGE, std::string(bound_names[b]) + " must hold " +
                                       std::to_string(bounds[b].size()) + " numbers");
      return MOFB_ERANGE;
    }
  }
  if (!PyObject_HasAttrString(adapter, "reset") || !PyObject_HasAttrString(adapter, "step")) {
    mofb_bind::fail(MOFB_EINVAL, "adapter has no reset and step methods");
    return MOFB_EINVAL;
  }
  std::vector<std::string> names;
  std::vector<const char*> name_pointers;
  if (objective_names != Py_None) {
    if (!mofb_py::read_names(objective_names, "objective_names", names)) return MOFB_EINVAL;
    if (names.size() != reward_dim) {
      mofb_bind::fail(MOFB_ERANGE, "objective_names has " + std::to_string(names.size()) +
                                       " names, reward_dim is " + std::to_string(reward_dim));
      return MOFB_ERANGE;
    }
    for (const std::string& s : names) name_pointers.push_back(s.c_str());
  }
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  spec.obs_dim = obs_dim;
  spec.num_actions = num_actions;
  spec.reward_dim = reward_dim;
  spec.max_steps = max_steps;
  spec.name = name;
  spec.objective_names = name_pointers.empty() ? NULL : name_pointers.data();
  spec.obs_low = obs_low == Py_None ? NULL : bounds[0].data();
  spec.obs_high = obs_high == Py_None ? NULL : bounds[1].data();
  spec.reward_low = reward_low == Py_None ? NULL : bounds[2].data();
  spec.reward_high = reward_high == Py_None ? NULL : bounds[3].data();
  spec.action_dim = (uint32_t)action_box[0].size();
  spec.action_low = action_box[0].empty() ? NULL : action_box[0].data();
  spec.action_high = action_box[1].empty() ? NULL : action_box[1].data();
  spec.feature_dim = (uint32_t)features.size();
  spec.feature_names = feature_pointers.empty() ? NULL : feature_pointers.data();
  mofb_env_callbacks callbacks = MOFB_ENV_CALLBACKS_INIT;
  callbacks.reset = mofb_py::env_reset;
  if (spec.action_dim == 0) {
    callbacks.step = mofb_py::env_step;
  } else {
    callbacks.step_continuous = mofb_py::env_step_continuous;
    batched = 0;  // the batched Python callbacks take discrete actions
  }
  if (spec.feature_dim != 0) callbacks.outcome_features = mofb_py::env_outcome_features;
  if (clonable) callbacks.clone = mofb_py::env_clone;
  if (batched) {
    callbacks.step_batch = mofb_py::env_step_batch;
    callbacks.reset_batch = mofb_py::env_reset_batch;
  }
  callbacks.destroy = mofb_py::env_destroy;
  Py_INCREF(adapter);  // released by env_destroy, also when the creation fails
  return mofb_env_create_custom(out, &spec, &callbacks, adapter);
}
%}
