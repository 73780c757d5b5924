/* The box modes shared by the protocol and the continuum models: one table
 * of names and one validation (vertex/common.h). */
#include "internal.h"

#include <stddef.h>

static const struct {
  vx_box_mode mode;
  const char *name;
} vx__box_modes[] = {
    {VX_BOX_FIXED, "fixed"},
    {VX_BOX_PURE_SHEAR, "pure_shear"},
    {VX_BOX_SIMPLE_SHEAR, "simple_shear"},
};

const char *vx_box_mode_name(vx_box_mode mode)
{
  size_t i;
  for (i = 0; i < sizeof vx__box_modes / sizeof vx__box_modes[0]; i++)
    if (vx__box_modes[i].mode == mode) return vx__box_modes[i].name;
  return NULL;
}

vx_status vx__box_mode_check(vx_box_mode mode, int allow_fixed, const char *fn, const char *what)
{
  if (!vx_box_mode_name(mode) || (!allow_fixed && mode == VX_BOX_FIXED))
    return vx__fail(VX_ERR_INVALID_ARG, "%s: %s %d is not %s", fn, what, (int)mode,
                    allow_fixed ? "VX_BOX_FIXED, VX_BOX_PURE_SHEAR or VX_BOX_SIMPLE_SHEAR"
                                : "VX_BOX_PURE_SHEAR or VX_BOX_SIMPLE_SHEAR");
  return VX_OK;
}
