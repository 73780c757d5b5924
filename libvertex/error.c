/* Status strings and the thread-local error message. */
#include "internal.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* long enough for a failed step: its context, the cause and the solver's report */
static _Thread_local char vx_error_message[1024];

const char *vx_status_string(vx_status status)
{
  switch (status) {
  case VX_OK: return "success";
  case VX_ERR_NOMEM: return "out of memory";
  case VX_ERR_INVALID_ARG: return "invalid argument";
  case VX_ERR_TOPOLOGY: return "invalid network topology";
  case VX_ERR_NOT_CONVERGED: return "not converged";
  case VX_ERR_NUMERIC: return "numerical failure";
  case VX_ERR_IO: return "input/output error";
  case VX_ERR_FORMAT: return "malformed file";
  case VX_ERR_VERSION: return "unsupported file version";
  case VX_ERR_NO_STABLE_STATE: return "no stable steady state";
  case VX_ERR_UNSUPPORTED: return "unsupported";
  }
  return "unknown status";
}

const char *vx_last_error(void) { return vx_error_message; }

vx_status vx__fail(vx_status status, const char *fmt, ...)
{
  /* format into a local buffer first: callers may pass vx_last_error() as
   * an argument to prefix context to the previous message */
  char buf[sizeof vx_error_message];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  memcpy(vx_error_message, buf, sizeof buf);
  return status;
}

const char *vx_version(void) { return VX_VERSION_STRING; }

vx_status vx__struct_size_check(const char *fn, const char *type, size_t size, size_t expected,
                                int exact)
{
  if (exact ? size == expected : size >= expected) return VX_OK;
  return vx__fail(VX_ERR_INVALID_ARG, "%s%s%s.struct_size is %zu, expected %zu: call %s_init()",
                  fn ? fn : "", fn ? ": " : "", type, size, expected, type);
}

size_t vx__layout_size(size_t struct_size, const size_t *layouts, size_t n_layouts)
{
  size_t i;
  if (n_layouts == 0) return 0;
  if (struct_size >= layouts[n_layouts - 1]) return layouts[n_layouts - 1];
  for (i = 0; i + 1 < n_layouts; i++)
    if (struct_size == layouts[i]) return struct_size;
  return 0;
}

vx_status vx__result_out(const char *fn, const char *type, void *dst, const void *src,
                         const size_t *layouts, size_t n_layouts)
{
  size_t given, n;
  memcpy(&given, dst, sizeof given);
  n = vx__layout_size(given, layouts, n_layouts);
  if (n < sizeof given)
    return vx__fail(VX_ERR_INVALID_ARG,
                    "%s%s%s.struct_size is %zu, expected %zu: set it to sizeof(%s) before the "
                    "call",
                    fn ? fn : "", fn ? ": " : "", type, given,
                    n_layouts ? layouts[n_layouts - 1] : 0, type);
  memcpy((char *)dst + sizeof given, (const char *)src + sizeof given, n - sizeof given);
  return VX_OK;
}
