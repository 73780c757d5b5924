/**
 * @file vertex/fault.h
 * @brief Allocation fault injection (only in builds configured with
 *        -Dfault_injection=true; not installed, not part of the stable API).
 */
#ifndef VERTEX_FAULT_H
#define VERTEX_FAULT_H

#include "vertex/export.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * @brief Make the allocation after the next @p k successful ones on this
 *        thread fail (k = 0: the next one); k < 0 disables injection.
 *        Also resets the counter read by vx_fault_alloc_count().
 * @since 0.1
 */
VX_API void vx_fault_inject_alloc(long k);

/** @brief Allocations attempted on this thread since the last reset. @since 0.1 */
VX_API long vx_fault_alloc_count(void);

#ifdef __cplusplus
}
#endif
#endif
