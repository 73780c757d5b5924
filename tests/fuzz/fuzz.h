/* Shared declarations of the libvertex fuzz targets (tests/fuzz). Each
 * target defines LLVMFuzzerTestOneInput; it is linked either with
 * libFuzzer (-fsanitize=fuzzer, clang) or with replay.c, which feeds it the
 * files of the seed corpus so that `meson test` replays the corpus with any
 * compiler. A target reports a finding by calling vxf_fail(), which prints
 * what was violated and aborts: libFuzzer records the input as a crash. */
#ifndef VX_FUZZ_H
#define VX_FUZZ_H

#include <stddef.h>
#include <stdint.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Number of inputs so far that the target accepted (a network or
 * checkpoint that loaded, an operation sequence that made at least one
 * successful operation), as the target counts them with vxf_accept; the
 * replay driver's --min-accepted N fails when fewer were accepted, which
 * catches a seed corpus gone stale after a file-format change (regenerate
 * it with make_seeds, see docs/reliability.md). */
long vxf_accepted(void);
/* Count one more accepted input (once per input). */
void vxf_accept(void);

/* Print "finding: <message>" on stderr and abort(). */
void vxf_fail(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2), noreturn))
#endif
    ;

/* A per-process temporary file name "<dir>/vxfuzz-<tag>-<pid>.<ext>" in
 * $TMPDIR (or /tmp), written into buf (cap bytes). */
void vxf_temp_path(char *buf, size_t cap, const char *tag, const char *ext);

/* Read a whole file into a malloc'd buffer (NULL on failure). */
unsigned char *vxf_read_file(const char *path, size_t *size);

/* Write size bytes to path; 0 on success. */
int vxf_write_file(const char *path, const void *data, size_t size);

/* Fails unless the files p1 and p2 are byte for byte the same (what: the
 * round trip, named in the message); removes both. */
void vxf_same_files(const char *p1, const char *p2, const char *what);

#endif
