/*
 * libmofb — the names of enumerated values (since 1.2).
 *
 * The library spells each value of its enums once; these calls hand those spellings out, so
 * that the command-line tool, the Python package, reports and a caller's own configuration
 * files all use the same names ("pool_plus_gaussian", "chebyshev", "one_hot", ...). Names are
 * lower-case ASCII with underscores, in static storage. Every call is thread-safe.
 */
#ifndef MOFB_NAMES_H
#define MOFB_NAMES_H

#include "mofb/common.h"
#include "mofb/errors.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The enums whose values have names. */
typedef enum mofb_enum_kind {
  MOFB_ENUM_CANDIDATE_STRATEGY = 0, /* mofb_candidate_strategy: "pool_only", ..., "adaptive" */
  MOFB_ENUM_WEIGHT_SCHEME = 1,      /* mofb_weight_scheme: "even", "lattice", "random"       */
  MOFB_ENUM_UTILITY_KIND = 2,       /* mofb_utility_kind: "linear", "chebyshev"              */
  MOFB_ENUM_OBS_ENCODING = 3,       /* mofb_obs_encoding: "raw", "scaled", "one_hot"         */
  MOFB_ENUM_EXPORT_FORMAT = 4,      /* mofb_export_format: "json", "csv", "html"             */
  MOFB_ENUM_JOB_PHASE = 5,          /* mofb_job_phase: "idle", "pool", ..., "search"         */
  MOFB_ENUM_JOB_STATE = 6,          /* mofb_job_state: "idle", ..., "canceled"               */
  MOFB_ENUM_AGENT_KIND = 7,         /* mofb_agent_kind: "discrete", "continuous"             */
  MOFB_ENUM_FRONT_KIND = 8,         /* mofb_front_kind: "selected", "archive"                */
  MOFB_ENUM_JOB_PROTOCOL = 9,       /* mofb_job_protocol: "whole_pool", "paper"              */
  MOFB_ENUM_NORMALISATION = 10      /* mofb_normalisation: "archive", "all_candidates"       */
} mofb_enum_kind;

/* How many named values `kind` has (0 for a kind this library does not know). Since 1.2. */
MOFB_API size_t mofb_enum_count(int32_t kind);

/* The index-th value of `kind` in increasing value order, and its name. MOFB_EINVAL for an
 * unknown kind, MOFB_ERANGE for index >= mofb_enum_count(kind). Since 1.2. */
MOFB_API mofb_status mofb_enum_entry(int32_t *value_out, const char **name_out, int32_t kind,
                                     size_t index);

/* The name of `value` in `kind`; MOFB_EINVAL for an unknown kind or value. Since 1.2. */
MOFB_API mofb_status mofb_enum_name(const char **out, int32_t kind, int32_t value);

/* The value named `name` in `kind`; MOFB_ENOTFOUND for an unknown name (the message lists the
 * known ones), MOFB_EINVAL for a NULL name or an unknown kind. Since 1.2. */
MOFB_API mofb_status mofb_enum_value(int32_t *out, int32_t kind, const char *name);

#ifdef __cplusplus
}
#endif

#endif /* MOFB_NAMES_H */
