/*
 * libmofb — common declarations shared by every public header.
 *
 * Conventions used throughout the public API (see docs/conventions.md):
 *  - Functions are named mofb_<object>_<verb>; types mofb_<object>; macros MOFB_*.
 *  - Every function that can fail returns mofb_status (0 = MOFB_OK, errors < 0) and,
 *    on failure, sets the calling thread's last-error message (mofb_last_error()).
 *  - Outputs come first, then the handle, then inputs, then (callback, user_data).
 *  - Every array is passed with an explicit length (in elements, not bytes).
 *  - The only floating-point type at the ABI is double.
 *  - No C++ exception ever crosses this interface.
 */
#ifndef MOFB_COMMON_H
#define MOFB_COMMON_H

#include <stddef.h>
#include <stdint.h>

#if defined(SWIG)
#define MOFB_API
#elif defined(_WIN32)
#if defined(MOFB_BUILDING_LIBRARY)
#define MOFB_API __declspec(dllexport)
#elif defined(MOFB_STATIC)
#define MOFB_API
#else
#define MOFB_API __declspec(dllimport)
#endif
#elif defined(__GNUC__) && __GNUC__ >= 4
#define MOFB_API __attribute__((visibility("default")))
#else
#define MOFB_API
#endif

/* Marks a function that a later release will remove; the message names its replacement.
 * It goes first in the declaration, before MOFB_API. A deprecated function keeps working
 * until the next soversion (docs/api-stability.md). Declarations added after 1.0 say
 * "Since 1.x." in their comment. */
#if defined(SWIG)
#define MOFB_DEPRECATED(msg)
#elif defined(__GNUC__) || defined(__clang__)
#define MOFB_DEPRECATED(msg) __attribute__((deprecated(msg)))
#elif defined(_MSC_VER)
#define MOFB_DEPRECATED(msg) __declspec(deprecated(msg))
#else
#define MOFB_DEPRECATED(msg)
#endif

/* Declares a callback pointer member or parameter: MOFB_CALLBACK(name)(args). */
#if defined(_WIN32) && !defined(SWIG)
#define MOFB_CALLBACK(name) (__cdecl * name)
#else
#define MOFB_CALLBACK(name) (*name)
#endif

#ifdef __cplusplus
#define MOFB_BEGIN_DECL extern "C" {
#define MOFB_END_DECL }
#else
#define MOFB_BEGIN_DECL
#define MOFB_END_DECL
#endif

#endif /* MOFB_COMMON_H */
