#include <stdio.h>
#include <vertex.h>

int main(void)
{
  /* 4 cells traced from an image, say: 8 vertices (x, y) in a periodic
   * 2 x 3 box; each cell lists its vertices counter-clockwise. Vertices on
   * the box edge are listed once: the library matches them across it. */
  static const double xy[] = {0, 0.5, 0.5, 0, 1, 0.5, 1.5, 0, 0, 1.5, 0.5, 2, 1, 1.5, 1.5, 2};
  static const size_t start[] = {0, 6, 12, 18, 24}; /* cell c: cells[start[c] .. start[c+1]-1] */
  static const size_t cells[] = {5, 4, 0, 1, 2, 6, 7, 6, 2, 3, 0, 4,
                                 2, 1, 5, 6, 7, 3, 0, 3, 7, 4, 5, 1};
  const vx_tensor box = {2, 0, 0, 3}; /* h: xx = Lx, xy = skew, yx = 0, yy = Ly */
  vx_network *net = NULL;
  vx_solver *solver = NULL;
  vx_relax_stats stats = {.struct_size = sizeof(vx_relax_stats)};
  vx_status st;
  double shape;
  int rc = 1;

  /* polygons in: bonds, image shifts and neighbours are derived and checked */
  st = vx_network_create_polygons(&net, 8, xy, 4, start, cells, &box, NULL);
  if (st == VX_OK) st = vx_solver_create(&solver, NULL); /* Newton, max force < 1e-10 */
  if (st == VX_OK) st = vx_solver_relax(solver, net, &stats);
  if (st == VX_OK) st = vx_network_mean_shape(net, NULL, NULL, &shape, NULL);
  /* VTK out: open tissue.vtp in ParaView (cells colored by shape_index, ...) */
  if (st == VX_OK) st = vx_network_write_vtk(net, "tissue.vtp");
  if (st != VX_OK) {
    fprintf(stderr, "%s: %s\n", vx_status_string(st), vx_last_error());
  } else {
    printf("libvertex %s\n", vx_version());
    printf("cells %zu bonds %zu mean_shape_index %.6f\n", vx_network_cell_count(net),
           vx_network_bond_count(net), shape);
    printf("energy %.12f\nmax_force %.3e\n", stats.energy, stats.max_force);
    rc = stats.max_force < 1e-8 ? 0 : 1;
  }
  vx_solver_destroy(solver);
  vx_network_destroy(net);
  return rc;
}
