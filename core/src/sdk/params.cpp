#include "cloudfall/params.hpp"

#include <cmath>
#include <sstream>

namespace cloudfall {

const char* to_string(ParamType t) {
  switch (t) {
    case ParamType::Bool: return "bool";
    case ParamType::Integer: return "integer";
    case ParamType::Real: return "real";
    case ParamType::String: return "string";
    case ParamType::Vector3: return "3-vector";
    case ParamType::RealList: return "list of reals";
    case ParamType::StringList: return "list of strings";
  }
  return "?";
}

static std::string format_real(double x) {
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  std::ostringstream os;
  os.precision(15);
  os << x;
  std::string s = os.str();
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string format_value(const ParamValue& v) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(long long i) const { return std::to_string(i); }
    std::string operator()(double d) const { return format_real(d); }
    std::string operator()(const std::string& s) const { return s; }
    std::string operator()(const Vec3& a) const {
      return "[" + format_real(a.x()) + ", " + format_real(a.y()) + ", " + format_real(a.z()) + "]";
    }
    std::string operator()(const std::vector<double>& l) const {
      std::string s = "[";
      for (std::size_t k = 0; k < l.size(); ++k) s += (k ? ", " : "") + format_real(l[k]);
      return s + "]";
    }
    std::string operator()(const std::vector<std::string>& l) const {
      std::string s = "[";
      for (std::size_t k = 0; k < l.size(); ++k) s += (k ? ", " : "") + l[k];
      return s + "]";
    }
  };
  return std::visit(Visitor{}, v);
}

std::string SourceLocation::str() const {
  if (line > 0) return file + ":" + std::to_string(line) + ":" + std::to_string(column);
  if (!origin.empty()) return origin;
  return file;
}

std::string ParamDef::allowed() const {
  std::string s;
  auto bound = [&](double v) {
    return type == ParamType::Integer ? std::to_string(static_cast<long long>(v)) : format_real(v);
  };
  switch (type) {
    case ParamType::Bool: s = "true or false"; break;
    case ParamType::Integer: s = "an integer"; break;
    case ParamType::Real: s = "a real number"; break;
    case ParamType::String: s = choices.empty() ? "a string" : "one of"; break;
    case ParamType::Vector3: s = "a list of 3 real numbers"; break;
    case ParamType::RealList: s = "a list of real numbers"; break;
    case ParamType::StringList: s = "a list of strings"; break;
  }
  if (!choices.empty()) {
    s += " ";
    for (std::size_t k = 0; k < choices.size(); ++k) s += (k ? ", " : "") + choices[k];
  }
  if (min && max) {
    s += " in [" + bound(*min) + ", " + bound(*max) + "]";
    if (min_exclusive) s.replace(s.find(" in [") + 4, 1, "(");
  } else if (min) {
    s += (min_exclusive ? " > " : " >= ") + bound(*min);
  } else if (max) {
    s += " <= " + bound(*max);
  }
  if (!unit.empty() && unit != "1") s += " (" + unit + ")";
  return s;
}

ParamDef& ParamBuilder::def() { return spec_->at(index_); }
ParamBuilder& ParamBuilder::min(double v) { def().min = v; def().min_exclusive = false; return *this; }
ParamBuilder& ParamBuilder::min_exclusive(double v) { def().min = v; def().min_exclusive = true; return *this; }
ParamBuilder& ParamBuilder::max(double v) { def().max = v; return *this; }
ParamBuilder& ParamBuilder::choices(std::vector<std::string> c) { def().choices = std::move(c); return *this; }
ParamBuilder& ParamBuilder::unit(std::string u) { def().unit = std::move(u); return *this; }
ParamBuilder& ParamBuilder::fallback(std::string key, FallbackMismatch on_mismatch) {
  const auto dot = key.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == key.size() || key.find('.', dot + 1) != std::string::npos)
    throw Error(spec_->name + "." + def().name + ": fallback '" + key +
                "' must name one key of another section, as section.key (e.g. hydro.neighbours)");
  def().fallback = std::move(key);
  def().fallback_mismatch = on_mismatch;
  return *this;
}

ParamBuilder ParamSpec::add(ParamDef def) {
  for (auto& p : params_) {
    if (p.name == def.name) {  // re-declaration replaces (lets a plugin override a common key's default)
      p = std::move(def);
      return ParamBuilder(*this, static_cast<std::size_t>(&p - params_.data()));
    }
  }
  params_.push_back(std::move(def));
  return ParamBuilder(*this, params_.size() - 1);
}

const ParamDef* ParamSpec::find(const std::string& key) const {
  for (const auto& p : params_)
    if (p.name == key) return &p;
  return nullptr;
}

bool Params::has(const std::string& key) const { return entries_.count(key) != 0; }

bool Params::given(const std::string& key) const {
  auto it = entries_.find(key);
  return it != entries_.end() && it->second.given;
}

SourceLocation Params::location(const std::string& key) const {
  auto it = entries_.find(key);
  return it == entries_.end() ? SourceLocation{} : it->second.location;
}

void Params::error(const std::string& key, const std::string& message) const {
  SourceLocation loc = location(key);
  std::string where = loc.str();
  throw ConfigError((where.empty() ? "" : where + ": ") + (section_.empty() ? "" : section_ + ".") + key + ": " +
                    message);
}

void Params::set(const std::string& key, ParamValue value, SourceLocation loc, bool given) {
  entries_[key] = Entry{std::move(value), std::move(loc), given};
}

const ParamValue& Params::value(const std::string& key) const {
  auto it = entries_.find(key);
  if (it == entries_.end())
    throw ConfigError((section_.empty() ? "" : section_ + ".") + key +
                      ": has no value (it is optional without a default: check has() first)");
  return it->second.value;
}

std::vector<std::string> Params::keys() const {
  std::vector<std::string> k;
  for (const auto& e : entries_) k.push_back(e.first);
  return k;
}

}  // namespace cloudfall
