/* Fuzz target: the network file reader (vx_network_read_buffer).
 * Properties checked on every input:
 * - a failure returns one of the documented statuses (FORMAT, VERSION,
 *   NOMEM) with *out == NULL and a non-empty message;
 * - an accepted network passes vx_network_check(); if its energy
 *   overflows (huge but finite coordinates), the solver refuses it with
 *   VX_ERR_NUMERIC;
 * - write -> read -> write reproduces the file byte for byte (the format
 *   is exact: hex floats, positions kept as written). */
#include "fuzz.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vertex/network.h"
#include "vertex/solver.h"

static void round_trip(const vx_network *net)
{
  char p1[512], p2[512];
  unsigned char *b1;
  size_t n1;
  vx_network *back = NULL;
  vx_status st;
  vxf_temp_path(p1, sizeof p1, "net1", "txt");
  vxf_temp_path(p2, sizeof p2, "net2", "txt");
  st = vx_network_write(net, p1);
  if (st != VX_OK) vxf_fail("accepted network cannot be written: %s", vx_last_error());
  b1 = vxf_read_file(p1, &n1);
  if (!b1) vxf_fail("cannot read back %s", p1);
  st = vx_network_read_buffer(&back, (const char *)b1, n1);
  if (st != VX_OK) vxf_fail("written network is not readable: %s", vx_last_error());
  st = vx_network_write(back, p2);
  if (st != VX_OK) vxf_fail("re-read network cannot be written: %s", vx_last_error());
  vx_network_destroy(back);
  free(b1);
  vxf_same_files(p1, p2, "write/read/write");
}


int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  vx_network *net = (vx_network *)&net; /* must be reset to NULL */
  vx_status st = vx_network_read_buffer(&net, (const char *)data, size);
  if (st != VX_OK) {
    if (net != NULL) vxf_fail("failed read (%d) left *out non-NULL", (int)st);
    if (st != VX_ERR_FORMAT && st != VX_ERR_VERSION && st != VX_ERR_NOMEM)
      vxf_fail("undocumented status %d (%s): %s", (int)st, vx_status_string(st), vx_last_error());
    if (vx_last_error()[0] == 0) vxf_fail("failure %d without a message", (int)st);
    return 0;
  }
  if (!net) vxf_fail("VX_OK but *out is NULL");
  if ((st = vx_network_check(net)) != VX_OK)
    vxf_fail("accepted network fails vx_network_check: %s", vx_last_error());
  if (!isfinite(vx_network_energy(net))) {
    /* valid but overflowing (a box of 1e241, found after 1.2e7 runs): not
     * excluded by the format's contract, but the solver must refuse it */
    vx_solver *s = NULL;
    if (vx_solver_create(&s, NULL) != VX_OK) vxf_fail("solver: %s", vx_last_error());
    st = vx_solver_relax(s, net, NULL);
    if (st != VX_ERR_NUMERIC)
      vxf_fail("relax of a network with non-finite energy: %s (%s)", vx_status_string(st),
               vx_last_error());
    vx_solver_destroy(s);
  }
  vxf_accept();
  round_trip(net);
  vx_network_destroy(net);
  return 0;
}
