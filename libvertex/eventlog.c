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
    dst->n_merges = src->n_merges;
    dst->cap_merges = 3 * src->n_merges;
  }
  return VX_OK;
nomem:
  vx__event_log_free(dst);
  return vx__fail(VX_ERR_NOMEM, "out of memory copying the event log of a network");
}

vx_status vx__event_log_reserve(vx__event_log *log, size_t n)
{
  size_t want = log->n_events + n;
  if (want && !VX_RESERVE(log->events, log->cap_events, want))
    return vx__fail(VX_ERR_NOMEM, "out of memory growing the event log to %zu events", want);
  return VX_OK;
}

vx_status vx__merge_record_add(vx__event_log *log, long vid, long a, long b)
{
  if (!VX_RESERVE(log->merges, log->cap_merges, 3 * (log->n_merges + 1)))
    return vx__fail(VX_ERR_NOMEM, "out of memory recording a merge");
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
