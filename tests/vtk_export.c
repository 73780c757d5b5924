/* Writes the VTK files that tests/test_vtk.py reads back with a real
 * reader (issue 20, acceptance 3), and next to each the values of the
 * library's own accessors (%.17g, exact on reading back):
 *   DIR/run30.vtp, run30_ref.tsv   a 30x30 network after a sheared
 *                                  protocol run (T1s, skew, cells across
 *                                  the box), every field
 *   DIR/area30.vtp                 the same with VX_VTK_AREA only
 *   DIR/series.pvd, series_*.vtp,  a 10x10 protocol run with the series as
 *   series_ref.tsv, series_last_ref.tsv   its observer (a frame every 5 steps)
 * usage: vtk_export DIR */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vertex.h"

static int fail(const char *what, vx_status st)
{
  fprintf(stderr, "vtk_export: %s: %s: %s\n", what, vx_status_string(st), vx_last_error());
  return 1;
}

static int write_ref(const vx_network *net, const char *path)
{
  FILE *f = fopen(path, "w");
  size_t c, b, k;
  vx_tensor h;
  if (!f) return 1;
  vx_network_box_matrix(net, &h);
  fprintf(f, "box %.17g %.17g %.17g %.17g\n", h.xx, h.xy, h.yx, h.yy);
  for (c = 0; c < vx_network_cell_count(net); c++) {
    vx_nematic q;
    size_t n = vx_network_cell_sides(net, c), *v = malloc(n * sizeof(size_t));
    vx_network_cell_elongation(net, c, &q);
    fprintf(f, "cell %zu %ld %.17g %.17g %.17g %.17g %.17g %.17g %.17g %zu", c,
            vx_network_cell_id(net, c), vx_network_cell_area(net, c),
            vx_network_cell_perimeter(net, c), vx_network_cell_shape_index(net, c), q.xx, q.xy,
            hypot(q.xx, q.xy), 0.5 * atan2(q.xy, q.xx), n);
    vx_network_cell_polygon(net, c, n, v, NULL);
    for (k = 0; k < n; k++) fprintf(f, " %ld", vx_network_vertex_id(net, v[k]));
    fprintf(f, "\n");
    free(v);
  }
  for (b = 0; b < vx_network_bond_count(net); b++)
    fprintf(f, "bond %zu %.17g %.17g\n", b, vx_network_tension(net, b),
            vx_network_bond(net, b, NULL, NULL, NULL));
  return fclose(f) != 0;
}

/* The series observer, plus a record of what each frame should hold. */
typedef struct {
  vx_vtk_series *series;
  FILE *ref;
} tee;

static vx_status tee_observer(void *ctx, const vx_network *net, vx_phase phase,
                              const vx_observables *obs)
{
  tee *t = ctx;
  size_t before = vx_vtk_series_frame_count(t->series);
  vx_status st = vx_vtk_series_observer(t->series, net, phase, obs);
  if (st == VX_OK && vx_vtk_series_frame_count(t->series) > before)
    fprintf(t->ref, "frame %zu %.17g %ld %.17g %.17g\n", before, obs->time, obs->step,
            obs->mean_shape_index, obs->mean_area);
  return st;
}

int main(int argc, char **argv)
{
  vx_network *net = NULL;
  vx_protocol *p = NULL;
  vx_protocol_options o;
  vx_vtk_series_options so;
  vx_status st;
  char path[4096];
  tee t;
  if (argc != 2) {
    fprintf(stderr, "usage: vtk_export DIR\n");
    return 2;
  }
  /* 30x30 after 1 tau of simple shear: T1s, a skewed box, cells across it */
  if ((st = vx_network_create_hexagonal(&net, 30, 30, NULL)) != VX_OK) return fail("create", st);
  vx_protocol_options_init(&o);
  o.seed = 3;
  if ((st = vx_protocol_create(&p, net, &o)) != VX_OK) return fail("protocol", st);
  vx_protocol_set_box(p, VX_BOX_SIMPLE_SHEAR, 0.2);
  if ((st = vx_protocol_advance(p, 1.0)) != VX_OK) return fail("advance", st);
  vx_protocol_destroy(p);
  snprintf(path, sizeof path, "%s/run30.vtp", argv[1]);
  if ((st = vx_network_write_vtk(net, path)) != VX_OK) return fail("write_vtk", st);
  snprintf(path, sizeof path, "%s/area30.vtp", argv[1]);
  if ((st = vx_network_write_vtk_fields(net, path, VX_VTK_AREA)) != VX_OK)
    return fail("write_vtk_fields", st);
  snprintf(path, sizeof path, "%s/run30_ref.tsv", argv[1]);
  if (write_ref(net, path)) return fail("reference file", VX_ERR_IO);
  vx_network_destroy(net);

  /* 10x10 protocol run with the series as its observer */
  if ((st = vx_network_create_hexagonal(&net, 10, 10, NULL)) != VX_OK) return fail("create", st);
  if ((st = vx_protocol_create(&p, net, &o)) != VX_OK) return fail("protocol", st);
  vx_vtk_series_options_init(&so);
  so.interval = 5;
  snprintf(path, sizeof path, "%s/series", argv[1]);
  if ((st = vx_vtk_series_create(&t.series, path, &so)) != VX_OK) return fail("series", st);
  snprintf(path, sizeof path, "%s/series_ref.tsv", argv[1]);
  t.ref = fopen(path, "w");
  if (!t.ref) return fail("series reference", VX_ERR_IO);
  vx_protocol_set_observer(p, tee_observer, &t);
  vx_protocol_set_box(p, VX_BOX_PURE_SHEAR, 0.5);
  if ((st = vx_protocol_advance(p, 0.5)) != VX_OK) return fail("advance", st);
  fclose(t.ref);
  printf("vtk_export: %zu frames in %s/series.pvd\n", vx_vtk_series_frame_count(t.series),
         argv[1]);
  vx_protocol_destroy(p);
  vx_vtk_series_destroy(t.series);
  snprintf(path, sizeof path, "%s/series_last_ref.tsv", argv[1]);
  if (write_ref(net, path)) return fail("reference file", VX_ERR_IO);
  vx_network_destroy(net);
  return 0;
}
