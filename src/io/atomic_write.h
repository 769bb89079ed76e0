// SPDX-License-Identifier: Apache-2.0
// The file layer of every polyvol reader and writer: whole-or-nothing writes, bounded reads, and
// what an output path really names.
//
// Writes.  What sits at the output path decides how it is written:
//   - nothing, or a regular file: the data go to a temporary "<name>.tmp-<pid>-<n>" in the same
//     folder, are flushed (fsync) and closed, then renamed over the file (rename(2) is atomic
//     within a file system).  On any failure the temporary is removed and the file is untouched.
//     A name too long for that suffix (NAME_MAX, 255 bytes) is shortened for the temporary to its
//     first bytes, "~" and a hash of the whole name, so any valid name is writable.
//   - a symbolic link: followed (to its final target, which need not exist yet); the target is
//     written as above, in the target's folder, and the link stays a link.
//   - a character device or a FIFO (/dev/null, /dev/stdout, a pipe): written through in place —
//     never replaced by a regular file (as root, replacing /dev/null would break the system).
//     Such a write is not atomic; a FIFO with no reader is refused (ENXIO) instead of blocking.
//     So is a link into /proc (/dev/stdout redirected to a file): it names an open file, which
//     is appended to.
//   - a directory, a block device or a socket: refused with a message naming the path.
// Failures name the path and give the system's reason (strerror: "No space left on device").
// A writer killed mid-write leaves its temporary behind; the next write of the same path removes
// those of processes that no longer exist (only names of exactly that pattern, only dead pids).
//
// Reads.  read_file takes a byte cap (each reader documents its own, e.g. media/io/medium_json.h): a
// regular file larger than the cap is refused from its size before reading, and a stream without
// an end (/dev/zero, a FIFO) is refused once it has delivered more than the cap.
#ifndef POLYVOL_SRC_IO_ATOMIC_WRITE_H
#define POLYVOL_SRC_IO_ATOMIC_WRITE_H

#include <sys/types.h>

#include <cstdint>
#include <string>
#include <string_view>

#include "media/errors.h"

namespace media::io {

// What an output path names, links followed.
struct OutputTarget {
  std::string path;            // the file to write: `path` with its final symbolic links resolved
  bool write_through = false;  // a character device or FIFO: written in place, not replaced
};
// Resolves `path` for writing; refuses a directory, a block device or a socket (Error{io_write,
// "cannot write <path>: <reason>"}), an empty path and a link loop (io_open).
Result<OutputTarget> resolve_output(const std::string& path);

// Fails early (before long work) if `path` cannot be written: resolve_output's refusals, a
// missing or read-only folder (a probe temporary is created and removed), a device that cannot
// be opened.  A FIFO is not probed (closing the probe would end its reader's stream).  Leaves
// nothing behind.
Result<void> check_writable(const std::string& path);

// Writes `bytes` to `path` as described above.
Result<void> write_file_atomic(const std::string& path, std::string_view bytes);

// The temporary that process `pid` uses for its n-th write of the regular file `path` (already
// resolved): "<folder>/<name or shortened name>.tmp-<pid>-<n>".  For writers that must hand a
// file name to a library; they commit with commit_temporary.
std::string temporary_path_for(const std::string& path, pid_t pid, unsigned n);
// A fresh temporary of this process for `path` (already resolved).
std::string temporary_path_for(const std::string& path);
// Renames tmp over path (removing tmp on failure).
Result<void> commit_temporary(const std::string& tmp, const std::string& path);
// Removes, next to `path`, the temporaries "<name>.tmp-<pid>-<n>" (files or folders) of
// processes that no longer exist.  Never fails; leaves anything it cannot identify alone.
void remove_stale_temporaries(const std::string& path);

// Reads a whole file of at most max_bytes; `what` names the kind of file in the refusal
// ("cannot read <path>: more than the <max_bytes>-byte limit of a <what>").
Result<std::string> read_file(const std::string& path, std::uint64_t max_bytes, std::string_view what);

// Whether two paths name the same regular file (through any spelling, symbolic or hard link),
// or, when neither exists yet, the same path.  Devices and FIFOs are never "the same file": they
// are written through, not replaced (--out /dev/null twice is fine).  For refusing an output that
// would overwrite an input.
bool same_file(const std::string& a, const std::string& b);

}  // namespace media::io

#endif
