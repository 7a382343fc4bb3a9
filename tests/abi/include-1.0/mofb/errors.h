/*
 * libmofb — status codes and error reporting.
 *
 * Every fallible function returns a mofb_status. On failure it also records a message on the
 * calling thread that names the offending argument, readable with mofb_last_error() until the
 * next libmofb call on that thread. Callers should branch on the status, not on the text.
 */
#ifndef MOFB_ERRORS_H
#define MOFB_ERRORS_H

#include "common.h"

MOFB_BEGIN_DECL

/*
 * Status codes. The values are pinned forever: a code is never renumbered or reused.
 * -1 .. -99 are reserved for the stable API.
 */
typedef enum mofb_status {
  MOFB_OK = 0,
  MOFB_EINVAL = -1,     /* an argument is invalid (NULL, NaN, unknown value)          */
  MOFB_ENOMEM = -2,     /* out of memory                                               */
  MOFB_ERANGE = -3,     /* a length, size or index is out of range or mismatched       */
  MOFB_ESTATE = -4,     /* wrong call order (e.g. step before reset)                   */
  MOFB_EVERSION = -5,   /* unsupported struct_size or version                          */
  MOFB_ENOTSUP = -6,    /* the operation is not supported by this object               */
  MOFB_EIO = -7,        /* reading or writing a file failed                            */
  MOFB_ECALLBACK = -8,  /* a user callback returned an error or produced invalid data  */
  MOFB_ECANCELED = -9,  /* the operation was cancelled                                 */
  MOFB_EINTERNAL = -10, /* an internal error (a bug in libmofb: please report it)      */
  MOFB_ENOTFOUND = -11  /* a named object (e.g. an environment id) does not exist      */
} mofb_status;

/* A short static description of a status ("invalid argument", ...). Never NULL. Thread-safe.
 * Unknown values give "unknown status". */
MOFB_API const char *mofb_status_str(mofb_status status);

/* The message of the last failed libmofb call on this thread. Owned by the library and valid
 * until the next libmofb call on this thread. Never NULL: "" when no error is recorded. */
MOFB_API const char *mofb_last_error(void);

/* The status of the last failed libmofb call on this thread, or MOFB_OK if none. */
MOFB_API mofb_status mofb_last_status(void);

/* Forgets this thread's last error. */
MOFB_API void mofb_clear_error(void);

MOFB_END_DECL

#endif /* MOFB_ERRORS_H */
