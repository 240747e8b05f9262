#include "ocelot/file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "ocelot/error.hpp"

namespace ocelot {
namespace {

const char* fileTypeName(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a fifo";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Closes the descriptor on every path out.
struct Descriptor {
  int fd = -1;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string readInputFile(const std::string& path, const std::string& what, std::size_t max_bytes) {
  const std::string where = what + " '" + path + "'";
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw Error(where + ": " + (errno == ENOENT ? "does not exist" : std::strerror(errno)));
  if (!S_ISREG(st.st_mode))
    throw Error(where + ": is " + fileTypeName(st.st_mode) + ", not a file");
  if (static_cast<unsigned long long>(st.st_size) > max_bytes)
    throw Error(where + ": is " + std::to_string(st.st_size) + " bytes, more than the limit of " +
                std::to_string(max_bytes));
  // O_NONBLOCK: a file swapped for a fifo between stat and open must not block.
  Descriptor d;
  d.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (d.fd < 0) throw Error(where + ": cannot be opened: " + std::strerror(errno));
  struct stat opened {};
  if (::fstat(d.fd, &opened) != 0 || !S_ISREG(opened.st_mode))
    throw Error(where + ": is not a regular file");
  std::string text;
  text.reserve(static_cast<std::size_t>(opened.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t got = ::read(d.fd, buffer, sizeof buffer);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw Error(where + ": cannot be read: " + std::strerror(errno));
    }
    if (got == 0) break;
    if (text.size() + static_cast<std::size_t>(got) > max_bytes)
      throw Error(where + ": grew past the limit of " + std::to_string(max_bytes) +
                  " bytes while being read");
    text.append(buffer, static_cast<std::size_t>(got));
  }
  return text;
}

}  // namespace ocelot
