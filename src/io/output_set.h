// SPDX-License-Identifier: Apache-2.0
// A set of files that appears in its folder as one unit (polyvol-render's images and
// report.json): all of them from one run, or none, and never a folder left empty by a failure.
//
// The files are written into a staging folder first; commit() moves them into place:
//   - a folder that does not exist yet: staged in the sibling "<dir>.tmp-<pid>-<n>" and renamed
//     to <dir> in one rename(2) (its missing parents are created by create(); they stay).
//   - an existing folder (which may hold a previous set and the user's own files): staged inside
//     it, in "<manifest>.tmp-<pid>-<n>".  The commit removes the previous manifest first, then the
//     previous set's files that this set does not replace (those its manifest's "files" array
//     names, plain file names only), renames each new file in, and the new manifest last.  The
//     folder therefore holds a manifest only with the complete set it lists; the moves are renames
//     within one file system (no data written, so no "disk full" half way).  Other files stay.
// A run that fails (or drops the OutputSet uncommitted) removes its staging folder and leaves the
// folder as it was.  A run that is killed leaves its staging folder; the next create() for the
// same folder removes those of processes that no longer exist (atomic_write.h's rule).
#ifndef POLYVOL_SRC_IO_OUTPUT_SET_H
#define POLYVOL_SRC_IO_OUTPUT_SET_H

#include <string>

#include "media/errors.h"

namespace media::io {

class OutputSet {
 public:
  // Prepares a set for folder `dir` whose manifest (written last, read back for the previous
  // set's file list) is the file `manifest`, e.g. "report.json".  Refuses a `dir` that exists and
  // is not a folder (links are followed), and a folder it cannot create or write, by name.
  static Result<OutputSet> create(const std::string& dir, std::string manifest);

  OutputSet(OutputSet&& other) noexcept;
  OutputSet& operator=(OutputSet&&) = delete;
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  ~OutputSet();  // removes the staging folder unless committed

  // Where to write the set's file `name` (a plain file name) before the commit.
  std::string path(const std::string& name) const;
  // Moves every file written into the staging folder into place, as described above.
  Result<void> commit();

 private:
  OutputSet(std::string dir, std::string staging, std::string manifest, bool in_place);
  Result<void> commit_in_place();

  std::string dir_, staging_, manifest_;
  bool in_place_ = false;  // staged inside an existing folder
  bool done_ = false;      // committed (or moved from): nothing to clean up
};

}  // namespace media::io

#endif
