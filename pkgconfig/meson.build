pkg = import('pkgconfig')
pkg.generate(libvertex,
  name: 'vertex',
  description: 'Vertex model of epithelial tissue mechanics and rheology',
  libraries_private: ['-lcholmod', '-lqhull_r', '-lm'],
  requires_private: ['gsl'])
