pkg = import('pkgconfig')
pkg.generate(libvertex,
  name: 'vertex',
  description: 'Vertex model of epithelial tissue mechanics and rheology',
  url: 'https://example.invalid/libvertex',
  libraries_private: ['-lcholmod', '-lm'],
  requires_private: ['gsl'])
