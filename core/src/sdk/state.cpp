#include "cloudfall/state.hpp"

#include <algorithm>

#include "cloudfall/errors.hpp"

namespace cloudfall {

Log::~Log() = default;
State::State() = default;
State::~State() = default;

MetricHandle State::declare_metric(const std::string& name, const std::string& doc) {
  if (name.empty()) throw Error("declare_metric: a metric needs a name");
  auto it = std::find(metric_names_.begin(), metric_names_.end(), name);
  if (it != metric_names_.end()) return MetricHandle{static_cast<int>(it - metric_names_.begin())};
  metric_names_.push_back(name);
  metric_values_.push_back(0.0);
  metric_docs_.push_back(doc);
  return MetricHandle{static_cast<int>(metric_names_.size() - 1)};
}

void State::bad_metric(MetricHandle m) {
  throw Error("metric handle " + std::to_string(m.index) +
              " set before it was declared (declare_metric in setup() returns the handle to keep)");
}

double State::metric(MetricHandle m) const {
  if (m.index < 0 || static_cast<std::size_t>(m.index) >= metric_values_.size()) bad_metric(m);
  return metric_values_[static_cast<std::size_t>(m.index)];
}

double State::metric(const std::string& name) const {
  auto it = std::find(metric_names_.begin(), metric_names_.end(), name);
  return it == metric_names_.end() ? 0.0 : metric_values_[static_cast<std::size_t>(it - metric_names_.begin())];
}

const std::string& State::metric_doc(const std::string& name) const {
  static const std::string none;
  auto it = std::find(metric_names_.begin(), metric_names_.end(), name);
  return it == metric_names_.end() ? none : metric_docs_[static_cast<std::size_t>(it - metric_names_.begin())];
}

}  // namespace cloudfall
