#include "fqcheck/report/trace_output.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <csignal>
#include <cstring>
#include <iterator>
#include <stdexcept>
#include <streambuf>
#include <system_error>

#include "fqcheck/io/atomic_file.hpp"
#include "fqcheck/io/csv.hpp"

namespace fqcheck::report {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string errno_text(int e) {
  return std::error_code(e, std::generic_category()).message();
}

// ---- The temporary being streamed, removed on SIGINT/SIGTERM/SIGHUP --------------------
// (as write_file_atomically does for its own, io/atomic_file.cpp; one at a time)

char g_streamed_tmp[PATH_MAX];
volatile std::sig_atomic_t g_streamed_active = 0;
constexpr int kCleanupSignals[] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void remove_streamed_tmp_and_reraise(int sig) {
  if (g_streamed_active) ::unlink(g_streamed_tmp);
  g_streamed_active = 0;
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

class SignalCleanup {
 public:
  explicit SignalCleanup(const fs::path& tmp) {
    const std::string s = tmp.string();
    if (g_streamed_active || s.size() >= sizeof g_streamed_tmp) return;
    std::memcpy(g_streamed_tmp, s.c_str(), s.size() + 1);
    g_streamed_active = 1;
    active_ = true;
    for (std::size_t i = 0; i < std::size(kCleanupSignals); ++i) {
      struct sigaction now {};
      if (::sigaction(kCleanupSignals[i], nullptr, &old_[i]) != 0) continue;
      saved_[i] = true;
      if (old_[i].sa_handler == SIG_IGN) continue;  // nohup: stays ignored
      now.sa_handler = remove_streamed_tmp_and_reraise;
      sigemptyset(&now.sa_mask);
      ::sigaction(kCleanupSignals[i], &now, nullptr);
    }
  }
  ~SignalCleanup() {
    if (!active_) return;
    g_streamed_active = 0;
    for (std::size_t i = 0; i < std::size(kCleanupSignals); ++i) {
      if (saved_[i]) ::sigaction(kCleanupSignals[i], &old_[i], nullptr);
    }
  }
  SignalCleanup(const SignalCleanup&) = delete;
  SignalCleanup& operator=(const SignalCleanup&) = delete;

 private:
  bool active_ = false;
  struct sigaction old_[std::size(kCleanupSignals)]{};
  bool saved_[std::size(kCleanupSignals)] = {};
};

// ---- A stream buffer over a file descriptor ---------------------------------------------

class FdBuffer : public std::streambuf {
 public:
  explicit FdBuffer(int fd) : fd_(fd), buffer_(std::size_t{1} << 16) {
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  int error() const { return error_; }
  std::uintmax_t bytes() const { return bytes_; }

 protected:
  int_type overflow(int_type ch) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (static_cast<std::size_t>(n) < buffer_.size()) return std::streambuf::xsputn(s, n);
    // A large chunk (write_trace_csv's ~1 MiB) goes straight to the file.
    if (!drain() || !write_all(s, static_cast<std::size_t>(n))) return 0;
    return n;
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain() {
    const auto n = static_cast<std::size_t>(pptr() - pbase());
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return write_all(buffer_.data(), n);
  }
  bool write_all(const char* s, std::size_t n) {
    if (error_) return false;
    while (n > 0) {
      const ::ssize_t w = ::write(fd_, s, n);
      if (w < 0) {
        if (errno == EINTR) continue;
        error_ = errno;
        return false;
      }
      s += w;
      n -= static_cast<std::size_t>(w);
      bytes_ += static_cast<std::uintmax_t>(w);
    }
    return true;
  }

  int fd_;
  int error_ = 0;
  std::uintmax_t bytes_ = 0;
  std::vector<char> buffer_;
};

fs::path parent_or_dot(const fs::path& p) {
  return p.has_parent_path() ? p.parent_path() : fs::path(".");
}

void refuse_unreplaceable(const fs::path& path) {
  if (const auto kind = unreplaceable_kind(path); !kind.empty()) {
    throw std::runtime_error(fmt::format("refusing to replace {} '{}'", kind, path.string()));
  }
}

// fsync of a directory, so that a rename in it is durable (EINVAL: cannot be synced, accepted).
void sync_directory(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    throw std::runtime_error(
        fmt::format("cannot open directory '{}' to sync it: {}", dir.string(), errno_text(errno)));
  }
  const int rc = ::fsync(fd);
  const int e = errno;
  ::close(fd);
  if (rc != 0 && e != EINVAL) {
    throw std::runtime_error(
        fmt::format("cannot sync directory '{}': {}", dir.string(), errno_text(e)));
  }
}

// A file written through a stream into `.NAME.tmp.PID` beside `target`, published by
// publish(); removed unless published.
class StreamedFile {
 public:
  explicit StreamedFile(fs::path target)
      : target_(std::move(target)),
        dir_(parent_or_dot(target_)),
        tmp_(dir_ /
             fmt::format(".{}.tmp.{}", target_.filename().string(), static_cast<long>(::getpid()))),
        cleanup_(tmp_) {
    int fd = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd < 0 && errno == EEXIST) {
      ::unlink(tmp_.c_str());  // our own name (PID reuse after a crash): stale by construction
      fd = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    }
    if (fd < 0) {
      throw std::runtime_error(
          fmt::format("cannot write '{}': {}", tmp_.string(), errno_text(errno)));
    }
    fd_ = fd;
    buffer_.emplace(fd_);
    stream_.rdbuf(&*buffer_);
  }
  ~StreamedFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!published_) ::unlink(tmp_.c_str());
  }
  StreamedFile(const StreamedFile&) = delete;
  StreamedFile& operator=(const StreamedFile&) = delete;

  std::ostream& stream() { return stream_; }

  // Flushes, fsyncs and closes the temporary; returns its size in bytes.
  std::uintmax_t finish() {
    stream_.flush();
    int err = buffer_->error();
    if (!err && !stream_) err = EIO;
    if (!err && ::fsync(fd_) != 0) err = errno;
    if (::close(fd_) != 0 && !err) err = errno;
    fd_ = -1;
    if (err) {
      throw std::runtime_error(
          fmt::format("cannot write '{}': {}", target_.string(), errno_text(err)));
    }
    return buffer_->bytes();
  }

  void publish() {
    refuse_unreplaceable(target_);  // again just before the rename, which would replace a link
    if (::rename(tmp_.c_str(), target_.c_str()) != 0) {
      throw std::runtime_error(
          fmt::format("cannot replace '{}': {}", target_.string(), errno_text(errno)));
    }
    published_ = true;
    sync_directory(dir_);
  }

 private:
  fs::path target_, dir_, tmp_;
  SignalCleanup cleanup_;
  int fd_ = -1;
  std::optional<FdBuffer> buffer_;
  std::ostream stream_{nullptr};
  bool published_ = false;
};

io::CsvWriteOptions csv_options(const TraceOutputOptions& options) {
  io::CsvWriteOptions o;
  o.metadata_comments = options.metadata == TraceMetadata::comments;
  if (o.metadata_comments) o.extra_metadata = options.extra_metadata;
  return o;
}

}  // namespace

std::string_view trace_metadata_name(TraceMetadata m) {
  switch (m) {
    case TraceMetadata::sidecar:
      return "sidecar";
    case TraceMetadata::comments:
      return "comments";
    case TraceMetadata::none:
      return "none";
  }
  return "sidecar";
}

std::optional<TraceMetadata> parse_trace_metadata(std::string_view name) {
  for (auto m : {TraceMetadata::sidecar, TraceMetadata::comments, TraceMetadata::none}) {
    if (trace_metadata_name(m) == name) return m;
  }
  return std::nullopt;
}

fs::path trace_sidecar_path(const fs::path& csv) {
  fs::path p = csv;
  p += ".json";
  return p;
}

json trace_metadata_json(const Trace& trace, std::string_view csv_file_name,
                         std::uintmax_t csv_bytes, const TraceOutputOptions& options) {
  json columns = json::array();
  const auto headers = io::trace_csv_headers(trace);
  columns.push_back({{"header", headers.front()}, {"name", "time"}, {"unit", "s"}});
  for (std::size_t k = 0; k < trace.channels().size(); ++k) {
    const auto& c = trace.channels()[k];
    columns.push_back({{"header", headers[k + 1]}, {"name", c.name}, {"unit", c.unit}});
  }
  json metadata = json::object();
  for (const auto& [key, value] : trace.metadata()) metadata[key] = value;
  for (const auto& [key, value] : options.extra_metadata) metadata[key] = value;
  return {{"schema", kTraceMetadataSchemaId},
          {"tool", {{"name", "fqcheck"}, {"version", options.tool_version}}},
          {"csv",
           {{"file", std::string(csv_file_name)},
            {"bytes", csv_bytes},
            {"delimiter", ","},
            {"header_line", 1},
            {"rows", trace.size()},
            {"missing_value", "NaN"}}},
          {"columns", std::move(columns)},
          {"metadata", std::move(metadata)}};
}

std::vector<fs::path> write_trace_files(const Trace& trace, const fs::path& csv,
                                        const TraceOutputOptions& options) {
  if (csv.filename().empty() || csv.filename() == "." || csv.filename() == "..") {
    throw std::runtime_error(fmt::format("cannot write '{}': not a file name", csv.string()));
  }
  const fs::path dir = parent_or_dot(csv);
  const bool sidecar = options.metadata == TraceMetadata::sidecar;
  const fs::path meta = trace_sidecar_path(csv);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    throw std::runtime_error(
        fmt::format("cannot create directory '{}': {}", dir.string(), ec.message()));
  }
  refuse_unreplaceable(csv);
  if (sidecar) refuse_unreplaceable(meta);
  remove_stale_temporaries(dir);

  StreamedFile file(csv);
  io::write_trace_csv(trace, file.stream(), csv_options(options));
  const std::uintmax_t bytes = file.finish();
  std::vector<fs::path> written;
  if (sidecar) {
    const auto doc = trace_metadata_json(trace, csv.filename().string(), bytes, options);
    write_file_atomically(meta, doc.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
    written.push_back(meta);
  }
  file.publish();
  written.push_back(csv);
  return written;
}

void write_trace_stream(const Trace& trace, std::ostream& out, const TraceOutputOptions& options) {
  io::write_trace_csv(trace, out, csv_options(options));
  out.flush();
  if (!out) throw std::runtime_error("cannot write the CSV to the output stream");
}

}  // namespace fqcheck::report
