/* Fuzz target: random sequences of API calls on a small network (4 x 4
 * hexagons): deform, set tension, move a vertex, relax, forced T1, set a
 * bond length, divide, extrude, vx_topology_apply, network save/load and a
 * protocol create/step/save/load. The input bytes choose the operations and
 * their arguments (a byte stream; exhausted input reads as zeros).
 * Properties checked:
 * - an operation documented as "on failure the network is unchanged"
 *   leaves positions, tensions, counts and cell sides bitwise unchanged
 *   when it fails;
 * - starting from a network that passes vx_network_check(), an operation
 *   that succeeds leaves one that passes it (vertex moves excepted: they
 *   may invalidate the network on purpose, and the later operations must
 *   then fail cleanly rather than crash);
 * - a network written and read back is bitwise the same, and a protocol
 *   saved, loaded and saved again gives the same file. */
#include "fuzz.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vertex/protocol.h"
#include "vertex/topology.h"

#define MAX_OPS 24
#define MAX_CELLS 40

typedef struct {
  const uint8_t *p, *end;
} bytes;

static unsigned next(bytes *b) { return b->p < b->end ? *b->p++ : 0u; }

/* A snapshot to compare a network against after a failed operation. */
typedef struct {
  size_t nv, nb, nc;
  double *xy, *t;
  size_t *sides;
} snap;

static void snap_take(snap *s, const vx_network *net)
{
  size_t i;
  s->nv = vx_network_vertex_count(net);
  s->nb = vx_network_bond_count(net);
  s->nc = vx_network_cell_count(net);
  s->xy = malloc((2 * s->nv + 1) * sizeof(double));
  s->t = malloc((s->nb + 1) * sizeof(double));
  s->sides = malloc((s->nc + 1) * sizeof(size_t));
  if (!s->xy || !s->t || !s->sides) vxf_fail("test harness out of memory");
  vx_network_get_positions(net, s->xy);
  for (i = 0; i < s->nb; i++) s->t[i] = vx_network_tension(net, i);
  for (i = 0; i < s->nc; i++) s->sides[i] = vx_network_cell_sides(net, i);
}

static int snap_same(const snap *s, const vx_network *net)
{
  snap now;
  int same;
  size_t i;
  snap_take(&now, net);
  same = now.nv == s->nv && now.nb == s->nb && now.nc == s->nc &&
         memcmp(now.xy, s->xy, 2 * s->nv * sizeof(double)) == 0;
  for (i = 0; same && i < s->nb; i++)
    same = memcmp(&now.t[i], &s->t[i], sizeof(double)) == 0;
  for (i = 0; same && i < s->nc; i++) same = now.sides[i] == s->sides[i];
  free(now.xy);
  free(now.t);
  free(now.sides);
  return same;
}

static void snap_free(snap *s)
{
  free(s->xy);
  free(s->t);
  free(s->sides);
}

/* uniform deviates for vx_topology_apply, from the input bytes */
static double byte_uniform(void *ctx) { return next(ctx) / 256.0; }

static vx_network *save_load(vx_network *net)
{
  char path[512];
  vx_network *back = NULL;
  snap s;
  vx_status st;
  vxf_temp_path(path, sizeof path, "ops", "net");
  st = vx_network_write(net, path);
  if (st != VX_OK) {
    if (st != VX_ERR_TOPOLOGY && st != VX_ERR_NUMERIC)
      vxf_fail("vx_network_write: unexpected status %d: %s", (int)st, vx_last_error());
    return net;
  }
  if ((st = vx_network_read(&back, path)) != VX_OK)
    vxf_fail("written network does not read back: %s", vx_last_error());
  remove(path);
  snap_take(&s, net);
  if (!snap_same(&s, back)) vxf_fail("network read back differs from the one written");
  snap_free(&s);
  vx_network_destroy(net);
  return back;
}

static void protocol_round(vx_network *net, bytes *b, int valid)
{
  char p1[512], p2[512];
  vx_protocol_options o;
  vx_solver_options so;
  vx_protocol *p = NULL, *q = NULL;
  vx_network *qn = NULL;
  vx_status st;
  unsigned k, steps = 1 + next(b) % 3;
  vx_protocol_options_init(&o);
  o.seed = next(b);
  o.delta_lambda = VX_TABLE1_DELTA_LAMBDA;
  vx_solver_options_init(&so);
  so.force_tolerance = 1e-9;
  o.solver = &so;
  st = vx_protocol_create(&p, net, &o);
  if (st != VX_OK) {
    if (valid && st != VX_ERR_NOMEM) vxf_fail("protocol on a valid network: %s", vx_last_error());
    return;
  }
  for (k = 0; k < steps && st == VX_OK; k++) st = vx_protocol_step(p);
  if (st == VX_OK && vx_network_check(net) != VX_OK)
    vxf_fail("protocol step broke the network: %s", vx_last_error());
  vxf_temp_path(p1, sizeof p1, "ops1", "ckpt");
  vxf_temp_path(p2, sizeof p2, "ops2", "ckpt");
  if (st == VX_OK && vx_protocol_save(p, p1) == VX_OK) {
    unsigned char *d1, *d2;
    size_t n1, n2;
    if ((st = vx_protocol_load(&q, &qn, p1)) != VX_OK)
      vxf_fail("saved checkpoint does not load: %s", vx_last_error());
    if ((st = vx_protocol_save(q, p2)) != VX_OK)
      vxf_fail("loaded checkpoint does not save: %s", vx_last_error());
    d1 = vxf_read_file(p1, &n1);
    d2 = vxf_read_file(p2, &n2);
    if (!d1 || !d2 || n1 != n2 || memcmp(d1, d2, n1) != 0)
      vxf_fail("checkpoint save/load/save is not the identity");
    free(d1);
    free(d2);
    remove(p1);
    remove(p2);
    vx_protocol_destroy(q);
    vx_network_destroy(qn);
  }
  vx_protocol_destroy(p);
}


int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  bytes b = {data, data + size};
  vx_network *net = NULL;
  vx_solver *solver = NULL;
  vx_solver_options so;
  int op, valid = 1, any_ok = 0;
  if (vx_network_create_hexagonal(&net, 4, 4, NULL) != VX_OK)
    vxf_fail("create: %s", vx_last_error());
  vx_solver_options_init(&so);
  so.force_tolerance = 1e-9;
  so.max_iterations = 60;
  if (vx_solver_create(&solver, &so) != VX_OK) vxf_fail("solver: %s", vx_last_error());
  for (op = 0; op < MAX_OPS && b.p < b.end; op++) {
    unsigned code = next(&b) % 11;
    size_t nb = vx_network_bond_count(net), nc = vx_network_cell_count(net);
    size_t nv = vx_network_vertex_count(net);
    int unchanged_on_failure = 1, keeps_valid = 1;
    vx_status st = VX_OK;
    snap s;
    snap_take(&s, net);
    switch (code) {
    case 0: {
      vx_tensor F;
      F.xx = 1 + ((double)next(&b) - 128) / 1024;
      F.xy = ((double)next(&b) - 128) / 1024;
      F.yx = ((double)next(&b) - 128) / 1024;
      F.yy = 1 + ((double)next(&b) - 128) / 1024;
      st = vx_network_deform(net, &F);
      break;
    }
    case 1:
      st = vx_network_set_tension(net, next(&b) % (nb ? nb : 1), ((double)next(&b) - 64) / 256);
      break;
    case 2: {
      double *xy = malloc((2 * nv + 1) * sizeof(double));
      size_t v = next(&b) % (nv ? nv : 1);
      if (!xy) vxf_fail("harness out of memory");
      vx_network_get_positions(net, xy);
      if (nv) {
        xy[2 * v] += ((double)next(&b) - 128) / 256;
        xy[2 * v + 1] += ((double)next(&b) - 128) / 256;
      }
      st = vx_network_set_positions(net, xy);
      free(xy);
      keeps_valid = 0;
      break;
    }
    case 3: {
      vx_relax_stats rs = {.struct_size = sizeof(vx_relax_stats)};
      st = vx_solver_relax(solver, net, &rs);
      unchanged_on_failure = 0;
      if (st != VX_OK) keeps_valid = 0;
      break;
    }
    case 4: {
      size_t bond = next(&b) % (nb ? nb : 1);
      int turn = next(&b) & 1 ? 1 : -1;
      st = vx_network_t1(net, bond, turn, next(&b) / 512.0, 0.0);
      break;
    }
    case 5:
      st = vx_network_set_bond_length(net, next(&b) % (nb ? nb : 1), next(&b) / 256.0);
      break;
    case 6:
      if (nc >= MAX_CELLS) break;
      st = vx_network_divide(net, next(&b) % (nc ? nc : 1), next(&b) * (6.283185307179586 / 256),
                             0.12, 0.0);
      break;
    case 7:
      st = vx_network_extrude(net, next(&b) % (nc ? nc : 1), 0.0, NULL);
      /* an extrusion leaves a high-order vertex: still a valid network */
      break;
    case 8: {
      vx_topology_options to;
      vx_event_counts counts;
      int changed;
      vx_topology_options_init(&to);
      to.constant_cell_number = next(&b) & 1;
      to.a_min = next(&b) / 512.0;
      memset(&counts, 0, sizeof counts);
      st = vx_topology_apply(net, &to, byte_uniform, &b, 0.0, &counts, &changed);
      break;
    }
    case 9:
      net = save_load(net);
      break;
    default:
      protocol_round(net, &b, valid);
      /* a protocol step relaxes: the network moved, whatever the outcome */
      unchanged_on_failure = 0;
      keeps_valid = valid && vx_network_check(net) == VX_OK;
      break;
    }
    if (st == VX_OK) any_ok = 1;
    if (st != VX_OK) {
      if (vx_last_error()[0] == 0) vxf_fail("op %u failed (%d) without a message", code, (int)st);
      if (unchanged_on_failure && !snap_same(&s, net))
        vxf_fail("op %u failed (%s: %s) but changed the network", code, vx_status_string(st),
                 vx_last_error());
    } else if (valid && keeps_valid && vx_network_check(net) != VX_OK) {
      vxf_fail("op %u succeeded on a valid network but broke it: %s", code, vx_last_error());
    }
    valid = vx_network_check(net) == VX_OK;
    snap_free(&s);
  }
  if (any_ok) vxf_accept();
  vx_solver_destroy(solver);
  vx_network_destroy(net);
  return 0;
}
