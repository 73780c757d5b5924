# Example and benchmark programs. They double as documentation of the API.
vx_examples = {
  'bench_relax': ['bench_relax.c'],
  't1_thresholds': ['t1_thresholds.c'],
  'bench_protocol': ['bench_protocol.c'],
}
foreach name, srcs : vx_examples
  executable(name, srcs, dependencies: [vertex_dep, m_dep], install: false)
endforeach
