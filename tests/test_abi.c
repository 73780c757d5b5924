/* The ABI rules of options and results (docs/api-stability.md, "Options
 * and results"): no options struct nested by value, results written only
 * as far as the caller's struct_size covers, sizes of no layout refused
 * with nothing written, and the layout rule itself on a struct with two
 * layouts, as a program compiled with the older, smaller one sees it. */
#include <stddef.h>
#include <string.h>

#include "internal.h"
#include "testutil.h"
#include "vertex/protocol.h"
#include "vertex/solver.h"
#include "vertex/triangulation.h"

#define GUARD 0x5a

static int all_guard(const unsigned char *b, size_t n)
{
  size_t i;
  for (i = 0; i < n; i++)
    if (b[i] != GUARD) return 0;
  return 1;
}

/* A result struct of two layouts: 1 ends after `a`, 2 appends `b` (what
 * a release that appends a field does). A caller compiled with layout 1
 * passes its own smaller struct. */
typedef struct {
  size_t struct_size;
  double a;
} rec_v1;
typedef struct {
  size_t struct_size;
  double a;
  double b;
} rec_v2;
static const size_t rec_layouts[] = {sizeof(rec_v1), sizeof(rec_v2)};

static void test_layout_rule(void)
{
  rec_v2 src = {sizeof(rec_v2), 1.5, 2.5};
  struct {
    rec_v1 r;
    unsigned char after[32];
  } old;
  rec_v2 cur, big[2];
  /* the older caller: its fields written, nothing beyond its size */
  memset(&old, GUARD, sizeof old);
  old.r.struct_size = sizeof old.r;
  VXT_STATUS(vx__result_out("t", "rec", &old.r, &src, rec_layouts, 2), VX_OK, "layout 1 caller");
  VXT_CHECK(old.r.a == 1.5 && old.r.struct_size == sizeof(rec_v1) &&
                all_guard(old.after, sizeof old.after),
            "layout 1: a written (%g), struct_size kept, the %zu bytes after it untouched",
            old.r.a, sizeof old.after);
  VXT_CHECK(vx__layout_size(sizeof(rec_v1), rec_layouts, 2) == sizeof(rec_v1) &&
                vx__layout_size(sizeof(rec_v2), rec_layouts, 2) == sizeof(rec_v2),
            "each layout selects itself");
  /* the current caller: everything */
  memset(&cur, GUARD, sizeof cur);
  cur.struct_size = sizeof cur;
  VXT_STATUS(vx__result_out("t", "rec", &cur, &src, rec_layouts, 2), VX_OK, "layout 2 caller");
  VXT_CHECK(cur.a == 1.5 && cur.b == 2.5, "layout 2: a and b written");
  /* a caller compiled with newer headers: the fields this library knows,
   * the rest of its struct untouched */
  memset(big, GUARD, sizeof big);
  big[0].struct_size = sizeof big;
  VXT_STATUS(vx__result_out("t", "rec", &big[0], &src, rec_layouts, 2), VX_OK, "larger caller");
  VXT_CHECK(big[0].a == 1.5 && big[0].b == 2.5 && all_guard((unsigned char *)&big[1], sizeof big[1]),
            "larger struct_size: the known layout written, the tail untouched");
  /* sizes between layouts, or below the first: refused, nothing written */
  memset(&cur, GUARD, sizeof cur);
  cur.struct_size = sizeof(rec_v1) + 1;
  VXT_STATUS(vx__result_out("t", "rec", &cur, &src, rec_layouts, 2), VX_ERR_INVALID_ARG,
             "a size between layouts");
  VXT_CHECK(all_guard((unsigned char *)&cur + sizeof(size_t), sizeof cur - sizeof(size_t)),
            "refused: nothing written");
  cur.struct_size = 0;
  VXT_STATUS(vx__result_out("t", "rec", &cur, &src, rec_layouts, 2), VX_ERR_INVALID_ARG,
             "struct_size 0 (not set)");
  VXT_CHECK(strstr(vx_last_error(), "struct_size is 0") != NULL, "the message names it: %s",
            vx_last_error());
}

/* vx_relax_stats: the caller's struct_size decides what is written. */
static void test_relax_stats(void)
{
  vx_network *net = NULL;
  vx_solver *s = NULL;
  struct {
    vx_relax_stats st;
    unsigned char after[32];
  } r;
  VXT_STATUS(vx_network_create_hexagonal(&net, 4, 4, NULL), VX_OK, "network");
  VXT_STATUS(vx_solver_create(&s, NULL), VX_OK, "solver");
  if (!net || !s) goto done;
  memset(&r, GUARD, sizeof r);
  r.st.struct_size = 3;
  VXT_STATUS(vx_solver_relax(s, net, &r.st), VX_ERR_INVALID_ARG, "relax, struct_size 3");
  VXT_CHECK(r.st.struct_size == 3 &&
                all_guard((unsigned char *)&r.st + sizeof(size_t), sizeof r - sizeof(size_t)),
            "a size of no layout: nothing written");
  memset(&r, GUARD, sizeof r);
  r.st.struct_size = sizeof r.st;
  VXT_STATUS(vx_solver_relax(s, net, &r.st), VX_OK, "relax, current layout");
  /* the hexagonal ground state is balanced to the solver's tolerance */
  VXT_CHECK(r.st.max_force < 1e-10 && r.st.short_bond == -1 && r.st.struct_size == sizeof r.st &&
                all_guard(r.after, sizeof r.after),
            "statistics written (max force %.2e), nothing after the struct", r.st.max_force);
done:
  vx_solver_destroy(s);
  vx_network_destroy(net);
}

typedef struct {
  int calls, bad;
} obs_count;

static vx_status size_observer(void *ctx, const vx_network *net, vx_phase phase,
                               const vx_observables *o)
{
  obs_count *c = ctx;
  (void)net;
  (void)phase;
  c->calls++;
  if (o->struct_size != sizeof *o) c->bad++;
  return VX_OK;
}

/* vx_observables and the protocol options: sizes, and the nested options
 * as pointers (read at creation only, NULL = defaults). */
static void test_protocol_structs(void)
{
  vx_network *net = NULL;
  vx_protocol *p = NULL;
  vx_protocol_options o, g;
  vx_solver_options so, sg;
  vx_topology_options to;
  obs_count c = {0, 0};
  struct {
    vx_observables ob;
    unsigned char after[32];
  } r;
  VXT_STATUS(vx_network_create_hexagonal(&net, 4, 4, NULL), VX_OK, "network");
  if (!net) return;
  vx_protocol_options_init(&o);
  VXT_CHECK(o.topo == NULL && o.solver == NULL, "init: nested options NULL (the defaults)");
  vx_solver_options_init(&so);
  vx_topology_options_init(&to);
  so.max_pcg_iterations = 7;
  to.l_new = 0.025;
  o.solver = &so;
  o.topo = &to;
  VXT_STATUS(vx_protocol_create(&p, net, &o), VX_OK, "protocol with nested options");
  if (!p) goto done;
  /* borrowed only for the call: changing them later changes nothing */
  so.max_pcg_iterations = 99;
  to.l_new = 1;
  vx_protocol_options_init(&g);
  VXT_STATUS(vx_protocol_get_options(p, &g), VX_OK, "get_options");
  VXT_CHECK(g.solver && g.topo && g.solver != &so && g.topo != &to &&
                g.solver->max_pcg_iterations == 7 && g.topo->l_new == 0.025,
            "copies taken at creation (pcg %d, l_new %g)", g.solver ? g.solver->max_pcg_iterations : -1,
            g.topo ? g.topo->l_new : -1.0);
  VXT_STATUS(vx_protocol_set_tolerance(p, 1e-9), VX_OK, "set tolerance");
  VXT_CHECK(g.solver && g.solver->force_tolerance == 1e-9,
            "get_options' solver points at the protocol's copy (shows the setter)");
  vx_solver_options_init(&sg);
  sg.struct_size = 1;
  o.solver = &sg;
  {
    vx_protocol *q = NULL;
    VXT_STATUS(vx_protocol_create(&q, net, &o), VX_ERR_INVALID_ARG, "nested bad struct_size");
    VXT_CHECK(q == NULL, "nested bad struct_size: no protocol");
  }
  /* observables: only the caller's layout, refused sizes write nothing */
  memset(&r, GUARD, sizeof r);
  r.ob.struct_size = sizeof r.ob - 1;
  VXT_STATUS(vx_protocol_observables(p, &r.ob), VX_ERR_INVALID_ARG, "observables, bad size");
  VXT_CHECK(all_guard((unsigned char *)&r.ob + sizeof(size_t), sizeof r - sizeof(size_t)),
            "bad size: nothing written");
  memset(&r, GUARD, sizeof r);
  r.ob.struct_size = sizeof r.ob;
  VXT_STATUS(vx_protocol_observables(p, &r.ob), VX_OK, "observables");
  VXT_CHECK(r.ob.step == 0 && r.ob.time == 0 && r.ob.mean_area > 0 &&
                all_guard(r.after, sizeof r.after),
            "written (mean area %g), nothing after the struct", r.ob.mean_area);
  /* observers get the library's struct, with its size */
  VXT_STATUS(vx_protocol_add_observer(p, size_observer, &c, NULL), VX_OK, "observer");
  VXT_STATUS(vx_protocol_step(p), VX_OK, "a step");
  VXT_CHECK(c.calls > 0 && c.bad == 0, "%d notifications, each with struct_size %zu", c.calls,
            sizeof(vx_observables));
done:
  vx_protocol_destroy(p);
  vx_network_destroy(net);
}

/* vx_solver_get_options writes only a known layout. */
static void test_solver_get_options(void)
{
  vx_solver *s = NULL;
  vx_solver_options o;
  VXT_STATUS(vx_solver_create(&s, NULL), VX_OK, "solver");
  if (!s) return;
  memset(&o, GUARD, sizeof o);
  o.struct_size = 5;
  vx_solver_get_options(s, &o);
  VXT_CHECK(all_guard((unsigned char *)&o + sizeof(size_t), sizeof o - sizeof(size_t)),
            "struct_size 5: nothing written");
  vx_solver_options_init(&o);
  o.force_tolerance = 1;
  vx_solver_get_options(s, &o);
  VXT_CHECK(o.force_tolerance == 1e-10, "current layout: the solver's tolerance (%g)",
            o.force_tolerance);
  vx_solver_destroy(s);
}

/* The analyser's results: only a known layout, nothing for another size. */
static void test_analyser_results(void)
{
  vx_network *net = NULL;
  vx_analyser *a = NULL;
  struct {
    vx_shear_decomposition d;
    unsigned char after[32];
  } rd;
  struct {
    vx_analyser_stats s;
    unsigned char after[32];
  } rs;
  VXT_STATUS(vx_network_create_hexagonal(&net, 4, 4, NULL), VX_OK, "network");
  if (!net) return;
  VXT_STATUS(vx_analyser_create(&a, VX_TRIANGULATION_DUAL, net), VX_OK, "analyser");
  if (!a) goto done;
  memset(&rd, GUARD, sizeof rd);
  rd.d.struct_size = 7;
  VXT_STATUS(vx_analyser_cumulative(a, &rd.d), VX_ERR_INVALID_ARG, "cumulative, struct_size 7");
  VXT_CHECK(all_guard((unsigned char *)&rd.d + sizeof(size_t), sizeof rd - sizeof(size_t)),
            "cumulative, bad size: nothing written");
  rd.d.struct_size = sizeof rd.d;
  VXT_STATUS(vx_analyser_cumulative(a, &rd.d), VX_OK, "cumulative");
  /* nothing has happened since creation: every cumulative term is 0 */
  VXT_CHECK(rd.d.total.xx == 0 && rd.d.t1.xy == 0 && all_guard(rd.after, sizeof rd.after),
            "cumulative written (zero shear at creation), nothing after the struct");
  memset(&rs, GUARD, sizeof rs);
  rs.s.struct_size = sizeof rs.s + 1;
  VXT_STATUS(vx_analyser_statistics(a, &rs.s), VX_OK, "statistics, a larger (newer) size");
  VXT_CHECK(rs.s.triangles > 0 && rs.s.rollbacks == 0 && rs.s.struct_size == sizeof rs.s + 1 &&
                all_guard(rs.after, sizeof rs.after),
            "statistics: %zu triangles; the caller's struct_size and the tail untouched",
            rs.s.triangles);
done:
  vx_analyser_destroy(a);
  vx_network_destroy(net);
}

static const vxt_case cases[] = {
    VXT_CASE(test_layout_rule),
    VXT_CASE(test_relax_stats),
    VXT_CASE(test_protocol_structs),
    VXT_CASE(test_solver_get_options),
    VXT_CASE(test_analyser_results),
};

int main(int argc, char **argv)
{
  return vxt_main(argc, argv, "abi", cases, VXT_NCASES(cases));
}
