/* The topology event log a network carries (docs/topology.md "Event
 * log"): the events in the order made, and the pending merges, 3 longs
 * each (merged vertex id, ids of the two cells that lost their bond), that
 * classify a later split as T1 or reverted T1. The topology module writes
 * it; the network only copies and frees it. Private; a leaf module below
 * the network. */
#ifndef VX_EVENTLOG_H
#define VX_EVENTLOG_H

#include "internal.h"
#include "vertex/topology.h"

typedef struct vx__event_log {
  vx_event *events;
  size_t n_events, cap_events;
  long *merges;              /* 3 n_merges longs */
  size_t n_merges, cap_merges; /* cap_merges counts longs */
} vx__event_log;

void vx__event_log_free(vx__event_log *log);

/* Deep copy of src into the empty dst (exact sizes); VX_ERR_NOMEM leaves
 * dst empty. */
vx_status vx__event_log_copy(vx__event_log *dst, const vx__event_log *src);

/* Room for n more events (keeping the contents). */
vx_status vx__event_log_reserve(vx__event_log *log, size_t n);

/* Record the merge of two 3-fold vertices into vertex id vid between the
 * cells a and b. */
vx_status vx__merge_record_add(vx__event_log *log, long vid, long a, long b);

/* Remove the record of vertex id vid; 1 (and the cells, if not NULL) if
 * there was one. */
int vx__merge_record_take(vx__event_log *log, long vid, long *a, long *b);

#endif
