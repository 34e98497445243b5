#include "cloudfall/module_state.hpp"

#include <cstring>

namespace cloudfall {

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool same(const ModuleState::Value& a, const ModuleState::Value& b) {
  if (a.index() != b.index()) return false;
  if (auto x = std::get_if<double>(&a)) return same_bits(*x, std::get<double>(b));
  if (auto x = std::get_if<std::vector<double>>(&a)) {
    const auto& y = std::get<std::vector<double>>(b);
    if (x->size() != y.size()) return false;
    return x->empty() || std::memcmp(x->data(), y.data(), x->size() * sizeof(double)) == 0;
  }
  return a == b;
}

}  // namespace

bool ModuleState::operator==(const ModuleState& o) const {
  if (values_.size() != o.values_.size()) return false;
  for (auto a = values_.begin(), b = o.values_.begin(); a != values_.end(); ++a, ++b)
    if (a->first != b->first || !same(a->second, b->second)) return false;
  return true;
}

}  // namespace cloudfall
