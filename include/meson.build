vx_public_headers = files(
  'vertex/export.h',
  'vertex/common.h',
  'vertex/version.h',
  'vertex/network.h',
  'vertex/solver.h',
  'vertex/continuum.h',
  'vertex/continuum_fit.h',
  'vertex/topology.h',
  'vertex/protocol.h',
  'vertex/triangulation.h',
  'vertex/vtk.h',
)
install_headers('vertex.h')
install_headers(vx_public_headers, subdir: 'vertex')
