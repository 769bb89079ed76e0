#include "atomic_write.h"

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace media::io {

std::string temporary_path_for(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

Result<bool> commit_temporary(const std::string& tmp, const std::string& path) {
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    return Error{ErrorCode::io_write, "cannot write " + path + ": " + why};
  }
  return true;
}

Result<bool> write_file_atomic(const std::string& path, const std::string& bytes) {
  const std::string tmp = temporary_path_for(path);
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) return Error{ErrorCode::io_open, "cannot create " + path + ": " + std::strerror(errno)};
  const bool wrote = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const bool flushed = std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!(wrote && flushed && closed)) {
    std::remove(tmp.c_str());
    return Error{ErrorCode::io_write, "cannot write " + path + ": write failed"};
  }
  return commit_temporary(tmp, path);
}

Result<std::string> read_file(const std::string& path) {
  // std::ifstream opens a directory on Linux and then reads nothing: say so instead of handing an
  // empty "file" to a parser.
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    return Error{ErrorCode::io_open, "cannot open " + path + ": " + std::strerror(EISDIR)};
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{ErrorCode::io_open, "cannot open " + path + ": " + std::strerror(errno)};
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) return Error{ErrorCode::io_read, "cannot read " + path};
  return s.str();
}

}  // namespace media::io
