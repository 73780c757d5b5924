/* Fuzz target: the checkpoint reader (vx_protocol_load), fed through a
 * per-process temporary file (set TMPDIR to a tmpfs such as /dev/shm when
 * fuzzing: every accepted checkpoint is saved twice, and each save fsyncs).
 * Properties checked on every input:
 * - a failure returns one of the documented statuses (FORMAT, VERSION,
 *   NOMEM) with both outputs NULL and a non-empty message;
 * - an accepted checkpoint gives a network that passes vx_network_check()
 *   and finite observables;
 * - save -> load -> save reproduces the saved file byte for byte (what a
 *   bitwise restart relies on). */
#include "fuzz.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vertex/protocol.h"

static void round_trip(const vx_protocol *p)
{
  char p1[512], p2[512];
  vx_protocol *q = NULL;
  vx_network *qn = NULL;
  vx_status st;
  vxf_temp_path(p1, sizeof p1, "ckpt1", "txt");
  vxf_temp_path(p2, sizeof p2, "ckpt2", "txt");
  if ((st = vx_protocol_save(p, p1)) != VX_OK)
    vxf_fail("accepted checkpoint cannot be saved: %s", vx_last_error());
  if ((st = vx_protocol_load(&q, &qn, p1)) != VX_OK)
    vxf_fail("saved checkpoint cannot be loaded: %s", vx_last_error());
  if ((st = vx_protocol_save(q, p2)) != VX_OK)
    vxf_fail("reloaded checkpoint cannot be saved: %s", vx_last_error());
  vx_protocol_destroy(q);
  vx_network_destroy(qn);
  vxf_same_files(p1, p2, "save/load/save");
}


int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  char path[512];
  vx_protocol *p = (vx_protocol *)&path; /* must be reset to NULL */
  vx_network *net = (vx_network *)&path;
  vx_observables obs = {.struct_size = sizeof(vx_observables)};
  vx_status st;
  vxf_temp_path(path, sizeof path, "ckpt", "in");
  if (vxf_write_file(path, data, size) != 0) vxf_fail("cannot write %s", path);
  st = vx_protocol_load(&p, &net, path);
  remove(path);
  if (st != VX_OK) {
    if (p != NULL || net != NULL) vxf_fail("failed load (%d) left an output non-NULL", (int)st);
    if (st != VX_ERR_FORMAT && st != VX_ERR_VERSION && st != VX_ERR_NOMEM)
      vxf_fail("undocumented status %d (%s): %s", (int)st, vx_status_string(st), vx_last_error());
    if (vx_last_error()[0] == 0) vxf_fail("failure %d without a message", (int)st);
    return 0;
  }
  if (!p || !net || vx_protocol_network(p) != net) vxf_fail("VX_OK but inconsistent outputs");
  if ((st = vx_network_check(net)) != VX_OK)
    vxf_fail("loaded network fails vx_network_check: %s", vx_last_error());
  if ((st = vx_protocol_observables(p, &obs)) != VX_OK)
    vxf_fail("observables of a loaded protocol: %s", vx_last_error());
  if (!isfinite(obs.time) || !isfinite(obs.energy) || !isfinite(obs.lx) || !isfinite(obs.ly))
    vxf_fail("loaded protocol has non-finite observables");
  vxf_accept();
  round_trip(p);
  vx_protocol_destroy(p);
  vx_network_destroy(net);
  return 0;
}
