/*
 * numpy conversions (numpy.i's helpers): input arrays from any array-like, converted to the
 * C type only when numpy's safe casting allows it (else TypeError), flattened in C order;
 * output arrays allocated at the length the caller passes. Empty arrays are passed as
 * (NULL, 0), the C API's "none".
 */

%include "numpy.i"
/* Emitted here, before the code of the other .i files that uses its helpers. */
%fragment("NumPy_Fragments");
%init %{
  import_array();
%}

%define MOFB_PY_ARRAY_TYPEMAPS(T, NPY_TYPE)

%typemap(in, fragment="NumPy_Fragments") (const T *MOFB_IN, size_t MOFB_IN_LEN)
    (PyArrayObject *array = NULL, int is_new_object = 0) {
  if ($input == Py_None) {
    $1 = NULL;
    $2 = 0;
  } else {
    array = obj_to_array_contiguous_allow_conversion($input, NPY_TYPE, &is_new_object);
    if (array == NULL) SWIG_fail;
    $2 = (size_t)PyArray_SIZE(array);
    $1 = $2 != 0 ? (T *)array_data(array) : NULL;
  }
}
%typemap(doc) (const T *MOFB_IN, size_t MOFB_IN_LEN) "$1_name: array-like of T";
%typemap(doc) (T *MOFB_OUT, size_t MOFB_OUT_LEN) "$1_name: int, the length of the returned T array";
%typemap(freearg) (const T *MOFB_IN, size_t MOFB_IN_LEN) {
  if (is_new_object$argnum && array$argnum != NULL) {
    Py_DECREF(array$argnum);
  }
}

%typemap(in, fragment="NumPy_Fragments") (T *MOFB_OUT, size_t MOFB_OUT_LEN)
    (PyObject *array = NULL) {
  const size_t length = PyLong_AsSize_t($input);
  if (length == (size_t)-1 && PyErr_Occurred()) SWIG_fail;
  npy_intp dims[1] = {(npy_intp)length};
  array = PyArray_SimpleNew(1, dims, NPY_TYPE);
  if (array == NULL) SWIG_fail;
  $1 = length != 0 ? (T *)array_data(array) : NULL;
  $2 = length;
}
%typemap(argout) (T *MOFB_OUT, size_t MOFB_OUT_LEN) {
  $result = SWIG_Python_AppendOutput($result, array$argnum);
  array$argnum = NULL;
}
%typemap(freearg) (T *MOFB_OUT, size_t MOFB_OUT_LEN) {
  Py_XDECREF(array$argnum);
}

%enddef

MOFB_PY_ARRAY_TYPEMAPS(double, NPY_DOUBLE)
MOFB_PY_ARRAY_TYPEMAPS(int32_t, NPY_INT32)
MOFB_PY_ARRAY_TYPEMAPS(uint32_t, NPY_UINT32)
MOFB_PY_ARRAY_TYPEMAPS(uint64_t, NPY_UINT64)

/* Handles returned through `type **out`: owned by the proxy, destroyed with it. */
%define MOFB_OUT_HANDLE(type)
%typemap(in, numinputs=0) type **out (type *handle) {
  handle = NULL;
  $1 = &handle;
}
%typemap(argout) type **out {
  $result = SWIG_Python_AppendOutput($result,
                                     SWIG_NewPointerObj(*$1, $*1_descriptor, SWIG_POINTER_OWN));
}
%enddef

/* Result structs returned through `type *out`: a copy owned by the proxy. */
%define MOFB_OUT_STRUCT(type, init)
%typemap(in, numinputs=0) type *out (type value) {
  const type defaults = init;
  value = defaults;
  $1 = &value;
}
%typemap(argout) type *out {
  $result = SWIG_Python_AppendOutput($result,
                                     SWIG_NewPointerObj(new type(*$1), $1_descriptor, SWIG_POINTER_OWN));
}
%enddef

/* Strings returned through `const char **out` (static or owned by a handle): copied. */
%typemap(in, numinputs=0) const char **out (const char *text) {
  text = NULL;
  $1 = ($1_ltype)&text;
}
%typemap(argout) const char **out {
  $result = SWIG_Python_AppendOutput($result, SWIG_FromCharPtr(*$1));
}
