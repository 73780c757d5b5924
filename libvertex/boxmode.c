/* The box modes shared by the protocol and the continuum models: one table
 * of their names and kinematics, and one validation (vertex/common.h). A
 * new mode is one row here (and its enum value in vertex/common.h; the
 * protocol's box step, libvertex/protocol.c, moves the box). */
#include "internal.h"

#include <stddef.h>
#include <string.h>

/* Per mode: its names and the velocity gradient L = dv_i/dx_j per unit
 * rate v0 (row-major xx, xy, yx, yy; docs/physics.md section 5.2): pure
 * shear stretches x and compresses y (V~xx = v0), simple shear has
 * dv_x/dy = 2 v0 (V~xy = v0, vorticity omega = -v0, paper App. D). */
static const struct {
  vx_box_mode mode;
  const char *name;  /* vx_box_mode_name() */
  const char *ident; /* the enum constant, for messages */
  double L[4];
} vx__box_modes[] = {
    {VX_BOX_FIXED, "fixed", "VX_BOX_FIXED", {0, 0, 0, 0}},
    {VX_BOX_PURE_SHEAR, "pure_shear", "VX_BOX_PURE_SHEAR", {1, 0, 0, -1}},
    {VX_BOX_SIMPLE_SHEAR, "simple_shear", "VX_BOX_SIMPLE_SHEAR", {0, 2, 0, 0}},
};
#define VX__N_BOX_MODES (sizeof vx__box_modes / sizeof vx__box_modes[0])

static size_t vx__box_mode_index(vx_box_mode mode)
{
  size_t i;
  for (i = 0; i < VX__N_BOX_MODES; i++)
    if (vx__box_modes[i].mode == mode) break;
  return i;
}

const char *vx_box_mode_name(vx_box_mode mode)
{
  size_t i = vx__box_mode_index(mode);
  return i < VX__N_BOX_MODES ? vx__box_modes[i].name : NULL;
}

vx_status vx__box_mode_check(vx_box_mode mode, int allow_fixed, const char *fn, const char *what)
{
  char list[256] = "";
  size_t i, n = 0, j = 0;
  if (vx_box_mode_name(mode) && (allow_fixed || mode != VX_BOX_FIXED)) return VX_OK;
  /* "A, B or C": the modes allowed here, from the table */
  for (i = 0; i < VX__N_BOX_MODES; i++) n += allow_fixed || vx__box_modes[i].mode != VX_BOX_FIXED;
  for (i = 0; i < VX__N_BOX_MODES; i++) {
    if (!allow_fixed && vx__box_modes[i].mode == VX_BOX_FIXED) continue;
    if (j > 0) strncat(list, j + 1 == n ? " or " : ", ", sizeof list - strlen(list) - 1);
    strncat(list, vx__box_modes[i].ident, sizeof list - strlen(list) - 1);
    j++;
  }
  return vx__fail(VX_ERR_INVALID_ARG, "%s: %s %d is not %s", fn, what, (int)mode, list);
}

/* One component of v0 L, an exact zero where L has none (no -0). */
static double vx__scaled(double v0, double f) { return f != 0 ? v0 * f : 0.0; }

void vx__box_mode_rates(vx_box_mode mode, double v0, double *va, double *vb, double *w)
{
  size_t i = vx__box_mode_index(mode);
  const double *L;
  *va = *vb = *w = 0.0;
  if (i >= VX__N_BOX_MODES) return;
  L = vx__box_modes[i].L;
  *va = vx__scaled(v0, 0.5 * (L[0] - L[3])); /* symtl: V~xx */
  *vb = vx__scaled(v0, 0.5 * (L[1] + L[2])); /* V~xy */
  *w = vx__scaled(v0, 0.5 * (L[1] - L[2]));  /* -omega */
}
