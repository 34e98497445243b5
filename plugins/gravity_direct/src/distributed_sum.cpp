#include "distributed_sum.hpp"

#include <vector>

namespace cloudfall::direct_gravity {

void direct_sum_distributed(const DirectSumInput& local, const AllMassive& all, const std::uint8_t* active,
                            double* gx, double* gy, double* gz, double* phi) {
  DirectSumInput in = local;
  std::vector<std::uint8_t> mask;
  std::vector<std::uint32_t> rows;
  all.active_rows(active, mask, rows);
  in.x = all.x.data(), in.y = all.y.data(), in.z = all.z.data(), in.m = all.m.data();
  in.eps = local.mode == SofteningMode::SmoothingLength ? all.length.data() : nullptr;
  in.n = all.n;
  in.rows = rows.data();
  in.n_rows = rows.size();
  std::vector<double> ga(all.n), gb(all.n), gc(all.n), pa(all.n);
  direct_sum(in, ga.data(), gb.data(), gc.data(), pa.data());
  all.pick(ga.data(), gx);
  all.pick(gb.data(), gy);
  all.pick(gc.data(), gz);
  all.pick(pa.data(), phi);
}

}  // namespace cloudfall::direct_gravity
