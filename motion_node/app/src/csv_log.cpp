#include "tt/motion_app/csv_log.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace tt::motion_app {

CsvLog::CsvLog(std::string path, const std::string& header) : path_(std::move(path)) {
  file_ = std::fopen(path_.c_str(), "w");
  if (file_ == nullptr) {
    throw std::runtime_error("cannot write log file " + path_ + ": " + std::strerror(errno));
  }
  buffer_.append(header);
  buffer_.push_back('\n');
  flush();
}

CsvLog::~CsvLog() {
  flush();
  std::fclose(file_);
}

void CsvLog::flush() noexcept {
  if (buffer_.size() > 0) {
    if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) ++errors_;
    buffer_.clear();
  }
  if (std::fflush(file_) != 0) ++errors_;
}

}  // namespace tt::motion_app
