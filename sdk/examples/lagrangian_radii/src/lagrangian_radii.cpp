// Example diagnostics plugin: Lagrangian radii about the centre of mass, as stats.csv columns.
// It shows a list parameter with a per-item range, a quantity parameter converted with
// UnitSystem::to_code, metrics declared in setup() and set in analyse(), and ROLE/NAME in CMake.
#include <cloudfall/plugin.hpp>
#include <cloudfall/roles/diagnostics.hpp>
#include <cloudfall/unit_grammar.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "enclosed_mass.hpp"

namespace example {

class LagrangianRadii final : public cloudfall::Diagnostics {
 public:
  static cloudfall::ParamSpec describe() {
    cloudfall::ParamSpec s("lagrangian_radii", "radii enclosing given mass fractions, about the centre of mass (SDK example)");
    s.optional<std::vector<double>>("mass_fractions", std::vector<double>{0.1, 0.5, 0.9},
                                    "mass fractions whose radii are written, one stats.csv column each")
        .min_exclusive(0.0)
        .max(1.0);
    s.optional<long long>("every", 1, "compute every this many steps (the columns keep the last value)").min(1);
    s.optional<std::string>("length_unit", "pc", "unit of the radii in stats.csv (any length word: pc, au, cm, ...)");
    return s;
  }

  LagrangianRadii(const cloudfall::Params& p, const cloudfall::RunContext& ctx)
      : fractions_(p.get<std::vector<double>>("mass_fractions")),
        every_(p.get<long long>("every")),
        unit_(p.get<std::string>("length_unit")) {
    if (fractions_.empty()) p.error("mass_fractions", "give at least one fraction");
    try {
      if (cloudfall::parse_unit(unit_).dimension != cloudfall::parse_unit("cm").dimension)
        p.error("length_unit", "'" + unit_ + "' is not a length (pc, au, cm, ...)");
      code_per_unit_ = ctx.units.to_code(1.0, unit_);  // one `unit_` in code lengths
    } catch (const cloudfall::ConfigError&) {
      throw;
    } catch (const cloudfall::Error& e) {
      p.error("length_unit", e.what());
    }
  }

  void setup(cloudfall::State& s) override {
    for (double f : fractions_) {
      char name[64];
      std::snprintf(name, sizeof name, "lagrangian_radii.r%g", 100 * f);
      columns_.push_back(s.declare_metric(name, "radius enclosing " + std::to_string(100 * f) + "% of the gas mass (" + unit_ + ")"));
    }
  }

  void analyse(cloudfall::State& s, const std::string&) override {
    if (s.step() % every_ != 0) return;
    const auto& p = s.particles;
    const std::size_t n = p.size();
    double m = 0, cx = 0, cy = 0, cz = 0;
    for (std::size_t i = 0; i < n; ++i) {
      m += p.m[i];
      cx += p.m[i] * p.x[i];
      cy += p.m[i] * p.y[i];
      cz += p.m[i] * p.z[i];
    }
    if (m > 0) cx /= m, cy /= m, cz /= m;
    std::vector<double> r(n);
    for (std::size_t i = 0; i < n; ++i) r[i] = std::hypot(p.x[i] - cx, p.y[i] - cy, p.z[i] - cz);
    const std::vector<double> radii = lagrangian_radii(r, p.m, fractions_);
    for (std::size_t k = 0; k < radii.size(); ++k) s.set_metric(columns_[k], radii[k] / code_per_unit_);
  }

 private:
  std::vector<double> fractions_;
  long long every_;
  std::string unit_;
  double code_per_unit_ = 1;
  std::vector<cloudfall::MetricHandle> columns_;  // one stats.csv column per fraction
};

}  // namespace example

CLOUDFALL_PLUGIN(example::LagrangianRadii, "lagrangian_radii", "1.0.0")
