#include "sink_table.hpp"

#include <charconv>

#include "time_bins.hpp"

namespace cloudfall::core {

namespace {

// The fields the core itself declares on every type for individual steps: not a sign of sinks,
// and stored into the particles only at snapshots, so not a column.
bool core_field(const std::string& name) { return name == kTimeBinField || name == kTimeStepField; }

// ",v" in the shortest form that reads back as the same double.
void put(std::string& row, double v) {
  char b[32] = {','};
  row.append(b, static_cast<std::size_t>(std::to_chars(b + 1, b + sizeof b, v).ptr - b));
}

}  // namespace

bool SinkTable::wanted(const ParticleSet& sinks) {
  if (!sinks.empty()) return true;
  for (const FieldInfo& f : sinks.extra_fields())
    if (!core_field(f.name)) return true;
  return false;
}

void SinkTable::choose_columns(const ParticleSet& sinks) {
  fields_.clear();
  for (const FieldInfo& f : sinks.extra_fields())
    if (f.output && !core_field(f.name)) fields_.push_back(f);
}

std::string SinkTable::header() const {
  std::string h = "step,time,id,mass,x,y,z,vx,vy,vz";
  for (const FieldInfo& f : fields_) {
    if (f.components == 1) h += "," + f.name;
    else h += "," + f.name + "_x," + f.name + "_y," + f.name + "_z";
  }
  return h + "\n";
}

void SinkTable::open(const std::string& path, const ParticleSet& sinks) {
  choose_columns(sinks);
  file_.open_table(path, header());
  open_ = true;
}

void SinkTable::reopen(const std::string& path, const ParticleSet& sinks, std::uint64_t length) {
  choose_columns(sinks);
  file_.reopen_table(path, header(), length);
  open_ = true;
}

void SinkTable::write(const State& s, const DiagnosticView& view) {
  const ParticleSet& q = s.particles.sinks();
  if (!open_ || q.empty()) return;
  const DiagnosticView::Set& o = view.other[static_cast<int>(ParticleType::Sink)];
  const double* pos[3] = {o.x ? o.x : q.x.data(), o.y ? o.y : q.y.data(), o.z ? o.z : q.z.data()};
  const double* vel[3] = {o.vx ? o.vx : q.vx.data(), o.vy ? o.vy : q.vy.data(), o.vz ? o.vz : q.vz.data()};
  std::vector<const double*> data;
  for (const FieldInfo& f : fields_) data.push_back(q.field(f.name));
  std::string lead = std::to_string(s.step());
  put(lead, s.time());
  std::string rows;
  for (std::size_t i = 0; i < q.size(); ++i) {
    rows += lead + "," + std::to_string(q.id[i]);
    put(rows, q.m[i]);
    for (const double* c : pos) put(rows, c[i]);
    for (const double* c : vel) put(rows, c[i]);
    for (std::size_t k = 0; k < fields_.size(); ++k) {
      const auto n = static_cast<std::size_t>(fields_[k].components);
      for (std::size_t c = 0; c < n; ++c) put(rows, data[k][n * i + c]);
    }
    rows += "\n";
  }
  file_.write_row(rows);
}

void SinkTable::flush() {
  if (open_) file_.flush();
}

}  // namespace cloudfall::core
