/**
 * @file vertex/version.h
 * @brief Compile-time and run-time version of libvertex.
 *
 * The API version (MAJOR.MINOR.PATCH) follows semantic versioning; the
 * shared-library SOVERSION is separate and changes only on ABI breaks
 * (docs/api-stability.md).
 */
#ifndef VERTEX_VERSION_H
#define VERTEX_VERSION_H

#include "vertex/export.h"

#define VX_VERSION_MAJOR 0 /**< API major version. @since 0.1 */
#define VX_VERSION_MINOR 3 /**< API minor version. @since 0.1 */
#define VX_VERSION_PATCH 0 /**< API patch version. @since 0.1 */

/** Version as one comparable integer. @since 0.1 */
#define VX_VERSION_NUMBER(maj, min, pat) ((maj) * 10000 + (min) * 100 + (pat))

/** True when the headers are at least version maj.min.pat. @since 0.1 */
#define VX_VERSION_CHECK(maj, min, pat)                                        \
  (VX_VERSION_NUMBER(VX_VERSION_MAJOR, VX_VERSION_MINOR, VX_VERSION_PATCH) >= \
   VX_VERSION_NUMBER(maj, min, pat))

#ifdef __cplusplus
extern "C" {
#endif

/**
 * @brief Version string of the linked library, e.g. "0.1.0".
 * @return A static string (never NULL); compare with the VX_VERSION_* macros
 *         to detect a header/library mismatch.
 * @since 0.1
 */
VX_API const char *vx_version(void);

#ifdef __cplusplus
}
#endif
#endif
