#include <stdio.h>
#include <vertex.h>

static int failed(vx_status st, const char *what)
{
  if (st != VX_OK)
    fprintf(stderr, "%s: %s: %s\n", what, vx_status_string(st), vx_last_error());
  return st != VX_OK;
}

int main(void)
{
  vx_network *net = NULL;
  vx_solver *solver = NULL;
  vx_solver_options opts;
  vx_relax_stats stats = {.struct_size = sizeof(vx_relax_stats)};
  vx_tensor sigma;
  size_t b;
  int rc = 1;

  /* 6 x 6 regular hexagons at the ground state of the Table I parameters */
  if (failed(vx_network_create_hexagonal(&net, 6, 6, NULL), "create")) return 1;
  /* perturb every fifth line tension by +-10 % */
  for (b = 0; b < vx_network_bond_count(net); b += 5)
    if (failed(vx_network_set_tension(net, b, vx_network_tension(net, b) * (b % 2 ? 1.1 : 0.9)),
               "set tension"))
      goto done;
  vx_solver_options_init(&opts); /* Newton + CHOLMOD, max force < 1e-10 */
  if (failed(vx_solver_create(&solver, &opts), "create solver")) goto done;
  if (failed(vx_solver_relax(solver, net, &stats), "relax")) goto done;
  if (failed(vx_network_stress(net, &sigma), "stress")) goto done;
  printf("libvertex %s\n", vx_version());
  printf("energy %.12f\nmax_force %.3e\niterations %d\n", stats.energy, stats.max_force,
         stats.iterations);
  printf("stress %.10f %.10f %.10f %.10f\n", sigma.xx, sigma.xy, sigma.yx, sigma.yy);
  rc = stats.max_force < 1e-8 ? 0 : 1;
done:
  vx_solver_destroy(solver);
  vx_network_destroy(net);
  return rc;
}
