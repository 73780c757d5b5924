/* Writes the seed corpus of the fuzz targets into the directories given:
 *   make_seeds NETWORK_DIR CHECKPOINT_DIR OPS_DIR
 * Network files of a few sizes and topologies (regular, after a division
 * and a T1, after sheared protocol steps with events), checkpoints of
 * protocols in each box mode, and operation sequences that exercise every
 * operation of fuzz_ops.c. Deterministic: the same build writes the same
 * files. The committed corpus was made with it (and then extended by the
 * fuzzer and regression inputs). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vertex/protocol.h"
#include "vertex/topology.h"

static int ok(vx_status st, const char *what)
{
  if (st == VX_OK) return 1;
  fprintf(stderr, "make_seeds: %s: %s\n", what, vx_last_error());
  return 0;
}

static int write_net(const char *dir, const char *name, const vx_network *net)
{
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  return ok(vx_network_write(net, path), path);
}

static int checkpoint(const char *dir, const char *name, int nx, int ny, vx_box_mode mode,
                      double rate, double dl, int steps, unsigned long seed)
{
  char path[1024];
  vx_network *net = NULL;
  vx_protocol *p = NULL;
  vx_protocol_options o;
  int k, good;
  vx_protocol_options_init(&o);
  o.delta_lambda = dl;
  o.seed = seed;
  good = ok(vx_network_create_hexagonal(&net, nx, ny, NULL), "create") &&
         ok(vx_protocol_create(&p, net, &o), "protocol") &&
         ok(vx_protocol_set_box(p, mode, rate), "set_box");
  for (k = 0; good && k < steps; k++) good = ok(vx_protocol_step(p), "step");
  snprintf(path, sizeof path, "%s/%s", dir, name);
  if (good) good = ok(vx_protocol_save(p, path), path);
  vx_protocol_destroy(p);
  vx_network_destroy(net);
  return good;
}

static int write_bytes(const char *dir, const char *name, const unsigned char *b, size_t n)
{
  char path[1024];
  FILE *f;
  snprintf(path, sizeof path, "%s/%s", dir, name);
  f = fopen(path, "wb");
  if (!f || fwrite(b, 1, n, f) != n) {
    fprintf(stderr, "make_seeds: cannot write %s\n", path);
    if (f) fclose(f);
    return 0;
  }
  return fclose(f) == 0;
}

int main(int argc, char **argv)
{
  vx_network *net = NULL;
  vx_solver *s = NULL;
  int good = 1;
  if (argc != 4) {
    fprintf(stderr, "usage: make_seeds NETWORK_DIR CHECKPOINT_DIR OPS_DIR\n");
    return 2;
  }
  /* networks */
  good = good && ok(vx_network_create_hexagonal(&net, 2, 2, NULL), "2x2") &&
         write_net(argv[1], "hex2x2.txt", net);
  vx_network_destroy(net);
  net = NULL;
  good = good && ok(vx_network_create_hexagonal(&net, 4, 4, NULL), "4x4") &&
         write_net(argv[1], "hex4x4.txt", net) &&
         ok(vx_network_divide(net, 5, 0.3, 0.12, 0.0), "divide") &&
         ok(vx_network_t1(net, 7, 1, 0.05, 0.0), "t1") &&
         ok(vx_solver_create(&s, NULL), "solver") && ok(vx_solver_relax(s, net, NULL), "relax") &&
         write_net(argv[1], "hex4x4_divided_t1.txt", net);
  vx_solver_destroy(s);
  vx_network_destroy(net);
  net = NULL;
  if (good) {
    vx_mechanics m;
    vx_tensor F = {1.1, 0.2, 0.0, 1.0 / 1.1};
    vx_mechanics_init(&m);
    m.Sigma_a = 0.04;
    m.psi = 0.5;
    good = ok(vx_network_create_hexagonal(&net, 3, 2, &m), "3x2 active") &&
           ok(vx_network_deform(net, &F), "deform") &&
           write_net(argv[1], "hex3x2_active_sheared.txt", net);
    vx_network_destroy(net);
  }
  /* checkpoints */
  good = good && checkpoint(argv[2], "fixed4x4.ckpt", 4, 4, VX_BOX_FIXED, 0, 0.06, 3, 1);
  good = good && checkpoint(argv[2], "pure4x4.ckpt", 4, 4, VX_BOX_PURE_SHEAR, 0.05, 0.06, 3, 2);
  good = good && checkpoint(argv[2], "simple2x2.ckpt", 2, 2, VX_BOX_SIMPLE_SHEAR, 0.1, 0.1, 5, 3);
  /* operation sequences (byte streams of fuzz_ops.c) */
  {
    static const unsigned char all[] = {0, 140, 120, 130, 128, 1, 7, 90, 3, 4, 7, 1, 20,
                                        3, 5, 9, 30, 6, 5, 40, 3, 7, 3, 3, 8, 1, 10,
                                        9, 10, 2, 9, 3, 2, 4, 130, 120, 3};
    static const unsigned char shear[] = {0, 128, 200, 128, 128, 3, 0, 128, 200, 128, 128, 3,
                                          10, 2, 5, 9, 8, 0, 0};
    static const unsigned char divide[] = {6, 0, 10, 6, 3, 50, 6, 8, 100, 3, 10, 1, 4, 9};
    static const unsigned char t1s[] = {4, 0, 1, 20, 4, 0, 0, 20, 4, 11, 1, 0, 3, 5, 11, 0, 3};
    good = good && write_bytes(argv[3], "all_ops.bin", all, sizeof all) &&
           write_bytes(argv[3], "shear.bin", shear, sizeof shear) &&
           write_bytes(argv[3], "divide.bin", divide, sizeof divide) &&
           write_bytes(argv[3], "t1.bin", t1s, sizeof t1s);
  }
  return good ? 0 : 1;
}
