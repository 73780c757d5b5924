/* Network file format: exact round trip, validation of malformed input
 * (truncation at every byte, byte corruption, bad counts, indices, shifts,
 * orientation, tiling), version and I/O errors (issue 2, acceptance 5). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static vx_network *sample(void)
{
  vx_network *net;
  vx_tensor F = {1.0, 0.3, 0.0, 1.0};
  vxt_rng r = {5};
  size_t b;
  vx_network_create_hexagonal(&net, 3, 4, NULL);
  for (b = 0; b < vx_network_bond_count(net); b++)
    vx_network_set_tension(net, b, 0.12 + 0.03 * vxt_normal(&r));
  vx_network_set_cell_mechanics(net, 2, 1.3, 0.9, 0.05);
  vx_network_deform(net, &F);
  {
    vx_solver *s;
    vx_solver_create(&s, NULL);
    vx_solver_relax(s, net, NULL);
    vx_solver_destroy(s);
  }
  return net;
}

/* The line after the first line that starts with `header` ("\nbonds ":
 * the first bond of a network file) into line (at most cap - 1 characters).
 * Returns 0 when there is no such line. */
static int first_line_of(const char *buf, const char *header, char *line, size_t cap)
{
  const char *p = strstr(buf, header), *nl;
  size_t k = 0;
  if (p) p = strchr(p + 1, '\n');
  if (!p) return 0;
  p++;
  nl = strchr(p, '\n');
  while ((nl ? p + k < nl : p[k] != 0) && k < cap - 1) {
    line[k] = p[k];
    k++;
  }
  line[k] = 0;
  return 1;
}

/* Replace the first occurrence of `from` by `to` in a copy of buf. */
static char *edit(const char *buf, const char *from, const char *to)
{
  const char *p = strstr(buf, from);
  size_t n = strlen(buf), a, lf = strlen(from), lt = strlen(to);
  char *o;
  if (!p) return NULL;
  a = (size_t)(p - buf);
  o = malloc(n - lf + lt + 1);
  memcpy(o, buf, a);
  memcpy(o + a, to, lt);
  memcpy(o + a + lt, p + lf, n - a - lf + 1);
  return o;
}

static void expect_format(const char *buf, const char *what)
{
  vx_network *net = (vx_network *)1;
  vx_status st = vx_network_read_buffer(&net, buf, strlen(buf));
  VXT_CHECK(st == VX_ERR_FORMAT && net == NULL, "%s: status %s, message: %s", what,
            vx_status_string(st), vx_last_error());
}

/* The sample network written to io_sample.vxn and that file's text (the
 * caller frees both; net may be NULL). */
static char *sample_file(vx_network **net_out, size_t *n)
{
  vx_network *net = sample();
  char *buf;
  VXT_STATUS(vx_network_write(net, "io_sample.vxn"), VX_OK, "write");
  buf = vxt_slurp("io_sample.vxn", n);
  if (net_out) *net_out = net;
  else vx_network_destroy(net);
  return buf;
}

static void test_roundtrip(void)
{
  vx_network *net = sample(), *back;
  size_t i;
  VXT_STATUS(vx_network_write(net, "io_sample.vxn"), VX_OK, "write");
  VXT_STATUS(vx_network_read(&back, "io_sample.vxn"), VX_OK, "read back");
  {
    size_t nv = vx_network_vertex_count(net);
    double *a = malloc(2 * nv * sizeof(double)), *b = malloc(2 * nv * sizeof(double));
    vx_network_get_positions(net, a);
    vx_network_get_positions(back, b);
    VXT_CHECK(memcmp(a, b, 2 * nv * sizeof(double)) == 0, "positions round-trip bitwise (hex floats)");
    VXT_CHECK(vx_network_energy(net) == vx_network_energy(back), "energy round-trips bitwise");
    for (i = 0; i < vx_network_bond_count(net); i++)
      if (vx_network_tension(net, i) != vx_network_tension(back, i)) break;
    VXT_CHECK(i == vx_network_bond_count(net), "tensions round-trip bitwise");
    {
      double K, A0, G;
      vx_network_cell_mechanics(back, 2, &K, &A0, &G);
      VXT_CHECK(K == 1.3 && A0 == 0.9 && G == 0.05, "per-cell parameters round-trip");
    }
    free(a);
    free(b);
  }
  vx_network_destroy(back);

  remove("io_sample.vxn");
  vx_network_destroy(net);
}

static void test_truncations(void)
{
  vx_network *back;
  size_t n, i, accepted = 0, rejected = 0;
  char *buf = sample_file(NULL, &n);
  vx_status st;
  /* every truncation is rejected with VX_ERR_FORMAT (never a crash),
   * except the one that only drops the final newline after "end" */
  for (i = 0; i < n; i++) {
    back = NULL;
    st = vx_network_read_buffer(&back, buf, i);
    if (st == VX_OK) {
      accepted += (i == n - 1) ? 0 : 1;
      vx_network_destroy(back);
    } else if (st == VX_ERR_FORMAT) rejected++;
  }
  VXT_CHECK(accepted == 0 && rejected == n - 1,
            "all %zu truncations before the final newline rejected as VX_ERR_FORMAT (%zu "
            "rejected, %zu wrongly accepted)",
            n - 1, rejected, accepted);
  free(buf);
  remove("io_sample.vxn");
}

static void test_corruptions(void)
{
  vx_network *back;
  size_t n, i;
  char *buf = sample_file(NULL, &n);
  vx_status st;
  /* single-byte corruption at every position: no crash, never a wrong
   * status; a corruption that keeps the file valid (e.g. a digit in a
   * comment) may be accepted */
  {
    size_t bad = 0;
    char *c = malloc(n + 1);
    static const char junk[] = "x-9.#\n\0 ";
    for (i = 0; i < n; i++) {
      memcpy(c, buf, n + 1);
      c[i] = junk[i % 8];
      back = NULL;
      st = vx_network_read_buffer(&back, c, n);
      if (st != VX_OK && st != VX_ERR_FORMAT && st != VX_ERR_VERSION) bad++;
      if (st == VX_OK) {
        if (vx_network_check(back) != VX_OK) bad++;
        vx_network_destroy(back);
      } else if (back != NULL) bad++;
    }
    VXT_CHECK(bad == 0, "single-byte corruptions at %zu positions: only OK/FORMAT/VERSION, "
                        "accepted ones valid (%zu bad)", n, bad);
    free(c);
  }
  free(buf);
  remove("io_sample.vxn");
}

static void test_targeted(void)
{
  vx_network *back;
  size_t n;
  char *buf = sample_file(NULL, &n);
  /* targeted corruptions */
  {
    char *e;
    e = edit(buf, "libvertex-network 1", "libvertex-network 7");
    back = NULL;
    VXT_STATUS(vx_network_read_buffer(&back, e, strlen(e)), VX_ERR_VERSION, "future version");
    free(e);
    static const struct {
      const char *from, *to, *what;
    } bad[] = {
        {"vertices 24", "vertices 99999999", "vertex count larger than the file"},
        {"bonds 36", "bonds 35", "bond count one short"},
        {"cells 12", "cells 11", "cell count one short"},
        {"mechanics 0x1p+0", "mechanics nan", "NaN parameter"},
        {"mechanics 0x1p+0", "mechanics -0x1p+0", "negative K"},
        {"\nbonds 36\n0 ", "\nbonds 36\n77 ", "vertex index out of range"},
        {"\nend", "\nen", "missing end"},
    };
    size_t k;
    for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
      e = edit(buf, bad[k].from, bad[k].to);
      expect_format(e, bad[k].what);
      free(e);
    }
    expect_format("", "empty input");
    expect_format("libvertex-network", "no version");
    expect_format("hello world", "not a network file");
  }
  /* a wrong image shift on one bond breaks the closure of its two cells
   * (for consistent shifts the tiling sum_a A_a = det h holds identically,
   * so closure and orientation are what a corrupted file violates) */
  {
    char *e = NULL, line[256];
    if (first_line_of(buf, "\nbonds ", line, sizeof line)) {
      int m, nn, kx, ky;
      char t[64];
      if (sscanf(line, "%d %d %d %d %63s", &m, &nn, &kx, &ky, t) == 5) {
        char repl[256];
        snprintf(repl, sizeof repl, "%d %d %d %d %s", m, nn, kx + 1, ky, t);
        e = edit(buf, line, repl);
      }
    }
    VXT_CHECK(e != NULL, "built a file with one corrupted image shift");
    if (e) {
      expect_format(e, "corrupted image shift");
      VXT_CHECK(strstr(vx_last_error(), "does not close") != NULL ||
                    strstr(vx_last_error(), "area") != NULL,
                "message names the broken cell: %s", vx_last_error());
      free(e);
    }
  }
  /* orientation: listing a cell's edges clockwise (reverse order, flipped
   * signs) makes its area negative */
  {
    char *e = NULL, line[512];
    if (first_line_of(buf, "\ncells ", line, sizeof line)) {
      long id, ns, ed[16];
      char K[64], A0[64], G[64];
      if (sscanf(line, "%ld %63s %63s %63s %ld %ld %ld %ld %ld %ld %ld", &id, K, A0, G, &ns, &ed[0],
                 &ed[1], &ed[2], &ed[3], &ed[4], &ed[5]) == 11 && ns == 6) {
        char repl[512];
        snprintf(repl, sizeof repl, "%ld %s %s %s 6 %ld %ld %ld %ld %ld %ld", id, K, A0, G, -ed[5],
                 -ed[4], -ed[3], -ed[2], -ed[1], -ed[0]);
        e = edit(buf, line, repl);
      }
    }
    VXT_CHECK(e != NULL, "built a file with one clockwise cell");
    if (e) {
      expect_format(e, "clockwise cell");
      free(e);
    }
  }
  free(buf);
  remove("io_sample.vxn");
}

static void test_io_errors(void)
{
  vx_network *net, *back;
  size_t n;
  free(sample_file(&net, &n));
  /* I/O errors */
  back = (vx_network *)1;
  VXT_STATUS(vx_network_read(&back, "/nonexistent/dir/x.vxn"), VX_ERR_IO, "missing file");
  VXT_CHECK(back == NULL, "out NULL after failed read");
  VXT_STATUS(vx_network_write(net, "/nonexistent/dir/x.vxn"), VX_ERR_IO, "unwritable directory");
  VXT_STATUS(vx_network_write(NULL, "x"), VX_ERR_INVALID_ARG, "NULL network");
  VXT_STATUS(vx_network_read(&back, NULL), VX_ERR_INVALID_ARG, "NULL path");
  /* a refused write leaves the previous file intact, and no temporary
   * file behind (the write goes to a temporary file renamed at the end) */
  {
    size_t n2;
    char *before = vxt_slurp("io_sample.vxn", &n), *after;
    FILE *f;
    VXT_STATUS(vx_network_write(net, "io_sample.vxn/inside"), VX_ERR_IO,
               "write below a regular file fails");
    after = vxt_slurp("io_sample.vxn", &n2);
    VXT_CHECK(after && n == n2 && memcmp(before, after, n) == 0, "previous file intact");
    VXT_STATUS(vx_network_write(net, "io_sample.vxn"), VX_OK, "rewrite in place");
    f = popen("ls io_sample.vxn.tmp.* 2>/dev/null | wc -l", "r");
    if (f) {
      int left = -1;
      if (fscanf(f, "%d", &left) != 1) left = -1;
      pclose(f);
      VXT_CHECK(left == 0, "no temporary files left behind (%d)", left);
    }
    free(before);
    free(after);
  }
  remove("io_sample.vxn");
  vx_network_destroy(net);
}

static const vxt_case cases[] = {
    VXT_CASE(test_roundtrip), VXT_CASE(test_truncations), VXT_CASE(test_corruptions),
    VXT_CASE(test_targeted),  VXT_CASE(test_io_errors),
};

int main(int argc, char **argv)
{
  return vxt_main(argc, argv, "io", cases, VXT_NCASES(cases));
}
