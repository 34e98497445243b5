#include "cloudfall/state.hpp"

#include <algorithm>

#include "cloudfall/errors.hpp"

namespace cloudfall {

State::State() = default;
State::~State() = default;

void State::declare_metric(const std::string& name, const std::string& doc) {
  if (std::find(metric_names_.begin(), metric_names_.end(), name) == metric_names_.end()) {
    metric_names_.push_back(name);
    metrics_[name] = 0.0;
    metric_docs_[name] = doc;
  }
}

void State::set_metric(const std::string& name, double value) {
  auto it = metrics_.find(name);
  if (it == metrics_.end()) throw Error("metric '" + name + "' set before it was declared");
  it->second = value;
}

double State::metric(const std::string& name) const {
  auto it = metrics_.find(name);
  return it == metrics_.end() ? 0.0 : it->second;
}

const std::string& State::metric_doc(const std::string& name) const {
  static const std::string none;
  auto it = metric_docs_.find(name);
  return it == metric_docs_.end() ? none : it->second;
}

}  // namespace cloudfall
