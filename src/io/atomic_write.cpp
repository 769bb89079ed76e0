// SPDX-License-Identifier: Apache-2.0
#include "atomic_write.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace media::io {

namespace fs = std::filesystem;

namespace {

std::string reason(int err) { return std::strerror(err); }

Error write_error(const std::string& path, int err) {
  return Error{ErrorCode::io_write, "cannot write " + path + ": " + reason(err)};
}

// The folder of `p` ("." for a bare name).
fs::path folder_of(const fs::path& p) { return p.has_parent_path() ? p.parent_path() : fs::path("."); }

// Longest suffix ".tmp-<pid>-<n>": 5 + 10 + 1 + 10 digits, rounded up.
constexpr std::size_t suffix_room = 32;
constexpr std::size_t name_max = NAME_MAX;

std::uint64_t fnv1a(std::string_view s) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

// The stem of the temporaries of file name `name`: the name itself, or, when the suffix would push
// it past NAME_MAX, its first bytes, "~" and 16 hex digits of a hash of the whole name (distinct
// long names sharing a prefix keep distinct temporaries, and a later run finds the same stem).
std::string temporary_stem(const std::string& name) {
  if (name.size() + suffix_room <= name_max) return name;
  char hash[20];
  std::snprintf(hash, sizeof hash, "~%016llx", static_cast<unsigned long long>(fnv1a(name)));
  return name.substr(0, name_max - suffix_room - 17) + hash;
}

// Whether process `pid` exists (on this host); EPERM means it does, but is not ours.
bool process_alive(long pid) {
  if (pid <= 0 || pid > long(INT_MAX)) return false;
  if (pid == long(::getpid())) return true;
  return ::kill(pid_t(pid), 0) == 0 || errno == EPERM;
}

// "<digits>-<digits>" → the first number, or -1.
long parse_pid_counter(std::string_view s) {
  const std::size_t dash = s.find('-');
  if (dash == 0 || dash == std::string_view::npos || dash + 1 == s.size() || dash > 10) return -1;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i != dash && (s[i] < '0' || s[i] > '9')) return -1;
  }
  return std::stol(std::string(s.substr(0, dash)));
}

ssize_t write_all(int fd, std::string_view bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return -1;
    done += std::size_t(n);
  }
  return ssize_t(done);
}

// Opens a character device or FIFO for writing in place; a FIFO without a reader is refused
// (ENXIO from a non-blocking open) instead of blocking.
int open_in_place(const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_NOCTTY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return -1;
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  return fd;
}

Result<void> write_in_place(const std::string& shown, const std::string& path, std::string_view bytes) {
  const int fd = open_in_place(path);
  if (fd < 0) return Error{ErrorCode::io_open, "cannot write " + shown + ": " + reason(errno)};
  const bool wrote = write_all(fd, bytes) >= 0;
  const int err = errno;
  const bool closed = ::close(fd) == 0;
  if (!wrote) return write_error(shown, err);
  if (!closed) return write_error(shown, errno);
  return {};
}

}  // namespace

namespace {

// What to do with an existing non-regular file at `path` (`shown` in messages).
Result<OutputTarget> classify_special(const std::string& shown, const std::string& path, const struct stat& st) {
  if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) return OutputTarget{path, true};
  if (S_ISDIR(st.st_mode)) return write_error(shown, EISDIR);
  const char* kind = S_ISBLK(st.st_mode) ? "a block device" : S_ISSOCK(st.st_mode) ? "a socket" : "a special file";
  return Error{ErrorCode::io_write, "cannot write " + shown + ": it is " + std::string(kind) +
                                        ", not a regular file (refused rather than replaced or overwritten)"};
}

}  // namespace

Result<OutputTarget> resolve_output(const std::string& path) {
  if (path.empty()) return Error{ErrorCode::io_open, "cannot write '': " + reason(ENOENT)};
  // A device or FIFO, through any links (the kernel follows /proc's magic ones too: /dev/stdout
  // on a pipe): written in place through the path as given.
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) return classify_special(path, path, st);
  // A regular file or nothing yet: follow the links to the file the rename must replace.  A link
  // into /proc (/dev/stdout, /dev/fd/N redirected to a file) names an open file, not a path:
  // written through, appended to what the process has written there.
  fs::path p(path);
  std::error_code ec;
  auto in_proc = [](const fs::path& q) { return q.string().rfind("/proc/", 0) == 0; };
  for (int hops = 0; fs::is_symlink(fs::symlink_status(p, ec)); ++hops) {
    if (in_proc(p)) return OutputTarget{path, true};
    if (hops == 40) return Error{ErrorCode::io_open, "cannot write " + path + ": " + reason(ELOOP)};
    const fs::path t = fs::read_symlink(p, ec);
    if (ec) return Error{ErrorCode::io_open, "cannot write " + path + ": " + ec.message()};
    p = t.is_absolute() ? t : folder_of(p) / t;
  }
  OutputTarget target{p.string(), false};
  if (::stat(target.path.c_str(), &st) != 0) {
    if (errno == ENOENT) return target;  // a new file (a missing folder fails at the write, by name)
    return Error{ErrorCode::io_open, "cannot write " + path + ": " + reason(errno)};
  }
  if (S_ISREG(st.st_mode)) return target;
  return classify_special(path, target.path, st);
}

std::string temporary_path_for(const std::string& path, pid_t pid, unsigned n) {
  const fs::path p(path);
  return (folder_of(p) / (temporary_stem(p.filename().string()) + ".tmp-" + std::to_string(pid) + "-" +
                          std::to_string(n)))
      .string();
}

std::string temporary_path_for(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return temporary_path_for(path, ::getpid(), counter++);
}

void remove_stale_temporaries(const std::string& path) {
  const fs::path p(path);
  const std::string prefix = temporary_stem(p.filename().string()) + ".tmp-";
  std::error_code ec;
  fs::directory_iterator it(folder_of(p), ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const long pid = parse_pid_counter(std::string_view(name).substr(prefix.size()));
    if (pid <= 0 || process_alive(pid)) continue;
    std::error_code rm;
    fs::remove_all(it->path(), rm);  // a file, or an output set's staging folder
  }
}

Result<void> commit_temporary(const std::string& tmp, const std::string& path) {
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    return write_error(path, err);
  }
  return {};
}

Result<void> check_writable(const std::string& path) {
  auto target = resolve_output(path);
  if (!target) return target.error();
  if (target.value().write_through) {
    // A FIFO is not probed: closing a probe would end the stream for its reader.
    struct stat st {};
    if (::stat(target.value().path.c_str(), &st) == 0 && S_ISFIFO(st.st_mode)) return {};
    const int fd = open_in_place(target.value().path);
    if (fd < 0) return Error{ErrorCode::io_open, "cannot write " + path + ": " + reason(errno)};
    ::close(fd);
    return {};
  }
  const std::string tmp = temporary_path_for(target.value().path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) return Error{ErrorCode::io_open, "cannot create " + path + ": " + reason(errno)};
  ::close(fd);
  ::unlink(tmp.c_str());
  return {};
}

Result<void> write_file_atomic(const std::string& path, std::string_view bytes) {
  auto resolved = resolve_output(path);
  if (!resolved) return resolved.error();
  const OutputTarget& target = resolved.value();
  if (target.write_through) return write_in_place(path, target.path, bytes);
  remove_stale_temporaries(target.path);
  // A replaced file keeps its permission bits; a new one gets 0666 less the umask (as fopen).
  struct stat old {};
  const bool existed = ::stat(target.path.c_str(), &old) == 0;
  const std::string tmp = temporary_path_for(target.path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) return Error{ErrorCode::io_open, "cannot create " + path + ": " + reason(errno)};
  if (existed) (void)::fchmod(fd, old.st_mode & 07777);
  int err = 0;
  if (write_all(fd, bytes) < 0 || ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) {
    ::unlink(tmp.c_str());
    return write_error(path, err);
  }
  return commit_temporary(tmp, target.path);
}

Result<std::string> read_file(const std::string& path, std::uint64_t max_bytes, std::string_view what) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return Error{ErrorCode::io_open, "cannot open " + path + ": " + reason(errno)};
  auto fail = [&](ErrorCode code, const std::string& message) {
    ::close(fd);
    return Error{code, message};
  };
  const std::string too_big = "cannot read " + path + ": more than the " + std::to_string(max_bytes) +
                              "-byte limit of " + std::string(what);
  struct stat st {};
  if (::fstat(fd, &st) != 0) return fail(ErrorCode::io_read, "cannot read " + path + ": " + reason(errno));
  // std::ifstream opened a directory and then read nothing: say so instead of handing an empty
  // "file" to a parser.
  if (S_ISDIR(st.st_mode)) return fail(ErrorCode::io_open, "cannot open " + path + ": " + reason(EISDIR));
  if (S_ISREG(st.st_mode) && std::uint64_t(st.st_size) > max_bytes) {
    return fail(ErrorCode::io_read, too_big + " (the file has " + std::to_string(st.st_size) + " bytes)");
  }
  std::string text;
  if (S_ISREG(st.st_mode)) text.reserve(std::size_t(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return fail(ErrorCode::io_read, "cannot read " + path + ": " + reason(errno));
    if (n == 0) break;
    if (std::uint64_t(text.size()) + std::uint64_t(n) > max_bytes) return fail(ErrorCode::io_read, too_big);
    text.append(buf, std::size_t(n));
  }
  ::close(fd);
  return text;
}

bool same_file(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return false;
  std::error_code ea, eb;
  const fs::file_status sa = fs::status(a, ea), sb = fs::status(b, eb);
  const bool xa = fs::exists(sa), xb = fs::exists(sb);
  if (xa && xb) {
    if (!fs::is_regular_file(sa) || !fs::is_regular_file(sb)) return false;
    std::error_code ec;
    return fs::equivalent(a, b, ec) && !ec;
  }
  if (xa || xb) return false;
  std::error_code ca, cb;
  const fs::path pa = fs::weakly_canonical(fs::absolute(a, ca), ca), pb = fs::weakly_canonical(fs::absolute(b, cb), cb);
  return !ca && !cb && pa == pb;
}

}  // namespace media::io
