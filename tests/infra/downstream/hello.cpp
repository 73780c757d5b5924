// The downstream C++ program: the computation of hello.c (the README
// example) through the C API from C++11, with the handles owned by
// std::unique_ptr. Its output must match hello.c's line for line.
#include <cstddef>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include <vertex.h>

namespace {

struct network_deleter {
  void operator()(vx_network *net) const { vx_network_destroy(net); }
};
struct solver_deleter {
  void operator()(vx_solver *solver) const { vx_solver_destroy(solver); }
};
using network_ptr = std::unique_ptr<vx_network, network_deleter>;
using solver_ptr = std::unique_ptr<vx_solver, solver_deleter>;

void check(vx_status st, const char *what)
{
  if (st != VX_OK)
    throw std::runtime_error(std::string(what) + ": " + vx_status_string(st) + ": " +
                             vx_last_error());
}

network_ptr hexagonal(int nx, int ny)
{
  vx_network *raw = nullptr;
  check(vx_network_create_hexagonal(&raw, nx, ny, nullptr), "create");
  return network_ptr(raw);
}

solver_ptr make_solver(const vx_solver_options &opts)
{
  vx_solver *raw = nullptr;
  check(vx_solver_create(&raw, &opts), "create solver");
  return solver_ptr(raw);
}

} // namespace

int main()
{
  try {
    network_ptr net = hexagonal(6, 6);
    for (std::size_t b = 0; b < vx_network_bond_count(net.get()); b += 5)
      check(vx_network_set_tension(net.get(), b,
                                   vx_network_tension(net.get(), b) * (b % 2 ? 1.1 : 0.9)),
            "set tension");
    vx_solver_options opts;
    vx_solver_options_init(&opts);
    solver_ptr solver = make_solver(opts);
    vx_relax_stats stats;
    stats.struct_size = sizeof stats; // the layout this program was compiled with
    check(vx_solver_relax(solver.get(), net.get(), &stats), "relax");
    vx_tensor sigma;
    check(vx_network_stress(net.get(), &sigma), "stress");
    std::printf("libvertex %s\n", vx_version());
    std::printf("energy %.12f\nmax_force %.3e\niterations %d\n", stats.energy,
                stats.max_force, stats.iterations);
    std::printf("stress %.10f %.10f %.10f %.10f\n", sigma.xx, sigma.xy, sigma.yx, sigma.yy);
    return stats.max_force < 1e-8 ? 0 : 1;
  } catch (const std::exception &e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
