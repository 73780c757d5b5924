/* Helpers shared by the fuzz targets (see fuzz.h). */
#include "fuzz.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

void vxf_fail(const char *fmt, ...)
{
  va_list ap;
  fputs("finding: ", stderr);
  va_start(ap, fmt);
  vfprintf(stderr, fmt, ap);
  va_end(ap);
  fputc('\n', stderr);
  fflush(stderr);
  abort();
}

void vxf_temp_path(char *buf, size_t cap, const char *tag, const char *ext)
{
  const char *dir = getenv("TMPDIR");
  if (!dir || !*dir) dir = "/tmp";
  snprintf(buf, cap, "%s/vxfuzz-%s-%ld.%s", dir, tag, (long)getpid(), ext);
}

unsigned char *vxf_read_file(const char *path, size_t *size)
{
  FILE *f = fopen(path, "rb");
  unsigned char *buf = NULL;
  size_t n = 0, cap = 0;
  *size = 0;
  if (!f) return NULL;
  for (;;) {
    size_t got;
    if (cap - n < 4096) {
      unsigned char *q = realloc(buf, cap ? 2 * cap : 8192);
      if (!q) {
        free(buf);
        fclose(f);
        return NULL;
      }
      buf = q;
      cap = cap ? 2 * cap : 8192;
    }
    got = fread(buf + n, 1, cap - n, f);
    n += got;
    if (got == 0) break;
  }
  if (ferror(f)) {
    free(buf);
    fclose(f);
    return NULL;
  }
  fclose(f);
  *size = n;
  return buf;
}

int vxf_write_file(const char *path, const void *data, size_t size)
{
  FILE *f = fopen(path, "wb");
  int bad;
  if (!f) return -1;
  bad = size && fwrite(data, 1, size, f) != size;
  if (fclose(f) != 0) bad = 1;
  return bad ? -1 : 0;
}

void vxf_same_files(const char *p1, const char *p2, const char *what)
{
  size_t n1, n2;
  unsigned char *b1 = vxf_read_file(p1, &n1), *b2 = vxf_read_file(p2, &n2);
  if (!b1 || !b2) vxf_fail("cannot read back %s and %s", p1, p2);
  if (n1 != n2 || memcmp(b1, b2, n1) != 0) vxf_fail("%s is not the identity", what);
  free(b1);
  free(b2);
  remove(p1);
  remove(p2);
}

/* the replay's count (one target per executable) */
static long vxf_n_accepted = 0;

void vxf_accept(void) { vxf_n_accepted++; }

long vxf_accepted(void) { return vxf_n_accepted; }
