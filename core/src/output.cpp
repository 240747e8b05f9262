#include "ocelot/output.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "ocelot/csv_fields.hpp"
#include "ocelot/error.hpp"
#include "ocelot/visual_record.hpp"

namespace fs = std::filesystem;

namespace ocelot {

namespace {

std::string systemError(int err) {
  return std::strerror(err);
}

// Writes all of `data`; false with errno set when the kernel stops short (ENOSPC, EIO, EFBIG,
// or a write of 0 bytes, reported as EIO).
bool writeAll(int fd, const char* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return false;
    if (n == 0) {
      errno = EIO;
      return false;
    }
    data += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

int retryOnInterrupt(int (*call)(int), int fd) {
  int r;
  while ((r = call(fd)) != 0 && errno == EINTR) {
  }
  return r;
}

}  // namespace

void writeFileAtomic(const std::string& path, const std::string& content) {
  const fs::path parent = fs::path(path).parent_path();
  const std::string dir = parent.empty() ? "." : parent.string();
  // A fresh file in the target's folder (rename stays atomic). O_EXCL never follows a planted
  // symlink or reuses a file that is there: such a name is skipped for the next.
  const std::string stem = path + ".tmp" + std::to_string(::getpid());
  constexpr int kNames = 100;
  std::string tmp;
  int fd = -1;
  for (int i = 0; i < kNames && fd < 0; ++i) {
    tmp = i == 0 ? stem : stem + "." + std::to_string(i);
    fd = ::open(tmp.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0644);
    if (fd < 0 && errno != EEXIST)
      throw Error("cannot write " + path + ": creating its temporary file " + tmp +
                  " failed: " + systemError(errno));
  }
  if (fd < 0)
    throw Error("cannot write " + path + ": " + stem + " and the next " +
                std::to_string(kNames - 1) + " temporary names already exist");
  auto fail = [&](const char* step) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    throw Error("cannot write " + path + ": " + step + " its temporary file " + tmp + " failed: " +
                systemError(err) + " (the temporary file was removed; " + path + " is unchanged)");
  };
  if (!writeAll(fd, content.data(), content.size())) fail("writing");
  if (retryOnInterrupt(::fsync, fd) != 0) fail("syncing");
  const int closed = ::close(fd);
  fd = -1;
  if (closed != 0) fail("closing");
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("renaming");
  // The rename itself is durable only once the folder is.
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0 || (retryOnInterrupt(::fsync, dfd) != 0 && errno != EINVAL)) {
    const int err = errno;
    if (dfd >= 0) ::close(dfd);
    throw Error("wrote " + path + " but syncing its folder " + dir +
                " failed: " + systemError(err));
  }
  ::close(dfd);
}

namespace {

// The length of the well-formed UTF-8 sequence at s[i] (RFC 3629: no overlong forms, no
// surrogates, nothing above U+10FFFF), or 0 when the byte there starts none.
size_t utf8SequenceLength(const std::string& s, size_t i) {
  auto byte = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = byte(i);
  if (c < 0x80) return 1;
  size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // the allowed range of the second byte
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;  // overlong
    if (c == 0xED) hi = 0x9F;  // surrogates
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;  // overlong
    if (c == 0xF4) hi = 0x8F;  // above U+10FFFF
  } else {
    return 0;
  }
  if (i + n > s.size() || byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (size_t k = 2; k < n; ++k)
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  return n;
}

}  // namespace

std::string jsonEscape(const std::string& s) {
  std::string out = "\"";
  for (size_t i = 0; i < s.size();) {
    const unsigned char ch = static_cast<unsigned char>(s[i]);
    const size_t n = utf8SequenceLength(s, i);
    if (n == 0) {
      out += "\\ufffd";  // one replacement character per byte that is not UTF-8
      ++i;
      continue;
    }
    if (n > 1) {
      out.append(s, i, n);
      i += n;
      continue;
    }
    ++i;
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (ch < 0x20 || ch == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(ch));
          out += buf;
        } else {
          out += static_cast<char>(ch);
        }
    }
  }
  return out + "\"";
}

std::string jsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

TrajectoryCsv::TrajectoryCsv(std::string path, const VariableLayout& layout)
    : path_(std::move(path)) {
  header_.push_back("time");
  // Columns follow the knot vector z = [states, controls, parameters].
  for (int i = 0; i < layout.knotSize(); ++i) header_.push_back(layout.componentName(i));
  flush();
}

void TrajectoryCsv::append(const std::vector<double>& times,
                           const std::vector<std::vector<double>>& knots) {
  std::ostringstream os;
  os.precision(10);
  for (size_t r = 0; r < knots.size(); ++r) {
    os << times[r];
    for (double v : knots[r]) os << ',' << v;
    os << '\n';
  }
  body_ += os.str();
  rows_ += static_cast<long>(knots.size());
  flush();
}

void TrajectoryCsv::replace(const std::vector<double>& times,
                            const std::vector<std::vector<double>>& knots) {
  body_.clear();
  rows_ = 0;
  append(times, knots);
}

void TrajectoryCsv::flush() {
  std::string content;
  for (size_t i = 0; i < header_.size(); ++i)
    content += (i ? "," : "") + csv::quoteField(header_[i]);
  content += '\n';
  content += body_;
  writeFileAtomic(path_, content);
}

std::string summaryJson(const SummaryData& s) {
  std::ostringstream os;
  os << "{\n";
  os << "  \"status\": " << jsonEscape(s.status) << ",\n";
  os << "  \"trajectory_rows\": " << s.trajectory_rows << ",\n";
  os << "  \"objective\": " << jsonNumber(s.objective) << ",\n";
  os << "  \"solver_iterations\": " << s.solver_iterations << ",\n";
  os << "  \"solve_time_s\": " << jsonNumber(s.solve_time_s) << ",\n";
  os << "  \"max_constraint_violation\": " << jsonNumber(s.max_constraint_violation) << ",\n";
  os << "  \"worst_constraint\": " << jsonEscape(s.worst_constraint) << ",\n";
  os << "  \"message\": " << jsonEscape(s.message);
  if (s.is_mpc) {
    os << ",\n  \"mpc_iterations\": [";
    for (size_t i = 0; i < s.mpc_iterations.size(); ++i) {
      const auto& r = s.mpc_iterations[i];
      os << (i ? "," : "") << "\n    {\"t\": " << jsonNumber(r.t)
         << ", \"solve_time_s\": " << jsonNumber(r.solve_time_s)
         << ", \"eval_time_s\": " << jsonNumber(r.eval_time_s)
         << ", \"linear_solver_time_s\": " << jsonNumber(r.linear_solver_time_s)
         << ", \"solver_iterations\": " << r.solver_iterations
         << ", \"linearizations\": " << r.linearizations
         << ", \"qp_iterations\": " << r.qp_iterations
         << ", \"factorization_time_s\": " << jsonNumber(r.factorization_time_s)
         << ", \"softened_rows\": " << r.softened_rows
         << ", \"softened_violation\": " << jsonNumber(r.softened_violation)
         << ", \"softened_worst\": " << jsonEscape(r.softened_worst)
         << ", \"status\": " << jsonEscape(solveStatusName(r.status))
         << ", \"objective\": " << jsonNumber(r.objective)
         << ", \"used_fallback\": " << (r.used_fallback ? "true" : "false")
         << ", \"applied_unconverged\": " << (r.applied_unconverged ? "true" : "false") << "}";
    }
    os << "\n  ]";
  }
  for (const auto& [k, v] : s.extra) os << ",\n  " << jsonEscape(k) << ": " << v;
  os << "\n}\n";
  return os.str();
}

OutputDirLock::OutputDirLock(const std::string& dir) {
  const std::string path = (fs::path(dir) / ".ocelot.lock").string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0) throw Error("cannot open the lock file " + path + ": " + systemError(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char buf[32] = {};
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    std::string holder(buf, n > 0 ? static_cast<size_t>(n) : 0);
    holder.erase(
        std::remove_if(holder.begin(), holder.end(), [](char c) { return !std::isdigit(c); }),
        holder.end());
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw Error("the output folder " + dir + " is in use by another ocelot run (pid " +
                  (holder.empty() ? std::string("unknown") : holder) + ", lock file " + path +
                  "); wait for it to end or choose another --output");
    throw Error("cannot lock " + path + ": " + systemError(err));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw Error("cannot write the lock file " + path + ": " + systemError(err));
  }
}

OutputDirLock::~OutputDirLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock; the file stays for the next run
}

const std::vector<std::pair<std::string, std::vector<std::string>>>& plotFigureFiles() {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> files = {
      {"contact_point", {"contact_point.dat"}},
      {"com_position", {"com_position.dat"}},
      {"angular_momentum", {"angular_momentum.dat"}},
      {"contact_phases", {"contact_phases.dat", "contact_forces.dat"}},
      {"mpc_timing", {"mpc_timing.dat"}},
  };
  return files;
}

namespace {

// NAME.tmp<pid> or NAME.tmp<pid>.<n>: a temporary file of writeFileAtomic left by a killed run.
bool isTemporaryOf(const std::string& file, const std::string& name) {
  const std::string prefix = name + ".tmp";
  if (file.size() <= prefix.size() || file.compare(0, prefix.size(), prefix) != 0) return false;
  bool digit_before = false;
  for (size_t i = prefix.size(); i < file.size(); ++i) {
    const char c = file[i];
    if (c == '.' && digit_before) {
      digit_before = false;
    } else if (c >= '0' && c <= '9') {
      digit_before = true;
    } else {
      return false;
    }
  }
  return digit_before;
}

// Removes DIR/NAME and its leftover temporary files, for every NAME of `names`.
void removeNamed(const fs::path& dir, const std::vector<std::string>& names,
                 std::vector<std::string>& removed) {
  std::error_code ec;
  std::vector<fs::path> found;
  for (const auto& name : names)
    if (fs::symlink_status(dir / name, ec).type() != fs::file_type::not_found)
      found.push_back(dir / name);
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string file = it->path().filename().string();
    for (const auto& name : names)
      if (isTemporaryOf(file, name)) found.push_back(it->path());
  }
  for (const auto& p : found) {
    if (fs::symlink_status(p, ec).type() == fs::file_type::directory) continue;
    if (fs::remove(p, ec))
      removed.push_back(p.string());
    else if (ec)
      throw Error("cannot remove " + p.string() + " of an earlier run: " + ec.message());
  }
}

}  // namespace

std::vector<std::string> removeRunOutputs(const std::string& dir) {
  std::vector<std::string> removed;
  // summary.json first: until the new one is written there is none to pair with stale rows.
  removeNamed(dir, {"summary.json"}, removed);
  removeNamed(dir,
              {"trajectory.csv", "config.yaml", VisualRecorder::kDescriptionFile,
               VisualRecorder::kFramesFile, "link_poses.csv", "replay.html"},
              removed);
  const fs::path plots = fs::path(dir) / "plots";
  std::error_code ec;
  if (fs::is_directory(fs::symlink_status(plots, ec))) {
    std::vector<std::string> names;
    for (const auto& [figure, data] : plotFigureFiles()) {
      for (const char* ext : {".png", ".svg", ".gp"}) names.push_back(figure + ext);
      names.insert(names.end(), data.begin(), data.end());
    }
    removeNamed(plots, names, removed);
    if (fs::is_empty(plots, ec) && !ec) fs::remove(plots, ec);
  }
  return removed;
}

}  // namespace ocelot
