// The spdlog pieces behind RunLog: a terminal sink that sends warnings and errors to standard
// error and everything else to standard output, and the "%*" flag that prefixes "warning: ".
#pragma once

#include <spdlog/details/log_msg.h>
#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/base_sink.h>

#include <cstdio>
#include <memory>
#include <mutex>

namespace cloudfall::core {

class TerminalSink final : public spdlog::sinks::base_sink<std::mutex> {
 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    spdlog::memory_buf_t line;
    formatter_->format(msg, line);
    const bool to_err = msg.level >= spdlog::level::warn;
    if (to_err) std::fflush(stdout);  // keep the order the user sees
    std::FILE* f = to_err ? stderr : stdout;
    std::fwrite(line.data(), 1, line.size(), f);
    std::fflush(f);
  }
  void flush_() override {
    std::fflush(stdout);
    std::fflush(stderr);
  }
};

class WarningPrefix final : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg& msg, const std::tm&, spdlog::memory_buf_t& dest) override {
    static constexpr char kWarning[] = "warning: ";
    if (msg.level == spdlog::level::warn) dest.append(kWarning, kWarning + sizeof kWarning - 1);
  }
  std::unique_ptr<custom_flag_formatter> clone() const override { return std::make_unique<WarningPrefix>(); }
};

// "%*%v": the message, after "warning: " for a warning; no time stamp or level, as before spdlog.
inline std::unique_ptr<spdlog::formatter> run_log_formatter() {
  auto f = std::make_unique<spdlog::pattern_formatter>();
  f->add_flag<WarningPrefix>('*').set_pattern("%*%v");
  return f;
}

}  // namespace cloudfall::core
