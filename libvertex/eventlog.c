/* The topology event log of a network (eventlog.h). */
#include "eventlog.h"

#include <string.h>

void vx__event_log_free(vx__event_log *log)
{
  vx__free(log->events);
  vx__free(log->merges);
  memset(log, 0, sizeof *log);
}

vx_status vx__event_log_copy(vx__event_log *dst, const vx__event_log *src)
{
  memset(dst, 0, sizeof *dst);
  if (src->n_events) {
    dst->events = vx__malloc_array(src->n_events, sizeof(vx_event));
    if (!dst->events) goto nomem;
    memcpy(dst->events, src->events, src->n_events * sizeof(vx_event));
    dst->n_events = dst->cap_events = src->n_events;
  }
  if (src->n_merges) {
    dst->merges = vx__malloc_array(3 * src->n_merges, sizeof(long));
    if (!dst->merges) goto nomem;
    memcpy(dst->merges, src->merges, 3 * src->n_merges * sizeof(long));
    dst->n_merges = dst->cap_merges = src->n_merges;
  }
  return VX_OK;
nomem:
  vx__event_log_free(dst);
  return vx__fail(VX_ERR_NOMEM, "out of memory copying the event log of a network");
}

vx_status vx__event_log_reserve(vx__event_log *log, size_t n)
{
  size_t want = log->n_events + n, c = log->cap_events ? log->cap_events : 16;
  vx_event *q;
  if (want <= log->cap_events) return VX_OK;
  while (c < want) c *= 2;
  q = vx__realloc_array(log->events, c, sizeof(vx_event));
  if (!q) return vx__fail(VX_ERR_NOMEM, "out of memory growing the event log to %zu events", want);
  log->events = q;
  log->cap_events = c;
  return VX_OK;
}

vx_status vx__merge_record_add(vx__event_log *log, long vid, long a, long b)
{
  if (log->n_merges == log->cap_merges) {
    size_t cap = log->cap_merges ? 2 * log->cap_merges : 16;
    long *q = vx__realloc_array(log->merges, 3 * cap, sizeof(long));
    if (!q) return vx__fail(VX_ERR_NOMEM, "out of memory recording a merge");
    log->merges = q;
    log->cap_merges = cap;
  }
  log->merges[3 * log->n_merges] = vid;
  log->merges[3 * log->n_merges + 1] = a;
  log->merges[3 * log->n_merges + 2] = b;
  log->n_merges++;
  return VX_OK;
}

int vx__merge_record_take(vx__event_log *log, long vid, long *a, long *b)
{
  size_t i;
  for (i = 0; i < log->n_merges; i++)
    if (log->merges[3 * i] == vid) {
      if (a) *a = log->merges[3 * i + 1];
      if (b) *b = log->merges[3 * i + 2];
      log->n_merges--;
      memmove(&log->merges[3 * i], &log->merges[3 * i + 3],
              3 * (log->n_merges - i) * sizeof(long));
      return 1;
    }
  return 0;
}
