/**
 * @file vertex/export.h
 * @brief Symbol visibility macro VX_API.
 *
 * The library is built with hidden default visibility; only declarations
 * marked VX_API are exported (and listed in the linker version script).
 */
#ifndef VERTEX_EXPORT_H
#define VERTEX_EXPORT_H

#if defined(VX_BUILDING_LIBRARY) && defined(__GNUC__)
#define VX_API __attribute__((visibility("default")))
#else
#define VX_API
#endif

#endif
