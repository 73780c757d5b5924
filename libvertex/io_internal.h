/* Text file format helpers (docs/file-format.md), shared by the network
 * files and the protocol checkpoints. Private. */
#ifndef VX_IO_INTERNAL_H
#define VX_IO_INTERNAL_H

#include <stdio.h>

#include "network_internal.h"

/* A tokenizer over a memory buffer that tracks line numbers. Tokens are
 * separated by blanks; '#' starts a comment to the end of the line. */
typedef struct vx_reader {
  const char *p, *end;
  long line;
  char tok[128];
} vx_reader;

void vx__reader_init(vx_reader *r, const char *data, size_t size);
/* Next token into r->tok; 0 at end of input or if a token is too long
 * (then the message is set and r->tok is empty). */
int vx__read_token(vx_reader *r);
/* Typed reads; each returns VX_OK or VX_ERR_FORMAT with "line N: what". */
vx_status vx__read_keyword(vx_reader *r, const char *kw);
vx_status vx__read_double(vx_reader *r, const char *what, double *x);
vx_status vx__read_long(vx_reader *r, const char *what, long lo, long hi, long *x);
vx_status vx__read_size(vx_reader *r, const char *what, size_t hi, size_t *x);

/* Read the whole file into a NUL-terminated heap buffer. */
vx_status vx__slurp(const char *path, char **data, size_t *size);

/* Network section (after the header line) and its writer. */
vx_status vx__network_parse(vx_reader *r, vx_network **out);
vx_status vx__network_print(FILE *f, const vx_network *net);

/* Atomic write: the callback writes into a temporary file in the same
 * directory, which is flushed, synced and renamed over path. */
typedef vx_status (*vx_write_fn)(FILE *f, const void *ctx);
vx_status vx__atomic_write(const char *path, vx_write_fn fn, const void *ctx);

#endif
