// RunLog (cloudfall_core/run_log.hpp): the SDK's Log on spdlog sinks.
#include <spdlog/logger.h>
#include <spdlog/sinks/basic_file_sink.h>

#include <cstdlib>
#include <string>

#include "cloudfall/errors.hpp"
#include "cloudfall_core/run_log.hpp"
#include "terminal_sink.hpp"

namespace cloudfall::core {

struct RunLog::Sinks {
  std::shared_ptr<TerminalSink> terminal = std::make_shared<TerminalSink>();
  spdlog::logger logger{"cloudfall", terminal};
};

namespace {

bool debug_on_terminal() {
  const char* v = std::getenv("CLOUDFALL_LOG");
  return v && std::string(v) == "debug";
}

}  // namespace

RunLog::RunLog() : sinks_(std::make_unique<Sinks>()) {
  sinks_->terminal->set_formatter(run_log_formatter());
  sinks_->terminal->set_level(debug_on_terminal() ? spdlog::level::debug : spdlog::level::info);
  sinks_->logger.set_level(spdlog::level::debug);
  sinks_->logger.flush_on(spdlog::level::debug);  // every line reaches the file at once, as std::endl did
}

RunLog::~RunLog() = default;

void RunLog::open_file(const std::string& path) {
  std::shared_ptr<spdlog::sinks::basic_file_sink_mt> file;
  try {
    file = std::make_shared<spdlog::sinks::basic_file_sink_mt>(path, /*truncate=*/true);
  } catch (const spdlog::spdlog_ex& e) {
    throw Error("cannot write the run log " + path + " (" + e.what() + ")");
  }
  file->set_formatter(run_log_formatter());
  file->set_level(spdlog::level::debug);
  sinks_->logger.sinks().push_back(std::move(file));
}

void RunLog::info(const std::string& message) {
  sinks_->logger.log(spdlog::source_loc{}, spdlog::level::info, spdlog::string_view_t(message));
}

void RunLog::warn(const std::string& message) {
  sinks_->logger.log(spdlog::source_loc{}, spdlog::level::warn, spdlog::string_view_t(message));
}

void RunLog::debug(const std::string& message) {
  sinks_->logger.log(spdlog::source_loc{}, spdlog::level::debug, spdlog::string_view_t(message));
}

void RunLog::progress(const std::string& line) { info(line); }

}  // namespace cloudfall::core
