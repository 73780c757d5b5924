/* Corpus replay driver: runs a fuzz target's LLVMFuzzerTestOneInput on
 * every file named on the command line (directories are read entry by
 * entry, in sorted order, not recursively). Used by `meson test` so that
 * the seed corpus and every regression input are replayed in every build,
 * with or without libFuzzer. Prints "replayed N inputs" and exits 0; a
 * finding aborts (vxf_fail). Exit 1 if an argument cannot be read or no
 * input was found.
 *   fuzz_replay_X [--min-accepted N] FILE_OR_DIR...
 * --min-accepted N: exit 1 unless at least N inputs were accepted by the
 * target (vxf_accepted()), so that a corpus of seeds the current library
 * rejects (a stale format) does not pass silently. */
#include "fuzz.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static int cmp_str(const void *a, const void *b)
{
  return strcmp(*(char *const *)a, *(char *const *)b);
}

static int run_file(const char *path)
{
  size_t size;
  unsigned char *data = vxf_read_file(path, &size);
  if (!data) {
    fprintf(stderr, "replay: cannot read '%s'\n", path);
    return -1;
  }
  LLVMFuzzerTestOneInput(data, size);
  free(data);
  return 0;
}

static int run_dir(const char *dir, long *count)
{
  DIR *d = opendir(dir);
  struct dirent *e;
  char **names = NULL;
  size_t n = 0, cap = 0, i;
  int rc = 0;
  if (!d) {
    fprintf(stderr, "replay: cannot open directory '%s'\n", dir);
    return -1;
  }
  while ((e = readdir(d)) != NULL) {
    size_t len;
    char *path;
    struct stat sb;
    if (e->d_name[0] == '.') continue;
    len = strlen(dir) + strlen(e->d_name) + 2;
    path = malloc(len);
    if (!path) break;
    snprintf(path, len, "%s/%s", dir, e->d_name);
    if (stat(path, &sb) != 0 || !S_ISREG(sb.st_mode)) {
      free(path);
      continue;
    }
    if (n == cap) {
      char **q = realloc(names, (cap ? 2 * cap : 64) * sizeof *q);
      if (!q) {
        free(path);
        break;
      }
      names = q;
      cap = cap ? 2 * cap : 64;
    }
    names[n++] = path;
  }
  closedir(d);
  if (n) qsort(names, n, sizeof *names, cmp_str);
  for (i = 0; i < n; i++) {
    if (run_file(names[i]) != 0) rc = -1;
    else (*count)++;
    free(names[i]);
  }
  free(names);
  return rc;
}

int main(int argc, char **argv)
{
  long count = 0, min_accepted = 0;
  int i = 1, rc = 0;
  if (argc > 2 && strcmp(argv[1], "--min-accepted") == 0) {
    min_accepted = atol(argv[2]);
    i = 3;
  }
  for (; i < argc; i++) {
    struct stat sb;
    if (stat(argv[i], &sb) != 0) {
      fprintf(stderr, "replay: no such file or directory '%s'\n", argv[i]);
      rc = 1;
    } else if (S_ISDIR(sb.st_mode)) {
      if (run_dir(argv[i], &count) != 0) rc = 1;
    } else if (run_file(argv[i]) != 0) {
      rc = 1;
    } else {
      count++;
    }
  }
  printf("replayed %ld inputs, %ld accepted\n", count, vxf_accepted());
  if (vxf_accepted() < min_accepted) {
    fprintf(stderr,
            "replay: only %ld inputs accepted, expected at least %ld: is the seed corpus stale "
            "(file format changed)? Regenerate it with make_seeds (docs/reliability.md)\n",
            vxf_accepted(), min_accepted);
    rc = 1;
  }
  if (count == 0) {
    fprintf(stderr, "replay: no input found\n");
    rc = 1;
  }
  return rc;
}
